"""Meshes: a Wavefront OBJ reader and a z-buffer rasterizer that feeds the batch path.

The reader takes ``v``, ``vn`` and ``f`` (``v``, ``v/vt``, ``v//vn``, ``v/vt/vn``; negative
indices count back from the latest vertex; polygons are split into a fan of triangles) and skips
``vt``, ``vp``, ``o``, ``g``, ``s``, ``usemtl``, ``mtllib``, ``l`` and ``p``. Where a face gives no
normals, smooth ones are computed: each vertex gets the area-weighted mean of its triangles'
normals (counter-clockwise faces point outward, as OBJ has it). Any other statement, a bad
number or an index out of range is an error naming the file and line.

The mesh takes the place of a sphere problem's sphere: it is centred on the sphere's centre and
scaled so that its farthest vertex lies on the sphere, then seen by the same camera
(:func:`phongcalc.image.camera_for`). Each pixel keeps the nearest triangle (the z-buffer); its
point and normal are interpolated from the triangle's corners, perspective-correct for a
perspective view.

References: Wavefront OBJ format (Wavefront Technologies, Advanced Visualizer manual, appendix B1);
the rasterizer of ssloy/tinyrenderer, lesson 3 (barycentric coordinates and the z-buffer).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import PhongError, ProblemError
from .problem import Problem

SKIPPED = ("vt", "vp", "o", "g", "s", "usemtl", "mtllib", "l", "p")


@dataclass(frozen=True)
class Mesh:
    """Triangles over shared vertices, with a normal at each corner.

    ``vertices`` (n, 3); ``triangles`` (m, 3) indices into vertices; ``normals`` (k, 3) and
    ``corner_normals`` (m, 3) indices into normals.
    """

    vertices: np.ndarray
    triangles: np.ndarray
    normals: np.ndarray
    corner_normals: np.ndarray


class ObjError(PhongError):
    """An OBJ file phongcalc cannot read; the message names the file and line."""


def resolve(token: str, count: int, where: str, what: str) -> int:
    """A 1-based (or negative, relative) OBJ index as a 0-based one, checked against count."""
    try:
        i = int(token)
    except ValueError:
        raise ObjError(
            f'{where}: {what} index "{token}" is not a whole number; fix the face.'
        ) from None
    if i == 0:
        raise ObjError(f"{where}: {what} index 0; OBJ indices start at 1 (or -1 for the last).")
    k = i - 1 if i > 0 else count + i
    if not 0 <= k < count:
        raise ObjError(
            f"{where}: {what} index {i} is out of range ({count} defined so far); fix the face."
        )
    return k


def numbers(parts: list[str], where: str, what: str) -> list[float]:
    if len(parts) not in (3, 4):
        raise ObjError(f'{where}: "{what}" needs 3 numbers, got {len(parts)}; give x y z.')
    try:
        values = [float(p) for p in parts[:3]]
    except ValueError:
        raise ObjError(f'{where}: "{what}" has a value that is not a number; give x y z.') from None
    if not all(np.isfinite(values)):
        raise ObjError(f'{where}: "{what}" has a value that is not finite; give x y z.')
    return values


def parse_obj(text: str, origin: str = "<obj>") -> Mesh:
    """A :class:`Mesh` from OBJ text.

    >>> m = parse_obj("v 0 0 0\\nv 1 0 0\\nv 1 1 0\\nv 0 1 0\\nf 1 2 3 4\\n")
    >>> m.triangles.tolist(), m.normals[m.corner_normals[0, 0]].tolist()
    ([[0, 1, 2], [0, 2, 3]], [0.0, 0.0, 1.0])
    """
    vertices: list[list[float]] = []
    normals: list[list[float]] = []
    triangles: list[tuple[int, int, int]] = []
    corners: list[tuple[int, int, int]] = []  # normal index per corner, −1 = compute
    for number, line in enumerate(text.splitlines(), start=1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        head, *parts = line.split()
        where = f"{origin}:{number}"
        if head == "v":
            vertices.append(numbers(parts, where, "v"))
        elif head == "vn":
            normals.append(numbers(parts, where, "vn")[:3])
        elif head == "f":
            if len(parts) < 3:
                raise ObjError(f'{where}: "f" needs at least 3 vertices, got {len(parts)}.')
            ids, ns = [], []
            for token in parts:
                fields = token.split("/")
                if len(fields) > 3 or fields[0] == "":
                    raise ObjError(
                        f'{where}: face vertex "{token}" is not v, v/vt, v//vn or v/vt/vn.'
                    )
                ids.append(resolve(fields[0], len(vertices), where, "vertex"))
                has_normal = len(fields) == 3 and fields[2] != ""
                ns.append(resolve(fields[2], len(normals), where, "normal") if has_normal else -1)
            # A polygon becomes a fan of triangles around its first vertex.
            for k in range(1, len(ids) - 1):
                triangles.append((ids[0], ids[k], ids[k + 1]))
                corners.append((ns[0], ns[k], ns[k + 1]))
        elif head in SKIPPED:
            continue
        else:
            raise ObjError(
                f'{where}: unknown statement "{head}"; phongcalc reads v, vn and f '
                f"(and skips {', '.join(SKIPPED)})."
            )
    if not triangles:
        raise ObjError(f"{origin}: no faces; an OBJ mesh needs f lines.")
    V = np.array(vertices, dtype=np.float64)
    T = np.array(triangles, dtype=np.int64)
    C = np.array(corners, dtype=np.int64)
    Ns = np.array(normals, dtype=np.float64).reshape(-1, 3)
    if np.any(C < 0):
        smooth = smooth_normals(V, T, origin)
        C = np.where(C < 0, len(Ns) + T, C)
        Ns = np.concatenate([Ns, smooth])
    if np.any(np.all(Ns[C] == 0, axis=-1)):
        raise ObjError(f"{origin}: a face uses a zero normal (vn 0 0 0); give nonzero normals.")
    return Mesh(V, T, Ns, C)


def power_of_two_exponent(V: np.ndarray) -> int:
    """e with the largest coordinate of ``V``·2^−e in [0.5, 1) (0 for an all-zero V)."""
    largest = float(np.max(np.abs(V))) if V.size else 0.0
    return int(np.frexp(largest)[1]) if largest > 0 else 0


def scale_by_power_of_two(V: np.ndarray, e: int) -> np.ndarray:
    """V·2^−e, exact: ldexp applies the exponent itself, so a subnormal 1e-320 (e = −1062,
    whose 2^1062 is no float64) scales without an inf or a NaN."""
    return np.ldexp(V, -e)


def smooth_normals(V: np.ndarray, T: np.ndarray, origin: str) -> np.ndarray:
    """Each vertex's normal: the sum of its triangles' (b − a) × (c − a), normalized."""
    V = scale_by_power_of_two(V, power_of_two_exponent(V))  # 1e308 or 1e-320 coordinates
    # neither overflow nor vanish
    a, b, c = V[T[:, 0]], V[T[:, 1]], V[T[:, 2]]
    face = np.cross(b - a, c - a)  # length = twice the area: area-weighted
    acc = np.zeros_like(V)
    for k in range(3):
        np.add.at(acc, T[:, k], face)
    length = np.linalg.norm(acc, axis=-1, keepdims=True)
    used = np.zeros(len(V), dtype=bool)
    used[T.ravel()] = True
    if np.any(used & (length[:, 0] == 0)):
        raise ObjError(
            f"{origin}: a vertex has only faces of zero area, so no normal; "
            "give vn normals or remove the degenerate faces."
        )
    return acc / np.where(length > 0, length, 1)


def read_obj(path) -> Mesh:
    """Read an OBJ file; errors name the file (and line)."""
    from .load import read_regular_file

    raw = read_regular_file(path, "a .obj file", ObjError)
    try:
        text = raw.decode("utf-8", errors="strict").removeprefix("\ufeff")
    except UnicodeDecodeError as exc:
        raise ObjError(
            f"{path}: not a text OBJ file (byte {exc.start}); give a .obj file."
        ) from None
    return parse_obj(text, str(path))


def placed(mesh: Mesh, center: np.ndarray, radius: float) -> np.ndarray:
    """The mesh's vertices moved and scaled into the sphere (centre, radius)."""
    used = mesh.vertices[np.unique(mesh.triangles)]
    e = power_of_two_exponent(used)  # exact: huge or tiny coordinates stay finite below
    used = scale_by_power_of_two(used, e)
    middle = (used.min(axis=0) + used.max(axis=0)) / 2
    reach = float(np.max(np.linalg.norm(used - middle, axis=-1)))
    if reach == 0:
        raise ObjError("the mesh is a single point; give a mesh with extent.")
    return center + (scale_by_power_of_two(mesh.vertices, e) - middle) * (radius / reach)


def mesh_geometry(problem: Problem, mesh: Mesh, size: int):
    """``(mask, P, N, V, Ls, distances)`` of the pixels that see the mesh, as for a sphere.

    The same pixel mapping and camera as :func:`phongcalc.image.sphere_geometry`; N is the
    interpolated corner normal (not unit).
    """
    from .image import camera_for
    from .scene import light_arrays

    if "sphere" not in problem.extra:
        raise ProblemError(
            f"{problem.path}: --mesh needs a [sphere] problem (the mesh takes the sphere's "
            "place); add [sphere] center and radius."
        )
    camera = camera_for(problem)
    X = placed(mesh, camera.center, camera.radius)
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
    zbuf = np.full((size, size), np.inf)
    owner = np.full((size, size), -1, dtype=np.int64)
    weights = np.zeros((size, size, 3))
    for t, (i, j, k) in enumerate(mesh.triangles):
        xs, ys = col[[i, j, k]], row[[i, j, k]]
        c0, c1 = max(int(np.ceil(xs.min())), 0), min(int(np.floor(xs.max())), size - 1)
        r0, r1 = max(int(np.ceil(ys.min())), 0), min(int(np.floor(ys.max())), size - 1)
        if c0 > c1 or r0 > r1:
            continue
        area = (xs[1] - xs[0]) * (ys[2] - ys[0]) - (xs[2] - xs[0]) * (ys[1] - ys[0])
        if area == 0:
            continue
        gx, gy = np.meshgrid(np.arange(c0, c1 + 1), np.arange(r0, r1 + 1))
        # Barycentric coordinates of the pixel centres from the edge functions.
        b0 = ((xs[1] - gx) * (ys[2] - gy) - (xs[2] - gx) * (ys[1] - gy)) / area
        b1 = ((xs[2] - gx) * (ys[0] - gy) - (xs[0] - gx) * (ys[2] - gy)) / area
        b2 = 1 - b0 - b1
        inside = (b0 >= 0) & (b1 >= 0) & (b2 >= 0)
        if not np.any(inside):
            continue
        b = np.stack([b0, b1, b2], axis=-1)
        d = depth[[i, j, k]]
        if camera.perspective:
            # Perspective-correct weights: b_i/z_i, renormalized; depth z = 1/Σ b_i/z_i.
            w = b / d
            z = 1 / w.sum(axis=-1)
            w = w * z[..., None]
        else:
            w, z = b, b @ d
        window = (slice(r0, r1 + 1), slice(c0, c1 + 1))
        nearer = inside & (z < zbuf[window])
        zbuf[window] = np.where(nearer, z, zbuf[window])
        owner[window] = np.where(nearer, t, owner[window])
        weights[window] = np.where(nearer[..., None], w, weights[window])
    mask = owner >= 0
    tri = owner[mask]
    w = weights[mask]
    P = np.einsum("kc,kcx->kx", w, X[mesh.triangles[tri]])
    N = np.einsum("kc,kcx->kx", w, mesh.normals[mesh.corner_normals[tri]])
    flat = np.all(N == 0, axis=-1)  # opposite corner normals cancelled: use the face's own
    if np.any(flat):
        a, b, c = (X[mesh.triangles[tri[flat], k]] for k in range(3))
        N[flat] = np.cross(b - a, c - a)
    V = camera.view(P)
    Ls, distances = light_arrays(problem, P)
    return mask, P, N, V, Ls, distances


def render_mesh(problem: Problem, mesh: Mesh, size: int, precision="float32", background=(0, 0, 0)):
    """The shaded mesh as an rgb float array (size, size, 3), colours clamped to [0, 1]."""
    from .image import compose
    from .scene import shade_colours, shadow_masks

    mask, P, N, V, Ls, distances = mesh_geometry(problem, mesh, size)
    if not np.any(mask):
        return compose(mask, np.zeros((0, 3)), background)
    colours = shade_colours(problem, precision, N, V, Ls, distances, shadow_masks(problem, P, Ls))
    return compose(mask, np.asarray(colours, dtype=np.float64), background)
