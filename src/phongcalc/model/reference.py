"""A light reference for the float64 point: the engine's own loop in Python's decimal.

The errors a float64 derivation shows are measured against a reference known right. The
engine's (:func:`phongcalc.model.engine.reference_shading`) is mpmath at D and 2D + 10 digits;
this one runs the same loop in :mod:`decimal` (:class:`~phongcalc.model.arith.decimal.
DecimalArith`, the mp backend's formulas), so ``solve --precision float64`` loads neither numpy
nor mpmath. Where the decimal backend cannot follow the mpmath one (a spotlight whose cutoff
has an irrational cosine, or 180°, which the derivation shows through mpmath), or the
evaluations disagree, :func:`decimal_reference` returns None and the caller takes the engine's.

**How it is settled.** A reference is known right when two evaluations of the one loop, which
differ only in how each operation rounds, agree far beyond what the shown errors need. To first
order a value's rounding error is a sum of the roundings of the operations behind it, each
multiplied by a factor the loop and the point fix (large where a difference cancels: N̂·L̂ near
0, R̂ near V̂, a large n), the same factors whatever the precision. The first evaluation is at D
digits (:func:`~phongcalc.model.engine.reference_digits`: 60 + the inputs' digits + n's). The
second is the float64 shading the reference is for, where it agrees with the first to
``FLOAT_AGREE`` = 10⁻⁹ relatively in every value (a rounding residue of an exact 0, the D-digit
value below 10^(20 − D), where float64's lies within 10⁻¹⁵ of 0): then no factor exceeds about
10⁻⁹/2⁻¹⁰⁶ ≈ 10²³ (2⁻¹⁰⁶: float64's compensated dot product rounds as if in twice its
precision), so the D-digit values are right to within 10²³·10¹⁻ᴰ ≤ 10⁻³⁷ relatively (D ≥ 61),
beyond the ``REFERENCE_AGREE`` = 25 digits that two decimal evaluations vouch for; a residue
is 0 to within 10^(18 − D) absolutely (where two decimal evaluations vouch for 10^−(D − 10)),
far below float64's own residue, the error shown there. Where float64 strays further (an
ill-conditioned point, where the errors shown are large and what they are measured against
matters most), the second evaluation is the decimal one at 2D + 10 digits, as the engine
settles its mpmath reference, and that one is returned.
Either way the shading runs inside its backend's context, the vectors' conversion included.
"""

from __future__ import annotations

from decimal import Context, Decimal, Overflow, Subnormal, Underflow
from itertools import repeat
from operator import le, mul, sub

from phongcalc.errors import PrecisionError
from phongcalc.model.arith.decimal import DecimalArith
from phongcalc.model.engine import (
    REFERENCE_AGREE,
    REFERENCE_MAX_DIGITS,
    Shading,
    reference_digits,
    shade,
    shading_values,
)
from phongcalc.model.plan import RATIONAL_COS_SQUARED
from phongcalc.problem import Problem

FLOAT_AGREE = 1e-9  # the float64 shading's relative agreement that settles a reference
RESIDUE = 1e-15  # a rounding residue of an exact 0: float64's value within this of 0
TO_FLOAT = Context(prec=17, Emax=10**18 - 1, Emin=-(10**18) + 1)  # a value's digits for float()
# float_agrees() first at 15 digits (float() reads them several times faster than 17), within
# 0.99·FLOAT_AGREE, where every value is 0 or lies in [1e-290, 1e290] (else it signals).
QUICK_FLOAT = Context(prec=15, Emax=290, Emin=-290, traps=[Overflow, Underflow, Subnormal])
QUICK_AGREE = 0.99 * FLOAT_AGREE


def covered(problem: Problem) -> bool:
    """Whether the decimal reference follows the mpmath one on this point: every spotlight's
    cutoff has a rational cosine other than 180° (OpenGL's "no spotlight")."""
    return problem.is_point and all(
        light.spot_direction is None
        or light.spot_cutoff in RATIONAL_COS_SQUARED  # a cone decided without mpmath
        for light in problem.lights
    )


def decimal_shading(problem: Problem, digits: int) -> Shading:
    """The problem's shading in decimal at ``digits`` digits, every operation in its context
    (the vectors' conversion, a light's distance and a transform's eye space too)."""
    ar = DecimalArith(digits)
    with ar.context():
        return shade(problem, ar)


def decimal_reference(problem: Problem, check: Shading | None = None) -> Shading | None:
    """The decimal reference, settled as the module says: at D digits where the float64
    shading ``check`` (made here when not given) agrees with it, else at 2D + 10 where that
    agrees with the D-digit one to ``REFERENCE_AGREE`` digits (a value near 0 to within
    10^−(D − 10)). None where it is not covered or they disagree (the engine raises the digits
    further, or says that no reference could be had).

    >>> from phongcalc.input.toml import load_problem
    >>> decimal_reference(load_problem("problems/q08-point-p.toml")).arith.name
    'decimal:65'
    """
    if not covered(problem):
        return None
    digits = reference_digits(problem)
    try:
        a = decimal_shading(problem, digits)
    except (ArithmeticError, PrecisionError):
        return None
    if check is None:
        try:
            check = shade(problem, "float64")
        except PrecisionError:  # beyond float64: only the decimal evaluations can settle it
            check = None
    if check is not None and float_agrees(check, a):
        return a
    wider = min(2 * digits + 10, REFERENCE_MAX_DIGITS)
    try:
        b = decimal_shading(problem, wider)
    except (ArithmeticError, PrecisionError):
        return None
    tol = Decimal(10) ** -REFERENCE_AGREE
    floor = Decimal(10) ** -(digits - REFERENCE_AGREE - 10)
    va, vb = shading_values(a), shading_values(b)
    if len(va) != len(vb) or not all(
        abs(x - y) <= tol * max(abs(y), floor) for x, y in zip(va, vb, strict=True)
    ):
        return None
    return b


def float_agrees(check: Shading, shading: Shading) -> bool:
    """Whether every value of the float64 shading ``check`` lies within ``FLOAT_AGREE`` of the
    decimal ``shading``'s, relatively, but for a rounding residue of an exact 0 (the decimal
    value below 10^(20 − D), D its digits, and float64's within ``RESIDUE`` = 10⁻¹⁵ of 0).
    Compared in floats, the decimal values rounded to 17 digits first (that rounding and
    float's, 2·10⁻¹⁶, are nothing beside 10⁻⁹). A NaN or an infinity agrees with nothing.

    The same answer, sooner: every value within 0.99·10⁻⁹ of its decimal rounded to 15 digits
    (all of them normal floats) lies within 0.991·10⁻⁹ of the 17-digit one (the two roundings
    differ by 5.4·10⁻¹⁵ relatively), so then it agrees; else the check as written."""
    xs, values = shading_values(check), shading_values(shading)
    return len(xs) == len(values) and floats_agree(xs, values, shading.arith.digits)


def floats_agree(xs: list, values: list, digits: int, quick: bool = True) -> bool:
    """:func:`float_agrees` of the floats ``xs`` and the decimals ``values`` at ``digits``
    (``quick=False``: without the 15-digit shortcut, which tests hold to the same answer)."""
    if quick:
        try:
            ys = list(map(float, map(QUICK_FLOAT.plus, values)))
        except ArithmeticError:  # a value beyond [1e-290, 1e290]: the check as written decides
            ys = None
        if ys is not None and all(
            map(le, map(abs, map(sub, xs, ys)), map(mul, repeat(QUICK_AGREE), map(abs, ys)))
        ):
            return True
    ys = list(map(float, map(TO_FLOAT.plus, values)))
    if all(map(le, map(abs, map(sub, xs, ys)), map(mul, repeat(FLOAT_AGREE), map(abs, ys)))):
        return True  # every value within FLOAT_AGREE relatively: no residue's slack is needed
    sizes = list(map(abs, ys))
    below = 10.0 ** (20 - digits) if digits < 320 else 0.0  # a residue at D digits, in float
    slack = map(mul, map(le, sizes, repeat(below)), repeat(RESIDUE))  # RESIDUE there, else 0
    bounds = map(max, map(mul, repeat(FLOAT_AGREE), sizes), slack)
    return all(map(le, map(abs, map(sub, xs, ys)), bounds))
