"""The values of a derivation's steps: each number in its arithmetic's text, exact form and error.

A :class:`Value` is what a step shows of one number (its float64 decimals for programs, its text
and LaTeX in its precision, its exact form, its error against a reference); an :class:`Arg` a
number a step puts in, by name. :class:`Formatter` makes them from the native values of one
arithmetic; every digit is chosen by :mod:`phongcalc.printers.numbers`. The errors of shown
decimals (:func:`shown_error`) and the colour check of approximate precisions
(:func:`colour_warnings`) are computed here, well beyond float64.
"""

from __future__ import annotations

from contextlib import nullcontext
from fractions import Fraction
from math import isqrt
from typing import NamedTuple

from phongcalc.explain.errors import (
    error_digits,
    number_context,
    reference_mpf,
    resolved_error,
    settled_error,
    shown_error,
)
from phongcalc.lazy import lazy_module
from phongcalc.model.arith.exact import certified
from phongcalc.model.engine import Shading
from phongcalc.printers.numbers import (
    EXACT_TEXT_LIMIT,
    EXACT_WRITTEN_DIGITS,
    MP_SHOWN_DIGITS,
    ROOT_DIGITS,
    beside_exact,
    beside_join,
    decimal_digits,
    exact_decimal,
    exact_text,
    float64_text,
    float_text,
    fraction_shown,
    given_float,
    hex_colour,
    join,
    latex_number,
    mp_text,
    ratio_text,
    root_approx,
    root_decimal,
    root_text,
    shows_exactly,
)

np = lazy_module("numpy", globals(), "np")  # only the float backends' values need it


class Value(NamedTuple):
    """A step's value: float64 for programs, its text in its precision, and its exact form.

    Immutable (a named tuple: a float64 derivation of 10,000 lights makes 70,000 of them, and
    a frozen dataclass's field-by-field ``__init__`` cost a fifth of its time); a changed copy
    is ``value._replace(text=…)``."""

    decimal: float | tuple[float, ...]
    text: str
    latex: str
    exact: str | None = None
    exact_latex: str | None = None
    error: float | None = None  # |value − exact|, worst component, for approximate precisions
    kind: str = "scalar"  # "scalar" | "vector" | "colour"
    exact_code: str | tuple[str, ...] | None = None  # sympy syntax, one string per component
    rounded: bool = False  # the text is a rounded decimal of the value (shown with ≈)
    # Beside an exact form: its decimal with "= " (the decimal is the value) or "≈ " (right
    # in every digit shown), decided on the exact value, never on its float64.
    beside: str | None = None
    beside_latex: str | None = None
    # An exact form too long to write at all (an integer of it has more than
    # EXACT_WRITTEN_DIGITS digits): how many digits its integers hold; ``exact`` and
    # ``exact_code`` are then None.
    exact_digits: int | None = None


# A Value, Arg or Step made of all its fields at once, in order: ``record(Value, (…))`` is
# ``Value(…)`` without the named tuple's own ``__new__`` (a Python function filling in the
# defaults: 0.4 µs a record, 0.16 at once; a float64 point of 10,000 lights makes 170,000).
record = tuple.__new__


class Arg(NamedTuple):
    """A number a step puts in: its name (a JSON key), its symbol as shown, and its value
    (immutable, as :class:`Value`)."""

    name: str
    symbol: str
    value: Value


class Formatter:
    """Formats native values of one arithmetic, with errors against an optional reference."""

    def __init__(self, shading: Shading, reference: Shading | None):
        self.ar = shading.arith
        self.reference = reference
        self.dtype = getattr(self.ar, "dtype", None)
        self.ref_digits = getattr(reference.arith, "digits", None) if reference else None
        # The float64 point path (Python floats): its values take float64_value.
        self.float64_point = hasattr(self.ar, "texts")
        if self.float64_point:  # each value made at once, without value()'s dispatch
            self.value = self.float64_value
        self.digits, self.dps = error_digits(self.ref_digits)  # shown_error's, made once
        # A derivation shows the same givens (k_d, k_s, n, a light's I_L) at every light:
        # each made once, by identity (the object kept, so its id is not reused) ...
        self.givens: dict[int, tuple] = {}
        self.given_values: dict[tuple, Value] = {}  # ... and by their integers
        # Each number of them, and each root, by its integers (a cheap hash).
        self.parts: dict[tuple[int, int], tuple] = {}
        self.roots: dict[tuple[int, int], Value] = {}

    def float64_value(self, x, kind: str, ref=None) -> Value:
        """:meth:`value` on the float64 point path: Python floats, shown as their shortest
        decimals, each error against a reference (decimal, as a rule) by :func:`shown_error`."""
        if kind == "scalar":
            dec = float(x)
            text = float64_text(dec)
            texts = shown = (text,)
            latex = text if "e" not in text else latex_number(text)  # (no text has a space)
            refs = (ref,)
        else:
            dec = tuple(map(float, x))
            if kind == "colour" and grey(dec, ref):  # one channel's text and error are all 3's
                texts = (float64_text(dec[0]),) * 3
                shown, refs = texts[:1], (None if ref is None else ref[:1])
            else:
                texts = shown = tuple(map(float64_text, dec))
                refs = ref
            text = join(texts, kind)
            # LaTeX writes a float64 text as it is but for an exponent (no text has a space)
            latex = join(texts if "e" not in text else tuple(map(latex_number, texts)), kind,
                         True)
        if ref is None:
            error = None
        else:
            error = settled_error(shown, refs, self.dps, self.digits)
            if error is None:
                error = resolved_error(shown, refs, self.dps, self.digits)
        return record(Value, (dec, text, latex, None, None, error, kind, None, False, None, None,
                              None))

    def value(self, x, kind: str, ref=None) -> Value:
        """A native value of the arithmetic (a scalar, or a vector or colour of them) as a
        :class:`Value`, its error against ``ref`` where given (the float64 point path's
        values are :meth:`float64_value`'s)."""
        decimal = plain_floats(self.ar, x)
        error = None  # |value − reference|, for approximate precisions with a reference
        rounded = False
        beside = (None, None)
        parts = list(x) if kind != "scalar" else [x]
        digits_count = None  # the digits of an exact form too long to write (JSON)
        if self.ar.exact:
            fast = getattr(self.ar, "fast", False)  # phongcalc.model.surds: sympy's forms, no sympy
            counts = [exact_digits(p, fast) for p in parts]
            if max(c[1] for c in counts) > EXACT_WRITTEN_DIGITS:  # no str() of such an integer:
                exact = exact_latex = code = None  # the digits are counted, not written
                digits_count = sum(c[0] for c in counts)
            else:
                texts = [exact_text(p) for p in parts]
                exact = join(texts, kind)
                if fast:
                    latexes = [p.latex() for p in parts]
                else:
                    import sympy

                    latexes = [sympy.latex(p) for p in parts]
                exact_latex = join(latexes, kind, latex=True)
                code = tuple(str(p) for p in parts)
                code = code[0] if kind == "scalar" else code
            if exact is None or len(exact) > EXACT_TEXT_LIMIT:
                # Too long to show: its decimal, certified in each digit shown, as beside an
                # exact form (DIGITS significant digits, k − δ next to an integer).
                decimals = [exact_beside(p, fast) for p in parts]
                texts, latexes = [d[0] for d in decimals], [d[1] for d in decimals]
                rounded = True
            else:
                beside = beside_join([exact_beside(p, fast) for p in parts], kind)
        else:
            exact = exact_latex = code = None
            if self.dtype is not None:
                texts = [float_text(p, self.dtype) for p in np.ravel(np.asarray(x))]
            else:  # mpmath: MP_SHOWN_DIGITS at most; ≈ where the text is not the value itself
                shown_digits = min(self.ar.digits, MP_SHOWN_DIGITS)
                texts = [mp_text(self.ar, p, shown_digits) for p in parts]
                rounded = self.ar.digits > shown_digits and any(
                    mp_rounds(self.ar.mp, t, p, shown_digits)
                    for t, p in zip(texts, parts, strict=True))
            latexes = [latex_number(t) for t in texts]
            if ref is not None:
                refs = list(ref) if kind != "scalar" else [ref]
                error = shown_error(texts, refs, self.ref_digits)
        dec = decimal if kind != "scalar" else decimal[0]
        return Value(
            dec,
            join(texts, kind),
            join(latexes, kind, latex=True),
            exact,
            exact_latex,
            error,
            kind,
            code,
            rounded,
            *beside,
            exact_digits=digits_count,
        )

    def near_one(self, x, gap, ref) -> Value | None:
        """R̂·V̂ (or N̂·Ĥ) that rounded to 1 but was raised as (1 − gap)^n: shown ``1 − gap``,
        so the power's shown input is the one raised (None where the value shows as is)."""
        if self.ar.exact or gap is None or x != 1 or not gap > 0:
            return None
        value = self.value(x, "scalar", ref)
        gap_text = self.value(gap, "scalar").text
        text = f"1 − {gap_text}"
        error = None if ref is None else shown_error([text], [ref], self.ref_digits)
        return value._replace(text=text, latex=latex_number(text), error=error)

    def given(self, q, kind: str) -> Value:
        """A number of the problem itself (a fraction, or a triple of them), as given: made
        once for each object (an immutable Value, shared by the steps that show it)."""
        seen = self.givens.get(id(q))
        if seen is not None and seen[0] is q and seen[1] == kind:
            return seen[2]
        if kind == "scalar":
            key = (kind, q.numerator, q.denominator)
        elif len(q) == 3:  # a vector or a colour, as a rule: its integers without a generator
            a, b, c = q
            key = (kind, a.numerator, a.denominator, b.numerator, b.denominator, c.numerator,
                   c.denominator)
        else:
            key = (kind, *(n for p in q for n in (p.numerator, p.denominator)))
        value = self.given_values.get(key)
        if value is None:
            value = self.given_values[key] = self.given_value(q, kind)
        self.givens[id(q)] = (q, kind, value)
        return value

    def given_value(self, q, kind: str) -> Value:
        """:meth:`given`, computed."""
        parts = map(self.given_part, q) if kind != "scalar" else (self.given_part(q),)
        texts, latexes, codes, floats, shown, besides = zip(*parts, strict=True)  # by field
        text = join(texts, kind)
        latex = join(latexes, kind, latex=True)
        exact = text if self.ar.exact else None
        beside = beside_join(besides, kind) if exact else (None, None)
        scalar = kind == "scalar"
        # A float64 value given to a float64 derivation (a pixel's point and normal) is shown
        # as every float64 value: its shortest decimal that reads back as it.
        return Value(floats[0] if scalar else floats, text, latex, exact,
                     latex if exact else None, kind=kind,
                     exact_code=codes[0] if scalar else codes, rounded=not all(shown),
                     beside=beside[0], beside_latex=beside[1])

    def given_part(self, p) -> tuple:
        """(text, LaTeX, code, float64, shown as is, the decimal beside it in an exact
        derivation) of one given number, made once for each value."""
        key = (p.numerator, p.denominator)
        part = self.parts.get(key)
        if part is None:
            text, exactly = fraction_shown(p)  # (fraction_text, shows_exactly) at once
            code = ratio_text(p)
            small = self.small_ratio(p, exactly)
            if small:
                text = code
            part = self.parts[key] = (
                text,
                latex_number(text),
                code,
                given_float(p),
                exactly or small or (self.ar.name == "float64" and is_float64(p)),
                beside_exact(p, None) if self.ar.exact else None,
            )
        return part

    def small_ratio(self, q: Fraction, exactly: bool | None = None) -> bool:
        """Whether an exact derivation shows q as p/q: a short ratio with no short decimal
        (1/3, the centroid's; a float64's binary fraction is no short ratio); ``exactly``:
        :func:`shows_exactly` of q, where known."""
        return (self.ar.exact and not (shows_exactly(q) if exactly is None else exactly)
                and q.denominator < 10**6 and abs(q.numerator) < 10**12)

    def norm(self, v) -> Value:
        """‖v‖ = √(v·v) of a vector of the problem (v·v in integers: :func:`squared_norm`)."""
        return self.root(squared_norm(v))

    def root(self, q: Fraction) -> Value:
        """√q, a length given by the problem: ‖N‖ = √(N·N) (made once for each q)."""
        num, den = q.numerator, q.denominator
        value = self.roots.get((num, den))
        if value is None:
            value = self.roots[num, den] = self.root_value(q, num, den)
        return value

    def root_value(self, q: Fraction, num: int, den: int) -> Value:
        """:meth:`root`, computed."""
        shown = root_text(q)  # q (or √q) shows exactly: √q as such
        inside = None if shown else exact_decimal(q, ROOT_DIGITS)
        if shown:
            text, latex = shown
            rounded = False
        elif self.small_ratio(q, False):  # √(226/9): the ratio under the root, exactly
            text, latex = f"√({ratio_text(q)})", rf"\sqrt{{{num}/{den}}}"
            rounded = False
        elif inside is not None:  # q a terminating decimal, short enough to show: √q exactly
            text, latex = f"√{inside}", rf"\sqrt{{{inside}}}"
            rounded = False
        else:  # q itself would show rounded (a float64 point's N·N): √q's certified decimal
            text = latex = beside_exact(None, root_approx(q), 15)[0]
            rounded = True
        exact = text if self.ar.exact and not rounded else None
        beside = (None, None)
        if exact:
            a, b = isqrt(num), isqrt(den)
            r = Fraction(a, b) if a * a == num and b * b == den else None
            beside = beside_join([beside_exact(r, root_approx(q))], "scalar")
        return Value(root_decimal(q), text, latex_number(latex), exact,
                     latex if exact else None, exact_code=f"sqrt({ratio_text(q)})",
                     rounded=rounded, beside=beside[0], beside_latex=beside[1])


def grey(channels: tuple[float, ...], refs) -> bool:
    """Whether a float64 colour is a grey: its three channels the same float and their
    references (None, or three) the same number of one kind. Then its three texts are one
    text and its error one channel's (the worst of three equal distances): a grey light on a
    grey material, the lecture's usual light, is formatted and measured once, not three times
    (tests/test_numbers_shown.py holds grey lights' errors to the oracle's distances)."""
    a, b, c = channels
    if not a == b == c:  # (a NaN is no grey)
        return False
    if refs is None:
        return True
    r, s, t = refs
    return type(r) is type(s) is type(t) and r == s == t


def squared_norm(v) -> Fraction:
    """v·v of a vector of fractions (or integers), exactly, in integers: the sum of
    (p/q)² over a common denominator (five Fraction operations cost five times as much).

    >>> squared_norm((Fraction(3, 10), Fraction(-2, 5), 1))
    Fraction(5, 4)
    """
    x, y, z = v
    a, b = x.numerator, x.denominator
    c, d = y.numerator, y.denominator
    e, f = z.numerator, z.denominator
    bb, dd, ff = b * b, d * d, f * f
    return Fraction(a * a * dd * ff + c * c * bb * ff + e * e * bb * dd, bb * dd * ff)


def mp_rounds(mp, text: str, x, digits: int) -> bool:
    """Whether an mp value's text of at most ``digits`` digits is not the value itself (all
    ``digits`` of them shown: taken as rounded, which ≈ says truly either way)."""
    if text.lstrip("-").isdigit():  # 0, 1, -1: no decimal to read (a few digits: text is
        return x != int(text)  # bounded by ``digits``)
    shown = sum(ch.isdigit() for ch in text.split("e")[0].lstrip("-0."))
    return shown >= digits or mp.mpf(text) != x


def is_float64(q: Fraction) -> bool:
    """Whether q is a float64 value (which its shortest round-trip decimal stands for)."""
    return q == 0 or (1e-300 < abs(q) < 1e300 and Fraction(float(q)) == q)


def exact_digits(p, fast: bool) -> tuple[int, int]:
    """(all, widest): the decimal digits of the integers of an exact value's form, in all and
    of the widest one, counted without writing them (``str`` of an int stops at 4,300 digits)."""
    if fast:
        from phongcalc.model.surds import Surd

        ints = [n for s, q in Surd.of(p).terms.items() for n in (q.numerator, q.denominator, s)]
    else:
        import sympy

        ints = [n for a in p.atoms(sympy.Rational) for n in (a.p, a.q)]
    counts = [decimal_digits(n) for n in ints] or [1]
    return sum(counts), max(counts)


def exact_beside(p, fast: bool) -> tuple[str, str, bool]:
    """:func:`~phongcalc.printers.numbers.beside_exact` of one exact value (a Surd or sympy
    number)."""
    if fast:  # a Surd's, made once for each number (Surd.shared)
        from phongcalc.model.surds import Surd

        return Surd.of(p).beside()
    if getattr(p, "is_Rational", False):
        return beside_exact(Fraction(int(p.p), int(p.q)), None)

    def approx(bits):
        digits = bits * 3 // 10
        c = certified(p, digits)
        sign, man, exp, _ = c.value._mpf_
        v = (-1) ** sign * Fraction(int(man)) * Fraction(2) ** int(exp)
        return v, abs(v) / 10 ** (digits - 1) if c.ok else Fraction(0)

    return beside_exact(None, approx)


def digits_notes(shading: Shading) -> tuple[str, ...]:
    """The note, said once, that an mp:D derivation shows fewer digits than it computes with."""
    ar = shading.arith
    if ar.exact or getattr(ar, "mp", None) is None or ar.digits <= MP_SHOWN_DIGITS:
        return ()
    return (
        f"{ar.name} computes with {ar.digits} significant digits; each value is shown to "
        f"{MP_SHOWN_DIGITS} of them (≈ where that rounds it), and an error stated is that of "
        "the digits shown.",
    )


def plain_floats(ar, x) -> tuple[float, ...]:
    """A value of backend ``ar`` as a flat tuple of Python floats (its float64 decimals)."""
    if hasattr(ar, "floats"):  # sympy, mpmath and the float64 point path: no numpy
        f = ar.floats(x)
        return tuple(f) if isinstance(f, tuple) else (f,)
    return tuple(float(v) for v in np.ravel(ar.to_float(x)))


def colour_warnings(shading: Shading, reference: Shading | None) -> tuple[str, ...]:
    """A warning where an approximate precision's displayed colour (8 bits a channel) is not
    the reference's: its error may be small beside the value, but the colour shown is wrong."""
    if reference is None or shading.arith.exact:
        return ()
    from decimal import localcontext

    mine_values = plain_floats(shading.arith, shading.I)
    ref = reference.I if isinstance(reference.I, tuple) else tuple(reference.I)
    ctx, decimal_context = number_context(ref, 40)

    def eight_bit(values) -> tuple[int, ...]:
        out = []
        for x in values:
            v = min(ctx.mpf(1), max(ctx.mpf(0), reference_mpf(ctx, x)))
            out.append(int(ctx.nint(255 * v)))  # as the swatch and hex code round
        return tuple(out)

    with localcontext(decimal_context) if decimal_context else nullcontext():
        mine, true = eight_bit(mine_values), eight_bit(ref)
    if mine == true:
        return ()
    code, right = "#" + hex_colour(mine), "#" + hex_colour(true)
    ref_name = reference.precision  # a precision known to give the true colour: the reference's
    enough = "exact" if reference.arith.exact else (
        f"exact or {ref_name} (the reference's precision, which shows the true colour)")
    return (
        f"{shading.precision}: the displayed colour {code} {list(mine)} is not the true one, "
        f"{right} {list(true)} (from a reference at {ref_name}): this precision's rounding "
        f"changes the colour shown; choose {enough}.",
    )
