"""Handout figures: a sweep's plot and a sphere's picture, written beside the handout.

A Markdown or LaTeX handout of a sweep or a sphere references a figure by its file name; the
figure is written into the handout's folder, named after the handout (``week3.md`` →
``week3-1.png``), so the folder can be moved or published as it is. Every file goes through the
output policy (:mod:`phongcalc.output`).
"""

from __future__ import annotations

import re
from pathlib import Path

from phongcalc.printers.numbers import DIGITS, general, triple_text
from phongcalc.printers.shown import to_digits

FIGURE_SIZE = 256  # pixels a side of a sphere's figure


def figure_names(outcomes, out: Path) -> dict[int, Path]:
    """id(outcome) → the figure's path beside ``out``, for each sweep and sphere."""
    from phongcalc.answers.sphere import SphereAnswer
    from phongcalc.answers.sweep import SweepAnswer

    pictures = [o for o in outcomes if isinstance(o, (SweepAnswer, SphereAnswer))]
    # The handout names its figure in Markdown and in \includegraphics: a name of letters,
    # digits and - _ . only reads the same in both ("week 3.md" → week-3-1.png; a name like
    # "a) <img …>.md" would otherwise end the link and put HTML into the page).
    stem = re.sub(r"[^A-Za-z0-9_.-]+", "-", out.stem).strip("-.") or "figure"
    return {id(o): out.parent / f"{stem}-{k}.png" for k, o in enumerate(pictures, start=1)}


def write_figures(outcomes, out: Path, outputs) -> dict[int, str]:
    """Each sweep's plot and each sphere's picture beside ``out``; id(outcome) → file name."""
    from phongcalc.answers.sweep import SweepAnswer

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


# The words of a handout around its numbers: shared by the Markdown and LaTeX printers ----------
def scene_lines(answer) -> list[str]:
    """A sweep's or a sphere's scene in words: what moves or is drawn, the lights, the eye."""
    p = answer.problem
    if p.sweep is not None:
        sweep = p.sweep
        first = (
            f"The point moves from {triple_text(sweep.start)} to {triple_text(sweep.stop)} in "
            f"{sweep.steps} samples; N = {triple_text(p.N)} stays fixed."
        )
    else:
        sphere = p.sphere
        first = (
            f"A sphere of radius {general(float(sphere.radius))} around "
            f"{triple_text(sphere.center)}, rendered {answer.size}×{answer.size}, {view(p)}; "
            "row 0 is the top."
        )
    return [first, *scene_description(p)]


def view(p) -> str:
    return "orthographic along −V" if p.eye is None else "perspective from the eye"


def scene_description(p) -> list[str]:
    """The lights and the eye, in words, for a handout."""
    lines = []
    for i, light in enumerate(p.lights):
        where = (
            f"toward L = {triple_text(light.L)}"
            if light.position is None
            else f"at {triple_text(light.position)}"
        )
        extra = []
        if light.attenuation is not None:
            extra.append("attenuation (a, b, c) = " + triple_text(light.attenuation))
        if light.spot_direction is not None:
            extra.append(
                f"a spotlight along D = {triple_text(light.spot_direction)}, cutoff "
                f"{general(float(light.spot_cutoff))}°, exponent "
                f"{general(float(light.spot_exponent))}"
            )
        if light.in_shadow:
            extra.append("in shadow")
        tail = f" ({'; '.join(extra)})" if extra else ""
        lines.append(f"Light {i + 1}: I_L = {triple_text(light.I_L)} {where}{tail}.")
    if p.eye is not None:
        lines.append(f"The eye is at {triple_text(p.eye)}.")
    else:
        lines.append(f"The eye looks along −V, V = {triple_text(p.V)} (orthographic).")
    lines.append(
        f"Material: k_a = {triple_text(p.k_a)}, k_d = {triple_text(p.k_d)}, "
        f"k_s = {triple_text(p.k_s)}, n = {general(float(p.n))}; I_a = {triple_text(p.I_a)}; "
        f"model {p.model}."
    )
    return lines


def out_point(out) -> str:
    """The point a derivation is at, from its title (a sweep's sample, a sphere's pixel)."""
    return out.title.rsplit(", at ", 1)[-1] if ", at " in out.title else "the file's point"


def handout_digits(answer) -> int | None:
    """The digits a handout shows its key points' numbers to: a sphere's pixels, derived in
    float64 only because a pixel is float64 data, to 4 (as a sweep's exact decimals); None
    (every digit of the precision) where the reader asked for a precision."""
    if getattr(answer, "darkest", None) is not None and answer.precision_asked == "exact":
        return DIGITS
    return None


def in_digits(step, digits: int):
    """(the step with its value and inputs to ``digits`` digits, whether an input rounds):
    the printers then write ``≈`` before the inputs, not ``= ≈`` before each rounded one."""
    args = [a._replace(value=to_digits(a.value, digits)) for a in step.args]
    rounded = any(a.value.rounded for a in args)
    args = [a._replace(value=a.value._replace(rounded=False)) for a in args]
    value = None if step.value is None else to_digits(step.value, digits)
    return step._replace(value=value, args=tuple(args)), rounded
