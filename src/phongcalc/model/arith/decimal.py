"""Python's :mod:`decimal` at a fixed number of digits: the light reference.

The errors a float64 derivation shows are measured against a reference known right; this one
runs the mpmath reference's formulas (:mod:`phongcalc.model.arith.mp`) in Decimal, so a float64
point's derivation loads neither numpy nor mpmath (:func:`phongcalc.model.reference.derivation`).
Every operation rounds to the backend's digits: the methods call its context (``self.ctx``)
or run inside it (:meth:`DecimalArith.context`: the engine enters it around the whole loop, so
the loop's own ``+`` and ``×`` round to the same digits; :func:`phongcalc.model.reference.
decimal_reference` enters it around the whole shading, the vectors' conversion included).

A point with thousands of lights calls each operation thousands of times, so the methods are
written for three components without generators, an exact number p/q is p times the exact
Decimal 1/q of its denominator (:meth:`DecimalArith.scalar`), a vector's norm is taken once
however often it is asked for (N̂ for every light's N̂·L̂), a square root near 1 takes a
shortcut to decimal's own root (:meth:`DecimalArith.sqrt`), and the contexts of the guard
digits are made once: the same Decimals as the operations written plainly, at a fraction of
the calls (docs/performance.md; tests/test_arith.py holds the shortcuts to them).
"""

from __future__ import annotations

from decimal import ROUND_FLOOR, Context, Decimal, localcontext
from fractions import Fraction

from phongcalc.model.arith.base import RATIONAL_COSINES, TupleArith

WHOLE_POWER_MAX = 10**6  # integer exponents up to this are raised by squaring
ZERO, ONE, TWO, MINUS_ONE, HALF = (Decimal(0), Decimal(1), Decimal(2), Decimal(-1),
                                  Decimal("0.5"))
CACHE_MAX = 1 << 16  # remembered reciprocals, norms, exponents (cleared when full)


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
        self.floor = self.ctx.copy()  # the same digits, rounding toward −∞ (sqrt() near 1)
        self.floor.rounding = ROUND_FLOOR
        self.reciprocals: dict = {}  # a denominator q → 1/q exactly, or None where it is not
        self.norms: dict = {}  # id(v) → (v, ‖v‖): v is kept, so its id is not reused
        self.unit_roots: dict = {}  # the exponent of an exact 1 → its square root
        self.wide: dict = {}  # guard digits → the context with them
        self.exponents: dict = {}  # id(n) → exponent()'s answer for n (n kept with it)
        # sqrt(): x = 1 + δ is near 1 where δ < 10^near, and the grids of 1 ≤ x < 10 and
        # 0.1 ≤ x < 1 at these digits.
        self.near = -(digits // 2) - 2
        self.grid_above = Decimal(1).scaleb(1 - digits)
        self.grid_below = Decimal(1).scaleb(-digits)

    def context(self):
        return localcontext(self.ctx)

    def wider(self, extra: int) -> Context:
        """This backend's context with ``extra`` guard digits (made once)."""
        ctx = self.wide.get(extra)
        if ctx is None:
            ctx = self.wide[extra] = self.ctx.copy()
            ctx.prec = self.digits + extra
        return ctx

    @staticmethod
    def float_of(c) -> float:
        return float(c)

    def scalar(self, q, what: str = "a value") -> Decimal:
        """p/q rounded to the digits: p·(1/q) where 1/q is an exact Decimal (q = 2^a·5^b, every
        decimal a problem gives), the same Decimal as p/q divided (p·(10^m/q) has no trailing
        zero to strip at exponent −m, m = max(a, b), and either is the exact quotient rounded
        once), else divided."""
        try:
            p, d = q._numerator, q._denominator  # a Fraction's own integers, as float.py
        except AttributeError:
            q = Fraction(q)
            p, d = q.numerator, q.denominator
        if not p:
            return ZERO  # 0/q: exponent 0, as divided
        inv = self.reciprocals.get(d, ONE)
        if inv is ONE:  # not seen yet (1/q is never the constant ONE itself)
            inv = self.inverse_of(d)
        if inv is None:
            return self.ctx.divide(Decimal(p), Decimal(d))
        return self.ctx.multiply(Decimal(p), inv)

    def inverse_of(self, d: int) -> Decimal | None:
        """1/q of a denominator q as an exact Decimal (remembered), or None where it has none
        within the digits."""
        inv = self.ctx.divide(ONE, Decimal(d))
        if Fraction(inv) != Fraction(1, d):
            inv = None
        if len(self.reciprocals) >= CACHE_MAX:
            self.reciprocals.clear()
        self.reciprocals[d] = inv
        return inv

    def vector(self, v, direction: bool = True):
        scalar = self.scalar
        x = scalar(v[0])
        y = x if v[1] is v[0] else scalar(v[1])
        return (x, y, y if v[2] is v[1] else scalar(v[2]))

    def color(self, c, what: str = "a colour"):
        return self.vector(c)  # a grey colour's one number is converted once

    def dot_raw(self, u, v) -> Decimal:
        return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]

    def norm(self, v) -> Decimal:
        seen = self.norms.get(id(v))
        if seen is not None and seen[0] is v:
            return seen[1]
        n = self.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
        if len(self.norms) >= CACHE_MAX:
            self.norms.clear()
        self.norms[id(v)] = (v, n)
        return n

    def normalize(self, v):
        n = self.norm(v)
        if not n:
            return (ZERO, ZERO, ZERO)
        return (v[0] / n, v[1] / n, v[2] / n)

    def unit(self, v):
        """:meth:`normalize` of a vector made here (R̂, Ĥ): no norm is asked of it again."""
        n = self.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
        if not n:
            return (ZERO, ZERO, ZERO)
        return (v[0] / n, v[1] / n, v[2] / n)

    def dot(self, u, v) -> Decimal:
        return self.dot_raw(u, v)

    def cosine(self, u, v) -> Decimal:
        norms = self.norms  # ‖N‖ and ‖L‖ taken before (N for every light, L by L̂): looked up
        seen = norms.get(id(u))
        nu = seen[1] if seen is not None and seen[0] is u else self.norm(u)
        seen = norms.get(id(v))
        nv = seen[1] if seen is not None and seen[0] is v else self.norm(v)
        c = (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / (nu * nv)
        return c if MINUS_ONE < c < ONE else ONE if c >= ONE else MINUS_ONE

    def one_minus_dot(self, u, v):
        """1 − û·v̂ as ‖û − v̂‖²/2, accurate near the mirror direction."""
        x, y, z = u[0] - v[0], u[1] - v[1], u[2] - v[2]
        return (x * x + y * y + z * z) / TWO

    def reflect(self, L_hat, N_hat, N_dot_L):
        """R̂ = 2N̂(N̂·L̂) − L̂, renormalized."""
        return self.unit(self.reflect_raw(L_hat, N_hat, N_dot_L))

    def reflect_raw(self, L, N, N_dot_L):
        return (TWO * N[0] * N_dot_L - L[0], TWO * N[1] * N_dot_L - L[1],
                TWO * N[2] * N_dot_L - L[2])

    def half_vector(self, L_hat, V_hat):
        return self.unit((L_hat[0] + V_hat[0], L_hat[1] + V_hat[1], L_hat[2] + V_hat[2]))

    def negated(self, v):
        return (-v[0], -v[1], -v[2])

    def log1p_neg(self, d: Decimal) -> Decimal:
        """log(1 − d), with the digits 1 − d would lose carried."""
        extra = max(0, -d.adjusted()) + 5 if d else 0
        return self.wider(extra).subtract(ONE, d).ln(self.wider(extra))

    def exponent(self, n) -> tuple:
        """(n, :func:`whole_exponent` of n, whether n = 0, the context :meth:`whole_power`
        raises to it in, n as a Decimal), worked out once for the exponent of every light."""
        seen = self.exponents.get(id(n))
        if seen is None or seen[0] is not n:
            k = whole_exponent(n)
            wide = None if k is None else self.wider(len(str(k)) + 5)
            if len(self.exponents) >= CACHE_MAX:
                self.exponents.clear()
            seen = self.exponents[id(n)] = (n, k, n == 0, wide, self.scalar(n))
        return seen

    def power_one_minus(self, d: Decimal, n) -> Decimal:
        _, k, zero, wide, exponent = self.exponent(n)
        if zero or not d:
            return ONE
        if d >= ONE:
            return ZERO
        if k is not None:  # 1 − d held exactly, raised by squaring (whole_power's steps)
            extra = -d.adjusted()
            base = self.wider(extra + 5 if extra > 0 else 5).subtract(ONE, d)
            return self.ctx.plus(wide.power(base, k))
        return (exponent * self.log1p_neg(d)).exp(self.ctx)

    def power(self, x: Decimal, n) -> Decimal:
        _, k, zero, wide, exponent = self.exponent(n)
        if zero:
            return ONE
        if x <= 0:
            return ZERO
        if k is not None:
            return self.ctx.plus(wide.power(x, k))
        return (exponent * x.ln(self.ctx)).exp(self.ctx)

    def whole_power(self, x: Decimal, k: int) -> Decimal:
        """x^k by squaring, with guard digits for its log2(k) roundings, to the context's
        digits: a tenth of the time of exp(k·ln x) at a reference's 150 digits, the same value
        to far beyond the 25 digits a reference is settled to."""
        return self.ctx.plus(self.wider(len(str(k)) + 5).power(x, k))

    def sqrt(self, x: Decimal) -> Decimal:
        """√x to the digits, ties to even: the very Decimal ``x.sqrt(self.ctx)`` gives, in a
        fraction of its time (``tests/test_arith.py`` holds the two alike).

        Near 1, ‖R̂‖² of a reflected unit vector (every light's), x = 1 + δ with δ on the grid
        g of its digits and |δ| < 10^−(digits//2 + 2): √x = t − ε, t = 1 + δ/2, 0 < ε < δ²/7 far
        below g/2, and t is on the grid or midway between two points of it, so √x rounds to
        t rounded down (written with every digit, as an inexact root is). An exact 1's root
        depends on its exponent alone (remembered). Elsewhere decimal's own (a root of the
        digits by math.isqrt, tried for ‖L‖², was slower in the loop than decimal's).
        """
        a = x.adjusted()
        ctx = self.ctx
        if a == 0 or a == -1:  # 0.1 ≤ |x| < 10
            d = ctx.subtract(x, ONE)
            if not d:  # x = 1 exactly: d keeps x's exponent
                root = self.unit_roots.get(d.adjusted())
                if root is None:
                    root = self.unit_roots[d.adjusted()] = x.sqrt(ctx)
                return root
            if d.adjusted() < self.near and ctx.plus(x) == x:
                root = self.floor.add(ONE, ctx.multiply(d, HALF))
                return root.quantize(self.grid_above if a == 0 else self.grid_below, context=ctx)
        return x.sqrt(ctx)

    def zero(self, like=None) -> Decimal:
        return ZERO

    def one(self) -> Decimal:
        return ONE

    def max0(self, x):
        return x if x > 0 else ZERO

    def max0_where(self, x, cond):
        return (x if x > 0 else ZERO) if cond else ZERO

    def mask(self, x, cond):
        return x if cond else ZERO

    def clamp_unit(self, x):
        return ZERO if x < 0 else ONE if x > 1 else x

    def color_product(self, a, b, channels=(True, True, True)):
        r, g, b_ = channels
        return (a[0] * b[0] if r else ZERO, a[1] * b[1] if g else ZERO,
                a[2] * b[2] if b_ else ZERO)

    def color_scale(self, c, s, channels=(True, True, True)):
        r, g, b = channels
        return (c[0] * s if r else ZERO, c[1] * s if g else ZERO, c[2] * s if b else ZERO)

    def color_scale_product(self, a, b, s, channels=(True, True, True)):
        """s·(a ⊙ b): the colour a light's term scales (I_L ⊙ k_d by max(0, N̂·L̂))."""
        r, g, b_ = channels
        return ((a[0] * b[0]) * s if r else ZERO, (a[1] * b[1]) * s if g else ZERO,
                (a[2] * b[2]) * s if b_ else ZERO)

    def color_add(self, a, b):
        return (a[0] + b[0], a[1] + b[1], a[2] + b[2])

    def color_sum(self, a, b, c):
        return ((a[0] + b[0]) + c[0], (a[1] + b[1]) + c[1], (a[2] + b[2]) + c[2])

    def color_total(self, colours, shape=()):
        """0 + c₁ + c₂ + …, added in that order."""
        r = g = b = ZERO
        for c in colours:
            r, g, b = r + c[0], g + c[1], b + c[2]
        return (r, g, b)

    def color_zero(self, shape=()):
        return (ZERO, ZERO, ZERO)

    def color_clamp(self, c):
        return (self.clamp_unit(c[0]), self.clamp_unit(c[1]), self.clamp_unit(c[2]))

    def cos_degrees(self, degrees: Fraction) -> Decimal:
        """cos(degrees) where it is rational; others are mpmath's (the engine's reference)."""
        exact = RATIONAL_COSINES.get(degrees)
        if exact is None:
            raise ArithmeticError(f"decimal: cos({degrees}°) is not rational")
        return self.scalar(exact)
