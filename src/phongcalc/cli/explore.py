"""``phongcalc explore``: the scene as knobs, the derivation, the colour and the sphere, live."""

from __future__ import annotations

import sys
from typing import Annotated

import typer

from phongcalc.cli.base import app, fail
from phongcalc.errors import PhongError

INSTALL = "pip install 'phongcalc[explore]'"


@app.command()
def explore(
    problem: Annotated[
        str | None,
        typer.Argument(
            help="A problem file, or a bundled name as q08 (default: the lecture's first "
            "question).",
            show_default=False,
        ),
    ] = None,
) -> None:
    """Turn a problem's knobs and watch every step, the colour and the sphere follow.

    A terminal app (textual, the optional extra: pip install 'phongcalc[explore]'); F1 in it
    lists the keys.

    Examples:

    \b
      phongcalc explore                  # the lecture's first question
      phongcalc explore q08              # point P: raise n, turn the light, check an answer
      phongcalc explore my-scene.toml
    """
    try:
        import textual  # noqa: F401  (the optional extra; loaded only by this command)
    except ImportError:
        raise fail(
            f"explore: needs textual, which is not installed; install it with: {INSTALL}"
        ) from None
    from phongcalc.explore.model import Scene, resolve

    try:
        scene = Scene.open(resolve(problem))
    except PhongError as exc:
        raise fail(exc) from None
    if not (sys.stdin.isatty() and sys.stdout.isatty()):
        raise fail("explore: needs a terminal (stdin and stdout are not one); run it in one.")
    from phongcalc.explore.app import ExploreApp

    ExploreApp(scene).run()
