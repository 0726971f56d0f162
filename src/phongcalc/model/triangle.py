"""A triangle shaded three ways, each by the one point model (:func:`phongcalc.model.engine.shade`).

The conventions, stated once (docs/model.md):

- **flat**: the face normal (p₁ − p₀) × (p₂ − p₀), turned to the side of the vertex normals'
  sum, lit at the centroid with V = eye − centroid: one colour for the face;
- **Gouraud**: the model at each vertex (its position, its normal, V = eye − pᵢ), the three
  unclamped colours interpolated with the weights, I = Σ wᵢIᵢ, then clamped for display;
- **Phong shading**: P = Σ wᵢpᵢ and N = Σ wᵢnᵢ (the normals as given, as a vertex shader passes
  them), N renormalized, the model at that point (the Problem's own point).

OpenGL's fixed function (``compare``) differs from Gouraud in one place: it clamps each vertex
colour before interpolating; its flat face takes the provoking (last) vertex's colour.

References: Gouraud, H. (1971), Continuous shading of curved surfaces, IEEE Trans. Computers
C-20(6); Phong (1975); OpenGL 2.1 §2.14 (lighting per vertex) and §2.19 (flat shading and the
provoking vertex).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from fractions import Fraction

from phongcalc.problem import Problem, Vec, cross, dot, sub

THIRD = (Fraction(1, 3),) * 3


def weighted(vectors, w) -> Vec:
    """Σ wᵢvᵢ, exact."""
    return tuple(sum(wi * v[c] for wi, v in zip(w, vectors, strict=True)) for c in range(3))


def face_normal(problem: Problem) -> tuple[Vec, bool]:
    """(p₁ − p₀) × (p₂ − p₀), turned to the side of Σ nᵢ; and whether it was turned."""
    p0, p1, p2 = problem.triangle.positions
    n = cross(sub(p1, p0), sub(p2, p0))
    total = weighted(problem.triangle.normals, (1, 1, 1))
    if dot(n, total) < 0:
        return tuple(-x for x in n), True
    return n, False


def centroid(problem: Problem) -> Vec:
    return weighted(problem.triangle.positions, THIRD)


def at_point(problem: Problem, P: Vec, N: Vec, title: str, keep_expected: bool) -> Problem:
    """The problem at one point of the face: P, N, V = eye − P, no triangle."""
    return replace(problem, P=P, N=N, V=sub(problem.eye, P), triangle=None, title=title,
                   expected=problem.expected if keep_expected else None, reading=None,
                   source=None, warnings=())


def checked_mode(problem: Problem) -> str:
    """The mode ``[expected]`` is checked against: the one asked, or Phong shading's for all."""
    return "phong" if problem.triangle.shading == "all" else problem.triangle.shading


def flat_problem(problem: Problem) -> Problem:
    N, _ = face_normal(problem)
    return at_point(problem, centroid(problem), N, "Flat shading: the face normal at the "
                    "centroid", checked_mode(problem) == "flat")


def vertex_problem(problem: Problem, i: int) -> Problem:
    tri = problem.triangle
    return at_point(problem, tri.positions[i], tri.normals[i],
                    f"Gouraud shading: the model at vertex {i}", False)


def phong_problem(problem: Problem) -> Problem:
    return at_point(problem, problem.P, problem.N, "Phong shading: the interpolated normal, "
                    "renormalized", checked_mode(problem) == "phong")


@dataclass
class Gouraud:
    """The three vertex shadings (one arithmetic) and their interpolation."""

    vertices: list
    I_unclamped: object
    I: object


def interpolate_colours(ar, colours, w):
    """Σ wᵢcᵢ in the arithmetic ``ar`` (channel by channel, in vertex order)."""
    total = ar.color_scale(colours[0], ar.scalar(w[0]))
    for c, wi in zip(colours[1:], w[1:], strict=True):
        total = ar.color_add(total, ar.color_scale(c, ar.scalar(wi)))
    return total


def gouraud_of(shadings, w) -> Gouraud:
    """Interpolate the vertices' unclamped colours, then clamp (in their arithmetic)."""
    ar = shadings[0].arith
    I_unclamped = interpolate_colours(ar, [s.I_unclamped for s in shadings], w)
    return Gouraud(list(shadings), I_unclamped, ar.color_clamp(I_unclamped))


def shade_vertices(problem: Problem, precision: str) -> tuple[list, tuple[str, ...]]:
    """The three vertex shadings in one arithmetic, and notes: for ``exact``, the surds where
    all three stay in their class, else sympy for all three within the exact budget, else the
    certified mpmath reference for all three (said in the note)."""
    from phongcalc.errors import PrecisionError
    from phongcalc.model.engine import (
        EXACT_BUDGET,
        BudgetExceeded,
        reference_shading,
        shade,
        shade_fast_exact,
        time_budget,
    )

    problems = [vertex_problem(problem, i) for i in range(3)]
    if precision != "exact":
        return [shade(p, precision) for p in problems], ()
    fast = [shade_fast_exact(p) for p in problems]
    if all(s is not None for s in fast):
        return fast, ()
    from phongcalc.model.arith import arith_for

    exact = arith_for("exact")
    try:
        with time_budget(EXACT_BUDGET):
            return [shade(p, exact) for p in problems], ()
    except (BudgetExceeded, PrecisionError, RecursionError):
        pass
    references = [reference_shading(p)[0] for p in problems]
    if any(r is None for r in references):
        raise PrecisionError("exact: the vertices' colours are out of reach of exact arithmetic "
                             "and of a certified reference", instead="mp:50 or float64")
    return references, (
        "exact: the vertices' exact forms took longer than their budget; shown instead: "
        "mpmath until two evaluations agree to 25 significant digits, so each shown digit is "
        "right",
    )


def opengl_colours(problem: Problem, precision: str = "float64") -> tuple[object, object]:
    """OpenGL's fixed function: (its flat colour, its smooth colour) at the weights asked: each
    vertex colour clamped before Σ wᵢ·clamp(Iᵢ); a flat face is its last vertex's colour."""
    shadings, _ = shade_vertices(problem, precision)
    ar = shadings[0].arith
    smooth = interpolate_colours(ar, [s.I for s in shadings], problem.triangle.at)
    return shadings[2].I, smooth
