"""``phongcalc check``: homework answers checked, mistakes named, a class graded."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from phongcalc.cli.base import app, fail, problem_argument
from phongcalc.errors import PhongError
from phongcalc.printers.base import printer_for
from phongcalc.printers.escape import terminal

# What each option's value looks like, for the help (an option not named here reads TEXT).
METAVARS = {
    **dict.fromkeys(["--N-hat", "--V-hat", "--L-hat", "--R-hat", "--H-hat"], "X,Y,Z"),
    **dict.fromkeys(["--answer", "--ambient", "--diffuse", "--specular", "--vertex-colour"],
                    "R,G,B"),
    **dict.fromkeys(["--N-dot-L", "--R-dot-V", "--N-dot-H", "--spec-factor"], "NUMBER"),
    **{"--tolerance": "NUMBER", "--light": "K", "--answers": "FILE.csv", "--out": "FILE"},
    "--vertex": "0|1|2",
    **{"--count": "COUNT", "--seed": "SEED", "--format": "FORMAT", "--roster": "FILE"},
    "--duplicates": "last|first|error",
}


def opt(flag: str, help: str):
    return typer.Option(flag, help=help, metavar=METAVARS.get(flag))


FILE_ARGUMENT = dict(metavar="FILE", show_default=False, callback=problem_argument)


# Options for intermediate answers: flag -> step key (the JSON names).
STEP_FLAGS = {
    "N_hat": "--N-hat",
    "V_hat": "--V-hat",
    "ambient": "--ambient",
    "L_hat": "--L-hat",
    "N_dot_L": "--N-dot-L",
    "diffuse": "--diffuse",
    "R_hat": "--R-hat",
    "H_hat": "--H-hat",
    "R_dot_V": "--R-dot-V",
    "N_dot_H": "--N-dot-H",
    "spec_factor": "--spec-factor",
    "specular": "--specular",
    "vertex_I": "--vertex-colour",
}


def console():
    from rich.console import Console

    return Console(highlight=False, soft_wrap=True)


@app.command()
def check(
    file: Annotated[
        Path,
        typer.Argument(
            help="The problem file (TOML), - for standard input, a bundled problem's name, or "
            "with --answers a class's answer key (STEM-key.csv or .json from generate).",
            **FILE_ARGUMENT,
        ),
    ],
    answer: Annotated[
        str | None, opt("--answer", "The final colour I: r,g,b, or one number (every lit channel).")
    ] = None,
    unclamped: Annotated[
        bool, opt("--unclamped", "--answer is the sum before the clamp to [0, 1].")
    ] = False,
    N_hat: Annotated[str | None, opt("--N-hat", "Your N̂: x,y,z.")] = None,
    V_hat: Annotated[str | None, opt("--V-hat", "Your V̂: x,y,z.")] = None,
    ambient: Annotated[str | None, opt("--ambient", "Your ambient term I_a·k_a.")] = None,
    L_hat: Annotated[str | None, opt("--L-hat", "Your L̂ (of --light): x,y,z.")] = None,
    N_dot_L: Annotated[str | None, opt("--N-dot-L", "Your N̂·L̂ (before max(0, ·)).")] = None,
    diffuse: Annotated[str | None, opt("--diffuse", "Your diffuse term (of --light).")] = None,
    R_hat: Annotated[str | None, opt("--R-hat", "Your R̂: x,y,z.")] = None,
    H_hat: Annotated[str | None, opt("--H-hat", "Your Ĥ (Blinn-Phong): x,y,z.")] = None,
    R_dot_V: Annotated[str | None, opt("--R-dot-V", "Your R̂·V̂ (before max(0, ·)).")] = None,
    N_dot_H: Annotated[str | None, opt("--N-dot-H", "Your N̂·Ĥ (Blinn-Phong).")] = None,
    spec_factor: Annotated[str | None, opt("--spec-factor", "Your max(0, R̂·V̂)^n.")] = None,
    specular: Annotated[str | None, opt("--specular", "Your specular term (of --light).")] = None,
    vertex_colour: Annotated[
        str | None, opt("--vertex-colour", "Gouraud: your unclamped colour at --vertex.")
    ] = None,
    light: Annotated[int, opt("--light", "The light the per-light answers are for (1, 2, …).")] = 1,
    vertex: Annotated[
        int | None,
        opt("--vertex", "Gouraud shading: the vertex your steps are for (0, 1, 2: p0, p1, p2); "
            "with --answers, of each row without a vertex column."),
    ] = None,
    tolerance: Annotated[
        str | None,  # read here, not by typer: its messages quote the text as typed
        opt(
            "--tolerance",
            "Allowed error; default: the file's [expected] tolerance, else half a unit in the "
            "last digit you gave.",
        ),
    ] = None,
    answers: Annotated[
        Path | None, opt("--answers", "A class's CSV (id, answer per row): grade every row.")
    ] = None,
    out: Annotated[
        Path | None, opt("--out", "With --answers: write the report (.csv or .json).")
    ] = None,
    duplicates: Annotated[
        str | None,
        opt(
            "--duplicates",
            "With --answers, a student id on several rows: grade the last row (a resubmission "
            "counts; the default), the first, or none (error).",
        ),
    ] = None,
    force: Annotated[bool, opt("--force", "Replace an existing --out report (never an input).")] = (
        False
    ),
    format: Annotated[
        str, opt("--format", "One answer's report: text or json (--answers: use --out).")
    ] = "text",
) -> None:
    """Check homework answers; name the first wrong step and the mistake that explains it.

    Exit status: 0 when right, 1 when wrong, 2 for bad input. With --answers: 0 when every
    row was read and every student is right, 1 otherwise (someone wrong, a row unreadable or
    not checked, a repeated id with --duplicates error), 2 when no row can be checked.

    Examples:

    \b
      phongcalc check q08-point-p --answer 1,1,0
      phongcalc check q08-point-p --N-dot-L 0.7 --answer 0.98,0.98,0
      phongcalc check q08-point-p --answer 1.04 --unclamped --format json
      phongcalc check gouraud.toml --vertex 1 --N-dot-L 0.41 --vertex-colour 0.3,0.1,0.1
      phongcalc check q08-point-p --answers class.csv --out report.csv
      phongcalc check week3/q08-point-p-key.csv --answers class.csv
    """
    from phongcalc.input.toml import load_problem

    if tolerance is not None:
        tolerance = tolerance_value(tolerance)
    if light < 1:
        raise fail(f"--light {light} must be 1 or more; lights are counted from 1.")
    if out is not None and answers is None:
        raise fail("--out writes the report of --answers; give --answers class.csv too.")
    if out is not None and out.suffix.lower() not in (".csv", ".json"):
        raise fail(f'--out "{out}": choose a file ending in .csv or .json.')
    if format not in REPORTS:
        raise fail(f'--format "{format}" is not supported; choose one of {", ".join(REPORTS)}.')
    if format != "text" and answers is not None:
        raise fail("--format is for one answer; with --answers write --out report.json.")
    from phongcalc.homework.spreadsheet import DUPLICATES

    if duplicates is not None and answers is None:
        raise fail("--duplicates says which row of a repeated id counts in --answers; give "
                   "--answers class.csv too.")
    duplicates = duplicates or DUPLICATES[0]
    if duplicates not in DUPLICATES:
        raise fail(f'--duplicates "{terminal(duplicates)}" is not a choice; choose '
                   f'{", ".join(DUPLICATES)}.')
    key = "I_unclamped" if unclamped else "I"
    steps = dict(
        N_hat=N_hat, V_hat=V_hat, ambient=ambient, L_hat=L_hat, N_dot_L=N_dot_L,
        diffuse=diffuse, R_hat=R_hat, H_hat=H_hat, R_dot_V=R_dot_V, N_dot_H=N_dot_H,
        spec_factor=spec_factor, specular=specular, vertex_I=vertex_colour,
    )
    if answers is not None:
        class_flags_error(steps, answer, light)
    from phongcalc.output import begin

    outputs = begin(force, reads=[file, answers])
    if file.suffix.lower() in (".csv", ".json"):  # a class's answer key
        if answers is None:
            raise fail(f"{file} is an answer key; grade a class with --answers class.csv.")
        try:
            if out is not None:
                outputs.plan([out])
        except PhongError as exc:
            raise fail(exc) from None
        return grade_file(None, answers, key, tolerance, out, key_file=file,
                          duplicates=duplicates, vertex=vertex)
    try:
        if out is not None:
            outputs.plan([out])  # refused before grading, not after (never over --answers)
        problem = load_problem(file)
        if light > max(1, len(problem.lights)):
            raise fail(f"--light {light}: {file} has {len(problem.lights)} light(s); choose one.")
        if answers is not None:
            return grade_file(problem, answers, key, tolerance, out, duplicates=duplicates,
                              vertex=vertex)
        from phongcalc.homework.check import check_answers

        places = STEP_FLAGS | {"answer": "--answer", "vertex": "--vertex"}
        verdict = check_answers(problem, problem.path, steps, places, answer, key, tolerance,
                                light - 1, vertex)
    except PhongError as exc:
        raise fail(exc) from None
    show(printer_for(format).doprint(verdict))
    raise typer.Exit(verdict.exit_status)


def show(output) -> None:
    """A printer's output on stdout: a string as it is; text's parts (rich renderables and
    strings) in order."""
    if isinstance(output, str):
        sys.stdout.write(output)
        return
    con = console()
    for part in output:
        if isinstance(part, str):
            sys.stdout.write(part)
        else:
            con.print(part)


def tolerance_value(text: str) -> float:
    """``--tolerance``'s text as a float above 0; a one-line error quotes it as typed
    (``1e-400`` is no 0, ``1e400`` no inf)."""
    from decimal import Decimal, InvalidOperation

    fix = "give a tolerance, as 0.005."
    shown = text.strip() or '""'
    try:
        value = Decimal(shown)
    except InvalidOperation:
        raise fail(f"--tolerance {shown} is not a number; {fix}") from None
    if not value.is_finite():
        raise fail(f"--tolerance {shown} is not a finite number; {fix}")
    if value <= 0:
        raise fail(f"--tolerance {shown} must be above 0; {fix}")
    if not Decimal("1e-300") <= value <= Decimal("1e300"):  # beyond, float64 makes it 0 or inf
        raise fail(f"--tolerance {shown} is out of range; give one from 1e-300 to 1e300, as 0.005.")
    return float(value)


def class_flags_error(steps: dict, answer: str | None, light: int) -> None:
    """One line where a flag of one student's check is given with --answers (it was dropped
    silently): a class's answers and steps are the CSV's columns."""
    given = [STEP_FLAGS[k] for k, text in steps.items() if text is not None]
    if answer is not None:
        raise fail("--answer and --answers do not go together; give one of them.")
    if given:
        raise fail(f"{', '.join(given)} with --answers: give the class's steps as columns of "
                   f"the CSV (a header row naming them, as id,N_dot_L,answer), not as flags.")
    if light != 1:
        raise fail(f"--light {light} with --answers: name a light's steps in the CSV's header, "
                   "as N_dot_L_light2, not with --light.")


def grade_file(
    problem, answers: Path, key: str, tolerance, out: Path | None, key_file: Path | None = None,
    duplicates: str = "last", vertex: int | None = None,
) -> None:
    """Grade a class: the table and summary on stdout, every unreadable row (and every row
    none of whose values can be checked) on stderr, the report in ``out`` (CSV or JSON)."""
    from rich.text import Text

    from phongcalc.homework.grade import grade_class, not_checked_lines
    from phongcalc.progress import working  # a line on a terminal only, after 0.5 s

    try:
        with working(f"grading {answers}"):
            report = grade_class(answers, key, tolerance, problem, key_file, duplicates,
                                 vertex, "--vertex")
    except PhongError as exc:
        raise fail(exc) from None
    show(printer_for("text", width=max(20, console().width)).doprint(report))
    errors = [(u.line, u.message) for u in report.unread
              if u.kind != "duplicate" or report.duplicates == "error"]
    errors = [m for _, m in sorted(errors + not_checked_lines(report.graded, str(answers)),
                                   key=lambda e: e[0])]
    for message in errors[:20]:
        fail(message)
    if len(errors) > 20:
        fail(f"… and {len(errors) - 20} more rows not read or not checked (see the table).")
    if out is not None:
        body = printer_for("json" if out.suffix.lower() == ".json" else "csv").doprint(report)
        from phongcalc.output import current

        try:
            current().write_text(out, body)
        except PhongError as exc:
            raise fail(exc) from None
        console().print(Text(f"Wrote {terminal(str(out))}.", style="dim"))
    raise typer.Exit(report.exit_status)


REPORTS = ("text", "json")
