"""Exact forms of the sympy-free exact values, printed as sympy 1.14 prints them.

A :class:`~phongcalc.model.surds.Surd` r₀ + Σ qᵢ√sᵢ (``terms``: square-free sᵢ ↦ Fraction qᵢ,
1 for the rational part) prints as sympy's ``str`` and ``latex`` of ``radsimp(expand(·))``
print the same number, character for character, so a point's exact answer reads the same
whichever path computed it: terms in sympy's order (ascending value, a positive number before
a negative product), ``(a√2 + b√3)/D`` grouping, signs. Where this printer is not sure to
order terms as sympy's floats would (a near-tie), it refuses (:class:`SympyOrderError`, a
ValueError) and the engine redoes the point in sympy. ``tests/test_surds.py`` holds the two
byte for byte equal.

No integer is printed with ``str`` unbounded: a Surd's coefficients have at most
``MAX_BITS`` (4000) bits, and :func:`integer_text` refuses wider ones (Python's 4,300-digit
limit on ``str(int)``).

References: sympy 1.14 ``Expr.as_ordered_terms``, ``radsimp``, ``StrPrinter``,
``LatexPrinter``.
"""

from __future__ import annotations

import math
from fractions import Fraction
from math import gcd, isqrt

MAX_INTEGER_BITS = 14000  # about 4,214 digits: below Python's limit of 4,300 for str(int)


class SympyOrderError(ValueError):
    """This printer is not sure to give sympy's form here: the caller asks sympy."""


def integer_text(n: int) -> str:
    """An integer's digits, refusing one beyond Python's str(int) limit.

    >>> integer_text(-120)
    '-120'
    """
    if n.bit_length() > MAX_INTEGER_BITS:
        raise SympyOrderError("an integer beyond 4,200 digits")
    return str(n)


def exact_str(x) -> str:
    """sympy's ``str`` of the value.

    >>> from phongcalc.model.surds import root_of_rational
    >>> x = Fraction(3, 5) * root_of_rational(Fraction(1, 2)) + Fraction(31, 50)
    >>> exact_str(x)
    '3*sqrt(2)/10 + 31/50'
    """
    return render(x, latex=False)


def exact_latex(x) -> str:
    """sympy's ``latex`` of the value."""
    return render(x, latex=True)


def approx(terms: dict[int, Fraction]) -> float:
    """A float near Σ qᵢ√sᵢ, for ordering terms as sympy does (with a tie margin)."""
    if all(s == 1 for s in terms):
        return float(sum(terms.values(), Fraction(0)))
    bits = 80
    lo = hi = 0
    for s, q in terms.items():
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
    return math.ldexp(lo + hi, -(bits + 1))


def ordered(items: list[tuple[float, object]]) -> list:
    """Items sorted by their float value, ascending (sympy's ``as_ordered_terms`` for numbers
    sorts by ``complex(term)``); a near-tie, where sympy's float may order otherwise, is
    refused."""
    items = sorted(items, key=lambda t: t[0])
    for (a, _), (b, _) in zip(items, items[1:], strict=False):
        if abs(b - a) <= 1e-12 * max(abs(a), abs(b)):  # sympy's floats: within ~1e-15
            raise SympyOrderError("terms too close to order as sympy does")
    return [x for _, x in items]


def rational_piece(q: Fraction, latex: bool) -> str:
    p, d = q.numerator, q.denominator
    if d == 1:
        return integer_text(p)
    p, d = integer_text(p), integer_text(d)  # (signs below: on the integers' texts)
    if latex:
        return ("- " if p.startswith("-") else "") + rf"\frac{{{p.lstrip('-')}}}{{{d}}}"
    return f"{p}/{d}"


def monomial_piece(q: Fraction, s: int, latex: bool) -> str:
    """q·√s as sympy's Mul prints it: ``3*sqrt(2)/10``, ``-sqrt(2)/2``, ``\\frac{\\sqrt{2}}{2}``."""
    a, d = integer_text(abs(q.numerator)), integer_text(q.denominator)
    if latex:
        root = rf"\sqrt{{{s}}}"
        num = root if a == "1" else f"{a} {root}"
        body = num if d == "1" else rf"\frac{{{num}}}{{{d}}}"
        return ("- " if q < 0 else "") + body
    root = f"sqrt({s})"
    num = root if a == "1" else f"{a}*{root}"
    return ("-" if q < 0 else "") + (num if d == "1" else f"{num}/{d}")


def add_pieces(pieces: list[tuple[str, bool]], latex: bool) -> str:
    """Terms joined as sympy's Add printers join them: each (text, negative)."""
    out = ""
    for i, (text, negative) in enumerate(pieces):
        if i == 0:
            out = text
            continue
        if negative:
            body = text[2:] if text.startswith("- ") else text[1:]  # drop "- " or "-"
            out += " - " + body
        else:
            out += " + " + text
    return out


def render(x, latex: bool) -> str:
    """sympy's str (or latex) of ``radsimp(expand(x))``.

    radsimp keeps the rational part r₀ apart and puts the irrational terms over their least
    common denominator D: ``r₀ + (c₁√s₁ + c₂√s₂)/D`` (an unevaluated Mul, printed as such),
    a single term ``q√s`` staying as it is. The terms of each sum are ordered by value,
    ascending, except sympy's special case of a positive number and a negative product, which
    keeps the number first (``31/50 - 3*sqrt(2)/10``).
    """
    r0 = x.rational_value()
    irr = [(s, q) for s, q in x.terms.items() if s != 1]
    if not irr:
        return rational_piece(r0, latex)
    if len(irr) == 1:
        (s, q), = irr
        mono = (monomial_piece(q, s, latex), q < 0)
        if not r0:
            return mono[0]
        rat = (rational_piece(r0, latex), r0 < 0)
        if r0 > 0 and q < 0:  # Add(Number, Mul(negative Number, ·)): the number first
            return add_pieces([rat, mono], latex)
        return add_pieces(
            ordered([(float(r0), rat), (approx({s: q}), mono)]), latex
        )
    D = 1
    for _, q in irr:
        D = D * q.denominator // gcd(D, q.denominator)
    numer = [(s, q * D) for s, q in irr]  # integer coefficients over D
    terms = [
        (approx({s: c}), (monomial_piece(c, s, latex), c < 0)) for s, c in numer
    ]
    if D == 1:  # r₀ + the terms: one flat sum, ordered by value
        if r0:
            terms.append((float(r0), (rational_piece(r0, latex), r0 < 0)))
        return add_pieces(ordered(terms), latex)
    inner = add_pieces(ordered(terms), latex)
    group = rf"\frac{{{inner}}}{{{D}}}" if latex else f"({inner})/{D}"
    if not r0:
        return group
    group_value = approx(dict(irr))
    return add_pieces(
        ordered([(float(r0), (rational_piece(r0, latex), r0 < 0)), (group_value, (group, False))]),
        latex,
    )
