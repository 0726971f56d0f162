"""Handout files: the text of a derivation written to a file, with its figures beside it.

A Markdown or LaTeX handout of a sweep or a sphere references a figure by its file name; the
figure is written into the handout's folder, named after the handout (``week3.md`` →
``week3-1.png``), so the folder can be moved or published as it is.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from .errors import PhongError

FIGURE_SIZE = 256  # pixels a side of a sphere's figure


def write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically: a temporary file in the same folder, renamed."""
    write_bytes(path, text.encode("utf-8"))


def write_bytes(path: Path, data: bytes) -> None:
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise PhongError(f"{path}: the folder {folder} does not exist; create it first.")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=folder)
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.replace(tmp, path)
    except OSError as exc:
        raise PhongError(f"{path}: cannot be written ({exc.strerror}); check the folder.") from None


def write_figures(outcomes, out: Path) -> dict[int, str]:
    """Each sweep's plot and each sphere's picture beside ``out``; id(outcome) → file name."""
    from .scene import SphereAnswer, SweepAnswer

    figures: dict[int, str] = {}
    for outcome in outcomes:
        if not isinstance(outcome, (SweepAnswer, SphereAnswer)):
            continue
        name = f"{out.stem}-{len(figures) + 1}.png"
        path = out.parent / name
        if isinstance(outcome, SweepAnswer):
            from .plot import plot_sweep

            plot_sweep(outcome.run, path, title=outcome.problem.title)
        else:
            from .image import render_sphere, write_png

            write_png(render_sphere(outcome.problem, FIGURE_SIZE, "float32"), path)
        figures[id(outcome)] = name
    return figures
