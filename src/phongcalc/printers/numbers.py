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

# The digit work under these formats (re-exported: callers ask numbers.py for every number).
from phongcalc.printers.digits import (  # noqa: F401
    certified_text,
    decimal_digits,
    float64_of,
    float64_root,
    narrow_nstr,
    plain_decimal,
    root_approx,
    shortest_digits,
    surd_certified_text,
    terminating,
)

DIGITS = 4  # significant digits of a decimal beside an exact form, or in place of a long one
EXACT_TEXT_LIMIT = 60  # longer exact forms are shown as decimals in text (JSON keeps them)
EXACT_WRITTEN_DIGITS = 4000  # ... unless an integer of it is wider: JSON counts its digits
MP_SHOWN_DIGITS = 20  # an mp:D value is shown to at most this many significant digits
ROOT_DIGITS = 40  # a length's radicand is shown exactly, √1.000000000000000001, up to this


def exact_text(expr) -> str:
    """sympy's str with √ and ·: ``3*sqrt(2)/10 + 31/50`` → ``3√2/10 + 31/50``."""
    s = str(expr)
    s = re.sub(r"sqrt\((\d+)\)", r"√\1", s)
    s = re.sub(r"\bpi\b", "π", re.sub(r"(\d)\*√", r"\1√", s))
    return s.replace("**", "^").replace("*", "·")


def float_text(x, dtype) -> str:
    """The shortest decimal that reads back as the same ``dtype`` value."""
    import numpy as np

    x = dtype.type(x)
    if x == 0:
        return "0"
    layout = (np.format_float_positional if 1e-4 <= abs(float(x)) < 1e6
              else np.format_float_scientific)
    return layout(x, unique=True, trim="-")


NSTR_NUMBER = re.compile(r"(\d+\.\d+)(?:e([+-]?\d+))?")


def tidy(text: str) -> str:
    """mpmath's ``nstr`` style as phongcalc prints decimals: ``1.0`` → ``1``, ``1.0e-8`` →
    ``1e-08``, ``1 − 5.0e-17`` → ``1 − 5e-17`` (the digits themselves unchanged).

    >>> tidy("1.0"), tidy("-0.0"), tidy("1.0e-8"), tidy("1 − 5.0e-17"), tidy("1.25e+21")
    ('1', '-0', '1e-08', '1 − 5e-17', '1.25e+21')
    """

    def one(m):
        mantissa = m.group(1).rstrip("0").rstrip(".")
        if m.group(2) is None:
            return mantissa
        e = int(m.group(2))
        return f"{mantissa}e{'-' if e < 0 else '+'}{abs(e):02d}"

    return NSTR_NUMBER.sub(one, text)


NEAR_INTEGER, SCIENTIFIC = re.compile(r"(-?\d+) ([−+]) (\S+)"), re.compile(r"(-?[\d.]+)e([+-]?\d+)")


def latex_number(text: str) -> str:
    """``1.5e-12`` → ``1.5 \\times 10^{-12}``, ``1 − 5e-17`` → ``1 - 5 \\times 10^{-17}``
    (ASCII minus: pdflatex has no U+2212 in math); other numbers unchanged."""
    if "e" not in text and " " not in text:  # neither form: most values, at once
        return text
    m = NEAR_INTEGER.fullmatch(text)
    if m:  # k − δ, a value within rounding of an integer
        sign = "-" if m.group(2) == "−" else "+"
        return f"{m.group(1)} {sign} {latex_number(m.group(3))}"
    m = SCIENTIFIC.fullmatch(text)
    if m:
        return rf"{m.group(1)} \times 10^{{{int(m.group(2))}}}"
    return text


def fraction_text(q: Fraction, digits: int = 17) -> str:
    """A given number as a decimal: exact when it has at most ``digits`` (≤ 391) significant
    digits and lies in [1e-6, 1e21); else a float64 value's shortest decimal, or 6 digits.

    >>> fraction_text(Fraction(3, 5)), fraction_text(Fraction(-10)), fraction_text(Fraction(1, 3))
    ('0.6', '-10', '0.333333')
    """
    return fraction_shown(q, digits)[0]


def fraction_shown(q: Fraction, digits: int = 17) -> tuple[str, bool]:
    """(:func:`fraction_text`, whether that is q itself: :func:`shows_exactly`, at 17 digits),
    the decimal made once for both (a given number's text and its ≈)."""
    n, d = q.numerator, q.denominator
    if d == 1 and abs(n) < 10**21:
        return str(n), True
    plain = plain_decimal(n, d) if d != 1 else None  # a terminating decimal, written whole
    if plain is not None and plain[1] <= digits:
        return plain[0], True
    x = float64_of(n, d)  # a float64 value: its shortest decimal that reads back as it
    text = repr(x).removesuffix(".0") if x is not None else decimal_of_fraction(q, 6)
    return text, d == 1 and Fraction(Decimal(text)) == q  # a large integer: 10^5000 + 7 is not


def shows_exactly(q: Fraction) -> bool:
    """Whether :func:`fraction_text` shows q itself, not a rounded decimal of it.

    >>> shows_exactly(Fraction(3, 5)), shows_exactly(Fraction(1, 3)), shows_exactly(Fraction(0.1))
    (True, False, False)
    """
    return fraction_shown(q)[1]


def exact_decimal(q: Fraction, digits: int) -> str | None:
    """q's whole decimal when it terminates within ``digits`` (≤ 391) significant digits and
    lies in [1e-6, 1e21) (:func:`plain_decimal`), else None.

    >>> exact_decimal(Fraction(10**18 + 1, 10**18), 40), exact_decimal(Fraction(1, 3), 40)
    ('1.000000000000000001', None)
    """
    plain = plain_decimal(q.numerator, q.denominator)
    return plain[0] if plain is not None and plain[1] <= digits else None


def root_text(q: Fraction) -> tuple[str, str] | None:
    """√q as text and LaTeX: simplified when q is a perfect square, else √ of q's decimal where
    that shows q exactly (:func:`fraction_shown`); None elsewhere."""
    num, den = q.numerator, q.denominator
    r, s = isqrt(num), isqrt(den)
    if r * r == num and s * s == den:
        t = fraction_text(Fraction(r, s))
        return t, t
    t, exactly = fraction_shown(q)
    return (f"√{t}", rf"\sqrt{{{t}}}") if exactly else None


def root_decimal(q: Fraction) -> float | None:
    """√q as the nearest float64 (None beyond float64's range), without overflow on the way:
    its 40-digit decimal's, where :func:`float64_root` is not certain of it at once."""
    x = float64_root(q.numerator, q.denominator)
    if x is not None:
        return x
    with localcontext() as ctx:
        ctx.prec = 40
        x = float((Decimal(q.numerator) / Decimal(q.denominator)).sqrt())
    return x if math.isfinite(x) else None


def given_float(q: Fraction) -> float | None:
    """A given number as the nearest float64, or None beyond float64's range."""
    try:  # (a Fraction's float is its integers' quotient: at once, not through numbers.Rational)
        return q.numerator / q.denominator if type(q) is Fraction else float(q)
    except OverflowError:
        return None


def short(x: float, digits: int = DIGITS) -> str:
    """x to ``digits`` significant digits (``0`` for zero): the decimal beside an exact form."""
    return f"{x:.{digits}g}" if x != 0 else "0"


def general(x: float) -> str:
    """A float as ``%g`` shows it (six significant digits): an expected answer, a cutoff."""
    return f"{x:g}"


# The brackets of a vector and a colour: (text, LaTeX) each.
BRACKETS = {"vector": (("⟨", "⟩"), (r"\langle ", r" \rangle")),
            "colour": (("[", "]"), (r"\left[ ", r" \right]"))}


def join(parts: list[str], kind: str, latex: bool = False) -> str:
    """Components as a scalar, a vector ⟨…⟩ or a colour […]."""
    if kind == "scalar":
        return parts[0]
    left, right = BRACKETS["vector" if kind == "vector" else "colour"][latex]
    return left + ", ".join(parts) + right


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


# The decimal beside an exact form, decided on the exact value ---------------------------------
def significant_ints(n: int, d: int, digits: int = DIGITS) -> tuple[int, int]:
    """(m, e): |n/d| (n ≠ 0 < d, not reduced) to ``digits`` significant digits, ties to even,
    is m·10^(e − digits), 10^(e−1) ≤ |n/d| < 10^e, in integers (no Fraction is made)."""
    n = abs(n)
    e = decimal_digits(n) - decimal_digits(d)  # 10^(e−1) < |n/d| < 10^(e+1)
    e += n >= d * 10**e if e >= 0 else n * 10**-e >= d
    k = digits - e
    m, rest = divmod(n * 10**k, d) if k >= 0 else divmod(n, d := d * 10**-k)
    m += 2 * rest > d or 2 * rest == d and m & 1
    return (m // 10, e + 1) if m == 10**digits else (m, e)  # 9.9996 → 10.00: 1.000·10^1


def round_significant(q: Fraction, digits: int = DIGITS) -> Fraction:
    """q rounded to ``digits`` significant digits, exactly (ties to even): 2/3 → 6667/10000."""
    if not q:
        return Fraction(0)
    m, e = significant_ints(q.numerator, q.denominator, digits)
    r = Fraction(m, 10 ** (digits - e)) if e <= digits else Fraction(m * 10 ** (e - digits))
    return r if q > 0 else -r


def significant_text(q: Fraction, digits: int = DIGITS) -> str:
    """q rounded to ``digits`` significant digits (ties to even), any magnitude, printed as
    :func:`short` prints a float: the exact value rounded once, never a float's or Decimal's."""
    return ints_text(q.numerator, q.denominator, digits)


decimal_of_fraction = significant_text  # (fraction_text's name for it)


def ints_text(n: int, d: int, digits: int = DIGITS) -> str:
    """:func:`significant_text` of n/d (d > 0, not reduced)."""
    if not n:
        return "0"
    m, e = significant_ints(n, d, digits)
    if -290 < e < 290:  # 10^-290 ≤ |r| ≤ 10^289: float(r), m / 10^k, within 1e-300..1e300
        x = m / 10 ** (digits - e) if e <= digits else float(m * 10 ** (e - digits))
        return short(x if n > 0 else -x, digits)  # ``digits`` digits read back as themselves
    text = str(m)  # ``digits`` digits: m·10^(e − digits) is text[0].text[1:]·10^(e − 1)
    mantissa = text[0] + ("." + text[1:]).rstrip("0").rstrip(".")
    return f"{'-' if n < 0 else ''}{mantissa}e{e - 1:+03d}"


BESIDE_MAX_BITS = 1536  # the precision beside_exact goes up to (96 → 384 → 1536 bits)


@lru_cache(maxsize=4096)  # the givens of a class's variants are a few pleasant numbers
def beside_rational(q: Fraction, digits: int) -> tuple[str, str, bool]:
    text = significant_text(q, digits)  # and whether it is q itself
    return text, latex_number(text), round_significant(q, digits) == q


def beside_exact(rational: Fraction | None, approx, digits: int = DIGITS) -> tuple[str, str, bool]:
    """The decimal shown beside one exact value, right in every digit: (text, LaTeX, equal).

    ``rational`` is the value when it is rational (then the decimal is compared with it
    exactly), else None and ``approx(bits)`` gives (v, err): a Fraction within err of the
    value, err shrinking as bits grow. ``equal`` is True only when the decimal is the value.
    A value within float64 rounding of an integer k that is not k is shown ``k − δ``, so a
    cosine of 1 − 5·10⁻¹⁷ does not read as 1. In integers: v ± err = (a·f ± c)/(b·f).

    >>> beside_exact(Fraction(1, 2), None)
    ('0.5', '0.5', True)
    >>> beside_exact(None, lambda bits: (1 - Fraction(1, 2 * 10**16), Fraction(1, 2**bits)))[0]
    '1 − 5e-17'
    """
    if rational is not None:
        return beside_rational(rational, digits)
    bits = 96
    while True:
        v, err = approx(bits)
        a, b, c, f = v.numerator, v.denominator, err.numerator * v.denominator, err.denominator
        k, gap = divmod(a, b)  # k = round(v), ties to even; gap = (v − k)·b
        if 2 * gap > b or 2 * gap == b and k & 1:
            k, gap = k + 1, gap - b
        near = k != 0 and abs(gap) << 52 <= abs(k) * b  # float64 would read k: k ± δ shown
        x = abs(gap) * f if near else a * f  # |v − k| or v, times b·f
        if not near or x > c:
            lo = ints_text(x - c, b * f, digits)
            if lo == ints_text(x + c, b * f, digits):
                text = f"{k} {'−' if gap < 0 else '+'} {lo}" if near else lo
                return text, latex_number(text), False
        if bits >= BESIDE_MAX_BITS:  # a rounding edge (or k itself) beyond ~460 digits: the
            return (*beside_rational(v, digits)[:2], False)  # nearer reading, still marked ≈
        bits *= 4


def beside_join(parts: list[tuple[str, str, bool]], kind: str) -> tuple[str, str]:
    """``= 0.5`` or ``≈ 0.7071``, text and LaTeX, for the components of one value."""
    equal, latex = all(p[2] for p in parts), join([p[1] for p in parts], kind, latex=True)
    return ("= " if equal else "≈ ") + join([p[0] for p in parts], kind), (
        "= " if equal else r"\approx ") + latex


# Unbounded integers: no str(int) beyond Python's 4,300-digit limit -----------------------------
STR_SAFE_BITS = 13_000  # 2^13000 has 3,914 digits: str() of such an integer is allowed


def int_text(n: int) -> str:
    """All of n's digits, whatever its size (Decimal writes them; str() stops at 4,300).

    >>> len(int_text(10**5000)), int_text(-42)
    (5001, '-42')
    """
    if n.bit_length() <= STR_SAFE_BITS:
        return str(n)
    return format(Decimal(n), "f")


def ratio_text(q: Fraction) -> str:
    """A fraction as ``p/q`` (``str(Fraction)``), whatever the size of its terms."""
    n, d = q.numerator, q.denominator
    if n.bit_length() <= STR_SAFE_BITS and d.bit_length() <= STR_SAFE_BITS:  # int_text's str
        return f"{n}/{d}" if d != 1 else str(n)
    return int_text(n) if d == 1 else f"{int_text(n)}/{int_text(d)}"


# Errors and colours -------------------------------------------------------------------------
def eight_bit(x: float) -> int:
    """A channel as a display shows it: clamped to [0, 1], then the nearest of 0 … 255."""
    return round(255 * min(1.0, max(0.0, x)))


def swatch_rgb(xs) -> tuple[int, int, int]:
    """A colour's 8-bit channels (a Value's decimals, or floats)."""
    xs = xs.decimal if hasattr(xs, "decimal") else xs
    return tuple(eight_bit(x) for x in xs)


def hex_colour(rgb) -> str:
    """8-bit channels as a hex code without ``#``: ``ffff00``."""
    return "".join(hex_digits(c, 2) for c in rgb)


def hex_digits(n: int, width: int, upper: bool = False) -> str:
    """n in hexadecimal, zero-padded to ``width`` digits: a code point, a colour channel.

    >>> hex_digits(0x1b, 2), hex_digits(0x202e, 4), hex_digits(0xe9, 4, upper=True)
    ('1b', '202e', '00E9')
    """
    return f"{n:0{width}X}" if upper else f"{n:0{width}x}"


def step_number(number: int) -> str:
    """A step's number in the terminal, right-aligned in two columns: `` 1.`` … ``12.``."""
    return str(number).rjust(2) + "."


def padded(text: str, width: int) -> str:
    """Text left-aligned in a column of ``width`` characters (a label before its numbers)."""
    return f"{text:<{width}}"


def g4(x: float) -> str:
    """A float to four significant digits, as a key point, a pixel's dot product or a table
    cell shows it (``%.4g``: 0.7071, 1.153, -0.004587)."""
    return f"{x:.4g}"


def triple_text(c) -> str:
    """A triple as shown: given fractions exactly, computed floats to 4 digits."""
    if all(isinstance(x, Fraction) for x in c):
        return "[" + ", ".join(fraction_text(x) for x in c) + "]"
    return floats_text(c)


def triple_equals(c) -> str:
    """``= [0.12, 0.12, 0]``, or ``≈ [1.153, …]`` when the four digits round."""
    if all(isinstance(x, Fraction) for x in c):  # given fractions: exact unless cut short
        return ("= " if all(shows_exactly(x) for x in c) else "≈ ") + triple_text(c)
    return ("≈ " if rounds(c) else "= ") + triple_text(c)


def round_trip(x) -> str:
    """A float as its shortest decimal that reads back as it (``repr``): a CSV cell.

    >>> round_trip(0.1), round_trip(1e-20), round_trip(2)
    ('0.1', '1e-20', '2.0')
    """
    return repr(float(x))


def cell(x) -> str:
    """A CSV cell: a float's round trip, a missing value empty, anything else as text."""
    if x is None:
        return ""
    if isinstance(x, bool):
        return str(x)
    if isinstance(x, int):
        return int_text(x)
    if isinstance(x, float):
        return round_trip(x)
    return str(x)


def mp_text(ar, x, digits: int) -> str:
    """An mpmath value of arithmetic ``ar`` to ``digits`` digits, or to those its certificate
    vouches for.

    A certified reference (:func:`phongcalc.model.engine.reference_shading`) is right to a
    relative ``tol`` above ``floor`` and to ``tol·floor`` absolutely below it: there it shows
    only the digits that bound leaves right, and 0 when it is below the bound (an exact 0 the
    arithmetic reaches as a rounding residue)."""
    certificate = getattr(ar, "certificate", None)
    if certificate is not None:
        mp = ar.mp
        tol, floor = certificate
        bound = tol * floor
        if abs(x) <= bound:
            return "0"
        if abs(x) < floor:
            digits = min(digits, int(mp.floor(mp.log10(abs(x) / bound))))
            if digits < 1:
                return "0"
    if x and abs(ar.mp.mag(x)) > 3000:  # nstr of a wide mantissa this far from 1 writes a
        return tidy(narrow_nstr(ar.mp, x, digits))  # 10^|e|-digit integer: narrow it first
    return tidy(ar.mp.nstr(x, digits))


# float64 as numpy prints it (the float64 point in Python floats) ------------------------------
def float64_text(x: float) -> str:
    """The shortest decimal that reads back as x, laid out as numpy's ``format_float_*``
    with ``unique=True, trim="-"`` (positional from 1e-4 to 1e6, else scientific).

    >>> float64_text(0.7071067811865476), float64_text(1.0), float64_text(1.5e-07)
    ('0.7071067811865476', '1', '1.5e-07')
    """
    if -1e6 < x < 1e6 or 1e16 <= abs(x) < math.inf:  # where repr has that layout: positional
        if not x:  # from 1e-4, else scientific; an integer's .0 dropped, and 0's sign
            return "0"
        text = repr(float(x))
        return text[:-2] if text[-2:] == ".0" else text
    if not math.isfinite(x):  # (no layout of digits: "nan", "inf", "-inf" as repr has them)
        return repr(float(x))
    sign = "-" if x < 0 else ""
    digits, exponent = shortest_digits(abs(x))  # x = 0.d1d2… × 10^exponent
    e = exponent - 1
    mantissa = digits[0] + ("." + digits[1:] if len(digits) > 1 else "")
    return f"{sign}{mantissa}e{'-' if e < 0 else '+'}{abs(e):02d}"


# Homework, comparisons, benchmarks and tables ---------------------------------------------------
# The numbers of a check, a class report, a question sheet and its key, a comparison of
# conventions and a bench run. Each says which record shows it; none is used for a derivation.
def significant(x, digits: int = 6) -> str:
    """x to ``digits`` significant digits as Python's ``g`` writes it (``-0`` kept): a student's
    own vector in a diagnosis, a shininess in a convention's name.

    >>> significant(0.70710678, 4), significant(200.0), significant(-0.0)
    ('0.7071', '200', '-0')
    """
    return format(x, f".{digits}g")


def numbers_text(xs, digits: int = DIGITS) -> str:
    """One value (a scalar, or a colour's channels) to ``digits`` significant digits, zero as
    ``0`` and none as ``—``: the right value column of a class report.

    >>> numbers_text([1.0443, 1.0443, 0.0]), numbers_text([0.70710678]), numbers_text(None)
    ('[1.044, 1.044, 0]', '0.7071', '—')
    """
    if xs is None:
        return "—"
    inner = ", ".join(format(x, f".{digits}g") if x else "0" for x in xs)
    return inner if len(xs) == 1 else f"[{inner}]"


def vector_numbers_text(xs, digits: int = DIGITS) -> str:
    """:func:`numbers_text` of a vector, in ⟨…⟩."""
    text = numbers_text(xs, digits)
    return f"⟨{text[1:-1]}⟩" if len(xs) > 1 else text


def places_text(x, places: int) -> str:
    """x to ``places`` decimals without trailing zeros: an answer key's number (``1.0443``)."""
    return f"{float(x):.{places}f}".rstrip("0").rstrip(".")


def half_up_text(x, places: int) -> str:
    """x to ``places`` decimals, half up, as a student writes it: 1.0443 → ``1.04``, -0.0001 →
    ``0``.

    >>> half_up_text(1.0443, 2), half_up_text(-0.0001, 2), half_up_text(0.125, 2)
    ('1.04', '0', '0.13')
    """
    from decimal import ROUND_HALF_UP

    q = Decimal(repr(float(x))).quantize(Decimal(1).scaleb(-places), rounding=ROUND_HALF_UP)
    return format(q.normalize(), "f") if q != 0 else "0"


def terminating_text(q: Fraction) -> str:
    """A Fraction with a finite decimal expansion as written on a sheet: 0.6, 50, -2."""
    if q.denominator == 1:
        return int_text(q.numerator)
    return format((Decimal(q.numerator) / Decimal(q.denominator)).normalize(), "f")


def numbered(k: int) -> str:
    """A variant's number in its name: ``01``, ``12``."""
    return f"{k:02d}"


def table_decimal(x: float) -> str:
    """A channel in the comparison table: 4 decimals in a field of 6 (``1.0443``), or 3 digits
    and an exponent beyond 10⁶ (``1.000e+308``: the table stays narrow)."""
    return f"{x:6.4f}" if abs(x) < 1e6 else f"{x:.3e}"


def pixel_text(x: int) -> str:
    """An 8-bit value in a field of three: ``255``, `` 96``."""
    return f"{x:3d}"


def seconds_text(s: float | None) -> str:
    """A time to 3 significant digits in s, ms, µs or ns; ``—`` for none.

    >>> seconds_text(0.00187), seconds_text(2.5), seconds_text(None)
    ('1.87 ms', '2.5 s', '—')
    """
    if s is None:
        return "—"
    for unit, f in (("s", 1), ("ms", 1e-3), ("µs", 1e-6)):
        if s >= f:
            return f"{s / f:.3g} {unit}"
    return f"{s / 1e-9:.3g} ns"


def error_cell(e: float | None) -> str:
    """An error in two digits and an exponent (``2.7e-16``); ``0`` and ``—`` as themselves."""
    return "—" if e is None else "0" if e == 0 else f"{e:.1e}"


def fixed(x: float, places: int) -> str:
    """x to ``places`` decimals: a throughput in Mpx/s (1), a count of cores, a load (2)."""
    return f"{x:.{places}f}"


def colour_digits_text(c, digits: int = 9) -> str:
    """A colour to ``digits`` significant digits: ``[1.04426407, 1.04426407, 0]``, or ``—``."""
    return "—" if c is None else "[" + ", ".join(format(x, f".{digits}g") for x in c) + "]"


def written_text(value, places: int) -> str:
    """A step's value as a student writes it at ``places`` decimals (half up): one number, or
    ``r g b`` / ``x y z``.

    >>> written_text((1.0443, 1.0443, 0.0), 2), written_text(0.70710678, 6)
    ('1.04 1.04 0', '0.707107')
    """
    if isinstance(value, tuple | list):
        return " ".join(half_up_text(x, places) for x in value)
    return half_up_text(value, places)


def json_rounded(x: float, places: int) -> float:
    """A measured value for JSON, rounded to ``places`` decimals (a throughput of 12.34 Mpx/s).

    >>> json_rounded(12.3456, 2)
    12.35
    """
    return round(x, places)


def count_text(n: int) -> str:
    """A count with thousands separated: ``4,194,304`` pixels, bytes, triangles."""
    return f"{n:,}"


def exponent_text(e: int) -> str:
    """A decimal exponent with its sign: ``+400``, ``-12``."""
    return f"{e:+d}"


def axis_text(level: float) -> str:
    """A level on the terminal chart's axis, two decimals in five columns: `` 0.25``."""
    return f"{level:5.2f}"


def svg_length(x: float) -> str:
    """A length in an SVG attribute, to four decimals, shortest form: ``12.5``."""
    return format(round(x, 4), "g")


def places_decimal(x: float, places: int) -> Decimal:
    """x to ``places`` decimals as a normalised Decimal (an answer key's 1.044, 0.5, 0)."""
    return Decimal(f"{float(x):.{places}f}").normalize() + 0
