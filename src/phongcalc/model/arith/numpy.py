"""IEEE arithmetic on numpy arrays: float64, float32 and float16, one point or many.

The batch path (:func:`phongcalc.model.engine.shade_points`) runs the one loop on arrays whose
last axis holds x, y, z, and float32 and float16 points run it on one-point arrays. The
operations are the numerically careful ones (the Python-float backend,
:mod:`phongcalc.model.arith.float`, runs the same operations in the same order):

- ``vector`` scales a direction by an exact power of two before rounding it, so 1e-300 and 1e300
  components neither underflow nor overflow (a direction does not change when scaled);
- ``normalize`` and ``cosine`` scale by a power of two again before squaring (batch inputs);
- ``cosine`` uses a compensated dot product (Ogita, Rump and Oishi's Dot2), so a cosine near 0
  that comes from cancellation keeps its relative accuracy;
- ``one_minus_dot`` is ‖û − v̂‖²/2, which has no cancellation near û = v̂;
- ``power_one_minus`` is (1 − d)^n = exp(n·log1p(−d)), accurate for n up to 1e18.

numpy is imported when a backend first runs; only this backend imports it.
"""

from __future__ import annotations

import math
from decimal import Decimal
from fractions import Fraction

from phongcalc.errors import PrecisionError
from phongcalc.lazy import lazy_module
from phongcalc.model.arith.base import (
    RATIONAL_COSINES,
    decimal_places,
    power_of_two_below,
    scaled_direction,
)
from phongcalc.printers.numbers import g4, general

np = lazy_module("numpy", globals(), "np")  # imported when a float backend first runs

FLOAT_DTYPES = {"float64": "float64", "float32": "float32", "float16": "float16"}


class FloatArith:
    """IEEE arithmetic in one numpy dtype (float64, float32 or float16), scalar or batch."""

    exact = False

    def __init__(self, name: str = "float64"):
        self.name = name
        self.dtype = np.dtype(FLOAT_DTYPES[name])
        info = np.finfo(self.dtype)
        self.eps = float(info.eps)
        self.max = float(info.max)
        # Dekker's splitter 2^s + 1, s = ⌈p/2⌉, for the error-free product in Dot2.
        self.splitter = self.dtype.type(2 ** ((info.nmant + 2) // 2) + 1)
        # prescale() may skip its scaling where the largest component lies in [safe_lo, safe_hi]:
        # there no square overflows and none that matters underflows, so the result is the same.
        self.safe_lo = float(np.sqrt(info.tiny)) * 2.0**info.nmant
        self.safe_hi = float(np.sqrt(info.max / 4))
        self.safe_lo2, self.safe_hi2 = self.safe_lo**2, self.safe_hi**2
        # float32 and float16 products are exact one precision up, so Dot2 can run there.
        self.wide = {"float32": np.float64, "float16": np.float32}.get(name)

    # Conversions -------------------------------------------------------------------------
    def scalar(self, q: Fraction, what: str = "a value"):
        try:
            x = float(q)
        except OverflowError:  # beyond even float64: 1e400
            x = math.inf
        if abs(x) > self.max:
            q = Fraction(q)
            shown = general(x) if math.isfinite(x) else g4(Decimal(q.numerator) / q.denominator)
            raise PrecisionError(
                f"{self.name} cannot represent {what} = {shown} (largest {general(self.max)}); "
                "choose a wider precision."
            )
        return self.dtype.type(x)

    def vector(self, v, direction: bool = True):
        """A vector from exact components; a direction is first scaled by a power of two."""
        if direction and any(v):
            v = scaled_direction(v)
        return np.array([self.scalar(x, "a vector component") for x in v], dtype=self.dtype)

    def color(self, c, what: str = "a colour"):
        return np.array([self.scalar(x, what) for x in c], dtype=self.dtype)

    def length(self, v, what: str = "a length"):
        """‖v‖ of an exact vector: ‖v·2^−k‖·2^k, so neither v·v nor a square overflows."""
        if not any(v):
            return self.dtype.type(0)
        k = power_of_two_below(max(abs(x) for x in v))
        s = self.vector(v)  # v·2^−k, largest component in [1, 2)
        try:
            x = math.ldexp(float(np.sqrt(np.sum(s * s))), k)
        except OverflowError:
            x = math.inf
        if x > self.max:
            raise PrecisionError(
                f"{self.name} cannot represent {what} ≈ 2^{k} (largest {general(self.max)}); "
                "choose a wider precision."
            )
        return self.dtype.type(x)

    def to_float(self, x):
        return np.asarray(x, dtype=np.float64)

    def floats(self, x):
        """x as a Python float, or a flat tuple of them (every element of an array)."""
        a = np.asarray(x, dtype=np.float64)
        return float(a) if a.ndim == 0 else tuple(float(v) for v in a.ravel())

    # Vector operations ------------------------------------------------------------------
    def prescale(self, v):
        """v times a power of two that brings its largest component near 1 (exact)."""
        a = np.abs(v)
        m = np.maximum(np.maximum(a[..., 0], a[..., 1]), a[..., 2])[..., None]
        if m.size and self.safe_lo <= np.min(m) and np.max(m) <= self.safe_hi:
            return v  # scaling by 2^-e would change no rounding here: skip it
        _, e = np.frexp(np.where(m > 0, m, 1).astype(self.dtype))
        return np.ldexp(v, -e).astype(self.dtype, copy=False)

    def safe_squares(self, ss) -> bool:
        """Whether sums of squares ss neither overflowed nor lost anything that matters to
        underflow, so that prescaling would have changed no rounding."""
        return bool(ss.size) and self.safe_lo2 <= ss.min() and ss.max() <= self.safe_hi2

    def norm(self, v):
        ss = self.sum_squares(v)
        if not self.safe_squares(np.asarray(ss)):
            ss = self.sum_squares(self.prescale(v))
        return np.sqrt(ss)

    @staticmethod
    def sum_squares(s):
        """x² + y² + z² over the last axis (planes, not a reduction: faster for (..., 3))."""
        x, y, z = s[..., 0], s[..., 1], s[..., 2]
        out = x * x
        out += y * y
        out += z * z
        return out

    def normalize(self, v):
        """v̂ = v/‖v‖, without overflow or underflow."""
        s, ss = v, np.asarray(self.sum_squares(v))
        if not self.safe_squares(ss):  # only then pay for the prescaling pass
            s = self.prescale(v)
            ss = np.asarray(self.sum_squares(s))
        length = np.sqrt(ss)
        if not (length.size and length.min() > 0):
            length = np.where(length > 0, length, 1)
        return (s / length[..., None]).astype(self.dtype, copy=False)

    def two_product(self, a, b):
        p = a * b
        c = self.splitter * a
        a_hi = c - (c - a)
        a_lo = a - a_hi
        c = self.splitter * b
        b_hi = c - (c - b)
        b_lo = b - b_hi
        return p, a_lo * b_lo - (((p - a_hi * b_hi) - a_lo * b_hi) - a_hi * b_lo)

    @staticmethod
    def two_sum(a, b):
        s = a + b
        z = s - a
        return s, (a - (s - z)) + (b - z)

    def dot2(self, u, v):
        """u·v as if computed in twice the working precision (Dot2)."""
        if self.wide is not None:  # the same accuracy: products exact, sums in 2p bits or more
            return self.dot_wide(np.asarray(u, self.wide), np.asarray(v, self.wide)).astype(
                self.dtype
            )
        p, s = self.two_product(u[..., 0], v[..., 0])
        for i in (1, 2):
            h, r = self.two_product(u[..., i], v[..., i])
            p, q = self.two_sum(p, h)
            s = s + (q + r)
        return p + s

    @staticmethod
    def dot_wide(uw, vw):
        """u·v of vectors already in the wider dtype: three products, two sums."""
        out = uw[..., 0] * vw[..., 0]
        out += uw[..., 1] * vw[..., 1]
        out += uw[..., 2] * vw[..., 2]
        return out

    def dot_raw(self, u, v):
        """u·v, unclamped (vectors of any length)."""
        return self.dot2(u, v)

    def reflect_raw(self, L, N, N_dot_L):
        """2N(N·L) − L, not renormalized (the unnormalized-vectors mistake)."""
        return 2 * N * np.asarray(N_dot_L)[..., None] - L

    def dot(self, u, v):
        """û·v̂ of unit vectors, clamped to [−1, 1] (rounding can carry it past)."""
        return np.clip(self.dot2(u, v), -1, 1).astype(self.dtype, copy=False)

    def cosine(self, u, v):
        """cos∠(u, v) = u·v / (‖u‖‖v‖), accurate where it is near 0, clamped to [−1, 1]."""
        if self.wide is not None:
            # One precision up, neither the products nor the squares of a float32 (float16)
            # can overflow or underflow: no prescaling, and the quotient is rounded once.
            uw, vw = np.asarray(u, self.wide), np.asarray(v, self.wide)
            c = self.dot_wide(uw, vw) / np.sqrt(self.sum_squares(uw) * self.sum_squares(vw))
            return np.clip(c, -1, 1).astype(self.dtype)
        su, sv = self.prescale(u), self.prescale(v)
        c = self.dot2(su, sv) / (self.norm(su) * self.norm(sv))
        return np.clip(c, -1, 1).astype(self.dtype, copy=False)

    def one_minus_dot(self, u, v):
        """1 − û·v̂ = ‖û − v̂‖²/2, free of cancellation near û = v̂."""
        w = u - v
        return np.clip(self.sum_squares(w) / 2, 0, 2).astype(self.dtype, copy=False)

    def reflect(self, L_hat, N_hat, N_dot_L):
        """R̂ = 2N̂(N̂·L̂) − L̂: the mirror of L̂ about N̂ (GLSL's reflect(−L̂, N̂)), renormalized."""
        R = 2 * N_hat * np.asarray(N_dot_L)[..., None] - L_hat
        return self.normalize(R)

    def half_vector(self, L_hat, V_hat):
        """Ĥ = (L̂ + V̂)/‖L̂ + V̂‖, or the zero vector where L̂ = −V̂ (Ĥ undefined)."""
        return self.normalize(L_hat + V_hat)

    # Scalar operations ------------------------------------------------------------------
    def power_one_minus(self, d, n):
        """(1 − d)^n for d in [0, 2], n ≥ 0: exp(n·log1p(−d)); 0 where d ≥ 1; 1 where n = 0."""
        d = np.asarray(d, dtype=self.dtype)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            inside = np.minimum(d, self.dtype.type(1) - self.eps / 2)
            value = np.exp(float(n) * np.log1p(-inside))  # float(n): a Fraction makes objects
        if n == 0:
            return np.ones_like(value)
        # 0 where d ≥ 1 (the dot product ≤ 0); where d = 0, exp(n·log1p(−0)) = exp(−0) = 1
        # exactly already. A mask multiplies: np.where costs ten times as much per element.
        return (value * (d < 1)).astype(self.dtype, copy=False)

    def power(self, x, n):
        """x^n for x ≥ 0 (spot exponent): exp(n·log x), with 0^0 = 1."""
        x = np.asarray(x, dtype=self.dtype)
        if n == 0:
            return np.ones_like(x)
        with np.errstate(divide="ignore"):
            power = np.exp(float(n) * np.log(np.where(x > 0, x, 1)))
            return np.where(x > 0, power, 0).astype(self.dtype)

    def sqrt(self, x):
        return np.sqrt(x)

    def zero(self, like=None):
        return self.dtype.type(0) if like is None else np.zeros_like(like)

    def one(self):
        return self.dtype.type(1)

    def max0(self, x):
        return np.maximum(x, 0).astype(self.dtype, copy=False)

    def clamp_unit(self, x):
        return np.clip(x, 0, 1).astype(self.dtype, copy=False)

    def check_finite(self, x, what: str):
        if not np.all(np.isfinite(x)):
            raise PrecisionError(
                f"{self.name} overflowed computing {what}; choose a wider precision."
            )
        return x

    def cos_degrees(self, degrees: Fraction):
        """cos(degrees), exact where it is rational (0°, 60°, 90°, 180°), so that a cone edge met
        exactly is decided as the single-point engine decides it."""
        exact = RATIONAL_COSINES.get(degrees)
        if exact is not None:
            return self.dtype.type(exact)
        return self.dtype.type(math.cos(math.radians(float(degrees))))

    def simplify(self, x):
        return x

    # Colours: arrays whose last axis holds r, g, b; channels the plan leaves out stay zero.
    def color_product(self, a, b, channels=(True, True, True)):
        """a ⊙ b per channel (I_a·k_a, I_L·k_d, ...)."""
        return np.where(channels, a * b, 0).astype(self.dtype)

    def color_scale(self, c, s, channels=(True, True, True)):
        """c · s: a colour times a scalar or an array of scalars, only in planned channels."""
        s = np.asarray(s, dtype=self.dtype)
        out = self.color_zero(s.shape)
        for i in range(3):
            if channels[i]:
                np.multiply(s, c[i], out=out[..., i])
        return out

    def color_scale_product(self, a, b, s, channels=(True, True, True)):
        """s·(a ⊙ b), as color_scale(color_product(a, b), s)."""
        return self.color_scale(self.color_product(a, b, channels), s, channels)

    def color_add(self, a, b):
        return a + b

    def color_sum(self, a, b, c):
        """(a + b) + c, in that order."""
        return self.color_add(self.color_add(a, b), c)

    def color_total(self, colours, shape=()):
        """0 + c₁ + c₂ + …, in that order (one array addition a light)."""
        total = self.color_zero(shape)
        for c in colours:
            total = self.color_add(total, c)
        return total

    def color_zero(self, shape=()):
        """Zeros of shape (..., 3), stored channel by channel so each channel is contiguous."""
        z = np.zeros((3,) + tuple(shape), dtype=self.dtype)
        return z.transpose(tuple(range(1, z.ndim)) + (0,))

    def color_clamp(self, c):
        return np.clip(c, 0, 1).astype(self.dtype, copy=False)

    def shape_of(self, x):
        return np.shape(x)

    def color_of(self, parts):
        return np.array(parts, dtype=self.dtype)

    # Decisions, per element -----------------------------------------------------------------
    def choose(self, cond, a, b):
        """``a()`` where ``cond`` holds, else ``b()``: np.where, or a mask where b is 0."""
        if isinstance(cond, bool | np.bool_):  # one point: a Python choice
            return a() if cond else b()
        chosen, other = np.asarray(a()), np.asarray(b())
        if not other.any():  # "else 0": a mask multiplies (the engine chooses between finite
            return (chosen * cond).astype(chosen.dtype, copy=False)  # values), 10× faster
        return np.where(cond, chosen, other)

    def any(self, cond) -> bool:
        return bool(np.any(cond))

    def mask(self, x, cond):
        """x where cond holds, else 0 (choose with "else 0")."""
        return self.choose(cond, lambda: x, lambda: self.zero(x))

    def max0_where(self, x, cond):
        return self.choose(cond, lambda: self.max0(x), lambda: self.zero(x))

    def both(self, a, b):
        return a & b

    def negated(self, v):
        return -v

    def nonzero(self, v):
        return np.sum(np.abs(v), axis=-1) > 0

    def int_power(self, x, k: int):
        return x**k

    def reciprocal(self, x):
        return 1 / x

    def rounded(self, x, places: int):
        return self.scalar(decimal_places(x, places))

    def context(self):
        """Overflow and 0·inf stay quiet: check_finite reports an overflow in words."""
        return np.errstate(over="ignore", invalid="ignore")
