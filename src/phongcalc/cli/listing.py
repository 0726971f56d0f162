"""``phongcalc list``: the problems of a folder, their titles and answers, in any format."""

from __future__ import annotations

import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from phongcalc.cli.base import app, fail


class ListFormat(StrEnum):
    text = "text"
    markdown = "markdown"
    json = "json"


@app.command("list")
def list_(
    directory: Annotated[
        Path,
        typer.Argument(
            help="Folder of problem files; without it, ./problems if there is one, else the "
            "lecture's problems that ship with phongcalc.",
            metavar="[FOLDER]",
            show_default=False,
        ),
    ] = Path("problems"),
    format: Annotated[
        ListFormat, typer.Option("--format", "-f", help="Output format.")
    ] = ListFormat.text,
) -> None:
    """A table of the problems in a folder: title, source and answer.

    Examples:

    \b
      phongcalc list                   # the lecture's problems (or ./problems)
      phongcalc list my-problems/ --format json
      phongcalc solve q08-point-p      # solve one by the name shown
    """
    from phongcalc.answers.listing import list_problems
    from phongcalc.printers.base import printer_for

    bundled = directory == Path("problems") and not directory.exists()
    if bundled:  # run outside a checkout: the problems that ship in the package
        from phongcalc.input.bundled import package_folder

        directory = package_folder("problems")
    if not directory.is_dir():
        what = "is not a folder" if directory.exists() else "no such folder"
        raise fail(f"{directory}: {what}; give a folder of .toml problem files.")
    if not any(directory.glob("*.toml")):
        raise fail(f"{directory}: holds no .toml problem files; give the folder that has them.")
    listing = list_problems(directory, bundled)
    if format is not ListFormat.text:
        sys.stdout.write(printer_for(format.value).doprint(listing))
    else:
        from phongcalc.printers.plaintext import listing_plain

        text = listing_plain(listing)  # rich's characters without rich, where they are plain
        if text is not None:
            sys.stdout.write(text)
        else:
            from rich.console import Console

            Console().print(printer_for("text", terminal=True).doprint(listing))
    for message in listing.errors:  # one line each on stderr, as every command reports a bad input
        fail(message)
    if listing.errors:
        raise typer.Exit(2)
