"""The explorer's scene: a problem's mapping as knobs, every edit validated, and saving.

The app never reads a file, validates a value or writes one itself; it calls the functions here
(and, for what it shows, those of :mod:`phongcalc.explore.views`), which call the library:

- the scene is the problem file's own mapping (:class:`Scene`); each number in it is a
  :class:`Field`, and every change is validated by
  :func:`phongcalc.input.toml.problem_from_mapping`, whose one-line messages the app shows
  inline; :meth:`Scene.nudged` moves a field by its kind's step;
- a problem is found by path or bundled name (:func:`resolve`);
- a scene is saved as a problem file that the loader reads back before it replaces anything
  (:func:`save_scene`).
"""

from __future__ import annotations

import contextlib
import copy
import math
import os
import re
from dataclasses import dataclass, replace
from decimal import Context, Decimal, InvalidOperation, localcontext
from fractions import Fraction
from pathlib import Path

from phongcalc.errors import ProblemError
from phongcalc.input.toml import Where, parse_toml, problem_from_mapping, read_toml
from phongcalc.printers.numbers import places_decimal
from phongcalc.problem import Problem


# Problems ---------------------------------------------------------------------------------------
def lecture_problems() -> list[Path]:
    """The lecture's questions in order: the bundled ``q*.toml``, sorted by name."""
    from phongcalc.input.bundled import bundled_problems

    return [p for p in bundled_problems() if p.name.startswith("q")]


def resolve(name: str | None) -> Path:
    """A problem file from a path or a bundled name (``q08``, ``q08-point-p``, ``…toml``), found
    as every command finds one (:func:`phongcalc.input.bundled.problem_file`).

    No name: the lecture's first question.
    """
    from phongcalc.input.bundled import exists, missing, nearest, problem_file

    if name is None:
        return lecture_problems()[0]
    path = problem_file(name)
    if path.is_file():
        return path
    if path.is_dir():
        raise ProblemError(f"{name}: is a directory; give a .toml problem file.")
    starting = [n for n in nearest(name, "problems", ".toml", count=100)
                if n.startswith(Path(name).name.removesuffix(".toml"))]
    if len(starting) > 1 and not exists(path):
        names = ", ".join(f"{n}.toml" for n in starting)
        raise ProblemError(f'"{name}" matches {names}; give more of the name.')
    raise ProblemError(missing(name, "problems", ".toml", "problem",
                               "give a .toml file or a name from problems/, as q08"))


# The scene and its fields ---------------------------------------------------------------------
COLOURS = ("I_a", "k_a", "k_d", "k_s", "I_L")
VECTORS = ("L", "position", "spot_direction", "N", "V", "P", "eye", "from", "to", "center")
CHANNELS = {"colour": "rgb", "vector": "xyz", "attenuation": "abc"}
SECTION_ORDER = ("problem", "ambient", "material", "lights", "geometry", "sweep", "sphere",
                 "occluders")
MODELS = ("phong", "blinn-phong")


@dataclass(frozen=True)
class Field:
    """One input of the scene: a number (or a component of a triple), a choice or a switch.

    ``path`` leads into the problem's mapping: ``("material", "k_d", 0)``,
    ``("lights", 0, "L", 2)``, ``("material", "n")``.
    """

    path: tuple
    label: str  # "k_d r", "L x"
    kind: str  # colour | vector | attenuation | exponent | angle | count | number | length
    #            | model | bool
    group: str  # the heading it is shown under: "material", "light 1", …

    @property
    def id(self) -> str:
        """A widget id: ``f-material-k_d-0``."""
        return "f-" + "-".join(str(p) for p in self.path)


def kind_of(key: str, section: str) -> str:
    if key in COLOURS:
        return "colour"
    if key in VECTORS:
        return "vector"
    return {
        "attenuation": "attenuation",
        "n": "exponent",
        "spot_cutoff": "angle",
        "spot_exponent": "number",
        "steps": "count",
        "size": "count",
        "radius": "length",
        "model": "model",
        "gate_specular": "bool",
        "in_shadow": "bool",
    }.get(key, "number")


def scene_fields(data: dict) -> list[Field]:
    """Every input of the mapping, in the file's order of sections (texts and [expected] are
    not inputs); ``model`` and ``gate_specular`` are always there."""
    fields = [
        Field(("problem", "model"), "model", "model", "model"),
        Field(("problem", "gate_specular"), "gate_specular", "bool", "model"),
    ]
    for section in SECTION_ORDER[1:]:
        if section not in data:
            continue
        tables = data[section]
        if isinstance(tables, list):  # [[lights]], [[occluders]]
            for j, table in enumerate(tables):
                name = "light" if section == "lights" else "occluder"
                fields += table_fields(table, (section, j), f"{name} {j + 1}", section)
        else:
            fields += table_fields(tables, (section,), section, section)
    return fields


def table_fields(table: dict, head: tuple, group: str, section: str) -> list[Field]:
    out = []
    for key, value in table.items():
        kind = kind_of(key, section)
        if isinstance(value, list):
            names = CHANNELS.get(kind, "xyz")
            for c in range(len(value)):
                label = f"{key} {names[c] if c < len(names) else c}"
                out.append(Field((*head, key, c), label, kind, group))
        elif isinstance(value, bool | int | Decimal | float) or kind == "model":
            out.append(Field((*head, key), key, kind, group))
    return out


def get_in(data, path: tuple, default=None):
    for p in path:
        try:
            data = data[p]
        except (KeyError, IndexError, TypeError):
            return default
    return data


def set_in(data, path: tuple, value) -> dict:
    """A deep copy of ``data`` with ``value`` at ``path``."""
    out = copy.deepcopy(data)
    target = out
    for p in path[:-1]:
        target = target.setdefault(p, {}) if isinstance(target, dict) else target[p]
    target[path[-1]] = value
    return out


def value_text(value) -> str:
    """A value as typed in a field (and as written to TOML): 0.6, 50, 1E+20, true, phong."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


class Scene:
    """A problem's mapping as the explorer edits it, with the file it came from.

    A Scene is never changed: :meth:`with_value` and :meth:`nudged` return a new one, so undo
    is a list of scenes. :meth:`problem` validates with the loader.
    """

    def __init__(self, data: dict, origin: str, original: dict | None = None):
        self.data = data
        self.origin = origin
        self.original = data if original is None else original
        self.fields = scene_fields(data)

    @classmethod
    def open(cls, path: str | Path) -> Scene:
        """Read and validate a problem file (a :class:`ProblemError` names the place)."""
        data = read_toml(path)
        scene = cls(data, str(path))
        scene.problem()
        return scene

    @property
    def edited(self) -> bool:
        return self.data != self.original

    @property
    def where(self) -> Where:
        return Where(self.origin)

    def problem(self) -> Problem:
        """The scene as a Problem; the file's [expected] only while the scene is the file's."""
        problem = problem_from_mapping(self.data, self.where)
        return replace(problem, expected=None) if self.edited else problem

    def value(self, field: Field):
        default = {"model": "phong", "gate_specular": True}.get(field.path[-1])
        return get_in(self.data, field.path, default)

    def text(self, field: Field) -> str:
        return value_text(self.value(field))

    def place(self, field: Field) -> str:
        """The loader's name for the field's place: ``q08.toml: [material] "k_d"[0]``."""
        path = list(field.path)
        component = f"[{path.pop()}]" if isinstance(path[-1], int) else ""
        section, key = path[0], path[-1]
        if section == "occluders":
            return f'{self.origin}: [[occluders]][{path[1]}] "{key}"{component}'
        index = path[1] if len(path) == 3 else None
        return self.where(section, key, index) + component

    def with_value(self, field: Field, value) -> Scene:
        """The scene with ``value`` in the field, validated; a :class:`ProblemError` if not."""
        scene = Scene(set_in(self.data, field.path, value), self.origin, self.original)
        scene.problem()
        return scene

    def with_text(self, field: Field, text: str) -> Scene:
        """The scene with a typed value, validated exactly as a file's value is."""
        return self.with_value(field, parse_value(field, text, self.place(field)))

    def nudged(self, field: Field, steps: int, big: bool = False, text: str | None = None):
        """The scene with the field moved ``steps`` (±1) steps; from ``text`` if it is a number.

        Colours and coefficients move by 0.05 (0.25 with ``big``), stopping at 0; a vector's
        components by a tenth of its size's decade (10 × with ``big``); the exponent n along
        the R10 series 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10, … (a decade with ``big``);
        angles by 1° (10°); counts by 1 (10); model and switches flip.
        """
        current = self.value(field)
        if text is not None:
            with contextlib.suppress(ProblemError):  # not a number: nudge the scene's value
                current = parse_value(field, text, self.place(field))
        return self.with_value(field, nudge(field, current, steps, big, self.step(field)))

    def step(self, field: Field) -> Decimal:
        """The linear step of a field: fixed per kind, or set by the size of the file's vector."""
        if field.kind == "vector":
            vector = get_in(self.original, field.path[:-1]) or get_in(self.data, field.path[:-1])
            size = max((abs(Decimal(x)) for x in vector), default=Decimal(0))
            if size == 0:
                return Decimal("0.1")
            return Decimal(1).scaleb(size.adjusted() - 1)
        if field.kind in ("length", "attenuation"):
            size = abs(Decimal(get_in(self.original, field.path, None) or 0))
            return Decimal(1).scaleb(size.adjusted() - 1) if size else Decimal("0.1")
        return {"colour": Decimal("0.05"), "angle": Decimal(1), "count": Decimal(1)}.get(
            field.kind, Decimal(1) if field.kind == "number" else Decimal("0.1")
        )


def parse_value(field: Field, text: str, place: str):
    """A typed value: a number (kept exact, as the loader reads files), true/false or a model.

    Range checks are the loader's; here only text that is no value at all is refused.
    """
    t = text.strip()
    if field.kind == "model":
        return t.strip('"')
    if field.kind == "bool":
        if t.lower() in ("true", "false"):
            return t.lower() == "true"
        raise ProblemError(f'{place} is "{t}"; give true or false.')
    if re.fullmatch(r"[+-]?\d+", t):
        if len(t) > 420:  # int() refuses 4300 digits; the loader's limit is far below
            raise ProblemError(f"{place} has {len(t)} digits; give a number of a workable size.")
        return int(t)
    try:
        value = Decimal(t.replace("_", ""))
    except InvalidOperation:
        raise ProblemError(f'{place} is "{t}", not a number; give a number, as 0.6.') from None
    return value


R10 = tuple(Decimal(x) for x in ("1", "1.25", "1.6", "2", "2.5", "3.15", "4", "5", "6.3", "8"))


def r10(k: int) -> Decimal:
    """The k-th value of the R10 series from 1 (k may be negative)."""
    return R10[k % 10].scaleb(k // 10)


def nudge(field: Field, value, steps: int, big: bool, step: Decimal):
    """The field's value moved by ``steps`` steps (see :meth:`Scene.nudged`)."""
    if field.kind == "model":
        i = MODELS.index(value) if value in MODELS else 0
        return MODELS[(i + steps) % len(MODELS)]
    if field.kind == "bool":
        return not value
    with localcontext() as ctx:
        ctx.prec = 2000  # sums of the loader's numbers (1e±400, 100 digits) are exact
        x = Decimal(value)
        if not x.is_finite():
            x = Decimal(0)
        if field.kind == "exponent":
            return log_nudge(x, steps, big)
        if field.kind == "colour":
            delta = Decimal("0.25") if big else Decimal("0.05")
        else:
            delta = step * (10 if big else 1)
        moved = x + steps * delta
        if field.kind != "vector":  # colours, coefficients, exponents, angles, sizes: ≥ 0
            moved = max(moved, Decimal(0))
        if field.kind == "angle" and x <= 90:
            moved = min(moved, Decimal(90))
        return tidy(moved)


def tidy(x: Decimal) -> int | Decimal:
    """A whole number as an int, else the decimal without trailing zeros (0.70 → 0.7)."""
    if x == x.to_integral_value() and abs(x) < 10**20:
        return int(x)
    return x.normalize()  # 1.25E+300, not 301 digits


def log_nudge(n: Decimal, steps: int, big: bool) -> Decimal | int:
    """The exponent n moved along the R10 series; below 1 it goes to 0, and up from 0 to 1."""
    if steps < 0 and n <= 1:
        return 0
    if steps > 0 and n < 1:
        return 1
    # Near the series value at or below n; in decimals (1E+400 has no float), to 20 digits
    # (the caller's 2000-digit context would take seconds).
    k = math.floor(10 * float(n.log10(Context(prec=20))))
    while r10(k + 1) <= n:
        k += 1
    while r10(k) > n:
        k -= 1
    jump = 10 if big else 1
    if steps > 0:
        k += jump
    else:
        k = k - jump if r10(k) == n else k - jump + 1
    out = r10(k)
    return 0 if out < 1 else tidy(out)


# Saving ---------------------------------------------------------------------------------------
def scene_toml(scene: Scene) -> str:
    """The scene as a problem file. An edited scene gets a new source line and no reading; a
    one-point scene gets the engine's answer key (I and I_unclamped to 4 decimals, as
    ``phongcalc generate`` writes it); a sweep's or sphere's [expected] is kept only unedited.
    """
    data = copy.deepcopy(scene.data)
    if scene.edited:
        head = data["problem"]
        head["source"] = f"phongcalc explore, edited from {Path(scene.origin).name}"
        head.pop("reading", None)
        data.pop("expected", None)
        problem = scene.problem()
        if problem.is_point:
            data["expected"] = answer_key(problem)
    ordered = {s: toml_types(data[s]) for s in SECTION_ORDER + ("expected",) if s in data}
    return toml_text(ordered)


def toml_types(value):
    """The mapping in tomli-w's types: a Fraction as its exact Decimal (every edit is one)."""
    if isinstance(value, dict):
        return {k: toml_types(v) for k, v in value.items()}
    if isinstance(value, list):
        return [toml_types(v) for v in value]
    if isinstance(value, Fraction):
        return Decimal(value.numerator) / Decimal(value.denominator)
    return value


def toml_text(mapping: dict) -> str:
    """A problem file's text from its mapping, by the TOML writer ``generate`` uses."""
    import tomli_w

    from phongcalc.homework.generate import compact_arrays

    return compact_arrays(tomli_w.dumps(mapping))


def answer_key(problem: Problem) -> dict:
    from phongcalc.model.engine import shade

    s = shade(problem, "mp:30")

    def four(c):
        return [places_decimal(x, 4) for x in s.arith.to_float(c)]

    return {"I": four(s.I), "I_unclamped": four(s.I_unclamped), "tolerance": Decimal("0.005")}


def save_scene(scene: Scene, path: str | Path) -> Path:
    """Write the scene as a problem file at ``path``, never over an existing file.

    The text is read back by the loader before anything is written; the file is written by the
    output policy (:class:`phongcalc.output.Outputs`: atomically through a temporary file in the
    same folder, never over the file the scene came from, never through a link).
    """
    from phongcalc.output import Outputs

    path = Path(path)
    if path.suffix.lower() != ".toml":
        raise ProblemError(f"{path}: a problem file ends in .toml; give a name like scene.toml.")
    text = scene_toml(scene)
    problem_from_mapping(parse_toml(text, path), Where(str(path)))
    if not path.parent.is_dir():
        raise ProblemError(
            f"{path}: no such folder {path.parent}; give a path in an existing folder."
        )
    if os.path.lexists(path):  # the policy's message would offer --force, which explore has not
        raise ProblemError(f"{path}: exists; give a new file name (explore never overwrites).")
    return Outputs(reads=[scene.origin]).write_text(path, text)
