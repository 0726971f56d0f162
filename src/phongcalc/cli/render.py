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


class Shading(StrEnum):
    flat = "flat"
    gouraud = "gouraud"
    phong = "phong"
    all = "all"


LABELS = {"flat": "flat", "gouraud": "Gouraud", "phong": "Phong"}
MAX_BANDS = 512  # --tessellate: 4·512² ≈ 1M triangles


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
    shading: Annotated[
        Shading | None,
        typer.Option(
            "--shading",
            help="A mesh's shading: flat (one colour a face), gouraud (vertex colours "
            "interpolated), phong (normals interpolated; the default), or all three side by side.",
            show_default=False,
        ),
    ] = None,
    tessellate: Annotated[
        int | None,
        typer.Option(
            "--tessellate",
            metavar="N",
            help="Draw the sphere as a mesh of N bands of latitude and 2N of longitude "
            f"(2 to {MAX_BANDS}), to compare the shadings on it.",
            min=2,
            max=MAX_BANDS,
        ),
    ] = None,
    explain: Annotated[
        str | None,
        typer.Option(
            "--explain",
            metavar="ROW,COL",
            help="Print the derivation of the pixel at ROW,COL (row 0 at the top): its point, "
            "its normal, its shading. Pixels are counted at --size; without it, at the file's "
            "[sphere] size, where solve names its darkest and brightest pixels.",
        ),
    ] = None,
    marks: Annotated[
        bool,
        typer.Option(
            "--marks/--no-marks",
            help="Mark a sphere's darkest and brightest pixel in the PNG (a square around each).",
        ),
    ] = True,
    caption: Annotated[
        bool,
        typer.Option(
            "--caption",
            help="Write under the marked picture where the marks are and how many pixels tie "
            "(the PNG grows by the caption).",
        ),
    ] = False,
    force: Annotated[bool, typer.Option("--force", help=FORCE_HELP)] = False,
) -> None:
    """Render a sphere problem: every pixel shaded by the same engine as solve.

    Examples:

    \b
      phongcalc render s03-sphere-darkest                    # a preview in the terminal
      phongcalc render s03-sphere-darkest --out s03.png --size 256
      phongcalc render s03-sphere-darkest --mesh teapot.obj --out teapot.png
      phongcalc render s03-sphere-darkest --mesh teapot --shading all --out three.png
      phongcalc render s03-sphere-darkest --tessellate 8 --shading gouraud --explain 20,24
    """
    from phongcalc.input.flags import parse_background
    from phongcalc.input.sections import MAX_SIZE
    from phongcalc.output import begin
    from phongcalc.pictures.explain import parse_pixel
    from phongcalc.progress import working  # a line on a terminal only, after 0.5 s

    asked_size = size
    size = size or (512 if out else 48)
    if out is not None and out.suffix.lower() != ".png":  # the file is always a PNG
        raise fail(f'--out "{out}": render writes a PNG; choose a file ending in .png.')
    try:
        back = parse_background(background)
    except PhongError as exc:
        raise fail(exc) from None
    if size > MAX_SIZE:
        raise fail(f"--size {size} is too large; give at most {MAX_SIZE} pixels a side.")
    if mesh is not None and tessellate is not None:
        raise fail("--mesh and --tessellate both take the sphere's place; choose one.")
    if shading is not None and mesh is None and tessellate is None:
        raise fail("--shading shades a mesh; give --mesh FILE.obj, or --tessellate N for the "
                   "sphere as a mesh.")
    outputs = begin(force, reads=[file, mesh])
    try:
        if out is not None:
            outputs.plan([out])  # refused before the render, not after it
        problem = sphere_problem(file, gate_specular)
        if explain is not None and asked_size is None:  # solve's pixels: the [sphere] size
            size = problem.sphere.size
        pixel = None if explain is None else explain_flag(explain, parse_pixel, explain, size)
        with working(f"rendering {file} at {size}×{size}"):
            panels, modes, view, subject = pictures(problem, mesh, tessellate, shading, size,
                                                    precision.value, back)
            found = []
            if view is None and marks and out is not None:
                from phongcalc.pictures.figure import sphere_marks

                found = sphere_marks(problem, size, precision.value)
            records = [] if pixel is None else explain_flag(
                explain, explanations, problem, view, modes, subject, size, pixel, precision.value)
            if out is not None:
                outputs.write_with(out, lambda tmp: write_picture(tmp, panels, modes, found, back,
                                                                   caption))
    except PhongError as exc:
        raise fail(exc) from None
    if records:
        from rich.console import Console

        from phongcalc.printers.base import printer_for

        printer, console = printer_for("text", terminal=True), Console(highlight=False)
        for k, record in enumerate(records):
            if k:
                console.print()
            console.print(printer.doprint(record))
    if out is None and not records:
        import numpy as np

        gap = np.broadcast_to(np.asarray(back, dtype=np.float64), (size, 2, 3))
        joined = [part for k, rgb in enumerate(panels) for part in ((gap,) if k else ()) + (rgb,)]
        show_preview(np.concatenate(joined, axis=1))
    if out is not None:
        said = f"wrote {terminal(str(out))} ({size}×{size}"
        said += f", {' | '.join(LABELS[m] for m in modes)})" if len(modes) > 1 else ")"
        print(said + "".join(f"; {m.caption[2:]}" for m in found), file=sys.stderr)


def pictures(problem, mesh: Path | None, tessellate: int | None, shading, size: int,
             precision: str, background):
    """``(panels, modes, view, subject)``: the rgb image of each shading asked, the shadings,
    the mesh's view (None for the sphere itself) and what the picture shows."""
    if mesh is None and tessellate is None:
        from phongcalc.pictures.image import render_sphere

        return [render_sphere(problem, size, precision, background)], ["phong"], None, \
            "the sphere"
    from phongcalc.pictures.image import check_memory, compose
    from phongcalc.pictures.mesh import SHADINGS, mesh_view, shaded_colours, uv_sphere

    check_memory(problem, size, "render")
    if mesh is not None:
        from phongcalc.input.obj import read_obj

        shape, place, subject = read_obj(mesh), True, f"the mesh {mesh.name}"
    else:
        sphere = problem.sphere
        shape = uv_sphere([float(x) for x in sphere.center], float(sphere.radius), tessellate)
        place = False
        subject = (f"the sphere as a mesh of {tessellate} bands "
                   f"({len(shape.triangles)} triangles)")
    view = mesh_view(problem, shape, size, place)
    modes = list(SHADINGS) if shading is Shading.all else [(shading or Shading.phong).value]
    panels = [compose(view.mask, shaded_colours(view, m, precision), background) for m in modes]
    return panels, modes, view, subject


def explain_flag(text: str, function, *args):
    """``function(*args)``, its error worded for ``--explain``."""
    try:
        return function(*args)
    except PhongError as exc:
        raise PhongError(f'--explain "{text}": {exc}') from None


def explanations(problem, view, modes, subject: str, size: int, pixel, precision: str):
    """The pixel's explanation in each shading drawn."""
    from phongcalc.pictures.explain import explain_mesh_pixel, explain_sphere_pixel

    row, col = pixel
    if view is None:
        return [explain_sphere_pixel(problem, size, row, col, precision)]
    subject += f", in its {size}×{size} picture"
    return [explain_mesh_pixel(view, m, row, col, precision, subject) for m in modes]


def write_picture(path, panels, modes, marks, background, caption: bool) -> None:
    """One picture, its size² pixels (its marks drawn in), or a figure: panels labelled side by
    side, or the marked picture with its caption below."""
    from phongcalc.pictures.figure import draw_marks, write_figure

    if len(panels) == 1 and not (marks and caption):
        from phongcalc.pictures.image import write_png

        write_png(draw_marks(panels[0], marks) if marks else panels[0], path)
        return
    labels = [LABELS[m] for m in modes] if len(panels) > 1 else None
    write_figure(path, panels, labels, marks, background)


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
