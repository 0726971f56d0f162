"""A problem file's numbers read by the shortcut are the numbers the general reading gives.

:func:`phongcalc.input.values.plain_fraction` reads a Decimal or an int that passes every check
of :func:`~phongcalc.input.values.to_fraction` without the checks' isinstance tests, and
:func:`~phongcalc.input.values.coprime_fraction` builds its Fraction without Fraction's
dispatch. Both are held here to the general path (the shortcut switched off) on seeded numbers
and on the ends of the limits (100 digits, 1E±400, zeros of any exponent, NaN and infinities):
the same Fraction, or the same one-line refusal, for each; and to the exact value written,
Fraction(str), an independent reading of the same text.
"""

from __future__ import annotations

import random
from decimal import Decimal
from fractions import Fraction

from phongcalc.errors import ProblemError
from phongcalc.input import values

PLACE = 'x.toml: [[lights]][3] "L"'


def seeded_numbers(seed: int, count: int) -> list:
    """Decimals as a file writes them (signs, digits, exponents around the limits) and ints."""
    rng = random.Random(seed)
    out: list = []
    for _ in range(count):
        digits = "".join(rng.choice("0123456789") for _ in range(rng.choice((1, 3, 6, 17, 99))))
        sign = rng.choice(("", "-", "+"))
        point = rng.randrange(len(digits) + 1)
        text = f"{sign}{digits[:point]}.{digits[point:]}".replace("-.", "-0.").replace("+.", "+0.")
        if text.endswith("."):
            text += "0"
        if text.startswith("."):
            text = "0" + text
        if rng.random() < 0.3:
            text += f"e{rng.randint(-410, 410)}"
        out.append(Decimal(text))
        out.append(rng.randint(-(10**6), 10**6) * rng.choice((1, 10**rng.randint(0, 405))))
    return out


EDGES = [
    Decimal("0"), Decimal("-0"), Decimal("0.000"), Decimal("0E+500"), Decimal("-0E-900"),
    Decimal("1E+400"), Decimal("1E+401"), Decimal("9.99E+400"), Decimal("1E-400"),
    Decimal("1E-401"), Decimal("-1E-401"), Decimal("0." + "1" * 100), Decimal("0." + "1" * 101),
    Decimal("1" * 100), Decimal("-" + "1" * 100), Decimal("1" * 101), Decimal("1." + "0" * 99),
    Decimal("1." + "0" * 100), Decimal("NaN"), Decimal("-NaN"), Decimal("sNaN"),
    Decimal("Infinity"), Decimal("-Infinity"), 0, 1, -1, 10**400, 10**401 - 1, 10**401,
    -(10**401), True, False, 0.1, float("nan"), float("inf"), Fraction(1, 3), "0.5", None,
]


def read(value, monkeypatch=None):
    """to_fraction's Fraction or refusal, with the shortcut on (no monkeypatch) or off."""
    if monkeypatch is not None:
        monkeypatch.setattr(values, "plain_fraction", lambda value: None)
    try:
        return values.to_fraction(value, PLACE, "a light direction")
    except ProblemError as exc:
        return str(exc)
    finally:
        if monkeypatch is not None:
            monkeypatch.undo()


def test_the_shortcut_reads_as_the_general_path(monkeypatch):
    for value in EDGES + seeded_numbers(23, 400):
        fast, general = read(value), read(value, monkeypatch)
        assert type(fast) is type(general), value
        assert fast == general, value
        if isinstance(fast, Fraction):
            assert (fast.numerator, fast.denominator) == (general.numerator, general.denominator)
            assert hash(fast) == hash(general)
            assert fast == Fraction(str(value))  # the text as written, read independently


def test_a_vector_reads_as_its_numbers_one_by_one(monkeypatch):
    """to_triple's shortcut for a list of three: the same vector, or the same refusal (which
    names the first number at fault, [0], [1] or [2])."""
    for value in EDGES + seeded_numbers(5, 200):
        for vector in ([value, 1, Decimal("0.5")], [Decimal("-0.25"), value, 0], [0, 0, value]):
            fast, general = read_both_ways(
                monkeypatch, values.to_vector, vector, PLACE, "light direction", nonzero=True)
            assert fast == general, vector


def test_a_colour_reads_as_the_general_path(monkeypatch):
    """to_color: a number for grey or three; a negative channel refused as before."""
    for value in EDGES + seeded_numbers(7, 100):
        for colour in (value, [value, Decimal("0.5"), 0], [Decimal("0.5"), 0, value]):
            fast, general = read_both_ways(
                monkeypatch, values.to_color, colour, PLACE, "a light intensity")
            assert fast == general, colour


def read_both_ways(monkeypatch, read, *args, **kwargs):
    """``read(*args, **kwargs)`` (its value, or its refusal's line) with the shortcut
    (values.plain_fraction) and without it."""
    def once():
        try:
            return read(*args, **kwargs)
        except ProblemError as exc:
            return str(exc)

    fast = once()
    monkeypatch.setattr(values, "plain_fraction", lambda value: None)
    general = once()
    monkeypatch.undo()
    return fast, general


def test_a_coprime_fraction_is_the_fraction_of_its_ratio():
    rng = random.Random(11)
    for _ in range(500):
        n, d = Decimal(rng.randint(-(10**12), 10**12)).scaleb(-rng.randint(0, 12)) \
            .as_integer_ratio()
        q = values.coprime_fraction(n, d)
        assert type(q) is Fraction
        assert q == Fraction(n, d) and hash(q) == hash(Fraction(n, d))
        assert (q.numerator, q.denominator) == (n, d)
        assert q + Fraction(1, 3) == Fraction(n, d) + Fraction(1, 3)
        assert str(q) == str(Fraction(n, d)) and repr(q) == repr(Fraction(n, d))
