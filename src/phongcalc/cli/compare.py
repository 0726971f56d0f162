"""``phongcalc compare``: one point under Phong, Blinn-Phong (4n), OpenGL and three.js."""

from __future__ import annotations

import os
import sys
from enum import StrEnum
from typing import Annotated

import typer

from phongcalc.cli.base import ProblemFile, app, fail, load
from phongcalc.errors import PhongError


class CompareFormat(StrEnum):
    text = "text"
    json = "json"


@app.command()
def compare(
    file: ProblemFile,
    format: Annotated[CompareFormat, typer.Option("--format", "-f", help="Output format.")] = (
        CompareFormat.text
    ),
) -> None:
    """Show the point under Phong, Blinn-Phong (4n), OpenGL and three.js conventions.

    Examples:

    \b
      phongcalc compare q08-point-p
      phongcalc compare q08-point-p --format json
    """
    from phongcalc.answers.compare import compare_table
    from phongcalc.cli.base import warn
    from phongcalc.printers.base import printer_for

    problem = load(file)
    for message in problem.warnings:  # a back face, k above 1: on stderr, as solve says them
        warn(message)
    try:
        table = compare_table(problem, problem.path)
    except PhongError as exc:
        raise fail(exc) from None
    sys.stdout.write(printer_for(format.value, width=terminal_width()).doprint(table))


def terminal_width() -> int | None:
    """The columns to fit: the terminal's (or $COLUMNS); None on a pipe, which gets whole rows."""
    if not sys.stdout.isatty() and "COLUMNS" not in os.environ:
        return None
    import shutil

    return shutil.get_terminal_size().columns
