"""Every number phongcalc shows, formatted in one place.

Exact values (fractions, sympy expressions) and float values of any precision get their text
and LaTeX here; the printers and the answers of sweeps, spheres, checks and lists call these and
never format a number themselves. A shown decimal that is not the value itself is marked with
≈ by the printers (:func:`is_rounded` tells them).
"""

from __future__ import annotations

import math
import re
from decimal import Decimal, localcontext
from fractions import Fraction
from functools import lru_cache
from math import isqrt

DIGITS = 4  # significant digits of a decimal shown beside an exact form
EXACT_TEXT_LIMIT = 60  # longer exact forms are shown as decimals in text (JSON keeps them)


def exact_text(expr) -> str:
    """sympy's str with √ and ·: ``3*sqrt(2)/10 + 31/50`` → ``3√2/10 + 31/50``."""
    s = str(expr)
    s = re.sub(r"sqrt\((\d+)\)", r"√\1", s)
    s = re.sub(r"(\d)\*√", r"\1√", s)
    return s.replace("**", "^").replace("*", "·")


def float_text(x, dtype) -> str:
    """The shortest decimal that reads back as the same ``dtype`` value."""
    import numpy as np

    x = dtype.type(x)
    if x == 0:
        return "0"
    if not 1e-4 <= abs(float(x)) < 1e6:
        return np.format_float_scientific(x, unique=True, trim="-")
    return np.format_float_positional(x, unique=True, trim="-")


def latex_number(text: str) -> str:
    """``1.5e-12`` → ``1.5 \\times 10^{-12}``; other numbers unchanged."""
    m = re.fullmatch(r"(-?[\d.]+)e([+-]?\d+)", text)
    if m:
        return rf"{m.group(1)} \times 10^{{{int(m.group(2))}}}"
    return text


def terminating(q: Fraction) -> bool:
    """Whether q has a finite decimal expansion (its denominator is 2^a·5^b)."""
    d = q.denominator
    for p in (2, 5):
        while d % p == 0:
            d //= p
    return d == 1


@lru_cache(maxsize=4096)  # a derivation shows the same givens many times (≈60% of derive)
def fraction_text(q: Fraction, digits: int = 17) -> str:
    """A given number as a decimal: exact when it has at most ``digits`` significant digits.

    >>> fraction_text(Fraction(3, 5)), fraction_text(Fraction(-10)), fraction_text(Fraction(1, 3))
    ('0.6', '-10', '0.333333')
    """
    if q.denominator == 1 and abs(q.numerator) < 10**21:
        return str(q.numerator)
    if q and terminating(q) and 1e-6 <= abs(q) < 1e21:
        with localcontext() as ctx:
            ctx.prec = 400
            text = format(Decimal(q.numerator) / q.denominator, "f")
        if len(text.replace("-", "").replace(".", "").lstrip("0")) <= digits:
            return text
    if 1e-300 < abs(q) < 1e300 and Fraction(float(q)) == q:  # a float64 value: its shortest
        return short_repr(float(q))  # decimal that reads back as it
    return decimal_of_fraction(q, 6)


def short_repr(x: float) -> str:
    """Python's shortest round-trip decimal, without a trailing ``.0``."""
    text = repr(x)
    return text[:-2] if text.endswith(".0") else text


def decimal_of_fraction(q: Fraction, digits: int) -> str:
    """q rounded to ``digits`` significant digits, any magnitude (no float overflow)."""
    if q == 0:
        return "0"
    if 1e-300 < abs(q) < 1e300:
        return f"{float(q):.{digits}g}"
    with localcontext() as ctx:
        ctx.prec = digits + 5
        mantissa, exponent = f"{Decimal(q.numerator) / q.denominator:.{digits - 1}e}".split("e")
    if "." in mantissa:
        mantissa = mantissa.rstrip("0").rstrip(".")
    return f"{mantissa}e{int(exponent):+03d}"


@lru_cache(maxsize=4096)
def shows_exactly(q: Fraction) -> bool:
    """Whether :func:`fraction_text` shows q itself, not a rounded decimal of it.

    >>> shows_exactly(Fraction(3, 5)), shows_exactly(Fraction(1, 3)), shows_exactly(Fraction(0.1))
    (True, False, False)
    """
    if q.denominator == 1:
        return abs(q.numerator) < 10**21 or fraction_text(q) == decimal_of_fraction(q, 60)
    return terminating(q) and fraction_text(q) == fraction_text(q, digits=10**6) and (
        "e" not in fraction_text(q)
    )


def root_text(q: Fraction) -> tuple[str, str]:
    """√q as text and LaTeX, simplified when q is a perfect square."""
    num, den = q.numerator, q.denominator
    if isqrt(num) ** 2 == num and isqrt(den) ** 2 == den:
        r = Fraction(isqrt(num), isqrt(den))
        return fraction_text(r), fraction_text(r)
    t = fraction_text(q)
    return f"√{t}", rf"\sqrt{{{t}}}"


def root_decimal(q: Fraction) -> float | None:
    """√q as the nearest float64 (None beyond float64's range), without overflow on the way."""
    with localcontext() as ctx:
        ctx.prec = 40
        x = float((Decimal(q.numerator) / Decimal(q.denominator)).sqrt())
    return x if math.isfinite(x) else None


def given_float(q: Fraction) -> float | None:
    """A given number as the nearest float64, or None beyond float64's range."""
    try:
        return float(q)
    except OverflowError:
        return None


def short(x: float, digits: int = DIGITS) -> str:
    """x to ``digits`` significant digits (``0`` for zero): the decimal beside an exact form."""
    return f"{x:.{digits}g}" if x != 0 else "0"


def vector_text(parts, latex: bool = False) -> str:
    inner = ", ".join(parts)
    return rf"\langle {inner} \rangle" if latex else f"⟨{inner}⟩"


def colour_text(parts, latex: bool = False) -> str:
    inner = ", ".join(parts)
    return rf"\left[ {inner} \right]" if latex else f"[{inner}]"


def join(parts: list[str], kind: str, latex: bool = False) -> str:
    """Components as a scalar, a vector ⟨…⟩ or a colour […]."""
    if kind == "scalar":
        return parts[0]
    return vector_text(parts, latex) if kind == "vector" else colour_text(parts, latex)


def floats_text(xs, digits: int = DIGITS, kind: str = "colour") -> str:
    """Floats (a colour, a vector) to ``digits`` significant digits."""
    return join([short(float(x), digits) for x in xs], kind)


def rounds(xs, digits: int = DIGITS) -> bool:
    """Whether :func:`floats_text` shows any of xs rounded."""
    return any(float(short(float(x), digits)) != float(x) for x in xs)


def approx(xs, digits: int = DIGITS, kind: str = "colour") -> str:
    """``≈ [0.4243, …]`` when the shown digits round the value, else the value: ``[0.5, 1, 0]``."""
    text = floats_text(xs, digits, kind)
    return f"≈ {text}" if rounds(xs, digits) else text
