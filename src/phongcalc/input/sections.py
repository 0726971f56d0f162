"""The picture sections of a problem file: ``[sweep]``, ``[sphere]`` and ``[[occluders]]``.

Each has a reader (its keys, their kinds and limits) and the point the file stands for when it is
solved as one point (a sweep's first sample; a sphere's point nearest the eye, with its normal),
both registered in :data:`PICTURE_SECTIONS` for the loader
(:func:`phongcalc.input.toml.problem_from_mapping`).
The limits keep the pictures' float64 geometry finite: positions within ±1e30 where lengths are
squared, an eye within a million radii.
"""

from __future__ import annotations

import math
import sys
from fractions import Fraction

from phongcalc.errors import ProblemError
from phongcalc.input.values import describe, quoted, to_fraction, to_vector
from phongcalc.problem import Occluder, Sphere, Sweep, Vec, dot, sub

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
