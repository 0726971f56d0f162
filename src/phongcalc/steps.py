"""Derivation steps as data: one record per step of the one computation (:func:`shade`).

:func:`derive` only reads a :class:`~phongcalc.engine.Shading`; it computes nothing of the model,
so an explanation cannot disagree with its answer. Renderers (:mod:`phongcalc.render`) turn the
same steps into text, Markdown, LaTeX or JSON.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from fractions import Fraction
from math import isqrt

import numpy as np

from .arith import certified_text
from .engine import LightShading, Shading
from .errors import PrecisionError
from .plan import CHANNELS
from .problem import dot

EXACT_TEXT_LIMIT = 60  # longer exact forms are shown as decimals in text (JSON keeps them)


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
        for step in self.steps:
            if step.key == key and step.light == light and step.value is not None:
                return step.value
        return None


# Formatting of values -------------------------------------------------------------------------
def exact_text(expr) -> str:
    """sympy's str with √ and ·: ``3*sqrt(2)/10 + 31/50`` → ``3√2/10 + 31/50``."""
    s = str(expr)
    s = re.sub(r"sqrt\((\d+)\)", r"√\1", s)
    s = re.sub(r"(\d)\*√", r"\1√", s)
    return s.replace("**", "^").replace("*", "·")


def float_text(x, dtype) -> str:
    """The shortest decimal that reads back as the same ``dtype`` value."""
    x = dtype.type(x)
    if x == 0:
        return "0"
    if not 1e-4 <= abs(float(x)) < 1e6:
        return np.format_float_scientific(x, unique=True, trim="-")
    return np.format_float_positional(x, unique=True, trim="-")


def latex_number(text: str) -> str:
    m = re.fullmatch(r"(-?[\d.]+)e([+-]?\d+)", text)
    if m:
        return rf"{m.group(1)} \times 10^{{{int(m.group(2))}}}"
    return text


def fraction_text(q: Fraction) -> str:
    if q.denominator == 1 and abs(q.numerator) < 10**300:
        return str(q.numerator)
    if q and not 1e-300 < abs(q) < 1e300:  # beyond float: ‖N‖² of N = [1e300, 0, 1e300]
        from decimal import Decimal

        mantissa, exponent = f"{Decimal(q.numerator) / q.denominator:.5e}".split("e")
        return f"{mantissa.rstrip('0').rstrip('.')}e{int(exponent):+03d}"
    return f"{float(q):g}"


def root_text(q: Fraction) -> tuple[str, str]:
    """√q as text and LaTeX, simplified when q is a perfect square."""
    num, den = q.numerator, q.denominator
    if isqrt(num) ** 2 == num and isqrt(den) ** 2 == den:
        r = Fraction(isqrt(num), isqrt(den))
        return fraction_text(r), fraction_text(r)
    t = fraction_text(q)
    return f"√{t}", rf"\sqrt{{{t}}}"


class Formatter:
    """Formats native values of one arithmetic, with errors against an optional reference."""

    def __init__(self, shading: Shading, reference: Shading | None):
        self.ar = shading.arith
        self.reference = reference
        self.dtype = getattr(self.ar, "dtype", None)

    def value(self, x, kind: str, ref=None) -> Value:
        decimal = self.ar.to_float(x)
        error = None  # |value − reference|, for approximate precisions with a reference
        parts = list(x) if kind != "scalar" else [x]
        if self.ar.exact:
            try:
                texts = [exact_text(p) for p in parts]
            except ValueError:  # an integer beyond Python's 4300-digit str limit
                raise PrecisionError(
                    "exact: a value has more than 4300 digits, beyond a readable derivation; "
                    "choose --precision mp:50 or float64."
                ) from None
            import sympy

            latexes = [sympy.latex(p) for p in parts]
            exact, exact_latex = join(texts, kind), join(latexes, kind, latex=True)
            if len(exact) > EXACT_TEXT_LIMIT:
                texts = [certified_text(p, 6) for p in parts]  # right in each shown digit
                latexes = texts
            code = tuple(str(p) for p in parts)
            code = code[0] if kind == "scalar" else code
        else:
            exact = exact_latex = code = None
            if self.dtype is not None:
                texts = [float_text(p, self.dtype) for p in np.ravel(np.asarray(x))]
            else:
                texts = [self.ar.mp.nstr(p, min(self.ar.digits, 20)) for p in parts]
            latexes = [latex_number(t) for t in texts]
            if ref is not None:
                ref_f = self.reference.arith.to_float(ref)
                error = float(np.max(np.abs(np.asarray(decimal, float) - np.asarray(ref_f, float))))
        dec = tuple(float(v) for v in np.ravel(decimal)) if kind != "scalar" else float(decimal)
        return Value(
            dec,
            join(texts, kind),
            join(latexes, kind, latex=True),
            exact,
            exact_latex,
            error,
            kind,
            code,
        )


def join(parts: list[str], kind: str, latex: bool = False) -> str:
    if kind == "scalar":
        return parts[0]
    inner = ", ".join(parts)
    if kind == "vector":
        return rf"\langle {inner} \rangle" if latex else f"⟨{inner}⟩"
    return rf"\left[ {inner} \right]" if latex else f"[{inner}]"


def vec_text(v) -> str:
    return "⟨" + ", ".join(fraction_text(x) for x in v) + "⟩"


def vec_latex(v) -> str:
    return r"\langle " + ", ".join(fraction_text(x) for x in v) + r" \rangle"


def col_text(c) -> str:
    return "[" + ", ".join(fraction_text(x) for x in c) + "]"


def col_latex(c) -> str:
    return r"\left[ " + ", ".join(fraction_text(x) for x in c) + r" \right]"


# The derivation ---------------------------------------------------------------------------------
def derive(shading: Shading, reference: Shading | None = None) -> Derivation:
    """The steps of ``shading``, in the order the lecture takes them.

    ``reference`` (an exact or high-precision shading of the same problem) adds each value's
    error for an approximate precision.

    >>> from phongcalc.load import load_problem
    >>> from phongcalc.engine import shade
    >>> d = derive(shade(load_problem("problems/q08-point-p.toml")))
    >>> d.value("N_dot_L", light=0).exact, d.value("I_unclamped").exact
    ('√2/2', '[3√2/10 + 31/50, 3√2/10 + 31/50, 0]')
    """
    p, plan = shading.problem, shading.plan
    fmt = Formatter(shading, reference)
    ref = reference
    steps: list[Step] = []

    def add(
        key,
        title,
        formula,
        formula_latex,
        x,
        kind,
        ref_x=None,
        inputs="",
        inputs_latex="",
        notes=(),
        light=None,
    ):
        steps.append(
            Step(
                key,
                title,
                formula,
                formula_latex,
                inputs,
                inputs_latex,
                fmt.value(x, kind, ref_x),
                tuple(notes),
                light,
            )
        )

    def skip(key, title, formula, formula_latex, why, light=None):
        steps.append(Step(key, title, formula, formula_latex, light=light, skipped=why))

    rt, rl = root_text(dot(p.N, p.N))
    add(
        "N_hat",
        "Normalize the surface normal",
        "N̂ = N / ‖N‖",
        r"\hat{N} = N / \lVert N \rVert",
        shading.N_hat,
        "vector",
        ref and ref.N_hat,
        f"{vec_text(p.N)} / {rt}",
        rf"{vec_latex(p.N)} / {rl}",
    )
    if shading.V_hat is not None:
        rt, rl = root_text(dot(p.V, p.V))
        add(
            "V_hat",
            "Normalize the direction toward the eye",
            "V̂ = V / ‖V‖",
            r"\hat{V} = V / \lVert V \rVert",
            shading.V_hat,
            "vector",
            ref and ref.V_hat,
            f"{vec_text(p.V)} / {rt}",
            rf"{vec_latex(p.V)} / {rl}",
        )
    if plan.ambient:
        add(
            "ambient",
            "Ambient term",
            "I_a·k_a",
            r"I_a k_a",
            shading.ambient,
            "colour",
            ref and ref.ambient,
            f"{col_text(p.I_a)} ⊙ {col_text(p.k_a)}",
            rf"{col_latex(p.I_a)} \odot {col_latex(p.k_a)}",
        )
    else:
        skip("ambient", "Ambient term", "I_a·k_a", r"I_a k_a", plan.skipped["ambient"])

    for i, rec in enumerate(shading.lights):
        light_steps(steps, add, skip, shading, rec, ref.lights[i] if ref else None)

    terms = [text_of(steps, "ambient")] if plan.ambient else []
    terms += [
        st.value.text for st in steps if st.key in ("diffuse", "specular") and st.value is not None
    ]
    add(
        "I_unclamped",
        "Sum the terms",
        "I = ambient + Σ diffuse + Σ specular",
        r"I = I_a k_a + \sum_L \left( \text{diffuse} + \text{specular} \right)",
        shading.I_unclamped,
        "colour",
        ref and ref.I_unclamped,
        " + ".join(terms) or "nothing",
    )
    decimal = np.ravel(shading.arith.to_float(shading.I_unclamped))
    clamped = [CHANNELS[c] for c in range(3) if decimal[c] > 1]
    notes = (
        [f"The clamp changed channel {', '.join(clamped)}: a display shows at most 1."]
        if clamped
        else ["No channel exceeds 1: the clamp changes nothing."]
    )
    add(
        "I",
        "Clamp to [0, 1] for display",
        "I = min(1, I)",
        r"I = \min(1, I)",
        shading.I,
        "colour",
        ref and ref.I,
        notes=notes,
    )

    checks, expected = {}, {}
    if p.expected is not None:
        tol = float(p.expected.tolerance)
        for key in ("I", "I_unclamped"):
            want = getattr(p.expected, key)
            if want is not None:
                got = np.ravel(shading.arith.to_float(getattr(shading, key)))
                expected[key] = tuple(float(x) for x in want)
                checks[key] = bool(np.all(np.abs(got - np.array(expected[key])) <= tol))
    return Derivation(
        file=p.path,
        title=p.title,
        model=p.model,
        precision=shading.precision,
        steps=tuple(steps),
        plan=plan.sentences,
        effects=plan.effects,
        skipped=dict(plan.skipped),
        source=p.source,
        reading=p.reading,
        warnings=p.warnings,
        checks=checks,
        expected=expected,
    )


def text_of(steps, key: str, light: int | None = None) -> str:
    """The text of an earlier step's value (the numbers a later step puts in)."""
    for step in reversed(steps):
        if step.key == key and step.light == light and step.value is not None:
            return step.value.text
    return "0"


def light_steps(steps, add, skip, shading: Shading, rec: LightShading, ref: LightShading | None):
    p = shading.problem
    lp, i = rec.plan, rec.index
    light = p.lights[i]
    tag = f" (light {i + 1})" if len(p.lights) > 1 else ""
    if not lp.included:
        skip("light", f"Light {i + 1}", "—", "—", lp.reason, light=i)
        return
    L = p.light_vector(light)
    rt, rl = root_text(dot(L, L))
    how = ""
    if light.position is not None:
        how = f"L = position − P = {vec_text(light.position)} − {vec_text(p.P)}; "
    add(
        "L_hat",
        f"Normalize the direction toward the light{tag}",
        "L̂ = L / ‖L‖",
        r"\hat{L} = L / \lVert L \rVert",
        rec.L_hat,
        "vector",
        ref and ref.L_hat,
        f"{how}{vec_text(L)} / {rt}",
        rf"{vec_latex(L)} / {rl}",
        light=i,
    )
    notes = []
    sign = lp.facts.N_dot_L_sign if lp.facts else None
    if sign is not None and sign <= 0:
        where = "grazes the surface" if sign == 0 else "is behind the surface"
        notes.append(f"max(0, N̂·L̂) = 0: the light {where}, so it gives no diffuse light.")
    add(
        "N_dot_L",
        f"Cosine of the angle of incidence{tag}",
        "N̂·L̂",
        r"\hat{N} \cdot \hat{L}",
        rec.N_dot_L_raw,
        "scalar",
        ref and ref.N_dot_L_raw,
        f"{text_of(steps, 'N_hat')} · {text_of(steps, 'L_hat', i)}",
        notes=notes,
        light=i,
    )
    cos = text_of(steps, "N_dot_L", i)
    extra, extra_latex = "", ""
    if lp.attenuation:
        a, b, c = light.attenuation
        add(
            "attenuation",
            f"Distance attenuation{tag}",
            "f_att = 1/(a + b·d + c·d²), d = ‖L‖",
            r"f_{att} = 1/(a + b d + c d^2)",
            rec.attenuation,
            "scalar",
            ref and ref.attenuation,
            f"a, b, c = {fraction_text(a)}, {fraction_text(b)}, {fraction_text(c)}; d = {rt}",
            light=i,
        )
        extra, extra_latex = "·f_att", r" f_{att}"
    if lp.spotlight:
        add(
            "spot",
            f"Spotlight factor{tag}",
            "f_spot = max(0, −L̂·D̂)^e inside the cone (−L̂·D̂ ≥ cos cutoff), else 0",
            r"f_{spot} = \max(0, -\hat{L} \cdot \hat{D})^{e}",
            rec.spot,
            "scalar",
            ref and ref.spot,
            f"D = {vec_text(light.spot_direction)}, cutoff = {fraction_text(light.spot_cutoff)}°, "
            f"e = {fraction_text(light.spot_exponent)}",
            light=i,
        )
        extra, extra_latex = extra + "·f_spot", extra_latex + r" f_{spot}"
    if lp.diffuse:
        add(
            "diffuse",
            f"Diffuse term{tag}",
            f"I_L·k_d·max(0, N̂·L̂){extra}",
            rf"I_L k_d \max(0, \hat{{N}} \cdot \hat{{L}}){extra_latex}",
            rec.diffuse,
            "colour",
            ref and ref.diffuse,
            f"{col_text(light.I_L)} ⊙ {col_text(p.k_d)} · max(0, {cos})",
            light=i,
        )
    else:
        skip(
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
        skip(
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
        add(
            "R_hat",
            f"Reflect L̂ about N̂{tag}",
            "R̂ = 2N̂(N̂·L̂) − L̂",
            r"\hat{R} = 2\hat{N}(\hat{N} \cdot \hat{L}) - \hat{L}",
            rec.R_hat,
            "vector",
            ref and ref.R_hat,
            f"2·{text_of(steps, 'N_hat')}·({cos}) − {text_of(steps, 'L_hat', i)}",
            light=i,
        )
        key, sym, sym_latex = "R_dot_V", "R̂·V̂", r"\hat{R} \cdot \hat{V}"
    else:
        notes = []
        if facts and facts.half_undefined:
            notes.append(
                "L̂ = −V̂, so L̂ + V̂ = 0 and Ĥ is undefined; phongcalc takes N̂·Ĥ = 0 (no highlight)."
            )
        add(
            "H_hat",
            f"Half vector between L̂ and V̂{tag}",
            "Ĥ = (L̂ + V̂) / ‖L̂ + V̂‖",
            r"\hat{H} = (\hat{L} + \hat{V}) / \lVert \hat{L} + \hat{V} \rVert",
            rec.H_hat,
            "vector",
            ref and ref.H_hat,
            f"({text_of(steps, 'L_hat', i)} + {text_of(steps, 'V_hat')}) / ‖L̂ + V̂‖",
            notes=notes,
            light=i,
        )
        key, sym, sym_latex = "N_dot_H", "N̂·Ĥ", r"\hat{N} \cdot \hat{H}"
    notes = []
    if facts and facts.mirror:
        notes.append(f"{sym} = 1 exactly: the eye looks straight along the mirror direction.")
    elif facts and (facts.spec_sign or 0) <= 0:
        notes.append(f"max(0, {sym}) = 0: the eye is outside the highlight's half-space.")
    pair = (
        (text_of(steps, "R_hat", i), text_of(steps, "V_hat"))
        if p.model == "phong"
        else (text_of(steps, "N_hat"), text_of(steps, "H_hat", i))
    )
    add(
        key,
        ("Cosine of the angle to the mirror direction" if p.model == "phong"
         else "Cosine of the angle between N̂ and the half vector") + tag,
        sym,
        sym_latex,
        rec.spec_dot_raw,
        "scalar",
        ref and ref.spec_dot_raw,
        f"{pair[0]} · {pair[1]}",
        notes=notes,
        light=i,
    )
    mirror_cos = text_of(steps, key, i)
    n = fraction_text(p.n)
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
    add(
        "spec_factor",
        f"Raise to the shininess n{tag}",
        f"max(0, {sym})^n",
        rf"\max(0, {sym_latex})^{{n}}",
        rec.spec_factor,
        "scalar",
        ref and ref.spec_factor,
        f"max(0, {mirror_cos})^{n}",
        notes=notes,
        light=i,
    )
    add(
        "specular",
        f"Specular term{tag}",
        f"I_L·k_s·max(0, {sym})^n{extra}",
        rf"I_L k_s \max(0, {sym_latex})^{{n}}{extra_latex}",
        rec.specular,
        "colour",
        ref and ref.specular,
        f"{col_text(light.I_L)} ⊙ {col_text(p.k_s)} · {text_of(steps, 'spec_factor', i)}",
        light=i,
    )
