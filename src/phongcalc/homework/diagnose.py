"""Diagnosing a student's answers: right or wrong per step, the first wrong one, and why.

A student's numbers (:mod:`phongcalc.homework.answers`) are compared with the steps of the one
derivation (:func:`phongcalc.explain.steps.derive`), by the same keys as the JSON output. A
wrong answer is then compared with what each mistake of :mod:`phongcalc.homework.mistakes`
gives, and with what the student's own wrong vector (or rounded N̂·L̂) gives when carried
through the rest of the model. The decisions are made once, in plain floats, by
:class:`Grader`: for one student (``check``) and for each distinct row of a class (``grade``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property

from phongcalc.errors import ProblemError
from phongcalc.explain.steps import Derivation
from phongcalc.homework.answers import KINDS, Given, decimals_of
from phongcalc.homework.lookup import (  # noqa: F401 (step_value: this module's name before)
    Steps,
    close,
    distance,
    lit_channels,
    own_vector,
    spread,
    step_value,
    unchecked_steps,
)
from phongcalc.homework.mistakes import CATALOGUE, Mistake, evaluate, ungated
from phongcalc.model.engine import Variation
from phongcalc.printers.numbers import numbers_text, significant, vector_numbers_text
from phongcalc.problem import Problem


@dataclass(frozen=True)
class Verdict:
    """A given value beside the right one."""

    given: Given
    right: tuple[float, ...] | None  # None: the derivation has no such step
    ok: bool
    order: int  # the step's place in the derivation
    right_text: str = ""
    why_missing: str | None = None


@dataclass(frozen=True)
class Match:
    """A mistake whose numbers are the student's (all of them; or, in a report's ``partial``,
    those of ``explains`` and not those of ``misses``: step labels, N̂·L̂, I (unclamped))."""

    name: str
    explanation: str
    explains: tuple[str, ...] = ()
    misses: tuple[str, ...] = ()


@dataclass(frozen=True)
class Report:
    """The outcome of checking one student's answers."""

    verdicts: tuple[Verdict, ...]
    mistakes: tuple[Match, ...] = ()  # each explains every number given
    reference: Derivation | None = field(default=None, repr=False)
    partial: tuple[Match, ...] = ()  # none explains all: those explaining the most, from the
    # first wrong step on (the rest is then a slip)

    @cached_property  # a class of 10⁵ asks often
    def ok(self) -> bool:
        """Every step checked is right, and one at least is checked (a step that cannot be
        checked is neither right nor wrong: it is said so, never blamed)."""
        checked = [v for v in self.verdicts if v.right is not None]
        return bool(checked) and all(v.ok for v in checked)

    @cached_property
    def answer(self) -> Verdict:
        """The verdict a class's table shows as the answer: the last step checked (the final
        colour where it is given), not a step that cannot be checked."""
        checked = [v for v in self.verdicts if v.right is not None]
        return (checked or list(self.verdicts))[-1]

    @cached_property
    def checked(self) -> bool:
        """Whether one value at least can be checked here (else the row is neither right nor
        wrong: :attr:`not_checked` says why)."""
        return any(v.right is not None for v in self.verdicts)

    @cached_property
    def not_checked(self) -> str | None:
        """Why none of the values can be checked ("N̂·L̂: Gouraud shading computes …"); None
        where one is."""
        if self.checked:
            return None
        return "; ".join(dict.fromkeys(f"{v.given.label}: {v.why_missing}"
                                       for v in self.verdicts))

    @cached_property
    def first_wrong(self) -> Verdict | None:
        """The earliest wrong step checked; never a step that cannot be checked (where none
        can, nothing is right or wrong)."""
        wrong = [v for v in self.verdicts if not v.ok and v.right is not None]
        return min(wrong, key=lambda v: v.order) if wrong else None


# The check ------------------------------------------------------------------------------------
def reference_derivation(problem: Problem, precision: str = "exact",
                         vertex: int | None = None) -> Derivation:
    """The right steps, computed exactly (sympy), or in ``precision`` ("mp:50" for a class:
    the same decimals without loading sympy); a triangle's are its checked mode's (Gouraud's
    vertex ``vertex``'s steps first, where one is named)."""
    for section in ("sweep", "sphere"):
        # check compares one point's steps: say so, not "wrong"
        if getattr(problem, section) is not None:
            raise ProblemError(
                f"{problem.path}: [{section}] problems cannot be checked (their answer is not "
                "one point's); give a one-point problem file."
            )
    if problem.triangle is not None:  # the mode asked (Phong shading's for all)
        from phongcalc.explain.triangle import checked_answer

        return checked_answer(problem, precision, vertex)
    from phongcalc.explain.steps import derive
    from phongcalc.model.engine import shade

    return derive(shade(problem, precision))


def matches_steps(steps: Steps, found: list[Verdict]) -> bool:
    """``steps`` (a mistake's derivation) has the student's every value, and explains each
    wrong one.

    A value matches within the rounding the student stated; a wrong value is explained when
    the mistake's number is off the right one and explains at least half of the error.
    """
    for v in found:
        g = v.given
        got = steps.get(g.key, g.light)[0]
        if got is None or len(got) != len(g.value) or not close(g.value, got, g.rounding):
            return False
        if not v.ok and v.right is not None:
            if distance(got, v.right) <= g.tolerance:
                return False
            if distance(got, g.value) > distance(v.right, g.value) / 2:
                return False  # the mistake must explain at least half of the error
    return True


class Grader:
    """The right steps and the catalogue of one problem (or variant), computed once; then any
    number of students' answers.

    One diagnosis, in plain floats (``check --answer`` loads no numpy): :meth:`report` decides
    one row; :meth:`reports` decides each distinct row of a class once, and students with the
    same answers share its report.
    """

    def __init__(self, problem: Problem, reference=None, evaluated=None, precision="exact",
                 vertex: int | None = None, vertex_place: str = "vertex",
                 vertex_hint: str | None = None):
        self.problem = problem
        self.vertex = vertex  # a Gouraud triangle's vertex the point steps are for
        self.reference = reference or reference_derivation(problem, precision, vertex)
        self.unchecked = unchecked_steps(problem, vertex, vertex_place, vertex_hint)
        self.steps = Steps(self.reference)
        self.lit = lit_channels(self.reference)
        self._evaluated = evaluated
        self._carried: dict = {}
        self._matched: dict = {}

    @property
    def evaluated(self) -> list[tuple[Mistake, Steps]]:
        if self._evaluated is None:
            self._evaluated = evaluate(self.problem, CATALOGUE, vertex=self.vertex)
        if self._evaluated and not isinstance(self._evaluated[0][1], Steps):
            problem, vertex = self.problem, self.vertex
            self._evaluated = [
                (m, Steps(d, lambda m=m: ungated(problem, m, vertex=vertex)))
                for m, d in self._evaluated
            ]
        return self._evaluated

    def right(self, key: str, light: int | None):
        """(numbers, text, order, why-missing) of the right step, as :func:`step_value`; a
        step the answer asked cannot check (:func:`unchecked_steps`) has none."""
        if key in self.unchecked:
            return None, "", len(self.reference.steps), self.unchecked[key]
        return self.steps.get(key, light)

    def verdict(self, g: Given) -> Verdict:
        right, text, order, why = self.right(g.key, g.light)
        ok = right is not None and close(g.value, right, g.tolerance)
        return Verdict(g, right, ok, order, text, why)

    def report(self, givens: list[Given]) -> Report:
        """One row's report: right or wrong per step, and the mistakes that give its numbers."""
        row = tuple(spread(g, self.lit) for g in givens)
        shape = tuple((g.key, g.light, len(g.value)) for g in row)
        rights = [self.right(key, light) for key, light, _ in shape]
        has_right = [r[0] is not None and len(r[0]) == shape[j][2] for j, r in enumerate(rights)]
        ok = [
            has_right[j]
            and all(
                abs(a - float(b)) <= g.tolerance + 1e-12
                for a, b in zip(g.value, r[0], strict=True)
            )
            for j, (g, r) in enumerate(zip(row, rights, strict=True))
        ]
        wrong_any = any(has_right[j] and not ok[j] for j in range(len(shape)))
        found = [
            Verdict(g, r[0], ok[j], r[2], r[1], r[3])
            for j, (g, r) in enumerate(zip(row, rights, strict=True))
        ]
        found.sort(key=lambda v: v.order)
        report = Report(tuple(found), reference=self.reference)
        if report.ok or not wrong_any:
            return report
        wrong = [v for v in found if not v.ok and v.right is not None]
        if all(close(v.given.value, v.right, v.given.rounding) for v in wrong):
            # every wrong number is the right one to the digits given: rounding explains all
            # of them, and no mistake the student may not have made is named
            explained = self.rounding(found) or [under_rounded(v) for v in wrong]
            return replace(report, mistakes=tuple(explained))
        hits = [
            Match(mistake.name, mistake.explanation)
            for mistake, steps in self.evaluated
            if self.mistake_match(steps, row, has_right, ok)
        ]
        extra = self.carried_forward(found) + self.rounding(found)
        mistakes = merged(hits, extra)
        if mistakes:
            return replace(report, mistakes=mistakes)
        return replace(report, partial=self.partial(row, has_right, ok, rights))

    def partial(self, row, has_right, ok, rights) -> tuple[Match, ...]:
        """The mistakes giving the most of the student's numbers, where none gives all: each
        must give the first wrong one (the rest is then a slip)."""
        if len(row) < 2:  # one number: a mistake gives it, or not
            return ()
        wrong = [j for j in range(len(row)) if has_right[j] and not ok[j]]
        first = min(wrong, key=lambda j: rights[j][2])
        scored = []
        for mistake, steps in self.evaluated:
            if not self.step_match(steps, row[first], True):  # most fail here: no more asked
                continue
            hit = [j == first or self.step_match(steps, row[j], has_right[j] and not ok[j])
                   for j in range(len(row))]
            if sum(hit) < len(row):
                scored.append((sum(hit), mistake, hit))
        if not scored:
            return ()
        best = max(n for n, _, _ in scored)
        order = sorted(range(len(row)), key=lambda j: rights[j][2])
        return tuple(
            Match(
                mistake.name,
                mistake.explanation,
                tuple(row[j].label for j in order if hit[j]),
                tuple(row[j].label for j in order if not hit[j]),
            )
            for n, mistake, hit in scored
            if n == best
        )

    def mistake_match(self, steps: Steps, row, has_right, ok) -> bool:
        """Whether this mistake's steps give every value of the row (within the student's
        rounding), explaining each wrong one (see :func:`matches_steps`)."""
        return all(  # the last value first: a mistake changes the final answer most often
            self.step_match(steps, row[j], has_right[j] and not ok[j])
            for j in range(len(row) - 1, -1, -1)
        )

    def step_match(self, steps: Steps, g: Given, wrong: bool) -> bool:
        """One value of a row against one mistake's step, decided once per distinct value (a
        class's rows share most of their cells)."""
        k = (id(steps), g.key, g.light, g.value, g.rounding, g.tolerance, wrong)
        hit = self._matched.get(k)
        if hit is None:
            hit = self._matched[k] = self.step_matches(steps, g, wrong)
            if len(self._matched) > 500_000:
                self._matched.clear()
        return hit

    def step_matches(self, steps: Steps, g: Given, wrong: bool) -> bool:
        M = steps.floats(g.key, g.light)
        if M is None or len(M) != len(g.value):
            return False
        rounding = g.rounding * len(M) if len(g.rounding) == 1 else g.rounding  # one: all
        for a, m, r in zip(g.value, M, rounding, strict=True):
            if abs(a - m) > r + 1e-12:
                return False
        if not wrong:
            return True
        R = self.steps.floats(g.key, g.light)  # the mistake must be off the right value and
        off = max(abs(m - r) for m, r in zip(M, R, strict=True)) > g.tolerance
        half = max(abs(m - a) for m, a in zip(M, g.value, strict=True)) <= max(  # explain at
            abs(r - a) for r, a in zip(R, g.value, strict=True)  # least half of the error
        ) / 2
        return off and half

    def reports(self, rows: list[list[Given]]) -> list[Report]:
        """A report per row of givens, in order; rows with the same values share one report
        (a class of 10⁵ writes a few hundred distinct answers), each decided by :meth:`report`."""
        unique: dict = {}
        same: dict = {}  # rows of the very same Given objects (read once): one lookup
        out = []
        for givens in rows:
            ids = tuple(map(id, givens))
            report = same.get(ids)
            if report is None:
                spread_ = tuple(spread(g, self.lit) for g in givens)
                k = tuple((g.key, g.light, g.value, g.tolerance, g.rounding) for g in spread_)
                report = unique.get(k)
                if report is None:
                    report = unique[k] = self.report(list(givens))
                same[ids] = report
            out.append(report)
        return out

    def carried(self, key, variation_or_given, within=False):
        """A derivation carried through from a student's own value, computed once per value."""
        k = (key, variation_or_given, within)
        if k in self._carried:
            return self._carried[k]
        from phongcalc.errors import PhongError
        from phongcalc.model.engine import shade

        out = None
        try:
            if key == "round":
                variation = Variation(round_N_dot_L=variation_or_given)
                d = self.answer_of(lambda sub, _: shade(sub, "float64", variation))
                out = None if d is None else (Steps(d), None)
            else:
                out = self.carried_vector(variation_or_given, within)
        except PhongError:
            out = None
        self._carried[k] = out
        return out

    def answer_of(self, shade_point):
        """The answer's derivation with its point (a triangle's: each point of its checked
        mode) shaded by ``shade_point(problem, which)``."""
        if self.problem.triangle is None:
            from phongcalc.explain.steps import derive

            shading = shade_point(self.problem, None)
            return None if shading is None else derive(shading)
        from phongcalc.explain.triangle import point_answer

        return point_answer(self.problem, shade_point, self.vertex)

    def carried_vector(self, g: Given, within: bool):
        """A student's own N̂, L̂ or V̂ carried through the rest, at the point it is given for
        (a triangle's: the checked mode's point, Gouraud's named vertex); (Steps, why)."""
        from phongcalc.model.engine import shade

        made: dict = {}

        def shade_point(sub, which):
            if which != self.own_point():
                return shade(sub, "float64")
            own = own_vector(sub, g, within)
            if own is None:
                return None
            changed, variation, made["why"] = own
            return shade(changed, "float64", variation)

        d = self.answer_of(shade_point)
        return None if d is None or "why" not in made else (Steps(d), made["why"])

    def own_point(self):
        """Which point of the answer a student's vector is for (see :meth:`answer_of`)."""
        if self.problem.triangle is None:
            return None
        from phongcalc.model.triangle import checked_mode

        mode = checked_mode(self.problem)
        return self.vertex if mode == "gouraud" else mode

    def carried_forward(self, found: list[Verdict]) -> list[Match]:
        """The student's wrong N̂, L̂ or V̂, carried through the model, explains the rest."""
        out = []
        for v in found:
            if v.given.key not in ("N_hat", "L_hat", "V_hat") or v.right is None:
                continue
            if distance(v.given.value, v.right) < 1e-9:  # the right vector: nothing to carry
                continue
            g = v.given
            key = (g.key, g.light, g.value, g.tolerance, g.rounding)
            got = self.carried(key, g, v.ok)
            if got is None:
                continue
            steps, why = got
            rest = [w for w in found if w is not v]
            if rest and any(not w.ok for w in rest) and matches_steps(steps, rest):
                out.append(Match(f"own_{g.key}", why))
        return out

    def rounding(self, found: list[Verdict]) -> list[Match]:
        """A rounded N̂, L̂ or N̂·L̂ (the lecture's 0.7 for 1/√2), carried through correctly."""
        rounded = [
            v for v in found
            if v.given.key in ROUNDABLE and v.right is not None and not v.ok
            and close(v.given.value, v.right, v.given.rounding)
        ]
        if not rounded:
            return []
        rest = [w for w in found if w not in rounded]
        if not any(not w.ok and w.right is not None for w in rest):
            return [under_rounded(v) for v in rounded]
        for v in rounded:
            g = v.given
            candidates = []
            if g.key in ("N_hat", "L_hat"):
                key = (g.key, g.light, g.value, g.tolerance, g.rounding)
                candidates.append(self.carried(key, g, True))
            candidates.append(self.carried("round", decimals_of(g)))
            for got in candidates:
                if got is not None and matches_steps(got[0], rest):
                    name = "N_dot_L_rounded" if got[1] is None else f"{g.key}_rounded"
                    if got[1] is None and decimals_of(g) > 1:
                        name += f"_{decimals_of(g)}"
                    return [Match(name, rounding_text(rounded, rest, got[1] is None))]
        return []


ROUNDABLE = ("N_hat", "L_hat", "N_dot_L")


def under_rounded(v: Verdict) -> Match:
    """A number that is right to the digits the student gave, but not within the tolerance:
    "rounded to N decimals", and how many the tolerance asks for."""
    d = decimals_of(v.given)
    tol = v.given.tolerance
    needed = max(d + 1, math.ceil(-math.log10(2 * tol) - 1e-9)) if tol > 0 else d + 1
    text = vector_numbers_text if KINDS[v.given.key] == "vector" else numbers_text
    return Match(
        f"{v.given.key}_rounded",
        f"{v.given.label} = {v.given.text.strip()} is the right value {text(v.right, 6)} rounded "
        f"to {d} decimal{'s' if d != 1 else ''}: right to the digits given, but the tolerance "
        f"(±{significant(tol, 3)}) asks for {needed} decimals; keep more digits.",
    )


def rounding_text(rounded: list[Verdict], rest, via_dot: bool = True) -> str:
    """What was rounded, the digits lost, and what carrying it through gave."""
    parts = []
    for v in rounded:
        d = decimals_of(v.given)
        lost = distance(v.given.value, v.right)
        text = vector_numbers_text if KINDS[v.given.key] == "vector" else numbers_text
        right, mine = text(v.right, 6), text(v.given.value)
        parts.append(
            f"{v.given.label} = {mine} is {right} rounded to {d} "
            f"decimal{'s' if d != 1 else ''} ({significant(lost, 2)} lost)"
        )
    head = "; ".join(parts)
    final = [w for w in rest if not w.ok and w.right is not None]
    tail = ""
    if final:
        w = final[-1]
        tail = (
            f" that gives {w.given.label} = {numbers_text(w.given.value)} where the unrounded "
            f"value gives {numbers_text(w.right, 6)}"
        )
    how = "N̂·L̂ rounded" if via_dot else "the rounded vector"
    return (
        f"Rounding, as the lecture does for 1/√2 ≈ 0.7: {head}. Carried through correctly with "
        f"{how},{tail}. Keep at least 4 significant digits until the final answer."
    )


def merged(hits: list[Match], extra: list[Match]) -> tuple[Match, ...]:
    """The catalogue's hits and the student's own values; a richer explanation of the same
    name (a rounding with its digits) replaces the catalogue's."""
    out = {m.name: m for m in hits}
    for m in extra:
        out[m.name] = m
    return tuple(out.values())


def check(
    problem: Problem,
    givens: list[Given],
    reference: Derivation | None = None,
    evaluated: list[tuple[Mistake, Derivation]] | None = None,
    vertex: int | None = None,
    vertex_place: str = "vertex",
) -> Report:
    """Check ``givens`` against the problem; diagnose the mistakes a wrong answer matches.

    ``reference`` and ``evaluated`` (the catalogue under
    :func:`phongcalc.homework.mistakes.evaluate`) may
    be computed once and passed in when grading many students on one problem (or use a
    :class:`Grader`).

    >>> from phongcalc.homework.answers import given
    >>> from phongcalc.input.toml import load_problem
    >>> p = load_problem("problems/q08-point-p.toml")
    >>> r = check(p, [given("I_unclamped", "0.5443", 0.005)])
    >>> r.ok, [m.name for m in r.mistakes]
    (False, ['V_reversed', 'R_negated', 'exponent_on_k_s'])
    """
    return Grader(problem, reference, evaluated, vertex=vertex,
                  vertex_place=vertex_place).report(list(givens))


