"""The surd arithmetic as the engine's exact backend: sympy's exact point without sympy.

:class:`FastExactArith` is :class:`~phongcalc.model.arith.exact.ExactArith` method for method on
:class:`~phongcalc.model.surds.Surd` values (sums of rational multiples of square roots), whose
printed forms are sympy's (:mod:`phongcalc.printers.exact`). Whatever it is not sure to compute
or print identically raises :class:`~phongcalc.model.surds.OutsideError`, and
:func:`phongcalc.model.engine.shade` redoes the point with sympy. ``tests/test_surds.py`` holds
the two byte for byte equal.
"""

from __future__ import annotations

import math
from fractions import Fraction

from phongcalc.model.arith.base import TupleArith
from phongcalc.model.arith.exact import significant_digits
from phongcalc.model.surds import ONE, ZERO, OutsideError, Surd, root_of_rational

ENABLED = True  # the sympy-free exact path; False makes every exact point use sympy


class FastExactArith(TupleArith):
    """:class:`phongcalc.model.arith.ExactArith` without sympy, for values in Q(√r₁, √r₂, …)
    (vectors and colours as 3-tuples: :class:`~phongcalc.model.arith.TupleArith`'s own)."""

    exact = True
    fast = True
    name = "exact"

    def scalar(self, q: Fraction, what: str = "a value"):
        return Surd.rational(q)

    def float_of(self, c) -> float:
        return Surd.of(c).float_of()

    def check_finite(self, x, what: str):
        values = self.floats(x)
        if not all(map(math.isfinite, values if isinstance(values, tuple) else (values,))):
            raise OutsideError(f"{what} beyond float64")
        return x

    def simplify(self, x):
        return Surd.of(x)  # canonical already: radsimp(expand(·)) is how it prints

    def dot_raw(self, u, v):
        out = ZERO
        for a, b in zip(u, v, strict=True):
            out = out + a * b
        return out

    def sqrt(self, x):
        x = Surd.of(x)
        if not x.is_rational:
            raise OutsideError("a root of an irrational number")
        q = x.rational_value()
        if significant_digits(q) > 300:  # ExactArith refuses these: let it say so
            raise OutsideError("a root of a long number")
        return root_of_rational(q)

    def norm(self, v):
        return self.sqrt(self.dot_raw(v, v))

    def normalize(self, v):
        length = self.norm(v)
        if length == 0:
            return tuple(ZERO for _ in v)
        return tuple(Surd.of(x) / length for x in v)

    def dot(self, u, v):
        return self.dot_raw(u, v)

    def cosine(self, u, v):
        return self.dot_raw(u, v) / self.sqrt(self.dot_raw(u, u) * self.dot_raw(v, v))

    def one_minus_dot(self, u, v):
        return ONE - self.dot_raw(u, v)

    def reflect(self, L_hat, N_hat, N_dot_L):
        return self.reflect_raw(L_hat, N_hat, N_dot_L)

    def half_vector(self, L_hat, V_hat):
        raise OutsideError("a half vector (nested roots)")

    def power_one_minus(self, d, n):
        if n == 0:
            return ONE
        return self.power(ONE - d, n)

    def power(self, x, n):
        if n == 0:
            return ONE
        n = Fraction(n)
        if n.denominator != 1:
            raise OutsideError("a non-integer exponent")
        x = Surd.of(x)
        if x not in (ZERO, ONE) and n.numerator * len(str(x)) > 2000:
            raise OutsideError("a power ExactArith keeps unexpanded")
        return x ** n.numerator

    def sign(self, x) -> int:
        return Surd.of(x).sign()

    def max0(self, x):
        return x if self.sign(x) > 0 else ZERO

    def clamp_unit(self, x):
        if self.sign(x) < 0:
            return ZERO
        return ONE if self.sign(x - ONE) > 0 else x

    def zero(self, like=None):
        return ZERO

    def one(self):
        return ONE

    def cos_degrees(self, degrees: Fraction):
        raise OutsideError("a spotlight's cosine")

    def color_product(self, a, b, channels=(True, True, True)):
        return tuple(x * y if on else ZERO for x, y, on in zip(a, b, channels, strict=True))

    def color_scale(self, c, s, channels=(True, True, True)):
        return tuple(x * s if on else ZERO for x, on in zip(c, channels, strict=True))

    def color_add(self, a, b):
        return tuple(x + y for x, y in zip(a, b, strict=True))

    def color_total(self, colours, shape=()):
        """Σ colours, each channel's terms gathered in one pass (:meth:`Surd.total`): a running
        sum would copy the growing sum once a light, quadratic in the lights."""
        colours = list(colours)
        return tuple(Surd.total(c[i] for c in colours) for i in range(3))

    def color_zero(self, shape=()):
        return (ZERO, ZERO, ZERO)




def accepts(problem) -> bool:
    """Whether the fast backend may try this problem (the rest is decided as it computes)."""
    if not ENABLED or problem.model != "phong" or not problem.is_point:
        return False
    return all(light.spot_direction is None for light in problem.lights)


def prepare(values) -> None:
    """Compute the str, LaTeX and float64 of every value of a shading
    (:func:`phongcalc.model.engine.shading_values`) now, so that a value the fast backend
    cannot print as sympy does is found inside :func:`phongcalc.model.engine.shade` (and redone
    there). The certified 6-digit decimals (shown for long forms) are made when asked: they
    never refuse (:meth:`Surd.certified_text`)."""
    seen: dict = {}  # equal values (a colour's channels, zeros) are formatted once
    for x in values:
        x = Surd.of(x)
        key = frozenset(x.terms.items())
        forms = seen.get(key)
        if forms is None:
            seen[key] = (str(x), x.latex(), x.float_of())
        else:
            x._str, x._latex, x._float = forms
