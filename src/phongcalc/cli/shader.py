"""``phongcalc shader`` (and ``compare``): the problem's model as GLSL, and its conventions."""

from __future__ import annotations

import os
import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from phongcalc.cli.base import app, fail, problem_argument
from phongcalc.errors import PhongError
from phongcalc.printers.escape import json_text, terminal

FileArgument = Annotated[
    Path,
    typer.Argument(
        help="A problem file (TOML), - for standard input, or a bundled problem's name.",
        metavar="FILE",
        show_default=False,
        callback=problem_argument,
    ),
]


class Effect(StrEnum):
    model = "model"
    n_dot_l = "n-dot-l"


class ShaderFormat(StrEnum):
    glsl = "glsl"
    json = "json"


class CompareFormat(StrEnum):
    text = "text"
    json = "json"


def load(path: Path):
    from phongcalc.input.toml import load_problem

    try:
        return load_problem(path)
    except PhongError as exc:
        raise fail(str(exc)) from None


@app.command()
def shader(
    file: FileArgument,
    effect: Annotated[
        Effect,
        typer.Option("--effect", "-e", help="model: the problem's; n-dot-l: the grey N·L."),
    ] = Effect.model,
    format: Annotated[
        ShaderFormat,
        typer.Option("--format", "-f", help="glsl: both shaders; json: with uniforms."),
    ] = ShaderFormat.glsl,
) -> None:
    """Print a GLSL ES 3.00 vertex and fragment shader (three.js conventions) for a problem.

    Examples:

    \b
      phongcalc shader q08-point-p
      phongcalc shader q08-point-p --format json      # with the uniforms' values
      phongcalc shader q08-point-p --effect n-dot-l   # the lecture's grey N·L shader
    """
    from phongcalc.gpu.glsl import LISTINGS, shader_program

    problem = load(file)
    if effect is Effect.n_dot_l and not problem.lights:  # the library's words name no flag
        raise fail(f"{problem.path}: --effect n-dot-l needs a light; add a [[lights]] table.")
    try:
        program = shader_program(problem, effect.value)
    except PhongError as exc:
        raise fail(str(exc)) from None
    sys.stdout.write(LISTINGS[format.value](program))


@app.command()
def compare(
    file: FileArgument,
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
    from phongcalc.answers.compare import compare as compare_conventions
    from phongcalc.answers.compare import compare_text
    from phongcalc.cli.base import warn

    problem = load(file)
    for message in problem.warnings:  # a back face, k above 1: on stderr, as solve says them
        warn(message)
    try:
        rows = compare_conventions(problem)
    except PhongError as exc:
        raise fail(str(exc)) from None
    if format is CompareFormat.json:
        import json

        data = {
            "file": str(file),
            "title": problem.title,
            "conventions": [r.to_dict() for r in rows],
            "warnings": list(problem.warnings),
        }
        sys.stdout.write(json_text(json.dumps(data, indent=2, ensure_ascii=False)) + "\n")
    else:
        said = "".join(f"Warning: {message}\n" for message in problem.warnings)
        sys.stdout.write(terminal(compare_text(problem, rows, terminal_width()) + said))


def terminal_width() -> int | None:
    """The columns to fit: the terminal's (or $COLUMNS); None on a pipe, which gets whole rows."""
    if not sys.stdout.isatty() and "COLUMNS" not in os.environ:
        return None
    import shutil

    return shutil.get_terminal_size().columns
