"""IEEE float64 in Python floats: the float64 point, with no numpy.

Python floats are IEEE float64, so this backend runs the numpy backend's float64 algorithms
(:mod:`phongcalc.model.arith.numpy`) on 3-tuples, one operation for one operation and in the
same order (the prescaled directions, the compensated dot product Dot2, ‖û − v̂‖²/2 for
1 − û·v̂, exp(n·log1p(−d)) for (1 − d)^n), and gives the same numbers:

- every value before a transcendental function is bit for bit numpy's (IEEE +, −, ×, ÷ and √
  are correctly rounded in both);
- a value that goes through exp, log or log1p (the specular and spot factors and what is built
  on them) can differ in its last place: numpy's SIMD exp and log1p and the C library's round
  differently in a few per cent of arguments (each within an ulp of the truth).
  ``tests/test_float_point.py`` holds the two backends to that bound.

References: Ogita, Rump and Oishi (2005), Accurate sum and dot product, SISC 26(6).
"""

from __future__ import annotations

import math
import sys
from decimal import Decimal
from fractions import Fraction

from phongcalc.errors import PrecisionError
from phongcalc.model.arith.base import (
    RATIONAL_COSINES,
    TupleArith,
    power_of_two_below,
    scaled_direction,
)
from phongcalc.printers.numbers import g4, general

exp, frexp, ldexp, log, log1p, sqrt = (
    math.exp, math.frexp, math.ldexp, math.log, math.log1p, math.sqrt
)

EPS = 2.0**-52  # float64's machine epsilon (2u)
MAX = sys.float_info.max
TINY = sys.float_info.min  # smallest normal
SPLITTER = 2.0**27 + 1  # Dekker's splitter for Dot2's error-free product
# prescale() may skip its scaling where the largest component lies in [SAFE_LO, SAFE_HI]:
# there no square overflows and none that matters underflows, so the result is the same.
SAFE_LO = math.sqrt(TINY) * 2.0**52
SAFE_HI = math.sqrt(MAX / 4)
SAFE_LO2, SAFE_HI2 = SAFE_LO**2, SAFE_HI**2
SAFE_LO2x3 = 3 * SAFE_LO2  # x² + y² + z² ≥ 3·SAFE_LO² implies max(|x|, |y|, |z|) ≥ SAFE_LO
ONE_BELOW = 1.0 - EPS / 2  # the largest float below 1


def at_least_power_of_two(q: Fraction, k: int) -> bool:
    """|q| ≥ 2^k, exactly, in integers."""
    num, den = abs(q.numerator), q.denominator
    return num >= den << k if k >= 0 else num << -k >= den


RECENT: dict[int, tuple] = {}  # id(v) → (v, direction_floats(v), its x, y, z) for the last few
RECENT_MAX = 1 << 14  # a point's every light, from its plan to its shading


def direction_floats(v):
    """(x, y, z, k): v·2^−k rounded to float64, 2^−k the exact power of two that brings its
    largest component into [1, 2) (numpy's ``FloatArith.vector``), or None where the quick
    way (round, then scale) may differ from scaling first: a subnormal or lost component, a
    component beyond float64. The binade a largest component rounds up into is checked.

    The plan's float filter and the backend convert a point's N, V and L alike: the last few
    answers are kept by identity (the tuple itself is kept with them, so its id is not reused).
    """
    seen = RECENT.get(id(v))
    if seen is not None and seen[0] is v:
        return seen[1]
    out = scaled_floats(v)
    if len(RECENT) >= RECENT_MAX:
        RECENT.clear()
    RECENT[id(v)] = (v, out, None if out is None else out[:3])
    return out


def scaled_floats(v):
    """:func:`direction_floats`, computed."""
    a, b, c = v
    try:  # a Fraction's own integers: its numerator property costs five times the division
        x = a._numerator / a._denominator
        y = b._numerator / b._denominator
        z = c._numerator / c._denominator
    except OverflowError:
        return None
    except AttributeError:  # an int or a float where a Fraction is expected (made by hand)
        try:
            x, y, z = float(a), float(b), float(c)
        except OverflowError:
            return None
    ax, ay, az = abs(x), abs(y), abs(z)
    m = ax if ax >= ay else ay
    if az > m:
        m = az
    if m == 0:
        return None if any(v) else (0.0, 0.0, 0.0, 0)
    if (ax < TINY and (x or a)) or (ay < TINY and (y or b)) or (az < TINY and (z or c)):
        return None
    mant, k = frexp(m)
    k -= 1  # 2^k ≤ m < 2^(k+1) for the rounded m
    if mant == 0.5 and not (
        (ax == m and at_least_power_of_two(Fraction(a), k))
        or (ay == m and at_least_power_of_two(Fraction(b), k))
        or (az == m and at_least_power_of_two(Fraction(c), k))
    ):
        k -= 1  # the exact largest component lies below 2^k: it rounded up across the binade
    if k == 0:
        return x, y, z, 0
    f = ldexp(1.0, -k)  # exact: k lies in [−1023, 1023]
    x, y, z = x * f, y * f, z * f
    if k > 0 and ((-TINY < x < TINY and x) or (-TINY < y < TINY and y) or (-TINY < z < TINY and z)):
        return None  # 0 < |x| < TINY: a subnormal result
    return x, y, z, k


def as_float(q) -> float:
    """An exponent as a float (a Fraction's own integers: ``float()`` of a Fraction goes
    through its numerator and denominator properties). n is held to float64 by the loop."""
    try:
        return q._numerator / q._denominator
    except AttributeError:
        return float(q)


def sum_squares(v) -> float:
    return v[0] * v[0] + v[1] * v[1] + v[2] * v[2]


def prescale(v):
    """v times a power of two that brings its largest component near 1 (exact)."""
    m = max(abs(v[0]), abs(v[1]), abs(v[2]))
    if SAFE_LO <= m <= SAFE_HI:
        return v
    e = frexp(m if m > 0 else 1.0)[1]
    return (ldexp(v[0], -e), ldexp(v[1], -e), ldexp(v[2], -e))


def normalize(v):
    """v̂ = v/‖v‖ (the zero vector stays zero), without overflow or underflow."""
    s, ss = v, v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
    if not SAFE_LO2 <= ss <= SAFE_HI2:  # only then pay for the prescaling pass
        s = prescale(v)
        ss = sum_squares(s)
    n = sqrt(ss)
    if not n > 0:
        n = 1.0
    return (s[0] / n, s[1] / n, s[2] / n)


def norm(v) -> float:
    ss = sum_squares(v)
    if not SAFE_LO2 <= ss <= SAFE_HI2:
        ss = sum_squares(prescale(v))
    return sqrt(ss)


def dot2(u, v) -> float:
    """u·v as if in twice the working precision (Ogita–Rump–Oishi Dot2), its error-free
    products written out (Dekker's split): numpy's operations, without calls."""
    u0, u1, u2 = u
    v0, v1, v2 = v
    p = u0 * v0
    c = SPLITTER * u0
    a_hi = c - (c - u0)
    a_lo = u0 - a_hi
    c = SPLITTER * v0
    b_hi = c - (c - v0)
    b_lo = v0 - b_hi
    s = a_lo * b_lo - (((p - a_hi * b_hi) - a_lo * b_hi) - a_hi * b_lo)
    h = u1 * v1
    c = SPLITTER * u1
    a_hi = c - (c - u1)
    a_lo = u1 - a_hi
    c = SPLITTER * v1
    b_hi = c - (c - v1)
    b_lo = v1 - b_hi
    r = a_lo * b_lo - (((h - a_hi * b_hi) - a_lo * b_hi) - a_hi * b_lo)
    x = p + h
    z = x - p
    s = s + (((p - (x - z)) + (h - z)) + r)
    p = x
    h = u2 * v2
    c = SPLITTER * u2
    a_hi = c - (c - u2)
    a_lo = u2 - a_hi
    c = SPLITTER * v2
    b_hi = c - (c - v2)
    b_lo = v2 - b_hi
    r = a_lo * b_lo - (((h - a_hi * b_hi) - a_lo * b_hi) - a_hi * b_lo)
    x = p + h
    z = x - p
    s = s + (((p - (x - z)) + (h - z)) + r)
    return x + s


def divide(a: float, b: float) -> float:
    """a/b as IEEE divides (±inf or NaN where b = 0; Python raises there)."""
    if b:
        return a / b
    return math.nan if a == 0 or a != a else math.copysign(math.inf, a) * math.copysign(1.0, b)


class PyFloatArith(TupleArith):
    """IEEE float64 in Python floats, vectors and colours as 3-tuples (see the module)."""

    name = "float64"
    exact = False
    eps = EPS
    max = MAX

    # Conversions --------------------------------------------------------------------------
    def scalar(self, q, what: str = "a value") -> float:
        try:
            return q._numerator / q._denominator  # (see direction_floats)
        except AttributeError:
            return self.scalar(Fraction(q), what)
        except OverflowError:  # beyond even float64: 1e400
            q = Fraction(q)
            shown = g4(Decimal(q.numerator) / q.denominator)
            raise PrecisionError(
                f"{self.name} cannot represent {what} = {shown} (largest {general(MAX)}); "
                "choose a wider precision."
            ) from None

    def vector(self, v, direction: bool = True):
        """A vector from exact components; a direction is first scaled by a power of two."""
        if direction:
            seen = RECENT.get(id(v))  # the plan's conversion of this very vector
            if seen is not None and seen[0] is v and seen[2] is not None:
                return seen[2]
            quick = direction_floats(v)
            if quick is not None:
                return quick[:3]
            if any(v):
                v = scaled_direction(v)
        return tuple(self.scalar(x, "a vector component") for x in v)

    def color(self, c, what: str = "a colour"):
        a, b, d = c
        try:
            return (a._numerator / a._denominator, b._numerator / b._denominator,
                    d._numerator / d._denominator)
        except (AttributeError, OverflowError):
            return (self.scalar(a, what), self.scalar(b, what), self.scalar(d, what))

    def length(self, v, what: str = "a length") -> float:
        """‖v‖ of an exact vector: ‖v·2^−k‖·2^k, so neither v·v nor a square overflows."""
        if not any(v):
            return 0.0
        quick = direction_floats(v)
        if quick is None:
            k = power_of_two(v)
            s = self.vector(v)
        else:
            s, k = quick[:3], quick[3]
        try:
            x = ldexp(sqrt((s[0] * s[0] + s[1] * s[1]) + s[2] * s[2]), k)
        except OverflowError:
            x = math.inf
        if x > MAX:
            raise PrecisionError(
                f"{self.name} cannot represent {what} ≈ 2^{k} (largest {general(MAX)}); "
                "choose a wider precision."
            )
        return x

    @staticmethod
    def float_of(c) -> float:
        return float(c)

    def floats(self, x):
        return tuple(float(c) for c in x) if isinstance(x, tuple) else float(x)

    def texts(self, x) -> list[str]:
        """The shortest decimals that read back as the values (numpy's layout)."""
        from phongcalc.printers.numbers import float64_text

        return [float64_text(c) for c in x] if isinstance(x, tuple) else [float64_text(x)]

    # Vectors ------------------------------------------------------------------------------
    def normalize(self, v):
        return normalize(v)

    def norm(self, v):
        return norm(v)

    def dot_raw(self, u, v) -> float:
        return dot2(u, v)

    def dot(self, u, v) -> float:
        """û·v̂ of unit vectors, clamped to [−1, 1] (rounding can carry it past)."""
        c = dot2(u, v)
        return -1.0 if c < -1 else 1.0 if c > 1 else c

    def cosine(self, u, v) -> float:
        """cos∠(u, v) = u·v / (‖u‖‖v‖), accurate where it is near 0, clamped to [−1, 1]."""
        ssu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2]
        ssv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
        if SAFE_LO2x3 <= ssu <= SAFE_HI2 and SAFE_LO2x3 <= ssv <= SAFE_HI2:
            # Then SAFE_LO ≤ max|component| ≤ SAFE_HI: prescale() would change nothing, and
            # norm() would take these very sums.
            c = divide(dot2(u, v), sqrt(ssu) * sqrt(ssv))
        else:
            su, sv = prescale(u), prescale(v)
            c = divide(dot2(su, sv), norm(su) * norm(sv))
        return -1.0 if c < -1 else 1.0 if c > 1 else c

    def one_minus_dot(self, u, v) -> float:
        """1 − û·v̂ = ‖û − v̂‖²/2, free of cancellation near û = v̂."""
        x, y, z = u[0] - v[0], u[1] - v[1], u[2] - v[2]
        d = (x * x + y * y + z * z) / 2
        return 0.0 if d < 0 else 2.0 if d > 2 else d

    def reflect(self, L_hat, N_hat, N_dot_L):
        """R̂ = 2N̂(N̂·L̂) − L̂: the mirror of L̂ about N̂ (GLSL's reflect(−L̂, N̂)), renormalized."""
        return normalize((2 * N_hat[0] * N_dot_L - L_hat[0], 2 * N_hat[1] * N_dot_L - L_hat[1],
                          2 * N_hat[2] * N_dot_L - L_hat[2]))

    def reflect_raw(self, L, N, N_dot_L):
        return (2 * N[0] * N_dot_L - L[0], 2 * N[1] * N_dot_L - L[1], 2 * N[2] * N_dot_L - L[2])

    def half_vector(self, L_hat, V_hat):
        return normalize((L_hat[0] + V_hat[0], L_hat[1] + V_hat[1], L_hat[2] + V_hat[2]))

    def negated(self, v):
        return (-v[0], -v[1], -v[2])

    # Scalars ------------------------------------------------------------------------------
    def power_one_minus(self, d: float, n) -> float:
        """(1 − d)^n for d in [0, 2], n ≥ 0: exp(n·log1p(−d)); 0 where d ≥ 1; 1 where n = 0."""
        if not n:  # n = 0 exactly (a tiny n that rounds to 0.0 still makes 0^n = 0 below)
            return 1.0
        value = exp(as_float(n) * log1p(-(d if d < ONE_BELOW else ONE_BELOW)))
        return value if d < 1 else 0.0 * value

    def power(self, x: float, n) -> float:
        """x^n for x ≥ 0 (spot exponent): exp(n·log x), with 0^0 = 1."""
        if not n:
            return 1.0
        if not x > 0:
            return 0.0
        try:
            return exp(as_float(n) * log(x))
        except OverflowError:
            return math.inf

    def int_power(self, x: float, k: int) -> float:
        try:
            return x**k
        except OverflowError:
            return math.copysign(math.inf, x) if k % 2 else math.inf

    def reciprocal(self, x: float) -> float:
        return divide(1.0, x)

    def sqrt(self, x):
        return sqrt(x)

    def zero(self, like=None) -> float:
        return 0.0

    def one(self) -> float:
        return 1.0

    def max0(self, x: float) -> float:
        return x if x >= 0 or x != x else 0.0  # numpy's maximum keeps −0 and NaN

    def max0_where(self, x: float, cond: bool) -> float:
        return (x if x >= 0 or x != x else 0.0) if cond else 0.0

    def mask(self, x: float, cond: bool) -> float:
        return x if cond else 0.0

    def clamp_unit(self, x: float) -> float:
        return 0.0 if x < 0 else 1.0 if x > 1 else x

    def check_finite(self, x, what: str):
        # inf − inf and NaN − NaN are NaN (true); a finite x − x is 0
        if (x[0] - x[0]) or (x[1] - x[1]) or (x[2] - x[2]) if isinstance(x, tuple) else x - x:
            raise PrecisionError(
                f"{self.name} overflowed computing {what}; choose a wider precision."
            )
        return x

    def cos_degrees(self, degrees: Fraction) -> float:
        """cos(degrees), exact where it is rational (0°, 60°, 90°, 180°), as numpy's."""
        exact = RATIONAL_COSINES.get(degrees)
        return float(exact) if exact is not None else math.cos(math.radians(float(degrees)))

    # Colours ------------------------------------------------------------------------------
    def color_product(self, a, b, channels=(True, True, True)):
        r, g, b_ = channels
        return (a[0] * b[0] if r else 0.0, a[1] * b[1] if g else 0.0, a[2] * b[2] if b_ else 0.0)

    def color_scale(self, c, s, channels=(True, True, True)):
        r, g, b = channels
        return (s * c[0] if r else 0.0, s * c[1] if g else 0.0, s * c[2] if b else 0.0)

    def color_scale_product(self, a, b, s, channels=(True, True, True)):
        """color_scale(color_product(a, b), s): s·(a⊙b), one call."""
        r, g, b_ = channels
        return (s * (a[0] * b[0]) if r else 0.0, s * (a[1] * b[1]) if g else 0.0,
                s * (a[2] * b[2]) if b_ else 0.0)

    def color_add(self, a, b):
        return (a[0] + b[0], a[1] + b[1], a[2] + b[2])

    def color_sum(self, a, b, c):
        return (a[0] + b[0] + c[0], a[1] + b[1] + c[1], a[2] + b[2] + c[2])

    def color_total(self, colours, shape=()):
        """0 + c₁ + c₂ + …, added in that order (TupleArith's sums, without a call a light)."""
        r = g = b = 0.0
        for c in colours:
            r, g, b = r + c[0], g + c[1], b + c[2]
        return (r, g, b)

    def color_zero(self, shape=()):
        return (0.0, 0.0, 0.0)

    def color_clamp(self, c):
        return (
            0.0 if c[0] < 0 else 1.0 if c[0] > 1 else c[0],
            0.0 if c[1] < 0 else 1.0 if c[1] > 1 else c[1],
            0.0 if c[2] < 0 else 1.0 if c[2] > 1 else c[2],
        )


def power_of_two(v) -> int:
    return power_of_two_below(max(abs(Fraction(x)) for x in v))
