"""The catalogue of common mistakes: each a small, named variation of the one engine.

A :class:`Mistake` is a name, a one-line explanation and how it departs from the model: an
engine :class:`~phongcalc.model.engine.Variation` (a step done differently), a problem transform
(the
data read differently), or both. :func:`evaluate` shades the problem under every mistake with
the one engine (float64: a mistake's numbers need no exact form), so a diagnosis can never
disagree with the model about what a mistake gives.

References: the lecture's point P (N̂·L̂ rounded to 0.7); worked solutions found in public, which
normalized ⟨0, 4, 5⟩ as ⟨0, 0.6, 0.8⟩, used unnormalized vectors, or dropped max(0, ·) with an
even exponent; GLSL's ``reflect(I, N)``, which takes the incident direction −L̂.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from fractions import Fraction

from phongcalc.errors import PhongError
from phongcalc.model.engine import MODEL, Shading, Variation, shade
from phongcalc.problem import Problem

Transform = Callable[[Problem], Problem | None]


@dataclass(frozen=True)
class Mistake:
    """One named mistake: ``variation`` of the engine and/or ``transform`` of the problem.

    ``transform`` returns None where the mistake cannot happen in this problem (no light to
    reverse, say).
    """

    name: str
    explanation: str
    variation: Variation = MODEL
    transform: Transform | None = None
    answer: Callable[[Problem], object] | None = None  # the mistake's derivation, made whole
    mode: str | None = None  # a triangle's shading mode it belongs to (None: any point)

    def apply(self, problem: Problem) -> Problem | None:
        return problem if self.transform is None else self.transform(problem)

    def belongs(self, problem: Problem) -> bool:
        """Whether the mistake can be made in ``problem``'s answer: one of a mode is made only
        where the triangle's answer is that mode's."""
        if self.mode is None:
            return True
        from phongcalc.model.triangle import checked_mode

        return problem.triangle is not None and checked_mode(problem) == self.mode


# Problem transforms -----------------------------------------------------------------------------
def reverse_lights(problem: Problem) -> Problem | None:
    """L from the light toward the point: −L (a point light mirrored through P)."""
    if not problem.lights:
        return None
    lights = []
    for light in problem.lights:
        if light.position is not None:
            P = problem.P
            mirrored = tuple(2 * p - x for p, x in zip(P, light.position, strict=True))
            lights.append(replace(light, position=mirrored))
        else:
            lights.append(replace(light, L=tuple(-x for x in light.L)))
    return replace(problem, lights=tuple(lights))


def reverse_view(problem: Problem) -> Problem:
    """V from the eye toward the point: −V."""
    return replace(problem, V=tuple(-x for x in problem.V))


def toggle_gate(problem: Problem) -> Problem:
    return replace(problem, gate_specular=not problem.gate_specular)


def swap_model(problem: Problem) -> Problem:
    other = "blinn-phong" if problem.model == "phong" else "phong"
    return replace(problem, model=other)


def light_for_ambient(problem: Problem) -> Problem | None:
    """I_a replaced by the lights' I_L (summed over the lights)."""
    if not problem.lights:
        return None
    total = tuple(sum(light.I_L[c] for light in problem.lights) for c in range(3))
    return replace(problem, I_a=total)


def drop_ambient(problem: Problem) -> Problem:
    return replace(problem, I_a=(Fraction(0),) * 3)


def by_largest_component(v):
    """v divided by its largest |component|: the length mistaken for the biggest number."""
    m = max(abs(x) for x in v)
    return tuple(x / m for x in v)


def divide_by_largest(which: str) -> Transform:
    """N, L or V divided by its largest component and then used as if it were unit."""

    def transform(problem: Problem) -> Problem | None:
        if which == "N":
            return replace(problem, N=by_largest_component(problem.N))
        if which == "V":
            return replace(problem, V=by_largest_component(problem.V))
        if not problem.lights:
            return None
        lights = tuple(
            replace(light, L=by_largest_component(problem.light_vector(light)), position=None)
            for light in problem.lights
        )
        return replace(problem, lights=lights)

    return transform


# The catalogue ----------------------------------------------------------------------------------
def catalogue() -> tuple[Mistake, ...]:
    """Every mistake phongcalc can recognise, in the order the derivation meets them."""
    wrong_length = {
        "N": "the surface normal",
        "L": "the direction toward the light",
        "V": "the direction toward the eye",
    }
    entries = []
    for v, what in wrong_length.items():
        entries.append(
            Mistake(
                f"unnormalized_{v}",
                f"{v} ({what}) was used at its given length: {v}̂ = {v}/‖{v}‖ was skipped.",
                Variation(unnormalized=frozenset({v})),
            )
        )
    entries.append(
        Mistake(
            "unnormalized_all",
            "N, L and V were all used at their given lengths: none was normalized.",
            Variation(unnormalized=frozenset({"N", "L", "V"})),
        )
    )
    for v, what in wrong_length.items():
        entries.append(
            Mistake(
                f"wrong_length_{v}",
                f"{v} ({what}) was divided by its largest component instead of its length "
                f"‖{v}‖, so {v}̂ is not a unit vector.",
                Variation(unnormalized=frozenset({v})),
                divide_by_largest(v),
            )
        )
    entries += [
        Mistake(
            "L_reversed",
            "L points from the light toward the surface; it must point from the surface "
            "toward the light.",
            transform=reverse_lights,
        ),
        Mistake(
            "V_reversed",
            "V points from the eye toward the surface; it must point from the surface toward "
            "the eye.",
            transform=reverse_view,
        ),
        Mistake(
            "R_negated",
            "R̂ was computed as reflect(L̂, N̂) = L̂ − 2N̂(N̂·L̂), which points the wrong way; "
            "R̂ = reflect(−L̂, N̂) = 2N̂(N̂·L̂) − L̂.",
            Variation(negate_R=True),
        ),
        Mistake(
            "no_max0",
            "max(0, ·) was dropped: a negative N̂·L̂ or R̂·V̂ was used as it is (with an even "
            "exponent a negative R̂·V̂ makes a highlight).",
            Variation(guards=False),
        ),
        Mistake(
            "gate_toggled",
            "The specular gate was handled the other way: the highlight of a light behind the "
            "surface (N̂·L̂ ≤ 0) was kept where the problem gates it, or dropped where it "
            "does not.",
            transform=toggle_gate,
        ),
        Mistake(
            "model_swapped",
            "The other specular model was used: Blinn-Phong's N̂·Ĥ for Phong's R̂·V̂, or "
            "the other way round.",
            transform=swap_model,
        ),
        Mistake(
            "exponent_dropped",
            "The shininess exponent n was left out: max(0, R̂·V̂) was used, not max(0, R̂·V̂)^n.",
            Variation(exponent="none"),
        ),
        Mistake(
            "exponent_on_k_s",
            "The exponent was applied to k_s too: (k_s·R̂·V̂)^n instead of k_s·max(0, R̂·V̂)^n.",
            Variation(exponent="k_s"),
        ),
        Mistake(
            "no_clamp",
            "The sum was not clamped to [0, 1] for display.",
            Variation(clamp=False),
        ),
        Mistake(
            "clamp_terms",
            "Each term was clamped to [0, 1] before summing; only the sum is clamped.",
            Variation(clamp_terms=True),
        ),
        Mistake(
            "I_L_for_ambient",
            "The light's intensity I_L was used in the ambient term instead of I_a.",
            transform=light_for_ambient,
        ),
        Mistake(
            "ambient_dropped",
            "The ambient term I_a·k_a was left out.",
            transform=drop_ambient,
        ),
        Mistake(
            "N_dot_L_rounded",
            "N̂·L̂ was rounded to one decimal before use (as the lecture's 0.7 for 1/√2).",
            Variation(round_N_dot_L=1),
        ),
        Mistake(
            "N_dot_L_rounded_2",
            "N̂·L̂ was rounded to two decimals before use.",
            Variation(round_N_dot_L=2),
        ),
    ]
    entries += pipeline_mistakes()
    return tuple(entries)


# The shader pipeline's mistakes: eye space and a triangle's shading modes --------------------
def normal_by_model_view(problem: Problem) -> Problem | None:
    """N carried by M₃ₓ₃ itself, not its inverse transpose (where the two differ)."""
    from phongcalc.model import transform as tf

    t = problem.transform
    if t is None or tf.is_similarity(t.model_view):
        return None
    return replace(problem, N=tf.apply_vector(tf.upper3(t.model_view), t.N), transform=None)


def in_world_space(problem: Problem) -> Problem | None:
    """The ``[transform]`` problem lit in world space (None where that is eye space already,
    the view a translation): P = M_model·P, N by the model's normal matrix, the lights as the
    file gives them, the eye at V⁻¹·0 and V = eye − P."""
    from phongcalc.model import transform as tf

    t = problem.transform
    if t is None or tf.upper3(t.view) == tf.upper3(tf.identity()):
        return None
    inverse = tf.transpose(tf.normal_matrix(t.view))  # (V₃ₓ₃⁻¹)ᵀ transposed: V₃ₓ₃⁻¹
    eye = tuple(-x for x in tf.apply_vector(inverse, tuple(row[3] for row in t.view[:3])))
    P = tf.apply_point(t.model, t.P)
    return replace(problem, P=P, N=tf.apply_vector(tf.normal_matrix(t.model), t.N),
                   V=tf.sub(eye, P), eye=eye, lights=t.lights, transform=None)


def asked(mode: str) -> Transform:
    """The problem, where its triangle's answer is ``mode``'s (None elsewhere)."""

    def transform(problem: Problem) -> Problem | None:
        from phongcalc.model.triangle import checked_mode

        if problem.triangle is None or checked_mode(problem) != mode:
            return None
        return problem

    return transform


def other_mode(asked_mode: str, given: str):
    """The answer of the mode ``given`` where ``asked_mode`` was asked."""

    def answer(problem: Problem):
        if asked(asked_mode)(problem) is None:
            return None
        from phongcalc.explain.triangle import mode_answer

        return mode_answer(problem, given)

    return answer


def pipeline_mistakes() -> list[Mistake]:
    return [
        Mistake(
            "normal_by_model_view",
            "N was carried to eye space by the model-view matrix M itself; under a non-uniform "
            "scale that tilts it off the surface's perpendicular: normals take the normal "
            "matrix (M₃ₓ₃⁻¹)ᵀ.",
            transform=normal_by_model_view,
        ),
        Mistake(
            "world_space",
            "The vectors were taken in world space (P by the model matrix, N by its normal "
            "matrix, V toward the camera's world position): this problem's steps are in eye "
            "space, after the view V·M_model, which turns every vector. Under a rigid view the "
            "colour is the same; the vectors are not.",
            transform=in_world_space,
        ),
        Mistake(
            "normal_not_renormalised",
            "Phong shading used the interpolated normal Σ wᵢnᵢ as it is: interpolation shortens "
            "it (and the vertex normals need not be of unit length), so it must be normalized "
            "again at the point.",
            Variation(unnormalized=frozenset({"N"})),
            mode="phong",
        ),
        Mistake(
            "gouraud_for_phong",
            "Gouraud shading's answer was given for Phong shading: the colours were computed at "
            "the vertices and interpolated, where Phong shading interpolates the normal and "
            "lights the point itself (a highlight inside the face is lost).",
            transform=asked("phong"),
            answer=other_mode("phong", "gouraud"),
        ),
        Mistake(
            "phong_for_gouraud",
            "Phong shading's answer was given for Gouraud shading: the normal was interpolated "
            "and the point lit, where Gouraud shading lights the three vertices and "
            "interpolates their colours.",
            transform=asked("gouraud"),
            answer=other_mode("gouraud", "phong"),
        ),
        Mistake(
            "flat_for_phong",
            "Flat shading's answer was given for Phong shading: the face normal lit at the "
            "centroid, one colour for the whole face, where Phong shading interpolates the "
            "vertex normals and lights the point asked.",
            transform=asked("phong"),
            answer=other_mode("phong", "flat"),
        ),
        Mistake(
            "flat_for_gouraud",
            "Flat shading's answer was given for Gouraud shading: the face normal lit at the "
            "centroid, where Gouraud shading lights the three vertices with their own normals "
            "and interpolates their colours.",
            transform=asked("gouraud"),
            answer=other_mode("gouraud", "flat"),
        ),
        Mistake(
            "phong_for_flat",
            "Phong shading's answer was given for flat shading: the vertex normals were "
            "interpolated and the point asked lit, where flat shading lights the face normal "
            "at the centroid, one colour for the whole face.",
            transform=asked("flat"),
            answer=other_mode("flat", "phong"),
        ),
        Mistake(
            "gouraud_for_flat",
            "Gouraud shading's answer was given for flat shading: the three vertices were lit "
            "with their own normals and their colours interpolated, where flat shading lights "
            "the face normal at the centroid, one colour for the whole face.",
            transform=asked("flat"),
            answer=other_mode("flat", "gouraud"),
        ),
    ]


CATALOGUE = catalogue()
BY_NAME = {m.name: m for m in CATALOGUE}


def shade_mistake(problem: Problem, mistake: Mistake, precision="float64",
                  gate: bool | None = None) -> Shading | None:
    """The problem (one point) shaded under ``mistake``; None where the mistake cannot happen
    here. ``gate`` False: with the specular gate off (None where it is off already)."""
    changed = mistake.apply(problem)
    if changed is None or (gate is False and not changed.gate_specular):
        return None
    if gate is not None:
        changed = replace(changed, gate_specular=gate)
    try:
        return shade(changed, precision, mistake.variation)
    except PhongError:  # a mistake that gives no number (a zero vector, overflow) matches nothing
        return None


def mistaken(problem: Problem, mistake: Mistake, precision="float64", vertex=None, gate=None):
    """The derivation of ``problem``'s answer under ``mistake``, or None where it cannot happen
    here: one point's; a triangle's checked mode's with the mistake made at each of the mode's
    points (Gouraud's three vertices, then their interpolation; vertex ``vertex``'s steps
    first where one is named: :func:`phongcalc.explain.triangle.point_answer`)."""
    from phongcalc.explain.steps import derive

    if not mistake.belongs(problem):
        return None
    if problem.triangle is None:
        shading = shade_mistake(problem, mistake, precision, gate)
        return None if shading is None else derive(shading)
    from phongcalc.explain.triangle import point_answer

    return point_answer(problem, lambda sub, _: shade_mistake(sub, mistake, precision, gate),
                        vertex)


def ungated(problem: Problem, mistake: Mistake, precision="float64", vertex=None):
    """The derivation of ``problem`` under ``mistake`` with the specular gate off, or None
    where the gate is off already or the mistake cannot happen here: R̂, R̂·V̂ (Ĥ, N̂·Ĥ) of a
    light behind the surface, which a student computes though the gate then drops its term
    (a reversed L̂ puts light 1 of hw-two-lights behind it)."""
    if mistake.answer is not None:
        return None
    return mistaken(problem, mistake, precision, vertex, gate=False)


def evaluate(problem: Problem, mistakes=CATALOGUE, precision="float64", vertex=None):
    """[(mistake, derivation)] for every mistake that can happen in ``problem`` (for a
    triangle: in its checked mode, at each of its points; Gouraud's vertex ``vertex``'s
    steps first where one is named).

    >>> from phongcalc.input.toml import load_problem
    >>> found = dict(evaluate(load_problem("problems/q08-point-p.toml")))
    >>> round(found[BY_NAME["ambient_dropped"]].value("I_unclamped").decimal[0], 4)
    0.9243
    """
    out = []
    for mistake in mistakes:
        if mistake.answer is not None:  # a whole other answer (a triangle's other mode)
            try:
                whole = mistake.answer(problem)
            except PhongError:
                whole = None
            if whole is not None:
                out.append((mistake, whole))
            continue
        d = mistaken(problem, mistake, precision, vertex)
        if d is not None:
            out.append((mistake, d))
    return out
