"""``phongcalc bench`` and ``--precision all``: what accuracy costs in time."""

from __future__ import annotations

import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from phongcalc.cli.base import app, fail, whole_number
from phongcalc.errors import PhongError

# Each repeat and each random point is solved in every precision, exact included: beyond these
# a run takes hours (or all the memory), which is no benchmark anyone asked for.
MAX_REPEATS = 1000
MAX_RANDOM = 1000


class BenchFormat(StrEnum):
    text = "text"
    markdown = "markdown"
    json = "json"


def show(output) -> None:
    """A printer's output: a string as it is, text's rich parts through one console."""
    if isinstance(output, str):
        sys.stdout.write(output)
        return
    from rich.console import Console

    console = Console(highlight=False)
    for part in output:
        console.print(part)


def show_all_precisions(problems, fmt: str) -> None:
    """One table per problem: mode, colour, worst error against exact, time of one evaluation."""
    from phongcalc.answers.bench import every_precision
    from phongcalc.cli.base import warn
    from phongcalc.printers.base import printer_for

    for p in problems:  # the problem's own warnings (a back face, k above 1), as solve says them
        for message in p.warnings:
            warn(message)
    from phongcalc.progress import working  # a line on a terminal only

    with working("every precision, each timed"):
        record = every_precision(problems)
    show(printer_for("json" if fmt == "json" else "text").doprint(record))


def parse_sizes(text: str) -> tuple[int, ...]:
    from phongcalc.input.sections import MAX_SIZE  # the largest image render and solve draw

    try:
        sizes = tuple(int(s) for s in text.split(","))  # "256,,1024": an empty one is no size
    except ValueError:
        sizes = (-1,)
    if any(s < 1 or s > MAX_SIZE for s in sizes):
        raise fail(f'--sizes "{text}" is not a list of image sizes; write e.g. 256,1024,2048.')
    from phongcalc.errors import PhongError
    from phongcalc.pictures.image import check_memory

    for s in sizes:  # refused up front, with the memory it would need (issue 13)
        try:
            check_memory(None, s, "solve", f"--sizes {s}")
        except PhongError as exc:
            raise fail(exc) from None
    return sizes


@app.command()
def bench(
    format: Annotated[BenchFormat, typer.Option("--format", "-f", help="Output format.")] = (
        BenchFormat.text
    ),
    plot: Annotated[
        Path | None,
        typer.Option("--plot", metavar="FILE.png", help="Also draw error against time (PNG)."),
    ] = None,
    repeats: Annotated[
        int,
        typer.Option(
            "--repeats",
            metavar="COUNT",
            help=f"Timed repeats, 1 to {MAX_REPEATS}.",
            callback=whole_number("--repeats", 1, MAX_REPEATS, "a number of repeats"),
        ),
    ] = 21,
    sizes: Annotated[
        str,
        typer.Option(
            "--sizes", metavar="N,N,…", help="Image sizes for the batch throughput; 0 for none."
        ),
    ] = "256,1024,2048",
    problems: Annotated[
        Path,
        typer.Option(
            "--problems",
            metavar="FOLDER",
            help="Folder of the lecture's problem files; without ./problems, the bundled ones.",
        ),
    ] = Path("problems"),
    random_points: Annotated[
        int,
        typer.Option(
            "--random",
            metavar="COUNT",
            help=f"Seeded random points in the suite, 0 to {MAX_RANDOM}.",
            callback=whole_number("--random", 0, MAX_RANDOM, "a number of points"),
        ),
    ] = 8,
    seed: Annotated[
        int, typer.Option("--seed", metavar="SEED", help="Seed of the random points.")
    ] = 4,
    force: Annotated[
        bool, typer.Option("--force", help="Replace an existing --plot file.")
    ] = False,
) -> None:
    """Every precision on a fixed, seeded suite: error against exact, time, batch Mpx/s.

    Examples:

    \b
      phongcalc bench --sizes 0 --repeats 5        # a quick run: no image throughput
      phongcalc bench --format markdown --plot bench.png
    """
    from phongcalc.answers.bench import run_bench

    if problems == Path("problems") and not problems.exists():  # outside a checkout
        from phongcalc.input.bundled import package_folder

        problems = package_folder("problems")
    size_list = () if sizes.strip() == "0" else parse_sizes(sizes)
    if not problems.is_dir():
        raise fail(f"--problems {problems}: no such folder; give the folder of the q*.toml files.")
    if plot is not None and plot.suffix.lower() != ".png":  # said before the long run, not after
        raise fail(f'--plot "{plot}": the plot is a PNG; choose a file ending in .png.')
    if plot is not None and not plot.absolute().parent.is_dir():
        raise fail(f"{plot}: its folder does not exist; choose another path.")
    from phongcalc.output import begin

    outputs = begin(force, reads=sorted(problems.glob("*.toml")))
    try:
        if plot is not None:
            outputs.plan([plot])  # refused before the long run, not after
    except PhongError as exc:
        raise fail(exc) from None
    from phongcalc.progress import working  # a line on a terminal only

    with working(f"bench: every precision on {problems}, sizes {sizes}"):
        report = run_bench(problems, repeats, size_list, random_points, seed)
    if plot is not None:
        from phongcalc.answers.bench import plot as draw

        try:
            outputs.write_with(plot, lambda tmp: draw(report, tmp))
        except PhongError as exc:
            raise fail(exc) from None
    from phongcalc.printers.base import printer_for

    show(printer_for(format.value).doprint(report))
