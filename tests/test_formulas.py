"""The formula table (``printers/formulas.py``) made once per shape of step gives what the table
itself gives, step by step.

Source of truth: the table's own entries, called on each step as they were before shapes were
kept (``FORMULAS[key][0](step, latex)``, and the fill's ``{name}`` fields filled by name with
``str.format(**numbers)``), for every step of every bundled problem (a triangle's four
derivations included) in exact, float64 and float32, 60 lights, and with the kept shapes
cleared at every step.
"""

from __future__ import annotations

import functools
from pathlib import Path

import pytest

from phongcalc.api import solve_problem
from phongcalc.input.toml import load_problem
from phongcalc.printers import formulas
from phongcalc.printers.formulas import FORMULAS, formula, inputs, text_line

ROOT = Path(__file__).resolve().parents[1]


def table_formula(step, latex: bool) -> str:
    return FORMULAS[step.key][0](step, latex)


def table_inputs(step, latex: bool) -> str:
    """The fill by name: each argument's number (``≈`` before a rounded one) put in."""
    if step.skipped is not None:
        return ""
    fill = FORMULAS[step.key][1](step, latex)
    if not fill:
        return ""
    mark = r"\approx " if latex else "≈ "
    return fill.format(**{a.name: (mark if a.value.rounded else "")
                          + (a.value.latex if latex else a.value.text) for a in step.args})


def derivations(record):
    """The derivations a record holds: itself, or a triangle's flat, vertex, Gouraud, Phong."""
    if hasattr(record, "steps"):
        return [record]
    inner = [getattr(record, name, None) for name in ("flat", "gouraud", "phong")]
    return [d for d in inner + list(getattr(record, "vertices", ())) if d is not None]


@functools.cache
def bundled_steps(precision: str) -> tuple:
    steps = []
    for path in sorted((ROOT / "problems").glob("*.toml")):
        for derivation in derivations(solve_problem(load_problem(path), precision)):
            steps += derivation.steps
    return tuple(steps)


@pytest.mark.parametrize("precision", ["exact", "float64", "float32"])
def test_kept_shapes_give_the_tables_formulas_and_fills(precision):
    steps = bundled_steps(precision)
    keys = {s.key for s in steps}
    assert len(keys) >= 25 and any(s.skipped for s in steps)  # every kind of step, skipped too
    for step in steps:
        for latex in (False, True):
            assert formula(step, latex) == table_formula(step, latex), (step.key, latex)
            assert inputs(step, latex) == table_inputs(step, latex), (step.key, latex)


@pytest.mark.parametrize("precision", ["exact", "float64", "float32"])
def test_text_line_is_the_tables_formula_and_fill(precision):
    """A step's text line (its %-template kept per shape) is the table's formula, `` = ``, its
    fill by name and a space (the formula and a space where nothing is filled in)."""
    for step in bundled_steps(precision):
        if step.skipped is None:
            filled = table_inputs(step, False)
            head = table_formula(step, False)
            assert text_line(step) == (f"{head} = {filled} " if filled else f"{head} "), step.key


def test_text_line_templates_keep_what_str_format_would_read():
    """Percent signs and braces in a formula or fill stay as they are; a fill with fields out
    of order or repeated, or of nothing but numbers, is put together as str.format puts it."""
    from phongcalc.explain.steps import Step
    from phongcalc.explain.values import Arg, Value

    def arg(name, text):
        return Arg(name, name, Value(0.5, text, text))

    table = {"odd": (lambda s, latex: "100% {x}", lambda s, latex: "{{{b}}} % {a}·{b}"),
             "bare": (lambda s, latex: "b", lambda s, latex: "{a}"),
             "swap": (lambda s, latex: "s", lambda s, latex: "{b} % {a}·{b}"),
             "sum": (lambda s, latex: "u", lambda s, latex: "{a} + {c}")}
    for key, args in (("odd", (arg("a", "1%"), arg("b", "{2}"))), ("bare", (arg("a", ""),)),
                      ("bare", (arg("a", "7"),)), ("swap", (arg("a", "%s"), arg("b", "2"))),
                      ("sum", (arg("a", "1"), arg("c", "3")))):
        step = Step(key, "t", Value(0.5, "0.5", "0.5"), args=args)
        formulas.SHAPES[False].clear()
        with pytest.MonkeyPatch.context() as mp:
            mp.setitem(FORMULAS, key, table[key])
            filled = table_inputs(step, False)
            head = table_formula(step, False)
            assert text_line(step) == (f"{head} = {filled} " if filled else f"{head} ")
    formulas.SHAPES[False].clear()


def test_rounded_inputs_say_so_where_they_are_put_in():
    """An exact derivation whose inputs are shown rounded (≈ before them), by the table."""
    rounded = [s for s in bundled_steps("exact") if any(a.value.rounded for a in s.args)]
    assert rounded
    for step in rounded:
        assert "≈ " in inputs(step)
        assert inputs(step, True) == table_inputs(step, True)


def test_shapes_made_again_when_cleared(monkeypatch, tmp_path):
    """60 lights (a sum of 121 terms), the kept shapes cleared at each new one: the same texts."""
    from test_plaintext import many_lights

    path = tmp_path / "lights.toml"
    path.write_text(many_lights(60), encoding="utf-8")
    steps = solve_problem(load_problem(path), "float64").steps
    monkeypatch.setattr(formulas, "SHAPES_KEPT", 1)
    for step in steps + bundled_steps("float64")[:40]:
        assert inputs(step) == table_inputs(step, False)
        assert formula(step, True) == table_formula(step, True)
    assert all(len(kept) <= 1 for kept in formulas.SHAPES)
