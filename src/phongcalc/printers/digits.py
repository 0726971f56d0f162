"""The digits of a number, computed exactly: the work under :mod:`phongcalc.printers.numbers`.

:mod:`~phongcalc.printers.numbers` decides how every number is shown; this module only
computes digit strings, in integers where another library's printer is imitated, so that two
paths print the same characters: Python's shortest round-trip digits of a float64 (as numpy
lays them out), mpmath's ``nstr`` of a rational (the sympy-free exact point prints what
sympy's path prints), and decimals certified right in every shown digit. It holds no format
specification (``tests/test_number_formats.py`` scans it as every module but numbers.py).
"""

from __future__ import annotations

import math
from decimal import Decimal, localcontext
from fractions import Fraction

LOG10_2 = math.log10(2)


def terminating(q: Fraction) -> bool:
    """Whether q has a finite decimal expansion (its denominator is 2^a·5^b)."""
    d = q.denominator
    for p in (2, 5):
        while d % p == 0:
            d //= p
    return d == 1


# The floats 1e-6 (the least plain_decimal writes), 1e-300 and 1e300, as integer ratios
MICRO, TINY, VAST = (x.as_integer_ratio() for x in (1e-6, 1e-300, 1e300))


def float64_of(n: int, d: int) -> float | None:
    """The float64 that is n/d (d > 0, in lowest terms) exactly, where |n/d| lies in
    (1e-300, 1e300); None elsewhere.

    >>> float64_of(3, 4), float64_of(1, 10), float64_of(1, 2**1070)
    (0.75, None, None)
    """
    m = abs(n)
    if m * TINY[1] <= TINY[0] * d or m * VAST[1] >= VAST[0] * d:
        return None
    x = n / d  # int / int: correctly rounded
    return x if x.as_integer_ratio() == (n, d) else None


# 5^k → k, for the k a terminating decimal plain_decimal writes can have (k ≤ 397: a decimal
# of n/d ≥ 10⁻⁶ with s > 397 places has over 391 digits)
FIVES = {5**k: k for k in range(1, 398)}


def plain_decimal(n: int, d: int) -> tuple[str, int] | None:
    """(n/d's whole decimal, as ``format(Decimal, "f")`` writes it, its significant digits)
    where n/d ≠ 0 terminates within 391 digits and lies in [1e-6, 1e21); None elsewhere. Made
    in integers: n/d = N/10^s, s the least that holds (N ends in no 0 but for an integer).

    >>> plain_decimal(-3, 8), plain_decimal(123, 10**6), plain_decimal(1, 3), plain_decimal(40, 1)
    (('-0.375', 3), ('0.000123', 3), None, ('40', 2))
    """
    m = -n if n < 0 else n
    if not n or m * MICRO[1] < MICRO[0] * d or m >= 10**21 * d:
        return None
    twos = (d & -d).bit_length() - 1  # d = 2^twos · 5^fives, or no terminating decimal
    rest = d >> twos
    fives = FIVES.get(rest, 0) if rest != 1 else 0
    if rest != 1 and not fives or twos > 397:  # (over 391 digits: shown rounded, as any long
        return None  # decimal)
    if twos >= fives:  # big = |n/d|·10^s
        s, big = twos, m * 5 ** (twos - fives)
    else:
        s, big = fives, m << (fives - twos)
    if big.bit_length() > 1300:
        return None
    ds = str(big)
    k = len(ds)
    point = k - s  # the digits before the decimal point (none: 0.000ds)
    text = (ds[:point] + "." + ds[point:] if s else ds) if point > 0 else "0." + "0" * -point + ds
    return ("-" + text if n < 0 else text), k


def float64_root(n: int, d: int) -> float | None:
    """√(n/d) (n ≥ 0 < d) as the nearest float64 where that is certain from far: math.sqrt of
    n/d (or its neighbour: n/d was rounded first), kept where √(n/d) lies inside the midpoints
    to its neighbours by over 2⁻¹⁰¹ of itself, so that any number within 10⁻³⁰ of √(n/d) (a
    40-digit decimal root) rounds to it too; None elsewhere (near a midpoint, a power of two,
    beyond 10^±300).

    >>> float64_root(2, 1), float64_root(9, 4), float64_root(1, 4)
    (1.4142135623730951, 1.5, None)
    """
    try:
        x = math.sqrt(n / d)
    except (OverflowError, ValueError):
        return None
    if not 1e-300 < x < 1e300:
        return None
    m, e = math.frexp(x)  # x = M·2^(e − 53), M = m·2^53 of 53 bits
    big = int(m * 2**53)
    k = 108 - 2 * e  # the midpoints (2M ± 1)·2^(e − 54), squared, against n/d: ·d·2^k
    top, bottom = (n << k, d) if k >= 0 else (n, d << -k)
    for _ in range(2):
        if not 2**52 < big < 2**53:  # (a power of two: the neighbour below is nearer)
            return None
        lo, hi = (2 * big - 1) ** 2 * bottom, (2 * big + 1) ** 2 * bottom
        if top <= lo or top >= hi:  # √(n/d) is nearer a neighbour: that one, checked
            big += 1 if top >= hi else -1
        elif (top - lo) << 101 > lo and (hi - top) << 101 > hi:
            return math.ldexp(big, e - 53)
        else:
            return None
    return None


def decimal_digits(n: int) -> int:
    """How many decimal digits |n| has (1 for 0), without converting it to a string.

    >>> decimal_digits(0), decimal_digits(999), decimal_digits(-1000), decimal_digits(10**5000)
    (1, 3, 4, 5001)
    """
    n = abs(n)
    if n < 10**15:
        return len(str(n))
    d = int(n.bit_length() * LOG10_2)  # within one of the count
    return d + 1 if n >= 10**d else d


def root_approx(q: Fraction):
    """approx(bits) of √q for :func:`beside_exact`: a Decimal square root at enough digits."""

    def approx(bits: int):
        prec = bits * 3 // 10 + 10
        with localcontext() as ctx:
            ctx.prec = prec
            r = (Decimal(q.numerator) / Decimal(q.denominator)).sqrt()
        v = Fraction(r)
        return v, abs(v) * Fraction(1, 10 ** (prec - 3)) + Fraction(1, 10 ** (prec * 4))

    return approx


def shortest_digits(x: float) -> tuple[str, int]:
    """(digits, exponent) of Python's shortest round-trip repr: x = 0.digits × 10^exponent."""
    text = repr(x)
    mantissa, _, exp = text.partition("e")
    exp10 = int(exp) if exp else 0
    whole, _, frac = mantissa.partition(".")
    if frac == "0":
        frac = ""
    digits = (whole + frac).lstrip("0")
    lead = len(whole) if whole != "0" else -(len(frac) - len(frac.lstrip("0")))
    digits = digits.rstrip("0") or "0"
    return digits, lead + exp10


class NotEmulatedError(ValueError):
    """The integer emulation of mpmath's text is not sure here (a rounding edge, a value
    within rounding of an integer): the caller asks mpmath itself."""


def certified_text(expr, significant: int = 6) -> str:
    """The decimal of a sympy number, right in each of its ``significant`` shown digits.

    A value within rounding of an integer k that is not k itself is shown as k − δ or k + δ,
    so that 1 − 10⁻²⁷ does not read as an exact 1.

    >>> import sympy
    >>> certified_text(sympy.sqrt(2)), certified_text(1 - sympy.sqrt(2) / 10**30)
    ('1.41421', '1 − 1.41421e-30')
    """
    import mpmath
    import sympy as sp

    from phongcalc.model.arith.exact import certified

    expr = sp.sympify(expr)
    guard = 12
    while True:
        c = certified(expr, significant + guard)
        x = c.value
        if x == 0:
            return "0" if c.ok else "≈ 0"
        # The shown rounding must not depend on the digits beyond those certified.
        tol = abs(x) * mpmath.mpf(10) ** -(significant + guard - 1)
        lo, hi = (mpmath.nstr(x - tol, significant), mpmath.nstr(x + tol, significant))
        if lo == hi or significant + guard > 200:
            break
        guard *= 2
    text = mpmath.nstr(x, significant)
    k = round(x)
    if k != 0 and abs(x - k) < abs(k) * mpmath.mpf(10) ** -significant and not expr.is_Rational:
        # Within rounding of an integer: show the distance to it, evaluated on its own.
        gap = certified(expr - k, 4)
        if gap.ok and gap.value != 0:
            sign = "−" if gap.value < 0 else "+"
            return f"{k} {sign} {mpmath.nstr(abs(gap.value), 6)}"
    return text


def mp_nstr(v: Fraction, n: int = 6) -> str:
    """mpmath's nstr(v, n) of a number v (to_str with to_digits_exp's truncations), exactly."""
    if v == 0:
        return "0.0"
    sign = "-" if v < 0 else ""
    a = abs(v)
    dps = n + 3
    bitprec = int(dps * math.log(10, 2)) + 10
    # exp + bc of the mpf: the position above its leading bit
    e = a.numerator.bit_length() - a.denominator.bit_length()
    if Fraction(2) ** e > a:
        e -= 1
    exp_bc = e + 1
    if abs(exp_bc) > 3500:
        raise NotEmulatedError("a decimal exponent beyond mpmath's simple path")
    fixprec = max(bitprec - exp_bc, 0)
    fixdps = int(fixprec / math.log(10, 2) + 0.5)
    sf = math.floor(a * (Fraction(2) ** fixprec))  # to_fixed truncates (a > 0)
    sd = (sf * 10**fixdps) >> fixprec
    digits = str(sd) if sd else "0"  # n + 3 digits or so: bounded
    exponent = len(digits) - fixdps - 1
    dps = n
    min_fixed, max_fixed = min(-(dps // 3), -5), dps
    if len(digits) > dps and digits[dps] in "56789":
        digits = digits[:dps]
        i = dps - 1
        while i >= 0 and digits[i] == "9":
            i -= 1
        if i >= 0:
            digits = digits[:i] + str(int(digits[i]) + 1) + "0" * (dps - i - 1)
        else:
            digits = "1" + "0" * (dps - 1)
            exponent += 1
    else:
        digits = digits[:dps]
    if min_fixed < exponent < max_fixed:
        if exponent < 0:
            digits = ("0" * int(-exponent)) + digits
            split = 1
        else:
            split = exponent + 1
            if split > dps:
                digits += "0" * (split - dps)
        exponent = 0
    else:
        split = 1
    digits = digits[:split] + "." + digits[split:]
    digits = digits.rstrip("0")
    if digits[-1] == ".":
        digits += "0"
    if exponent == 0:
        return sign + digits
    if exponent >= 0:
        return sign + digits + "e+" + str(exponent)
    return sign + digits + "e" + str(exponent)


def certified_text6(x, significant: int = 6) -> str:
    """:func:`certified_text` of a :class:`~phongcalc.model.surds.Surd` x, emulated in
    integers: the shown rounding must not depend on digits beyond those certified (else more
    guard digits), then mpmath's nstr."""
    if not x.terms:
        return "0"
    guard = 12
    while True:
        v = x.certified_value(significant + guard)
        tol = abs(v) * Fraction(1, 10 ** (significant + guard - 1))
        # mpmath compares nstr(v − tol) and nstr(v + tol) in rounded arithmetic: decide it
        # only where a little more or less tolerance would decide it the same way.
        verdicts = set()
        for scale in (Fraction(1, 2), Fraction(2)):
            t = tol * scale
            verdicts.add(mp_nstr(v - t, significant) == mp_nstr(v + t, significant))
        if len(verdicts) > 1:
            raise NotEmulatedError("a certified decimal on a rounding edge")
        if verdicts.pop() or significant + guard > 200:
            break
        guard *= 2
    text = mp_nstr(v, significant)
    k = round(v)
    if k != 0 and not x.is_rational:
        near = abs(k) * Fraction(1, 10**significant)
        if abs(v - k) < near * 2:  # within rounding of an integer: sympy shows k ± δ
            raise NotEmulatedError("a value within rounding of an integer")
    return text


def surd_certified_text(x, significant: int = 6) -> str:
    """:func:`certified_text` of a Surd: emulated in integers, or, on the rare rounding edge or
    near-integer value the emulation leaves alone, that function itself on the same number in
    sympy."""
    try:
        return certified_text6(x, significant)
    except ValueError:  # NotEmulatedError, or the Surd's own refusal (a rounding out of its reach)
        return certified_text(x._sympy_(), significant)


def narrow_nstr(mp, x, digits: int) -> str:
    """mpmath's ``nstr(x, digits)`` of an mpf x far from 1 (2^±3000 and beyond): nstr scales
    by a power of ten found from the mantissa's last bit, not its first, so a wide mantissa
    (mp:4400's 14,620 bits) makes it write an integer of thousands of digits, past Python's
    4,300-digit limit. x is rounded down and up to a narrow mantissa first: where both give
    the same digits, they are x's own (mpmath rounds the true digits); else a wider one."""
    from mpmath.libmp import mpf_pos, round_ceiling, round_floor

    prec = 4 * digits + 64
    while True:
        lo, hi = (mp.nstr(mp.make_mpf(mpf_pos(x._mpf_, prec, r)), digits)
                  for r in (round_floor, round_ceiling))
        if lo == hi or prec > 8000:  # (within 2^-8000 of a rounding edge: the lower reading)
            return lo
        prec *= 4
