"""Derivation steps as data: one record per step of the one computation (:func:`shade`).

:func:`derive` only reads a :class:`~phongcalc.model.engine.Shading`; it computes nothing of the
model,
so an explanation cannot disagree with its answer. Renderers (:mod:`phongcalc.printers.render`)
turn the
same steps into text, Markdown, LaTeX or JSON.
"""

from __future__ import annotations

from contextlib import nullcontext
from dataclasses import dataclass, field, replace
from fractions import Fraction
from functools import cached_property
from math import isqrt

from phongcalc.errors import PrecisionError
from phongcalc.lazy import lazy_module
from phongcalc.model.arith.exact import certified
from phongcalc.model.engine import LightShading, Shading
from phongcalc.model.plan import CHANNELS
from phongcalc.printers.numbers import (
    EXACT_TEXT_LIMIT,
    ROOT_DIGITS,
    beside_exact,
    beside_join,
    certified_text,
    exact_decimal,
    exact_text,
    float_text,
    fraction_text,
    given_float,
    join,
    latex_number,
    root_approx,
    root_decimal,
    root_text,
    shows_exactly,
    tidy,
)
from phongcalc.problem import dot

np = lazy_module("numpy", globals(), "np")  # only the float backends' values need it


@dataclass(frozen=True)
class Value:
    """A step's value: float64 for programs, its text in its precision, and its exact form."""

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


@dataclass(frozen=True)
class Step:
    """One step: what it does in words, its formula, the numbers put in, and its value."""

    key: str  # the JSON name of the value: "N_hat", "N_dot_L", "I", ...
    title: str
    formula: str
    formula_latex: str
    inputs: str = ""
    inputs_latex: str = ""
    value: Value | None = None  # None for a skipped step
    notes: tuple[str, ...] = ()
    light: int | None = None  # index of the light this step belongs to
    skipped: str | None = None  # why the step was not computed
    args: tuple[Arg, ...] = ()  # the numbers put in, by name: the value follows from them


@dataclass(frozen=True)
class Derivation:
    """A solved problem: the plan, the steps and the outcome, ready for any renderer."""

    file: str
    title: str
    model: str
    precision: str
    steps: tuple[Step, ...]
    plan: tuple[str, ...]
    effects: tuple[str, ...]
    skipped: dict[str, str]
    source: str | None = None
    reading: str | None = None
    warnings: tuple[str, ...] = ()
    checks: dict[str, bool] = field(default_factory=dict)
    expected: dict[str, tuple[float, ...]] = field(default_factory=dict)

    def value(self, key: str, light: int | None = None) -> Value | None:
        """The value of the first step ``key`` (of light ``light``), or None."""
        return self.first_values.get((key, light))

    @cached_property
    def first_values(self) -> dict:
        """(key, light) → the value of its first step: a lookup per value(), not a search of
        every step (which made the JSON of 10,000 lights quadratic)."""
        first: dict = {}
        for step in self.steps:
            if step.value is not None:
                first.setdefault((step.key, step.light), step.value)
        return first

    # Jupyter and print(): the same printers as the command line.
    def _repr_markdown_(self) -> str:
        from phongcalc.printers.render import render_markdown

        return render_markdown([self])

    def _repr_latex_(self) -> str:
        from phongcalc.printers.render import latex_fragment

        return latex_fragment(self)

    def __str__(self) -> str:
        from phongcalc.printers.render import plain_text

        return plain_text([self])


@dataclass(frozen=True)
class Arg:
    """A number a step puts in: its name (a JSON key), its symbol as shown, and its value."""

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

    def value(self, x, kind: str, ref=None) -> Value:
        decimal = plain_floats(self.ar, x)
        error = None  # |value − reference|, for approximate precisions with a reference
        rounded = False
        beside = (None, None)
        parts = list(x) if kind != "scalar" else [x]
        if self.ar.exact:
            fast = getattr(self.ar, "fast", False)  # phongcalc.model.surds: sympy's forms, no sympy
            try:
                texts = [exact_text(p) for p in parts]
            except ValueError:  # an integer beyond Python's 4300-digit str limit
                raise PrecisionError(
                    "exact: a value has more than 4300 digits, beyond a readable derivation; "
                    "choose --precision mp:50 or float64."
                ) from None
            if fast:
                latexes = [p.latex() for p in parts]
            else:
                import sympy

                latexes = [sympy.latex(p) for p in parts]
            exact, exact_latex = join(texts, kind), join(latexes, kind, latex=True)
            if len(exact) > EXACT_TEXT_LIMIT:  # the decimals, right in each shown digit
                texts = [tidy(p.certified_text() if fast else certified_text(p, 6)) for p in parts]
                latexes = [latex_number(t) for t in texts]
                rounded = True
            code = tuple(str(p) for p in parts)
            code = code[0] if kind == "scalar" else code
            if not rounded:
                beside = beside_join([exact_beside(p, fast) for p in parts], kind)
        else:
            exact = exact_latex = code = None
            if hasattr(self.ar, "texts"):  # the float64 point path formats its own floats
                texts = self.ar.texts(x)
            elif self.dtype is not None:
                texts = [float_text(p, self.dtype) for p in np.ravel(np.asarray(x))]
            else:
                shown_digits = min(self.ar.digits, 20)
                texts = [self.mp_text(p, shown_digits) for p in parts]
                rounded = self.ar.digits > shown_digits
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
        return replace(value, text=text, latex=latex_number(text), error=error)

    def mp_text(self, x, digits: int) -> str:
        """An mpmath value to ``digits`` digits, or to those its certificate vouches for.

        A certified reference (:func:`phongcalc.model.engine.reference_shading`) is right to a
        relative ``tol`` above ``floor`` and to ``tol·floor`` absolutely below it: there it
        shows only the digits that bound leaves right, and 0 when it is below the bound
        (an exact 0 the arithmetic reaches as a rounding residue)."""
        certificate = getattr(self.ar, "certificate", None)
        if certificate is not None:
            mp = self.ar.mp
            tol, floor = certificate
            bound = tol * floor
            if abs(x) <= bound:
                return "0"
            if abs(x) < floor:
                digits = min(digits, int(mp.floor(mp.log10(abs(x) / bound))))
                if digits < 1:
                    return "0"
        return tidy(self.ar.mp.nstr(x, digits))

    def given(self, q, kind: str) -> Value:
        """A number of the problem itself (a fraction, or a triple of them), as given."""
        parts = list(q) if kind != "scalar" else [q]
        texts = [fraction_text(p) for p in parts]
        code = tuple(str(p) for p in parts)
        dec = tuple(given_float(p) for p in parts) if kind != "scalar" else given_float(q)
        text = join(texts, kind)
        exact = text if self.ar.exact else None
        beside = (
            beside_join([beside_exact(p, None) for p in parts], kind) if exact else (None, None)
        )
        return Value(
            dec,
            text,
            join([latex_number(t) for t in texts], kind, latex=True),
            exact,
            join([latex_number(t) for t in texts], kind, latex=True) if exact else None,
            kind=kind,
            exact_code=code[0] if kind == "scalar" else code,
            rounded=not all(shows_exactly(p) for p in parts),
            beside=beside[0],
            beside_latex=beside[1],
        )

    def root(self, q: Fraction) -> Value:
        """√q, a length given by the problem: ‖N‖ = √(N·N)."""
        num, den = q.numerator, q.denominator
        square = isqrt(num) ** 2 == num and isqrt(den) ** 2 == den
        inside = None if square or shows_exactly(q) else exact_decimal(q, ROOT_DIGITS)
        if square or shows_exactly(q):  # q shows exactly: √q as such
            text, latex = root_text(q)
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
            r = Fraction(isqrt(num), isqrt(den)) if square else None
            beside = beside_join([beside_exact(r, root_approx(q))], "scalar")
        return Value(
            root_decimal(q),
            text,
            latex_number(latex),
            exact,
            latex if exact else None,
            exact_code=f"sqrt({q})",
            rounded=rounded,
            beside=beside[0],
            beside_latex=beside[1],
        )


def reference_mpf(ctx, x):
    """A reference value (mpmath, Decimal, Surd, sympy, Fraction or float) in context ``ctx``."""
    from decimal import Decimal

    if isinstance(x, Fraction | int):
        x = Fraction(x)
        return ctx.mpf(x.numerator) / x.denominator
    if isinstance(x, Decimal):
        return ctx.mpf(str(x))
    if isinstance(x, float) or hasattr(x, "_mpf_"):
        return ctx.mpf(x)
    if hasattr(x, "rounded"):  # a Surd: exact, rounded here to the context's precision
        q = x.rounded(ctx.prec + 10)
        return ctx.mpf(q.numerator) / q.denominator
    if getattr(x, "is_Rational", False):
        return ctx.mpf(int(x.p)) / int(x.q)
    return ctx.mpf(certified(x, ctx.dps).value)


def shown_mpf(ctx, text: str):
    """The number a shown decimal reads as: ``0.9271726499455306``, ``1e-08``, ``1 − 5e-17``."""
    parts = text.split(" ")
    if len(parts) == 3:
        k, sign, delta = parts
        return ctx.mpf(k) - ctx.mpf(delta) if sign == "−" else ctx.mpf(k) + ctx.mpf(delta)
    return ctx.mpf(text)


def round_up(ctx, x) -> float:
    """x rounded up to 2 significant digits, as a float: the error shown is never too small."""
    if x <= 0:
        return 0.0
    e = int(ctx.floor(ctx.log10(x))) - 1
    m = int(ctx.ceil(x / ctx.mpf(10) ** e))
    up = float(ctx.mpf(m) * ctx.mpf(10) ** e)
    return up if up > 0 else 5e-324  # below float64's range: its least value bounds it


class DecimalContext:
    """The few operations of an mpmath context that :func:`shown_error` and
    :func:`colour_warnings` use, in the standard library's decimal: the float64 point path's
    references are Decimals and fractions, and that path loads no mpmath (test_imports)."""

    def __init__(self, dps: int):
        import decimal

        self.decimal = decimal
        self.dps, self.prec = dps, 4 * dps  # prec: bits, as mpmath's (a Surd's rounding)
        self.context = decimal.Context(prec=dps, Emin=-(10**9), Emax=10**9)

    def mpf(self, x):
        return self.context.create_decimal(x)

    def log10(self, x):
        return x.log10(self.context)

    def floor(self, x):
        return x.to_integral_value(self.decimal.ROUND_FLOOR, self.context)

    def ceil(self, x):
        return x.to_integral_value(self.decimal.ROUND_CEILING, self.context)

    def nint(self, x):
        return x.to_integral_value(self.decimal.ROUND_HALF_EVEN, self.context)


def plain_reference(r) -> bool:
    """Whether decimal holds reference ``r`` as well as mpmath (no mpmath or sympy value)."""
    from decimal import Decimal

    return isinstance(r, Fraction | int | float | Decimal) or hasattr(r, "rounded")


def number_context(refs, dps: int):
    """(context, the decimal context to compute in or None): decimal where every reference is
    plain (:func:`plain_reference`), else mpmath, at ``dps`` digits."""
    if all(map(plain_reference, refs)):
        ctx = DecimalContext(dps)
        return ctx, ctx.context
    import mpmath

    ctx = mpmath.MPContext()
    ctx.dps = dps
    return ctx, None


def shown_error(texts: list[str], refs, ref_digits: int | None = None) -> float:
    """The largest distance of a shown decimal from its reference value, computed well beyond
    float64 (mpmath, or decimal for plain references), rounded up to 2 significant digits
    (docs/accuracy.md). A reference computed with ``ref_digits`` working digits counts as
    exact to 10^−(ref_digits − 10) relative: a distance within that is no error the reference
    can tell (0), and a distance is rounded up from the least it can be at that resolution
    (0.120000005 vs 0.12: 5e-09).

    >>> shown_error(["0.120000005"], [Fraction(3, 25)]), shown_error(["0.8"], [Fraction(4, 5)])
    (5e-09, 0.0)
    """
    from decimal import localcontext

    digits = ref_digits or 30
    ctx, decimal_context = number_context(refs, min(max(60, digits + 20), 3000))
    with localcontext(decimal_context) if decimal_context else nullcontext():
        relative = ctx.mpf(10) ** -max(0, digits - 10)
        worst = ctx.mpf(0)
        for text, r in zip(texts, refs, strict=True):
            v = reference_mpf(ctx, r)
            err = abs(v) * relative
            distance = abs(shown_mpf(ctx, text) - v)
            if distance > err:  # rounded up above the reference's resolution, not for it
                worst = max(worst, distance - err)
        return round_up(ctx, worst)


def exact_beside(p, fast: bool) -> tuple[str, str, bool]:
    """:func:`~phongcalc.printers.numbers.beside_exact` of one exact value (a Surd or sympy
    number)."""
    if fast:
        from phongcalc.model.surds import Surd

        x = Surd.of(p)
        if x.is_rational:
            return beside_exact(x.rational_value(), None)

        def approx(bits):
            v = x.rounded(bits)
            return v, abs(v) / 2 ** (bits - 1)

        return beside_exact(None, approx)
    if getattr(p, "is_Rational", False):
        return beside_exact(Fraction(int(p.p), int(p.q)), None)

    def approx(bits):
        digits = bits * 3 // 10
        c = certified(p, digits)
        sign, man, exp, _ = c.value._mpf_
        v = (-1) ** sign * Fraction(int(man)) * Fraction(2) ** int(exp)
        return v, abs(v) / 10 ** (digits - 1) if c.ok else Fraction(0)

    return beside_exact(None, approx)


def plain_floats(ar, x) -> tuple[float, ...]:
    """A value of backend ``ar`` as a flat tuple of Python floats (its float64 decimals)."""
    if hasattr(ar, "floats"):  # sympy, mpmath and the float64 point path: no numpy
        f = ar.floats(x)
        return tuple(f) if isinstance(f, tuple) else (f,)
    return tuple(float(v) for v in np.ravel(ar.to_float(x)))



# The derivation ---------------------------------------------------------------------------------
class Builder:
    """Collects the steps: each with its inputs as data and the formula filled with them."""

    def __init__(self, shading: Shading, reference: Shading | None):
        self.shading, self.reference = shading, reference
        self.fmt = Formatter(shading, reference)
        self.steps: list[Step] = []
        self.latest: dict = {}  # (key, light) → the value of its latest step: value() in O(1)

    def add(self, key, title, formula, formula_latex, x, kind, ref_x=None, args=(), fill="",
            fill_latex=None, notes=(), light=None) -> Value:
        """A computed step; ``fill`` is the formula with ``{name}`` for each of ``args``."""
        value = x if isinstance(x, Value) else self.fmt.value(x, kind, ref_x)
        # An input shown rounded says so where it is put in: ⟨1, 0, 1⟩ / ≈1.41421356237310
        texts = {a.name: ("≈" if a.value.rounded else "") + a.value.text for a in args}
        latexes = {a.name: (r"\approx " if a.value.rounded else "") + a.value.latex for a in args}
        inputs = fill.format(**texts) if fill else ""
        inputs_latex = (fill_latex or fill).format(**latexes) if fill else ""
        self.steps.append(
            Step(key, title, formula, formula_latex, inputs, inputs_latex, value, tuple(notes),
                 light, args=tuple(args))
        )
        if value is not None:
            self.latest[key, light] = value
        return value

    def skip(self, key, title, formula, formula_latex, why, light=None):
        self.steps.append(Step(key, title, formula, formula_latex, light=light, skipped=why))

    def value(self, key: str, light: int | None = None) -> Value:
        """The value of the latest step ``key`` (of light ``light``): a lookup, not a search of
        every step so far (which made 10,000 lights quadratic)."""
        try:
            return self.latest[key, light]
        except KeyError:
            raise KeyError(key) from None


def derive(shading: Shading, reference: Shading | None = None) -> Derivation:
    """The steps of ``shading``, in the order the lecture takes them.

    ``reference`` (an exact or high-precision shading of the same problem) adds each value's
    error for an approximate precision. Every step keeps the numbers it puts in
    (:attr:`Step.args`), so its value can be recomputed from what it shows.

    >>> from phongcalc.input.toml import load_problem
    >>> from phongcalc.model.engine import shade
    >>> d = derive(shade(load_problem("problems/q08-point-p.toml")))
    >>> d.value("N_dot_L", light=0).exact, d.value("I_unclamped").exact
    ('√2/2', '[3√2/10 + 31/50, 3√2/10 + 31/50, 0]')
    >>> [a.name for a in d.steps[5].args]
    ['I_L', 'k_d', 'N_dot_L']
    """
    p, plan = shading.problem, shading.plan
    b = Builder(shading, reference)
    fmt, ref = b.fmt, reference

    b.add(
        "N_hat",
        "Normalize the surface normal",
        "N̂ = N / ‖N‖",
        r"\hat{N} = N / \lVert N \rVert",
        shading.N_hat,
        "vector",
        ref and ref.N_hat,
        (Arg("N", "N", fmt.given(p.N, "vector")), Arg("norm_N", "‖N‖", fmt.root(dot(p.N, p.N)))),
        "{N} / {norm_N}",
    )
    if shading.V_hat is not None:
        b.add(
            "V_hat",
            "Normalize the direction toward the eye",
            "V̂ = V / ‖V‖",
            r"\hat{V} = V / \lVert V \rVert",
            shading.V_hat,
            "vector",
            ref and ref.V_hat,
            (
                Arg("V", "V", fmt.given(p.V, "vector")),
                Arg("norm_V", "‖V‖", fmt.root(dot(p.V, p.V))),
            ),
            "{V} / {norm_V}",
        )
    if plan.ambient:
        b.add(
            "ambient",
            "Ambient term",
            "I_a·k_a",
            r"I_a k_a",
            shading.ambient,
            "colour",
            ref and ref.ambient,
            (Arg("I_a", "I_a", fmt.given(p.I_a, "colour")),
             Arg("k_a", "k_a", fmt.given(p.k_a, "colour"))),
            "{I_a} ⊙ {k_a}",
            r"{I_a} \odot {k_a}",
        )
    else:
        b.skip("ambient", "Ambient term", "I_a·k_a", r"I_a k_a", plan.skipped["ambient"])

    for i, rec in enumerate(shading.lights):
        light_steps(b, shading, rec, ref.lights[i] if ref else None)

    terms = []
    if plan.ambient:
        terms.append(Arg("ambient", "I_a·k_a", b.value("ambient")))
    for st in list(b.steps):
        if st.key in ("diffuse", "specular") and st.value is not None:
            terms.append(Arg(f"{st.key}_{st.light + 1}", f"{st.key} {st.light + 1}", st.value))
    b.add(
        "I_unclamped",
        "Sum the terms",
        "I = ambient + Σ diffuse + Σ specular",
        r"I = I_a k_a + \sum_L \left( \text{diffuse} + \text{specular} \right)",
        shading.I_unclamped,
        "colour",
        ref and ref.I_unclamped,
        tuple(terms),
        " + ".join("{" + a.name + "}" for a in terms) or "0",
    )
    decimal = plain_floats(shading.arith, shading.I_unclamped)
    clamped = [CHANNELS[c] for c in range(3) if decimal[c] > 1]
    notes = (
        [f"The clamp changed {channels_phrase(clamped)}: a display shows at most 1."]
        if clamped
        else ["No channel exceeds 1: the clamp changes nothing."]
    )
    b.add(
        "I",
        "Clamp to [0, 1] for display",
        "I = min(1, I)",
        r"I = \min(1, I)",
        shading.I,
        "colour",
        ref and ref.I,
        (Arg("I_unclamped", "I", b.value("I_unclamped")),),
        "min(1, {I_unclamped})",
        r"\min(1, {I_unclamped})",
        notes=notes,
    )

    checks, expected = {}, {}
    if p.expected is not None:
        tol = float(p.expected.tolerance)
        for key in ("I", "I_unclamped"):
            want = getattr(p.expected, key)
            if want is not None:
                got = plain_floats(shading.arith, getattr(shading, key))
                expected[key] = tuple(float(x) for x in want)
                pairs = zip(got, expected[key], strict=True)
                checks[key] = all(abs(g - w) <= tol for g, w in pairs)
    return Derivation(
        file=p.path,
        title=p.title,
        model=p.model,
        precision=shading.precision,
        steps=tuple(b.steps),
        plan=plan.sentences,
        effects=plan.effects,
        skipped=dict(plan.skipped),
        source=p.source,
        reading=p.reading,
        warnings=p.warnings + colour_warnings(shading, reference),
        checks=checks,
        expected=expected,
    )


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
    code = "#" + "".join(f"{c:02x}" for c in mine)
    right = "#" + "".join(f"{c:02x}" for c in true)
    return (
        f"{shading.precision}: the displayed colour {code} {list(mine)} is not the true one, "
        f"{right} {list(true)} (from the reference): this precision's rounding changes the "
        "colour shown; choose exact or mp:50.",
    )


def channels_phrase(names: list[str]) -> str:
    """``channel r`` or ``channels r and g``."""
    if len(names) == 1:
        return f"channel {names[0]}"
    return "channels " + ", ".join(names[:-1]) + " and " + names[-1]


def light_steps(b: Builder, shading: Shading, rec: LightShading, ref: LightShading | None):
    p, fmt = shading.problem, b.fmt
    lp, i = rec.plan, rec.index
    light = p.lights[i]
    tag = f" (light {i + 1})" if len(p.lights) > 1 else ""
    if not lp.included:
        b.skip("light", f"Light {i + 1}", "—", "—", lp.reason, light=i)
        return
    L = p.light_vector(light)
    if light.position is not None:
        # L = position − P is exact whatever the precision: both are numbers of the problem.
        b.add(
            "L",
            f"Direction toward the light{tag}",
            "L = position − P",
            r"L = \text{position} - P",
            fmt.given(L, "vector"),
            "vector",
            args=(Arg("position", "position", fmt.given(light.position, "vector")),
                  Arg("P", "P", fmt.given(p.P, "vector"))),
            fill="{position} − {P}",
            fill_latex="{position} - {P}",
            light=i,
        )
    L_given = b.value("L", i) if light.position is not None else fmt.given(L, "vector")
    L_hat = b.add(
        "L_hat",
        f"Normalize the direction toward the light{tag}",
        "L̂ = L / ‖L‖",
        r"\hat{L} = L / \lVert L \rVert",
        rec.L_hat,
        "vector",
        ref and ref.L_hat,
        (Arg("L", "L", L_given), Arg("norm_L", "‖L‖", fmt.root(dot(L, L)))),
        "{L} / {norm_L}",
        light=i,
    )
    notes = []
    sign = lp.facts.N_dot_L_sign if lp.facts else None
    if sign is not None and sign <= 0:
        where = "grazes the surface" if sign == 0 else "is behind the surface"
        notes.append(f"max(0, N̂·L̂) = 0: the light {where}, so it gives no diffuse light.")
    N_hat = b.value("N_hat")
    cos = b.add(
        "N_dot_L",
        f"Cosine of the angle of incidence{tag}",
        "N̂·L̂",
        r"\hat{N} \cdot \hat{L}",
        rec.N_dot_L_raw,
        "scalar",
        ref and ref.N_dot_L_raw,
        (Arg("N_hat", "N̂", N_hat), Arg("L_hat", "L̂", L_hat)),
        "{N_hat} · {L_hat}",
        r"{N_hat} \cdot {L_hat}",
        notes=notes,
        light=i,
    )
    factors: list[Arg] = []  # f_att, f_spot: they scale the diffuse and the specular term
    extra, extra_latex = "", ""
    if lp.attenuation:
        a, bb, c = light.attenuation
        f_att = b.add(
            "attenuation",
            f"Distance attenuation{tag}",
            "f_att = 1/(a + b·d + c·d²), d = ‖L‖",
            r"f_{att} = 1/(a + b d + c d^2), \quad d = \lVert L \rVert",
            rec.attenuation,
            "scalar",
            ref and ref.attenuation,
            (
                Arg("a", "a", fmt.given(a, "scalar")),
                Arg("b", "b", fmt.given(bb, "scalar")),
                Arg("c", "c", fmt.given(c, "scalar")),
                Arg("d", "d", fmt.root(dot(L, L))),
            ),
            "1/({a} + {b}·{d} + {c}·({d})²)",
            r"1/({a} + {b} \cdot {d} + {c} \cdot ({d})^2)",
            light=i,
        )
        factors.append(Arg("f_att", "f_att", f_att))
        extra, extra_latex = "·f_att", r" f_{att}"
    if lp.spotlight:
        D = light.spot_direction
        spot_cos = b.add(
            "spot_cos",
            f"Angle from the spotlight's axis{tag}",
            "−L̂·D̂ = −L̂·D / ‖D‖",
            r"-\hat{L} \cdot \hat{D} = -\hat{L} \cdot D / \lVert D \rVert",
            rec.spot_cos,
            "scalar",
            ref and ref.spot_cos,
            (
                Arg("L_hat", "L̂", L_hat),
                Arg("D", "D", fmt.given(D, "vector")),
                Arg("norm_D", "‖D‖", fmt.root(dot(D, D))),
            ),
            "−{L_hat} · {D} / {norm_D}",
            r"-{L_hat} \cdot {D} / {norm_D}",
            light=i,
        )
        cutoff = light.spot_cutoff
        cos_cut = b.fmt.value(shading.arith.cos_degrees(cutoff), "scalar")
        inside = lp.facts.inside_cone if lp.facts else None
        e = fmt.given(light.spot_exponent, "scalar")
        spot_args = (
            Arg("spot_cos", "−L̂·D̂", spot_cos),
            Arg("cos_cutoff", f"cos {fraction_text(cutoff)}°", cos_cut),
            Arg("e", "e", e),
        )
        if cutoff == 180:  # OpenGL 2.1 §2.14.1: a cutoff of 180° is no spotlight at all
            note = "spot_cutoff = 180° is no spotlight (OpenGL): f_spot = 1 whatever −L̂·D̂ and e."
            fill, fill_latex = "1 (cos 180° = {cos_cutoff}: no cone)", (
                r"1 \ (\cos 180^\circ = {cos_cutoff}\text{{: no cone}})"
            )
        elif inside is False:
            note = (f"−L̂·D̂ = {spot_cos.text} < cos {fraction_text(cutoff)}° = {cos_cut.text}: "
                    "the point is outside the cone, so the spotlight gives it no light.")
            fill, fill_latex = "0 (outside: {spot_cos} < {cos_cutoff})", (
                r"0 \ (\text{outside: } {spot_cos} < {cos_cutoff})"
            )
        else:
            note = (f"−L̂·D̂ = {spot_cos.text} ≥ cos {fraction_text(cutoff)}° = {cos_cut.text}: "
                    "the point is inside the cone.")
            fill, fill_latex = "max(0, {spot_cos})^{e}", r"\max(0, {spot_cos})^{{{e}}}"
        f_spot = b.add(
            "spot",
            f"Spotlight factor{tag}",
            "f_spot = max(0, −L̂·D̂)^e if −L̂·D̂ ≥ cos(cutoff), else 0",
            r"f_{spot} = \max(0, -\hat{L} \cdot \hat{D})^{e} \text{ if } -\hat{L} \cdot \hat{D}"
            r" \ge \cos(\text{cutoff}) \text{, else } 0",
            rec.spot,
            "scalar",
            ref and ref.spot,
            spot_args,
            fill,
            fill_latex,
            notes=(note,),
            light=i,
        )
        factors.append(Arg("f_spot", "f_spot", f_spot))
        extra, extra_latex = extra + "·f_spot", extra_latex + r" f_{spot}"
    I_L = Arg("I_L", "I_L", fmt.given(light.I_L, "colour"))
    scale = "".join(" · {" + f.name + "}" for f in factors)
    scale_latex = "".join(r" \cdot {" + f.name + "}" for f in factors)
    if lp.diffuse:
        b.add(
            "diffuse",
            f"Diffuse term{tag}",
            f"I_L·k_d·max(0, N̂·L̂){extra}",
            rf"I_L k_d \max(0, \hat{{N}} \cdot \hat{{L}}){extra_latex}",
            rec.diffuse,
            "colour",
            ref and ref.diffuse,
            (I_L, Arg("k_d", "k_d", fmt.given(p.k_d, "colour")), Arg("N_dot_L", "N̂·L̂", cos),
             *factors),
            "{I_L} ⊙ {k_d} · max(0, {N_dot_L})" + scale,
            r"{I_L} \odot {k_d} \cdot \max(0, {N_dot_L})" + scale_latex,
            light=i,
        )
    else:
        b.skip(
            "diffuse",
            f"Diffuse term{tag}",
            "I_L·k_d·max(0, N̂·L̂)",
            r"I_L k_d \max(0, \hat{N} \cdot \hat{L})",
            lp.diffuse_reason,
            light=i,
        )
    if not lp.specular:
        why = lp.specular_reason
        if lp.gated and lp.gate_changes:
            why += (
                "; this changes the answer: the bare lecture formula (gate_specular = false) "
                "would give a highlight here"
            )
        b.skip(
            "specular",
            f"Specular term{tag}",
            "I_L·k_s·max(0, R̂·V̂)^n",
            r"I_L k_s \max(0, \hat{R} \cdot \hat{V})^n",
            why,
            light=i,
        )
        return
    facts = lp.facts
    if p.model == "phong":
        R_hat = b.add(
            "R_hat",
            f"Reflect L̂ about N̂{tag}",
            "R̂ = 2N̂(N̂·L̂) − L̂",
            r"\hat{R} = 2\hat{N}(\hat{N} \cdot \hat{L}) - \hat{L}",
            rec.R_hat,
            "vector",
            ref and ref.R_hat,
            (Arg("N_hat", "N̂", N_hat), Arg("N_dot_L", "N̂·L̂", cos), Arg("L_hat", "L̂", L_hat)),
            "2·{N_hat}·({N_dot_L}) − {L_hat}",
            r"2 \cdot {N_hat} \cdot ({N_dot_L}) - {L_hat}",
            light=i,
        )
        key, sym, sym_latex = "R_dot_V", "R̂·V̂", r"\hat{R} \cdot \hat{V}"
        pair = (Arg("R_hat", "R̂", R_hat), Arg("V_hat", "V̂", b.value("V_hat")))
    else:
        notes = []
        if facts and facts.half_undefined:
            notes.append(
                "L̂ = −V̂, so L̂ + V̂ = 0 and Ĥ is undefined; phongcalc takes N̂·Ĥ = 0 (no highlight)."
            )
        H_hat = b.add(
            "H_hat",
            f"Half vector between L̂ and V̂{tag}",
            "Ĥ = (L̂ + V̂) / ‖L̂ + V̂‖",
            r"\hat{H} = (\hat{L} + \hat{V}) / \lVert \hat{L} + \hat{V} \rVert",
            rec.H_hat,
            "vector",
            ref and ref.H_hat,
            (Arg("L_hat", "L̂", L_hat), Arg("V_hat", "V̂", b.value("V_hat"))),
            "({L_hat} + {V_hat}) / ‖{L_hat} + {V_hat}‖",
            r"({L_hat} + {V_hat}) / \lVert {L_hat} + {V_hat} \rVert",
            notes=notes,
            light=i,
        )
        key, sym, sym_latex = "N_dot_H", "N̂·Ĥ", r"\hat{N} \cdot \hat{H}"
        pair = (Arg("N_hat", "N̂", N_hat), Arg("H_hat", "Ĥ", H_hat))
    notes = []
    if facts and facts.mirror:
        notes.append(f"{sym} = 1 exactly: the eye looks straight along the mirror direction.")
    elif facts and (facts.spec_sign or 0) <= 0:
        notes.append(f"max(0, {sym}) = 0: the eye is outside the highlight's half-space.")
    spec_value = fmt.near_one(rec.spec_dot_raw, getattr(rec, "spec_gap", None),
                              ref and ref.spec_dot_raw)
    spec_cos = b.add(
        key,
        ("Cosine of the angle to the mirror direction" if p.model == "phong"
         else "Cosine of the angle between N̂ and the half vector") + tag,
        sym,
        sym_latex,
        rec.spec_dot_raw if spec_value is None else spec_value,
        "scalar",
        ref and ref.spec_dot_raw,
        pair,
        "{" + pair[0].name + "} · {" + pair[1].name + "}",
        "{" + pair[0].name + r"} \cdot {" + pair[1].name + "}",
        notes=notes,
        light=i,
    )
    notes = []
    if lp.zero_power_zero:
        notes.append(
            "n = 0 and max(0, ·) = 0: phongcalc takes 0^0 = 1 (IEEE 754 pow, C, Python "
            "and numpy do), so the specular term is I_L·k_s wherever the gate lets it "
            "through."
        )
    bare_highlight = facts and ((facts.spec_sign or 0) > 0 or p.n == 0)
    if not p.gate_specular and facts and facts.N_dot_L_sign <= 0 and bare_highlight:
        notes.append(
            "gate_specular = false: the bare lecture formula gives a highlight even though "
            "the light is behind the surface."
        )
    factor = b.add(
        "spec_factor",
        f"Raise to the shininess n{tag}",
        f"max(0, {sym})^n",
        rf"\max(0, {sym_latex})^{{n}}",
        rec.spec_factor,
        "scalar",
        ref and ref.spec_factor,
        (Arg(key, sym, spec_cos), Arg("n", "n", fmt.given(p.n, "scalar"))),
        "max(0, {" + key + "})^{n}",
        r"\max(0, {" + key + "})^{{{n}}}",
        notes=notes,
        light=i,
    )
    b.add(
        "specular",
        f"Specular term{tag}",
        f"I_L·k_s·max(0, {sym})^n{extra}",
        rf"I_L k_s \max(0, {sym_latex})^{{n}}{extra_latex}",
        rec.specular,
        "colour",
        ref and ref.specular,
        (I_L, Arg("k_s", "k_s", fmt.given(p.k_s, "colour")),
         Arg("spec_factor", f"max(0, {sym})^n", factor), *factors),
        "{I_L} ⊙ {k_s} · {spec_factor}" + scale,
        r"{I_L} \odot {k_s} \cdot {spec_factor}" + scale_latex,
        light=i,
    )
