"""``phongcalc solve``: problem files, step by step; the formats and the emit ``eval`` shares."""

from __future__ import annotations

import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from phongcalc.cli.base import app, fail, problem_argument, said, warn
from phongcalc.errors import PhongError
from phongcalc.printers.escape import message as one_line


class Format(StrEnum):
    text = "text"
    markdown = "markdown"
    latex = "latex"
    json = "json"


FormatOption = Annotated[Format, typer.Option("--format", "-f", help="Output format.")]
PrecisionOption = Annotated[
    str,
    typer.Option(
        "--precision",
        "-p",
        metavar="PRECISION",
        help="Arithmetic: exact (sympy), mp:DIGITS (mpmath), float64, float32 or float16. "
        "Approximate precisions show each value's error against a reference known right. "
        "all: every precision in one table, with its error against exact and its time.",
    ),
]


def solve_problem(problem, precision: str):
    """Shade and derive one problem; approximate precisions get errors against a reference
    known right to 25 digits (:func:`phongcalc.model.engine.reference_shading`)."""
    for message in problem.warnings:  # k above 1: allowed, but said (stdout stays clean)
        warn(message)
    from phongcalc.api import solve_problem as answer

    outcome = answer(problem, precision)
    for message in getattr(outcome, "warnings", ())[len(problem.warnings):]:  # the engine's own
        warn(message)
    return outcome


def emit(outcomes, fmt: Format, out: Path | None = None, outputs=None) -> None:
    """Print the outcomes in ``fmt``, or write them to ``out`` (figures of a handout beside it)."""
    from phongcalc.answers.outcomes import Outcomes
    from phongcalc.printers.base import printer_for

    record = Outcomes(tuple(outcomes))
    if out is None:
        if fmt is Format.text:
            from phongcalc.printers.plainlayout import console_width

            width = console_width()  # a pipe or a file: plain text, rich's characters
            if width is not None:
                sys.stdout.write(printer_for("text", width=width).doprint(record))
                return
            from rich.console import Console

            Console(highlight=False).print(printer_for("text", terminal=True).doprint(record))
        else:
            sys.stdout.write(printer_for(fmt.value).doprint(record))
        return
    figures = {}
    if fmt in (Format.markdown, Format.latex):
        from phongcalc.printers.handout import write_figures

        figures = write_figures(outcomes, out, outputs)
    outputs.write_text(out, printer_for(fmt.value, figures=figures).doprint(record))

    said = f"wrote {out}" + "".join(f", {name}" for name in figures.values())
    print(one_line(said), file=sys.stderr)


def check_precision(precision: str) -> None:
    from phongcalc.model.arith import PRECISIONS, arith_for

    if precision in ("all", "float64", "exact"):  # no backend made: numpy, sympy stay out
        return
    try:
        arith_for(precision)
    except PhongError as exc:  # solve's and eval's --precision also take "all"
        raise fail(said(exc, {"precision choices": ", ".join((*PRECISIONS, "all"))})) from None


@app.command()
def solve(
    files: Annotated[
        list[Path],
        typer.Argument(
            help="Problem files (TOML); - reads one from standard input; a name that is no file "
            "(q08-point-p) is the bundled lecture problem (phongcalc list shows them).",
            metavar="FILE...",
            show_default=False,
            callback=problem_argument,
        ),
    ],
    format: FormatOption = Format.text,
    precision: PrecisionOption = "exact",
    plot: Annotated[
        Path | None,
        typer.Option(
            "--plot", metavar="FILE.png", help="Sweep problems: write a labelled figure (PNG) here."
        ),
    ] = None,
    csv: Annotated[
        Path | None,
        typer.Option(
            "--csv", metavar="FILE.csv", help="Sweep problems: write the samples as CSV here."
        ),
    ] = None,
    out: Annotated[
        Path | None,
        typer.Option(
            "--out",
            "-o",
            metavar="FILE",
            help="Write the output to this file instead of the terminal; a Markdown or LaTeX "
            "handout of a sweep or a sphere gets its figure (PNG) beside it.",
        ),
    ] = None,
    force: Annotated[
        bool,
        typer.Option("--force", help="Replace an existing --out/--plot/--csv file (not an input)."),
    ] = False,
) -> None:
    """Solve problem files step by step, as the lecture does.

    Exit status: 0 when solved (and every [expected] answer matches), 1 when a file's
    [expected] answer differs from the one computed, 2 when a file cannot be solved.

    Examples:

    \b
      phongcalc solve q08-point-p                      # a bundled lecture problem
      phongcalc solve my-problem.toml -f markdown      # a handout
      phongcalc solve - < my-problem.toml              # from standard input
      phongcalc solve q08-point-p -p float64           # with each value's rounding error
      phongcalc solve q09-grey-world-sweep --plot q9.png --csv q9.csv
    """
    from phongcalc.answers.outcomes import Failure
    from phongcalc.input.toml import load_problem
    from phongcalc.output import begin

    check_precision(precision)
    outputs = begin(force, reads=files)
    try:
        outputs.plan([p for p in (out, plot, csv) if p is not None])  # refused before solving
    except PhongError as exc:
        raise fail(exc) from None
    if precision == "all":  # one table of every precision (cli/bench.py)
        from phongcalc.cli.bench import show_all_precisions

        try:
            return show_all_precisions([load_problem(path) for path in files], format.value)
        except PhongError as exc:
            raise fail(exc) from None
    from phongcalc.progress import working  # a line on a terminal only, after 0.5 s

    outcomes, failed = [], False
    for path in files:
        try:
            with working(f"solving {path} ({precision})"):
                outcomes.append(solve_problem(load_problem(path), precision))
        except PhongError as exc:
            outcomes.append(Failure(str(path), said(exc)))
            failed = True
    shown = (
        outcomes
        if format is not Format.text
        else [o for o in outcomes if not isinstance(o, Failure)]
    )
    if shown:
        try:
            emit(shown, format, out, outputs)
        except PhongError as exc:
            raise fail(exc) from None
    if plot or csv:  # a sweep's figure and numbers (cli/render.py)
        try:
            write_sweep_outputs(outcomes, plot, csv, outputs)
        except PhongError as exc:
            raise fail(exc) from None
    for outcome in outcomes:
        if isinstance(outcome, Failure):
            fail(outcome.error)
    if failed:
        raise typer.Exit(2)
    if any(not all(getattr(o, "checks", {}).values()) for o in outcomes):
        raise typer.Exit(1)  # a file's [expected] answer differs ("✗ differs from the expected")


def write_sweep_outputs(outcomes, plot: Path | None, csv: Path | None, outputs=None) -> None:
    """``solve --plot/--csv``: the figure and the numbers of the one sweep among the outcomes."""
    from phongcalc.answers.sweep import SweepAnswer
    from phongcalc.output import current
    from phongcalc.pictures.plot import plot_sweep
    from phongcalc.printers.base import printer_for

    outputs = outputs or current()
    sweeps = [o for o in outcomes if isinstance(o, SweepAnswer)]
    flag = "--plot" if plot else "--csv"
    if len(sweeps) != 1:
        found = "no sweep problem" if not sweeps else f"{len(sweeps)} sweep problems"
        raise PhongError(f"{flag} needs exactly one sweep problem ([sweep]); got {found}.")
    if plot:
        if plot.suffix.lower() != ".png":  # matplotlib would fail on an unknown suffix
            raise PhongError(f'--plot "{plot}": the figure is a PNG; choose a file ending in .png.')
        outputs.write_with(plot, lambda tmp: plot_sweep(sweeps[0].run, tmp))
        print(f"wrote {one_line(str(plot))}", file=sys.stderr)
    if csv:
        outputs.write_text(csv, printer_for("csv").doprint(sweeps[0]))  # one row a sample
        print(f"wrote {one_line(str(csv))}", file=sys.stderr)
