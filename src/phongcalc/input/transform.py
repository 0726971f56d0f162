"""The readers of ``[transform]`` and ``[triangle]``, and the eye space a transform gives.

``[transform]``: ``model`` (4×4, row-major, acting on column vectors; default the identity) and
either ``view`` (4×4) or ``look_at = { eye, target, up }``. ``[geometry] P`` and ``N`` are then in
object space and the lights in world space; the loader (:func:`phongcalc.input.toml.
problem_from_mapping`) puts the Problem's vectors in eye space with :func:`eye_space`, exactly.

``[triangle]``: ``positions`` and ``normals`` (three each), ``at`` (barycentric weights that sum
to 1 exactly) and ``shading`` (:data:`phongcalc.problem.SHADINGS`); the eye is
``[geometry] eye``. The Problem's own point is Phong shading's: P = Σ wᵢpᵢ, N = Σ wᵢnᵢ.
"""

from __future__ import annotations

import sys
from dataclasses import replace
from fractions import Fraction

from phongcalc.errors import ProblemError
from phongcalc.input.sections import check_section
from phongcalc.input.values import describe, quoted, to_fraction, to_vector
from phongcalc.model import transform as tf
from phongcalc.printers.numbers import fraction_text
from phongcalc.problem import SHADINGS, Light, Transform, Triangle, Vec, cross, dot, sub

TRANSFORM_KEYS = ("model", "view", "look_at")
LOOK_AT_KEYS = ("eye", "target", "up")
TRIANGLE_KEYS = ("positions", "normals", "at", "shading")


def in_range(numbers, place: str, what: str) -> None:
    """Matrix entries and a triangle's vertices within the sphere's range: 0, or 1e-30 to 1e30
    in size. Their products (a determinant, a cross product, an eye-space point) must stay
    finite and nonzero in float64, where each precision but exact computes them."""
    from phongcalc.input.sections import GEOMETRY_LIMIT

    if any(x and not 1 / GEOMETRY_LIMIT <= abs(x) <= GEOMETRY_LIMIT for x in numbers):
        raise ProblemError(
            f"{place} is out of range; give {what} of 0 or of size 1e-30 to 1e30 (scale the "
            "scene)."
        )


def read_matrix(value, place: str) -> tuple:
    """A 4×4 affine matrix, row-major: four rows of four numbers, the last 0, 0, 0, 1."""
    shape = "a 4×4 matrix as four rows of four numbers, [[…], […], […], [0, 0, 0, 1]]"
    if not isinstance(value, list) or len(value) != 4:
        raise ProblemError(f"{place} is {describe(value)}; give {shape}.")
    rows = []
    for i, row in enumerate(value):
        if not isinstance(row, list) or len(row) != 4:
            raise ProblemError(f"{place}[{i}] is {describe(row)}; give {shape}.")
        rows.append(tuple(to_fraction(x, f"{place}[{i}][{j}]") for j, x in enumerate(row)))
        in_range(rows[-1], f"{place}[{i}]", "entries")
    M = tuple(rows)
    if not tf.is_affine(M):
        raise ProblemError(
            f"{place}[3] is not [0, 0, 0, 1]; give an affine matrix (lighting is done in eye "
            "space, before any projection)."
        )
    if tf.det3(tf.upper3(M)) == 0:
        raise ProblemError(
            f"{place} is singular (its upper 3×3 has determinant 0), so no normal matrix "
            "exists; give an invertible matrix."
        )
    return M


def read_look_at(value, place) -> tuple[tuple, tuple[Vec, Vec, Vec]]:
    """``look_at = { eye, target, up }``: the view matrix (gluLookAt), exact."""
    table = check_section(value, LOOK_AT_KEYS, lambda key: place, LOOK_AT_KEYS)
    eye, target, up = (
        to_vector(table[k], f"{place}.{k}", what, nonzero=k == "up")
        for k, what in zip(LOOK_AT_KEYS, ("camera position", "point looked at", "up direction"),
                           strict=True)
    )
    if eye == target:
        raise ProblemError(f"{place}.target is at the eye; look at a point away from the camera.")
    f = sub(target, eye)
    if not any(cross(f, up)):
        raise ProblemError(
            f"{place}.up is parallel to target − eye; give an up direction across the view."
        )
    view = tf.look_at(eye, target, up)
    if view is None:
        raise ProblemError(
            f"{place} gives a camera whose axes have irrational lengths (‖target − eye‖ or "
            "‖(target − eye) × up‖ is not a rational number), so eye space is not exact; "
            "choose target − eye and up with rational lengths (e.g. [0, 0, -5] or [3, 0, -4]), "
            'or give "view" as a 4×4 matrix.'
        )
    return view, (eye, target, up)


def read_transform(raw, where) -> dict:
    """``[transform]``: the model and view matrices, M = V·M_model and the normal matrix."""

    def place(key):
        return where("transform", key)

    table = check_section(raw, TRANSFORM_KEYS, place, ())
    if ("view" in table) == ("look_at" in table):
        fix = "keep one" if "view" in table else 'add "view" (4×4) or "look_at"'
        raise ProblemError(f'{place(None)} needs exactly one of "view" and "look_at"; {fix}.')
    model = read_matrix(table["model"], place("model")) if "model" in table else tf.identity()
    look = None
    if "view" in table:
        view = read_matrix(table["view"], place("view"))
    else:
        view, look = read_look_at(table["look_at"], place("look_at"))
    M = tf.matmul(view, model)
    if tf.det3(tf.upper3(M)) == 0:  # cannot happen for invertible factors; kept as a guard
        raise ProblemError(
            f"{place(None)} gives a singular model-view matrix; give invertible ones."
        )
    return {"model": model, "view": view, "model_view": M,
            "normal_matrix": tf.normal_matrix(M), "look_at": look}


def world_point(parts: dict, P: Vec) -> Vec:
    """P in world space (M_model·P): where the lights are given."""
    return tf.apply_point(parts["model"], P)


def eye_space(parts: dict, P: Vec, N: Vec, lights: tuple[Light, ...], where) -> dict:
    """The Problem's fields in eye space, exactly (:func:`phongcalc.model.transform.
    eye_geometry` over fractions): P = M·P, N = (M₃ₓ₃⁻¹)ᵀ·N, V = −P, the eye at the origin, each
    light through the view (a position by V, a direction and a spot direction by V₃ₓ₃), with
    the :class:`~phongcalc.problem.Transform` that records the way there."""
    record = Transform(
        model=parts["model"], view=parts["view"], model_view=parts["model_view"],
        normal_matrix=parts["normal_matrix"], P=P, N=N, lights=lights, look_at=parts["look_at"],
    )
    g = tf.eye_geometry(record, Fraction)
    limit = Fraction(sys.float_info.max) / 4  # room for V = −P and a light's P − position
    for name, vectors in (("P", [g["P"]]), ("N", [g["N"]]),
                          ("lights", [v for v in (*g["positions"], *g["L"]) if v is not None])):
        if any(abs(x) > limit for v in vectors for x in v):
            raise ProblemError(
                f"{where('transform', None)} puts {name} beyond float64's range in eye space "
                "(±4e307); scale the scene or the matrices down."
            )
    if not any(g["P"]):
        raise ProblemError(
            f'{where("geometry", "P")} is at the camera (the origin of eye space); move the '
            "camera or the point."
        )
    eye_lights = []
    for light, position, L in zip(lights, g["positions"], g["L"], strict=True):
        change = {"position": position} if position is not None else {"L": L}
        if light.spot_direction is not None:
            change["spot_direction"] = tf.apply_vector(record.view, light.spot_direction)
        eye_lights.append(replace(light, **change))
    zero = (Fraction(0),) * 3
    return {"P": g["P"], "N": g["N"], "V": g["V"], "eye": zero, "lights": tuple(eye_lights),
            "transform": record}


def read_triangle(raw, where) -> Triangle:
    """``[triangle]``: positions, normals, the weights ``at`` and the shading modes asked."""

    def place(key):
        return where("triangle", key)

    table = check_section(raw, TRIANGLE_KEYS, place, ("positions", "normals", "at"))
    three = {}
    for key, what in (("positions", "vertex position"), ("normals", "vertex normal")):
        value = table[key]
        if not isinstance(value, list) or len(value) != 3:
            raise ProblemError(
                f"{place(key)} is {describe(value)}; give three {what}s as [[x, y, z], …]."
            )
        three[key] = tuple(
            to_vector(v, f"{place(key)}[{i}]", what, nonzero=key == "normals")
            for i, v in enumerate(value)
        )
        for i, v in enumerate(three[key]):
            in_range(v, f"{place(key)}[{i}]", "coordinates")
    at = table["at"]
    if not isinstance(at, list) or len(at) != 3:
        raise ProblemError(f"{place('at')} is {describe(at)}; give three weights [w0, w1, w2].")
    w = tuple(to_fraction(x, f"{place('at')}[{i}]", "a weight") for i, x in enumerate(at))
    if any(x < 0 for x in w):
        raise ProblemError(
            f"{place('at')} has a negative weight; give weights from 0 to 1 (a point of the face)."
        )
    if sum(w) != 1:
        total = fraction_text(sum(w))
        if total in ("1", "1.0"):  # a sum within 17 digits of 1: how far off it is
            off = sum(w) - 1
            total = f"1 {'+' if off > 0 else '−'} {fraction_text(abs(off))}"
        raise ProblemError(
            f"{place('at')} sums to {total}, not 1; give barycentric weights that sum to 1 "
            "exactly."
        )
    shading = table.get("shading", "all")
    if shading not in SHADINGS:
        raise ProblemError(
            f"{place('shading')} is {describe(shading)}; choose one of {quoted(SHADINGS)}."
        )
    p0, p1, p2 = three["positions"]
    face = cross(sub(p1, p0), sub(p2, p0))
    if not any(face):
        raise ProblemError(
            f"{place('positions')} lie on one line (a degenerate triangle); give three "
            "points that span a face."
        )
    total = tuple(sum(n[c] for n in three["normals"]) for c in range(3))
    if dot(face, total) == 0:
        raise ProblemError(
            f"{place('normals')} sum to a vector in the face's plane, so the face has no front "
            "side; give vertex normals that lean to one side of the face."
        )
    tri = Triangle(three["positions"], three["normals"], w, shading)
    if not any(interpolate(tri.normals, w)):
        raise ProblemError(
            f"{place('at')} gives an interpolated normal Σ wᵢnᵢ of zero length; give other "
            "weights or normals."
        )
    return tri


def interpolate(vectors, w) -> Vec:
    """Σ wᵢvᵢ."""
    return tuple(sum(wi * v[c] for wi, v in zip(w, vectors, strict=True)) for c in range(3))


def triangle_point(tri: Triangle, geometry: dict, where) -> dict:
    """The point a triangle stands for: Phong shading's P = Σ wᵢpᵢ and N = Σ wᵢnᵢ, V = eye − P.
    ``[geometry]`` gives only the eye."""
    for key in ("N", "P", "V"):
        if key in geometry:
            raise ProblemError(
                f"{where('geometry', key)} is not used by a triangle (its vertices give the "
                'point and the normal); remove it and give "eye".'
            )
    if "eye" not in geometry:
        raise ProblemError(f'{where("geometry")} is missing "eye"; add the eye position.')
    eye = to_vector(geometry["eye"], where("geometry", "eye"), "eye position", nonzero=False)
    P = interpolate(tri.positions, tri.at)
    centroid = interpolate(tri.positions, (Fraction(1, 3),) * 3)
    for point, what in ((P, "the point asked"), (centroid, "the centroid"),
                        *((p, f"vertex {i}") for i, p in enumerate(tri.positions))):
        if point == eye:
            raise ProblemError(
                f"{where('geometry', 'eye')} is at {what} of the triangle; put the eye off "
                "the face."
            )
    return {"P": P, "N": interpolate(tri.normals, tri.at), "eye": eye}


def point_name(where, triangle, extra: dict, has_P: bool, transformed: bool) -> str:
    """The surface point as the file gives it, for a message about it ("is at …"): its
    ``[geometry] P`` (with a transform, M_model·P in world space, where the lights are), or,
    in a file without P, what stands for it: the triangle's point asked, the sweep's first
    point, the sphere's point nearest the eye."""
    def key(section: str, name: str) -> str:  # a file's [section] "key", or P's flag
        said = where.name(section, name)
        return f"{name} ({said})" if said.startswith("-") else f"[{section}] {said}"

    if triangle is not None:
        return f"the triangle's point asked (Σ wᵢpᵢ at the weights {key('triangle', 'at')})"
    if "sweep" in extra:
        return f"the sweep's first point ({key('sweep', 'from')})"
    if "sphere" in extra:
        return "the sphere's point nearest the eye (the point a [sphere] file stands for)"
    if transformed:
        return f"{key('geometry', 'P')} (in world space: M_model·P)"
    return key("geometry", "P") if has_P else "P"


def check_transform_geometry(geometry: dict, extra: dict, where) -> None:
    """With ``[transform]``, [geometry] gives P and N in object space; the eye is the camera."""
    if extra:
        raise ProblemError(
            f"{where.origin}: [transform] and [{next(iter(extra))}] together; give one point "
            "with a transform, or the picture in eye coordinates."
        )
    for key in ("V", "eye"):
        if key in geometry:
            raise ProblemError(
                f"{where('geometry', key)} is not used with [transform] (the camera is its "
                '"view" or "look_at", at the origin of eye space); remove it.'
            )
    for key, what in (("P", "surface point (object space)"), ("N", "surface normal")):
        if key not in geometry:
            raise ProblemError(f'{where("geometry")} is missing "{key}"; add the {what}.')


def check_triangle_lights(tri: Triangle, lights, where) -> None:
    """A point light at a vertex or at the centroid leaves a mode with no direction to it."""
    centroid = interpolate(tri.positions, (Fraction(1, 3),) * 3)
    for i, light in enumerate(lights):
        for point, what in ((centroid, "the centroid"),
                            *((p, f"vertex {k}") for k, p in enumerate(tri.positions))):
            if light.position == point:
                raise ProblemError(
                    f"{where('lights', 'position', i)} is at {what} of the triangle; move the "
                    "light off the face."
                )
