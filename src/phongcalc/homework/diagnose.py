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
from fractions import Fraction
from functools import cached_property

from phongcalc.errors import ProblemError
from phongcalc.explain.steps import Derivation
from phongcalc.homework.answers import (
    KINDS,
    SPECULAR_KEYS,
    SYMBOLS,
    Given,
    decimals_of,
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
        return all(v.ok for v in self.verdicts)

    @cached_property
    def first_wrong(self) -> Verdict | None:
        """The earliest wrong step; a step the derivation does not have only if nothing else."""
        wrong = [v for v in self.verdicts if not v.ok and v.right is not None]
        wrong = wrong or [v for v in self.verdicts if not v.ok]
        return min(wrong, key=lambda v: v.order) if wrong else None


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


# The check ------------------------------------------------------------------------------------
def reference_derivation(problem: Problem, precision: str = "exact") -> Derivation:
    """The right steps, computed exactly (sympy), or in ``precision`` ("mp:50" for a class:
    the same decimals without loading sympy)."""
    for section in ("sweep", "sphere"):
        # check compares one point's steps: say so, not "wrong"
        if getattr(problem, section) is not None:
            raise ProblemError(
                f"{problem.path}: [{section}] problems cannot be checked (their answer is not "
                "one point's); give a one-point problem file."
            )
    if problem.triangle is not None:  # the mode asked (Phong shading's for all)
        from phongcalc.explain.triangle import checked_answer

        return checked_answer(problem, precision)
    from phongcalc.explain.steps import derive
    from phongcalc.model.engine import shade

    return derive(shade(problem, precision))


GEOMETRY = ("L_hat", "N_dot_L", "R_hat", "H_hat", "R_dot_V", "N_dot_H")  # not the gate's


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

    def __init__(self, problem: Problem, reference=None, evaluated=None, precision="exact"):
        self.problem = problem
        self.reference = reference or reference_derivation(problem, precision)
        self.steps = Steps(self.reference)
        self.lit = lit_channels(self.reference)
        self._evaluated = evaluated
        self._carried: dict = {}
        self._matched: dict = {}

    @property
    def evaluated(self) -> list[tuple[Mistake, Steps]]:
        if self._evaluated is None:
            self._evaluated = evaluate(self.problem, CATALOGUE)
        if self._evaluated and not isinstance(self._evaluated[0][1], Steps):
            problem = self.problem
            self._evaluated = [
                (m, Steps(d, lambda m=m: ungated(problem, m))) for m, d in self._evaluated
            ]
        return self._evaluated

    def verdict(self, g: Given) -> Verdict:
        right, text, order, why = self.steps.get(g.key, g.light)
        ok = right is not None and close(g.value, right, g.tolerance)
        return Verdict(g, right, ok, order, text, why)

    def report(self, givens: list[Given]) -> Report:
        """One row's report: right or wrong per step, and the mistakes that give its numbers."""
        row = tuple(spread(g, self.lit) for g in givens)
        shape = tuple((g.key, g.light, len(g.value)) for g in row)
        rights = [self.steps.get(key, light) for key, light, _ in shape]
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
        from phongcalc.explain.steps import derive
        from phongcalc.model.engine import shade

        out = None
        try:
            if key == "round":
                variation = Variation(round_N_dot_L=variation_or_given)
                out = (Steps(derive(shade(self.problem, "float64", variation))), None)
            else:
                own = own_vector(self.problem, variation_or_given, within)
                if own is not None:
                    changed, variation, why = own
                    out = (Steps(derive(shade(changed, "float64", variation))), why)
        except PhongError:
            out = None
        self._carried[k] = out
        return out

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
    return Grader(problem, reference, evaluated).report(list(givens))


