"""Checking a student's answer: right or wrong, the first step that goes astray, and why.

A student's numbers are compared with the steps of the one derivation (:func:`phongcalc.steps.
derive`), by the same keys as the JSON output (``N_hat``, ``N_dot_L``, ``I_unclamped``, ...).
A wrong answer is then compared with what each mistake of :mod:`phongcalc.mistakes` gives, and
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

from .engine import Variation
from .errors import ProblemError
from .mistakes import CATALOGUE, Mistake, evaluate
from .problem import Problem
from .steps import Derivation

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

    @property
    def ok(self) -> bool:
        return all(v.ok for v in self.verdicts)

    @property
    def first_wrong(self) -> Verdict | None:
        """The earliest wrong step; a step the derivation does not have only if nothing else."""
        wrong = [v for v in self.verdicts if not v.ok and v.right is not None]
        wrong = wrong or [v for v in self.verdicts if not v.ok]
        return min(wrong, key=lambda v: v.order) if wrong else None


# Reading the student's numbers -------------------------------------------------------------------
NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")


def parse_numbers(text: str, place: str) -> tuple[list[Decimal], float]:
    """The numbers in ``text`` ("1,1,0", "1 1 0", "[1, 1, 0]", "0.7") and their stated rounding.

    A whole number counts as given to one decimal: "1" is 1 ± 0.05.

    >>> parse_numbers("1.04, 1.04, 0", "--answer")
    ([Decimal('1.04'), Decimal('1.04'), Decimal('0')], 0.005)
    """
    parts = [p for p in re.split(r"[\s,;]+", text.strip().strip("[]()⟨⟩<>").strip()) if p]
    if len(parts) not in (1, 3) or not all(NUMBER.fullmatch(p) for p in parts):
        raise ProblemError(
            f'{place}: "{text}" is not an answer; give one number or three, as 1.04,1.04,0.'
        )
    try:
        numbers = [Decimal(p) for p in parts]
    except InvalidOperation:  # pragma: no cover - NUMBER already guards this
        raise ProblemError(f'{place}: "{text}" is not a number; give one, as 0.7.') from None
    if any(abs(n) > Decimal("1e300") for n in numbers):  # 1e400 would overflow every float
        raise ProblemError(f'{place}: "{text}" is too large; give the value you computed.')
    exponent = min(n.as_tuple().exponent for n in numbers)
    return numbers, 0.5 * 10.0 ** min(exponent, -1)


def stated_rounding(numbers: list[Decimal]) -> tuple[float, ...]:
    """Half a unit in the last digit of each number ("23" ± 0.5, "7.1e44" ± 5e42)."""
    return tuple(0.5 * 10.0 ** min(n.as_tuple().exponent, 300) for n in numbers)  # "0e400"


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
    numbers, rounding = parse_numbers(text, place)
    kind = KINDS[key]
    if kind == "scalar" and len(numbers) != 1:
        raise ProblemError(f"{place}: {SYMBOLS[key]} is one number; give one, as 0.7.")
    if kind == "vector" and len(numbers) != 3:
        raise ProblemError(f"{place}: {SYMBOLS[key]} is a vector; give x,y,z, as 0,0.6,0.8.")
    tol = rounding if tolerance is None else tolerance
    light = (light or 0) if key in LIGHT_KEYS else None
    value = tuple(float(x) for x in numbers)
    rounding = tuple(max(tol, r) for r in stated_rounding(numbers))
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


def matches(derivation: Derivation, found: list[Verdict]) -> bool:
    """``derivation`` has the student's every value, and explains each wrong one.

    A value matches within the rounding the student stated; a wrong value is explained when
    the mistake's number is off the right one and explains at least half of the error.
    """
    for v in found:
        g = v.given
        got = step_value(derivation, g.key, g.light)[0]
        if got is None or len(got) != len(g.value) or not close(g.value, got, g.rounding):
            return False
        if not v.ok and v.right is not None:
            if distance(got, v.right) <= g.tolerance:
                return False
            if distance(got, g.value) > distance(v.right, g.value) / 2:
                return False  # the mistake must explain at least half of the error
    return True


# Carrying a student's own wrong vector forward ------------------------------------------------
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
def reference_derivation(problem: Problem) -> Derivation:
    """The right steps, computed exactly (sympy)."""
    for section in ("sweep", "sphere"):
        if section in problem.extra:  # check compares one point's steps: say so, not "wrong"
            raise ProblemError(
                f"{problem.path}: [{section}] problems cannot be checked (their answer is not "
                "one point's); give a one-point problem file."
            )
    from .engine import shade
    from .steps import derive

    return derive(shade(problem, "exact"))


def check(
    problem: Problem,
    givens: list[Given],
    reference: Derivation | None = None,
    evaluated: list[tuple[Mistake, Derivation]] | None = None,
) -> Report:
    """Check ``givens`` against the problem; diagnose the mistakes a wrong answer matches.

    ``reference`` and ``evaluated`` (the catalogue under :func:`phongcalc.mistakes.evaluate`) may
    be computed once and passed in when grading many students on one problem.

    >>> from phongcalc.load import load_problem
    >>> p = load_problem("problems/q08-point-p.toml")
    >>> r = check(p, [given("I_unclamped", "0.5443", 0.005)])
    >>> r.ok, [m.name for m in r.mistakes]
    (False, ['V_reversed', 'R_negated', 'exponent_on_k_s'])
    """
    reference = reference or reference_derivation(problem)
    found = verdicts(reference, givens)
    report = Report(tuple(found), reference=reference)
    if report.ok or not givens:
        return report
    wrong = [v.given for v in found if not v.ok and v.right is not None]
    if not wrong:
        return report
    evaluated = evaluate(problem, CATALOGUE) if evaluated is None else evaluated
    hits = [Match(m.name, m.explanation) for m, d in evaluated if matches(d, found)]
    hits += carried_forward(problem, found)
    return replace(report, mistakes=tuple(hits))


def carried_forward(problem: Problem, found: list[Verdict]) -> list[Match]:
    """The student's wrong N̂, L̂ or V̂, carried through the model, explains the rest."""
    from .engine import shade
    from .errors import PhongError
    from .steps import derive

    out = []
    for v in found:
        if v.given.key not in ("N_hat", "L_hat", "V_hat") or v.right is None:
            continue
        if distance(v.given.value, v.right) < 1e-9:  # the right vector: nothing to carry
            continue
        own = own_vector(problem, v.given, v.ok)
        if own is None:
            continue
        changed, variation, why = own
        try:
            d = derive(shade(changed, "float64", variation))
        except PhongError:
            continue
        rest = [w for w in found if w is not v]
        if rest and any(not w.ok for w in rest) and matches(d, rest):
            out.append(Match(f"own_{v.given.key}", why))
    return out


# Batch grading --------------------------------------------------------------------------------
@dataclass(frozen=True)
class Row:
    """One student's row of an answers file."""

    line: int
    id: str
    givens: tuple[Given, ...]


@dataclass(frozen=True)
class Graded:
    row: Row
    report: Report


def read_answers(
    path: str,
    text: str,
    answer_key: str = "I",
    tolerance: float | None = None,
) -> tuple[list[Row], list[tuple[int, str]]]:
    """Rows of ``id, answer`` (answer as "r,g,b" in quotes, "r g b", or one number) and errors.

    A header is optional: a first row whose first cell is ``id``. Its other columns name what
    they hold: ``answer`` (``I``, or ``I_unclamped`` with ``--unclamped``), or any step key
    (``N_hat``, ``N_dot_L``, ``I_unclamped``, ...). Without a header a row is ``id, answer`` or
    ``id, r, g, b``. A malformed row is returned in the errors with its line number; the rest
    are still read.

    >>> rows, errors = read_answers("a.csv", 'id,answer\\ns1,"1,1,0"\\ns2,1.04\\ns3,abc\\n')
    >>> [(r.id, r.givens[0].value) for r in rows]
    [('s1', (1.0, 1.0, 0.0)), ('s2', (1.04,))]
    >>> errors
    [(4, 'a.csv:4: "abc" is not an answer; give one number or three, as 1.04,1.04,0.')]
    """
    import csv
    import io

    rows, errors = [], []
    columns = None
    reader = csv.reader(io.StringIO(text))
    for cells in reader:
        line = reader.line_num
        cells = [c.strip() for c in cells]
        if not any(cells) or cells[0].startswith("#"):
            continue
        place = f"{path}:{line}"
        if columns is None and not rows and not errors and cells[0].lower() == "id":
            columns = []
            for name in cells[1:]:
                key = answer_key if name.lower() == "answer" else name
                if key not in KINDS:
                    errors.append(
                        (
                            line,
                            f'{place}: unknown column "{name}"; expected "answer" '
                            f"or one of {', '.join(KINDS)}.",
                        )
                    )
                    key = None
                columns.append(key)
            continue
        try:
            if not cells[0]:
                raise ProblemError(f"{place}: the student id is empty; give an id first.")
            if columns is not None:
                if len(cells) - 1 != len(columns):
                    raise ProblemError(
                        f"{place}: {len(cells) - 1} values for {len(columns)} column(s); quote an "
                        'answer that holds commas, as "1,1,0".'
                    )
                pairs = [(k, c) for k, c in zip(columns, cells[1:], strict=True) if k and c]
            elif len(cells) in (2, 4):
                pairs = [(answer_key, ",".join(cells[1:]))]
            else:
                raise ProblemError(f"{place}: {len(cells)} fields; give id,answer or id,r,g,b.")
            if not pairs:
                raise ProblemError(f"{place}: no answer; give one after the id.")
            givens = tuple(given(k, c, tolerance, place=place) for k, c in pairs)
        except ProblemError as exc:
            errors.append((line, str(exc)))
            continue
        rows.append(Row(line, cells[0], givens))
    return rows, errors


def grade(problem: Problem, rows: list[Row]) -> list[Graded]:
    """Check every row, computing the right steps and the catalogue once."""
    reference = reference_derivation(problem)
    evaluated = evaluate(problem, CATALOGUE)
    return [Graded(row, check(problem, list(row.givens), reference, evaluated)) for row in rows]


def summary(graded: list[Graded], errors: list[tuple[int, str]]) -> dict:
    """How many are right, how often each mistake matched, which lines were malformed."""
    from collections import Counter

    counts: Counter = Counter()
    unexplained = 0
    for g in graded:
        if g.report.ok:
            continue
        if g.report.mistakes:
            counts.update(m.name for m in g.report.mistakes)
        else:
            unexplained += 1
    return {
        "students": len(graded),
        "right": sum(g.report.ok for g in graded),
        "wrong": sum(not g.report.ok for g in graded),
        "mistakes": dict(counts.most_common()),
        "unexplained": unexplained,
        "malformed": [{"line": line, "error": msg} for line, msg in errors],
    }


def numbers_text(xs) -> str:
    if xs is None:
        return "—"
    inner = ", ".join(f"{x:.4g}" if x else "0" for x in xs)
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


def batch_json(file: str, graded: list[Graded], errors) -> str:
    import json

    return (
        json.dumps(
            {
                "file": file,
                "results": [report_object(g.report, g.row.id) for g in graded],
                "summary": summary(graded, errors),
            },
            indent=2,
            ensure_ascii=False,
        )
        + "\n"
    )


def batch_csv(graded: list[Graded], errors) -> str:
    """A row per student: id, line, right, answer, right value, first wrong step, mistakes."""
    import io

    from .escape import csv_writer

    out = io.StringIO()
    writer = csv_writer(out, lineterminator="\n")  # "=1+1" as an id is no formula (OWASP)
    writer.writerow(
        ["id", "line", "right", "answer", "right_value", "first_wrong_step", "mistakes"]
    )
    for g in graded:
        final = g.report.verdicts[-1]
        first = g.report.first_wrong
        writer.writerow(
            [
                g.row.id,
                g.row.line,
                "yes" if g.report.ok else "no",
                final.given.text,
                numbers_text(final.right),
                "" if first is None else first.given.key,
                ";".join(m.name for m in g.report.mistakes),
            ]
        )
    for line, msg in errors:
        writer.writerow(["", line, "malformed", "", "", "", msg])
    return out.getvalue()
