"""``phongcalc demo``: a browser page that renders the problem's shader (three.js)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from phongcalc.cli.base import ProblemFile, app, fail, whole_number
from phongcalc.errors import PhongError
from phongcalc.printers.escape import terminal


@app.command()
def demo(
    file: ProblemFile,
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
    from phongcalc.gpu.demo import THREE_VERSION, NotThreeError, demo_server, write_demo
    from phongcalc.input.toml import load_problem
    from phongcalc.output import begin

    try:
        problem = load_problem(file)
        outputs = begin(force, reads=[file])
        page = write_demo(problem, out, three, outputs)
    except NotThreeError as exc:
        raise fail(f"--three {exc}") from None  # the folder the flag gave
    except PhongError as exc:
        raise fail(exc) from None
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
