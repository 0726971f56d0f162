"""``phongcalc render``: a sphere problem (or a mesh in its place) as a picture."""

from __future__ import annotations

import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from phongcalc.cli.base import app, fail, mesh_option, problem_argument
from phongcalc.errors import PhongError
from phongcalc.printers.escape import terminal

FORCE_HELP = "Replace an existing output file (never one the command reads)."


class Precision(StrEnum):
    float32 = "float32"
    float64 = "float64"
    float16 = "float16"


@app.command()
def render(
    file: Annotated[
        Path,
        typer.Argument(
            help="A sphere problem file (TOML), - for standard input, or a bundled problem's name.",
            metavar="FILE",
            show_default=False,
            callback=problem_argument,
        ),
    ],
    out: Annotated[
        Path | None,
        typer.Option(
            "--out",
            "-o",
            metavar="FILE.png",
            help="Write a PNG here; without it, a preview in the terminal (characters with "
            "NO_COLOR).",
        ),
    ] = None,
    size: Annotated[
        int | None,
        typer.Option(
            "--size",
            metavar="PIXELS",
            help="Pixels a side (default 512 for --out, 48 for the preview).",
            min=1,
        ),
    ] = None,
    mesh: Annotated[
        Path | None,
        typer.Option(
            "--mesh",
            metavar="FILE.obj",
            help="A Wavefront OBJ to shade in the sphere's place, or a bundled mesh's name: "
            "teapot (Newell's Utah teapot) or torus.",
            callback=mesh_option,
        ),
    ] = None,
    precision: Annotated[
        Precision, typer.Option("--precision", "-p", help="Arithmetic of the batch path.")
    ] = Precision.float32,
    background: Annotated[
        str,
        typer.Option(
            "--background",
            metavar="R,G,B",
            help="Colour outside the sphere: r,g,b or one grey, 0 to 1.",
        ),
    ] = "0",
    gate_specular: Annotated[
        bool | None,
        typer.Option(
            "--gate-specular/--no-gate-specular",
            help="Override the file's specular gate (no highlight where N̂·L̂ ≤ 0).",
            show_default=False,
        ),
    ] = None,
    force: Annotated[bool, typer.Option("--force", help=FORCE_HELP)] = False,
) -> None:
    """Render a sphere problem: every pixel shaded by the same engine as solve.

    Examples:

    \b
      phongcalc render s03-sphere-darkest                    # a preview in the terminal
      phongcalc render s03-sphere-darkest --out s03.png --size 256
      phongcalc render s03-sphere-darkest --mesh teapot.obj --out teapot.png
    """
    from phongcalc.input.flags import parse_background
    from phongcalc.input.sections import MAX_SIZE
    from phongcalc.output import begin
    from phongcalc.pictures.image import write_png
    from phongcalc.progress import working  # a line on a terminal only, after 0.5 s

    size = size or (512 if out else 48)
    if out is not None and out.suffix.lower() != ".png":  # the file is always a PNG
        raise fail(f'--out "{out}": render writes a PNG; choose a file ending in .png.')
    try:
        back = parse_background(background)
    except PhongError as exc:
        raise fail(exc) from None
    if size > MAX_SIZE:
        raise fail(f"--size {size} is too large; give at most {MAX_SIZE} pixels a side.")
    outputs = begin(force, reads=[file, mesh])
    try:
        if out is not None:
            outputs.plan([out])  # refused before the render, not after it
        problem = sphere_problem(file, gate_specular)
        with working(f"rendering {file} at {size}×{size}"):
            rgb = picture(problem, mesh, size, precision.value, back)
            if out is not None:
                outputs.write_with(out, lambda tmp: write_png(rgb, tmp))
    except PhongError as exc:
        raise fail(exc) from None
    if out is None:
        show_preview(rgb)
    else:
        print(f"wrote {terminal(str(out))} ({size}×{size})", file=sys.stderr)


def sphere_problem(file: Path, gate_specular: bool | None):
    """The sphere problem of ``file``, its specular gate overridden where the flag says."""
    from phongcalc.input.toml import load_problem

    problem = load_problem(file)
    if problem.sphere is None:
        raise PhongError(
            f"{file}: has no [sphere]; render needs a sphere problem (add [sphere] center "
            "and radius)."
        )
    if gate_specular is None:
        return problem
    from dataclasses import replace

    return replace(problem, gate_specular=gate_specular)


def picture(problem, mesh: Path | None, size: int, precision: str, background):
    """The rgb image: the sphere, or the mesh in its place."""
    if mesh is None:
        from phongcalc.pictures.image import render_sphere

        return render_sphere(problem, size, precision, background)
    from phongcalc.input.obj import read_obj
    from phongcalc.pictures.mesh import render_mesh

    return render_mesh(problem, read_obj(mesh), size, precision, background)


def show_preview(rgb) -> None:
    """The image in the terminal: true colour, or characters where colour is off; no terminal
    (a pipe, a file) is an error rather than a picture of escape codes."""
    from rich.console import Console

    console = Console(highlight=False)
    if not console.is_terminal:
        raise fail("render: no terminal to draw a preview on; give --out FILE.png.")
    if console.no_color or console.color_system is None:  # NO_COLOR, TERM=dumb
        from phongcalc.pictures.image import preview_ramp

        console.print(preview_ramp(rgb), markup=False)
    else:
        from phongcalc.pictures.image import preview

        # True colour in a terminal (rich would fall back to 256 colours without COLORTERM).
        Console(highlight=False, color_system="truecolor").print(preview(rgb))
