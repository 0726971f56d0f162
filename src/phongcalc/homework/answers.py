"""A student's answers as numbers: which steps can be given, how each is read, its rounding.

A student writes a step (``N_hat``, ``N_dot_L``, ``I_unclamped``, ... the keys of the JSON
output) as one number or three: "1,1,0", "1 1 0", "[1, 1, 0]", "0.7". Each is kept as written
and as floats, with the rounding the student stated (half a unit in the last digit given:
"1.04" ± 0.005; a whole number counts as given to one decimal, ± 0.05), which is the
tolerance when none is given.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from decimal import Decimal, InvalidOperation

from phongcalc.errors import ProblemError
from phongcalc.problem import Problem

# The steps a student can give, in the order of the derivation, with their kind.
KINDS = {
    "N_hat": "vector",
    "V_hat": "vector",
    "ambient": "colour",
    "L_hat": "vector",
    "N_dot_L": "scalar",
    "diffuse": "colour",
    "R_hat": "vector",
    "H_hat": "vector",
    "R_dot_V": "scalar",
    "N_dot_H": "scalar",
    "spec_factor": "scalar",
    "specular": "colour",
    "vertex_I": "colour",  # Gouraud shading: a vertex's colour, before the interpolation
    "I_unclamped": "colour",
    "I": "colour",
}
LIGHT_KEYS = (
    "L_hat",
    "N_dot_L",
    "diffuse",
    "R_hat",
    "H_hat",
    "R_dot_V",
    "N_dot_H",
    "spec_factor",
    "specular",
)
SPECULAR_KEYS = ("R_hat", "H_hat", "R_dot_V", "N_dot_H", "spec_factor")
SYMBOLS = {
    "N_hat": "N̂",
    "V_hat": "V̂",
    "ambient": "ambient",
    "L_hat": "L̂",
    "N_dot_L": "N̂·L̂",
    "diffuse": "diffuse",
    "R_hat": "R̂",
    "H_hat": "Ĥ",
    "R_dot_V": "R̂·V̂",
    "N_dot_H": "N̂·Ĥ",
    "spec_factor": "max(0, R̂·V̂)^n",
    "specular": "specular",
    "vertex_I": "I at the vertex (unclamped)",
    "I_unclamped": "I (unclamped)",
    "I": "I",
}


@dataclass(frozen=True)
class Given:
    """One number (or triple) a student gave for the step ``key`` (of light ``light``)."""

    key: str
    value: tuple[float, ...]
    text: str
    tolerance: float  # for right or wrong
    light: int | None = None
    rounding: tuple[float, ...] = ()  # per number: half a unit in its last digit, at least
    # the tolerance (for matching a mistake)

    @property
    def label(self) -> str:
        tag = f" (light {self.light + 1})" if self.light is not None and self.light > 0 else ""
        return SYMBOLS[self.key] + tag



# Reading the student's numbers -------------------------------------------------------------------
NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")
SEPARATOR = re.compile(r"\s*[,;]\s*|\s+")  # "1,1,0", "1, 1, 0", "1 1 0", "1;1;0"


def number_texts(
    text: str, place: str, fix: str = "one number or three, as 1.04,1.04,0"
) -> list[str]:
    """The numbers of a student's answer as written: one or three, none of them empty.

    >>> number_texts("[1, 1.04, 0]", "--answer")
    ['1', '1.04', '0']
    >>> number_texts("1,1,0,", "--answer")
    Traceback (most recent call last):
    phongcalc.errors.ProblemError: --answer: "1,1,0," has an empty component; give one number \
or three, as 1.04,1.04,0.
    """
    inner = text.strip().strip("[]()⟨⟩<>").strip()
    parts = SEPARATOR.split(inner) if inner else []
    if "" in parts:  # "1,,1,0", "1,1,0,", ",1,1,0", "0.7,": never read as "1,1,0" or "0.7"
        raise ProblemError(
            f'{place}: "{text}" has an empty component; give {fix}.'
        )
    if len(parts) not in (1, 3) or not all(NUMBER.fullmatch(p) for p in parts):
        raise ProblemError(
            f'{place}: "{text}" is not an answer; give one number or three, as 1.04,1.04,0.'
        )
    return parts


FIXES = {
    "scalar": "one number, as 0.7",
    "vector": "x,y,z, as 0,0.6,0.8",
    "colour": "one number or three, as 1.04,1.04,0",
}


def parse_numbers(text: str, place: str) -> tuple[list[Decimal], float]:
    """The numbers in ``text`` ("1,1,0", "1 1 0", "[1, 1, 0]", "0.7") and their stated rounding:
    the finest of :func:`stated_rounding`'s (a whole number counts as given to one decimal).

    >>> parse_numbers("1.04, 1.04, 0", "--answer")
    ([Decimal('1.04'), Decimal('1.04'), Decimal('0')], 0.005)
    >>> parse_numbers("1", "--answer")
    ([Decimal('1')], 0.05)
    """
    parts = number_texts(text, place)
    return numbers_of(parts, text, place), min(stated_rounding(parts))


def numbers_of(parts: list[str], text: str, place: str) -> list[Decimal]:
    try:
        numbers = [Decimal(p) for p in parts]
    except InvalidOperation:  # pragma: no cover - NUMBER already guards this
        raise ProblemError(f'{place}: "{text}" is not a number; give one, as 0.7.') from None
    if any(abs(n) > Decimal("1e300") for n in numbers):  # 1e400 would overflow every float
        raise ProblemError(f'{place}: "{text}" is too large; give the value you computed.')
    return numbers


def stated_rounding(parts: list[str]) -> tuple[float, ...]:
    """Half a unit in the last digit written of each number; a whole number counts as given to
    one decimal (docs/grading.md): "1.04" ± 0.005, "0" and "23" ± 0.05, "7.1e44" ± 5e42,
    "1e3" (1.0e3) ± 50.

    The one rule for both uses of a student's rounding: right or wrong when no tolerance is
    given (:func:`parse_numbers`), and which mistake's numbers are the student's.

    >>> stated_rounding(["0", "0.7", "7.1e44"])
    (0.05, 0.05, 5e+42)
    """
    out = []
    for part in parts:
        significand = re.split("[eE]", part)[0]
        exponent = Decimal(part).as_tuple().exponent
        if not significand.partition(".")[2]:  # no digit after a point: one decimal, "1" is 1.0
            exponent -= 1
        out.append(0.5 * 10.0 ** max(-300, min(exponent, 300)))  # "0e400", "1e-400": in range
    return tuple(out)


def given(
    key: str,
    text: str,
    tolerance: float | None = None,
    light: int | None = None,
    place: str | None = None,
) -> Given:
    """A student's value for ``key``: three numbers, or one (a scalar, or a colour's every lit
    channel, see :func:`spread`)."""
    place = place or key
    parts = number_texts(text, place, FIXES[KINDS[key]])
    numbers = numbers_of(parts, text, place)
    stated = stated_rounding(parts)
    rounding = min(stated)
    kind = KINDS[key]
    if kind == "scalar" and len(numbers) != 1:
        raise ProblemError(f"{place}: {SYMBOLS[key]} is one number; give one, as 0.7.")
    if kind == "vector" and len(numbers) != 3:
        raise ProblemError(f"{place}: {SYMBOLS[key]} is a vector; give x,y,z, as 0,0.6,0.8.")
    tol = rounding if tolerance is None else tolerance
    light = (light or 0) if key in LIGHT_KEYS else None
    value = tuple(float(x) for x in numbers)
    rounding = tuple(max(tol, r) for r in stated)
    return Given(key, value, text, tol, light, rounding)


def default_tolerance(problem: Problem, explicit: float | None = None) -> float | None:
    """The explicit tolerance, else the problem's ``[expected]`` one; None: the stated rounding."""
    if explicit is not None:
        return explicit
    if problem.expected is not None:
        return float(problem.expected.tolerance)
    return None


MODEL_STEPS = {
    "phong": ("H_hat", "N_dot_H", "Phong", "R̂ and R̂·V̂"),
    "blinn-phong": ("R_hat", "R_dot_V", "Blinn-Phong", "Ĥ and N̂·Ĥ"),
}


def model_step_error(problem: Problem, key: str, place: str) -> str | None:
    """A step the problem's model does not have (Ĥ in a Phong problem): a usage error, not a
    wrong answer."""
    *other, name, own = MODEL_STEPS[problem.model]
    if key not in other:
        return None
    return (
        f"{place}: {problem.path} uses the {name} model, which has no {SYMBOLS[key]}; give "
        f"{own} instead, or set model = "
        f'"{"blinn-phong" if problem.model == "phong" else "phong"}" in the file.'
    )


def decimals_of(g: Given) -> int:
    """The decimals a student wrote (the most in any component): "0.7" → 1, "-0.71,0,0.71" → 2."""
    _, half = parse_numbers(g.text, "")
    return max(0, round(-math.log10(2 * half)))

