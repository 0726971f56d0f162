"""The surd arithmetic (:mod:`phongcalc.model.surds`) run through the one loop gives what the
loop gives on sympy, byte for byte: every printer's output, the JSON's exact strings and step
arguments, and check's verdicts; the surd printer (:mod:`phongcalc.printers.exact`) prints what
sympy 1.14 prints.

The reference is the sympy path itself (``surds.ENABLED = False``), whose forms are the
published contract. Random scenes: seeded, in the class the fast path covers (small integer and
one-decimal coordinates, 1–3 point or directional lights, integer n); their count is
``PHONGCALC_EXACT_SCENES`` (default 4: sympy takes about 0.3 s a scene; a run with 300 is
quoted in docs/performance.md).
"""

from __future__ import annotations

import os
import random
from fractions import Fraction
from functools import cache

import pytest
import sympy
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from conftest import PROBLEMS, printed
from phongcalc.api import load, solve_problem
from phongcalc.model.arith import surds
from phongcalc.model.arith.exact import ExactArith, certified
from phongcalc.model.arith.surds import FastExactArith
from phongcalc.model.engine import shade, shade_fast_exact
from phongcalc.model.surds import OutsideError, Surd, root_of_rational
from phongcalc.printers.exact import SympyOrderError, exact_latex, exact_str
from phongcalc.printers.numbers import certified_text, exact_text

SCENES = int(os.environ.get("PHONGCALC_EXACT_SCENES", "4"))


@cache
def solved(source: str, fast: bool):
    """The exact derivation of a problem file or of ``scene(seed)`` ("seed 3"), by the fast
    path or by sympy's (computed once: the printers and check both read it)."""
    problem = load(scene(int(source[5:])) if source.startswith("seed ") else source)
    surds.ENABLED = fast
    try:
        return solve_problem(problem, "exact")
    finally:
        surds.ENABLED = True


def outputs(d) -> dict[str, str]:
    """Every printer's output of a derivation."""
    return {
        "json": printed("json", d),
        "text": printed("text", d),
        "markdown": printed("markdown", d),
        "latex": printed("latex", d),
    }


def assert_same(source: str):
    assert solved(source, True) == solved(source, False)  # every field of every step's Value
    fast, slow = outputs(solved(source, True)), outputs(solved(source, False))
    for fmt in slow:
        assert fast[fmt] == slow[fmt], fmt


def vector(r: random.Random, zero_ok: bool = False) -> list:
    while True:
        v = [r.choice([r.randint(-5, 5), round(r.uniform(-3, 3), 1)]) for _ in range(3)]
        if zero_ok or any(v):
            return v


def scene(seed: int) -> dict:
    """A random one-point scene of the class: point and directional lights, integer n."""
    r = random.Random(seed)
    lights = []
    for _ in range(r.randint(1, 3)):
        light = {"I_L": r.choice([1, 0.5, [1, 0.8, 0.6], [0.3, 0.2, 1]])}
        if r.random() < 0.5:
            light["L"] = vector(r)
        else:
            light["position"] = vector(r)
            if r.random() < 0.3:  # b = 0: the attenuation stays rational
                light["attenuation"] = [r.choice([1, 0.5]), 0, r.choice([0.1, 0.25])]
        lights.append(light)
    data = {
        "problem": {"title": f"random scene {seed}", "gate_specular": r.random() < 0.8},
        "ambient": {"I_a": r.choice([0.2, [0.1, 0.2, 0.3], 0])},
        "material": {
            "k_a": r.choice([0.5, [0.6, 0.6, 0]]),
            "k_d": r.choice([0.7, [0.6, 0.3, 0.1], 1]),
            "k_s": r.choice([0.5, 0.25, [0.5, 0.5, 0]]),
            "n": r.choice([0, 1, 2, 3, 4, 5, 10, 20, 50]),
        },
        "lights": lights,
        "geometry": {"N": vector(r), "V": vector(r)},
    }
    if any("position" in light for light in lights):
        P = vector(r, zero_ok=True)
        data["geometry"]["P"] = P
        for light in lights:  # a light at P is refused by the loader: move it
            if light.get("position") == P:
                light["position"] = [x + 1 for x in P]
    return data


POINT_PROBLEMS = [p for p in PROBLEMS if load(p).is_point and load(p).triangle is None]
TRIANGLES = [p for p in PROBLEMS if load(p).triangle is not None]


@pytest.mark.parametrize("path", TRIANGLES, ids=lambda p: p.name)
def test_triangle_files_print_as_sympy(path):
    """A triangle's every mode, by the fast path and by sympy's: the same record, the same
    output in every format (check's reference is the mode asked: tests/test_check.py)."""
    assert_same(str(path))


@pytest.mark.parametrize("path", POINT_PROBLEMS, ids=lambda p: p.name)
def test_problem_files_print_and_check_as_sympy(path):
    """Every printer's output, and check's report on the lecture's answers and on wrong ones
    (its reference is this derivation: :func:`phongcalc.homework.check.reference_derivation`)."""
    assert_same(str(path))
    expected = load(path).expected
    if expected is None:
        return
    answers = []
    for key in ("I", "I_unclamped"):
        want = getattr(expected, key)
        if want is not None:
            answers.append((key, ",".join(f"{float(x):g}" for x in want)))  # the lecture's
    I = [float(x) for x in expected.I or expected.I_unclamped]
    answers.append(("I", ",".join(f"{max(0.0, x - 0.1):g}" for x in I)))  # wrong
    answers.append(("I", ",".join(f"{x / 2:g}" for x in I)))  # wrong
    reports = check_reports(path, answers)
    half = len(reports) // 2
    for (_, key, text, fast), (_, _, _, slow) in zip(reports[:half], reports[half:], strict=True):
        assert fast == slow, (key, text)


def test_lecture_points_take_the_fast_path():
    """The lecture's point problems are in the class: none of them needs sympy."""
    taken = [p.name for p in POINT_PROBLEMS if shade_fast_exact(load(p)) is not None]
    assert "q08-point-p.toml" in taken and "hw-two-lights.toml" in taken
    assert len(taken) == len(POINT_PROBLEMS)


def test_random_scenes_print_as_sympy():
    fast = 0
    for seed in range(SCENES):
        fast += shade_fast_exact(load(scene(seed))) is not None
        assert_same(f"seed {seed}")
    assert fast >= SCENES * 3 // 4  # the scenes are the class: most take the fast path


# The printers on random field elements ----------------------------------------------------------
SQUAREFREE = [2, 3, 5, 6, 7, 10, 11, 13, 14, 15, 21, 30, 101, 1155]
fractions = st.fractions(min_value=-30, max_value=30, max_denominator=60)


def sympy_of(terms: dict[int, Fraction]):
    expr = sympy.Integer(0)
    for s, q in terms.items():
        expr += sympy.Rational(q.numerator, q.denominator) * sympy.sqrt(s)
    return sympy.radsimp(sympy.expand(expr))


@settings(max_examples=20, deadline=None)
@given(
    r0=fractions,
    parts=st.dictionaries(st.sampled_from(SQUAREFREE), fractions.filter(bool), max_size=4),
)
def test_printer_matches_sympy(r0, parts):
    terms = {s: q for s, q in parts.items() if q}
    if r0:
        terms[1] = r0
    x = Surd(terms)
    expr = sympy_of(terms)
    try:
        text, tex, number, six = exact_str(x), exact_latex(x), x.float_of(), x.certified_text()
    except ValueError:  # OutsideError or the printer's SympyOrderError
        assume(False)  # a near-tie the fast path leaves to sympy
    assert text == str(expr) == str(x)
    assert exact_text(x) == exact_text(expr)
    assert tex == sympy.latex(expr)
    assert number == float(certified(expr, 20))
    assert six == certified_text(expr, 6)


@pytest.mark.parametrize("terms", [
    {1: Fraction(1), 2: Fraction(-1, 10**9)},  # within rounding of 1: sympy shows 1 − δ
    {1: Fraction(3), 7: Fraction(1, 10**12)},
    {1: Fraction(1234565, 10**7)},  # a rational exactly on a 6-digit rounding edge
    {3: Fraction(1, 10**40)},
    {1: Fraction(-5, 3), 5: Fraction(2, 7), 11: Fraction(-9, 13)},
])
def test_certified_decimals_match_sympy(terms):
    x = Surd(terms)
    expr = sympy_of(terms)
    assert x.certified_text() == certified_text(expr, 6)
    assert x.float_of() == float(certified(expr, 20))


@settings(max_examples=10, deadline=None)
# A near-tie that sympy's float ordering decides: (−344/23 − 4√14)⁴, refused, left to sympy.
@example(a=Fraction(-344, 23), b=Fraction(-4), c=Fraction(0), d=Fraction(0), s=14, t=2, n=4)
@given(a=fractions, b=fractions, c=fractions, d=fractions, s=st.sampled_from(SQUAREFREE),
       t=st.sampled_from(SQUAREFREE), n=st.integers(0, 7))
def test_arithmetic_matches_sympy(a, b, c, d, s, t, n):
    """Products, powers, roots and signs of Q(√s, √t) as sympy computes them."""
    x = Surd.rational(a) + Surd({s: b}) if b else Surd.rational(a)
    y = Surd.rational(c) + Surd({t: d}) if d else Surd.rational(c)
    X, Y = sympy_of(x.terms), sympy_of(y.terms)
    for mine, theirs in ((x * y, X * Y), (x**n, X**n), (x - y, X - Y)):
        theirs = sympy.radsimp(sympy.expand(theirs))
        try:
            assert str(mine) == str(theirs)
        except (OutsideError, SympyOrderError):
            continue  # a near-tie in sympy's float ordering: left to sympy
        assert mine.sign() == sympy.sign(theirs)
    q = abs(a) + Fraction(1, 7)
    assert str(root_of_rational(q)) == str(sympy.sqrt(sympy.Rational(q.numerator, q.denominator)))


def test_large_cofactor_is_left_to_sympy():
    """A radicand whose primes above sympy's trial division bound (2^15) might hide a square
    (p²·q, all three large) is refused rather than printed differently; below 2^45 what is
    left is p, p·q or p², which sympy factors as the fast path does."""
    p, q = 1_000_003, 1_000_033  # primes above 2^15
    with pytest.raises(OutsideError):
        root_of_rational(Fraction(p * p * q))
    for m in (Fraction(2 * p * p), Fraction(p * q, 3), Fraction(98, 3), Fraction(p)):
        assert str(root_of_rational(m)) == str(sympy.sqrt(sympy.Rational(m.numerator,
                                                                           m.denominator)))
    x, y = root_of_rational(Fraction(p * 2)), root_of_rational(Fraction(p * 3))
    assert str(x * y) == str(sympy.sqrt(2 * p) * sympy.sqrt(3 * p))  # p·√6
    with pytest.raises(OutsideError):
        root_of_rational(Fraction(p * q)) * root_of_rational(Fraction(p * 5))


# What falls back ----------------------------------------------------------------------------------
BASE = {
    "problem": {"title": "fallback"},
    "ambient": {"I_a": 0.2},
    "material": {"k_a": 0.5, "k_d": 0.7, "k_s": 0.5, "n": 4},
    "lights": [{"I_L": 1, "L": [1, 2, 2]}],
    "geometry": {"N": [0, 1, 1], "V": [1, 1, 3]},
}


def variant(**changes) -> dict:
    data = {k: dict(v) if isinstance(v, dict) else [dict(x) for x in v] for k, v in BASE.items()}
    for section, (key, value) in changes.items():
        target = data[section] if section != "lights" else data["lights"][0]
        target[key] = value
    return data


FALLBACKS = {
    "non-integer n": variant(material=("n", 2.5)),
    "blinn-phong": variant(problem=("model", "blinn-phong")),
    "spotlight": {**BASE, "lights": [{"I_L": 1, "position": [1, 2, 2], "spot_direction":
                                      [-1, -2, -2], "spot_cutoff": 30, "spot_exponent": 2}],
                  "geometry": {**BASE["geometry"], "P": [0, 0, 0]}},
    "attenuation with a root": {**BASE, "lights": [{"I_L": 1, "position": [1, 1, 1],
                                                    "attenuation": [1, 0.5, 0.1]}],
                                "geometry": {**BASE["geometry"], "P": [0, 0, 0]}},
}


@pytest.mark.parametrize("name", FALLBACKS)
def test_outside_the_class_sympy_answers(name):
    """The fast path declines, and the exact shading is sympy's own (so its output is)."""
    problem = load(FALLBACKS[name])
    assert shade_fast_exact(problem) is None
    assert isinstance(shade(problem, "exact").arith, ExactArith)


def test_the_base_scene_itself_is_fast():
    """The fallback scenes differ from a fast one in the one thing named."""
    problem = load(BASE)
    assert isinstance(shade(problem, "exact").arith, FastExactArith)


# check: the same verdicts and diagnoses -----------------------------------------------------------
def check_reports(path, answers):
    """report_object of each answer, against the fast reference, then against sympy's."""
    from phongcalc.homework.check import check, given, report_object
    from phongcalc.homework.mistakes import CATALOGUE, evaluate

    problem = load(path)
    evaluated = evaluate(problem, CATALOGUE)  # float64: the same for both references
    out = []
    for fast in (True, False):
        reference = solved(str(path), fast)  # what check.reference_derivation gives
        for key, text in answers:
            report = check(problem, [given(key, text, 0.005)], reference, evaluated)
            out.append((fast, key, text, report_object(report)))
    return out


def test_check_reference_is_the_fast_derivation():
    from phongcalc.homework.check import reference_derivation

    problem = load("problems/q08-point-p.toml")
    assert reference_derivation(problem) == solved("problems/q08-point-p.toml", True)
    assert isinstance(shade(problem, "exact").arith, FastExactArith)


def test_the_exact_printer_refuses_integers_past_pythons_digit_limit():
    """No str() of an unbounded integer: a coefficient past ~4,200 digits is refused (a
    ValueError, which sends the point to sympy) instead of Python's 4,300-digit error."""
    from phongcalc.printers.exact import SympyOrderError, integer_text, rational_piece

    assert integer_text(-(10**4000)) == "-1" + "0" * 4000
    with pytest.raises(SympyOrderError):
        integer_text(10**5000)
    with pytest.raises(ValueError):
        rational_piece(Fraction(1, 10**5000), latex=True)



def test_rationals_round_and_convert_as_mpmath_does():
    """The integer roundings (``round_fraction``, ``float_of``) against mpmath's own: a
    rational to p bits, nearest with ties to even (``from_rational``), and the float64 of
    mpf(p)/q at 86 bits (mpmath at 25 digits); seeded fractions of every size, exact ties,
    powers of two and their neighbours, subnormal and overflowing floats."""
    import mpmath
    from mpmath.libmp import from_rational

    from phongcalc.model.surds import round_fraction

    rng = random.Random(11)
    cases = [Fraction(1), Fraction(-3, 2), Fraction(2**60 + 1), Fraction(1, 3), Fraction(5, 2**54),
             Fraction(2**53 + 1), Fraction(-(2**53 + 3)), Fraction(1, 10**330), Fraction(10**400),
             Fraction(2**86 - 1, 2**40), Fraction(2**87 - 1)]
    for _ in range(400):
        digits = rng.choice((1, 3, 17, 40, 120))
        q = Fraction(rng.randrange(1, 10**digits), rng.randrange(1, 10**rng.choice((1, 5, 30))))
        q *= Fraction(2) ** rng.randrange(-80, 80)
        cases += [q, -q, q + Fraction(1, 2**rng.randrange(1, 90))]
    for q in cases:
        for prec in (2, 53, 86, 120):
            man, exp = from_rational(q.numerator, q.denominator, prec, "n")[1:3] if q else (0, 0)
            sign = -1 if q < 0 else 1
            want = sign * Fraction(man) * Fraction(2) ** exp
            assert round_fraction(q, prec) == want, (q, prec)
        with mpmath.workprec(86):
            want = float(mpmath.mpf(q.numerator) / q.denominator)
        assert Surd.rational(q).float_of() == want, q
