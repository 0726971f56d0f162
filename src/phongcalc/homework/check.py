"""Checking a student's answer: right or wrong, the first step that goes astray, and why.

A student's numbers are compared with the steps of the one derivation
(:func:`phongcalc.explain.steps.
derive`), by the same keys as the JSON output (``N_hat``, ``N_dot_L``, ``I_unclamped``, ...).
A wrong answer is then compared with what each mistake of :mod:`phongcalc.homework.mistakes` gives,
and
with what the student's own wrong vector gives when carried through the rest of the model.

Tolerances: an explicit one; else the problem's ``[expected] tolerance``; else the rounding the
student stated, half a unit in the last digit given ("1.04" ± 0.005; a whole number counts as
given to one decimal, ± 0.05).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace
from decimal import Decimal, InvalidOperation
from fractions import Fraction
from functools import cached_property

from phongcalc.errors import ProblemError
from phongcalc.explain.steps import Derivation
from phongcalc.homework.mistakes import CATALOGUE, Mistake, evaluate
from phongcalc.model.engine import Variation
from phongcalc.problem import Problem

# The steps a student can give, in the order of the derivation, with their kind.
KINDS = {
    "N_hat": "vector",
    "V_hat": "vector",
    "ambient": "colour",
    "L_hat": "vector",
    "N_dot_L": "scalar",
    "diffuse": "colour",
    "R_hat": "vector",
    "H_hat": "vector",
    "R_dot_V": "scalar",
    "N_dot_H": "scalar",
    "spec_factor": "scalar",
    "specular": "colour",
    "I_unclamped": "colour",
    "I": "colour",
}
LIGHT_KEYS = (
    "L_hat",
    "N_dot_L",
    "diffuse",
    "R_hat",
    "H_hat",
    "R_dot_V",
    "N_dot_H",
    "spec_factor",
    "specular",
)
SPECULAR_KEYS = ("R_hat", "H_hat", "R_dot_V", "N_dot_H", "spec_factor")
SYMBOLS = {
    "N_hat": "N̂",
    "V_hat": "V̂",
    "ambient": "ambient",
    "L_hat": "L̂",
    "N_dot_L": "N̂·L̂",
    "diffuse": "diffuse",
    "R_hat": "R̂",
    "H_hat": "Ĥ",
    "R_dot_V": "R̂·V̂",
    "N_dot_H": "N̂·Ĥ",
    "spec_factor": "max(0, R̂·V̂)^n",
    "specular": "specular",
    "I_unclamped": "I (unclamped)",
    "I": "I",
}


@dataclass(frozen=True)
class Given:
    """One number (or triple) a student gave for the step ``key`` (of light ``light``)."""

    key: str
    value: tuple[float, ...]
    text: str
    tolerance: float  # for right or wrong
    light: int | None = None
    rounding: tuple[float, ...] = ()  # per number: half a unit in its last digit, at least
    # the tolerance (for matching a mistake)

    @property
    def label(self) -> str:
        tag = f" (light {self.light + 1})" if self.light is not None and self.light > 0 else ""
        return SYMBOLS[self.key] + tag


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
    """A mistake whose numbers are the student's."""

    name: str
    explanation: str


@dataclass(frozen=True)
class Report:
    """The outcome of checking one student's answers."""

    verdicts: tuple[Verdict, ...]
    mistakes: tuple[Match, ...] = ()
    reference: Derivation | None = field(default=None, repr=False)

    @cached_property  # a class of 10⁵ asks often
    def ok(self) -> bool:
        return all(v.ok for v in self.verdicts)

    @cached_property
    def first_wrong(self) -> Verdict | None:
        """The earliest wrong step; a step the derivation does not have only if nothing else."""
        wrong = [v for v in self.verdicts if not v.ok and v.right is not None]
        wrong = wrong or [v for v in self.verdicts if not v.ok]
        return min(wrong, key=lambda v: v.order) if wrong else None


# Reading the student's numbers -------------------------------------------------------------------
NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")
SEPARATOR = re.compile(r"\s*[,;]\s*|\s+")  # "1,1,0", "1, 1, 0", "1 1 0", "1;1;0"


def number_texts(
    text: str, place: str, fix: str = "one number or three, as 1.04,1.04,0"
) -> list[str]:
    """The numbers of a student's answer as written: one or three, none of them empty.

    >>> number_texts("[1, 1.04, 0]", "--answer")
    ['1', '1.04', '0']
    >>> number_texts("1,1,0,", "--answer")
    Traceback (most recent call last):
    phongcalc.errors.ProblemError: --answer: "1,1,0," has an empty component; give one number \
or three, as 1.04,1.04,0.
    """
    inner = text.strip().strip("[]()⟨⟩<>").strip()
    parts = SEPARATOR.split(inner) if inner else []
    if "" in parts:  # "1,,1,0", "1,1,0,", ",1,1,0", "0.7,": never read as "1,1,0" or "0.7"
        raise ProblemError(
            f'{place}: "{text}" has an empty component; give {fix}.'
        )
    if len(parts) not in (1, 3) or not all(NUMBER.fullmatch(p) for p in parts):
        raise ProblemError(
            f'{place}: "{text}" is not an answer; give one number or three, as 1.04,1.04,0.'
        )
    return parts


FIXES = {
    "scalar": "one number, as 0.7",
    "vector": "x,y,z, as 0,0.6,0.8",
    "colour": "one number or three, as 1.04,1.04,0",
}


def parse_numbers(text: str, place: str) -> tuple[list[Decimal], float]:
    """The numbers in ``text`` ("1,1,0", "1 1 0", "[1, 1, 0]", "0.7") and their stated rounding:
    the finest of :func:`stated_rounding`'s (a whole number counts as given to one decimal).

    >>> parse_numbers("1.04, 1.04, 0", "--answer")
    ([Decimal('1.04'), Decimal('1.04'), Decimal('0')], 0.005)
    >>> parse_numbers("1", "--answer")
    ([Decimal('1')], 0.05)
    """
    parts = number_texts(text, place)
    return numbers_of(parts, text, place), min(stated_rounding(parts))


def numbers_of(parts: list[str], text: str, place: str) -> list[Decimal]:
    try:
        numbers = [Decimal(p) for p in parts]
    except InvalidOperation:  # pragma: no cover - NUMBER already guards this
        raise ProblemError(f'{place}: "{text}" is not a number; give one, as 0.7.') from None
    if any(abs(n) > Decimal("1e300") for n in numbers):  # 1e400 would overflow every float
        raise ProblemError(f'{place}: "{text}" is too large; give the value you computed.')
    return numbers


def stated_rounding(parts: list[str]) -> tuple[float, ...]:
    """Half a unit in the last digit written of each number; a whole number counts as given to
    one decimal (docs/grading.md): "1.04" ± 0.005, "0" and "23" ± 0.05, "7.1e44" ± 5e42,
    "1e3" (1.0e3) ± 50.

    The one rule for both uses of a student's rounding: right or wrong when no tolerance is
    given (:func:`parse_numbers`), and which mistake's numbers are the student's.

    >>> stated_rounding(["0", "0.7", "7.1e44"])
    (0.05, 0.05, 5e+42)
    """
    out = []
    for part in parts:
        significand = re.split("[eE]", part)[0]
        exponent = Decimal(part).as_tuple().exponent
        if not significand.partition(".")[2]:  # no digit after a point: one decimal, "1" is 1.0
            exponent -= 1
        out.append(0.5 * 10.0 ** max(-300, min(exponent, 300)))  # "0e400", "1e-400": in range
    return tuple(out)


def given(
    key: str,
    text: str,
    tolerance: float | None = None,
    light: int | None = None,
    place: str | None = None,
) -> Given:
    """A student's value for ``key``: three numbers, or one (a scalar, or a colour's every lit
    channel, see :func:`spread`)."""
    place = place or f"--{key.replace('_', '-')}"
    parts = number_texts(text, place, FIXES[KINDS[key]])
    numbers = numbers_of(parts, text, place)
    stated = stated_rounding(parts)
    rounding = min(stated)
    kind = KINDS[key]
    if kind == "scalar" and len(numbers) != 1:
        raise ProblemError(f"{place}: {SYMBOLS[key]} is one number; give one, as 0.7.")
    if kind == "vector" and len(numbers) != 3:
        raise ProblemError(f"{place}: {SYMBOLS[key]} is a vector; give x,y,z, as 0,0.6,0.8.")
    tol = rounding if tolerance is None else tolerance
    light = (light or 0) if key in LIGHT_KEYS else None
    value = tuple(float(x) for x in numbers)
    rounding = tuple(max(tol, r) for r in stated)
    return Given(key, value, text, tol, light, rounding)


def default_tolerance(problem: Problem, explicit: float | None = None) -> float | None:
    """The explicit tolerance, else the problem's ``[expected]`` one; None: the stated rounding."""
    if explicit is not None:
        return explicit
    if problem.expected is not None:
        return float(problem.expected.tolerance)
    return None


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


def verdicts(reference: Derivation, givens: list[Given]) -> list[Verdict]:
    out = []
    lit = lit_channels(reference)
    for g in givens:
        g = spread(g, lit)
        right, text, order, why = step_value(reference, g.key, g.light)
        ok = right is not None and close(g.value, right, g.tolerance)
        out.append(Verdict(g, right, ok, order, text, why))
    return sorted(out, key=lambda v: v.order)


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
    shown = "⟨" + ", ".join(f"{c:g}" for c in g.value) + "⟩"
    raw_text = "⟨" + ", ".join(f"{c:g}" for c in x) + "⟩"
    right_text = "⟨" + ", ".join(f"{c:.4g}" for c in right) + "⟩"
    if within:
        return (
            f"{which}̂ = {shown} is right to the digits given, yet carried through the rest it "
            f"gives your numbers: keep more digits, {which}̂ = {raw_text}/{length:.4g} = "
            f"{right_text}."
        )
    head = f"{which}̂ = {shown} was carried through the rest correctly, but"
    parallel = all(
        abs(r * given_len - v) <= g.tolerance for r, v in zip(right, g.value, strict=True)
    )
    if parallel:
        return (
            f"{head} it has length {given_len:.4g}, not 1: {which} = {raw_text} was divided by "
            f"{length / given_len:.4g} instead of ‖{which}‖ = {length:.4g}; "
            f"{which}̂ = {right_text}."
        )
    unit = " (it has length 1, but points elsewhere)" if abs(given_len - 1) <= g.tolerance else ""
    return (
        f"{head} it is not parallel to {which} = {raw_text}{unit}: {which}/‖{which}‖ = "
        f"{raw_text}/{length:.4g} = {right_text}."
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
    from phongcalc.explain.steps import derive
    from phongcalc.model.engine import shade

    return derive(shade(problem, precision))


MODEL_STEPS = {
    "phong": ("H_hat", "N_dot_H", "Phong", "R̂ and R̂·V̂"),
    "blinn-phong": ("R_hat", "R_dot_V", "Blinn-Phong", "Ĥ and N̂·Ĥ"),
}


def model_step_error(problem: Problem, key: str, place: str) -> str | None:
    """A step the problem's model does not have (Ĥ in a Phong problem): a usage error, not a
    wrong answer."""
    *other, name, own = MODEL_STEPS[problem.model]
    if key not in other:
        return None
    return (
        f"{place}: {problem.path} uses the {name} model, which has no {SYMBOLS[key]}; give "
        f"{own} instead, or set model = "
        f'"{"blinn-phong" if problem.model == "phong" else "phong"}" in the file.'
    )


class Steps:
    """A derivation's step values by (key, light), looked up once each."""

    def __init__(self, derivation: Derivation):
        self.derivation = derivation
        self.cache: dict = {}

    def get(self, key: str, light: int | None):
        k = (key, light)
        if k not in self.cache:
            self.cache[k] = step_value(self.derivation, key, light)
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
    number of students' answers, compared as arrays.

    Students with the same answers share one report; students with the same kind of answers
    (the same steps given) are compared with the right steps and with every mistake's steps in
    one numpy expression each.
    """

    def __init__(self, problem: Problem, reference=None, evaluated=None, precision="exact"):
        self.problem = problem
        self.reference = reference or reference_derivation(problem, precision)
        self.steps = Steps(self.reference)
        self.lit = lit_channels(self.reference)
        self._evaluated = evaluated
        self._carried: dict = {}

    @property
    def evaluated(self) -> list[tuple[Mistake, Steps]]:
        if self._evaluated is None:
            self._evaluated = evaluate(self.problem, CATALOGUE)
        if self._evaluated and not isinstance(self._evaluated[0][1], Steps):
            self._evaluated = [(m, Steps(d)) for m, d in self._evaluated]
        return self._evaluated

    def verdict(self, g: Given) -> Verdict:
        right, text, order, why = self.steps.get(g.key, g.light)
        ok = right is not None and close(g.value, right, g.tolerance)
        return Verdict(g, right, ok, order, text, why)

    def report(self, givens: list[Given]) -> Report:
        """One row's report: :meth:`reports`' decisions for a single row, in plain floats (one
        row needs no arrays, so ``check --answer`` never imports numpy). The tests hold the two
        equal."""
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
        hits: list[Match] = []
        if wrong_any and not all(ok):
            for mistake, steps in self.evaluated:
                if self.mistake_match(steps, row, rights, has_right, ok):
                    hits.append(Match(mistake.name, mistake.explanation))
        found = [
            Verdict(g, r[0], ok[j], r[2], r[1], r[3])
            for j, (g, r) in enumerate(zip(row, rights, strict=True))
        ]
        found.sort(key=lambda v: v.order)
        report = Report(tuple(found), reference=self.reference)
        if not report.ok and wrong_any:
            extra = self.carried_forward(found) + self.rounding(found)
            report = replace(report, mistakes=merged(hits, extra))
        return report

    @staticmethod
    def mistake_match(steps: Steps, row, rights, has_right, ok) -> bool:
        """:meth:`mistake_mask` for one row, in plain floats."""
        for j, g in enumerate(row):
            got = steps.get(g.key, g.light)[0]
            if got is None or len(got) != len(g.value):
                return False
            M = [float(x) for x in got]
            rounding = g.rounding * len(M) if len(g.rounding) == 1 else g.rounding  # (as numpy
            if not all(  # broadcasts it)
                abs(a - b) <= r + 1e-12 for a, b, r in zip(g.value, M, rounding, strict=True)
            ):
                return False
            if has_right[j]:
                R = [float(x) for x in rights[j][0]]
                off = max(abs(m - r) for m, r in zip(M, R, strict=True)) > g.tolerance
                half = max(abs(m - a) for m, a in zip(M, g.value, strict=True)) <= max(
                    abs(r - a) for r, a in zip(R, g.value, strict=True)
                ) / 2
                if not (ok[j] or (off and half)):
                    return False
        return True

    def reports(self, rows: list[list[Given]]) -> list[Report]:
        """A report per row of givens, in order."""
        import numpy as np

        unique: dict = {}
        index = []
        same: dict = {}  # rows of the very same Given objects (read once): one lookup
        for givens in rows:
            u = same.get(tuple(map(id, givens)))
            if u is None:
                spread_ = tuple(spread(g, self.lit) for g in givens)
                k = tuple((g.key, g.light, g.value, g.tolerance, g.rounding) for g in spread_)
                if k not in unique:
                    unique[k] = (len(unique), spread_, givens)
                u = same[tuple(map(id, givens))] = unique[k][0]
            index.append(u)
        shapes: dict = {}
        for u, spread_, _ in unique.values():
            shape = tuple((g.key, g.light, len(g.value)) for g in spread_)
            shapes.setdefault(shape, []).append(u)
        items = list(unique.values())
        done: list = [None] * len(items)
        for shape, members in shapes.items():
            group = [items[u][1] for u in members]
            rights = [self.steps.get(key, light) for key, light, _ in shape]
            G = [np.array([row[j].value for row in group]) for j in range(len(shape))]
            TOL = [np.array([row[j].tolerance for row in group]) for j in range(len(shape))]
            RND = [np.array([row[j].rounding for row in group]) for j in range(len(shape))]
            ok = []
            for j, (right, *_rest) in enumerate(rights):
                if right is None or len(right) != shape[j][2]:
                    ok.append(np.zeros(len(group), bool))
                else:
                    err = np.abs(G[j] - np.asarray(right, float))
                    ok.append(np.all(err <= TOL[j][:, None] + 1e-12, axis=1))
            all_ok = np.logical_and.reduce(ok) if ok else np.ones(len(group), bool)
            has_right = [
                r[0] is not None and len(r[0]) == shape[j][2] for j, r in enumerate(rights)
            ]
            wrong_any = np.zeros(len(group), bool)
            for j in range(len(shape)):
                if has_right[j]:
                    wrong_any |= ~ok[j]
            hits: list[list[Match]] = [[] for _ in group]
            if np.any(wrong_any):
                for mistake, steps in self.evaluated:
                    mask = self.mistake_mask(steps, shape, rights, has_right, G, TOL, RND, ok)
                    if mask is None:
                        continue
                    for i in np.flatnonzero(mask & wrong_any & ~all_ok):
                        hits[i].append(Match(mistake.name, mistake.explanation))
            for i, u in enumerate(members):
                row = group[i]
                found = [
                    Verdict(g, r[0], bool(ok[j][i]), r[2], r[1], r[3])
                    for j, (g, r) in enumerate(zip(row, rights, strict=True))
                ]
                found.sort(key=lambda v: v.order)
                report = Report(tuple(found), reference=self.reference)
                if not report.ok and wrong_any[i]:
                    extra = self.carried_forward(found) + self.rounding(found)
                    report = replace(report, mistakes=merged(hits[i], extra))
                done[u] = report
        return [done[u] for u in index]

    @staticmethod
    def mistake_mask(steps: Steps, shape, rights, has_right, G, TOL, RND, ok):
        """Rows whose every value this mistake gives, explaining each wrong one (see
        :func:`matches`); None where the mistake lacks a step the students gave."""
        import numpy as np

        mask = None
        for j, (key, light, size) in enumerate(shape):
            got = steps.get(key, light)[0]
            if got is None or len(got) != size:
                return None
            M = np.asarray(got, float)
            m = np.all(np.abs(G[j] - M) <= RND[j] + 1e-12, axis=1)
            if has_right[j]:
                R = np.asarray(rights[j][0], float)
                off = np.max(np.abs(M - R)) > TOL[j]
                half = np.max(np.abs(M - G[j]), axis=1) <= np.max(np.abs(R - G[j]), axis=1) / 2
                m &= ok[j] | (off & half)
            mask = m if mask is None else mask & m
        return mask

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
            return [Match(f"{rounded[0].given.key}_rounded", rounding_text(rounded, None))]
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


def decimals_of(g: Given) -> int:
    """The decimals a student wrote (the most in any component): "0.7" → 1, "-0.71,0,0.71" → 2."""
    _, half = parse_numbers(g.text, "")
    return max(0, round(-math.log10(2 * half)))


def rounding_text(rounded: list[Verdict], rest, via_dot: bool = True) -> str:
    """What was rounded, the digits lost, and what carrying it through gave."""
    parts = []
    for v in rounded:
        d = decimals_of(v.given)
        lost = distance(v.given.value, v.right)
        right, mine = numbers_text(v.right, 6), numbers_text(v.given.value)
        if KINDS[v.given.key] == "vector":
            right, mine = f"⟨{right[1:-1]}⟩", f"⟨{mine[1:-1]}⟩"
        parts.append(
            f"{v.given.label} = {mine} is {right} rounded to {d} "
            f"decimal{'s' if d != 1 else ''} ({lost:.2g} lost)"
        )
    head = "; ".join(parts)
    if rest is None:
        return f"{head}: right to the digits given, but the tolerance asks for more digits."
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

    >>> from phongcalc.input.toml import load_problem
    >>> p = load_problem("problems/q08-point-p.toml")
    >>> r = check(p, [given("I_unclamped", "0.5443", 0.005)])
    >>> r.ok, [m.name for m in r.mistakes]
    (False, ['V_reversed', 'R_negated', 'exponent_on_k_s'])
    """
    return Grader(problem, reference, evaluated).report(list(givens))


# Batch grading --------------------------------------------------------------------------------
@dataclass(slots=True)  # not frozen: 10⁵ of them are made, and frozen init is slow
class Row:
    """One student's row of an answers file."""

    line: int
    id: str
    givens: tuple[Given, ...]
    variant: str | None = None  # the variant named in the row (a "variant" column)


@dataclass(slots=True)  # not frozen: 10⁵ of them are made, and frozen init is slow
class Graded:
    row: Row
    report: Report
    variant: str | None = None  # the key's variant this row was graded against


@dataclass(slots=True)  # not frozen: 10⁵ of them are made, and frozen init is slow
class Unread:
    """A row that could not be read or graded, with its line and the one-line reason."""

    line: int
    message: str
    id: str = ""
    kind: str = "unreadable"  # or "duplicate"


DELIMITERS = ("\t", ";", ",")


def unquoted(line: str) -> str:
    """The line without its quoted parts (a delimiter inside quotes does not count)."""
    return re.sub(r'"[^"]*"', "", line)


def sniff_delimiter(lines: list[str]) -> str:
    """Comma, semicolon or tab: what the first line uses alone, else what most lines use.

    >>> sniff_delimiter(["id;answer", "s1;1,04"]), sniff_delimiter(["s1;1,04", "s2;0,9"])
    (';', ';')
    >>> sniff_delimiter(["id,answer", "hal,0.5;0.5;0"]), sniff_delimiter(["a\\t1,0"])
    (',', '\\t')
    """
    data = [unquoted(x) for x in lines[:400] if x.strip() and not x.lstrip().startswith("#")]
    data = data[:200]
    if not data:
        return ","
    first = [d for d in DELIMITERS if d in data[0]]
    if len(first) == 1:
        return first[0]
    for d in DELIMITERS[:2]:
        if sum(d in x for x in data) * 2 >= len(data):
            return d
    return ","


DECIMAL_COMMA = re.compile(r"[+-]?\d*,\d+([eE][+-]?\d+)?")


def decimal_points(cell: str) -> str:
    """A cell written with decimal commas ("1,04", "0,7 0 0,7") with decimal points; a cell
    whose commas separate numbers ("1,1,0") is left as it is."""
    tokens = cell.split()
    if tokens and all(DECIMAL_COMMA.fullmatch(t) or NUMBER.fullmatch(t) for t in tokens):
        return " ".join(t.replace(",", ".") for t in tokens)
    return cell


def is_answer(cell: str) -> bool:
    """The cell holds one number or three (so a row with it is not a header)."""
    try:
        parse_numbers(cell, "")
    except ProblemError:
        return False
    return True


ID_COLUMNS = ("id", "student", "student_id", "name", "student id", "login", "matrikel")
COLOUR_COLUMNS = {"r": 0, "red": 0, "g": 1, "green": 1, "b": 2, "blue": 2}
ANSWER_COLUMNS = ("answer", "final", "result", "colour", "color", "i")
VARIANT_COLUMNS = ("variant", "version")


def header_key(name: str, answer_key: str):
    """What a header cell names: (step key, light) or "variant" or a channel; None: unknown."""
    low = name.strip().lower()
    if low in ANSWER_COLUMNS:
        return (answer_key, None)
    if low in VARIANT_COLUMNS:
        return "variant"
    if low in COLOUR_COLUMNS:
        return ("channel", COLOUR_COLUMNS[low])
    m = re.fullmatch(r"(\w+?)_light(\d+)", name.strip())
    base, light = (m.group(1), int(m.group(2)) - 1) if m else (name.strip(), None)
    for key in KINDS:
        if key.lower() == base.lower():
            return (key, light)
    return None


def read_answers(
    path: str,
    text: str,
    answer_key: str = "I",
    tolerance: float | None = None,
    problem: Problem | None = None,
) -> tuple[list[Row], list[tuple[int, str]]]:
    """Rows of ``id, answer`` and the rows that could not be read, with their lines.

    The dialect is sniffed: comma, semicolon or tab between cells, and decimal commas where the
    delimiter is not a comma ("s1;1,04"). A first row is a header when its cells after the
    first are not numbers (``id,answer``, ``student,r,g,b``, ``id,N_dot_L,answer``); its
    columns name what they hold: ``answer`` (``I``, or ``I_unclamped`` with ``--unclamped``),
    ``r``/``g``/``b``, ``variant``, or any step key (``N_hat``, ``N_dot_L_light2``, ...). An
    answer may be quoted ("1,1,0"), written "1 1 0", or spread over three cells, with or
    without a header. Duplicate ids are reported (the first row is graded).

    >>> rows, errors = read_answers("a.csv", 'id,answer\\ns1,"1,1,0"\\ns2,1.04\\ns3,abc\\n')
    >>> [(r.id, r.givens[0].value) for r in rows]
    [('s1', (1.0, 1.0, 0.0)), ('s2', (1.04,))]
    >>> errors
    [(4, 'a.csv:4: "abc" is not an answer; give one number or three, as 1.04,1.04,0.')]
    """
    rows, unread = read_table(path, text, answer_key, tolerance, problem)
    return rows, [(u.line, u.message) for u in unread]


def read_table(
    path: str,
    text: str,
    answer_key: str = "I",
    tolerance: float | None = None,
    problem: Problem | None = None,
) -> tuple[list[Row], list[Unread]]:
    """:func:`read_answers`, with each unreadable row's id and kind (unreadable, duplicate)."""
    import csv
    import io

    lines = text.splitlines()
    declared = re.fullmatch(r"sep=(.)", lines[0].strip()) if lines else None
    if declared:  # Excel's "sep=;" first line names the delimiter
        text = "\n" + "\n".join(lines[1:])  # line 1 blank: the line numbers stay
        lines = ["", *lines[1:]]
    delimiter = declared.group(1) if declared else sniff_delimiter(lines)
    comma_decimals = delimiter != ","
    rows: list[Row] = []
    unread: list[Unread] = []
    columns = None  # [(key, light) | "variant" | ("channel", c) | None] after the id
    seen: dict[str, int] = {}
    reader = csv.reader(io.StringIO(text), delimiter=delimiter)
    first = True
    parsed: dict = {}  # the cells after the id → (givens, variant): equal rows are read once
    for cells in reader:
        line = reader.line_num
        cells = [c.strip() for c in cells]
        if not any(cells) or cells[0].startswith("#"):
            continue
        id_ = cells[0]
        if not first and id_ and id_ not in seen:
            hit = parsed.get(tuple(cells[1:]))
            if hit is not None:
                seen[id_] = line
                rows.append(Row(line, id_, hit[0], hit[1]))
                continue
        answer_cells = tuple(cells[1:])
        if comma_decimals:
            cells = [decimal_points(c) for c in cells]
        place = f"{path}:{line}"
        if first:
            first = False
            rest = [c for c in cells[1:] if c]
            named = cells[0].lower() in ID_COLUMNS or any(
                header_key(c, answer_key) is not None for c in rest
            )
            if (rest and named and not any(is_answer(c) for c in rest)) or (
                len(cells) == 1 and cells[0].lower() in ID_COLUMNS
            ):
                columns = []
                for name in cells[1:]:
                    key = header_key(name, answer_key)
                    if key is None:
                        unread.append(
                            Unread(
                                line,
                                f'{place}: unknown column "{name}"; expected "answer", "variant", '
                                f"r, g, b or one of {', '.join(KINDS)}.",
                                kind="header",
                            )
                        )
                    elif problem is not None and isinstance(key, tuple) and key[0] in KINDS:
                        err = model_step_error(problem, key[0], f'{place}: column "{name}"')
                        if err:
                            unread.append(Unread(line, err, kind="header"))
                            key = None
                    columns.append(key)
                duplicate_columns(place, cells[1:], columns, answer_key)
                continue
        try:
            if not id_:
                raise ProblemError(f"{place}: the student id is empty; give an id first.")
            pairs, variant = row_pairs(cells[1:], columns, answer_key, place)
            if not pairs:
                raise ProblemError(f"{place}: no answer; give one after the id.")
            givens = tuple(cached_given(k, c, tolerance, light, place) for k, light, c in pairs)
        except ProblemError as exc:
            unread.append(Unread(line, str(exc), id_))
            continue
        if id_ in seen:
            unread.append(
                Unread(
                    line,
                    f'{place}: the id "{id_}" appears again (first on line {seen[id_]}); '
                    "graded once, from that line: give each student one row.",
                    id_,
                    "duplicate",
                )
            )
            continue
        seen[id_] = line
        parsed[answer_cells] = (givens, variant)
        rows.append(Row(line, id_, givens, variant))
    return rows, unread


def duplicate_columns(place: str, names: list[str], columns: list, answer_key: str) -> None:
    """Two header cells naming one value (``N_dot_L`` twice, ``answer`` and ``I``, ``N_dot_L``
    and ``N_dot_L_light1``, ``r`` and ``red``): which one is the student's? An error on the
    header line, before any row is graded."""
    seen: dict = {}
    for j, (name, column) in enumerate(zip(names, columns, strict=True), start=2):
        if column is None:
            continue
        what = column
        if isinstance(column, tuple) and column[0] in LIGHT_KEYS:
            what = (column[0], column[1] or 0)  # "N_dot_L" is light 1's
        elif isinstance(column, tuple) and column[0] in KINDS and column[1] is None:
            what = (column[0], None)
        if what in seen:
            k, first = seen[what]
            raise ProblemError(
                f'{place}: column {j} "{name}" repeats column {k} "{first}" (both '
                f"{column_what(column)}); keep one of them."
            )
        seen[what] = (j, name)
    named = list(enumerate(zip(names, columns, strict=True), start=2))
    channels = [(j, n) for j, (n, c) in named if isinstance(c, tuple) and c[0] == "channel"]
    answers = [(j, n) for j, (n, c) in named if c == (answer_key, None)]
    if channels and answers:  # r, g, b and an answer column: two final answers
        (j, a), (k, c) = answers[0], channels[0]
        raise ProblemError(
            f'{place}: column {j} "{a}" and column {k} "{c}" both hold the final answer; keep '
            "one of them: an answer column, or r, g and b."
        )


def column_what(column) -> str:
    if column == "variant":
        return "the variant"
    if column[0] == "channel":
        return f"the {'rgb'[column[1]]} channel of the answer"
    light = f" of light {column[1] + 1}" if column[1] is not None else ""
    return f"{SYMBOLS[column[0]]}{light}"


GIVEN_CACHE: dict = {}


def cached_given(key, text, tolerance, light, place) -> Given:
    """:func:`given`, read once per distinct cell (a class writes the same answers often); an
    unreadable cell is read again for its message with its own place."""
    k = (key, text, tolerance, light)
    g = GIVEN_CACHE.get(k)
    if g is None:
        g = given(key, text, tolerance, light, place=place)
        if len(GIVEN_CACHE) > 200_000:
            GIVEN_CACHE.clear()
        GIVEN_CACHE[k] = g
    return g


def row_pairs(cells: list[str], columns, answer_key: str, place: str):
    """[(key, light, text)] and the row's variant, by the header's columns or without one."""
    if columns is None:
        if len(cells) in (1, 3):
            return [(answer_key, None, " ".join(cells))], None
        raise ProblemError(
            f"{place}: {len(cells) + 1} fields; give id,answer or id,r,g,b."
        )
    wide = [
        j for j, c in enumerate(columns)
        if isinstance(c, tuple) and c[0] in KINDS and KINDS[c[0]] != "scalar"
    ]
    extra = len(cells) - len(columns)
    if extra == 0:
        spans = [1] * len(columns)
    elif extra > 0 and extra % 2 == 0 and extra // 2 <= len(wide):
        # unquoted "r,g,b" answers spread over three cells: the last such columns take three
        spans = [1] * len(columns)
        for j in wide[len(wide) - extra // 2:]:
            spans[j] = 3
    else:
        raise ProblemError(
            f"{place}: {len(cells)} values for {len(columns)} column(s); quote an answer that "
            'holds commas, as "1,1,0", or give one value per column.'
        )
    pairs, variant, channels, at = [], None, {}, 0
    for column, span in zip(columns, spans, strict=True):
        text = " ".join(cells[at:at + span])
        at += span
        if column is None or not text:
            continue
        if column == "variant":
            variant = text
        elif column[0] == "channel":
            channels[column[1]] = text
        else:
            pairs.append((column[0], column[1], text))
    if channels:
        if len(channels) != 3:
            raise ProblemError(f"{place}: give all of r, g and b, or one answer column.")
        pairs.append((answer_key, None, " ".join(channels[c] for c in range(3))))
    return pairs, variant


def grade(problem: Problem, rows: list[Row], grader: Grader | None = None) -> list[Graded]:
    """Check every row, computing the right steps (in 50 digits) and the catalogue once."""
    grader = grader or Grader(problem, precision="mp:50")
    reports = grader.reports([row.givens for row in rows])
    return [Graded(row, report) for row, report in zip(rows, reports, strict=True)]


# Grading against a class's answer key (written by ``phongcalc generate``) ---------------------
@dataclass(frozen=True)
class KeyEntry:
    """One row of an answer key: a student (or variant) id, its variant and problem file."""

    id: str
    variant: str
    file: str


def read_key(path) -> list[KeyEntry]:
    """The rows of ``STEM-key.csv`` or ``STEM-key.json``: id, variant, file (relative to the
    key's folder)."""
    import csv
    import io
    import json
    from pathlib import Path

    from phongcalc.input.toml import read_regular_file, refuse_nul

    path = Path(path)
    try:
        raw = read_regular_file(path, "the answer key")
        text = refuse_nul(raw, path, "the key").decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ProblemError(f"{path}: not UTF-8 text; give the key generate wrote.") from None
    try:
        if path.suffix.lower() == ".json":
            obj = json.loads(text)
            raw = obj["variants"]
        else:
            reader = csv.DictReader(io.StringIO(text))
            names = [n.strip() for n in reader.fieldnames or []]
            twice = next((n for k, n in enumerate(names) if n in names[:k]), None)
            if twice is not None:  # DictReader would keep the last, silently
                raise ProblemError(
                    f'{path}:1: the column "{twice}" appears twice; keep one of them (or give '
                    "the key generate wrote)."
                )
            raw = list(reader)
        entries = [KeyEntry(str(r["id"]), str(r["variant"]), str(r["file"])) for r in raw]
    except ProblemError:
        raise
    except (ValueError, KeyError, TypeError):
        raise ProblemError(
            f'{path}: not an answer key (each row needs "id", "variant" and "file"); give the '
            "STEM-key.csv or .json that phongcalc generate wrote."
        ) from None
    if not entries:
        raise ProblemError(f"{path}: the answer key has no rows; run phongcalc generate again.")
    for e in entries:
        if Path(e.file).is_absolute() or ".." in Path(e.file).parts:
            raise ProblemError(
                f'{path}: the file "{e.file}" is not beside the key; keep the key with its '
                "variants."
            )
    return entries


def variant_label(text: str) -> str:
    """"v01", "1", "01" and "V1" all name variant 1."""
    m = re.fullmatch(r"[vV]?0*(\d+)", text.strip())
    return m.group(1) if m else text.strip()


def grade_by_key(key_path, rows: list[Row], path: str = "answers"):
    """Grade each row against its own variant: by its "variant" column, else by its id in the
    key. Returns (graded, unread): a row whose id or variant the key lacks is unread."""
    from pathlib import Path

    from phongcalc.input.toml import load_problem

    key_path = Path(key_path)
    entries = read_key(key_path)
    by_id = {e.id: e for e in entries}
    by_variant = {variant_label(e.variant): e for e in entries}
    groups: dict[str, list[Row]] = {}
    unread: list[Unread] = []
    chosen: dict[str, KeyEntry] = {}
    for row in rows:
        entry = (
            by_variant.get(variant_label(row.variant)) if row.variant is not None
            else by_id.get(row.id)
        )
        if entry is None:
            what = f'variant "{row.variant}"' if row.variant is not None else f'id "{row.id}"'
            unread.append(
                Unread(
                    row.line,
                    f"{path}:{row.line}: the {what} is not in the key {key_path.name}; give the "
                    "id the key names (or a variant column).",
                    row.id,
                )
            )
            continue
        label = variant_label(entry.variant)
        chosen[label] = entry
        groups.setdefault(label, []).append(row)
    graded: list[Graded] = []
    for label, members in groups.items():
        problem = load_problem(key_path.parent / chosen[label].file)
        for g in grade(problem, members):
            graded.append(Graded(g.row, g.report, f"v{int(label):02d}" if label.isdigit()
                                 else label))
    graded.sort(key=lambda g: g.row.line)
    return graded, unread


def unread_list(errors) -> list[Unread]:
    """Unreadable rows as :class:`Unread` (also from (line, message) pairs)."""
    return [e if isinstance(e, Unread) else Unread(e[0], e[1]) for e in errors]


def lines_text(lines: list[int], most: int = 20) -> str:
    """"3, 9, 12" (and "… and 4 more" beyond ``most``)."""
    shown = ", ".join(str(x) for x in lines[:most])
    return shown + (f" … and {len(lines) - most} more" if len(lines) > most else "")


def summary(graded: list[Graded], errors) -> dict:
    """How many are right, how often each mistake matched, which rows could not be read.

    ``unreadable`` counts every row not graded (malformed, unknown id, duplicate), and
    ``malformed`` lists each with its line (the key of the first release, kept).
    """
    from collections import Counter

    unread = unread_list(errors)
    counts: Counter = Counter()
    unexplained = right = 0
    shared = Counter(id(g.report) for g in graded)  # a report shared by many: counted once
    reports = {id(g.report): g.report for g in graded}
    for key, times in shared.items():
        report = reports[key]
        if report.ok:
            right += times
        elif report.mistakes:
            for m in report.mistakes:
                counts[m.name] += times
        else:
            unexplained += times
    rows = [u for u in unread if u.kind != "header"]
    return {
        "students": len(graded),
        "right": right,
        "wrong": len(graded) - right,
        "mistakes": dict(counts.most_common()),
        "unexplained": unexplained,
        "unreadable": len(rows),
        "duplicates": [
            {"line": u.line, "id": u.id} for u in unread if u.kind == "duplicate"
        ],
        "malformed": [{"line": u.line, "error": u.message, "kind": u.kind} for u in unread],
    }


def summary_lines(s: dict) -> list[str]:
    """The summary in words, every row accounted for."""
    out = [f"{s['right']} of {s['students']} right."]
    if s["mistakes"]:
        out.append("Mistakes: " + ", ".join(f"{n} ×{c}" for n, c in s["mistakes"].items()) + ".")
    if s["unexplained"]:
        out.append(f"{s['unexplained']} wrong answers match no catalogued mistake.")
    bad = [m["line"] for m in s["malformed"] if m["kind"] == "unreadable"]
    if bad:
        n = len(bad)
        out.append(f"{n} row{'s' if n != 1 else ''} could not be read: "
                   f"line{'s' if n != 1 else ''} {lines_text(bad)}.")
    dup = s["duplicates"]
    if dup:
        which = ", ".join(f"{d['id']} (line {d['line']})" for d in dup[:20])
        out.append(f"{len(dup)} duplicate id{'s' if len(dup) != 1 else ''} (graded once, from "
                   f"the first row): {which}{'…' if len(dup) > 20 else ''}.")
    return out


def exit_status(graded: list[Graded], errors) -> int:
    """0 when every row was read and every student is right; 1 otherwise (someone wrong, a
    row unreadable, a duplicate id)."""
    return 0 if not errors and all(g.report.ok for g in graded) else 1


def numbers_text(xs, digits: int = 4) -> str:
    if xs is None:
        return "—"
    inner = ", ".join(f"{x:.{digits}g}" if x else "0" for x in xs)
    return inner if len(xs) == 1 else f"[{inner}]"


def report_object(report: Report, id: str | None = None) -> dict:
    """One student's report as plain data (JSON, CSV)."""
    first = report.first_wrong
    obj = {} if id is None else {"id": id}
    obj.update(
        {
            "right": report.ok,
            "answers": [
                {
                    "key": v.given.key,
                    "light": v.given.light,
                    "given": list(v.given.value),
                    "right_value": None if v.right is None else list(v.right),
                    "ok": v.ok,
                    "tolerance": v.given.tolerance,
                }
                for v in report.verdicts
            ],
            "first_wrong_step": None if first is None else first.given.key,
            "mistakes": [{"name": m.name, "explanation": m.explanation} for m in report.mistakes],
        }
    )
    return obj


def batch_json(file: str, graded: list[Graded], errors, summary_: dict | None = None) -> str:
    """The class report as JSON: one line per student, encoded once per distinct report.

    ASCII throughout (non-ASCII as \\u escapes, the same JSON): a string of 10⁵ students'
    lines with one "N̂" in it would take 2–4 bytes for every character.
    """
    import json
    from json.encoder import encode_basestring_ascii as quote

    encode = json.JSONEncoder().encode
    memo: dict[int, str] = {}  # a report shared by many students is encoded once
    parts = [f'{{\n  "file": {quote(file)},\n  "results": [']
    sep = "\n    "
    for g in graded:
        body = memo.get(id(g.report))
        if body is None:
            body = memo[id(g.report)] = encode(report_object(g.report))[1:]
        parts.append(f'{sep}{{"id": {quote(g.row.id)}, "line": {g.row.line}, ')
        if g.variant is not None:
            parts.append(f'"variant": {quote(g.variant)}, ')
        parts.append(body)
        sep = ",\n    "
    summary_ = summary(graded, errors) if summary_ is None else summary_
    parts.append(f'\n  ],\n  "summary": {json.dumps(summary_, indent=2)}\n}}\n')
    return "".join(parts)


def batch_csv(graded: list[Graded], errors) -> str:
    """A row per student: id, line, right, answer, right value, first wrong step, mistakes;
    then a row per unreadable line (right = "unreadable" or "duplicate")."""
    import io

    from phongcalc.printers.escape import csv_writer

    out = io.StringIO()
    writer = csv_writer(out, lineterminator="\n")  # "=1+1" as an id is no formula (OWASP)
    writer.writerow(
        ["id", "line", "right", "answer", "right_value", "first_wrong_step", "mistakes"]
    )
    memo: dict[int, list] = {}
    for g in graded:
        tail = memo.get(id(g.report))
        if tail is None:
            final = g.report.verdicts[-1]
            first = g.report.first_wrong
            tail = memo[id(g.report)] = [
                "yes" if g.report.ok else "no",
                final.given.text,
                numbers_text(final.right),
                "" if first is None else first.given.key,
                ";".join(m.name for m in g.report.mistakes),
            ]
        writer.writerow([g.row.id, g.row.line, *tail])
    for u in unread_list(errors):
        writer.writerow([u.id, u.line, "malformed" if u.kind == "unreadable" else u.kind,
                         "", "", "", u.message])
    return out.getvalue()
