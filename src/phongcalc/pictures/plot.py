"""Figures of a sweep: ``lines_*`` functions give the data, ``plot_*`` and ``chart_*`` draw it.

As in colour-science (``colour.plotting``), the data of a figure is computed apart from its drawing,
so a test, a CSV file, the terminal chart and the matplotlib figure all show the same numbers.
matplotlib is imported only inside :func:`plot_sweep`.
"""

from __future__ import annotations

import numpy as np

from phongcalc.errors import PhongError
from phongcalc.model.samples import SweepSamples, key_points
from phongcalc.printers.numbers import axis_text, general

TERMS = ("ambient", "diffuse", "specular", "total")
COLOURS = {"ambient": "#7f7f7f", "diffuse": "#1f77b4", "specular": "#d62728", "total": "#000000"}


def lines_sweep(run: SweepSamples) -> dict:
    """The curves of a sweep: each term's largest channel against x, and the marks.

    Returns ``{"x": x, "ambient": y, "diffuse": y, "specular": y, "total": y, "shown": y,
    "darkest": (x, y), "brightest": (x, y), "clamp": 1.0, "mirror": [x, ...], "xlabel": text}``;
    "total" is I before clamping, "shown" after it; "darkest" and "brightest" are the samples of
    least and greatest I (the sum of its channels, before clamping), on the total's curve.

    >>> from phongcalc.input.toml import load_problem
    >>> from phongcalc.model.samples import shade_sweep
    >>> lines = lines_sweep(shade_sweep(load_problem("problems/q09-grey-world-sweep.toml")))
    >>> lines["mirror"], round(float(lines["diffuse"][50]), 3)  # lecture Q9; under the light
    ([0.0], 0.7)
    """
    lines = {"x": run.x, "xlabel": run.axis or "distance along the sweep"}
    for name, term in zip(
        TERMS, (run.ambient, run.diffuse, run.specular, run.I_unclamped), strict=True
    ):
        lines[name] = term.max(axis=-1)
    lines["shown"] = run.I.max(axis=-1)
    # The darkest and the brightest sample, by the sum of the channels before clamping (as a
    # sphere's pixels are ranked), marked on the total's curve; ties go to the first sample.
    score = run.I_unclamped.sum(axis=-1)
    for name, k in (("darkest", int(np.argmin(score))), ("brightest", int(np.argmax(score)))):
        lines[name] = (float(run.x[k]), float(lines["total"][k]))
    lines["clamp"] = 1.0
    lines["mirror"] = [p.x for p in key_points(run) if p.name.startswith("mirror point")]
    return lines


def plot_sweep(run: SweepSamples, path, title: str | None = None) -> None:
    """A labelled figure of the sweep: the four terms, the clamp line, the mirror point."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from phongcalc.printers.escape import matplotlib_text

    lines = lines_sweep(run)
    figure = Figure(figsize=(8, 4.5), dpi=100, layout="constrained")
    axes = figure.subplots()
    for name in TERMS:
        label = "total I (before the clamp)" if name == "total" else name
        width = 2.2 if name == "total" else 1.6
        axes.plot(lines["x"], lines[name], color=COLOURS[name], lw=width, label=label)
    axes.plot(
        lines["x"],
        lines["shown"],
        color="#ff7f0e",
        lw=1.2,
        ls=(0, (4, 2)),
        label="total on screen (clamped)",
    )
    axes.axhline(lines["clamp"], color="#555555", ls="--", lw=1, label="clamp at 1")
    for name, marker, colour in (("darkest", "v", "#17becf"), ("brightest", "^", "#e377c2")):
        x, y = lines[name]
        axes.plot([x], [y], ls="none", marker=marker, ms=9, mec="black", mfc=colour, clip_on=False,
                  zorder=5,
                  label=f"{name} sample ({lines['xlabel'][:1] if run.axis else 's'} = "
                  f"{general(x)})")
    for x in lines["mirror"]:
        axes.axvline(x, color="#d62728", ls=":", lw=1)
        axes.annotate(
            "mirror point: R·V = 1" if run.problem.model == "phong" else "largest N·H",
            (x, 0.97),
            xycoords=("data", "axes fraction"),
            xytext=(6, -12),
            textcoords="offset points",
            color="#d62728",
        )
    axes.set_xlabel(lines["xlabel"])
    axes.set_ylabel("intensity (largest channel)")
    axes.set_title(matplotlib_text(title or run.problem.title))  # a "$" starts no mathtext
    axes.set_xlim(float(lines["x"][0]), float(lines["x"][-1]))
    axes.set_ylim(bottom=0)
    axes.grid(alpha=0.3)
    axes.legend(loc="upper right", fontsize="small", framealpha=0.95)
    try:
        figure.savefig(str(path))
    except OSError as exc:
        raise PhongError(f"{path}: cannot be written ({exc.strerror}); check the folder.") from None


def chart_sweep(run: SweepSamples, width: int = 64, height: int = 16):
    """The sweep as a terminal chart (rich Text): one coloured mark per term and column.

    Each column shows the largest value of the samples it holds; the dashed row is the clamp at 1,
    ``|`` marks the mirror point.
    """
    from rich.text import Text

    lines = lines_sweep(run)
    x = np.asarray(lines["x"], dtype=float)
    top = max(1.0, max(float(np.max(lines[name])) for name in TERMS)) * 1.05
    width = min(width, len(x))
    # Each column holds a run of samples and shows their largest value, so no narrow peak is lost.
    bins = np.array_split(np.arange(len(x)), width)
    grid = [[(" ", "")] * width for _ in range(height)]

    def row_of(value: float) -> int:
        return height - 1 - int(round(value / top * (height - 1)))

    clamp_row = row_of(1.0)
    for c in range(width):
        grid[clamp_row][c] = ("-", "dim")
    for x_mirror in lines["mirror"]:
        c = next((k for k, b in enumerate(bins) if x[b[0]] <= x_mirror <= x[b[-1]]), None)
        if c is None:
            c = int(
                np.argmin([min(abs(x[b[0]] - x_mirror), abs(x[b[-1]] - x_mirror)) for b in bins])
            )
        for r in range(height):
            grid[r][c] = ("|", "red dim")
    marks = {"ambient": ("a", "white"), "diffuse": ("d", "blue"), "specular": ("s", "red")}
    marks["total"] = ("I", "bold")
    for name in TERMS:
        values = [float(np.max(np.asarray(lines[name])[b])) for b in bins]
        for c, v in enumerate(values):
            grid[row_of(float(v))][c] = marks[name]
    text = Text()
    for r, row in enumerate(grid):
        level = (height - 1 - r) / (height - 1) * top
        labelled = r % 3 == 0 or r == clamp_row
        text.append(axis_text(level) + " ┤" if labelled else "      │", style="dim")
        for ch, style in row:
            text.append(ch, style=style)
        text.append("\n")
    left, right = general(x[0]), general(x[-1])
    text.append("      └" + "─" * width + "\n", style="dim")
    gap = max(1, width - len(left) - len(right))
    text.append(f"       {left}{' ' * gap}{right}   ({lines['xlabel']})\n", style="dim")
    text.append("       ")
    for name in TERMS:
        ch, style = marks[name]
        text.append(ch, style=style)
        text.append(f" {name}  ")
    text.append("- clamp at 1  ", style="dim")
    text.append("| mirror point", style="red")
    return text
