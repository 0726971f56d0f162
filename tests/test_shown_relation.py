"""What follows a step's formula (``printers/shown.py``): :func:`relation`'s way for a computed
value (``= text   (error e)`` at once) is :func:`shown` with ``= `` before it, and
:func:`significant`'s way for a float (``%.*g``) is ``format``'s.

Source of truth: :func:`shown` itself (its rule: ``≈`` for a rounded value, the exact form and
its decimal, the error after an approximate one) and Python's ``format(x, ".{d}g")``, on every
step of every bundled problem in exact, float64 and float32 and on seeded random values.
"""

from __future__ import annotations

import math
import random
import struct

import pytest

from phongcalc.explain.values import Value
from phongcalc.printers.numbers import significant
from phongcalc.printers.shown import relation, shown


def shown_relation(value) -> str:
    """``= `` and :func:`shown`, but where it begins with ``≈ `` already."""
    text = shown(value)
    return text if text.startswith("≈ ") else "= " + text


@pytest.mark.parametrize("precision", ["exact", "float64", "float32"])
def test_relation_of_every_bundled_step_is_shown_with_its_sign(precision):
    from test_formulas import bundled_steps

    for step in bundled_steps(precision):
        if step.value is not None:
            assert relation(step.value) == shown_relation(step.value), step.key


def test_relation_of_seeded_values_is_shown_with_its_sign():
    """Computed values with and without an error, rounded or not, a text that starts with ≈,
    an exact form beside its decimal."""
    rng = random.Random(23)
    for _ in range(3000):
        text = rng.choice(("0.5", "≈ 0.5", "⟨0, 0, 1⟩", "≈0.25", "1e-300"))
        error = rng.choice((None, 0.0, 1.1e-16, rng.random() * 10 ** rng.randint(-30, 3)))
        exact = rng.choice((None, None, "1/2", "√2/2"))
        value = Value(0.5, text, text, exact, exact, error, "scalar", None,
                      rng.random() < 0.3, rng.choice((None, "= 0.5", "≈ 0.7071")))
        assert relation(value) == shown_relation(value), value


def test_significant_of_a_float_is_formats():
    """Seeded floats of every magnitude (subnormals, ±0, ±inf, nan, ties) at 1 to 17 digits;
    a float subclass and other numbers take ``format`` itself."""
    rng = random.Random(5)
    floats = [0.0, -0.0, math.inf, -math.inf, math.nan, 5e-324, 2.5, 0.125, 1e16, 9.995]
    floats += [struct.unpack("<d", rng.randbytes(8))[0] for _ in range(20000)]
    floats += [rng.uniform(-1, 1) * 10 ** rng.randint(-20, 20) for _ in range(20000)]
    for x in floats:
        for digits in (0, 1, 2, 3, 4, 6, 17):
            assert significant(x, digits) == format(x, f".{digits}g"), (x, digits)
    assert significant(200) == "200" and significant(True, 2) == format(True, ".2g")
