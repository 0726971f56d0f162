"""``phongcalc shader``: the problem's model as GLSL ES 3.00 shaders (or their JSON)."""

from __future__ import annotations

import sys
from enum import StrEnum
from typing import Annotated

import typer

from phongcalc.cli.base import ProblemFile, app, fail, folder_named, load
from phongcalc.errors import PhongError
from phongcalc.printers.escape import terminal


class Effect(StrEnum):
    model = "model"
    n_dot_l = "n-dot-l"


class ShaderFormat(StrEnum):
    glsl = "glsl"
    json = "json"


class Shading(StrEnum):
    phong = "phong"
    gouraud = "gouraud"


@app.command()
def shader(
    file: ProblemFile,
    effect: Annotated[
        Effect,
        typer.Option("--effect", "-e", help="model: the problem's; n-dot-l: the grey N·L."),
    ] = Effect.model,
    shading: Annotated[
        Shading,
        typer.Option(
            "--shading",
            help="phong: light each pixel (the fragment shader); gouraud: light each vertex and "
            "interpolate the colour.",
        ),
    ] = Shading.phong,
    format: Annotated[
        ShaderFormat,
        typer.Option("--format", "-f", help="glsl: both shaders; json: with uniforms."),
    ] = ShaderFormat.glsl,
    out: Annotated[
        str | None,  # read as typed, then a Path (folder_named): "" is refused, not "."
        typer.Option(
            "--out",
            "-o",
            metavar="FOLDER",
            callback=folder_named,
            help="Write the shaders as files there (phong.vert and phong.frag, or gouraud.*) "
            "instead of printing them.",
        ),
    ] = None,
    force: Annotated[
        bool, typer.Option("--force", help="Replace existing shader files in --out.")
    ] = False,
) -> None:
    """Print a GLSL ES 3.00 vertex and fragment shader (three.js conventions) for a problem.

    Examples:

    \b
      phongcalc shader q08-point-p
      phongcalc shader q08-point-p --out shaders      # shaders/phong.vert, shaders/phong.frag
      phongcalc shader q08-point-p --shading gouraud  # lit per vertex, colour interpolated
      phongcalc shader q08-point-p --format json      # with the uniforms' values
      phongcalc shader q08-point-p --effect n-dot-l   # the lecture's grey N·L shader
    """
    from phongcalc.gpu.glsl import LISTINGS, shader_files, shader_program

    if out is not None and format is ShaderFormat.json:
        raise fail("--out writes GLSL files; drop --format json, or --out to print the JSON.")
    problem = load(file)
    if effect is Effect.n_dot_l and not problem.lights:  # the library's words name no flag
        raise fail(f"{problem.path}: --effect n-dot-l needs a light; add a [[lights]] table.")
    try:
        program = shader_program(problem, effect.value, shading.value)
    except PhongError as exc:
        raise fail(exc) from None
    if out is None:
        sys.stdout.write(LISTINGS[format.value](program))
        return
    from phongcalc.output import begin

    try:
        outputs = begin(force, reads=[file])
        files = shader_files(program)
        outputs.plan([out / name for name in files], folder=out)
        folder = outputs.folder(out)
        written = [
            outputs.write_text(folder / name, text, folder=folder) for name, text in files.items()
        ]
    except PhongError as exc:
        raise fail(exc) from None
    for path in written:
        typer.echo(f"wrote {terminal(str(path))}")
