"""``phongcalc solve``, ``eval`` and ``list``: the lecture's questions, step by step."""

from __future__ import annotations

import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from phongcalc.cli.base import app, fail, problem_argument, warn
from phongcalc.errors import PhongError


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
    from phongcalc.printers.escape import terminal

    said = f"wrote {out}" + "".join(f", {name}" for name in figures.values())
    print(terminal(said), file=sys.stderr)


def check_precision(precision: str) -> None:
    from phongcalc.model.arith import arith_for

    if precision in ("all", "float64", "exact"):  # no backend made: numpy, sympy stay out
        return
    try:
        arith_for(precision)
    except PhongError as exc:
        raise fail(str(exc)) from None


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
        raise fail(str(exc)) from None
    if precision == "all":  # one table of every precision (cli/bench.py)
        from phongcalc.cli.bench import show_all_precisions

        try:
            return show_all_precisions([load_problem(path) for path in files], format.value)
        except PhongError as exc:
            raise fail(str(exc)) from None
    from phongcalc.progress import working  # a line on a terminal only, after 0.5 s

    outcomes, failed = [], False
    for path in files:
        try:
            with working(f"solving {path} ({precision})"):
                outcomes.append(solve_problem(load_problem(path), precision))
        except PhongError as exc:
            outcomes.append(Failure(str(path), str(exc)))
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
            raise fail(str(exc)) from None
    if plot or csv:  # a sweep's figure and numbers (cli/render.py)
        from phongcalc.cli.render import write_sweep_outputs

        try:
            write_sweep_outputs(outcomes, plot, csv, outputs)
        except PhongError as exc:
            raise fail(str(exc)) from None
    for outcome in outcomes:
        if isinstance(outcome, Failure):
            fail(outcome.error)
    if failed:
        raise typer.Exit(2)
    if any(not all(getattr(o, "checks", {}).values()) for o in outcomes):
        raise typer.Exit(1)  # a file's [expected] answer differs ("✗ differs from the expected")


def option(flag: str, help: str, metavar: str = "R,G,B"):
    return typer.Option(flag, help=help, metavar=metavar)


@app.command("eval")
def eval_(
    I_a: Annotated[str, option("--I-a", "Ambient light I_a: r,g,b or one number for grey.")],
    k_a: Annotated[str, option("--k-a", "Ambient coefficient k_a: r,g,b or one number.")],
    k_d: Annotated[str, option("--k-d", "Diffuse coefficient k_d: r,g,b or one number.")],
    k_s: Annotated[str, option("--k-s", "Specular coefficient k_s: r,g,b or one number.")],
    n: Annotated[str, option("--n", "Shininess exponent n ≥ 0.", "N")],
    N: Annotated[str, option("--N", "Surface normal x,y,z (any nonzero length).", "X,Y,Z")],
    V: Annotated[str | None, option("--V", "Direction toward the eye x,y,z.", "X,Y,Z")] = None,
    P: Annotated[
        str | None, option("--P", "Surface point x,y,z (with --eye, position=).", "X,Y,Z")
    ] = None,
    eye: Annotated[
        str | None, option("--eye", "Eye position x,y,z (V = eye − P).", "X,Y,Z")
    ] = None,
    light: Annotated[
        list[str] | None,
        option(
            "--light",
            'A light, repeatable: "I_L=r,g,b L=x,y,z" or "I_L=… position=x,y,z"; '
            "also attenuation=a,b,c, spot_direction=…, spot_cutoff=…, spot_exponent=…, "
            "in_shadow=true.",
            "LIGHT",
        ),
    ] = None,
    model: Annotated[str, option("--model", "phong or blinn-phong.", "MODEL")] = "phong",
    gate_specular: Annotated[
        bool,
        typer.Option(
            "--gate-specular/--no-gate-specular", help="No specular where N̂·L̂ ≤ 0."
        ),
    ] = True,
    title: Annotated[str | None, option("--title", "A title for the output.", "TEXT")] = None,
    format: FormatOption = Format.text,
    precision: PrecisionOption = "exact",
) -> None:
    """Solve one point given entirely as flags (the same keys as a problem file).

    Examples:

    \b
      phongcalc eval --I-a 0.2 --k-a 1 --k-d 0.6 --k-s 0.4 --n 10 --N 0,0,1 --V 0,0,1 \\
          --light "I_L=1 L=0,1,1"
      phongcalc eval --I-a 0 --k-a 0 --k-d 1 --k-s 0 --n 1 --N 0,1,0 --P 0,0,0 --eye 0,2,2 \\
          --light "I_L=1,0.5,0 position=1,3,0" -f json
    """
    from phongcalc.input.toml import problem_from_flags

    check_precision(precision)
    flags = dict(
        I_a=I_a,
        k_a=k_a,
        k_d=k_d,
        k_s=k_s,
        n=n,
        N=N,
        V=V,
        P=P,
        eye=eye,
        lights=light,
        model=model,
        gate_specular=gate_specular,
        title=title,
    )
    if precision == "all":  # one table of every precision (cli/bench.py)
        from phongcalc.cli.bench import show_all_precisions

        try:
            return show_all_precisions([problem_from_flags(flags)], format.value)
        except PhongError as exc:
            raise fail(str(exc)) from None
    try:
        outcome = solve_problem(problem_from_flags(flags), precision)
    except PhongError as exc:
        raise fail(str(exc)) from None
    emit([outcome], format)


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
