"""The command line's flags as problem data: ``phongcalc eval``'s inputs, a light, a colour.

A flag's text becomes the mapping a problem file would give (``--N 0,0,1`` is ``[geometry] N``,
``--light "I_L=1 L=0,1,1"`` one ``[[lights]]`` table), and the loader's
:func:`~phongcalc.input.toml.problem_from_mapping` checks it with the same rules as a file; only
the places differ: :class:`FlagWhere` names the flag (``--k-d``, ``--light 2 "L"``) where a file's
message names its section and key. ``render --background`` is read here too
(:func:`parse_background`).
"""

from __future__ import annotations

from collections.abc import Mapping
from decimal import Decimal, InvalidOperation

from phongcalc.errors import PhongError, ProblemError
from phongcalc.input.sections import KEYS
from phongcalc.input.toml import Where, problem_from_mapping
from phongcalc.input.values import to_color
from phongcalc.problem import Problem


class Typed(Decimal):
    """A flag's number that prints as it was typed: ``--N 1e5`` is "1e5" in a message, not
    Decimal's "1E+5". Arithmetic on it gives plain Decimals."""

    text: str

    def __new__(cls, text: str):
        obj = super().__new__(cls, text)
        obj.text = text
        return obj

    def __str__(self) -> str:
        return self.text

    def __format__(self, spec: str) -> str:
        return self.text if not spec else super().__format__(spec)


def parse_number(text: str, place: str) -> Decimal | str:
    """A flag's number as an exact Decimal (printed as typed); ``nan``, ``inf`` and text that is
    no number are kept, to be refused later with the message a file gets (``is the string
    "fifty"; give ...``)."""
    try:
        return Typed(text.strip())
    except InvalidOperation:
        return text.strip()


def parse_list(text: str, place: str) -> object:
    """``"x,y,z"`` → list of Decimal; one number stays a number (grey)."""
    parts = [p.strip() for p in text.split(",")]  # "1 2 3" is quoted as typed, not as 123
    if len(parts) == 1:
        return parse_number(parts[0], place)
    if any(p == "" for p in parts):
        raise ProblemError(f'{place} has an empty component in "{text}"; give x,y,z.')
    return [parse_number(p, place) for p in parts]


FLAG_NAMES = {
    ("problem", "title"): "--title",
    ("problem", "model"): "--model",
    ("problem", "gate_specular"): "--gate-specular",
    ("ambient", "I_a"): "--I-a",
    ("material", "k_a"): "--k-a",
    ("material", "k_d"): "--k-d",
    ("material", "k_s"): "--k-s",
    ("material", "n"): "--n",
    ("geometry", "N"): "--N",
    ("geometry", "V"): "--V",
    ("geometry", "P"): "--P",
    ("geometry", "eye"): "--eye",
}
for _key in KEYS["lights"]:
    FLAG_NAMES[("lights", _key)] = f"--light {_key}"


class FlagWhere(Where):
    """Locations for ``phongcalc eval`` flags: ``--k-d``, ``--light 2 "L"``."""

    def __init__(self):
        super().__init__("phongcalc eval")

    def __call__(self, section: str, key: str | None = None, index: int | None = None) -> str:
        if section == "lights":
            head = f"--light {index + 1}" if index is not None else "--light"
            return f'{head} "{key}"' if key else head
        if key is not None and (section, key) in FLAG_NAMES:
            return FLAG_NAMES[(section, key)]
        return f"phongcalc eval: [{section}]" + (f' "{key}"' if key else "")

    def name(self, section: str, key: str) -> str:
        return FLAG_NAMES.get((section, key), f'"{key}"')

    def add(self, section: str, key: str) -> str:
        flag = FLAG_NAMES.get((section, key))
        if flag is None:  # pragma: no cover - every key a flag can miss has its flag
            return super().add(section, key)
        return f"give {flag} {FLAG_METAVARS.get(key, 'VALUE')}"

    def missing(self, section: str, key: str) -> str:
        return f"{self.origin}: missing {self.name(section, key)}"


FLAG_METAVARS = {"N": "X,Y,Z", "V": "X,Y,Z", "P": "X,Y,Z", "eye": "X,Y,Z"}


def parse_light_flag(text: str, index: int) -> dict:
    """``"I_L=1,1,1; L=-10,0,0"`` → a [[lights]] table (values as Decimal, bools as bool)."""
    table: dict = {}
    for item in text.replace(";", " ").split():
        key, sep, value = item.partition("=")
        place = f'--light {index + 1} "{key}"'
        if not sep or not value:
            raise ProblemError(
                f'--light {index + 1} has "{item}", not key=value; write e.g. "I_L=1,1,1 L=0,0,1".'
            )
        if key in table:
            raise ProblemError(f"{place} is given twice; give it once.")
        if value.lower() in ("true", "false"):
            table[key] = value.lower() == "true"
        else:
            table[key] = parse_list(value, place)
    return table


def problem_from_flags(flags: Mapping[str, object]) -> Problem:
    """A Problem from ``phongcalc eval`` flags; the same checks and messages as a file.

    ``flags`` maps (section, key) names as in :data:`FLAG_NAMES` to the flag's text (or a bool
    for gate_specular, a list of strings for lights); absent flags are None.
    """
    where = FlagWhere()
    data: dict = {
        "problem": {"title": flags.get("title") or "phongcalc eval"},
        "ambient": {},
        "material": {},
        "geometry": {},
    }
    for (section, key), flag in FLAG_NAMES.items():
        if section == "lights" or key == "title":
            continue
        value = flags.get(key)
        if value is None:
            continue
        if isinstance(value, bool) or key == "model":
            data[section][key] = value
        else:
            data[section][key] = parse_list(str(value), flag)
    for section, key in (
        ("ambient", "I_a"),
        ("material", "k_a"),
        ("material", "k_d"),
        ("material", "k_s"),
        ("material", "n"),
        ("geometry", "N"),
    ):
        if key not in data[section]:
            raise ProblemError(f"phongcalc eval: missing {FLAG_NAMES[(section, key)]}; add it.")
    lights = flags.get("lights") or []
    data["lights"] = [parse_light_flag(text, i) for i, text in enumerate(lights)]
    return problem_from_mapping(data, where)


def parse_background(text: str) -> tuple[float, float, float]:
    """``render --background``: ``"0.3"`` or ``"0.1,0.2,0.3"`` → an rgb triple in [0, 1].

    >>> parse_background("0.25"), parse_background("0,0.5,1")
    ((0.25, 0.25, 0.25), (0.0, 0.5, 1.0))
    """
    colour = to_color(parse_list(text, "--background"), "--background", "a background colour")
    if any(c > 1 for c in colour):
        raise PhongError("--background is above 1; give r,g,b (or one grey) from 0 to 1.")
    return tuple(float(c) for c in colour)
