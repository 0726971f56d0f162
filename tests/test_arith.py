"""The arithmetic backends: one declared protocol, chosen by name, each loading only its own
library; the light decimal reference agrees with the mpmath one.

The references here are the backends themselves, run through the same loop: the decimal
reference must agree with mpmath's to ``REFERENCE_AGREE`` (25) significant digits in every
value the shading records, on every point problem file.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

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
