"""mpmath at a fixed number of significant digits (``mp:DIGITS``): the engine's reference.

Scalars only (vectors and colours are 3-tuples: :class:`~phongcalc.model.arith.base.TupleArith`);
mpmath is imported when a backend is made.
"""

from __future__ import annotations

from fractions import Fraction

from phongcalc.model.arith.base import RATIONAL_COSINES, TupleArith


class MpArith(TupleArith):
    """mpmath at a fixed number of significant digits: scalars only."""

    exact = False

    def __init__(self, digits: int = 50):
        import mpmath

        self.mp = mpmath.MPContext()
        self.mp.dps = digits
        self.name = f"mp:{digits}"
        self.digits = digits

    def scalar(self, q: Fraction, what: str = "a value"):
        return self.mp.mpf(q.numerator) / q.denominator

    @staticmethod
    def float_of(c) -> float:
        """One value's nearest float64 (to_float and floats both go through here)."""
        return float(c)

    def dot_raw(self, u, v):
        return self.mp.fsum(a * b for a, b in zip(u, v, strict=True))

    def norm(self, v):
        return self.mp.sqrt(self.dot_raw(v, v))

    def normalize(self, v):
        length = self.norm(v)
        if length == 0:
            return tuple(self.mp.mpf(0) for _ in v)
        return tuple(x / length for x in v)

    def dot(self, u, v):
        return max(self.mp.mpf(-1), min(self.mp.mpf(1), self.dot_raw(u, v)))

    def cosine(self, u, v):
        c = self.dot_raw(u, v) / (self.norm(u) * self.norm(v))
        return max(self.mp.mpf(-1), min(self.mp.mpf(1), c))

    def power_one_minus(self, d, n):
        if n == 0 or d == 0:
            return self.mp.mpf(1)
        if d >= 1:
            return self.mp.mpf(0)
        return self.mp.exp(self.scalar(Fraction(n)) * self.mp.log1p(-d))

    def power(self, x, n):
        if n == 0:
            return self.mp.mpf(1)
        return self.mp.mpf(0) if x <= 0 else self.mp.power(x, self.scalar(Fraction(n)))

    def sqrt(self, x):
        return self.mp.sqrt(x)

    def zero(self, like=None):
        return self.mp.mpf(0)

    def one(self):
        return self.mp.mpf(1)

    def cos_degrees(self, degrees: Fraction):
        exact = RATIONAL_COSINES.get(degrees)
        if exact is not None:
            return self.scalar(exact)
        return self.mp.cos(self.mp.radians(self.scalar(degrees)))

