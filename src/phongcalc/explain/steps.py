"""Derivation steps as data: one record per step of the one computation (:func:`shade`).

:func:`derive` only reads a :class:`~phongcalc.model.engine.Shading`; it computes nothing of the
model, so an explanation cannot disagree with its answer. A :class:`Step` holds values: its key,
its title, its inputs by name (:attr:`Step.args`) and its value; the printers
(:mod:`phongcalc.printers`) give it its formula in each format
(:mod:`phongcalc.printers.formulas`). The steps of each light are in
:mod:`phongcalc.explain.lights`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import NamedTuple

from phongcalc.explain.lights import light_steps
from phongcalc.explain.transform import aside_steps, transform_steps
from phongcalc.explain.values import (
    Arg,
    Formatter,
    Value,
    colour_warnings,
    digits_notes,
    plain_floats,
    record,
)
from phongcalc.model.engine import Shading
from phongcalc.model.plan import CHANNELS
from phongcalc.printers.base import Printable
from phongcalc.printers.numbers import triple_text


class Step(NamedTuple):
    """One step: what it does in words, the numbers put in (by name), and its value.

    Its formula is the printers' (:mod:`phongcalc.printers.formulas`, keyed by :attr:`key`;
    :attr:`form` names a variant: the specular cosine of Blinn-Phong, a spotlight's case).
    Immutable, as :class:`~phongcalc.explain.values.Value`: a changed copy is
    ``step._replace(notes=…)``.
    """

    key: str  # the JSON name of the value: "N_hat", "N_dot_L", "I", ...
    title: str
    value: Value | None = None  # None for a skipped step
    notes: tuple[str, ...] = ()
    light: int | None = None  # index of the light this step belongs to
    skipped: str | None = None  # why the step was not computed
    args: tuple[Arg, ...] = ()  # the numbers put in, by name: the value follows from them
    form: tuple[str, ...] = ()  # the variant of the step's formula, for the printers

    # The text and LaTeX printers' forms of the formula, for readers of a step.
    @property
    def formula(self) -> str:
        from phongcalc.printers.formulas import formula

        return formula(self)

    @property
    def formula_latex(self) -> str:
        from phongcalc.printers.formulas import formula

        return formula(self, latex=True)

    @property
    def inputs(self) -> str:
        from phongcalc.printers.formulas import inputs

        return inputs(self)

    @property
    def inputs_latex(self) -> str:
        from phongcalc.printers.formulas import inputs

        return inputs(self, latex=True)


@dataclass(frozen=True)
class Derivation(Printable):
    """A solved problem: the plan, the steps and the outcome, ready for any printer.

    As every answer of :func:`phongcalc.solve`: ``.I`` is the displayed colour (floats),
    ``.warnings`` what the reader should know, and it prints itself through the printers
    (``print()``, Jupyter's ``_repr_markdown_`` and ``_repr_latex_``).
    """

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
    # How the values are shown, where that needs saying once (an mp:D value's digits).
    notes: tuple[str, ...] = ()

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

    @property
    def I(self) -> tuple[float, ...]:  # noqa: E743 - the lecture's name
        """The colour on screen, clamped to [0, 1], as float64s."""
        return tuple(self.value("I").decimal)

    @property
    def I_unclamped(self) -> tuple[float, ...]:
        """The sum of the terms before the clamp, as float64s (above 1 where the clamp cut)."""
        return tuple(self.value("I_unclamped").decimal)



# The derivation ---------------------------------------------------------------------------------
class Builder:
    """Collects the steps: each with its inputs as data and the formula filled with them."""

    def __init__(self, shading: Shading, reference: Shading | None):
        self.shading, self.reference = shading, reference
        self.fmt = Formatter(shading, reference)
        self.steps: list[Step] = []
        self.latest: dict = {}  # (key, light) → the value of its latest step: value() in O(1)
        self.args: dict = {}  # (name, symbol, id(value)) → its Arg: arg()
        self.given_args: dict = {}  # (name, symbol, id(q), kind) → (q, its Arg): given_arg()

    def add(self, key, title, x, kind, ref_x=None, args=(), notes=(), light=None,
            form=()) -> Value:
        """A computed step: its value from ``x`` (or a Value), its inputs ``args`` by name."""
        value = x if isinstance(x, Value) else self.fmt.value(x, kind, ref_x)
        self.steps.append(record(Step, (key, title, value, tuple(notes), light, None,
                                        tuple(args), tuple(form))))
        if value is not None:
            self.latest[key, light] = value
        return value

    def arg(self, name: str, symbol: str, value: Value) -> Arg:
        """``Arg(name, symbol, value)``, made once for a value that many steps put in (the
        Arg kept holds the value, so its id is not reused)."""
        key = (name, symbol, id(value))
        arg = self.args.get(key)
        if arg is None:
            arg = self.args[key] = record(Arg, (name, symbol, value))
        return arg

    def given_arg(self, name: str, symbol: str, q, kind: str) -> Arg:
        """The Arg of a number of the problem (k_d, n, a light's I_L): :meth:`arg` of
        :meth:`~phongcalc.explain.values.Formatter.given`, kept for each object ``q`` (k_d,
        k_s and n are put into every light's steps; ``given`` of one object is one Value)."""
        key = (name, symbol, id(q), kind)
        seen = self.given_args.get(key)
        if seen is not None and seen[0] is q:
            return seen[1]
        arg = self.arg(name, symbol, self.fmt.given(q, kind))
        self.given_args[key] = (q, arg)  # (q kept: its id is not reused)
        return arg

    def shared_arg(self, key: str, symbol: str) -> Arg:
        """The Arg of the latest value of step ``key`` of no light (N̂, V̂: put into each
        light's steps): :meth:`arg` of :meth:`value`."""
        value = self.latest.get((key, None))
        return self.arg(key, symbol, self.value(key) if value is None else value)

    def skip(self, key, title, why, light=None):
        self.steps.append(Step(key, title, light=light, skipped=why))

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

    if p.transform is not None:  # [transform]: object and world space to eye space first
        transform_steps(b, shading)
    # Normalize N and V: N̂ = N / ‖N‖, V̂ = V / ‖V‖
    b.add("N_hat", "Normalize the surface normal", shading.N_hat, "vector", ref and ref.N_hat,
          (Arg("N", "N", fmt.given(p.N, "vector")),
           Arg("norm_N", "‖N‖", fmt.norm(p.N))))
    if shading.V_hat is not None:
        b.add("V_hat", "Normalize the direction toward the eye", shading.V_hat, "vector",
              ref and ref.V_hat,
              (Arg("V", "V", fmt.given(p.V, "vector")),
               Arg("norm_V", "‖V‖", fmt.norm(p.V))))
    # The ambient term: I_a·k_a
    if plan.ambient:
        b.add("ambient", "Ambient term", shading.ambient, "colour", ref and ref.ambient,
              (Arg("I_a", "I_a", fmt.given(p.I_a, "colour")),
               Arg("k_a", "k_a", fmt.given(p.k_a, "colour"))))
    else:
        b.skip("ambient", "Ambient term", f"{plan.skipped['ambient']} (I_a = "
               f"{triple_text(p.I_a)}, k_a = {triple_text(p.k_a)})")

    for i, rec in enumerate(shading.lights):
        light_steps(b, shading, rec, ref.lights[i] if ref else None)

    # The sum of the terms, then the clamp to [0, 1]
    terms = []
    if plan.ambient:
        terms.append(Arg("ambient", "I_a·k_a", b.value("ambient")))
    for st in list(b.steps):
        if st.key in ("diffuse", "specular") and st.value is not None:
            terms.append(Arg(f"{st.key}_{st.light + 1}", f"{st.key} {st.light + 1}", st.value))
    b.add("I_unclamped", "Sum the terms", shading.I_unclamped, "colour",
          ref and ref.I_unclamped, tuple(terms))
    decimal = plain_floats(shading.arith, shading.I_unclamped)
    clamped = [CHANNELS[c] for c in range(3) if decimal[c] > 1]
    notes = (
        [f"The clamp changed {channels_phrase(clamped)}: a display shows at most 1."]
        if clamped
        else ["No channel exceeds 1: the clamp changes nothing."]
    )
    b.add("I", "Clamp to [0, 1] for display", shading.I, "colour", ref and ref.I,
          (Arg("I_unclamped", "I", b.value("I_unclamped")),), notes=notes)

    if p.transform is not None:  # a non-uniform scale: the normal M itself would give, beside
        aside_steps(b, shading)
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
        notes=digits_notes(shading),
    )


def channels_phrase(names: list[str]) -> str:
    """``channel r`` or ``channels r and g``."""
    if len(names) == 1:
        return f"channel {names[0]}"
    return "channels " + ", ".join(names[:-1]) + " and " + names[-1]
