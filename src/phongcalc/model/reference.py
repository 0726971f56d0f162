"""A light reference for the float64 point: the engine's own loop in Python's decimal.

The errors a float64 derivation shows are measured against a reference known right. The
engine's (:func:`phongcalc.model.engine.reference_shading`) is mpmath at D and 2D + 10 digits;
this one runs the same loop in :mod:`decimal` (:class:`~phongcalc.model.arith.decimal.
DecimalArith`, the mp backend's formulas), settled the same way, so ``solve --precision
float64`` loads neither numpy nor mpmath. Where the decimal backend cannot follow the mpmath
one (a spotlight whose cutoff has an irrational cosine, or 180°, which the derivation shows
through mpmath), or the two evaluations disagree, :func:`decimal_reference` returns None and
the caller takes the engine's.
"""

from __future__ import annotations

from decimal import Decimal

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


def covered(problem: Problem) -> bool:
    """Whether the decimal reference follows the mpmath one on this point: every spotlight's
    cutoff has a rational cosine other than 180° (OpenGL's "no spotlight")."""
    return problem.is_point and all(
        light.spot_direction is None
        or light.spot_cutoff in RATIONAL_COS_SQUARED  # a cone decided without mpmath
        for light in problem.lights
    )


def decimal_reference(problem: Problem) -> Shading | None:
    """The decimal reference as :func:`~phongcalc.model.engine.reference_shading` settles its
    mpmath one: at D digits (:func:`~phongcalc.model.engine.reference_digits`) and at 2D + 10,
    every value agreeing to ``REFERENCE_AGREE`` digits (a value near 0 to within
    10^−(D − 10)); the wider one is returned. None where it is not covered or they disagree
    (the engine raises the digits further, or says that no reference could be had).

    >>> from phongcalc.input.toml import load_problem
    >>> decimal_reference(load_problem("problems/q08-point-p.toml")).arith.name
    'decimal:140'
    """
    if not covered(problem):
        return None
    digits = reference_digits(problem)
    wider = min(2 * digits + 10, REFERENCE_MAX_DIGITS)
    try:
        a = shade(problem, DecimalArith(digits))
        b = shade(problem, DecimalArith(wider))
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
