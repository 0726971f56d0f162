"""``render --explain ROW,COL``: the derivation behind one pixel of a picture.

The pixel's point and normal come from the picture's own geometry (the sphere's exact normal, or
the mesh's triangle and barycentric weights at that pixel); the colour is then derived by the
one engine at that point (:func:`phongcalc.answers.sweep.point_derivation`, in the render's
precision), as for any point problem:

- a sphere's pixel, and **phong** shading: the interpolated point and normal (the normal
  renormalized by the derivation's first step);
- **flat**: the face's centroid and its turned face normal (one colour for the face);
- **gouraud**: the derivation at each of the triangle's three vertices, then the interpolation
  of their unclamped colours with the pixel's weights, I = clamp(w₀I₀ + w₁I₁ + w₂I₂).

:class:`PixelExplanation` holds values only; the text printer shows it
(:mod:`phongcalc.printers.pictures`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from phongcalc.errors import PhongError
from phongcalc.problem import Problem


@dataclass(frozen=True)
class Interpolation:
    """Gouraud shading's last step: I_unclamped = Σ wᵢ·Iᵢ over the vertices, then clamped."""

    weights: tuple[float, float, float]
    colours: tuple[tuple[float, ...], ...]  # each vertex's I_unclamped, as its derivation has it
    I_unclamped: tuple[float, ...]
    I: tuple[float, ...]


@dataclass(frozen=True)
class PixelExplanation:
    """The derivation of one pixel: where it is, what it shows, and how it is shaded."""

    row: int
    col: int
    shading: str  # "sphere", "flat", "gouraud" or "phong"
    subject: str  # "the sphere", "the mesh teapot.obj", …
    triangle: int | None
    weights: tuple[float, float, float] | None
    P: tuple[float, ...]  # the point the colour is derived at (a vertex's for Gouraud: none)
    N: tuple[float, ...]
    parts: tuple[tuple[str, object], ...]  # (label, Derivation)
    interpolation: Interpolation | None = None


def parse_pixel(text: str, size: int) -> tuple[int, int]:
    """``"ROW,COL"`` as two whole numbers inside a picture of ``size``² pixels."""
    parts = text.split(",")
    try:
        row, col = (int(p.strip()) for p in parts) if len(parts) == 2 else (None, None)
    except ValueError:
        row = col = None
    if row is None:
        raise PhongError(f'the pixel "{text}" is not ROW,COL; give two whole numbers, e.g. 24,31.')
    if not (0 <= row < size and 0 <= col < size):
        raise PhongError(
            f"pixel ({row}, {col}) is outside the {size}×{size} picture; give a row and a "
            f"column from 0 to {size - 1}."
        )
    return row, col


def nothing_there(row: int, col: int, subject: str) -> PhongError:
    return PhongError(
        f"pixel ({row}, {col}) shows the background, not {subject}; choose a pixel on it."
    )


def explain_sphere_pixel(problem: Problem, size: int, row: int, col: int, precision: str):
    """The derivation at a pixel of the sphere's own picture (its exact sphere normal)."""
    from phongcalc.answers.sphere import point_problem
    from phongcalc.answers.sweep import point_derivation
    from phongcalc.pictures.image import sphere_geometry

    mask, P, N, *_ = sphere_geometry(problem, size)
    if not mask[row, col]:
        raise nothing_there(row, col, "the sphere")
    k = int(np.count_nonzero(mask.ravel()[: row * size + col]))
    point = point_problem(problem, P[k], N[k], f"at pixel (row {row}, col {col})")
    derivation = point_derivation(point, precision)
    return PixelExplanation(row, col, "sphere", f"the sphere, in its {size}×{size} picture",
                            None, None, floats(P[k]),
                            floats(N[k]), (("the pixel's point", derivation),))


def floats(v) -> tuple[float, ...]:
    return tuple(float(x) for x in v)


def explain_mesh_pixel(view, shading: str, row: int, col: int, precision: str, subject: str):
    """The derivation at a pixel of a mesh's picture (:class:`~phongcalc.pictures.mesh.MeshView`)
    in ``shading``."""
    from phongcalc.answers.sphere import point_problem
    from phongcalc.answers.sweep import point_derivation
    from phongcalc.pictures.mesh import centroids, flat_normals, phong_inputs

    k = view.pixel(row, col)
    if k is None:
        raise nothing_there(row, col, subject)
    problem, mesh = replace(view.problem, reading=None), view.mesh  # the reading: once, above
    tri = int(view.tri[k])
    w = floats(view.w[k])
    where = f"at pixel (row {row}, col {col})"
    if shading == "flat":
        faces = np.array([tri])
        P, N = centroids(view.X, mesh, faces)[0], flat_normals(view.X, mesh, faces)[0]
        point = point_problem(problem, P, N, f"{where}: the centroid of triangle {tri + 1}")
        return PixelExplanation(row, col, shading, subject, tri, w, floats(P), floats(N),
                                (("the face's centroid", point_derivation(point, precision)),))
    if shading == "phong":
        P, N = phong_inputs(view)
        point = point_problem(problem, P[k], N[k], where)
        return PixelExplanation(row, col, shading, subject, tri, w, floats(P[k]), floats(N[k]),
                                (("the interpolated point", point_derivation(point, precision)),))
    parts, colours = [], []
    for c in range(3):
        v, n = int(mesh.triangles[tri, c]), int(mesh.corner_normals[tri, c])
        point = point_problem(problem, view.X[v], mesh.normals[n],
                              f"{where}: vertex {c + 1} of triangle {tri + 1}")
        derivation = point_derivation(point, precision)
        parts.append((f"vertex {c + 1} (vertex {v + 1} of the file)", derivation))
        colours.append(floats(derivation.value("I_unclamped").decimal))
    I_unclamped = tuple(
        float(sum(wi * ci[j] for wi, ci in zip(w, colours, strict=True))) for j in range(3)
    )
    I = tuple(min(1.0, max(0.0, x)) for x in I_unclamped)
    P, N = phong_inputs(view)
    return PixelExplanation(row, col, shading, subject, tri, w, floats(P[k]), floats(N[k]),
                            tuple(parts), Interpolation(w, tuple(colours), I_unclamped, I))
