"""Meshes in a picture: a z-buffer rasterizer that feeds the batch path.

The mesh (read by :func:`phongcalc.input.obj.read_obj`) takes the place of a sphere problem's
sphere: it is centred on the sphere's centre and scaled so that its farthest vertex lies on the
sphere, then seen by the same camera (:func:`phongcalc.pictures.image.camera_for`). Each pixel
keeps the nearest triangle (the z-buffer); its point and normal are interpolated from the
triangle's corners, perspective-correct for a perspective view, and the pixels are shaded by the
batch path as a sphere's are (:func:`phongcalc.model.samples.shade_colours`).

References: the rasterizer of ssloy/tinyrenderer, lesson 3 (barycentric coordinates and the
z-buffer).
"""

from __future__ import annotations

import numpy as np

from phongcalc.errors import ProblemError
from phongcalc.input.obj import Mesh, ObjError, power_of_two_exponent, scale_by_power_of_two
from phongcalc.model.samples import light_arrays, shade_colours, shadow_masks
from phongcalc.pictures.image import camera_for, check_memory, compose
from phongcalc.printers.numbers import count_text
from phongcalc.problem import Problem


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


def rasterise(which, B, xs_all, ys_all, c0, c1, r0, r1, depth, T, perspective, size,
              zbuf, owner, weights) -> None:
    """Triangles ``which`` (bounding boxes at most B×B pixels) into the z-buffer, in place.

    Each pixel centre of each box gets barycentric coordinates from the edge functions;
    the fragments inside are sorted by pixel, depth and triangle, and the first of each pixel
    replaces the buffer's where it is nearer (or as near and from an earlier triangle).
    """
    xs, ys = xs_all[which], ys_all[which]  # (t, 3)
    oy, ox = np.divmod(np.arange(B * B), B)
    gx = c0[which][:, None] + ox[None, :]  # (t, B²) pixel columns, as floats
    gy = r0[which][:, None] + oy[None, :]
    valid = (gx <= c1[which][:, None]) & (gy <= r1[which][:, None])
    x0, x1, x2 = (xs[:, k : k + 1] for k in range(3))
    y0, y1, y2 = (ys[:, k : k + 1] for k in range(3))
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    with np.errstate(divide="ignore", invalid="ignore"):
        b0 = ((x1 - gx) * (y2 - gy) - (x2 - gx) * (y1 - gy)) / area
        b1 = ((x2 - gx) * (y0 - gy) - (x0 - gx) * (y2 - gy)) / area
    b2 = 1 - b0 - b1
    inside = valid & (area != 0) & (b0 >= 0) & (b1 >= 0) & (b2 >= 0)
    ti, ki = np.nonzero(inside)
    if ti.size == 0:
        return
    b = np.stack([b0[ti, ki], b1[ti, ki], b2[ti, ki]], axis=-1)  # (f, 3)
    d = depth[T[which[ti]]]  # (f, 3)
    if perspective:
        # Perspective-correct weights: b_i/z_i, renormalized; depth z = 1/Σ b_i/z_i.
        w = b / d
        z = 1 / w.sum(axis=-1)
        w = w * z[:, None]
    else:
        w, z = b, np.einsum("fc,fc->f", b, d)
    pix = (gy[ti, ki] * size + gx[ti, ki]).astype(np.int64)
    tri = which[ti]
    order = np.lexsort((tri, z, pix))
    pix, z, tri, w = pix[order], z[order], tri[order], w[order]
    first = np.ones(pix.size, dtype=bool)
    first[1:] = pix[1:] != pix[:-1]
    pix, z, tri, w = pix[first], z[first], tri[first], w[first]
    zb, ob = zbuf[pix], owner[pix]
    nearer = (z < zb) | ((z == zb) & (tri < ob))
    pix = pix[nearer]
    zbuf[pix], owner[pix], weights[pix] = z[nearer], tri[nearer], w[nearer]


def mesh_geometry(problem: Problem, mesh: Mesh, size: int):
    """``(mask, P, N, V, Ls, distances)`` of the pixels that see the mesh, as for a sphere.

    The same pixel mapping and camera as :func:`phongcalc.pictures.image.sphere_geometry`; N is the
    interpolated corner normal (not unit).
    """
    if problem.sphere is None:
        raise ProblemError(
            f"{problem.path}: has no [sphere], whose place a mesh takes; add [sphere] center "
            "and radius."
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
    zbuf = np.full(size * size, np.inf)
    owner = np.full(size * size, -1, dtype=np.int64)
    weights = np.zeros((size * size, 3))
    T = mesh.triangles
    xs_all, ys_all = col[T], row[T]  # (t, 3): each triangle's corners in pixel coordinates
    c0 = np.maximum(np.ceil(xs_all.min(axis=1)), 0)
    c1 = np.minimum(np.floor(xs_all.max(axis=1)), size - 1)
    r0 = np.maximum(np.ceil(ys_all.min(axis=1)), 0)
    r1 = np.minimum(np.floor(ys_all.max(axis=1)), size - 1)
    with np.errstate(invalid="ignore"):  # NaN corners (none expected) fail every test below
        span = np.maximum(c1 - c0, r1 - r0) + 1  # the bounding box's longer side, in pixels
        live = (c0 <= c1) & (r0 <= r1)
    # Triangles are rasterised in batches by the size of their bounding box (all the pixel
    # centres of a B×B box at once, in numpy): a million small triangles no longer cost a
    # Python loop each. A nearer fragment wins; at equal depth the earlier triangle, as OpenGL's
    # GL_LESS draws them in order.
    from phongcalc.progress import working  # a line on a terminal only, for a large mesh

    triangles = int(live.sum())
    with working(f"rasterising {count_text(triangles)} triangles", total=triangles) as tick:
        for B in (1, 2, 4, 8, 16, 32):
            which = np.flatnonzero(live & (span <= B) & (span > B // 2))
            per = max(1, (1 << 21) // (B * B))  # about 2M candidate pixels per batch
            for s0 in range(0, which.size, per):
                rasterise(which[s0 : s0 + per], B, xs_all, ys_all, c0, c1, r0, r1, depth, T,
                          camera.perspective, size, zbuf, owner, weights)
                tick.advance(which[s0 : s0 + per].size)
        big = np.flatnonzero(live & (span > 32))
        for t in big:  # few: one box each
            rasterise(np.array([t]), int(span[t]), xs_all, ys_all, c0, c1, r0, r1, depth, T,
                      camera.perspective, size, zbuf, owner, weights)
            tick.advance()
    owner = owner.reshape(size, size)
    weights = weights.reshape(size, size, 3)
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
    check_memory(problem, size, "render")
    mask, P, N, V, Ls, distances = mesh_geometry(problem, mesh, size)
    if not np.any(mask):
        return compose(mask, np.zeros((0, 3)), background)
    colours = shade_colours(problem, precision, N, V, Ls, distances, shadow_masks(problem, P, Ls))
    return compose(mask, np.asarray(colours, dtype=np.float64), background)
