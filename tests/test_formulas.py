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
from phongcalc.printers.formulas import FORMULAS, formula, inputs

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
