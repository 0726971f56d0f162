"""The view coordinates a shader's uniforms are in: where the camera is, and how a problem's
scene is moved there.

A GPU lights in view (eye) coordinates: the camera at the origin looking along −z, V̂ =
normalize(−P) for a perspective camera and (0, 0, 1) for an orthographic one. The engine shades
a problem in the problem's own coordinates, with V = eye − P (or the file's V). The two agree
once every position is moved by the view, x ↦ R·(x − E), and every direction turned by it,
d ↦ R·d: a rigid motion, which changes no dot product the model takes. The view is, for

- a problem with a ``[transform]``: the identity: its vectors are in eye space already
  (:mod:`phongcalc.model.transform`, M = V·M_model, the eye at the origin);
- a problem with an eye: the translation by −eye (R the identity: a camera at the eye looking
  along −z, as three.js's camera with no rotation);
- a problem with V alone (an orthographic view along −V): the rotation that turns V to +z.

The demo (:mod:`phongcalc.gpu.demo`) turns its camera to look at its sphere instead, and passes
its own view. Pure Python, so ``phongcalc shader`` loads no numpy.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction

from phongcalc.errors import PhongError
from phongcalc.problem import Problem

IDENTITY = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
ORIGIN = (0.0, 0.0, 0.0)


def unit(v: Sequence[float]) -> tuple[float, ...]:
    """v/‖v‖, scaled to a largest component of 1 first (1e300 and 1e-300 stay in range)."""
    top = max(abs(float(x)) for x in v)
    s = [float(x) / top for x in v]
    length = math.sqrt(sum(x * x for x in s))
    return tuple(x / length for x in s)


def cross(a, b) -> tuple[float, float, float]:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def look_frame(forward: Sequence[float]) -> tuple[tuple[float, ...], ...]:
    """The rotation into a camera's view coordinates: rows right, up and −forward.

    right = forward × ŷ and up = right × forward (−ẑ in ŷ's place when looking along ±y), as
    :func:`phongcalc.pictures.image.camera_for` has them, so a view along −z keeps x, y and z.

    >>> look_frame((0, 0, -1))
    ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    """
    f = unit(forward)
    world_up = (0.0, 0.0, -1.0) if abs(f[1]) > 1 - 1e-12 else (0.0, 1.0, 0.0)
    right = unit(cross(f, world_up))
    rows = (right, cross(right, f), tuple(-x for x in f))
    return tuple(tuple(x + 0.0 for x in row) for row in rows)  # + 0.0: no −0 in a uniform


def shader_view(problem: Problem) -> tuple[tuple, tuple]:
    """``(R, E)``: the view of ``phongcalc shader``'s uniforms (the module's docstring)."""
    if problem.transform is not None:
        return IDENTITY, ORIGIN
    if problem.eye is not None:
        return IDENTITY, tuple(problem.eye)  # exact: x − E is taken before any rounding
    return look_frame(tuple(-float(x) for x in unit(problem.V))), ORIGIN


def turned(R, v) -> list[float]:
    return [sum(float(R[r][c]) * float(v[c]) for c in range(3)) + 0.0 for r in range(3)]


def moved_point(R, x, E) -> list[float]:
    """R·(x − E), the difference taken exactly (a light 1 above a point at 1e19, seen from an
    eye 5 above it, is 4 below the eye, not 0: float64 holds neither 1e19 + 1 nor 1e19 + 5)."""
    return turned(R, [Fraction(a) - Fraction(e) for a, e in zip(x, E, strict=True)])


def view_uniforms(uniforms: dict, R, E, positions: dict | None = None) -> dict:
    """The uniforms in view coordinates: positions R·(x − E) (of the exact ``positions`` by
    uniform name, where given), directions (L, the spot's) R·d; the rest (colours, exponents,
    cosines) as they are."""
    if R == IDENTITY and not any(E):
        return dict(uniforms)
    moved = dict(uniforms)
    positions = positions or {}
    for name, value in uniforms.items():
        if name.startswith("light_position"):
            moved[name] = moved_point(R, positions.get(name, value), E)
        elif name.rstrip("0123456789") in ("L", "spot_direction"):
            moved[name] = turned(R, value)
    return moved


def view_matrix(R, E) -> list[list[float]]:
    """The 4×4 view matrix [R | −R·E] (rows) that takes the problem's coordinates to the
    uniforms': a three.js ``modelViewMatrix`` is this times the model's own matrix."""
    t = turned(R, E)
    rows = [[float(x) + 0.0 for x in R[r]] + [-t[r] + 0.0] for r in range(3)]
    return rows + [[0.0, 0.0, 0.0, 1.0]]


def surface_points(problem: Problem) -> list[tuple[str, tuple]]:
    """The points of the surface a problem states, with their places: P, a triangle's
    vertices, a sphere's center."""
    points = [('[geometry] "P"', problem.P)] if problem.P is not None else []
    if problem.triangle is not None:
        points += [(f'[triangle] "positions"[{k}]', x)
                   for k, x in enumerate(problem.triangle.positions)]
    if problem.sphere is not None:
        points.append(('[sphere] "center"', problem.sphere.center))
    return points


def check_fits(uniforms: dict, moved: dict, limit: float, path: str, points=()) -> None:
    """A uniform the view moved past a shader's 32-bit float (``limit``) is refused: the GPU
    would light with inf (a light at 3e38 seen from an eye at −3e38 is at 6e38 from it); so is
    a surface point (``points``: (place, R·(x − E)) pairs) the GPU would see there."""
    for place, x in points:
        if any(abs(c) > limit for c in x):
            raise PhongError(
                f"{path}: {place} is beyond a shader's 32-bit float (largest 3.4e38) in view "
                "coordinates, the eye at the origin; move the eye nearer the scene."
            )
    keys = {"light_position": "position", "L": "L", "spot_direction": "spot_direction"}
    for name, value in moved.items():
        if value != uniforms[name] and any(abs(x) > limit for x in value):
            stem = name.rstrip("0123456789")
            place = f'[[lights]][{int(name[len(stem):]) - 1}] "{keys[stem]}"'
            raise PhongError(
                f"{path}: {place} is beyond a shader's 32-bit float (largest 3.4e38) in view "
                "coordinates, the eye at the origin; move the eye or the light nearer the scene."
            )
