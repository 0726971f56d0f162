"""The text printer's parts of a derivation (``printers/text.py``): the answer's colour is the
value of the derivation's first step I (:meth:`Derivation.value`), and the steps' parts, chained,
are :func:`step_parts` of each step in turn, numbered from 1.

Source of truth: :meth:`Derivation.value` and :func:`step_parts` themselves, on every bundled
problem in exact, float64 and float32 (a triangle's four derivations included).
"""

from __future__ import annotations

import pytest

from phongcalc.printers.numbers import swatch_rgb
from phongcalc.printers.shown import relation
from phongcalc.printers.text import answer_parts, derivation_parts, step_parts


@pytest.mark.parametrize("precision", ["exact", "float64", "float32"])
def test_answer_is_the_first_I_steps_value(precision):
    from phongcalc.api import solve_problem
    from phongcalc.input.toml import load_problem
    from test_formulas import ROOT, derivations

    for path in sorted((ROOT / "problems").glob("*.toml")):
        for d in derivations(solve_problem(load_problem(path), precision)):
            final = d.value("I")
            swatch = answer_parts(d)[1]
            r, g, b = swatch_rgb(final)
            assert swatch[3] == f"on rgb({r},{g},{b})", path.name
            assert swatch[4].startswith(f"  I {relation(final)}  (#"), path.name
            parts = list(derivation_parts(d))
            steps = [part for k, step in enumerate(d.steps, 1) for part in step_parts(k, step)]
            assert parts[len(parts) - len(steps) - len(answer_parts(d)):-len(answer_parts(d))] \
                == steps, path.name
