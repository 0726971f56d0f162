"""What the explorer shows, from the library: the derivation, the pictures, a check's verdict.

The app never computes a term of the model or formats a number itself:

- the derivation is :func:`phongcalc.model.engine.shade` + :func:`phongcalc.explain.steps.derive`,
  printed by the text printer (:class:`phongcalc.printers.text.TextPrinter`) (:func:`derivation`,
  :func:`derivation_text`);
- pictures come from the batch path (:func:`phongcalc.pictures.image.render_sphere`,
  :func:`phongcalc.model.samples.shade_sweep` with :func:`phongcalc.pictures.plot.chart_sweep`);
- answers are checked by :func:`phongcalc.homework.check.check` (:func:`check_answer`).

When the derivation becomes records and printers, only this module changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from fractions import Fraction

from phongcalc.errors import PhongError, ProblemError
from phongcalc.input.toml import Where, problem_from_mapping
from phongcalc.problem import Problem


# The derivation -------------------------------------------------------------------------------
def derivation(problem: Problem, precision: str):
    """The derivation of the scene's point (a sweep's first point, a sphere's front point)."""
    from phongcalc.explain.steps import derive
    from phongcalc.model.engine import shade

    if not problem.is_point:
        problem = replace(problem, expected=None)  # a sweep's or sphere's key is not the point's
    return derive(shade(problem, precision))


def derivation_text(derivation_):
    """The derivation as ``solve`` prints it (its reading is shown apart, as the question's)."""
    from phongcalc.answers.outcomes import Outcomes
    from phongcalc.printers.base import printer_for

    outcomes = Outcomes((replace(derivation_, reading=None),))
    return printer_for("text", terminal=True).doprint(outcomes)


def derivation_parts(derivation_) -> list:
    """The printer's parts of :func:`derivation_text`, in order: what the app's view wraps.

    Groups are opened down to their parts (title, plan, each step), so that the view wraps
    again only the parts a change of the scene changed.
    """
    from rich.console import Group

    def parts(renderable):
        if isinstance(renderable, Group):
            for inner in renderable.renderables:
                yield from parts(inner)
        else:
            yield renderable

    return list(parts(derivation_text(derivation_)))


def colour_part(derivation_, checks: bool = True):
    """The colour on screen and (``checks``) the file's checks, as the text printer ends the
    derivation (:meth:`phongcalc.printers.text.TextPrinter.answer`), as one Text: what the app
    pins under the derivation."""
    from rich.text import Text

    from phongcalc.printers.base import printer_for

    lines = [line for line in printer_for("text", terminal=True).answer(derivation_)
             if line.plain]
    return Text("\n").join(lines if checks else lines[:1])


def final_colour(derivation_) -> tuple[float, ...]:
    """I, the colour on screen, as floats."""
    return derivation_.value("I").decimal


# Pictures -------------------------------------------------------------------------------------
@dataclass
class Picture:
    """A terminal picture and a line that says what it shows."""

    text: object  # rich Text
    caption: str
    marked: tuple[int, int] | None = None  # (row, column) of the current point, in pixels
    rgb: object = None  # the sphere image (h, w, 3), for a widget that paints it itself


def picture(
    problem: Problem, size: int = 32, width: int = 48, height: int = 12, text: bool = True
) -> Picture:
    """The sphere with the current point marked, or a sweep's terms along x, from the batch path.

    ``text=False`` leaves a sphere's rich Text out (``rgb`` has the image). A one-point problem
    is shown as a sphere of its material under its lights, placed so that
    the point P lies on it with the problem's normal (centre P − r·N̂) and seen from the
    problem's eye (or along its V): the marked pixel has the point's colour.
    """
    if problem.sweep is not None:
        from phongcalc.model.samples import shade_sweep
        from phongcalc.pictures.plot import chart_sweep

        chart = chart_sweep(shade_sweep(problem, "float64"), width=width, height=height)
        return Picture(chart, "the terms along the sweep (batch path, float64)")
    from rich.text import Text

    try:
        sphere_problem = problem if problem.sphere is not None else point_sphere(problem, size)
        rgb, marked, visible = sphere_image(sphere_problem, problem, size)
    except PhongError as exc:
        return Picture(Text(""), f"no sphere preview: {exc}")
    body = preview_marked(rgb, marked if visible else None) if text else Text("")
    where = "+ marks the point" if visible else "the point faces away from the eye (N̂·V̂ ≤ 0)"
    marked = marked if visible else None
    return Picture(body, f"sphere preview (batch path), {where}", marked, rgb)


def point_sphere(problem: Problem, size: int) -> Problem:
    """A sphere problem through the point: centre P − r·N̂, the problem's lights and eye or V."""
    import numpy as np

    N = np.array([float(x) for x in problem.N])
    N_hat = N / np.linalg.norm(N)
    points = [light.position for light in problem.lights if light.position is not None]
    if problem.eye is not None:
        points.append(problem.eye)
    if points and problem.P is not None:
        P = np.array([float(x) for x in problem.P])
        r = min(float(np.linalg.norm(np.array([float(x) for x in q]) - P)) for q in points) / 4
    else:  # directions only: where the point is does not matter
        P, r = np.zeros(3), 1.0
    C = P - r * N_hat

    def exact(v):
        return [Fraction(float(x)) for x in v]

    lights = []
    for light in problem.lights:
        table: dict = {"I_L": list(light.I_L), "in_shadow": light.in_shadow}
        if light.position is not None:
            table["position"] = list(light.position)
        else:
            table["L"] = list(light.L)
        if light.attenuation is not None:
            table["attenuation"] = list(light.attenuation)
        if light.spot_direction is not None:
            table["spot_direction"] = list(light.spot_direction)
            table["spot_cutoff"] = light.spot_cutoff
            table["spot_exponent"] = light.spot_exponent
        lights.append(table)
    front = problem.eye is not None and float(np.dot(N_hat, problem_vector(problem.V))) > 0
    geometry = {"eye": list(problem.eye)} if front else {"V": list(problem.V)}
    data = {
        "problem": {
            "title": problem.title,
            "model": problem.model,
            "gate_specular": problem.gate_specular,
        },
        "ambient": {"I_a": list(problem.I_a)},
        "material": {"k_a": list(problem.k_a), "k_d": list(problem.k_d),
                     "k_s": list(problem.k_s), "n": problem.n},
        "lights": lights,
        "geometry": geometry,
        "sphere": {"center": exact(C), "radius": Fraction(r), "size": size},
    }
    return problem_from_mapping(data, Where(f"{problem.path} (preview)"))


def problem_vector(v):
    import numpy as np

    return np.array([float(x) for x in v])


def sphere_image(sphere_problem: Problem, problem: Problem, size: int):
    """(rgb, (row, col) of the point, whether the eye sees it) for the preview."""
    import numpy as np

    from phongcalc.pictures.image import camera_for, render_sphere

    rgb = render_sphere(sphere_problem, size, "float64")
    camera = camera_for(sphere_problem)
    if problem.sphere is not None:  # the point the file stands for: the one nearest the eye
        P = problem_vector(problem.P)
        N = P - camera.center
    else:
        N = problem_vector(problem.N)
        P = camera.center + camera.radius * N / np.linalg.norm(N)
    if camera.perspective:
        d = P - camera.eye
        f = float(d @ camera.forward)
        x, y = (float(d @ camera.right) / (f * camera.tan_half),
                float(d @ camera.up) / (f * camera.tan_half))
        visible = float(N @ (camera.eye - P)) > 0
    else:
        d = P - camera.center
        x, y = float(d @ camera.right) / camera.radius, float(d @ camera.up) / camera.radius
        visible = float(N @ -camera.forward) > 0
    col = min(size - 1, max(0, math.floor((x + 1) / 2 * size)))
    row = min(size - 1, max(0, math.floor((1 - y) / 2 * size)))
    return rgb, (row, col), visible


def preview_marked(rgb, marked: tuple[int, int] | None):
    """The half-block preview with a + on the marked pixel's cell."""
    from rich.text import Text

    from phongcalc.pictures.image import preview

    text = preview(rgb)
    if marked is None:
        return text
    row, col = marked
    width = rgb.shape[1]
    offset = (row // 2) * (width + 1) + col
    r, g, b = (round(255 * min(1.0, max(0.0, float(c)))) for c in rgb[row, col])
    ink = "black" if 0.299 * r + 0.587 * g + 0.114 * b > 128 else "white"
    mark = Text("+", style=f"bold {ink} on rgb({r},{g},{b})")
    return Text.assemble(text[:offset], mark, text[offset + 1 :])


# Checking an answer ---------------------------------------------------------------------------
def check_answer(problem: Problem, text: str):
    """``check``'s report for a typed answer: ``r,g,b`` (the colour I) or ``KEY = value``.

    KEY is a step's JSON name (``I_unclamped``, ``N_dot_L``, ``R_hat``, …; per-light steps are
    light 1's). The tolerance is check's: the file's, else the rounding the answer states.
    """
    from phongcalc.homework.check import KINDS, check, default_tolerance, given

    key, sep, value = text.partition("=")
    key = key.strip() if sep else "I"
    value = value if sep else text
    if key not in KINDS:
        raise ProblemError(
            f'answer: unknown step "{key}"; give r,g,b for I, or one of '
            + ", ".join(KINDS)
            + " before =."
        )
    g = given(key, value, default_tolerance(problem), 0, place="answer")
    return check(problem, [g])


def report_text(report):
    """The verdict and the diagnosis of a check, as rich Text."""
    from rich.text import Text

    from phongcalc.printers.shown import shown

    ref = report.reference
    out = Text()
    for v in report.verdicts:
        right = ref.value(v.given.key, v.given.light)
        right_text = shown(right) if right is not None else (v.right_text or "—")
        if v.right is None:
            out.append(f"? {v.given.label} = {v.given.text}: not checked, {v.why_missing}.\n",
                       style="yellow")
        elif v.ok:
            out.append(f"✓ Right: {v.given.label} = {v.given.text} (exactly {right_text}).\n",
                       style="bold green")
        else:
            out.append(f"✗ Wrong: {v.given.label} = {v.given.text}; the right value is "
                       f"{right_text}.\n", style="bold red")
    if report.ok or report.first_wrong is None:  # right, or nothing could be checked
        return out
    first = report.first_wrong
    title = next((s.title for s in ref.steps
                  if s.key == first.given.key and s.light == first.given.light), first.given.label)
    out.append(f"First wrong step: {first.given.label} ({title}).\n", style="bold")
    if report.mistakes:
        out.append("What explains your numbers:\n")
        for m in report.mistakes:
            out.append(f"  • {m.name}: {m.explanation}\n")
    else:
        out.append("None of phongcalc's catalogued mistakes gives your numbers: look for a slip "
                   "in the arithmetic of that step (a sum, a product, a sign).\n", style="yellow")
    return out
