"""``phongcalc demo``: a browser page that renders the problem's shader (three.js)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from phongcalc.cli.base import ProblemFile, app, fail, folder_named, whole_number
from phongcalc.errors import PhongError
from phongcalc.printers.escape import terminal


@app.command()
def demo(
    file: ProblemFile,
    out: Annotated[
        str,  # read as typed, then a Path (folder_named): "" is refused, not "."
        typer.Option("--out", "-o", metavar="FOLDER", help="Folder for index.html.",
                     callback=folder_named),
    ],
    three: Annotated[
        Path | None,
        typer.Option(
            "--three",
            metavar="DIR",
            help="A local copy of the three package (its build/ and examples/ folders, as in "
            "the three.js release zip or node_modules/three): its modules are copied next to "
            "the page, which then needs no network (serve the folder: --serve). Without it, "
            "three.js loads from a CDN, pinned and integrity-checked.",
        ),
    ] = None,
    offline: Annotated[
        bool,
        typer.Option(
            "--offline",
            help="A page that needs no network, no server and no three.js: the shaders drawn "
            "with plain WebGL 2 (open index.html as a file).",
        ),
    ] = False,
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
    """Write a browser page that renders the problem's shaders on a sphere and a teapot, with a
    switch between Phong shading (lit per pixel) and Gouraud shading (lit per vertex).

    Examples:

    \b
      phongcalc demo q08-point-p --out q08
      python3 -m http.server --bind 127.0.0.1 --directory q08 8000   # then open the page
      phongcalc demo q08-point-p --out q08 --offline   # no network: open q08/index.html
      phongcalc demo q08-point-p --out q08 --three three.js-r187   # a local copy of three.js
      phongcalc demo q08-point-p --out q08 --serve
    """
    from phongcalc.gpu.demo import THREE_VERSION, ThreeFolderError, demo_server, write_demo
    from phongcalc.input.toml import load_problem
    from phongcalc.output import begin

    if offline and three is not None:
        raise fail("--offline draws without three.js; drop --three or --offline.")
    try:
        problem = load_problem(file)
        outputs = begin(force, reads=[file])
        page = write_demo(problem, out, three, outputs, offline=offline)
    except ThreeFolderError as exc:
        raise fail(f"--three {exc}") from None  # the folder the flag gave
    except PhongError as exc:
        raise fail(exc) from None
    import shlex

    shown = terminal(shlex.quote(str(out)))
    typer.echo(f"wrote {terminal(str(page))}")
    if offline:
        typer.echo("drawn with plain WebGL 2: no network, no server, no three.js needed")
    elif three is None:
        typer.echo(f"three.js {THREE_VERSION}: from its CDN (online); --offline for no network")
    else:
        where = terminal(str(out / "three"))
        typer.echo(f"three.js: copied from {terminal(str(three))} into {where} (works offline)")
    if not serve and offline:
        typer.echo(f"open it:  {terminal(str(page.resolve().as_uri()))}  (or --serve)")
        return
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
