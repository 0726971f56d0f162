"""Exact arithmetic without sympy for the common point: sums of rational multiples of square
roots, printed exactly as sympy prints them (:mod:`phongcalc.printers.exact`).

Every value of a Phong point with rational inputs, directional or point lights, an integer
shininess and no spotlight lies in Q(√r₁, √r₂, …): N̂ = N/√a, L̂ = L/√b, N̂·L̂ = (N·L)√(ab)/(ab),
R̂ = 2N̂(N̂·L̂) − L̂ ∈ Q·√b, R̂·V̂ ∈ Q·√(bc), its integer powers, and sums of such terms times
rational colours. :class:`Surd` holds such a number as ``{s: q}``, s a square-free integer
(1 for the rational part) and q a nonzero Fraction: the square roots of distinct square-free
integers are linearly independent over Q, so the representation is canonical and zero is
exact. Signs are decided exactly (intervals from :func:`math.isqrt`, narrowed until they
exclude 0, which they do since a nonzero value is never 0).

:class:`~phongcalc.model.arith.surds.FastExactArith` is the engine's exact backend on these numbers
(:class:`phongcalc.model.arith.exact.ExactArith`)
method for method, and its values print as sympy's ``radsimp(expand(·))`` forms do: the same
``str`` (terms in sympy's order, ``(a√2 + b√3)/D`` grouping, signs), the same LaTeX, the same
float64 decimals and certified 6-digit texts as :func:`phongcalc.model.arith.certified` gives
(mpmath's rounding emulated in integers). Whatever it is not sure to print identically
(a root sympy might not factor the same way, a near-tie in sympy's float ordering of terms,
a spotlight, a half vector, a non-integer n, a root in a denominator, huge numbers) raises
:class:`OutsideError`, and :func:`phongcalc.model.engine.shade` redoes the point with sympy.
``tests/test_exact_fast.py`` holds the two byte for byte equal.

References: sympy 1.14 ``Expr.as_ordered_terms``, ``radsimp``, ``StrPrinter``,
``LatexPrinter``, ``Integer._eval_power`` (factors with trial division to 2^15); mpmath
``libmpf.to_str``, ``to_digits_exp``, ``to_float``.
"""

from __future__ import annotations

import math
from fractions import Fraction
from functools import lru_cache
from math import gcd, isqrt


class OutsideError(ValueError):
    """The value leaves what the fast backend prints exactly as sympy does: redo with sympy."""


TRIAL_LIMIT = 2**15  # sympy's Integer(m)**(1/2) factors m by trial division up to here
SAFE_COFACTOR = 2**45  # below this, what trial division leaves sympy always factors right
MAX_BITS = 4000  # coefficients beyond this many bits: leave them to sympy (its digit limits)


@lru_cache(maxsize=4096)
def split_small(m: int) -> tuple[dict[int, int], int]:
    """m's prime factors below 2^15 with their exponents, and the cofactor c left over."""
    found = {}
    d = 2
    while d < TRIAL_LIMIT and d * d <= m:
        if m % d == 0:
            e = 0
            while m % d == 0:
                m //= d
                e += 1
            found[d] = e
        d += 1 if d == 2 else 2
    if m > 1 and m < TRIAL_LIMIT * TRIAL_LIMIT and m < d * d:
        found[m], m = 1, 1  # no factor up to its square root: m is prime
    return found, m


@lru_cache(maxsize=4096)
def squarefree(m: int) -> tuple[int, int]:
    """(f, s) with m = f²·s and s square-free, for m ≥ 1, as sympy finds them.

    sympy's ``Integer(m)**(1/2)`` divides out the primes below 2^15, then tests what is left
    for a prime or a perfect power and tries Fermat's and Pollard's methods, and keeps what it
    could not split as one factor. A cofactor c < 2^45 without factors below 2^15 has at most
    two prime factors: c = p, p·q (square-free either way) or p² (a perfect power, which
    sympy finds); there sympy's root is the true one. A larger cofactor might be p²·q with
    the square unseen: OutsideError.

    >>> squarefree(8), squarefree(50), squarefree(7)
    ((2, 2), (5, 2), (1, 7))
    """
    if m.bit_length() > 256:
        raise OutsideError("radicand too large")
    found, c = split_small(m)
    f, s = 1, 1
    for p, e in found.items():
        f *= p ** (e // 2)
        if e % 2:
            s *= p
    if c > 1:
        if c >= SAFE_COFACTOR:
            raise OutsideError("radicand with a large cofactor")
        r = isqrt(c)
        if r * r == c:
            f *= r
        else:
            s *= c
    return f, s


def large_part(s: int) -> int:
    """The part of a square-free s made of primes above 2^15."""
    if s < TRIAL_LIMIT:
        return 1
    found, c = split_small(s)
    return c * math.prod(p for p in found if p >= TRIAL_LIMIT)


def root_product(s1: int, s2: int) -> tuple[int, int]:
    """√s₁·√s₂ = g·√s for square-free s₁, s₂ (g = gcd), where sympy's root of s₁·s₂ is sure
    to find the same: its large primes are at most two (their product below 2^45)."""
    if s1 == 1 or s2 == 1:
        return 1, s1 * s2
    if large_part(s1) * large_part(s2) >= SAFE_COFACTOR:
        raise OutsideError("a product of roots with large prime factors")
    g = gcd(s1, s2)
    return g, (s1 // g) * (s2 // g)


def root_of_rational(q: Fraction) -> Surd:
    """√q for q ≥ 0 as sympy forms it: √(p/d) = √(p·d)/d, square factors taken out."""
    if q < 0:
        raise OutsideError("root of a negative number")
    if q == 0:
        return ZERO
    f, s = squarefree(q.numerator * q.denominator)
    return Surd({s: Fraction(f, q.denominator)})


class Surd:
    r"""r₀ + Σ qᵢ√sᵢ, exactly: ``terms`` maps each square-free sᵢ (1: the rational part) to qᵢ.

    The lecture's point P (question 8): I = 0.12 + 0.6·(1/√2) + 0.5, printed as sympy does.

    >>> I = Fraction(3, 25) + Fraction(3, 5) * root_of_rational(Fraction(1, 2)) + Fraction(1, 2)
    >>> str(I), I.latex(), I.float_of(), I > 1
    ('3*sqrt(2)/10 + 31/50', '\\frac{3 \\sqrt{2}}{10} + \\frac{31}{50}', 1.0442640687119285, True)
    """

    __slots__ = ("terms", "_str", "_latex", "_float", "_text6")

    def __init__(self, terms: dict[int, Fraction]):
        for q in terms.values():  # (a Fraction's own integers: its properties are calls)
            if q._numerator.bit_length() > MAX_BITS or q._denominator.bit_length() > MAX_BITS:
                raise OutsideError("numbers too large")
        self.terms = terms
        self._str = self._latex = self._float = self._text6 = None

    @staticmethod
    def rational(q) -> Surd:
        if type(q) is not Fraction:  # (a Fraction of a Fraction is a copy made for nothing)
            q = Fraction(q)
        return Surd({1: q} if q._numerator else {})

    # Structure ---------------------------------------------------------------------------
    @property
    def is_rational(self) -> bool:
        terms = self.terms  # no root among the keys: none, or the rational part's 1 alone
        return not terms or len(terms) == 1 and 1 in terms

    def rational_value(self) -> Fraction:
        return self.terms.get(1, Fraction(0))

    def is_monomial(self) -> bool:
        return len(self.terms) == 1

    # Arithmetic ---------------------------------------------------------------------------
    @staticmethod
    def of(x) -> Surd:
        if isinstance(x, Surd):
            return x
        if isinstance(x, int | Fraction):
            return Surd.rational(x)
        raise OutsideError(f"a {type(x).__name__} in exact arithmetic")

    @staticmethod
    def peer(x) -> Surd | None:
        """x as a Surd, or None for another kind of number (a sympy expression): then the
        operator returns NotImplemented and the other side (sympy, via ``_sympy_``) answers."""
        if isinstance(x, Surd):
            return x
        if isinstance(x, int | Fraction):
            return Surd.rational(x)
        return None

    def __add__(self, other):
        other = Surd.peer(other)
        if other is None:
            return NotImplemented
        out = dict(self.terms)
        for s, q in other.terms.items():
            v = out.get(s)
            if v is None:
                out[s] = q
            elif v := v + q:
                out[s] = v
            else:
                del out[s]
        return Surd(out)

    __radd__ = __add__

    @staticmethod
    def total(values) -> Surd:
        """Σ values in one pass: each square root's coefficients gathered once (a running
        ``+`` copies the whole sum at every term). The same number, so the same Surd.

        >>> half = root_of_rational(Fraction(1, 2))
        >>> str(Surd.total([half, Fraction(1, 3), half, Fraction(2, 3)]))
        '1 + sqrt(2)'
        """
        parts: dict[int, list[Fraction]] = {}
        for x in values:
            for s, q in Surd.of(x).terms.items():
                parts.setdefault(s, []).append(q)
        out = {}
        for s, qs in parts.items():
            q = fraction_total(qs)
            if q:
                out[s] = q
        return Surd(out)

    def __neg__(self):
        return Surd({s: -q for s, q in self.terms.items()})

    def __sub__(self, other):
        other = Surd.peer(other)
        return NotImplemented if other is None else self + (-other)

    def __rsub__(self, other):
        other = Surd.peer(other)
        return NotImplemented if other is None else other + (-self)

    def __mul__(self, other):
        other = Surd.peer(other)
        if other is None:
            return NotImplemented
        a, b = self.terms, other.terms
        if len(b) == 1 and 1 in b:  # times a nonzero rational: each term scaled, none cancels
            q = b[1]
            return Surd({s: x * q for s, x in a.items()})
        out: dict[int, Fraction] = {}
        for s1, q1 in a.items():
            for s2, q2 in b.items():
                g, s = root_product(s1, s2)
                v = q1 * q2 if g == 1 else q1 * q2 * g
                w = out.get(s)
                if w is None:
                    out[s] = v
                elif w := w + v:
                    out[s] = w
                else:
                    del out[s]
        return Surd(out)

    __rmul__ = __mul__

    def inverse(self) -> Surd:
        """1/x for a monomial q√s: √s/(q·s); a sum in a denominator is sympy's to print."""
        if not self.terms:
            raise ZeroDivisionError("division by an exact zero")
        if not self.is_monomial():
            raise OutsideError("a sum in a denominator")
        (s, q), = self.terms.items()
        return Surd({s: 1 / (q * s)})

    def __truediv__(self, other):
        other = Surd.peer(other)
        return NotImplemented if other is None else self * other.inverse()

    def __rtruediv__(self, other):
        other = Surd.peer(other)
        return NotImplemented if other is None else other * self.inverse()

    def __pow__(self, n):
        if not isinstance(n, int) or n < 0:
            raise OutsideError("a non-integer power")
        result, base = ONE, self
        while n:
            if n & 1:
                result = result * base
            n >>= 1
            if n:
                base = base * base
        return result

    def __eq__(self, other):
        if isinstance(other, Surd):
            return self.terms == other.terms
        if isinstance(other, int | Fraction):
            return self.terms == ({1: Fraction(other)} if other else {})
        return NotImplemented  # sympy compares through _sympy_

    def __hash__(self):
        return hash(frozenset(self.terms.items()))

    def __bool__(self):
        return bool(self.terms)

    def compare(self, other) -> int | None:
        other = Surd.peer(other)
        return None if other is None else (self - other).sign()

    def __lt__(self, other):
        c = self.compare(other)
        return NotImplemented if c is None else c < 0

    def __le__(self, other):
        c = self.compare(other)
        return NotImplemented if c is None else c <= 0

    def __gt__(self, other):
        c = self.compare(other)
        return NotImplemented if c is None else c > 0

    def __ge__(self, other):
        c = self.compare(other)
        return NotImplemented if c is None else c >= 0

    # Numerics ------------------------------------------------------------------------------
    def interval(self, bits: int) -> tuple[int, int]:
        """Integers lo ≤ x·2^bits ≤ hi, within a few units of each other."""
        lo = hi = 0
        for s, q in self.terms.items():
            a, b = abs(q.numerator), q.denominator
            if s == 1:
                t = a << bits
                tl, th = t // b, -((-t) // b)
            else:
                r = isqrt(a * a * s << (2 * bits))  # ⌊a√s·2^bits⌋
                tl, th = r // b, -(-(r + 1) // b)
            if q < 0:
                tl, th = -th, -tl
            lo += tl
            hi += th
        return lo, hi

    def sign(self) -> int:
        """The exact sign: zero is exact, and a nonzero value's interval excludes 0 in time."""
        if not self.terms:
            return 0
        if self.is_rational:
            q = self.terms[1]
            return (q > 0) - (q < 0)
        bits = 64
        while True:
            lo, hi = self.interval(bits)
            if lo > 0:
                return 1
            if hi < 0:
                return -1
            bits *= 2
            if bits > 1 << 16:
                raise OutsideError("a sign out of reach")

    def approx(self) -> float:
        """A float near x (for ordering terms as sympy does, with a tie margin)."""
        if self.is_rational:
            return float(self.rational_value())
        lo, hi = self.interval(80)
        return math.ldexp(lo + hi, -81)

    def rounded(self, prec: int) -> Fraction:
        """x rounded to ``prec`` significant bits, to nearest (ties to even), exactly."""
        if not self.terms:
            return Fraction(0)
        if self.is_rational:
            return round_fraction(self.terms[1], prec)
        bits = prec + 64
        while True:
            lo, hi = self.interval(bits)
            if lo > 0 or hi < 0:
                neg = hi < 0
                alo, ahi = (-hi, -lo) if neg else (lo, hi)
                if alo.bit_length() == ahi.bit_length():
                    shift = alo.bit_length() - prec  # M = round(|x|·2^(bits−shift)/2^bits)
                    if shift >= 2:
                        m_lo, m_hi = shifted_half_even(alo, shift), shifted_half_even(ahi, shift)
                        if m_lo == m_hi:  # x·2^(bits−shift) rounds to m: x ≈ m·2^(shift−bits)
                            e = shift - bits
                            v = Fraction(m_lo << e) if e >= 0 else Fraction(m_lo, 1 << -e)
                            return -v if neg else v
            bits *= 2
            if bits > 1 << 16:
                raise OutsideError("a rounding out of reach")

    def float_of(self) -> float:
        """The float64 that ``float(certified(x, 20))`` gives: x to 86 bits (mpmath at 25
        digits), then to 53 bits (both to nearest)."""
        if self._float is None:
            forms = self.shared()
            if forms[2] is None:
                if self.is_rational:
                    forms[2] = rational_float(self.rational_value())
                else:
                    forms[2] = mp_to_float(self.rounded(86))
            self._float = forms[2]
        return self._float

    def __float__(self):
        return self.float_of()

    def shared(self) -> list:
        """The forms of this number ([str, latex, float64, 6-digit text, the decimal beside
        it], each None until made), shared by every Surd of the same value: a class's variants
        have many numbers in common (0, 1/√2, a colour's channels), each formatted once. Kept
        for the last :data:`FORMS_KEPT` numbers."""
        key = frozenset([(s, q._numerator, q._denominator) for s, q in self.terms.items()])
        forms = FORMS.get(key)
        if forms is None:
            if len(FORMS) >= FORMS_KEPT:
                FORMS.clear()
            forms = FORMS[key] = [None, None, None, None, None]
        return forms

    # Printing ------------------------------------------------------------------------------
    # (The forms are the printers' (:mod:`phongcalc.printers.exact`, :mod:`phongcalc.printers.
    # numbers`); a Surd keeps each once made, for the derivation that shows it many times, and
    # equal Surds share them: :meth:`shared`.)
    def __str__(self):
        if self._str is None:
            forms = self.shared()
            if forms[0] is None:
                from phongcalc.printers.exact import exact_str

                forms[0] = exact_str(self)
            self._str = forms[0]
        return self._str

    def __repr__(self):
        return str(self)

    def latex(self) -> str:
        if self._latex is None:
            forms = self.shared()
            if forms[1] is None:
                from phongcalc.printers.exact import exact_latex

                forms[1] = exact_latex(self)
            self._latex = forms[1]
        return self._latex

    def certified_text(self) -> str:
        """:func:`phongcalc.printers.numbers.certified_text` (6 significant digits) of x."""
        if self._text6 is None:
            forms = self.shared()
            if forms[3] is None:
                from phongcalc.printers.numbers import surd_certified_text

                forms[3] = surd_certified_text(self)
            self._text6 = forms[3]
        return self._text6

    def beside(self) -> tuple[str, str, bool]:
        """:func:`phongcalc.printers.numbers.beside_exact` of x: the decimal shown beside its
        exact form (text, LaTeX, whether it is x itself), right in every digit."""
        forms = self.shared()
        if forms[4] is None:
            from phongcalc.printers.numbers import beside_exact

            if self.is_rational:
                forms[4] = beside_exact(self.rational_value(), None)
            else:
                def approx(bits):
                    v = self.rounded(bits)
                    return v, abs(v) / 2 ** (bits - 1)

                forms[4] = beside_exact(None, approx)
        return forms[4]

    def certified_value(self, digits: int) -> Fraction:
        """certified(x, digits).value: x at mpmath precision digits + 5, exactly."""
        return certified_value(self, digits)

    def _sympy_(self):
        """The same number in sympy (for code that hands an exact value to sympy)."""
        import sympy as sp

        expr = sp.Integer(0)
        for s, q in self.terms.items():
            expr += sp.Rational(q.numerator, q.denominator) * sp.sqrt(s)
        return sp.radsimp(sp.expand(expr))


ZERO = Surd({})
ONE = Surd({1: Fraction(1)})
FORMS: dict[frozenset, list] = {}  # a number's terms (as ints) → its forms (Surd.shared)
FORMS_KEPT = 1 << 15


def fraction_total(qs: list[Fraction]) -> Fraction:
    """Σ qs, halves summed first (a balanced tree): unrelated denominators make a running
    sum's denominator grow with every term, so its additions cost O(k) each, O(k²) in all;
    the tree's cost is that of its last few additions."""
    while len(qs) > 1:
        pairs = [a + b for a, b in zip(qs[::2], qs[1::2], strict=False)]
        if len(qs) % 2:
            pairs.append(qs[-1])
        qs = pairs
    return qs[0] if qs else Fraction(0)


def shifted_half_even(a: int, shift: int) -> int:
    """round(a / 2^shift), ties to even (shift ≥ 1), in integers: no Fraction made."""
    q, r, half = a >> shift, a & ((1 << shift) - 1), 1 << (shift - 1)
    return q + 1 if r > half or r == half and q & 1 else q


def round_bits(n: int, d: int, prec: int) -> tuple[int, int]:
    """n/d (n, d > 0) to ``prec`` significant bits, nearest, ties to even, as (m, e): the
    value m·2^e, m of ``prec`` bits (or 2^prec where it rounded up across a power of two).
    In integers: a Fraction's every operation would reduce by a gcd."""
    e = n.bit_length() - d.bit_length()  # 2^(e−1) < n/d < 2^(e+1)
    if (n << -e if e < 0 else n) < (d << e if e > 0 else d):
        e -= 1  # n/d in [2^e, 2^(e+1)): m = round(n/d·2^(prec−1−e))
    k = prec - 1 - e
    if k >= 0:
        q, r = divmod(n << k, d)
    else:
        d <<= -k
        q, r = divmod(n, d)
    r <<= 1
    if r > d or r == d and q & 1:
        q += 1
    return q, -k


def round_fraction(v: Fraction, prec: int) -> Fraction:
    """v to ``prec`` significant bits, nearest, ties to even (mpmath's rounding 'n')."""
    n, d = v.numerator, v.denominator
    if n == 0:
        return Fraction(0)
    m, e = round_bits(abs(n), d, prec)
    if n < 0:
        m = -m
    return Fraction(m << e) if e >= 0 else Fraction(m, 1 << -e)


def bits_to_float(m: int, e: int) -> float:
    """float() of an mpf m·2^e (m > 0): m rounded to 53 bits (nearest, ties to even, the
    context's rounding), then ldexp, as mpmath's to_float does."""
    if m.bit_length() > 53:
        m, k = round_bits(m, 1, 53)
        e += k
    try:
        return math.ldexp(m, e)
    except OverflowError:
        return math.inf


def mp_to_float(v: Fraction) -> float:
    """float() of an mpf of value v: its mantissa rounded to 53 bits (nearest, ties to even,
    the context's rounding), then ldexp, as mpmath's to_float does."""
    n, d = v.numerator, v.denominator
    if n == 0:
        return 0.0
    m, e = round_bits(abs(n), d, 53)
    x = bits_to_float(m, e)
    return -x if n < 0 else x


def rational_float(q: Fraction, prec: int = 86) -> float:
    """float(mpf(p)/q) for the rational p/q at ``prec`` bits (mpmath at 25 digits): p rounded
    to prec bits, divided by q rounded to prec bits, then to float64."""
    n, d = q.numerator, q.denominator
    if n == 0:
        return 0.0
    m, e = round_bits(abs(n), 1, prec)  # mpf(p)
    m, k = round_bits(m << e, d, prec) if e >= 0 else round_bits(m, d << -e, prec)
    x = bits_to_float(m, k)
    return -x if n < 0 else x


# certified(x, digits).value, as mpmath computes it ---------------------------------------------
def dps_to_prec(dps: int) -> int:
    return max(1, int(round((int(dps) + 1) * 3.3219280948873626)))


def certified_value(x: Surd, digits: int) -> Fraction:
    """certified(x, digits).value: x at mpmath precision digits + 5 (rationals as mpf(p)/q)."""
    prec = dps_to_prec(digits + 5)
    if x.is_rational:
        q = x.rational_value()
        if not q:
            return Fraction(0)
        return round_fraction(Fraction(round_fraction(Fraction(q.numerator), prec)) / q.denominator,
                              prec)
    return x.rounded(prec)
