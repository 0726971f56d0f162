"""The arithmetics a shading can be computed in: exact (sympy), mp:DIGITS (mpmath), IEEE floats.

Each backend offers the same few operations, so :mod:`phongcalc.model.engine` is written once. The
float
backend works on numpy arrays whose last axis holds x, y, z, so one point and a whole image run
through the same code. Its operations are the numerically careful ones:

- ``vector`` scales a direction by an exact power of two before rounding it, so 1e-300 and 1e300
  components neither underflow nor overflow (a direction does not change when scaled);
- ``normalize`` and ``cosine`` scale by a power of two again before squaring (batch inputs);
- ``cosine`` uses a compensated dot product (Ogita, Rump and Oishi's Dot2), so a cosine near 0
  that comes from cancellation keeps its relative accuracy;
- ``one_minus_dot`` is ‖û − v̂‖²/2, which has no cancellation near û = v̂;
- ``power_one_minus`` is (1 − d)^n = exp(n·log1p(−d)), accurate for n up to 1e18.

Only the exact backend imports sympy, and only when it is made.
"""

from __future__ import annotations

import math
from contextlib import contextmanager
from decimal import Decimal
from fractions import Fraction

from phongcalc.errors import PrecisionError
from phongcalc.lazy import lazy_module

np = lazy_module("numpy", globals(), "np")  # imported when a float backend first runs

FLOAT_DTYPES = {"float64": "float64", "float32": "float32", "float16": "float16"}


# Cutoff angles whose cosine is rational (Niven's theorem: there are no others).
RATIONAL_COSINES = {
    Fraction(0): Fraction(1), Fraction(60): Fraction(1, 2), Fraction(90): Fraction(0),
    Fraction(180): Fraction(-1),
}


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
    k = power_of_two_below(max(abs(x) for x in v))
    scale = Fraction(2) ** -k
    return tuple(x * scale for x in v)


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
            shown = f"{x:g}" if math.isfinite(x) else f"{Decimal(q.numerator) / q.denominator:.4g}"
            raise PrecisionError(
                f"{self.name} cannot represent {what} = {shown} (largest {self.max:g}); "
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
                f"{self.name} cannot represent {what} ≈ 2^{k} (largest {self.max:g}); "
                "choose a wider precision."
            )
        return self.dtype.type(x)

    def to_float(self, x):
        return np.asarray(x, dtype=np.float64)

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

    def color_add(self, a, b):
        return a + b

    def color_zero(self, shape=()):
        """Zeros of shape (..., 3), stored channel by channel so each channel is contiguous."""
        z = np.zeros((3,) + tuple(shape), dtype=self.dtype)
        return z.transpose(tuple(range(1, z.ndim)) + (0,))

    def color_clamp(self, c):
        return np.clip(c, 0, 1).astype(self.dtype, copy=False)

    def shape_of(self, x):
        return np.shape(x)


class TupleArith:
    """What the scalar backends share: vectors and colours are 3-tuples of their numbers."""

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

    def check_finite(self, x, what: str):
        """x, if its decimals fit the float64 numbers of the output (JSON, the error columns)."""
        values = self.floats(x)
        if not all(map(math.isfinite, values if isinstance(values, tuple) else (values,))):
            raise PrecisionError(
                f"{self.name}: {what} lies beyond float64 (about 1.8e308), the range of the "
                "output; give smaller intensities or coefficients."
            )
        return x

    def color_product(self, a, b, channels=(True, True, True)):
        return tuple(x * y if on else self.zero() for x, y, on in zip(a, b, channels, strict=True))

    def color_scale(self, c, s, channels=(True, True, True)):
        return tuple(
            self.simplify(x * s) if on else self.zero() for x, on in zip(c, channels, strict=True)
        )

    def color_add(self, a, b):
        return tuple(self.simplify(x + y) for x, y in zip(a, b, strict=True))

    def color_zero(self, shape=()):
        return (self.zero(), self.zero(), self.zero())

    def color_clamp(self, c):
        return tuple(self.clamp_unit(x) for x in c)

    def shape_of(self, x):
        return ()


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

    def to_float(self, x):
        if isinstance(x, tuple):
            return np.array([self.float_of(c) for c in x])
        return np.float64(self.float_of(x))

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

    def one_minus_dot(self, u, v):
        w = tuple(a - b for a, b in zip(u, v, strict=True))
        return self.dot_raw(w, w) / 2

    def reflect(self, L_hat, N_hat, N_dot_L):
        return self.normalize(self.reflect_raw(L_hat, N_hat, N_dot_L))

    def reflect_raw(self, L, N, N_dot_L):
        return tuple(2 * n * N_dot_L - l for n, l in zip(N, L, strict=True))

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

    def simplify(self, x):
        return x


# Exact roots of rationals with more significant digits than this are refused: sympy factors the
# radicand, which is quick for 10^-646 (2·5 only) but can take minutes for 800 digits of mixed
# scale ([1.8e308, 0.2, 1e400]), and the products of such numbers pass Python's 4300-digit print
# limit.
MAX_ROOT_DIGITS = 300


def significant_digits(q) -> int:
    """Decimal digits of p and q in p/q (a sympy Rational or a Fraction) once their factors 2
    and 5 (cheap to root) are removed."""
    p, d = (q.p, q.q) if hasattr(q, "p") else (q.numerator, q.denominator)
    total = 0
    for m in (abs(int(p)), int(d)):
        if m:
            m >>= (m & -m).bit_length() - 1
            while m % 5 == 0:
                m //= 5
            total += len(str(m)) if m.bit_length() < 14000 else m.bit_length() * 3 // 10
    return total


@contextmanager
def sympy_limits(name: str):
    """sympy's number theory gives up on some rationals of hundreds of digits (√ of them):
    say so, with the way out, instead of a ValueError from deep inside sympy."""
    try:
        yield
    except ValueError:
        raise PrecisionError(
            f"{name}: sympy cannot simplify the square roots of numbers this large; "
            "choose --precision mp:50 or float64."
        ) from None


_UNEXPANDED_POWER = None


def unexpanded_power(sp):
    """A sympy function b^e that stays b^e: sympy would expand (a + b√2)^(10^18) or 2^(10^18).

    It evaluates numerically (mpmath has no exponent range limit) and prints as a power.
    """
    global _UNEXPANDED_POWER
    if _UNEXPANDED_POWER is None:

        class Power(sp.Function):
            nargs = 2

            @classmethod
            def eval(cls, b, e):
                return None

            def _eval_evalf(self, prec):  # only reached through .n() of a bare Power
                return sp.Pow(*self.args, evaluate=False).evalf(mlib_dps(prec))

            def _eval_is_positive(self):
                return self.args[0].is_positive

            def _eval_is_extended_real(self):
                return True

            def _sympystr(self, printer):
                return f"({printer._print(self.args[0])})**({printer._print(self.args[1])})"

            def _latex(self, printer):
                b, e = (printer._print(a) for a in self.args)
                return rf"\left({b}\right)^{{{e}}}"

        # Evaluate b^e through sympy's own adaptive power (evalf_pow), which raises the base's
        # working precision by log2(e) bits and lets a sum inside it restart on cancellation.
        # The fallback _eval_evalf would evaluate the base at the output's precision only:
        # (1 − 10⁻²⁷)^(10²⁴) came out as 1 and a cancelling radicand as a complex number.
        from sympy.core import evalf as sympy_evalf

        if not sympy_evalf.evalf_table:
            sympy_evalf._create_evalf_table()
        sympy_evalf.evalf_table[Power] = lambda v, prec, options: sympy_evalf.evalf_pow(
            sp.Pow(*v.args, evaluate=False), prec, options
        )
        _UNEXPANDED_POWER = Power
    return _UNEXPANDED_POWER


def mlib_dps(prec: int) -> int:
    """Decimal digits of a binary precision (mpmath's prec_to_dps)."""
    return max(1, int(round(int(prec) / 3.3219280948873626) - 1))


# Certified decimals of exact forms ------------------------------------------------------------
CERTIFIED_MAX_DIGITS = 20000  # beyond this a value is reported as not certified


class Certified:
    """A real number known to ``digits`` significant digits: ``value`` (an mpmath mpf in its
    own context) is right in every one of them, or ``ok`` is False and ``why`` says why not."""

    def __init__(self, value, digits: int, ok: bool = True, why: str = ""):
        self.value, self.digits, self.ok, self.why = value, digits, ok, why

    def __float__(self) -> float:
        return float(self.value)


def certified(expr, digits: int = 20) -> Certified:
    """A sympy number evaluated right to ``digits`` significant digits, whatever its form.

    sympy's adaptive ``evalf`` in strict mode (it raises the working precision of a sum that
    cancels and of a power's base by log2 of its exponent, and refuses when it cannot reach
    the precision asked), asked twice, at ``digits + 5`` and at ``digits + 25``: the two must
    agree to ``digits + 2`` digits. Where they do not, or sympy gives up, the digits asked are
    doubled, up to ``CERTIFIED_MAX_DIGITS``. A value that stays indistinguishable from 0 is
    returned as 0 with ``ok`` False (an exact zero is recognised first).

    >>> import sympy
    >>> x = sympy.Pow(1 - sympy.sqrt(2) / 10**30, 10**30, evaluate=False)  # e^(-√2), not 1
    >>> str(certified(x, 15).value)[:17]
    '0.243116734434214'
    """
    import mpmath
    import sympy as sp
    from sympy.core.evalf import PrecisionExhausted

    ctx = mpmath.MPContext()
    ctx.dps = digits + 5
    expr = sp.sympify(expr)
    if expr.is_Rational:
        return Certified(ctx.mpf(int(expr.p)) / int(expr.q), digits)
    if expr.is_zero:
        return Certified(ctx.mpf(0), digits)
    work = digits + 5
    while work <= CERTIFIED_MAX_DIGITS:
        try:
            a = sp.N(expr, work, maxn=4 * work + 100, strict=True)
            b = sp.N(expr, work + 20, maxn=4 * work + 180, strict=True)
        except (PrecisionExhausted, ValueError):
            work *= 2
            continue
        ra, ia = a.as_real_imag()
        rb, ib = b.as_real_imag()
        if ia != 0 or ib != 0 or not (ra.is_Float and rb.is_Float):
            work *= 2  # a square root of a radicand that came out negative: not yet accurate
            continue
        ctx.dps = work + 25
        va, vb = ctx.mpf(ra._mpf_), ctx.mpf(rb._mpf_)
        if vb == 0 or abs(va - vb) <= abs(vb) * ctx.mpf(10) ** -(digits + 2):
            ctx.dps = digits + 5
            return Certified(+vb, digits)
        work *= 2
    ctx.dps = digits + 5
    return Certified(
        ctx.mpf(0), digits, False,
        f"not distinguished from 0 at {CERTIFIED_MAX_DIGITS} digits",
    )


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


class ExactArith(TupleArith):
    """Exact symbolic arithmetic (sympy): rationals and their square roots, shown as such."""

    exact = True
    name = "exact"

    def __init__(self):
        import sympy

        self.sp = sympy

    def scalar(self, q: Fraction, what: str = "a value"):
        return self.sp.Rational(q.numerator, q.denominator)

    def to_float(self, x):
        """The nearest float64 of each value, from a certified 20-digit decimal."""
        if isinstance(x, tuple):
            return np.array([self.float_of(c) for c in x])
        return np.float64(self.float_of(x))

    def float_of(self, c) -> float:
        """One value's nearest float64 (to_float and floats both go through here)."""
        return float(certified(c, 20))

    def simplify(self, x):
        with sympy_limits(self.name):
            return self.sp.radsimp(self.sp.expand(x))

    def dot_raw(self, u, v):
        return self.simplify(sum((a * b for a, b in zip(u, v, strict=True)), self.sp.Integer(0)))

    def norm(self, v):
        return self.sqrt(self.dot_raw(v, v))

    def normalize(self, v):
        length = self.norm(v)
        if length == 0:
            return tuple(self.sp.Integer(0) for _ in v)
        return tuple(self.simplify(x / length) for x in v)

    def dot(self, u, v):
        return self.dot_raw(u, v)

    def cosine(self, u, v):
        return self.simplify(
            self.dot_raw(u, v) / self.sp.sqrt(self.dot_raw(u, u) * self.dot_raw(v, v))
        )

    def one_minus_dot(self, u, v):
        return self.simplify(1 - self.dot_raw(u, v))

    def reflect(self, L_hat, N_hat, N_dot_L):
        return self.reflect_raw(L_hat, N_hat, N_dot_L)

    def reflect_raw(self, L, N, N_dot_L):
        return tuple(self.simplify(2 * n * N_dot_L - l) for n, l in zip(N, L, strict=True))

    def power_one_minus(self, d, n):
        if n == 0:
            return self.sp.Integer(1)
        return self.power(self.simplify(1 - d), n)

    def power(self, x, n):
        if n == 0:
            return self.sp.Integer(1)
        if x not in (0, 1) and Fraction(n).numerator * len(str(x)) > 2000:
            # (√2/2)^(10^18) is exact, but its digits would never end: keep it as a power.
            return unexpanded_power(self.sp)(x, self.scalar(Fraction(n)))
        return self.simplify(x ** self.scalar(Fraction(n)))

    def sign(self, x) -> int:
        """The sign of an exact value: exactly for a rational, else from a certified decimal."""
        if isinstance(x, self.sp.Rational):
            return int(x.p > 0) - int(x.p < 0)
        value = certified(x, 5).value
        return (value > 0) - (value < 0)

    def max0(self, x):
        return x if self.sign(x) > 0 else self.zero()

    def clamp_unit(self, x):
        """min(1, max(0, x)), decided on certified decimals (sympy's own comparison of a long
        form evaluates it at a fixed precision)."""
        if self.sign(x) < 0:
            return self.zero()
        return self.one() if self.sign(x - 1) > 0 else x

    def sqrt(self, x):
        if isinstance(x, self.sp.Rational) and significant_digits(x) > MAX_ROOT_DIGITS:
            raise PrecisionError(
                f"{self.name}: the square root of a {significant_digits(x)}-digit number "
                f"(more than {MAX_ROOT_DIGITS}) is beyond sympy in reasonable time; "
                "choose --precision mp:50 or float64."
            )
        with sympy_limits(self.name):
            return self.sp.sqrt(x)

    def zero(self, like=None):
        return self.sp.Integer(0)

    def one(self):
        return self.sp.Integer(1)

    def cos_degrees(self, degrees: Fraction):
        return self.sp.cos(self.sp.pi * self.scalar(degrees) / 180)


PRECISIONS = ("exact", "mp:DIGITS", "float64", "float32", "float16")


def arith_for(precision: str):
    """The backend for a precision name: ``exact``, ``mp:DIGITS``, ``float64|32|16``.

    >>> arith_for("float32").name, arith_for("mp:30").name
    ('float32', 'mp:30')
    """
    from phongcalc.errors import PhongError

    if precision == "exact":
        return ExactArith()
    if precision in FLOAT_DTYPES:
        return FloatArith(precision)
    if precision.startswith("mp:"):
        digits = precision[3:]
        if digits.isdigit() and 5 <= int(digits) <= 10000:
            return MpArith(int(digits))
        raise PhongError(
            f'--precision "{precision}" needs a digit count from 5 to 10000; write mp:DIGITS, '
            "e.g. mp:50."
        )
    raise PhongError(
        f'--precision "{precision}" is not supported; choose one of exact, mp:DIGITS, '
        "float64, float32, float16, all."
    )
