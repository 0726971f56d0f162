"""The error of a shown decimal: its distance from the reference value, rounded up.

Every value an approximate precision shows (float64, float32, float16, mp:D) states the largest
distance of its shown decimals from a reference known right, rounded up to 2 significant
digits (docs/accuracy.md): :func:`shown_error`. The rule is :func:`resolved_error`, computed
well beyond the reference's digits (mpmath, or decimal for plain references); where the 2
digits are settled by the distance to 60 digits (:func:`settled_error`, as a rule) they are
taken from there, a fifth of the cost.
"""

from __future__ import annotations

from contextlib import nullcontext
from decimal import Context, Decimal
from fractions import Fraction
from functools import lru_cache

from phongcalc.model.arith.exact import certified

# The context :func:`settled_error` takes a distance to 60 digits in ...
WIDE = Context(prec=60, Emin=-(10**9), Emax=10**9)
LEAST = -(10**8)  # ... a distance above 10^LEAST, references of binary exponents within ±10⁸
subtract = WIDE.subtract  # (bound once: a third of the cost of WIDE.subtract at each call)
ZERO = Decimal(0)


def reference_mpf(ctx, x):
    """A reference value (mpmath, Decimal, Surd, sympy, Fraction or float) in context ``ctx``."""
    from decimal import Decimal

    if isinstance(x, Fraction | int):
        x = Fraction(x)
        return ctx.mpf(x.numerator) / x.denominator
    if isinstance(x, Decimal):
        return ctx.mpf(str(x))
    if isinstance(x, float) or hasattr(x, "_mpf_"):
        return ctx.mpf(x)
    if hasattr(x, "rounded"):  # a Surd: exact, rounded here to the context's precision
        q = x.rounded(ctx.prec + 10)
        return ctx.mpf(q.numerator) / q.denominator
    if getattr(x, "is_Rational", False):
        return ctx.mpf(int(x.p)) / int(x.q)
    return ctx.mpf(certified(x, ctx.dps).value)


def shown_mpf(ctx, text: str):
    """The number a shown decimal reads as: ``0.9271726499455306``, ``1e-08``, ``1 − 5e-17``."""
    parts = text.split(" ")
    if len(parts) == 3:
        k, sign, delta = parts
        return ctx.mpf(k) - ctx.mpf(delta) if sign == "−" else ctx.mpf(k) + ctx.mpf(delta)
    return ctx.mpf(text)


def round_up(ctx, x) -> float:
    """x rounded up to 2 significant digits, as a float: the error shown is never too small."""
    if x <= 0:
        return 0.0
    adjusted = getattr(x, "adjusted", None)  # a Decimal's ⌊log10⌋, exactly and at once
    e = (adjusted() if adjusted else int(ctx.floor(ctx.log10(x)))) - 1
    m = int(ctx.ceil(x / ctx.mpf(10) ** e))
    up = float(ctx.mpf(m) * ctx.mpf(10) ** e)
    return up if up > 0 else 5e-324  # below float64's range: its least value bounds it


class DecimalContext:
    """The few operations of an mpmath context that :func:`shown_error` and
    :func:`colour_warnings` use, in the standard library's decimal: the float64 point path's
    references are Decimals and fractions, and that path loads no mpmath (test_imports)."""

    def __init__(self, dps: int):
        import decimal

        self.decimal = decimal
        self.dps, self.prec = dps, 4 * dps  # prec: bits, as mpmath's (a Surd's rounding)
        self.context = decimal.Context(prec=dps, Emin=-(10**9), Emax=10**9)

    def mpf(self, x):
        return self.context.create_decimal(x)

    def log10(self, x):
        return x.log10(self.context)

    def floor(self, x):
        return x.to_integral_value(self.decimal.ROUND_FLOOR, self.context)

    def ceil(self, x):
        return x.to_integral_value(self.decimal.ROUND_CEILING, self.context)

    def nint(self, x):
        return x.to_integral_value(self.decimal.ROUND_HALF_EVEN, self.context)


def plain_reference(r) -> bool:
    """Whether decimal holds reference ``r`` as well as mpmath (no mpmath or sympy value)."""
    from decimal import Decimal

    return isinstance(r, Fraction | int | float | Decimal) or hasattr(r, "rounded")


def number_context(refs, dps: int):
    """(context, the decimal context to compute in or None): decimal where every reference is
    plain (:func:`plain_reference`), else mpmath, at ``dps`` digits."""
    if all(map(plain_reference, refs)):
        ctx = DecimalContext(dps)
        return ctx, ctx.context
    return mp_context(dps), None


@lru_cache(maxsize=64)
def mp_context(dps: int):
    """An mpmath context at ``dps`` digits, made once (making one costs 5 ms: a value's error
    each made its own, half of a float32 derivation's time); only read, never changed."""
    import mpmath

    ctx = mpmath.MPContext()
    ctx.dps = dps
    return ctx


def shown_error(texts: list[str], refs, ref_digits: int | None = None) -> float:
    """The largest distance of a shown decimal from its reference value, computed well beyond
    the precision shown, rounded up to 2 significant digits (docs/accuracy.md). A reference
    computed with ``ref_digits`` working digits counts as exact to 10^−(ref_digits − 10)
    relative: a distance within that is no error the reference can tell (0), and a distance is
    rounded up from the least it can be at that resolution (0.120000005 vs 0.12: 5e-09).

    Where the distance settles its 2 digits at 60 (:func:`settled_error`, as a rule), they are
    taken from there; elsewhere from :func:`resolved_error`, the rule itself at many digits.

    >>> shown_error(["0.120000005"], [Fraction(3, 25)]), shown_error(["0.8"], [Fraction(4, 5)])
    (5e-09, 0.0)
    """
    digits, dps = error_digits(ref_digits)
    refs = [zero_residue(t, r, digits) for t, r in zip(texts, refs, strict=True)]
    quick = settled_error(texts, refs, dps, digits)
    return resolved_error(texts, refs, dps, digits) if quick is None else quick


def zero_residue(text: str, r, digits: int):
    """The reference ``r`` of a shown 0, or 0 where ``r`` is a rounding residue of an exact 0
    at ``digits`` digits (below 10^(20 − digits), as the reference is settled:
    :mod:`phongcalc.model.reference`): a 0 shown for R̂·V̂ of orthogonal vectors is no error,
    though the reference kept 1e-66 of it.

    >>> zero_residue("0", Decimal("1e-66"), 65), zero_residue("0", Decimal("1e-40"), 65)
    (Decimal('0E-66'), Decimal('1E-40'))
    """
    if text not in ("0", "-0", "0.0", "-0.0"):
        return r
    try:
        small = bool(abs(r) * 10 ** max(0, digits - 20) < 1)
    except TypeError:  # a reference of no ordered kind (sympy's): as it is
        return r
    return r * 0 if small else r  # the reference's own kind of 0


def error_digits(ref_digits: int | None) -> tuple[int, int]:
    """(the reference's working digits, the digits :func:`resolved_error` computes with)."""
    digits = ref_digits or 30
    return digits, min(max(60, digits + 20), 3000)


def resolved_error(texts: list[str], refs, dps: int, digits: int) -> float:
    """:func:`shown_error` at ``dps`` digits: mpmath, or decimal for plain references."""
    from decimal import localcontext

    ctx, decimal_context = number_context(refs, dps)
    with localcontext(decimal_context) if decimal_context else nullcontext():
        relative = ctx.mpf(10) ** -max(0, digits - 10)
        worst = ctx.mpf(0)
        for text, r in zip(texts, refs, strict=True):
            v = reference_mpf(ctx, r)
            err = abs(v) * relative
            distance = abs(shown_mpf(ctx, text) - v)
            if distance > err:  # rounded up above the reference's resolution, not for it
                worst = max(worst, distance - err)
        return round_up(ctx, worst)


def settled_error(texts: list[str], refs, dps: int, digits: int) -> float | None:
    """:func:`shown_error` of plain decimals (no ``k − δ``) against Decimal or mpmath
    references (every float derivation's), where its 2 digits are settled without
    :func:`resolved_error`'s many digits; None elsewhere.

    The distance d = |text − reference| is taken to 60 significant digits (a Decimal reference
    as it is, an mpmath one rounded to 60 digits on the way). Where d lies so far above what
    that and the reference's resolution (10^−places of the largest reference) can move, and its
    2-digit ceiling so far from a rounding edge (10⁻⁹ of the last digit), that
    :func:`resolved_error`'s distance (less that resolution, each step rounded to ``dps``
    digits) has the same ceiling, that ceiling is the answer: the same digits at a fifth of
    the cost. A reference 0 has no resolution (it is exact, whatever its exponent: 0E+65),
    and texts that are their Decimal references exactly are the rule's 0 (no distance);
    other d = 0 (an mpmath reference's 60 digits), d near the resolution and d near an edge
    are left to the rule.
    """
    places = digits - 10 if digits > 10 else 0
    if dps - places < 25:  # a rounding at dps digits could reach the resolution
        return None
    worst = ZERO
    top = None  # the exponent of the largest reference other than 0
    plain = True  # every reference a Decimal (as it is)
    settled = places  # the digits below the largest reference that the distance is right to
    if len(texts) != len(refs):  # (zip's strict=True costs a third of a scalar's time)
        raise ValueError(f"{len(texts)} texts for {len(refs)} references")
    try:  # a text or a reference past decimal's exponents (an mp:30 underflow): the rule's
        for text, r in zip(texts, refs):  # noqa: B905 - the lengths compared above
            if type(r) is not Decimal:
                r = decimal_of_mpf(getattr(r, "_mpf_", None))
                if r is None:  # a Fraction, a float, a sympy value: the rule's
                    return None
                plain = False
                if settled > 55:
                    settled = 55
            d = subtract(Decimal(text), r).copy_abs()  # k − δ: no Decimal (the rule's)
            if not d.is_finite():
                return None
            if d > worst:
                worst = d
            if r:
                a = r.adjusted()
                if top is None or a > top:
                    top = a
        if not worst:  # each text its Decimal reference exactly (compared, not subtracted)
            same = plain and all(map(Decimal.__eq__, map(Decimal, texts), refs))
            return 0.0 if same else None
    except ArithmeticError:
        return None
    e = worst.adjusted()
    if (top is not None and e < top + 20 - settled) or e < LEAST:  # what d is right to
        return None  # moves it by 10⁻¹⁹ of itself at most here (no subnormal d)
    e -= 1
    # d / 10^e in [10, 100), to 12 decimals (int() truncates): its ceiling, unless an edge
    # lies within 10⁻⁹ of it
    m, below = divmod(int(worst.scaleb(12 - e, WIDE)), 10**12)
    if not 10**3 < below < 10**12 - 10**3:
        return None
    return power_of_ten_times(m + 1, e)


def decimal_of_mpf(mpf_tuple) -> Decimal | None:
    """An mpmath value (its ``_mpf_``: sign, mantissa, exponent) as a Decimal to 60 digits;
    None for none, an infinity or a NaN."""
    if mpf_tuple is None:
        return None
    sign, man, exp, _ = mpf_tuple
    if (not man and exp) or not LEAST < exp < -LEAST:  # mpmath's infinities and NaN (no
        return None  # mantissa, a special exponent); a value past 2^±(10⁸): the rule's
    man = int(man)
    return WIDE.multiply(Decimal(-man if sign else man), power_of_two(exp))


@lru_cache(maxsize=4096)
def power_of_two(exp: int) -> Decimal:
    """2^exp to 60 significant digits."""
    return WIDE.power(2, exp)


@lru_cache(maxsize=4096)
def power_of_ten_times(m: int, e: int) -> float:
    """m·10^e as the nearest float64 (an error rounded up to 2 digits, m of them)."""
    up = float(Decimal(m).scaleb(e, WIDE))
    return up if up > 0 else 5e-324  # below float64's range: its least value bounds it
