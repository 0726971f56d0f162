"""One value of a problem, read exactly: numbers, vectors and colours, or a located error.

Every number is read as an exact fraction (``0.6`` is 3/5): a TOML number arrives as a Decimal, a
flag's as the Decimal it was typed as, a Python float as its shortest decimal. The ``place`` each
reader is given (``problems/q08.toml: [geometry] "N"``, ``--N``) starts its one-line message.
"""

from __future__ import annotations

import datetime
from decimal import Decimal
from fractions import Fraction

from phongcalc.errors import ProblemError
from phongcalc.printers.numbers import exponent_text
from phongcalc.problem import Color, Vec


def quoted(names) -> str:
    return ", ".join(f'"{k}"' for k in names)



def to_fraction(value: object, place: str, what: str = "a number") -> Fraction:
    """An exact Fraction from a TOML number (read as Decimal) or an int; else a located error."""
    if (x := plain_fraction(value)) is not None:
        return x
    if isinstance(value, bool) or not isinstance(value, int | Decimal | Fraction | float):
        raise ProblemError(f"{place} is {describe(value)}; give {what}.")
    if isinstance(value, float | Decimal) and not Decimal(value).is_finite():
        kind = "NaN" if Decimal(value).is_nan() else "Infinity" if value > 0 else "-Infinity"
        raise ProblemError(f"{place} is {kind}; give a finite number.")
    if value and not -MAX_EXPONENT <= (e := exponent10(value)) <= MAX_EXPONENT:
        raise ProblemError(
            f"{place} is of order 1E{exponent_text(e)}, beyond 1E±{MAX_EXPONENT}; give a number "
            "of a size phongcalc can work with."
        )
    if isinstance(value, Decimal) and len(value.as_tuple().digits) > MAX_DIGITS:
        raise ProblemError(
            f"{place} has {len(value.as_tuple().digits)} significant digits; give at most "
            f"{MAX_DIGITS}."
        )
    if isinstance(value, float):  # a float from Python code means its shortest decimal: 0.1
        return Fraction(Decimal(repr(value)))
    return Fraction(value)


def plain_fraction(value: object) -> Fraction | None:
    """The Fraction :func:`to_fraction` gives a Decimal or an int that passes all its checks
    (finite, of order within 1E±400, at most 100 digits), found by a shortcut; None for any
    other value, which :func:`to_fraction` then reads and refuses, if it must, as before.

    A file's every number comes this way (a 10,000-light file has 40,000): the checks in C
    methods, not in isinstance tests against unions and ABCs (Fraction(Decimal) asks
    ``isinstance(x, numbers.Rational)``). ``str`` shows every digit of the coefficient, so a
    text of at most 100 characters has at most 100 digits. tests/test_input_values.py holds it
    to the general reading on seeded numbers."""
    if type(value) is Decimal:
        if (
            value.is_finite()
            and len(str(value)) <= MAX_DIGITS
            and (not value or -MAX_EXPONENT <= value.adjusted() <= MAX_EXPONENT)
        ):
            q = _new_object(Fraction)  # coprime_fraction, inline: each call is a tenth of it
            q._numerator, q._denominator = value.as_integer_ratio()
            return q
    elif type(value) is int and -INT_LIMIT < value < INT_LIMIT:
        return coprime_fraction(value, 1)
    return None


def coprime_fraction(numerator: int, denominator: int) -> Fraction:
    """Fraction(numerator, denominator) of two coprime ints, the denominator positive (as
    ``as_integer_ratio`` gives them), without Fraction's gcd and type dispatch: a third of the
    time. It sets the two slots Fraction.__new__ sets (CPython's _numerator, _denominator, which
    3.12's Fraction._from_coprime_ints sets the same way)."""
    q = _new_object(Fraction)
    q._numerator = numerator
    q._denominator = denominator
    return q


_new_object = object.__new__


# Decimal exponents beyond this are refused: 10^400 already lies past every IEEE range (float64
# ends near 1.8E+308 and 4.9E-324), and exact arithmetic on 10^(10^9) would not finish; nor
# would it print the squares and products of numbers of thousands of digits.
MAX_EXPONENT = 400
MAX_DIGITS = 100
INT_LIMIT = 10 ** (MAX_EXPONENT + 1)  # an int of order 1E+400 is below it


def exponent10(value: int | Decimal | Fraction | float) -> int:
    """The decimal exponent of a nonzero number: 2 for 345, -3 for 0.00123."""
    if isinstance(value, Fraction):
        return len(str(abs(value.numerator))) - len(str(value.denominator))
    return Decimal(value).adjusted()


def describe(value: object) -> str:
    if isinstance(value, str):
        return f'the string "{value}"'
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, Decimal | int | float):
        return f"{value}"
    if isinstance(value, datetime.date | datetime.time):
        return f"the date or time {value.isoformat()}"
    return f"{value!r}"


def to_triple(value: object, place: str, what: str, grey: bool) -> tuple[Fraction, ...]:
    if grey and not isinstance(value, list):
        x = plain_fraction(value)
        if x is None:
            x = to_fraction(value, place, f"{what} as [r, g, b] or one number for grey")
        return (x, x, x)
    if type(value) is list and len(value) == 3:  # a file's vector: no place made for each number
        x, y, z = value
        x, y, z = plain_fraction(x), plain_fraction(y), plain_fraction(z)
        if x is not None and y is not None and z is not None:
            return (x, y, z)
    if not isinstance(value, list) or len(value) != 3:
        shape = "[r, g, b] or one number for grey" if grey else "[x, y, z]"
        raise ProblemError(f"{place} is {describe(value)}; give {what} as {shape}.")
    return tuple(to_fraction(v, f"{place}[{i}]") for i, v in enumerate(value))


def to_vector(value: object, place: str, what: str = "a vector", nonzero: bool = True) -> Vec:
    v = to_triple(value, place, what, grey=False)
    if nonzero and not (v[0]._numerator or v[1]._numerator or v[2]._numerator):  # any(v)
        raise ProblemError(f"{place} has zero length; give a nonzero {what}.")
    return v  # type: ignore[return-value]


def to_color(value: object, place: str, what: str = "a colour") -> Color:
    c = to_triple(value, place, what, grey=True)
    if c[0]._numerator < 0 or c[1]._numerator < 0 or c[2]._numerator < 0:  # x < 0, in ints
        raise ProblemError(f"{place} is negative; give {what} of 0 or more in every channel.")
    return c  # type: ignore[return-value]

