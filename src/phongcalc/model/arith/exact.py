"""Exact symbolic arithmetic (sympy): rationals and their square roots, shown as such.

sympy is imported when the backend is made. :func:`certified` gives a sympy number's decimal
right in every digit asked, whatever its form (the float64 of an exact value, the signs of
long forms); the texts of those decimals are :mod:`phongcalc.printers.numbers`'s.
"""

from __future__ import annotations

from contextlib import contextmanager
from fractions import Fraction
from functools import lru_cache

from phongcalc.errors import PrecisionError
from phongcalc.model.arith.base import TupleArith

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
            f"{name}: sympy cannot simplify the square roots of numbers this large",
            instead="mp:50 or float64",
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
    import sympy as sp

    return certified_once(sp.sympify(expr), int(digits))


@lru_cache(maxsize=2048)
def certified_once(expr, digits: int) -> Certified:
    """:func:`certified` of a sympy expression, computed once per (expression, digits): a
    derivation asks for the same value's decimals many times (its float64, its shown text,
    its sign), and each asking is two adaptive evaluations of a nested form (five 80-digit
    Blinn-Phong lights: 191 calls, 118 distinct). The result is the same object each time."""
    import mpmath
    import sympy as sp
    from sympy.core.evalf import PrecisionExhausted

    ctx = mpmath.MPContext()
    ctx.dps = digits + 5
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


class ExactArith(TupleArith):
    """Exact symbolic arithmetic (sympy): rationals and their square roots, shown as such."""

    exact = True
    name = "exact"

    def __init__(self):
        import sympy

        self.sp = sympy

    def scalar(self, q: Fraction, what: str = "a value"):
        return self.sp.Rational(q.numerator, q.denominator)

    def float_of(self, c) -> float:
        """One value's nearest float64 (to_float and floats both go through here)."""
        return float(certified(c, 20))

    def simplify(self, x):
        with sympy_limits(self.name):
            return self.sp.radsimp(self.sp.expand(x))

    def color_total(self, colours, shape=()):
        """Σ colours, each channel one sympy sum simplified once: a running sum simplified at
        every light (radsimp of a sum that grows by a term a light) is quadratic in the lights.
        radsimp(expand(·)) of the flat sum is the form the running sum ends in."""
        colours = list(colours)
        if not colours:
            return self.color_zero()
        return tuple(self.simplify(self.sp.Add(*(c[i] for c in colours))) for i in range(3))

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
                f"(more than {MAX_ROOT_DIGITS}) is beyond sympy in reasonable time",
                instead="mp:50 or float64",
            )
        with sympy_limits(self.name):
            return self.sp.sqrt(x)

    def zero(self, like=None):
        return self.sp.Integer(0)

    def one(self):
        return self.sp.Integer(1)

    def cos_degrees(self, degrees: Fraction):
        return self.sp.cos(self.sp.pi * self.scalar(degrees) / 180)
