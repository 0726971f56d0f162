"""A triangle's answer: a derivation per shading mode, and what made the modes differ.

:func:`solve_triangle` shades each mode asked with the one point model
(:mod:`phongcalc.model.triangle` has the conventions): flat is one derivation at the centroid,
after the face normal; Gouraud is the three vertex derivations, then the interpolation of their
unclamped colours and the clamp; Phong shading is the derivation at the interpolated point,
after the interpolation of P and N. The record, :class:`TriangleAnswer`, holds those
derivations and the sentences that compare them; the printers show it.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from phongcalc.explain.steps import Builder, Derivation, derive
from phongcalc.explain.values import Arg, plain_floats
from phongcalc.model import triangle as tm
from phongcalc.printers.base import Printable
from phongcalc.printers.numbers import g4, triple_text
from phongcalc.problem import Problem

LABELS = {"flat": "flat shading", "gouraud": "Gouraud shading", "phong": "Phong shading"}


@dataclass(frozen=True)
class TriangleAnswer(Printable):
    """The modes asked of a ``[triangle]``: their derivations, in order, and the comparison."""

    problem: Problem
    precision: str
    flat: Derivation | None = None
    vertices: tuple[Derivation, ...] = ()  # Gouraud's three vertex derivations
    gouraud: Derivation | None = None  # the interpolation and the clamp
    phong: Derivation | None = None
    comparison: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    checks: dict = field(default_factory=dict)
    expected: dict = field(default_factory=dict)

    def mode(self, name: str) -> Derivation | None:
        return getattr(self, name)

    @property
    def modes(self) -> tuple[str, ...]:
        return self.problem.triangle.modes

    @property
    def I(self) -> tuple[float, ...]:  # noqa: E743 - the lecture's name
        """The colour of the mode ``[expected]`` is checked against (Phong shading's for all)."""
        return self.mode(tm.checked_mode(self.problem)).I

    def value(self, key: str, light: int | None = None):
        """A value of the checked mode's derivation (as :meth:`Derivation.value`)."""
        return self.mode(tm.checked_mode(self.problem)).value(key, light)

    def derivations(self):
        """(label, Derivation) in the order they are derived."""
        out = []
        if self.flat is not None:
            out.append(("flat shading (the face normal at the centroid)", self.flat))
        for i, d in enumerate(self.vertices):
            out.append((f"Gouraud shading, vertex {i}", d))
        if self.gouraud is not None:
            out.append(("Gouraud shading, the interpolation", self.gouraud))
        if self.phong is not None:
            out.append(("Phong shading (the interpolated normal)", self.phong))
        return out


def mode_shading(problem: Problem, precision: str):
    """(shading, reference, notes) of one point in the precision asked."""
    from phongcalc.model.engine import reference_shading, shade, shade_exact

    if precision == "exact":
        shading, notes = shade_exact(problem)
        return shading, None, notes
    reference, why = reference_shading(problem)
    return shade(problem, precision), reference, (why,) if why else ()


def with_steps(d: Derivation, before: list, notes: dict | None = None) -> Derivation:
    """The derivation with ``before`` in front and notes added to its steps of a key."""
    steps = list(d.steps)
    for k, step in enumerate(steps):
        if notes and step.key in notes and step.value is not None:
            steps[k] = step._replace(notes=step.notes + (notes.pop(step.key),))
    return replace(d, steps=tuple(before) + tuple(steps))


def vertex_args(b, points, name: str, kind: str = "vector") -> list[Arg]:
    return [Arg(f"{name}{i}", f"{name}{i}", b.fmt.given(p, kind)) for i, p in enumerate(points)]


def weight_args(b, w) -> list[Arg]:
    return [Arg(f"w{i}", f"w{i}", b.fmt.given(x, "scalar")) for i, x in enumerate(w)]


def flat_derivation(problem: Problem, precision: str):
    sub = tm.flat_problem(problem)
    shading, ref, notes = mode_shading(sub, precision)
    b = Builder(shading, ref)
    tri = problem.triangle
    N, turned = tm.face_normal(problem)
    total = b.fmt.given(tm.weighted(tri.normals, (1, 1, 1)), "vector")
    b.add("face_normal", "The face normal", b.fmt.given(N, "vector"), "vector",
          args=(*vertex_args(b, tri.positions, "p"), Arg("n_sum", "Σ nᵢ", total)),
          notes=[f"Turned to the side of the vertex normals' sum Σ nᵢ = {total.text}: "
                 "−(p1 − p0) × (p2 − p0)." if turned else
                 f"On the side of the vertex normals' sum Σ nᵢ = {total.text} already."])
    b.add("centroid", "The centroid, where the face is lit", b.fmt.given(sub.P, "vector"),
          "vector", args=tuple(vertex_args(b, tri.positions, "p")),
          notes=["V = eye − centroid; one colour for the whole face."])
    d = derive(shading, ref)
    return replace(with_steps(d, b.steps), warnings=d.warnings + tuple(notes))


def phong_derivation(problem: Problem, precision: str):
    sub = tm.phong_problem(problem)
    shading, ref, notes = mode_shading(sub, precision)
    b = Builder(shading, ref)
    tri = problem.triangle
    w = weight_args(b, tri.at)
    b.add("P_interp", "The point asked, interpolated", b.fmt.given(sub.P, "vector"), "vector",
          args=(*vertex_args(b, tri.positions, "p"), *w))
    b.add("N_interp", "The normal, interpolated", b.fmt.given(sub.N, "vector"), "vector",
          args=(*vertex_args(b, tri.normals, "n"), *w),
          notes=["Phong shading renormalizes it next: the interpolated normal is not of unit "
                 "length."])
    d = derive(shading, ref)
    return replace(with_steps(d, b.steps), warnings=d.warnings + tuple(notes))


def gouraud_derivations(problem: Problem, precision: str):
    """The three vertex derivations, and the interpolation as a derivation of its own."""
    from phongcalc.model.engine import reference_shading

    shadings, said = tm.shade_vertices(problem, precision)
    refs, notes = [None] * 3, list(said)
    if precision != "exact":
        for i in range(3):
            refs[i], why = reference_shading(tm.vertex_problem(problem, i))
            notes += [why] if why else []
    if any(r is None for r in refs):
        refs = [None] * 3
    vertices = tuple(derive(s, r) for s, r in zip(shadings, refs, strict=True))
    return vertices, interpolation(problem, shadings, refs, vertices, notes)


def interpolation(problem: Problem, shadings, refs, vertices, notes) -> Derivation:
    """Gouraud's interpolation of the vertices' unclamped colours and the clamp, as a
    derivation of its own (``refs`` the vertices' reference shadings, or Nones)."""
    w = problem.triangle.at
    mixed = tm.gouraud_of(shadings, w)
    ref = tm.gouraud_of(refs, w) if refs[0] is not None else None
    b = Builder(shadings[0], refs[0])
    colours = [Arg(f"I{i}", f"I{i}", d.value("I_unclamped")) for i, d in enumerate(vertices)]
    b.add("gouraud", "Interpolate the vertices' unclamped colours", mixed.I_unclamped, "colour",
          ref and ref.I_unclamped, args=(*colours, *weight_args(b, w)),
          notes=["Gouraud interpolates the colours before the clamp."])
    b.add("I", "Clamp to [0, 1] for display", mixed.I, "colour", ref and ref.I,
          (Arg("I_unclamped", "I", b.value("gouraud")),))
    checks, expected = replay(problem, "gouraud", plain_floats(shadings[0].arith, mixed.I),
                              plain_floats(shadings[0].arith, mixed.I_unclamped))
    d = Derivation(
        file=problem.path, title="Gouraud shading: the interpolation", model=problem.model,
        precision=shadings[0].precision, steps=tuple(b.steps),
        plan=("I = Σ wᵢIᵢ of the vertices' unclamped colours, then the clamp.",),
        effects=(), skipped={}, warnings=tuple(notes), checks=checks, expected=expected,
    )
    return d


def replay(problem: Problem, mode: str, I, I_unclamped):
    """The file's [expected] checks where ``mode`` is the one it is about."""
    if problem.expected is None or tm.checked_mode(problem) != mode:
        return {}, {}
    checks, expected = {}, {}
    tol = float(problem.expected.tolerance)
    for key, got in (("I", I), ("I_unclamped", I_unclamped)):
        want = getattr(problem.expected, key)
        if want is not None:
            expected[key] = tuple(float(x) for x in want)
            checks[key] = all(abs(g - x) <= tol for g, x in zip(got, expected[key], strict=True))
    return checks, expected


def solve_triangle(problem: Problem, precision: str = "exact") -> TriangleAnswer:
    """Every mode asked of the triangle, derived, and compared."""
    parts: dict = {}
    modes = problem.triangle.modes
    if "flat" in modes:
        parts["flat"] = flat_derivation(problem, precision)
    if "gouraud" in modes:
        parts["vertices"], parts["gouraud"] = gouraud_derivations(problem, precision)
    if "phong" in modes:
        parts["phong"] = phong_derivation(problem, precision)
    answer = TriangleAnswer(problem, precision, **parts, warnings=problem.warnings)
    checked = answer.mode(tm.checked_mode(problem))
    return replace(answer, comparison=compare_modes(answer), checks=dict(checked.checks),
                   expected=dict(checked.expected))


# What made the modes differ ------------------------------------------------------------------
def light_values(d: Derivation, key: str, lights: int) -> list:
    out = []
    for i in range(lights):
        v = d.value(key, i)
        out.append(None if v is None else v.decimal)
    return out


def brightness(colour) -> float:
    return sum(colour)


def compare_modes(a: TriangleAnswer) -> tuple[str, ...]:
    """Sentences: each mode's colour, and the effect that made them differ."""
    out = [", ".join(f"{LABELS[m]} gives I = {triple_text(a.mode(m).I)}" for m in a.modes) + "."]
    lights = len(a.problem.lights)
    spec = "R̂·V̂" if a.problem.model == "phong" else "N̂·Ĥ"
    if a.phong is not None and a.vertices:
        phong_spec = [s or (0, 0, 0) for s in light_values(a.phong, "specular", lights)]
        for i in range(lights):
            at_vertices = [light_values(d, "specular", lights)[i] or (0, 0, 0)
                           for d in a.vertices]
            inside, best = brightness(phong_spec[i]), max(brightness(s) for s in at_vertices)
            if inside > best + 1e-12:
                out.append(
                    f"A highlight inside the face (light {i + 1}): Phong shading's specular term "
                    f"here is {triple_text(phong_spec[i])}, more than at any vertex (at most "
                    f"{triple_text(max(at_vertices, key=brightness))}), so Gouraud's "
                    "interpolation of the vertex colours misses it."
                )
            signs = [d.value("N_dot_L", i) for d in a.vertices]
            lit = [s is not None and s.decimal > 0 for s in signs]
            if any(lit) and not all(lit):
                which = ", ".join(str(k) for k, x in enumerate(lit) if x)
                out.append(
                    f"Light {i + 1} crosses the terminator on the face: N̂·L̂ > 0 at vertex "
                    f"{which} only, so the vertices' colours are clamped at max(0, N̂·L̂) on "
                    "one side and interpolated across the edge of the light."
                )
    if a.flat is not None and a.phong is not None:
        for i in range(lights):
            f, p = a.flat.value("N_dot_L", i), a.phong.value("N_dot_L", i)
            if f is not None and p is not None and (f.decimal > 0) != (p.decimal > 0):
                away = f.decimal <= 0
                outcome = ("flat shading leaves the face unlit by it" if away
                           else "only flat shading is lit by it")
                out.append(
                    f"Light {i + 1}: the face normal turns {'away from' if away else 'toward'} "
                    f"it (N̂·L̂ = {g4(f.decimal)} flat) while the interpolated normal gives "
                    f"N̂·L̂ = {g4(p.decimal)}, so {outcome}."
                )
    if len(out) == 1 and len(a.modes) > 1:
        out.append(f"No highlight inside the face and no terminator across it: the modes differ "
                   f"only by how the normal and V vary over the face ({spec} and N̂·L̂ change "
                   "smoothly).")
    return tuple(out)


# What ``phongcalc check`` compares a triangle's answer with -----------------------------------
# A mode's steps are those of the points it lights: flat shading's at the centroid (after the
# face normal), Phong shading's at the interpolated point; Gouraud shading's at each vertex, one
# vertex at a time (``vertex``: its N̂, L̂, … and its unclamped colour, the key ``vertex_I``),
# then the interpolation of the three colours and the clamp.
def gouraud_steps(d: Derivation, vertices, vertex: int | None = None) -> Derivation:
    """The interpolation ``d`` with its sum also under ``I_unclamped`` (the key a student's
    unclamped answer is looked up by), after vertex ``vertex``'s own steps where one is
    named (its colour as ``vertex_I``; its clamp left out: Gouraud interpolates before it)."""
    total = next(s for s in d.steps if s.key == "gouraud")
    steps = d.steps + (total._replace(key="I_unclamped"),)
    if vertex is None:
        return replace(d, steps=steps)
    own = tuple(
        s._replace(key="vertex_I", title=f"The colour at vertex {vertex}, unclamped")
        if s.key == "I_unclamped" else s
        for s in vertices[vertex].steps if s.key != "I"
    )
    return replace(d, steps=own + steps)


def mode_answer(problem: Problem, mode: str, precision: str = "float64",
                vertex: int | None = None) -> Derivation:
    """The derivation of one mode, for checking: flat's and Phong shading's as derived;
    Gouraud's as :func:`gouraud_steps` has it."""
    if mode == "flat":
        return flat_derivation(problem, precision)
    if mode == "phong":
        return phong_derivation(problem, precision)
    vertices, d = gouraud_derivations(problem, precision)
    return gouraud_steps(d, vertices, vertex)


def checked_answer(problem: Problem, precision: str = "exact",
                   vertex: int | None = None) -> Derivation:
    """The mode a triangle's answer is checked against (the one asked; Phong shading's for
    ``all``), with Gouraud's vertex ``vertex``'s steps where one is named."""
    mode = tm.checked_mode(problem)
    d = mode_answer(problem, mode, precision, vertex)
    label = LABELS[mode] + (f", vertex {vertex}" if vertex is not None else "")
    return replace(d, title=f"{problem.title} ({label})")


def point_answer(problem: Problem, shade_point, vertex: int | None = None) -> Derivation | None:
    """The checked mode's steps with each of its points shaded by ``shade_point(sub, which)``
    (``which``: "flat", "phong" or a vertex's index; it returns a Shading, or None where it
    gives none): a mistake made at every point of the mode, or a student's own vector at the
    point it is given for. None where a point gives none."""
    mode = tm.checked_mode(problem)
    if mode != "gouraud":
        sub = tm.flat_problem(problem) if mode == "flat" else tm.phong_problem(problem)
        shading = shade_point(sub, mode)
        return None if shading is None else derive(shading)
    shadings = [shade_point(tm.vertex_problem(problem, i), i) for i in range(3)]
    if any(s is None for s in shadings):
        return None
    vertices = [derive(s) for s in shadings]
    return gouraud_steps(interpolation(problem, shadings, [None] * 3, vertices, ()), vertices,
                         vertex)
