"""The records of a derivation (Value, Arg, Step): whole named tuples, however they are made."""

from __future__ import annotations


def test_the_float64_point_records_are_whole_named_tuples():
    """The Values, Args and Steps a float64 derivation makes at once (``values.record``, no
    named-tuple ``__new__``) have every field, in order: each is its own ``_make``."""
    from phongcalc.api import solve_problem
    from phongcalc.explain.values import Arg, Value
    from phongcalc.input.toml import load_problem

    d = solve_problem(load_problem("problems/q08-point-p.toml"), "float64")
    for step in d.steps:
        assert type(step)._make(step) == step and len(step) == len(type(step)._fields)
        for v in [step.value, *(a.value for a in step.args)]:
            if v is not None:
                assert type(v) is Value and Value._make(v) == v and len(v) == 12
        assert all(type(a) is Arg and len(a) == 3 for a in step.args)
