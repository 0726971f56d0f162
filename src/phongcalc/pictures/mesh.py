"""Meshes in a picture: the z-buffer feeds the batch path, in flat, Gouraud or Phong shading.

The mesh (read by :func:`phongcalc.input.obj.read_obj`) takes the place of a sphere problem's
sphere: it is centred on the sphere's centre and scaled so that its farthest vertex lies on the
sphere, then seen by the same camera (:func:`phongcalc.pictures.image.camera_for`). Each pixel
keeps the nearest triangle (:func:`phongcalc.pictures.raster.zbuffer`) and its barycentric
weights there, perspective-correct in a perspective view. Shading, as in ``docs/model.md``:

- **phong** (the default): position and normal interpolated with the weights, the normal
  renormalized, the full model at that point;
- **flat**: the face normal (p₁ − p₀) × (p₂ − p₀), turned to the side of the sum of the vertex
  normals (kept as wound where it is perpendicular to that sum), lit at the centroid with V from
  the eye to the centroid: one colour per face;
- **gouraud**: the full model at each vertex (its position, its normal, V from the eye to it),
  the unclamped colours interpolated with the weights, then clamped for display.

Every colour comes from the batch path (:func:`phongcalc.model.batch.shade_image`, the engine's
model); nothing here computes a term of the model. A sphere problem's own sphere can be drawn the
same way as a mesh (:func:`uv_sphere`, ``render --tessellate N``).

References: the rasterizer of ssloy/tinyrenderer, lessons 2 and 3; H. Gouraud, "Continuous
shading of curved surfaces", IEEE Trans. Computers C-20 (1971); B. T. Phong, "Illumination for
computer generated pictures", CACM 18 (1975).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from phongcalc.errors import ProblemError
from phongcalc.input.obj import Mesh, ObjError, power_of_two_exponent, scale_by_power_of_two
from phongcalc.model.samples import light_arrays
from phongcalc.pictures.image import Camera, camera_for, check_memory, colours_at, compose
from phongcalc.pictures.raster import zbuffer
from phongcalc.printers.numbers import count_text
from phongcalc.problem import Problem

SHADINGS = ("flat", "gouraud", "phong")


def placed(mesh: Mesh, center: np.ndarray, radius: float) -> np.ndarray:
    """The mesh's vertices moved and scaled into the sphere (centre, radius)."""
    used = np.zeros(len(mesh.vertices), dtype=bool)
    used[mesh.triangles.ravel()] = True  # the vertices of some triangle, in order
    used = mesh.vertices[used]
    e = power_of_two_exponent(used)  # exact: huge or tiny coordinates stay finite below
    used = scale_by_power_of_two(used, e)
    middle = (used.min(axis=0) + used.max(axis=0)) / 2
    reach = float(np.max(np.linalg.norm(used - middle, axis=-1)))
    if reach == 0:
        raise ObjError("the mesh is a single point; give a mesh with extent.")
    return center + (scale_by_power_of_two(mesh.vertices, e) - middle) * (radius / reach)


def uv_sphere(center, radius: float, bands: int) -> Mesh:
    """A sphere as a mesh: ``bands`` bands of latitude, 2·bands segments of longitude, its
    vertices on the sphere and each vertex normal the sphere's (the unit radius there).

    Counter-clockwise seen from outside, as OBJ has it; the poles are fans of triangles.

    >>> m = uv_sphere([0, 0, 0], 1.0, 2)
    >>> m.vertices.shape, m.triangles.shape  # 2 poles and a ring of 4; 8 triangles
    ((6, 3), (8, 3))
    """
    bands = max(2, int(bands))
    around = 2 * bands
    theta = np.pi * np.arange(1, bands) / bands  # the rings, from the north pole
    phi = 2 * np.pi * np.arange(around) / around
    T, F = np.meshgrid(theta, phi, indexing="ij")
    ring = np.stack([np.sin(T) * np.cos(F), np.cos(T), -np.sin(T) * np.sin(F)], -1).reshape(-1, 3)
    unit = np.concatenate([[[0.0, 1.0, 0.0]], ring, [[0.0, -1.0, 0.0]]])
    at = 1 + np.arange(ring.shape[0]).reshape(bands - 1, around)
    nxt = np.roll(at, -1, axis=1)
    south = len(unit) - 1
    north_fan = np.stack([np.zeros(around, np.int64), at[0], nxt[0]], -1)
    quads = [np.stack([at[:-1], at[1:], nxt[1:]], -1), np.stack([at[:-1], nxt[1:], nxt[:-1]], -1)]
    body = np.concatenate([q.reshape(-1, 3) for q in quads])
    south_fan = np.stack([np.full(around, south), nxt[-1], at[-1]], -1)
    triangles = np.concatenate([north_fan, body, south_fan]).astype(np.int64)
    vertices = np.asarray(center, dtype=np.float64) + radius * unit
    return Mesh(vertices, triangles, unit, triangles.copy())


@dataclass(frozen=True)
class MeshView:
    """A mesh seen by a sphere problem's camera: for each pixel that sees it (row-major, as
    ``mask``), its triangle ``tri`` (k,) and barycentric weights ``w`` (k, 3)."""

    problem: Problem
    mesh: Mesh
    camera: Camera
    X: np.ndarray  # the vertices, placed in the scene
    mask: np.ndarray  # (size, size)
    tri: np.ndarray
    w: np.ndarray

    @property
    def corners(self) -> np.ndarray:
        """The placed corners of each visible pixel's triangle (k, 3, 3)."""
        return self.X[self.mesh.triangles[self.tri]]

    def pixel(self, row: int, col: int) -> int | None:
        """The index among the visible pixels of (row, col), or None where the mesh is not."""
        if not self.mask[row, col]:
            return None
        return int(np.count_nonzero(self.mask.ravel()[: row * self.mask.shape[1] + col]))


def mesh_view(problem: Problem, mesh: Mesh, size: int, place: bool = True) -> MeshView:
    """Rasterize the mesh (placed in the sphere unless ``place`` is False) at ``size``²."""
    if problem.sphere is None:
        raise ProblemError(
            f"{problem.path}: has no [sphere], whose place a mesh takes; add [sphere] center "
            "and radius."
        )
    camera = camera_for(problem, occluders=False)  # occluders only cast shadows here
    X = placed(mesh, camera.center, camera.radius) if place else mesh.vertices
    origin = camera.eye if camera.perspective else camera.center
    rel = X - origin
    depth = rel @ camera.forward
    if camera.perspective:
        scale = depth * camera.tan_half
        sx, sy = (rel @ camera.right) / scale, (rel @ camera.up) / scale
    else:
        sx, sy = (rel @ camera.right) / camera.radius, (rel @ camera.up) / camera.radius
    # Pixel coordinates of the vertices: column from the left, row from the top (centres at k).
    col = (sx + 1) / 2 * size - 0.5
    row = (1 - sy) / 2 * size - 0.5
    T = mesh.triangles
    from phongcalc.progress import working  # a line on a terminal only, for a large mesh

    with working(f"rasterising {count_text(len(T))} triangles", total=len(T)) as tick:
        owner, weights = zbuffer(col[T], row[T], depth[T], camera.perspective, size, tick,
                                 (col, row))
    mask = (owner >= 0).reshape(size, size)
    visible = owner >= 0
    return MeshView(problem, mesh, camera, X, mask, owner[visible], weights[visible])


def phong_inputs(view: MeshView):
    """``(P, N)`` at each visible pixel: the interpolated position and corner normal (not unit;
    where opposite corner normals cancel, the face's own (b − a) × (c − a))."""
    mesh, tri, w = view.mesh, view.tri, view.w
    P = np.einsum("kc,kcx->kx", w, view.corners)
    N = np.einsum("kc,kcx->kx", w, mesh.normals[mesh.corner_normals[tri]])
    cancel = np.all(N == 0, axis=-1)
    if np.any(cancel):
        a, b, c = (view.X[mesh.triangles[tri[cancel], k]] for k in range(3))
        N[cancel] = np.cross(b - a, c - a)
    return P, N


def flat_normals(X: np.ndarray, mesh: Mesh, faces: np.ndarray) -> np.ndarray:
    """Each face's (p₁ − p₀) × (p₂ − p₀), turned to the side of its vertex normals' sum (as
    wound where the two are perpendicular)."""
    a, b, c = (X[mesh.triangles[faces, k]] for k in range(3))
    face = np.cross(b - a, c - a)
    total = mesh.normals[mesh.corner_normals[faces]].sum(axis=1)
    turn = np.einsum("kx,kx->k", face, total) < 0
    face[turn] = -face[turn]
    return face


def centroids(X: np.ndarray, mesh: Mesh, faces: np.ndarray) -> np.ndarray:
    """(p₀ + p₁ + p₂)/3 of each face."""
    return X[mesh.triangles[faces]].sum(axis=1) / 3


def mesh_geometry(problem: Problem, mesh: Mesh, size: int):
    """``(mask, P, N, V, Ls, distances)`` of the pixels that see the mesh, as for a sphere
    (Phong shading's inputs: N is the interpolated corner normal, not unit)."""
    view = mesh_view(problem, mesh, size)
    P, N = phong_inputs(view)
    V = view.camera.view(P)
    Ls, distances = light_arrays(problem, P)
    return view.mask, P, N, V, Ls, distances


def flat_inputs(view: MeshView):
    """``(faces, P, N)``: the visible faces, their centroids and turned face normals."""
    faces = np.unique(view.tri)
    return faces, centroids(view.X, view.mesh, faces), flat_normals(view.X, view.mesh, faces)


def gouraud_corners(view: MeshView):
    """``(corner, P, N)``: for each visible pixel the index (k, 3) of its triangle's corners
    among the distinct (vertex, normal) pairs, and those pairs' positions and normals."""
    mesh = view.mesh
    pairs = np.stack([mesh.triangles[view.tri], mesh.corner_normals[view.tri]], -1)  # (k, 3, 2)
    unique, corner = np.unique(pairs.reshape(-1, 2), axis=0, return_inverse=True)
    return corner.reshape(-1, 3), view.X[unique[:, 0]], mesh.normals[unique[:, 1]]


def shaded_colours(view: MeshView, shading: str, precision: str) -> np.ndarray:
    """The displayed colour (k, 3) of each visible pixel in ``shading``, clamped to [0, 1]."""
    problem, camera = view.problem, view.camera
    if view.tri.size == 0:
        return np.zeros((0, 3))
    if shading == "flat":
        faces, P, N = flat_inputs(view)
        per_face = colours_at(problem, precision, P, N, camera.view(P))
        return per_face[np.searchsorted(faces, view.tri)]
    if shading == "gouraud":
        corner, P, N = gouraud_corners(view)
        at_vertex = colours_at(problem, precision, P, N, camera.view(P), unclamped=True)
        I_unclamped = np.einsum("kc,kcx->kx", view.w, at_vertex[corner])
        return np.clip(I_unclamped, 0, 1)
    P, N = phong_inputs(view)
    return colours_at(problem, precision, P, N, camera.view(P))


def render_mesh(problem: Problem, mesh: Mesh, size: int, precision="float32", background=(0, 0, 0),
                shading: str = "phong", place: bool = True):
    """The shaded mesh as an rgb float array (size, size, 3), colours clamped to [0, 1]."""
    if shading not in SHADINGS:
        raise ProblemError(
            f'shading "{shading}" is not known; choose one of {", ".join(SHADINGS)}.'
        )
    check_memory(problem, size, "render")
    view = mesh_view(problem, mesh, size, place)
    return compose(view.mask, shaded_colours(view, shading, precision), background)
