"""The records of a derivation (Value, Arg, Step): whole named tuples, however they are made.

The float64 point makes its records at once (``values.record``: all fields by position, no
named-tuple ``__new__``): each must hold every field, each field the kind of thing its name
says, so a field put in the wrong place fails here."""

from __future__ import annotations

import pytest


@pytest.mark.parametrize(
    "name", ["q08-point-p", "hw-two-lights", "q07-highlight-colour", "e02-point-p-from-camera"])
def test_the_float64_point_records_are_whole_named_tuples(name):
    from phongcalc.api import solve_problem
    from phongcalc.explain.values import Arg, Value
    from phongcalc.input.toml import load_problem

    d = solve_problem(load_problem(f"problems/{name}.toml"), "float64")
    for step in d.steps:
        assert type(step)._make(step) == step and len(step) == len(type(step)._fields)
        assert isinstance(step.key, str) and isinstance(step.title, str)
        assert isinstance(step.notes, tuple) and isinstance(step.args, tuple)
        assert step.light is None or isinstance(step.light, int)
        for v in [step.value, *(a.value for a in step.args)]:
            if v is None:
                continue
            assert type(v) is Value and len(v) == len(Value._fields)
            assert v.kind in ("scalar", "vector", "colour", "matrix")
            decimals = [v.decimal] if v.kind == "scalar" else list(v.decimal)
            if v.kind == "matrix":  # (a transform's: rows of floats)
                decimals = [x for row in decimals for x in row]
            assert all(isinstance(x, float) or x is None for x in decimals), v
            assert isinstance(v.text, str) and isinstance(v.latex, str)
            assert isinstance(v.rounded, bool)
            assert v.error is None or isinstance(v.error, float)
            assert v.exact is None and v.exact_digits is None  # float64: no exact form
        assert all(type(a) is Arg and len(a) == 3 and isinstance(a.name, str)
                   for a in step.args)
