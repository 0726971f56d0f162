"""``phongcalc shader`` and ``demo``: from the calculator to the GPU."""

from __future__ import annotations

import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from phongcalc.cli.base import app, fail, problem_argument, whole_number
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
    from phongcalc.gpu.shader import shader_program

    problem = load(file)
    try:
        program = shader_program(problem, effect.value)
    except PhongError as exc:
        raise fail(str(exc)) from None
    if format is ShaderFormat.json:
        sys.stdout.write(json_text(program.to_json()) + "\n")
        return
    import json

    values = "\n".join(f"//   {k} = {json.dumps(v)}" for k, v in program.uniforms.items())
    sys.stdout.write(
        "// ---- vertex shader ----\n"
        + program.vertex
        + "\n// ---- fragment shader ----\n"
        + program.fragment
        + ("\n// ---- uniform values (view coordinates) ----\n" + values + "\n" if values else "")
    )


@app.command()
def demo(
    file: FileArgument,
    out: Annotated[
        Path, typer.Option("--out", "-o", metavar="FOLDER", help="Folder for index.html.")
    ],
    three: Annotated[
        Path | None,
        typer.Option(
            "--three",
            metavar="DIR",
            help="A local copy of the three package (as demo/node_modules/three): its modules "
            "are copied next to the page, which then works offline. Without it, three.js "
            "loads from a CDN, pinned and integrity-checked.",
        ),
    ] = None,
    force: Annotated[
        bool, typer.Option("--force", help="Replace an existing index.html and three.js copy.")
    ] = False,
    serve: Annotated[
        bool, typer.Option("--serve", help="Then serve the folder on 127.0.0.1 until Ctrl-C.")
    ] = False,
    port: Annotated[
        int,
        typer.Option(
            "--port",
            metavar="PORT",
            help="Port of --serve, 0 to 65535 (0: any free one).",
            callback=whole_number("--port", 0, 65535, "a port"),
        ),
    ] = 8000,
) -> None:
    """Write a browser page that renders the problem's shader on a sphere and a teapot.

    Examples:

    \b
      phongcalc demo q08-point-p --out q08
      python3 -m http.server --bind 127.0.0.1 --directory q08 8000   # then open the page
      phongcalc demo q08-point-p --out q08 --three demo/node_modules/three   # offline
      phongcalc demo q08-point-p --out q08 --serve
    """
    from phongcalc.gpu.shader import THREE_VERSION, demo_server, write_demo
    from phongcalc.output import begin

    problem = load(file)
    outputs = begin(force, reads=[file])
    try:
        page = write_demo(problem, out, three, outputs)
    except PhongError as exc:
        raise fail(str(exc)) from None
    import shlex

    shown = terminal(shlex.quote(str(out)))
    typer.echo(f"wrote {terminal(str(page))}")
    if three is None:
        typer.echo(f"three.js {THREE_VERSION}: from its CDN (online); --three DIR for offline")
    else:
        where = terminal(str(out / "three"))
        typer.echo(f"three.js: copied from {terminal(str(three))} into {where} (works offline)")
    if not serve:
        typer.echo(
            f"serve it:  python3 -m http.server --bind 127.0.0.1 --directory {shown} {port}   "
            f"then open  http://127.0.0.1:{port}/index.html"
        )
        return
    try:
        server = demo_server(out, port)
    except OSError as exc:
        raise fail(
            f"--port {port}: cannot serve on 127.0.0.1 ({exc.strerror}); give another port, or 0."
        ) from None
    typer.echo(
        f"serving {shown} at  http://127.0.0.1:{server.server_address[1]}/index.html  "
        "(this machine only; Ctrl-C stops it)"
    )
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        typer.echo("stopped the server.")
    finally:
        server.server_close()
