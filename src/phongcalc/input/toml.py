"""Read problem files into :class:`~phongcalc.problem.Problem`, strictly.

The loader reads a file (or standard input) as TOML with every number an exact decimal, then
checks each section: its keys (an unknown or missing key is an error), each value by its reader
(:mod:`phongcalc.input.values`), the picture sections by theirs (:mod:`phongcalc.input.sections`).
Every error is one line that names the place and the fix. The command line's flags become the same
mapping in :mod:`phongcalc.input.flags`.
"""

from __future__ import annotations

import sys
import tomllib
from collections.abc import Mapping
from decimal import Decimal
from fractions import Fraction
from pathlib import Path

from phongcalc.errors import ProblemError
from phongcalc.input.sections import PICTURE_SECTIONS, check_points
from phongcalc.input.values import describe, quoted, to_color, to_fraction, to_triple, to_vector
from phongcalc.problem import (
    MODELS,
    Expected,
    Light,
    Problem,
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


class Where:
    """Formats the place of a value: ``file: [section] "key"``.

    :class:`phongcalc.input.flags.FlagWhere` names flags instead, through the same four methods.
    """

    def __init__(self, origin: str):
        self.origin = origin

    def __call__(self, section: str, key: str | None = None, index: int | None = None) -> str:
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
    if key not in geometry:  # flags ask for --N before (flags.problem_from_flags)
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
    pixels = {}  # a sphere's darkest and brightest pixel (phongcalc.answers.records)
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
