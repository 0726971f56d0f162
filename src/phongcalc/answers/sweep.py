"""A sweep's answer: its samples, their key points and the derivations a handout shows.

:class:`SweepAnswer` holds the samples of :func:`phongcalc.model.samples.shade_sweep` (one engine
for every number), their key points (where each term peaks, the mirror point, where the total
clamps) and, on request, the full derivation at the diffuse peak and at each mirror point. It
holds values only: the printers of :mod:`phongcalc.printers` show it in every format.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from fractions import Fraction

from phongcalc.lazy import lazy_module
from phongcalc.model.samples import KeyPoint, SweepSamples, batch_precision, key_points, shade_sweep
from phongcalc.printers.base import Printable
from phongcalc.printers.numbers import g4, triple_text
from phongcalc.problem import POINT, Problem, Sweep, sub

np = lazy_module("numpy", globals(), "np")


def point_derivation(problem: Problem, precision: str):
    """The derivation of the point the file stands for (its keys keep the JSON contract)."""
    from phongcalc.explain.steps import derive
    from phongcalc.model.engine import shade

    point = replace(problem, expected=None)  # the file's [expected] is about the sweep/sphere
    reference = None if precision == "exact" else shade(point, "mp:50")
    return derive(shade(point, precision), reference)


def colour_list(c) -> list[float]:
    return [float(x) for x in c]


def scene_plan(p: Problem) -> tuple[str, ...]:
    """The scene's effect plan (for every point, not the one the file stands for)."""
    from phongcalc.model.plan import plan_scene

    sentences = plan_scene(p, point=False).sentences
    if p.occluders:
        sentences += (f"{len(p.occluders)} occluder(s) cast shadows.",)
    return sentences


def matches(got, want, tolerance) -> bool:
    return bool(np.all(np.abs(np.asarray(got, float) - np.asarray(want, float)) <= tolerance))


@dataclass
class SweepAnswer(Printable):
    """``solve`` on a sweep: the samples, their key points and the point derivation.

    As every answer of :func:`phongcalc.solve`: ``.I`` is the colour shown at the brightest
    sample (floats), ``.warnings`` the problem's, and it prints itself through the printers
    (``print()``, Jupyter's ``_repr_markdown_`` and ``_repr_latex_``).
    """

    run: SweepSamples
    points: list[KeyPoint]
    precision_asked: str  # for the point derivation, made only when a printer asks for it
    checks: dict[str, bool] = field(default_factory=dict)
    expected: dict[str, list[float]] = field(default_factory=dict)

    @property
    def problem(self) -> Problem:
        return self.run.problem

    @property
    def picture_precision(self) -> str:
        return self.run.precision

    @property
    def I(self) -> tuple[float, ...]:  # noqa: E743 - the lecture's name
        """The displayed colour at the brightest sample."""
        return tuple(colour_list(self.peak()[2]))

    @property
    def warnings(self) -> tuple[str, ...]:
        return self.problem.warnings

    @property
    def plan(self) -> tuple[str, ...]:
        """The scene's effect plan, for every sample."""
        return scene_plan(self.problem)

    def peak(self) -> tuple[int, np.ndarray, np.ndarray]:
        """The sample where the total (largest channel, before clamping) is largest."""
        k = int(np.argmax(self.run.I_unclamped.max(axis=-1)))
        return k, self.run.I_unclamped[k], self.run.I[k]

    def point_derivation(self):
        """The derivation at the file's own point (the JSON's point keys)."""
        return point_derivation(self.problem, self.precision_asked)

    def sample_points(self) -> list[tuple[str, int]]:
        """(label, sample) of the places a handout derives in full: the diffuse peak and each
        light's mirror point (the sample nearest it)."""
        run, out = self.run, []
        size = run.diffuse.max(axis=-1)
        if size.max() > 0:
            k = int(np.argmax(size))
            out.append((f"the diffuse peak ({run.axis or 's'} = {g4(run.x[k])})", k))
        for i, dots in enumerate(run.R_dot_V):
            if dots is None:
                continue
            k = int(np.argmax(dots))
            which = f", light {i + 1}" if len(run.R_dot_V) > 1 else ""
            label = f"the mirror point{which} ({run.axis or 's'} = {g4(run.x[k])})"
            if all(k != j for _, j in out):
                out.append((label, k))
        return out

    def derivations(self):
        """(label, Derivation) at each of :meth:`sample_points`, in the asked precision."""
        return [
            (label, point_derivation(sweep_sample(self.problem, k), self.precision_asked))
            for label, k in self.sample_points()
        ]


def sweep_sample(problem: Problem, k: int) -> Problem:
    """The point problem at sample k of a sweep, exactly: P = from + (to − from)·k/(steps − 1)."""
    sweep: Sweep = problem.sweep
    t = Fraction(k, sweep.steps - 1)
    P = tuple(a + (b - a) * t for a, b in zip(sweep.start, sweep.stop, strict=True))
    V = sub(problem.eye, P) if problem.eye is not None else problem.V
    title = f"{problem.title}, at P = {triple_text(P)}"
    return replace(problem, P=P, V=V, title=title, **POINT, expected=None)


def solve_sweep(problem: Problem, precision: str) -> SweepAnswer:
    """Shade the sweep; its ``[expected]`` I and I_unclamped are those of its brightest sample."""
    run = shade_sweep(problem, batch_precision(precision))
    answer = SweepAnswer(run, key_points(run), precision)
    if problem.expected is not None:
        k, unclamped, clamped = answer.peak()
        tol = float(problem.expected.tolerance)
        for key, got in (("I", clamped), ("I_unclamped", unclamped)):
            want = getattr(problem.expected, key)
            if want is not None:
                answer.expected[key] = colour_list(want)
                answer.checks[key] = matches(got, answer.expected[key], tol)
    return answer

