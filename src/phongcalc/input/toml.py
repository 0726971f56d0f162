"""Read problem files into :class:`~phongcalc.problem.Problem`, strictly.

The loader reads a file (or standard input) as TOML with every number an exact decimal
(:func:`read_toml`), then builds the Problem section by section (:func:`problem_from_mapping`):
each section's reader (:mod:`phongcalc.input.sections`) checks its keys and reads its values
(:mod:`phongcalc.input.values`); the loader resolves what spans sections (V from the eye and P,
the point a sweep or a sphere stands for, the back-face warning). Every error is one line that
names the place and the fix. The command line's flags become the same mapping in
:mod:`phongcalc.input.flags`.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from decimal import Decimal
from pathlib import Path

import tomli

from phongcalc.errors import ProblemError
from phongcalc.input.sections import (
    PICTURE_SECTIONS,
    check_keys,
    check_points,
    check_sections,
    geometry_vector,
    read_ambient,
    read_expected,
    read_head,
    read_lights,
    read_material,
)
from phongcalc.input.transform import (
    check_transform_geometry,
    check_triangle_lights,
    eye_space,
    point_name,
    read_transform,
    read_triangle,
    triangle_point,
    world_point,
)
from phongcalc.input.values import to_vector
from phongcalc.problem import Problem, Vec, dot, sub


class Where:
    """Formats the place of a value: ``file: [section] "key"``.

    :class:`phongcalc.input.flags.FlagWhere` names flags instead, through the same four methods.
    """

    def __init__(self, origin: str):
        self.origin = origin

    def __call__(self, section: str, key: str | None = None, index: int | None = None) -> str:
        if index is None:
            return f'{self.origin}: [{section}] "{key}"' if key else f"{self.origin}: [{section}]"
        if key:
            return f'{self.origin}: [[{section}]][{index}] "{key}"'
        return f"{self.origin}: [[{section}]][{index}]"

    def name(self, section: str, key: str) -> str:
        """A key as the reader wrote it: ``"P"`` in a file, ``--P`` as flags."""
        return f'"{key}"'

    def add(self, section: str, key: str) -> str:
        """How to give a missing key: ``add "P" to [geometry]``, or ``give --P X,Y,Z``."""
        return f'add "{key}" to [{section}]'

    def missing(self, section: str, key: str) -> str:
        """``FILE: [geometry] is missing "V"``, or ``phongcalc eval: missing --V``."""
        return f'{self(section)} is missing "{key}"'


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
        if sys.stdin is None:  # started with standard input closed (<&-)
            raise ProblemError(
                f"{path}: standard input is closed; give a problem file or pipe one in."
            )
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
    return parse_toml(text, path)


def parse_toml(text: str, path: str | Path) -> dict:
    """TOML text (a file's, or a string of one) as :func:`read_toml` reads it; errors name
    ``path``.

    Read by tomli 2.3, the TOML 1.0 parser that the standard library's tomllib is a copy of,
    from its compiled wheel (pyproject.toml says why): the same mapping and the same syntax
    errors, in half the time."""
    text = text.removeprefix("\ufeff")  # a UTF-8 byte-order mark, as editors on Windows write
    try:
        return tomli.loads(text, parse_float=Decimal)
    except tomli.TOMLDecodeError as exc:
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
    from phongcalc.input.bundled import shown

    origin = STDIN if str(path) == "-" else shown(path)  # a bundled one by name, not folder
    return problem_from_mapping(read_toml(path), Where(origin))


def problem_from_mapping(data: Mapping, where: Where) -> Problem:
    """Validate a TOML-shaped mapping into a Problem; ``where`` formats error locations."""
    check_sections(data, where)
    head = read_head(data["problem"], where)
    I_a = read_ambient(data["ambient"], where)
    material, warnings = read_material(data["material"], where)

    geometry = check_keys(data.get("geometry", {}), "geometry", where)
    # The picture sections, each by its reader; a sweep or a sphere has no single surface point:
    # its reader gives the point the file stands for ("P", and for a sphere "N").
    extra: dict = {}
    stand_in: dict = {}
    for section, (read, point) in PICTURE_SECTIONS.items():
        if section in data:
            extra[section] = read(data[section], lambda key, s=section: where(s, key))
            stand_in.update(point(extra[section], data, where))
    parts = read_transform(data["transform"], where) if "transform" in data else None
    triangle = read_triangle(data["triangle"], where) if "triangle" in data else None
    if triangle is not None:
        if extra or parts is not None:
            other = "[transform]" if parts is not None else f"[{next(iter(extra))}]"
            raise ProblemError(
                f"{where.origin}: [triangle] and {other} together; give the triangle in eye "
                "coordinates on its own."
            )
        stand_in.update(triangle_point(triangle, geometry, where))
    if parts is not None:
        check_transform_geometry(geometry, extra, where)
    P = (
        to_vector(geometry["P"], where("geometry", "P"), "point", nonzero=False)
        if "P" in geometry
        else stand_in.get("P")
    )
    eye = (
        to_vector(geometry["eye"], where("geometry", "eye"), "eye position", nonzero=False)
        if "eye" in geometry
        else stand_in.get("eye")
    )

    P_world = P if parts is None else world_point(parts, P)
    P_name = point_name(where, triangle, extra, "P" in geometry, parts is not None)
    lights = read_lights(data.get("lights", []), where, P_world, P_name)
    if triangle is not None:
        check_triangle_lights(triangle, lights, where)
    if extra:  # a picture or a sweep computes its points in float64: positions within ±1e30
        for i, light in enumerate(lights):
            if light.position is not None:
                check_points(where("lights", "position", i), light.position, "light position")
        if eye is not None:
            check_points(where("geometry", "eye"), eye, "eye")

    N = stand_in.get("N") or geometry_vector(geometry, "N", where, "surface normal", required=True)

    fields: dict = {"triangle": triangle}
    if parts is None:
        V = view_direction(geometry, eye, P, where, P_name)
    else:  # the Problem's vectors in eye space; the transform records the way there
        fields = eye_space(parts, P, N, lights, where)
        P, N, V, eye, lights = (fields.pop(k) for k in ("P", "N", "V", "eye", "lights"))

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
        I_a=I_a,
        N=N,
        V=V,
        lights=lights,
        P=P,
        eye=eye,
        expected=expected,
        path=where.origin,
        warnings=warnings,
        sweep=extra.get("sweep"),
        sphere=extra.get("sphere"),
        occluders=extra.get("occluders", ()),
        **fields,
        **head,
        **material,
    )


def view_direction(
    geometry: dict, eye: Vec | None, P: Vec | None, where: Where, P_name: str = "P"
) -> Vec:
    """V, toward the eye: ``[geometry] V``, or eye − P; either one, never both."""

    def named(key: str) -> str:
        return where.name("geometry", key)

    if "V" in geometry and eye is not None:
        raise ProblemError(
            f'{where("geometry", "eye")} given with {named("V")}; give either '
            f"{named('V')} or {named('eye')} and {named('P')}."
        )
    if "V" in geometry:
        return geometry_vector(geometry, "V", where, "view direction", required=True)
    if eye is not None:
        if P is None:
            raise ProblemError(
                f'{where("geometry", "eye")} needs {named("P")}; '
                f'{where.add("geometry", "P")} (the surface point).'
            )
        V = sub(eye, P)
        if not any(V):
            raise ProblemError(
                f"{where('geometry', 'eye')} is at {P_name}; put the eye off the surface point."
            )
        return V
    raise ProblemError(
        f"{where.missing('geometry', 'V')}; {where.add('geometry', 'V')} (toward the eye), "
        f"or {named('eye')} and {named('P')}."
    )
