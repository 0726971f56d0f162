"""A derivation's steps as a student's numbers are compared with them.

:func:`step_value` looks a step up by the JSON's key (a skipped term counts as 0), :class:`Steps`
caches the lookups of one derivation (a mistake's, the right one), :func:`unchecked_steps` says
which steps the answer asked cannot check; :func:`own_vector` puts a student's own N̂, L̂ or V̂
in the problem, and :func:`vector_diagnosis` says what is wrong with it. Used by
:mod:`phongcalc.homework.diagnose`.
"""

from __future__ import annotations

import math
from dataclasses import replace
from fractions import Fraction

from phongcalc.errors import ProblemError
from phongcalc.explain.steps import Derivation
from phongcalc.homework.answers import KINDS, SPECULAR_KEYS, SYMBOLS, Given
from phongcalc.model.engine import Variation
from phongcalc.printers.numbers import significant
from phongcalc.problem import Problem


# Comparing ------------------------------------------------------------------------------------
def step_value(derivation: Derivation, key: str, light: int | None):
    """(numbers, text, order, why-missing) of a step; a skipped term counts as 0."""
    for order, step in enumerate(derivation.steps):
        if step.key != key or step.light != light:
            continue
        if step.value is not None:
            dec = step.value.decimal
            return (dec if isinstance(dec, tuple) else (dec,)), step.value.text, order, None
        if KINDS[key] == "colour":
            return (0.0, 0.0, 0.0), "[0, 0, 0]", order, None
        return None, "", order, step.skipped
    if light is not None and not any(s.light == light for s in derivation.steps):
        return None, "", len(derivation.steps), f"the problem has no light {light + 1}"
    if key in ("diffuse", "specular") or (key == "ambient"):
        return (0.0, 0.0, 0.0), "[0, 0, 0]", len(derivation.steps), None
    owner = "specular" if key in SPECULAR_KEYS else "diffuse" if key == "N_dot_L" else None
    for order, step in enumerate(derivation.steps):
        if step.light == light and step.skipped and step.key in (owner, "light"):
            return None, "", order, f"skipped, since {step.skipped}"
    return None, "", len(derivation.steps), f"the derivation has no step {SYMBOLS[key]}"


def close(a, b, tol) -> bool:
    """|a − b| ≤ tol componentwise; ``tol`` one number or one per component."""
    tols = tol if isinstance(tol, tuple) else (tol,) * len(a)
    return len(a) == len(b) and all(
        abs(x - y) <= t + 1e-12 for x, y, t in zip(a, b, tols, strict=True)
    )


def lit_channels(reference: Derivation) -> tuple[bool, bool, bool]:
    """The channels the answer has light in (all three for a black answer)."""
    final = reference.value("I_unclamped")
    lit = tuple(x != 0 for x in final.decimal) if final is not None else (True,) * 3
    return lit if any(lit) else (True,) * 3


def spread(g: Given, lit) -> Given:
    """One number for a colour: that number in every channel the answer has light in.

    So "1.04" answers point P's [1.04, 1.04, 0] (its material absorbs blue) and "0.5" a grey
    problem's [0.5, 0.5, 0.5].
    """
    if KINDS[g.key] != "colour" or len(g.value) != 1:
        return g
    value = tuple(g.value[0] if on else 0.0 for on in lit)
    return replace(g, value=value, rounding=g.rounding * 3)


def distance(a, b) -> float:
    return max(abs(x - y) for x, y in zip(a, b, strict=True))


def own_vector(
    problem: Problem, g: Given, within: bool = False
) -> tuple[Problem, Variation, str] | None:
    """The problem with the student's N̂, L̂ or V̂ in place of the vector, used as given."""
    v = tuple(Fraction(str(x)) for x in g.value)
    if not any(v):
        return None
    if g.key == "N_hat":
        changed, which, raw = replace(problem, N=v), "N", problem.N
    elif g.key == "V_hat":
        changed, which, raw = replace(problem, V=v), "V", problem.V
    elif g.key == "L_hat" and g.light is not None and g.light < len(problem.lights):
        light = problem.lights[g.light]
        raw = problem.light_vector(light)
        lights = list(problem.lights)
        lights[g.light] = replace(light, L=v, position=None)
        changed, which = replace(problem, lights=tuple(lights)), "L"
    else:
        return None
    why = vector_diagnosis(which, raw, g, within)
    return changed, Variation(unnormalized=frozenset({which})), why


def vector_diagnosis(which: str, raw, g: Given, within: bool = False) -> str:
    """What is wrong with a student's unit vector: its length, or its direction."""
    x = [float(c) for c in raw]
    length = math.hypot(*x)  # scaled internally: no overflow for components near 1e300
    right = [c / length for c in x]
    given_len = math.hypot(*g.value)
    shown = "⟨" + ", ".join(significant(c) for c in g.value) + "⟩"
    raw_text = "⟨" + ", ".join(significant(c) for c in x) + "⟩"
    right_text = "⟨" + ", ".join(significant(c, 4) for c in right) + "⟩"
    if within:
        return (
            f"{which}̂ = {shown} is right to the digits given, yet carried through the rest it "
            f"gives your numbers: keep more digits, {which}̂ = {raw_text}/"
            f"{significant(length, 4)} = {right_text}."
        )
    head = f"{which}̂ = {shown} was carried through the rest correctly, but"
    parallel = all(
        abs(r * given_len - v) <= g.tolerance for r, v in zip(right, g.value, strict=True)
    )
    if parallel:
        return (
            f"{head} it has length {significant(given_len, 4)}, not 1: {which} = {raw_text} was "
            "divided by "
            f"{significant(length / given_len, 4)} instead of ‖{which}‖ = "
            f"{significant(length, 4)}; "
            f"{which}̂ = {right_text}."
        )
    unit = " (it has length 1, but points elsewhere)" if abs(given_len - 1) <= g.tolerance else ""
    return (
        f"{head} it is not parallel to {which} = {raw_text}{unit}: {which}/‖{which}‖ = "
        f"{raw_text}/{significant(length, 4)} = {right_text}."
    )



GEOMETRY = ("L_hat", "N_dot_L", "R_hat", "H_hat", "R_dot_V", "N_dot_H")  # not the gate's
ANSWER_KEYS = ("I", "I_unclamped")


def unchecked_steps(problem: Problem, vertex: int | None, vertex_place: str = "vertex",
                    hint: str | None = None):
    """{step key: why it cannot be checked} for the answer asked: a Gouraud triangle's point
    steps belong to a vertex, so without the vertex named only the answer is checked. ``hint``
    says where to name it (default: ``vertex_place`` 0, 1 or 2)."""
    hint = hint or f"{vertex_place} 0, 1 or 2"
    from phongcalc.model.triangle import checked_mode

    gouraud = problem.triangle is not None and checked_mode(problem) == "gouraud"
    if not gouraud:  # a vertex's colour is Gouraud's alone
        return {"vertex_I": "only Gouraud shading lights the vertices and interpolates their "
                            "colours; this answer has no vertex colour"}
    if vertex is not None:
        return {}
    out = {
        key: f"Gouraud shading computes {SYMBOLS[key]} at each vertex; give the vertex your "
             f"steps are for ({hint})"
        for key in KINDS if key not in ANSWER_KEYS
    }
    out["vertex_I"] = f"a vertex's colour is one vertex's; give the vertex it is for ({hint})"
    return out


def vertex_error(problem: Problem, vertex: int, place: str) -> None:
    """A vertex named where the answer has none to check: one line, naming the fix."""
    from phongcalc.model.triangle import checked_mode

    if problem.triangle is None:
        raise ProblemError(f"{place} {vertex}: {problem.path} has no [triangle]; a vertex's "
                           "steps are a triangle's; leave the vertex out.")
    mode = checked_mode(problem)
    if mode != "gouraud":
        what = ("Phong shading's (the interpolated point's)" if mode == "phong" else
                "flat shading's (the face normal at the centroid)")
        raise ProblemError(
            f"{place} {vertex}: {problem.path} asks for {what} steps, which no vertex has; the "
            'vertices\' are Gouraud shading\'s (shading = "gouraud" in [triangle]).')
    if vertex not in (0, 1, 2):
        raise ProblemError(f"{place} {vertex}: a triangle's vertices are 0, 1 and 2 (p0, p1 "
                           "and p2 of the derivation); give one of them.")


class Steps:
    """A derivation's step values by (key, light), looked up once each.

    ``ungated`` (a function, called at most once) gives the same mistake's derivation with the
    specular gate off: a student computes R̂ and R̂·V̂ of a light behind the surface though the
    gate then drops its term, and a reversed L̂ puts the light behind it. A geometric step the
    derivation skipped is looked up there.
    """

    def __init__(self, derivation: Derivation, ungated=None):
        self.derivation = derivation
        self.cache: dict = {}
        self.ungated = ungated

    def get(self, key: str, light: int | None):
        k = (key, light)
        if k not in self.cache:
            got = step_value(self.derivation, key, light)
            if got[0] is None and key in GEOMETRY and self.ungated is not None:
                if not isinstance(self.ungated, Steps):
                    bare = self.ungated()
                    self.ungated = None if bare is None else Steps(bare)
                if self.ungated is not None:
                    alt = self.ungated.get(key, light)
                    got = got if alt[0] is None else alt
            self.cache[k] = got
        return self.cache[k]

    def floats(self, key: str, light: int | None) -> tuple[float, ...] | None:
        """The step's value as floats (None: no such step), converted once."""
        k = ("floats", key, light)
        if k not in self.cache:
            got = self.get(key, light)[0]
            self.cache[k] = None if got is None else tuple(float(x) for x in got)
        return self.cache[k]
