"""Python's :mod:`decimal` at a fixed number of digits: the light reference.

The errors a float64 derivation shows are measured against a reference known right; this one
runs the mpmath reference's formulas (:mod:`phongcalc.model.arith.mp`) in Decimal, so a float64
point's derivation loads neither numpy nor mpmath (:func:`phongcalc.model.reference.derivation`).
Every operation runs in the backend's context (:meth:`DecimalArith.context`: the engine enters
it around the whole loop, so the loop's own ``+`` and ``×`` round to the same digits).
"""

from __future__ import annotations

from decimal import Context, Decimal, localcontext
from fractions import Fraction

from phongcalc.model.arith.base import RATIONAL_COSINES, TupleArith

WHOLE_POWER_MAX = 10**6  # integer exponents up to this are raised by squaring


def whole_exponent(n) -> int | None:
    """n as an int where it is a whole number in [1, WHOLE_POWER_MAX], else None."""
    n = Fraction(n)
    if n.denominator == 1 and 1 <= n.numerator <= WHOLE_POWER_MAX:
        return n.numerator
    return None


class DecimalArith(TupleArith):
    """Decimal at ``digits`` significant digits, exponents unbounded in practice."""

    exact = False

    def __init__(self, digits: int):
        self.name = f"decimal:{digits}"
        self.digits = digits
        self.ctx = Context(prec=digits, Emax=10**18 - 1, Emin=-(10**18) + 1)

    def context(self):
        return localcontext(self.ctx)

    @staticmethod
    def float_of(c) -> float:
        return float(c)

    def scalar(self, q, what: str = "a value") -> Decimal:
        q = Fraction(q)
        return self.ctx.divide(Decimal(q.numerator), Decimal(q.denominator))

    def dot_raw(self, u, v) -> Decimal:
        return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]

    def norm(self, v) -> Decimal:
        return self.dot_raw(v, v).sqrt(self.ctx)

    def normalize(self, v):
        n = self.norm(v)
        return tuple(Decimal(0) for _ in v) if n == 0 else tuple(x / n for x in v)

    def dot(self, u, v) -> Decimal:
        return self.dot_raw(u, v)

    def cosine(self, u, v) -> Decimal:
        c = self.dot_raw(u, v) / (self.norm(u) * self.norm(v))
        return max(Decimal(-1), min(Decimal(1), c))

    def log1p_neg(self, d: Decimal) -> Decimal:
        """log(1 − d), with the digits 1 − d would lose carried."""
        extra = max(0, -d.adjusted()) + 5 if d else 0
        with localcontext(self.ctx) as c:
            c.prec = self.digits + extra
            return (1 - d).ln()

    def power_one_minus(self, d: Decimal, n) -> Decimal:
        if n == 0 or d == 0:
            return Decimal(1)
        if d >= 1:
            return Decimal(0)
        k = whole_exponent(n)
        if k is not None:  # 1 − d held exactly, raised by squaring
            with localcontext(self.ctx) as c:
                c.prec = self.digits + max(0, -d.adjusted()) + 5
                base = 1 - d
            return self.whole_power(base, k)
        return (self.scalar(n) * self.log1p_neg(d)).exp(self.ctx)

    def power(self, x: Decimal, n) -> Decimal:
        if n == 0:
            return Decimal(1)
        if x <= 0:
            return Decimal(0)
        k = whole_exponent(n)
        if k is not None:
            return self.whole_power(x, k)
        return (self.scalar(n) * x.ln(self.ctx)).exp(self.ctx)

    def whole_power(self, x: Decimal, k: int) -> Decimal:
        """x^k by squaring, with guard digits for its log2(k) roundings, to the context's
        digits: a tenth of the time of exp(k·ln x) at a reference's 150 digits, the same value
        to far beyond the 25 digits a reference is settled to."""
        with localcontext(self.ctx) as c:
            c.prec = self.digits + len(str(k)) + 5
            y = x**k
        return self.ctx.plus(y)

    def sqrt(self, x):
        return x.sqrt(self.ctx)

    def zero(self, like=None) -> Decimal:
        return Decimal(0)

    def one(self) -> Decimal:
        return Decimal(1)

    def cos_degrees(self, degrees: Fraction) -> Decimal:
        """cos(degrees) where it is rational; others are mpmath's (the engine's reference)."""
        exact = RATIONAL_COSINES.get(degrees)
        if exact is None:
            raise ArithmeticError(f"decimal: cos({degrees}°) is not rational")
        return self.scalar(exact)
