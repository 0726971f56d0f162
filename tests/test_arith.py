"""The arithmetic backends: one declared protocol, chosen by name, each loading only its own
library; the light decimal reference agrees with the mpmath one.

The references here are the backends themselves, run through the same loop: the decimal
reference must agree with mpmath's to ``REFERENCE_AGREE`` (25) significant digits in every
value the shading records, on every point problem file.
"""

from __future__ import annotations

import json
import math
import random
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

import oracle
from phongcalc.input.toml import load_problem
from phongcalc.model.arith import ARITHMETICS, arith_for, array_arith_for
from phongcalc.model.arith.base import Arith
from phongcalc.model.engine import REFERENCE_AGREE, reference_shading, shade, shading_values
from phongcalc.model.reference import decimal_reference

ROOT = Path(__file__).resolve().parents[1]
POINT_FILES = [p for p in sorted((ROOT / "problems").glob("*.toml")) if load_problem(p).is_point]
PROTOCOL = [name for name in vars(Arith) if not name.startswith("_")] + ["name", "exact"]


def made(name: str):
    return ARITHMETICS[name](30) if name in ("mp", "decimal") else ARITHMETICS[name]()


@pytest.mark.parametrize("name", sorted(ARITHMETICS))
def test_every_backend_offers_the_whole_protocol(name):
    ar = made(name)
    missing = [op for op in PROTOCOL if not hasattr(ar, op)]
    assert not missing, f"{name} lacks {missing}"


def test_names_pick_backends():
    assert type(arith_for("float64")).__name__ == "PyFloatArith"
    assert type(arith_for("float32")).__name__ == "FloatArith"
    assert type(array_arith_for("float64")).__name__ == "FloatArith"
    assert arith_for("mp:30").digits == 30 and ARITHMETICS["decimal"](40).digits == 40
    assert arith_for("exact").exact


@pytest.mark.parametrize("precision", ["mp", "x", "mp:3", "float8", "decimal:40", "surds"])
def test_a_precision_that_is_none_says_so(precision):
    from phongcalc.errors import PhongError

    with pytest.raises(PhongError, match="precision"):
        arith_for(precision)


PROBE = """
import sys
from phongcalc.input.toml import load_problem
from phongcalc.model.arith import ARITHMETICS
from phongcalc.model.engine import shade
name, _, digits = sys.argv[1].partition(":")
ar = ARITHMETICS[name](int(digits)) if name == "decimal" else sys.argv[1]  # (a name: surds)
shade(load_problem("problems/q08-point-p.toml"), ar)
print(" ".join(sorted({"numpy", "sympy", "mpmath"} & set(sys.modules))))
"""


@pytest.mark.parametrize(("precision", "loads"), [
    ("float64", ""), ("exact", ""), ("mp:20", "mpmath"), ("decimal:40", ""),
    ("float32", "numpy"),
])
def test_only_the_numpy_backends_load_numpy(precision, loads):
    """``shade(p, "mp:20")`` and ``shade(p, "exact")`` (the surds: no sympy either) load no
    numpy; the Python-float and decimal points load nothing heavy."""
    run = subprocess.run([sys.executable, "-c", PROBE, precision], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == loads


@pytest.mark.parametrize("path", POINT_FILES, ids=lambda p: p.name)
def test_decimal_reference_agrees_with_mpmath(path):
    problem = load_problem(path)
    dec = decimal_reference(problem)
    mp, why = reference_shading(problem)
    assert dec is not None and why is None
    tol = mp.arith.mp.mpf(10) ** -REFERENCE_AGREE
    for x, y in zip(shading_values(dec), shading_values(mp), strict=True):
        x = mp.arith.mp.mpf(str(x))
        assert abs(x - y) <= tol * max(abs(y), mp.arith.mp.mpf(10) ** -40)


def test_the_shown_numbers_are_the_same_for_every_backend_of_a_point():
    """The colour of a point is the same in Python floats, numpy float32 (to its precision)
    and the exact, mp and decimal arithmetics (to float64)."""
    problem = load_problem(ROOT / "problems" / "q08-point-p.toml")
    want = shade(problem, "float64").I
    for ar in (arith_for("exact"), arith_for("mp:30"), ARITHMETICS["decimal"](40),
               arith_for("float32")):
        s = shade(problem, ar)
        assert s.arith.floats(s.I) == pytest.approx(want, abs=1e-6), ar.name
    assert json.dumps(want) == "[1.0, 1.0, 0.0]"


@pytest.mark.parametrize("name", sorted(set(ARITHMETICS) - {"exact"}))
def test_fused_colour_operations_are_their_compositions(name):
    """color_scale_product and color_sum (one call on a point's path) give what the two calls
    they replace give, value for value and channel for channel."""
    from fractions import Fraction

    ar = made(name)
    a = ar.color((Fraction(1, 3), Fraction(2, 7), Fraction(5, 11)))
    b = ar.color((Fraction(3, 5), Fraction(0), Fraction(7, 9)))
    c = ar.color((Fraction(1, 10), Fraction(1, 6), Fraction(2, 3)))
    s = ar.scalar(Fraction(5, 13))
    for channels in ((True, True, True), (True, False, True), (False, False, False)):
        fused = ar.color_scale_product(a, b, s, channels)
        composed = ar.color_scale(ar.color_product(a, b, channels), s, channels)
        assert repr(ar.floats(fused)) == repr(ar.floats(composed)), channels
    want = ar.color_add(ar.color_add(a, b), c)
    assert repr(ar.floats(ar.color_sum(a, b, c))) == repr(ar.floats(want))


@pytest.mark.parametrize(
    ("d", "n"),
    [("0.25", 8), ("0.5", 997), ("0.999", 3),
     ("1.23456789012345678901234567890123456789012345678901234567891e-30", 10**6)],
)
def test_decimal_whole_powers_by_squaring_are_right_to_their_digits(d, n):
    # (1 − d)^n and x^n, n whole, against mpmath at twice the digits (an independent
    # evaluation: exp(n·log1p(−d))); 1 − d for a 60-digit d ≈ 1.2e-30 needs 90 digits, and a
    # million squarings' worth of exponent multiplies any digit it loses.
    from decimal import Decimal

    import mpmath

    from phongcalc.model.arith.decimal import DecimalArith

    ar = DecimalArith(60)
    ctx = mpmath.MPContext()
    ctx.dps = 120
    want = ctx.exp(n * ctx.log1p(-ctx.mpf(d)))
    with ar.context():
        got = ar.power_one_minus(Decimal(d), n)
        got_x = ar.power(1 - Decimal(d), n) if Decimal(d) >= Decimal("1e-6") else got
    for value in (got, got_x):
        assert abs(ctx.mpf(str(value)) - want) <= abs(want) * ctx.mpf(10) ** -58


# The float64 point's reference: settled by the float64 shading where it agrees ----------------
def many_lights(count: int, model: str = "phong", seed: int = 7) -> dict:
    """A point lit by ``count`` seeded directional lights, in the oracle's spec (decimal
    strings): three-decimal directions, every light in front of the surface, some behind the
    highlight (R̂·V̂ < 0) and some far from it (R̂·V̂ < 1/2, where the dot product is taken
    directly)."""
    rng = random.Random(seed)
    lights = []
    for _ in range(count):
        L = [rng.randint(-999, 999) / 1000, rng.randint(-999, 999) / 1000,
             rng.randint(1, 1000) / 1000]
        lights.append({"I_L": [str(rng.choice((0.001, 0.3, 1)))] * 3,
                       "L": [repr(x) for x in L]})
    return {"I_a": ["0.1"] * 3, "k_a": ["0.5"] * 3, "k_d": ["0.6"] * 3, "k_s": ["0.4"] * 3,
            "n": "8", "N": ["0", "0.1", "1"], "V": ["0.3", "-0.2", "1"], "lights": lights,
            "model": model}


def spec_problem(spec: dict):
    from decimal import Decimal

    from phongcalc.input.toml import Where, problem_from_mapping

    def number(s):
        return Decimal(s)

    data = {
        "problem": {"title": "many", "model": spec.get("model", "phong")},
        "ambient": {"I_a": [number(x) for x in spec["I_a"]]},
        "material": {k: [number(x) for x in spec[k]] for k in ("k_a", "k_d", "k_s")}
        | {"n": number(spec["n"])},
        "lights": [{"I_L": [number(x) for x in light["I_L"]],
                    "L": [number(x) for x in light["L"]]} for light in spec["lights"]],
        "geometry": {"N": [number(x) for x in spec["N"]], "V": [number(x) for x in spec["V"]]},
    }
    return problem_from_mapping(data, Where("many.toml"))


def assert_right_to_the_claimed_digits(reference, truth, digits: int):
    """Every value of the decimal ``reference`` within 10^−REFERENCE_AGREE of the oracle's,
    relatively; a value near 0 within 10^−(D − 10), D the digits the reference was settled at
    (the two-evaluation contract: an exact 0 reached as a rounding residue)."""
    mp = oracle.mp
    tol, floor = mp.mpf(10) ** -REFERENCE_AGREE, mp.mpf(10) ** -(digits - REFERENCE_AGREE - 10)
    phong = reference.problem.model == "phong"
    pairs = [(reference.N_hat, truth.N_hat), (reference.V_hat, truth.V_hat),
             (reference.diffuse, truth.diffuse), (reference.specular, truth.specular),
             (reference.I_unclamped, truth.I_unclamped)]
    for rec, want in zip(reference.lights, truth.lights, strict=True):
        pairs += [(rec.L_hat, want.L_hat), ((rec.N_dot_L_raw,), (want.N_dot_L,)),
                  (rec.diffuse, want.diffuse), (rec.specular, want.specular),
                  ((rec.spec_factor,), (want.spec_factor,)),
                  (rec.R_hat if phong else rec.H_hat, want.R_hat if phong else want.H_hat),
                  ((rec.spec_dot_raw,), (want.R_dot_V if phong else want.N_dot_H,))]
    checked = 0
    for got, want in pairs:
        if got is None or None in got:  # not computed: the plan left it out (a gated light)
            continue
        for x, y in zip(got, want, strict=True):
            x = mp.mpf(str(x))
            assert abs(x - y) <= tol * max(abs(y), floor), (x, y)
            checked += 1
    assert checked > 10 * len(truth.lights)


@pytest.mark.parametrize("model", ["phong", "blinn-phong"])
def test_the_reference_of_many_lights_is_right_to_the_digits_it_claims(model):
    # 300 lights: the float64 shading agrees with the D-digit evaluation, which is returned;
    # every one of its values against the oracle (mpmath at 80 digits, nothing of phongcalc).
    from phongcalc.model.engine import reference_digits

    spec = many_lights(300, model)
    problem = spec_problem(spec)
    reference = decimal_reference(problem, shade(problem, "float64"))
    digits = reference_digits(problem)
    assert reference.arith.name == f"decimal:{digits}"
    assert_right_to_the_claimed_digits(reference, oracle.shade(spec, 80), digits)
    assert decimal_reference(problem).arith.name == reference.arith.name  # check made inside


def test_where_float64_strays_the_reference_is_settled_at_2d_plus_10_digits():
    # bo20: Blinn-Phong with V̂ within 1e-20 of −L̂, float64's half vector is O(1) off (its
    # stated error 9.8e-4): float64 agrees with nothing, and the D- and (2D + 10)-digit
    # evaluations settle the reference, right against the oracle as the file's others.
    from phongcalc.model.engine import reference_digits
    from phongcalc.model.reference import decimal_shading, float_agrees

    path = ROOT / "tests" / "data" / "bo20.toml"
    problem = load_problem(path)
    digits = reference_digits(problem)
    assert not float_agrees(shade(problem, "float64"), decimal_shading(problem, digits))
    reference = decimal_reference(problem)
    assert reference.arith.name == f"decimal:{2 * digits + 10}"
    assert_right_to_the_claimed_digits(reference, oracle.shade(path, 160), digits)


def test_a_backend_reused_for_another_problem_gives_the_values_of_a_fresh_one():
    # DecimalArith remembers denominators' reciprocals and each vector's norm: the values
    # must be those a fresh backend computes, whatever it shaded before.
    from phongcalc.model.arith.decimal import DecimalArith

    first, second = spec_problem(many_lights(40, seed=1)), spec_problem(many_lights(40, seed=2))
    shared = DecimalArith(70)
    with shared.context():
        shade(first, shared)
        again = shading_values(shade(second, shared))
    fresh = DecimalArith(70)
    with fresh.context():
        want = shading_values(shade(second, fresh))
    assert [x.as_tuple() for x in again] == [x.as_tuple() for x in want]


def test_float64_settles_the_reference_only_where_it_agrees_in_every_value():
    # One value moved by 2e-9 relatively, or a residue of an exact 0 in float64 beyond 1e-15,
    # or a tiny value that is no residue (1e-40, agreeing only absolutely): the check fails.
    import copy
    from decimal import Decimal

    from phongcalc.model.engine import reference_digits
    from phongcalc.model.reference import decimal_shading, float_agrees

    problem = spec_problem(many_lights(5))
    check = shade(problem, "float64")
    shading = decimal_shading(problem, reference_digits(problem))
    assert float_agrees(check, shading)

    def with_value(s, i, value):
        s = copy.copy(s)
        s.lights = list(s.lights)
        s.lights[i] = copy.copy(s.lights[i])
        s.lights[i].spec_factor = value
        return s

    i = next(k for k, rec in enumerate(check.lights) if rec.spec_factor)
    assert not float_agrees(with_value(check, i, check.lights[i].spec_factor * (1 + 2e-9)),
                            shading)
    zero = with_value(shading, i, Decimal(0))
    assert float_agrees(with_value(check, i, 1e-16), zero)
    assert not float_agrees(with_value(check, i, 1e-14), zero)
    tiny = with_value(shading, i, Decimal("1e-40"))
    assert not float_agrees(with_value(check, i, 2e-40), tiny)
    assert float_agrees(with_value(check, i, 1e-40), tiny)


@pytest.mark.parametrize("digits", [28, 45, 61, 66, 74, 151, 400])
def test_decimal_sqrt_is_decimals_own_root_near_1_and_elsewhere(digits):
    # DecimalArith.sqrt takes √(1 + δ) as 1 + δ/2 rounded down where δ is tiny (‖R̂‖² of a
    # reflected unit vector) and remembers an exact 1's root by its exponent: the very Decimal
    # x.sqrt(ctx) gives, exponent and trailing zeros included, on seeded values (near 1 on
    # either side and at the edge of the shortcut, exact 1s written with any zeros, squares,
    # and the norms of unit vectors made in the backend).
    from decimal import Decimal, localcontext

    from phongcalc.model.arith.decimal import DecimalArith

    rng = random.Random(digits)
    ar = DecimalArith(digits)
    ctx = ar.ctx
    values = []
    for _ in range(3000):
        e = rng.randint(digits // 2, digits + 3)
        k = rng.randint(-(10 ** rng.randint(0, 8)), 10 ** rng.randint(0, 8))
        values.append(ctx.add(Decimal(1), Decimal(k).scaleb(-e)))
    values += [Decimal("1." + "0" * z) for z in range(digits + 3)]
    values += [Decimal(rng.randint(1, 10**digits)).scaleb(rng.randint(-80, 80), ctx)
               for _ in range(500)]
    values += [Decimal(m * m).scaleb(2 * rng.randint(-9, 9)) for m in range(1, 300)]
    for _ in range(500):
        v = [Decimal(rng.randint(-999999, 999999)).scaleb(-6) for _ in range(3)]
        with localcontext(ctx):
            n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt(ctx)
            u = [x / n for x in v]
            values.append(u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
    values += [Decimal(0), Decimal("0.000"), Decimal("0.1"), Decimal("9.99")]
    for x in values:
        assert ar.sqrt(x).as_tuple() == x.sqrt(ctx).as_tuple(), x


def test_decimal_scalars_are_the_quotients_divided_out():
    # DecimalArith.scalar multiplies p by the exact Decimal 1/q of a decimal's denominator:
    # the Decimal p/q divided gives, exponent included, rounded or exact, and divides where
    # 1/q has no exact Decimal (a third).
    from decimal import Decimal

    from phongcalc.model.arith.decimal import DecimalArith

    rng = random.Random(3)
    for digits in (10, 30, 66):
        ar = DecimalArith(digits)
        for _ in range(3000):
            q = Fraction(rng.randint(-10**rng.randint(0, 40), 10**rng.randint(0, 40)),
                         rng.choice((1, 3, 7, 2**rng.randint(0, 80) * 5**rng.randint(0, 80))))
            want = ar.ctx.divide(Decimal(q.numerator), Decimal(q.denominator))
            assert ar.scalar(q).as_tuple() == want.as_tuple(), q


def test_the_float64_check_gives_its_answer_as_written_at_15_digits_first():
    # floats_agree tries the 15-digit shortcut first (within 0.99e-9 of each value rounded to
    # 15 digits, every one a normal float): seeded lists of values within 0.98e-9 and at
    # 1e-9 ± 3e-12 from their decimals, residues of an exact 0, zeros, NaN, infinities and
    # values beyond float64's normal range get the answer of the check without it.
    from decimal import Decimal

    from phongcalc.model.reference import floats_agree

    rng = random.Random(11)
    kinds = ("close", "near", "far", "zero", "residue", "tiny", "huge", "subnormal", "nan", "inf")
    seen = {True: 0, False: 0}
    for _ in range(3000):
        digits = rng.choice((61, 66, 74))
        xs, values = [], []
        for _ in range(rng.randint(1, 6)):
            kind = rng.choices(kinds, (200, 20, 5, 10, 6, 4, 3, 3, 2, 2))[0]
            y = Decimal(rng.randint(1, 10**30)).scaleb(-30 + rng.randint(-12, 12))
            y = -y if rng.random() < 0.3 else y
            x = float(y)
            if kind == "close":
                x = float(y) * (1 + rng.uniform(-0.98e-9, 0.98e-9))
            elif kind == "near":
                x = float(y) * (1 + rng.choice((1, -1)) * (1e-9 + rng.uniform(-3e-12, 3e-12)))
            elif kind == "far":
                x = float(y) * (1 + rng.uniform(-1e-6, 1e-6))
            elif kind == "zero":
                y, x = Decimal(0), rng.choice((0.0, 1e-300, -0.0))
            elif kind == "residue":
                y, x = Decimal(rng.randint(1, 9)).scaleb(-digits), rng.uniform(-2e-15, 2e-15)
            elif kind == "tiny":
                y = y.scaleb(-300)
                x = float(y) * (1 + rng.uniform(-2e-9, 2e-9))
            elif kind == "huge":
                y = y.scaleb(rng.choice((295, 308, 320)))
                x = float(y) * (1 + rng.uniform(-2e-9, 2e-9))
            elif kind == "subnormal":
                y = y.scaleb(-315)
                x = float(y) + rng.choice((0.0, 5e-324))
            elif kind == "nan":
                x = float("nan")
            else:
                x = rng.choice((math.inf, -math.inf))
            xs.append(x)
            values.append(y)
        want = floats_agree(xs, values, digits, quick=False)
        assert floats_agree(xs, values, digits) == want, (xs, values)
        seen[want] += 1
    assert min(seen.values()) > 300
