"""The readers of a problem file's sections: each checks its keys and reads its values.

``[problem]``, ``[ambient]``, ``[material]``, ``[[lights]]`` and ``[expected]`` give Problem's
fields; ``[geometry]``'s vectors are read here and resolved (V from the eye, the point a picture
stands for) by the loader, :func:`phongcalc.input.toml.problem_from_mapping`, which calls these
readers in the order a file's errors are reported. The picture sections, ``[sweep]``,
``[sphere]`` and ``[[occluders]]``, each have a reader and the point the file stands for when it
is solved as one point (a sweep's first sample; a sphere's point nearest the eye, with its
normal), registered in :data:`PICTURE_SECTIONS`. Their limits keep the pictures' float64
geometry finite: positions within ±1e30 where lengths are squared, an eye within a million radii.

An unknown key is an error, as a missing one is; every message is one line that starts at the
place (``where``, a :class:`phongcalc.input.toml.Where` or the flags'
:class:`phongcalc.input.flags.FlagWhere`).
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping
from fractions import Fraction
from typing import TYPE_CHECKING

from phongcalc.errors import ProblemError
from phongcalc.input.values import describe, quoted, to_color, to_fraction, to_triple, to_vector
from phongcalc.problem import MODELS, Color, Expected, Light, Occluder, Sphere, Sweep, Vec, dot, sub

if TYPE_CHECKING:
    from phongcalc.input.toml import Where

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
    "transform",
    "triangle",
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


def check_keys(table: object, section: str, where: Where, index: int | None = None) -> dict:
    """A section's table: no key it does not know, every key it needs."""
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


def check_sections(data: Mapping, where: Where) -> None:
    """Only known sections, and the three every problem needs."""
    for section in data:
        if section not in SECTIONS:
            raise ProblemError(
                f'{where.origin}: unknown section "[{section}]"; expected one of '
                f"{quoted(SECTIONS)}."
            )
    for section in ("problem", "ambient", "material"):
        if section not in data:
            raise ProblemError(f"{where.origin}: missing section [{section}]; add it.")


def read_head(raw: object, where: Where) -> dict:
    """``[problem]``: the title, its texts, the model and the specular gate (Problem's fields)."""
    head = check_keys(raw, "problem", where)
    title = head["title"]
    if not isinstance(title, str) or not title.strip():
        raise ProblemError(f"{where('problem', 'title')} must be a non-empty string; give a title.")
    fields = {"title": title}
    for key in ("source", "reading"):
        if key in head:
            if not isinstance(head[key], str):
                raise ProblemError(f"{where('problem', key)} is {describe(head[key])}; give text.")
            fields[key] = head[key]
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
    return {**fields, "model": model, "gate_specular": gate}


def read_ambient(raw: object, where: Where) -> Color:
    """``[ambient]``: I_a."""
    ambient = check_keys(raw, "ambient", where)
    return to_color(ambient["I_a"], where("ambient", "I_a"), "an ambient intensity")


def read_material(raw: object, where: Where) -> tuple[dict, tuple[str, ...]]:
    """``[material]``: k_a, k_d, k_s and n (Problem's fields), and a warning for each k above 1."""
    material = check_keys(raw, "material", where)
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
    return {**k, "n": n}, warnings


def read_lights(raw: object, where: Where, P: Vec | None, P_name: str = "P") -> tuple[Light, ...]:
    """``[[lights]]``: each light by :func:`read_light` (a point light needs the point P;
    ``P_name`` is what the file calls it: a triangle's point asked, a sweep's first point)."""
    if not isinstance(raw, list):
        raise ProblemError(
            f"{where.origin}: [lights] must be an array of tables; write [[lights]]."
        )
    return tuple(read_light(table, i, where, P, P_name) for i, table in enumerate(raw))


def read_light(raw: object, i: int, where: Where, P: Vec | None, P_name: str = "P") -> Light:
    table = check_keys(raw, "lights", where, i)

    def at(key: str) -> str:
        return where("lights", key, i)

    if "I_L" not in table:
        raise ProblemError(f'{where("lights", None, i)} is missing "I_L"; add the light\'s colour.')
    I_L = to_color(table["I_L"], where("lights", "I_L", i), "a light intensity")
    has_L, has_pos = "L" in table, "position" in table
    if has_L == has_pos:
        fix = "keep one" if has_L else 'add "L" (toward the light) or "position"'
        raise ProblemError(
            f'{where("lights", None, i)} needs exactly one of "L" and "position"; {fix}.'
        )
    L = to_vector(table["L"], where("lights", "L", i), "light direction") if has_L else None
    position = None
    if has_pos:
        position = to_vector(table["position"], at("position"), "light position", nonzero=False)
        if P is None:
            raise ProblemError(
                f'{at("position")} needs the surface point; {where.add("geometry", "P")}.'
            )
        if position == P:
            raise ProblemError(
                f"{at('position')} is at {P_name}; move the light off the surface point."
            )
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


def geometry_vector(geometry: dict, key: str, where: Where, what: str, required: bool) -> Vec:
    if key not in geometry:  # flags ask for --N before (flags.problem_from_flags)
        raise ProblemError(f'{where("geometry")} is missing "{key}"; add the {what}.')
    return to_vector(geometry[key], where("geometry", key), what)


def read_expected(raw: object, where: Where) -> Expected:
    table = check_keys(raw, "expected", where)
    values = {}
    for key in ("I", "I_unclamped"):
        if key in table:
            values[key] = to_color(table[key], where("expected", key), "a colour")
    pixels = {}  # a sphere's darkest and brightest pixel (phongcalc.answers.sphere)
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
