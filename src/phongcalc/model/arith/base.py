"""What the model may ask of a number system: the :class:`Arith` protocol, and what backends share.

:func:`phongcalc.model.engine.shade_vectors` is written once, over an ``Arith``; each backend
(:mod:`~phongcalc.model.arith.float`, :mod:`~phongcalc.model.arith.decimal`,
:mod:`~phongcalc.model.arith.mp`, :mod:`~phongcalc.model.arith.exact`,
:mod:`phongcalc.model.surds`, :mod:`~phongcalc.model.arith.numpy`) implements these operations
in its own numbers. A scalar backend decides ``choose`` and ``any`` with Python bools; the numpy
backend decides them per element of its arrays. Vectors and colours are 3-tuples in the scalar
backends (:class:`TupleArith`) and arrays whose last axis holds x, y, z (r, g, b) in numpy.
"""

from __future__ import annotations

import math
from contextlib import nullcontext
from decimal import ROUND_HALF_EVEN, Decimal, localcontext
from fractions import Fraction
from typing import Protocol

from phongcalc.errors import PrecisionError

# Cutoff angles whose cosine is rational (Niven's theorem: there are no others).
RATIONAL_COSINES = {
    Fraction(0): Fraction(1), Fraction(60): Fraction(1, 2), Fraction(90): Fraction(0),
    Fraction(180): Fraction(-1),
}


class Arith(Protocol):
    """The operations :func:`~phongcalc.model.engine.shade_vectors` uses, and nothing else.

    ``x``, ``d`` are scalars of the backend (or arrays of them), ``u``, ``v`` vectors, ``c``
    colours, ``q`` an exact :class:`~fractions.Fraction` from the problem.
    """

    name: str
    exact: bool  # values are exact: the plan's facts decide every sign, nothing is rounded

    # Numbers from the problem's exact values.
    def scalar(self, q: Fraction, what: str = "a value"): ...
    def vector(self, v, direction: bool = True): ...  # a direction may be rescaled first
    def color(self, c, what: str = "a colour"): ...
    def length(self, v, what: str = "a length"): ...  # ‖v‖ of an exact vector

    # Vectors.
    def normalize(self, v): ...  # v̂ = v/‖v‖, the zero vector stays zero
    def dot_raw(self, u, v): ...  # u·v, the accurate dot product of this arithmetic
    def cosine(self, u, v): ...  # u·v/(‖u‖‖v‖), clamped to [−1, 1]
    def one_minus_dot(self, u, v): ...  # 1 − û·v̂ = ‖û − v̂‖²/2
    def reflect(self, L_hat, N_hat, N_dot_L): ...  # R̂ = 2N̂(N̂·L̂) − L̂, renormalized
    def reflect_raw(self, L, N, N_dot_L): ...  # 2N(N·L) − L, not renormalized
    def half_vector(self, L_hat, V_hat): ...  # Ĥ = (L̂ + V̂)/‖L̂ + V̂‖, zero where L̂ = −V̂
    def negated(self, v): ...  # −v
    def nonzero(self, v): ...  # v ≠ 0 (a bool, or a mask)

    # Scalars.
    def zero(self, like=None): ...
    def one(self): ...
    def max0(self, x): ...  # max(0, x)
    def power(self, x, n: Fraction): ...  # x^n for x ≥ 0, with 0^0 = 1
    def power_one_minus(self, d, n: Fraction): ...  # (1 − d)^n for d in [0, 2]
    def int_power(self, x, k: int): ...  # x^k, k a whole number (a mistake's unguarded power)
    def reciprocal(self, x): ...  # 1/x (inf where x = 0 in floats: check_finite reports it)
    def simplify(self, x): ...  # the canonical form (sympy's radsimp(expand(·))), else x
    def cos_degrees(self, degrees: Fraction): ...
    def rounded(self, x, places: int): ...  # x rounded to decimal places (the lecture's 0.7)
    def check_finite(self, x, what: str): ...

    # Decisions: a Python choice for a point, per element for arrays.
    def choose(self, cond, a, b): ...  # a() where cond holds, else b()
    def any(self, cond) -> bool: ...
    def mask(self, x, cond): ...  # x where cond holds, else 0
    def max0_where(self, x, cond): ...  # max(0, x) where cond holds, else 0
    def both(self, a, b): ...  # a and b

    # Colours: channels the plan leaves out stay zero.
    def color_product(self, a, b, channels=(True, True, True)): ...
    def color_scale(self, c, s, channels=(True, True, True)): ...
    def color_scale_product(self, a, b, s, channels=(True, True, True)): ...  # s·(a ⊙ b)
    def color_add(self, a, b): ...
    def color_sum(self, a, b, c): ...  # (a + b) + c
    def color_total(self, colours, shape=()): ...  # Σ colours, first to last (0 if none)
    def color_zero(self, shape=()): ...
    def color_clamp(self, c): ...
    def color_of(self, parts): ...  # a colour from three scalars
    def shape_of(self, x) -> tuple: ...  # () for a point, the batch shape for arrays
    def context(self): ...  # a context manager the whole computation runs in

    # Floats for the output.
    def floats(self, x): ...  # a Python float, or a tuple of them


def power_of_two_below(q: Fraction) -> int:
    """k with 2^k ≤ |q| < 2^(k+1), for q ≠ 0, exactly.

    >>> power_of_two_below(Fraction(3, 4)), power_of_two_below(Fraction(10))
    (-1, 3)
    """
    q = abs(q)
    k = q.numerator.bit_length() - q.denominator.bit_length()
    if Fraction(2) ** k > q:
        k -= 1
    return k


def scaled_direction(v) -> tuple[Fraction, Fraction, Fraction]:
    """v times the exact power of two that brings its largest component into [1, 2)."""
    k = power_of_two_below(max(abs(Fraction(x)) for x in v))
    scale = Fraction(2) ** -k
    return tuple(Fraction(x) * scale for x in v)


NO_CONTEXT = nullcontext()  # reusable: it holds no state


class TupleArith:
    """What the scalar backends share: vectors and colours are 3-tuples of their numbers, and
    a decision is a Python bool."""

    exact = False

    def one_minus_dot(self, u, v):
        """1 − û·v̂ as ‖û − v̂‖²/2, accurate near the mirror direction."""
        w = tuple(a - b for a, b in zip(u, v, strict=True))
        return self.dot_raw(w, w) / 2

    def reflect(self, L_hat, N_hat, N_dot_L):
        """R̂ = 2N̂(N̂·L̂) − L̂, renormalized."""
        return self.normalize(self.reflect_raw(L_hat, N_hat, N_dot_L))

    def reflect_raw(self, L, N, N_dot_L):
        """2N(N·L) − L, as given."""
        return tuple(2 * n * N_dot_L - l for n, l in zip(N, L, strict=True))

    def half_vector(self, L_hat, V_hat):
        """Ĥ = (L̂ + V̂)/‖L̂ + V̂‖ (the zero vector where L̂ = −V̂)."""
        return self.normalize(tuple(a + b for a, b in zip(L_hat, V_hat, strict=True)))

    def max0(self, x):
        return x if x > 0 else self.zero()

    def clamp_unit(self, x):
        """min(1, max(0, x)), decided on the value itself (exact comparisons for sympy)."""
        return self.zero() if x < 0 else self.one() if x > 1 else x

    def vector(self, v, direction: bool = True):
        return tuple(self.scalar(x) for x in v)

    def color(self, c, what: str = "a colour"):
        return tuple(self.scalar(x) for x in c)

    def length(self, v, what: str = "a length"):
        """‖v‖ of an exact vector."""
        return self.norm(self.vector(v))

    def floats(self, x):
        """x as a Python float, or a tuple of them (no numpy: the exact path never loads it)."""
        if isinstance(x, tuple):
            return tuple(self.float_of(c) for c in x)
        return self.float_of(x)

    def to_float(self, x):
        """The nearest float64 of each value (a tuple for a vector or a colour)."""
        return self.floats(x)

    def check_finite(self, x, what: str):
        """x, if its decimals fit the float64 numbers of the output (JSON, the error columns)."""
        values = self.floats(x)
        if not all(map(math.isfinite, values if isinstance(values, tuple) else (values,))):
            raise PrecisionError(
                f"{self.name}: {what} lies beyond float64 (about 1.8e308), the range of the "
                "output; give smaller intensities or coefficients."
            )
        return x

    def negated(self, v):
        return tuple(-x for x in v)

    def nonzero(self, v) -> bool:
        return any(x != 0 for x in v)

    def int_power(self, x, k: int):
        return x**k

    def reciprocal(self, x):
        return 1 / x

    def rounded(self, x, places: int):
        return self.scalar(decimal_places(x, places))

    def choose(self, cond, a, b):
        return a() if cond else b()

    def any(self, cond) -> bool:
        return bool(cond)

    def mask(self, x, cond):
        return x if cond else self.zero()

    def max0_where(self, x, cond):
        return self.max0(x) if cond else self.zero()

    def both(self, a, b):
        return a and b

    def color_product(self, a, b, channels=(True, True, True)):
        return tuple(x * y if on else self.zero() for x, y, on in zip(a, b, channels, strict=True))

    def color_scale(self, c, s, channels=(True, True, True)):
        return tuple(
            self.simplify(x * s) if on else self.zero() for x, on in zip(c, channels, strict=True)
        )

    def color_scale_product(self, a, b, s, channels=(True, True, True)):
        """s·(a ⊙ b): the colour a light's term scales (I_L ⊙ k_d by max(0, N̂·L̂))."""
        return self.color_scale(self.color_product(a, b, channels), s, channels)

    def color_add(self, a, b):
        return tuple(self.simplify(x + y) for x, y in zip(a, b, strict=True))

    def color_sum(self, a, b, c):
        """(a + b) + c, in that order."""
        return self.color_add(self.color_add(a, b), c)

    def color_total(self, colours, shape=()):
        """0 + c₁ + c₂ + …, added in that order (a float's running sum): linear in the count
        where each addition costs the same; the exact backends sum each channel in one go."""
        total = self.color_zero(shape)
        for c in colours:
            total = self.color_add(total, c)
        return total

    def color_zero(self, shape=()):
        return (self.zero(), self.zero(), self.zero())

    def color_clamp(self, c):
        return tuple(self.clamp_unit(x) for x in c)

    def color_of(self, parts):
        return tuple(parts)

    def shape_of(self, x):
        return ()

    def context(self):
        return NO_CONTEXT

    def simplify(self, x):
        return x


def decimal_places(x, places: int) -> Fraction:
    """x (as a float) rounded to ``places`` decimals, ties to even, as the exact decimal a
    person writes: the lecture's 0.7 for N̂·L̂ = 1/√2 is 7/10 (a mistake's rounding, used from
    there on). The digits are those of Python's ``round(float(x), places)``.

    >>> decimal_places(0.7071067811865476, 1), decimal_places(0.125, 2)
    (Fraction(7, 10), Fraction(3, 25))
    """
    with localcontext() as ctx:
        ctx.prec = 1100  # every digit of a float64 (at most 767 significant)
        step = Decimal(1).scaleb(-places)
        return Fraction(Decimal(float(x)).quantize(step, rounding=ROUND_HALF_EVEN))
