"""Handout figures: a sweep's plot and a sphere's picture, written beside the handout.

A Markdown or LaTeX handout of a sweep or a sphere references a figure by its file name; the
figure is written into the handout's folder, named after the handout (``week3.md`` →
``week3-1.png``), so the folder can be moved or published as it is. Every file goes through the
output policy (:mod:`phongcalc.output`).
"""

from __future__ import annotations

import re
from pathlib import Path

FIGURE_SIZE = 256  # pixels a side of a sphere's figure


def figure_names(outcomes, out: Path) -> dict[int, Path]:
    """id(outcome) → the figure's path beside ``out``, for each sweep and sphere."""
    from phongcalc.answers.records import SphereAnswer, SweepAnswer

    pictures = [o for o in outcomes if isinstance(o, (SweepAnswer, SphereAnswer))]
    # The handout names its figure in Markdown and in \includegraphics: a name of letters,
    # digits and - _ . only reads the same in both ("week 3.md" → week-3-1.png; a name like
    # "a) <img …>.md" would otherwise end the link and put HTML into the page).
    stem = re.sub(r"[^A-Za-z0-9_.-]+", "-", out.stem).strip("-.") or "figure"
    return {id(o): out.parent / f"{stem}-{k}.png" for k, o in enumerate(pictures, start=1)}


def write_figures(outcomes, out: Path, outputs) -> dict[int, str]:
    """Each sweep's plot and each sphere's picture beside ``out``; id(outcome) → file name."""
    from phongcalc.answers.records import SweepAnswer

    paths = figure_names(outcomes, out)
    outputs.plan([*outputs.planned, *paths.values()])
    for outcome in outcomes:
        path = paths.get(id(outcome))
        if path is None:
            continue
        if isinstance(outcome, SweepAnswer):
            from phongcalc.pictures.plot import plot_sweep

            def save(tmp, run=outcome.run, title=outcome.problem.title):
                plot_sweep(run, tmp, title=title)
        else:
            from phongcalc.pictures.image import render_sphere, write_png

            def save(tmp, problem=outcome.problem):
                write_png(render_sphere(problem, FIGURE_SIZE, "float32"), tmp)

        outputs.write_with(path, save)
    return {key: path.name for key, path in paths.items()}
