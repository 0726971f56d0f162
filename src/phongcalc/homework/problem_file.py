"""A variant as a problem file: its numbers as TOML numbers, its pictures' sections, the
read-back check.

:func:`phongcalc.homework.generate.problem_toml` writes the file with these; every number is
exact (an int or a Decimal of the Fraction's finite expansion), and the answer key under
``[expected]`` is given to 4 decimals.
"""

from __future__ import annotations

import re
from decimal import Decimal
from fractions import Fraction

from phongcalc.printers.numbers import places_text, terminating_text
from phongcalc.problem import Problem


def number(q: Fraction) -> int | Decimal:
    """The same as a TOML number for tomli-w: an int or an exact Decimal."""
    text = terminating_text(q)
    return int(text) if q.denominator == 1 else Decimal(text)


def triple(v) -> list:
    return [number(x) for x in v]


def colour(c):
    return number(c[0]) if c[0] == c[1] == c[2] else triple(c)


def key_number(x) -> Decimal:
    """An answer-key value to 4 decimals, as a TOML number."""
    return Decimal(places_text(x, 4))


# tomli-w puts every array on lines of its own; a vector reads better on one. Its strings never
# hold a raw newline, so only an array of numbers can match.
NUMBER_ARRAY = re.compile(r"\[\n((?: +[-+0-9.eE]+,\n)+)\]")


def compact_arrays(text: str) -> str:
    return NUMBER_ARRAY.sub(lambda m: "[" + " ".join(m.group(1).split()).rstrip(",") + "]", text)


def picture_sections(problem: Problem, key) -> dict:
    """The [sweep] or [sphere] (and [[occluders]]) sections and the picture's answer key."""
    doc: dict = {}
    if problem.sweep is not None:
        s = problem.sweep
        doc["sweep"] = {"from": triple(s.start), "to": triple(s.stop), "steps": s.steps}
    if problem.sphere is not None:
        s = problem.sphere
        doc["sphere"] = {"center": triple(s.center), "radius": number(s.radius), "size": s.size}
    occluders = problem.occluders
    if occluders:
        doc["occluders"] = [
            {"center": triple(o.center), "radius": number(o.radius)} for o in occluders
        ]
    doc["expected"] = {name: [key_number(x) for x in key.steps[name]] for name in key.asked}
    return doc



def same_problem(a: Problem, b: Problem) -> bool:
    """The fields a variant file carries, equal in both (the read-back check)."""
    fields = ("title", "I_a", "k_a", "k_d", "k_s", "n", "N", "V", "P", "eye", "lights")
    fields += ("model", "gate_specular")
    if not (a.is_point and b.is_point):
        fields = ("title", "I_a", "k_a", "k_d", "k_s", "n", "lights", "model", "gate_specular")
    return all(getattr(a, f) == getattr(b, f) for f in fields)


def tolerance_of(problem: Problem) -> Fraction:
    return problem.expected.tolerance if problem.expected is not None else Fraction(1, 200)
