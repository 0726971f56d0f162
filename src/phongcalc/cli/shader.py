"""``phongcalc shader``: the problem's model as GLSL ES 3.00 shaders (or their JSON)."""

from __future__ import annotations

import sys
from enum import StrEnum
from typing import Annotated

import typer

from phongcalc.cli.base import ProblemFile, app, fail, load
from phongcalc.errors import PhongError


class Effect(StrEnum):
    model = "model"
    n_dot_l = "n-dot-l"


class ShaderFormat(StrEnum):
    glsl = "glsl"
    json = "json"



@app.command()
def shader(
    file: ProblemFile,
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
        raise fail(exc) from None
    sys.stdout.write(LISTINGS[format.value](program))
