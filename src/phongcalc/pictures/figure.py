"""A render as a PNG figure: panels side by side with their labels, and marked pixels.

A sphere's figure marks its darkest and brightest pixel (:func:`sphere_marks`, by the rule of
the sphere's answer, :func:`phongcalc.answers.sphere.representative`) with a hollow square of
the mark's colour around the pixel, the pixel itself left as drawn (:func:`draw_marks`), and,
asked for, says in a caption under the picture where each is and how many pixels tie.
``render --shading all`` puts the flat, Gouraud and Phong pictures side by side, each labelled
above. The picture's pixels are placed
unscaled (matplotlib's ``figimage``): pixel (row, col) of a panel is pixel (top + row,
left + col) of the file, :func:`panel_origin` says where each panel starts. The labels and the
caption are matplotlib's text.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from phongcalc.errors import PhongError
from phongcalc.pictures.image import levels
from phongcalc.printers.numbers import count_text
from phongcalc.problem import Problem

MARK_COLOURS = {"darkest": (0.0, 0.8, 1.0), "brightest": (1.0, 0.0, 1.0)}  # cyan, magenta
GAP = 8  # pixels between panels
LINE = 18  # pixels of one line of text (a label, a caption line)


@dataclass(frozen=True)
class Mark:
    """A pixel the figure marks: the darkest or the brightest, and how many pixels tie."""

    name: str
    row: int
    col: int
    ties: int

    @property
    def caption(self) -> str:
        tied = f", the most central of {count_text(self.ties)} that tie" if self.ties > 1 else ""
        return f"□ {self.name} pixel: row {self.row}, col {self.col}{tied}"


def mark_size(size: int) -> int:
    """The half-width of a mark's square: 3 pixels, more in a large picture."""
    return max(3, size // 64)


def sphere_marks(problem: Problem, size: int, precision: str) -> list[Mark]:
    """The darkest and the brightest pixel of the sphere's picture at ``size``², by the sum of
    the channels before clamping (the rule of ``solve``'s answer)."""
    from phongcalc.answers.sphere import representative, score_noise
    from phongcalc.pictures.image import colours_at, sphere_geometry

    mask, P, N, V, _, _ = sphere_geometry(problem, size)
    if not np.any(mask):
        return []
    I_unclamped = colours_at(problem, precision, P, N, V, unclamped=True)
    eps = float(np.finfo(np.float32 if precision == "float32" else np.float64).eps)
    if precision == "float16":
        eps = float(np.finfo(np.float16).eps)
    score = I_unclamped.sum(axis=-1)
    noise = score_noise(problem, N, V)
    rows, cols = np.nonzero(mask)
    marks = []
    for name in ("darkest", "brightest"):
        k, ties = representative(score, mask, P, problem.sphere, name == "darkest", eps, noise)
        marks.append(Mark(name, int(rows[k]), int(cols[k]), ties))
    return marks


def draw_marks(rgb: np.ndarray, marks: list[Mark]) -> np.ndarray:
    """A copy of the picture with a hollow square of each mark's colour around its pixel."""
    out = np.array(rgb, dtype=np.float64, copy=True)
    size = out.shape[0]
    m = mark_size(size)
    for mark in marks:
        colour = MARK_COLOURS[mark.name]
        r0, r1 = max(mark.row - m, 0), min(mark.row + m, out.shape[0] - 1)
        c0, c1 = max(mark.col - m, 0), min(mark.col + m, out.shape[1] - 1)
        for r in {mark.row - m, mark.row + m}:
            if 0 <= r < out.shape[0]:
                out[r, c0 : c1 + 1] = colour
        for c in {mark.col - m, mark.col + m}:
            if 0 <= c < out.shape[1]:
                out[r0 : r1 + 1, c] = colour
    return out


def panel_origin(k: int, size: int, labelled: bool) -> tuple[int, int]:
    """(top, left) pixel of panel k in the file."""
    return (LINE if labelled else 0), k * (size + GAP)


def write_figure(path, panels, labels=None, marks=(), background=(0, 0, 0)) -> None:
    """Write panels (rgb arrays of one size) side by side, each with its label above (or none),
    marked pixels drawn into the first and their caption below."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from phongcalc.printers.escape import matplotlib_text

    size = panels[0].shape[0]
    labelled = labels is not None
    width = len(panels) * size + (len(panels) - 1) * GAP
    caption = [mark.caption for mark in marks]
    if caption:
        width = max(width, 12 + 7 * max(len(line) for line in caption))  # room for its words
    height = (LINE if labelled else 0) + size + LINE * len(caption) + (4 if caption else 0)
    back = np.clip(np.asarray(background, dtype=np.float64), 0, 1)
    ink = "white" if float(back @ np.array([0.2126, 0.7152, 0.0722])) < 0.5 else "black"
    figure = Figure(figsize=(width / 100, height / 100), dpi=100, facecolor=tuple(back))
    for k, rgb in enumerate(panels):
        if k == 0 and marks:
            rgb = draw_marks(rgb, list(marks))
        top, left = panel_origin(k, size, labelled)
        # figimage counts from the bottom left; origin="upper" keeps row 0 at the top.
        figure.figimage(levels(rgb), xo=left, yo=height - top - size, origin="upper")
        if labelled:
            figure.text((left + size / 2) / width, 1 - (LINE / 2) / height,
                        matplotlib_text(labels[k]), ha="center", va="center", color=ink,
                        fontsize=10)
    for i, (line, mark) in enumerate(zip(caption, marks, strict=True)):
        y = height - (LINE if labelled else 0) - size - LINE * (i + 0.5) - 2
        figure.text(4 / width, y / height, matplotlib_text(line), ha="left", va="center",
                    color=MARK_COLOURS[mark.name], fontsize=9)
    try:
        figure.savefig(str(path), dpi=100, facecolor=figure.get_facecolor())
    except OSError as exc:
        raise PhongError(f"{path}: cannot be written ({exc.strerror}); check the folder.") from None
