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
        return (self.scalar(n) * self.log1p_neg(d)).exp(self.ctx)

    def power(self, x: Decimal, n) -> Decimal:
        if n == 0:
            return Decimal(1)
        return Decimal(0) if x <= 0 else (self.scalar(n) * x.ln(self.ctx)).exp(self.ctx)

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
