"""Read problem files and flags into :class:`~phongcalc.problem.Problem`, strictly.

Every number is read as an exact decimal (``0.6`` is 3/5). Unknown keys, missing keys and
values of the wrong kind are errors whose one-line message names the place and the fix.
"""

from __future__ import annotations

import datetime
import math
import sys
import tomllib
from collections.abc import Mapping
from decimal import Decimal, InvalidOperation
from fractions import Fraction
from pathlib import Path

from phongcalc.errors import ProblemError
from phongcalc.problem import (
    MODELS,
    Color,
    Expected,
    Light,
    Occluder,
    Problem,
    Sphere,
    Sweep,
    Vec,
    dot,
    sub,
)

SECTIONS = (
    "problem",
    "ambient",
    "material",
    "lights",
    "geometry",
    "expected",
    "sweep",
    "sphere",
    "occluders",
)
KEYS = {
    "problem": ("title", "source", "reading", "model", "gate_specular"),
    "ambient": ("I_a",),
    "material": ("k_a", "k_d", "k_s", "n"),
    "lights": (
        "I_L",
        "L",
        "position",
        "attenuation",
        "spot_direction",
        "spot_cutoff",
        "spot_exponent",
        "in_shadow",
    ),
    "geometry": ("N", "V", "P", "eye"),
    "expected": ("I", "I_unclamped", "tolerance", "darkest", "brightest"),
}
REQUIRED = {"problem": ("title",), "ambient": ("I_a",), "material": ("k_a", "k_d", "k_s", "n")}


def quoted(names) -> str:
    return ", ".join(f'"{k}"' for k in names)


class Where:
    """Formats the place of a value: ``file: [section] "key"`` or a flag name."""

    def __init__(self, origin: str, flags: Mapping[tuple[str, str], str] | None = None):
        self.origin = origin
        self.flags = flags

    def __call__(self, section: str, key: str | None = None, index: int | None = None) -> str:
        if self.flags is not None and key is not None:
            flag = self.flags.get((section, key))
            if flag is not None:
                return f"{flag}" if index is None else f"{flag} (light {index + 1})"
        head = f"[[{section}]][{index}]" if index is not None else f"[{section}]"
        place = f'{head} "{key}"' if key else head
        return f"{self.origin}: {place}"

    def name(self, section: str, key: str) -> str:
        """A key as the reader wrote it: ``"P"`` in a file, ``--P`` as flags."""
        return f'"{key}"'

    def add(self, section: str, key: str) -> str:
        """How to give a missing key: ``add "P" to [geometry]``, or ``give --P X,Y,Z``."""
        return f'add "{key}" to [{section}]'

    def missing(self, section: str, key: str) -> str:
        """``FILE: [geometry] is missing "V"``, or ``phongcalc eval: missing --V``."""
        return f'{self(section)} is missing "{key}"'


def to_fraction(value: object, place: str, what: str = "a number") -> Fraction:
    """An exact Fraction from a TOML number (read as Decimal) or an int; else a located error."""
    if isinstance(value, bool) or not isinstance(value, int | Decimal | Fraction | float):
        raise ProblemError(f"{place} is {describe(value)}; give {what}.")
    if isinstance(value, float | Decimal) and not Decimal(value).is_finite():
        kind = "NaN" if Decimal(value).is_nan() else "Infinity" if value > 0 else "-Infinity"
        raise ProblemError(f"{place} is {kind}; give a finite number.")
    if value and not -MAX_EXPONENT <= (e := exponent10(value)) <= MAX_EXPONENT:
        raise ProblemError(
            f"{place} is of order 1E{e:+d}, beyond 1E±{MAX_EXPONENT}; give a number of a size "
            "phongcalc can work with."
        )
    if isinstance(value, Decimal) and len(value.as_tuple().digits) > MAX_DIGITS:
        raise ProblemError(
            f"{place} has {len(value.as_tuple().digits)} significant digits; give at most "
            f"{MAX_DIGITS}."
        )
    if isinstance(value, float):  # a float from Python code means its shortest decimal: 0.1
        return Fraction(Decimal(repr(value)))
    return Fraction(value)


# Decimal exponents beyond this are refused: 10^400 already lies past every IEEE range (float64
# ends near 1.8E+308 and 4.9E-324), and exact arithmetic on 10^(10^9) would not finish; nor
# would it print the squares and products of numbers of thousands of digits.
MAX_EXPONENT = 400
MAX_DIGITS = 100


def exponent10(value: int | Decimal | Fraction | float) -> int:
    """The decimal exponent of a nonzero number: 2 for 345, -3 for 0.00123."""
    if isinstance(value, Fraction):
        return len(str(abs(value.numerator))) - len(str(value.denominator))
    return Decimal(value).adjusted()


def describe(value: object) -> str:
    if isinstance(value, str):
        return f'the string "{value}"'
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, Decimal | int | float):
        return f"{value}"
    if isinstance(value, datetime.date | datetime.time):
        return f"the date or time {value.isoformat()}"
    return f"{value!r}"


def to_triple(value: object, place: str, what: str, grey: bool) -> tuple[Fraction, ...]:
    if grey and not isinstance(value, list):
        x = to_fraction(value, place, f"{what} as [r, g, b] or one number for grey")
        return (x, x, x)
    if not isinstance(value, list) or len(value) != 3:
        shape = "[r, g, b] or one number for grey" if grey else "[x, y, z]"
        raise ProblemError(f"{place} is {describe(value)}; give {what} as {shape}.")
    return tuple(to_fraction(v, f"{place}[{i}]") for i, v in enumerate(value))


def to_vector(value: object, place: str, what: str = "a vector", nonzero: bool = True) -> Vec:
    v = to_triple(value, place, what, grey=False)
    if nonzero and not any(v):
        raise ProblemError(f"{place} has zero length; give a nonzero {what}.")
    return v  # type: ignore[return-value]


def to_color(value: object, place: str, what: str = "a colour") -> Color:
    c = to_triple(value, place, what, grey=True)
    if any(x < 0 for x in c):
        raise ProblemError(f"{place} is negative; give {what} of 0 or more in every channel.")
    return c  # type: ignore[return-value]


def check_keys(table: object, section: str, where: Where, index: int | None = None) -> dict:
    if not isinstance(table, dict):
        raise ProblemError(f"{where(section, None, index)} is {describe(table)}; make it a table.")
    allowed = KEYS[section]
    for key in table:
        if key not in allowed:
            raise ProblemError(
                f'{where(section, None, index)} unknown key "{key}"; '
                f"expected one of {quoted(allowed)}."
            )
    for key in REQUIRED.get(section, ()):
        if key not in table:
            raise ProblemError(f'{where(section, None, index)} is missing "{key}"; add it.')
    return table


MAX_FILE_BYTES = 64 << 20  # a problem, CSV or OBJ file larger than 64 MiB is refused


def read_regular_file(path: str | Path, what: str, error=ProblemError,
                      limit: int = MAX_FILE_BYTES) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes; a device (/dev/zero), a FIFO, a
    folder or a larger file is a one-line ``error`` (checked before opening: a FIFO's open
    would wait for a writer)."""
    import os
    import stat

    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise error(f"{path}: no such file; check the path.") from None
    except OSError as exc:
        raise error(f"{path}: cannot be read ({exc.strerror}); check the path.") from None
    if stat.S_ISDIR(info.st_mode):
        raise error(f"{path}: is a directory; give {what}.") from None
    if not stat.S_ISREG(info.st_mode):
        raise error(f"{path}: is not a regular file (a device or a pipe); give {what}.")
    if info.st_size > limit:
        raise error(
            f"{path}: is {info.st_size} bytes, more than the {limit >> 20} MiB phongcalc reads; "
            f"give {what} of a workable size."
        )
    try:
        with open(path, "rb") as handle:
            raw = handle.read(limit + 1)
    except OSError as exc:
        raise error(f"{path}: cannot be read ({exc.strerror}); check the path.") from None
    if len(raw) > limit:  # grew since stat
        raise error(f"{path}: is more than {limit >> 20} MiB; give {what} of a workable size.")
    return raw


def refuse_nul(raw: bytes, path: str | Path, what: str = "the file") -> bytes:
    """``raw`` if it holds no NUL byte. UTF-16 without a byte-order mark is valid UTF-8 full of
    NULs: read as UTF-8 it would be text no line of which makes sense ("\\x00a\\x00n…")."""
    if b"\x00" in raw:
        bom = raw.startswith((b"\xff\xfe", b"\xfe\xff"))
        why = "UTF-16, by its byte-order mark" if bom else (
            "NUL bytes: UTF-16 without a byte-order mark?"
        )
        raise ProblemError(f"{path}: not UTF-8 ({why}); save {what} as UTF-8 text.")
    return raw


STDIN = "<stdin>"  # how errors name a problem read from standard input (the file "-")


def read_toml(path: str | Path) -> dict:
    """The raw TOML of ``path`` (``-``: standard input), numbers as Decimal; errors name the file
    and line."""
    if str(path) == "-":
        path = STDIN
        raw = sys.stdin.buffer.read(MAX_FILE_BYTES + 1)
        if len(raw) > MAX_FILE_BYTES:
            raise ProblemError(f"{path}: is more than {MAX_FILE_BYTES >> 20} MiB; give a problem.")
    else:
        raw = read_regular_file(path, "a .toml problem file")
    refuse_nul(raw, path)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ProblemError(
            f"{path}: not UTF-8 (byte {exc.start}); save the file as UTF-8 text."
        ) from None
    text = text.removeprefix("\ufeff")  # a UTF-8 byte-order mark, as editors on Windows write
    try:
        return tomllib.loads(text, parse_float=Decimal)
    except tomllib.TOMLDecodeError as exc:
        raise ProblemError(f"{path}: TOML syntax error: {exc}; fix the syntax there.") from None
    except RecursionError:
        raise ProblemError(
            f"{path}: arrays or tables are nested too deeply to read; a problem file needs at "
            "most [x, y, z] inside a table."
        ) from None
    except (ValueError, ArithmeticError):  # an integer of over 4300 digits, an exponent of 10^20
        raise ProblemError(
            f"{path}: a number is too long or too large to read; give numbers of a workable size."
        ) from None


def load_problem(path: str | Path) -> Problem:
    """Read one problem file.

    >>> p = load_problem("problems/q08-point-p.toml")
    >>> p.N, p.k_d[0]
    ((Fraction(-2, 1), Fraction(0, 1), Fraction(2, 1)), Fraction(3, 5))
    """
    origin = STDIN if str(path) == "-" else str(path)
    return problem_from_mapping(read_toml(path), Where(origin))


def problem_from_mapping(data: Mapping, where: Where) -> Problem:
    """Validate a TOML-shaped mapping into a Problem; ``where`` formats error locations."""
    for section in data:
        if section not in SECTIONS:
            raise ProblemError(
                f'{where.origin}: unknown section "[{section}]"; expected one of '
                f"{quoted(SECTIONS)}."
            )
    for section in ("problem", "ambient", "material"):
        if section not in data:
            raise ProblemError(f"{where.origin}: missing section [{section}]; add it.")

    head = check_keys(data["problem"], "problem", where)
    title = head["title"]
    if not isinstance(title, str) or not title.strip():
        raise ProblemError(f"{where('problem', 'title')} must be a non-empty string; give a title.")
    texts = {}
    for key in ("source", "reading"):
        if key in head:
            if not isinstance(head[key], str):
                raise ProblemError(f"{where('problem', key)} is {describe(head[key])}; give text.")
            texts[key] = head[key]
    model = head.get("model", "phong")
    if model not in MODELS:
        raise ProblemError(
            f"{where('problem', 'model')} is {describe(model)}; choose one of {quoted(MODELS)}."
        )
    gate = head.get("gate_specular", True)
    if not isinstance(gate, bool):
        raise ProblemError(
            f"{where('problem', 'gate_specular')} is {describe(gate)}; give true or false."
        )

    ambient = check_keys(data["ambient"], "ambient", where)
    I_a = to_color(ambient["I_a"], where("ambient", "I_a"), "an ambient intensity")

    material = check_keys(data["material"], "material", where)
    k = {
        key: to_color(material[key], where("material", key), "a reflection coefficient")
        for key in ("k_a", "k_d", "k_s")
    }
    n = to_fraction(material["n"], where("material", "n"), "a shininess exponent n ≥ 0")
    if n < 0:
        raise ProblemError(
            f"{where('material', 'n')} is negative; give a shininess exponent n ≥ 0."
        )
    warnings = tuple(
        f"{where('material', key)} is above 1 in a channel: the surface gives out more light "
        "than it receives."
        for key in ("k_a", "k_d", "k_s")
        if any(x > 1 for x in k[key])
    )

    geometry = check_keys(data.get("geometry", {}), "geometry", where)
    # The picture sections, each by its reader; a sweep or a sphere has no single surface point:
    # its reader gives the point the file stands for ("P", and for a sphere "N").
    extra: dict = {}
    stand_in: dict = {}
    for section, (read, point) in PICTURE_SECTIONS.items():
        if section in data:
            extra[section] = read(data[section], lambda key, s=section: where(s, key))
            stand_in.update(point(extra[section], data, where))
    P = (
        to_vector(geometry["P"], where("geometry", "P"), "point", nonzero=False)
        if "P" in geometry
        else stand_in.get("P")
    )
    eye = (
        to_vector(geometry["eye"], where("geometry", "eye"), "eye position", nonzero=False)
        if "eye" in geometry
        else None
    )

    lights_raw = data.get("lights", [])
    if not isinstance(lights_raw, list):
        raise ProblemError(
            f"{where.origin}: [lights] must be an array of tables; write [[lights]]."
        )
    lights = tuple(read_light(raw, i, where, P) for i, raw in enumerate(lights_raw))
    if extra:  # a picture or a sweep computes its points in float64: positions within ±1e30
        for i, light in enumerate(lights):
            if light.position is not None:
                check_points(where("lights", "position", i), light.position, "light position")
        if eye is not None:
            check_points(where("geometry", "eye"), eye, "eye")

    N = stand_in.get("N") or geometry_vector(geometry, "N", where, "surface normal", required=True)
    def named(key: str) -> str:
        return where.name("geometry", key)

    if "V" in geometry and eye is not None:
        raise ProblemError(
            f'{where("geometry", "eye")} given with {named("V")}; give either '
            f"{named('V')} or {named('eye')} and {named('P')}."
        )
    if "V" in geometry:
        V = geometry_vector(geometry, "V", where, "view direction", required=True)
    elif eye is not None:
        if P is None:
            raise ProblemError(
                f'{where("geometry", "eye")} needs {named("P")}; '
                f'{where.add("geometry", "P")} (the surface point).'
            )
        V = sub(eye, P)
        if not any(V):
            raise ProblemError(
                f"{where('geometry', 'eye')} is at P; put the eye off the surface point."
            )
    else:
        raise ProblemError(
            f"{where.missing('geometry', 'V')}; {where.add('geometry', 'V')} (toward the eye), "
            f"or {named('eye')} and {named('P')}."
        )

    if not extra and dot(N, V) < 0:  # a sweep or sphere moves its point: no one N̂·V̂
        warnings += (
            f"{where('geometry', 'V' if 'V' in geometry else 'eye')}: the eye is behind the "
            "surface (N̂·V̂ < 0); a renderer would not show this point (a back face), and the "
            "answer is the formula's alone.",
        )

    expected = read_expected(data["expected"], where) if "expected" in data else None
    if expected is not None and expected.values and "sphere" not in extra:
        key = next(iter(expected.values))
        raise ProblemError(f'{where("expected", key)} needs a [sphere]; remove it or add one.')
    return Problem(
        title=title,
        I_a=I_a,
        n=n,
        N=N,
        V=V,
        lights=lights,
        P=P,
        eye=eye,
        model=model,
        gate_specular=gate,
        expected=expected,
        path=where.origin,
        warnings=warnings,
        sweep=extra.get("sweep"),
        sphere=extra.get("sphere"),
        occluders=extra.get("occluders", ()),
        **k,
        **texts,
    )


def geometry_vector(geometry: dict, key: str, where: Where, what: str, required: bool) -> Vec:
    if key not in geometry:  # from flags, --N is asked for before (problem_from_flags)
        raise ProblemError(f'{where("geometry")} is missing "{key}"; add the {what}.')
    return to_vector(geometry[key], where("geometry", key), what)


def read_light(raw: object, i: int, where: Where, P: Vec | None) -> Light:
    table = check_keys(raw, "lights", where, i)

    def at(key: str) -> str:
        return where("lights", key, i)

    if "I_L" not in table:
        raise ProblemError(f'{where("lights", None, i)} is missing "I_L"; add the light\'s colour.')
    I_L = to_color(table["I_L"], at("I_L"), "a light intensity")
    has_L, has_pos = "L" in table, "position" in table
    if has_L == has_pos:
        fix = "keep one" if has_L else 'add "L" (toward the light) or "position"'
        raise ProblemError(
            f'{where("lights", None, i)} needs exactly one of "L" and "position"; {fix}.'
        )
    L = to_vector(table["L"], at("L"), "light direction") if has_L else None
    position = None
    if has_pos:
        position = to_vector(table["position"], at("position"), "light position", nonzero=False)
        if P is None:
            raise ProblemError(
                f'{at("position")} needs the surface point; {where.add("geometry", "P")}.'
            )
        if position == P:
            raise ProblemError(f"{at('position')} is at P; move the light off the surface point.")
    attenuation = None
    if "attenuation" in table:
        if not has_pos:
            raise ProblemError(
                f'{at("attenuation")} needs a point light; give "position" instead of "L".'
            )
        attenuation = to_triple(table["attenuation"], at("attenuation"), "[a, b, c]", grey=False)
        if any(x < 0 for x in attenuation) or not any(attenuation):
            raise ProblemError(
                f"{at('attenuation')} must be three numbers ≥ 0, not all zero; give [a, b, c]."
            )
    spot = {}
    if "spot_direction" in table or "spot_cutoff" in table or "spot_exponent" in table:
        if "spot_direction" not in table or "spot_cutoff" not in table:
            raise ProblemError(
                f'{where("lights", None, i)} spotlight needs "spot_direction" and "spot_cutoff"; '
                "add both."
            )
        spot["spot_direction"] = to_vector(
            table["spot_direction"], at("spot_direction"), "spot direction"
        )
        cutoff = to_fraction(table["spot_cutoff"], at("spot_cutoff"), "an angle in degrees")
        if not (0 <= cutoff <= 90 or cutoff == 180):
            raise ProblemError(
                f"{at('spot_cutoff')} is {describe(table['spot_cutoff'])}; "  # as written:
                # 90.0000000000000000001 is no 90
                "give an angle from 0 to 90 degrees, or 180."
            )
        spot["spot_cutoff"] = cutoff
        exponent = to_fraction(table.get("spot_exponent", 0), at("spot_exponent"), "a number ≥ 0")
        if exponent < 0:
            raise ProblemError(f"{at('spot_exponent')} is negative; give an exponent ≥ 0.")
        spot["spot_exponent"] = exponent
    in_shadow = table.get("in_shadow", False)
    if not isinstance(in_shadow, bool):
        raise ProblemError(f"{at('in_shadow')} is {describe(in_shadow)}; give true or false.")
    return Light(
        I_L=I_L, L=L, position=position, attenuation=attenuation, in_shadow=in_shadow, **spot
    )


def read_expected(raw: object, where: Where) -> Expected:
    table = check_keys(raw, "expected", where)
    values = {}
    for key in ("I", "I_unclamped"):
        if key in table:
            values[key] = to_color(table[key], where("expected", key), "a colour")
    pixels = {}  # a sphere's darkest and brightest pixel (phongcalc.model.scene)
    for key in ("darkest", "brightest"):
        if key in table:
            pixels[key] = to_color(table[key], where("expected", key), "a colour")
    tolerance = Fraction(1, 200)
    if "tolerance" in table:
        tolerance = to_fraction(
            table["tolerance"], where("expected", "tolerance"), "a tolerance > 0"
        )
        if tolerance <= 0:
            raise ProblemError(
                f"{where('expected', 'tolerance')} must be above 0; give a tolerance."
            )
    return Expected(tolerance=tolerance, values=pixels, **values)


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
        super().__init__("phongcalc eval", FLAG_NAMES)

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


# The picture sections: [sweep], [sphere], [[occluders]] ------------------------------------
SWEEP_KEYS = ("from", "to", "steps")
SPHERE_KEYS = ("center", "radius", "size")
MAX_STEPS = 100_000
MAX_SIZE = 8192
GEOMETRY_LIMIT = Fraction(10) ** 30  # sphere sizes and positions: they must fit float32
EYE_RADII = 10**6  # beyond, the perspective rays' sphere test cancels away in float64



def check_section(raw: object, keys: tuple[str, ...], place, required: tuple[str, ...]) -> dict:
    if not isinstance(raw, dict):
        raise ProblemError(f"{place(None)} is {describe(raw)}; make it a table.")
    for key in raw:
        if key not in keys:
            raise ProblemError(
                f'{place(None)} unknown key "{key}"; expected one of {quoted(keys)}.'
            )
    for key in required:
        if key not in raw:
            raise ProblemError(f'{place(None)} is missing "{key}"; add it.')
    return raw


def read_count(raw: dict, key: str, place, default: int, low: int, high: int, what: str) -> int:
    value = raw.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ProblemError(
            f"{place(key)} is {describe(value)}; give {what}, a whole number from {low} "
            f"to {high}."
        )
    return value


def read_sweep(raw: object, place) -> Sweep:
    """``[sweep]``: ``from``, ``to`` (points) and ``steps``; unknown keys are errors."""
    table = check_section(raw, SWEEP_KEYS, place, ("from", "to"))
    start = to_vector(table["from"], place("from"), "start point", nonzero=False)
    stop = to_vector(table["to"], place("to"), "end point", nonzero=False)
    check_points(place("from"), start, "point")
    check_points(place("to"), stop, "point")
    if start == stop:
        raise ProblemError(f'{place("to")} equals "from"; give a line of nonzero length.')
    steps = read_count(table, "steps", place, 201, 2, MAX_STEPS, "the number of samples")
    return Sweep(start, stop, steps)


def read_sphere(raw: object, place) -> Sphere:
    """``[sphere]``: ``center``, ``radius`` > 0 and ``size`` (pixels a side)."""
    table = check_section(raw, SPHERE_KEYS, place, ("center", "radius"))
    center = to_vector(table["center"], place("center"), "centre", nonzero=False)
    radius = to_fraction(table["radius"], place("radius"), "a radius > 0")
    if radius <= 0:
        raise ProblemError(f"{place('radius')} must be above 0; give the sphere's radius.")
    # The pixels' geometry squares lengths in float64: keep them far from overflow/underflow.
    if not 1 / GEOMETRY_LIMIT <= radius <= GEOMETRY_LIMIT:
        raise ProblemError(f"{place('radius')} is out of range; give a radius from 1e-30 to 1e30.")
    if any(abs(c) > GEOMETRY_LIMIT for c in center):
        raise ProblemError(f"{place('center')} is out of range; give coordinates within ±1e30.")
    size = read_count(table, "size", place, 201, 1, MAX_SIZE, "the image size in pixels")
    return Sphere(center, radius, size)


FLOAT64_LIMIT = Fraction(sys.float_info.max)


def check_points(place, v, what: str, limit: Fraction = FLOAT64_LIMIT) -> None:
    """A point of a picture or a sweep must be a float64 (the points are computed in it); a
    sphere's and an occluder's within ±1e30 (their pixels square lengths)."""
    if any(abs(c) > limit for c in v):
        bound = "±1e30" if limit == GEOMETRY_LIMIT else "±1.7e308 (float64)"
        raise ProblemError(f"{place} is out of range; give {what} coordinates within {bound}.")


def exact_of(x) -> Vec:
    """A float64 vector as exact fractions (the binary value itself)."""
    return tuple(Fraction(float(c)) for c in x)  # type: ignore[return-value]


def sweep_point(sweep: Sweep, data, where) -> dict:
    """The point a sweep file stands for: its first sample. ``[geometry] P`` is an error."""
    geometry = data.get("geometry", {})
    if "sphere" in data:
        raise ProblemError(f"{where.origin}: [sweep] and [sphere] together; give one of them.")
    if "P" in geometry:
        raise ProblemError(
            f'{where("geometry", "P")} is not used by a sweep (the point moves from "from" to '
            '"to"); remove it.'
        )
    return {"P": sweep.start}


def sphere_point(sphere: Sphere, data, where) -> dict:
    """The point a sphere file stands for: the one nearest the eye, with its normal."""
    geometry = data.get("geometry", {})
    for key in ("N", "P"):
        if key in geometry:
            raise ProblemError(
                f"{where('geometry', key)} is not used by a sphere (each pixel has its own); "
                "remove it."
            )
    if "eye" in geometry:
        eye = to_vector(geometry["eye"], where("geometry", "eye"), "eye position", False)
        if any(abs(c) > GEOMETRY_LIMIT for c in eye):
            raise ProblemError(
                f"{where('geometry', 'eye')} is out of range; give coordinates within ±1e30."
            )
        toward = sub(eye, sphere.center)
        if dot(toward, toward) > EYE_RADII**2 * sphere.radius**2:  # float64 sees no sphere there
            raise ProblemError(
                f"{where('geometry', 'eye')} is more than a million radii from the sphere; "
                "move it nearer, or give V for an orthographic view."
            )
        if dot(toward, toward) <= sphere.radius**2:
            raise ProblemError(
                f"{where('geometry', 'eye')} is inside the sphere or on it; put the eye outside."
            )
    elif "V" in geometry:
        toward = to_vector(geometry["V"], where("geometry", "V"), "view direction")
    else:
        raise ProblemError(
            f'{where("geometry")} is missing "eye" or "V"; give the eye (perspective) or V '
            "(orthographic view along −V)."
        )
    # ‖u‖ as BLAS's fused dot product rounds it (u·u one fma at a time), in plain floats, of the
    # direction scaled by a power of two first (1e309 or 1e-330 neither overflows nor vanishes).
    from phongcalc.model.arith import scaled_direction

    u = [float(x) for x in (scaled_direction(toward) if any(toward) else toward)]
    uu = u[0] * u[0]
    for c in u[1:]:
        uu = float(Fraction(c) * Fraction(c) + Fraction(uu))
    size = math.sqrt(uu)
    r = float(sphere.radius)
    front = [float(c) + r * (x / size) for c, x in zip(sphere.center, u, strict=True)]
    return {"P": exact_of(front), "N": toward}


OCCLUDER_KEYS = ("center", "radius")


def read_occluders(raw: object, place) -> tuple[Occluder, ...]:
    """``[[occluders]]``: spheres with ``center`` and ``radius`` > 0 that cast shadows."""
    if not isinstance(raw, list):
        raise ProblemError(f"{place(None)} must be an array of tables; write [[occluders]].")
    out = []
    for i, table in enumerate(raw):
        head = place(None).replace("[occluders]", f"[[occluders]][{i}]")

        def at(key, head=head):
            return f'{head} "{key}"'

        check_section(table, OCCLUDER_KEYS, lambda key, h=head: h, ("center", "radius"))
        center = to_vector(table["center"], at("center"), "centre", nonzero=False)
        radius = to_fraction(table["radius"], at("radius"), "a radius > 0")
        if radius <= 0:
            raise ProblemError(f"{at('radius')} must be above 0; give the occluder's radius.")
        check_points(at("center"), center, "centre", GEOMETRY_LIMIT)
        if not 1 / GEOMETRY_LIMIT <= radius <= GEOMETRY_LIMIT:
            raise ProblemError(
                f"{at('radius')} is out of range; give a radius from 1e-30 to 1e30."
            )
        out.append(Occluder(center, radius))
    return tuple(out)


def occluders_point(occluders, data, where) -> dict:
    """Occluders belong to a picture: they need a [sphere] or a [sweep]."""
    if "sphere" not in data and "sweep" not in data:
        raise ProblemError(
            f"{where.origin}: [[occluders]] needs a [sphere] or a [sweep]; for one point, "
            'give the light "in_shadow = true".'
        )
    return {}


# section → (its reader, the point it stands for)
PICTURE_SECTIONS = {
    "sweep": (read_sweep, sweep_point),
    "sphere": (read_sphere, sphere_point),
    "occluders": (read_occluders, occluders_point),
}
