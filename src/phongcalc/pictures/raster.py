"""The z-buffer: which triangle each pixel sees, and where in it, all in numpy.

Triangles arrive as pixel coordinates of their corners (column from the left, row from the top,
pixel centres at whole numbers) and the depth of each corner along the view. A pixel centre
(x, y) is inside a triangle when its three barycentric coordinates, from the edge functions

    b₀ = ((x₁ − x)(y₂ − y) − (x₂ − x)(y₁ − y)) / A,
    b₁ = ((x₂ − x)(y₀ − y) − (x₀ − x)(y₂ − y)) / A,
    b₂ = 1 − b₀ − b₁,   A = (x₁ − x₀)(y₂ − y₀) − (x₂ − x₀)(y₁ − y₀),

are all ≥ 0. Its depth is Σ bᵢ zᵢ (orthographic) or, perspective-correct, 1/Σ (bᵢ/zᵢ) with the
weights bᵢ/zᵢ renormalized. Each pixel keeps the nearest fragment; at equal depth the earlier
triangle (as OpenGL's GL_LESS draws in order). The answer is that minimum of (depth, triangle)
over every fragment, so the order the work is done in cannot change it.

The work, with no loop over triangles or pixels in Python:

- the image is cut into tiles of :data:`TILE` × :data:`TILE` pixels, and those into coarser
  tiles of 2×2, 4×4, … of them; the buffer keeps the farthest depth drawn in each tile of each
  level (a pixel outside a polygon that holds every corner, where no triangle can draw, does not
  count);
- the triangles go nearest first (by their nearest corner), in chunks (few at first, while the
  buffer fills). Each starts as at most four pieces on the coarsest level at which its box
  covers at most 2×2 tiles; a piece whose depth is bounded from below by more than the farthest
  depth already in its tile cannot be seen anywhere in it and is dropped; a piece left is split
  into the (up to four) tiles of the level below, and so on down to :data:`TILE`: the hidden half
  of a closed mesh, and most of a soup of overlapping triangles, is never rasterized;
- the pieces left are rasterized in batches by the size of their box (all the pixel centres of
  a B×B box at once), and the fragments reduced by pixel, depth and triangle.

The lower bound of a piece is the larger of its triangle's nearest corner and the least depth
of the triangle's plane at the corners of the piece (depth is affine in the pixel coordinates,
or its reciprocal is, in a perspective view), each less a margin for rounding. The work is
about the number of triangles plus the fragments near the front; tests/test_mesh.py holds the
result to a plain loop over the triangles, pixel for pixel.

References: the rasterizer of ssloy/tinyrenderer, lesson 3 (barycentric coordinates and the
z-buffer); Greene, Kass and Miller, "Hierarchical Z-buffer visibility", SIGGRAPH 1993 (the test
against the farthest depth of a tile).
"""

from __future__ import annotations

import numpy as np

TILE = 8  # pixels a side of the tiles the culling works on (and the largest box rasterized)
CANDIDATES = 1 << 21  # pixel centres per rasterized batch (about 2M)
FIRST_CHUNK, LAST_CHUNK = 1 << 8, 1 << 16  # triangles per chunk: few first, while the buffer fills
CHILDREN = 1 << 20  # pieces split at once
EPS = np.finfo(np.float64).eps


def boxes(xs: np.ndarray, ys: np.ndarray, size: int):
    """Each triangle's box of pixel centres, clipped to the image (floats: c0, c1, r0, r1)."""
    with np.errstate(invalid="ignore"):
        c0 = np.maximum(np.ceil(xs.min(axis=1)), 0)
        c1 = np.minimum(np.floor(xs.max(axis=1)), size - 1)
        r0 = np.maximum(np.ceil(ys.min(axis=1)), 0)
        r1 = np.minimum(np.floor(ys.max(axis=1)), size - 1)
    return c0, c1, r0, r1


HULL_DIRECTIONS = 64  # directions of the polygon that holds every corner (its sides' normals)


def outside_hull(x, y, size: int) -> np.ndarray:
    """True (size²) at the pixel centres outside a polygon that holds every triangle corner:
    the intersection of the half-planes p·d ≤ max over the corners of c·d for
    :data:`HULL_DIRECTIONS` directions d (x, y: the corners' pixel coordinates, any shape).
    No triangle has a pixel centre there."""
    angle = 2 * np.pi * np.arange(HULL_DIRECTIONS) / HULL_DIRECTIONS
    d = np.stack([np.cos(angle), np.sin(angle)])  # (2, K)
    x, y = np.ravel(x), np.ravel(y)
    with np.errstate(invalid="ignore"):
        finite = np.isfinite(x) & np.isfinite(y)
    x, y = x[finite], y[finite]
    if x.size == 0:
        return np.ones(size * size, dtype=bool)
    reach = np.full(HULL_DIRECTIONS, -np.inf)
    step = 1 << 18
    for s0 in range(0, x.size, step):  # in parts: 1M corners × 64 directions at once is 0.5 GB
        part = np.stack([x[s0 : s0 + step], y[s0 : s0 + step]], axis=1) @ d
        reach = np.maximum(reach, part.max(axis=0))
    reach = reach + 1e-6 * (1 + np.abs(reach))  # the rounding of the products, and more
    # Row by row, the half-planes leave an interval of columns: x·dx ≤ reach − y·dy.
    g = np.arange(size, dtype=np.float64)
    room = reach[None, :] - g[:, None] * d[1][None, :]  # (rows, K)
    lo, hi = np.full(size, -np.inf), np.full(size, np.inf)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for k in range(HULL_DIRECTIONS):
            dx = d[0, k]
            if dx > 0:
                hi = np.minimum(hi, room[:, k] / dx)
            elif dx < 0:
                lo = np.maximum(lo, room[:, k] / dx)
            else:
                hi = np.where(room[:, k] < 0, -np.inf, hi)  # the whole row is outside
    out = (g[None, :] < lo[:, None]) | (g[None, :] > hi[:, None])
    return out.ravel()


def edge_weights(xs, ys, gx, gy):
    """(b₀, b₁, b₂) at pixel centres (gx, gy), broadcast against the triangles' corners (t, 1)."""
    x0, x1, x2 = (xs[:, k : k + 1] for k in range(3))
    y0, y1, y2 = (ys[:, k : k + 1] for k in range(3))
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    with np.errstate(divide="ignore", invalid="ignore"):
        b0 = ((x1 - gx) * (y2 - gy) - (x2 - gx) * (y1 - gy)) / area
        b1 = ((x2 - gx) * (y0 - gy) - (x0 - gx) * (y2 - gy)) / area
        b2 = 1 - b0 - b1
    return b0, b1, b2, area


class ZBuffer:
    """The nearest fragment of each pixel: its depth, its triangle (−1: none) and its weights."""

    def __init__(self, xs, ys, depth, perspective: bool, size: int, corners=None):
        self.xs, self.ys, self.depth = xs, ys, depth
        self.perspective, self.size = perspective, size
        self.z = np.full(size * size, np.inf)
        self.owner = np.full(size * size, -1, dtype=np.int64)
        self.weights = np.zeros((size * size, 3))
        self.tiles = -(-size // TILE)
        self.outside = outside_hull(*(corners if corners is not None else (xs, ys)), size)
        self.levels: list[np.ndarray] = []
        self.refresh()

    def refresh(self) -> None:
        """The farthest depth in each tile (``levels[0]``), and in coarser tiles of 2×2, 4×4, …
        of them: a pixel no triangle can reach (outside the corners' hull) does not count."""
        n, t = self.tiles, TILE
        padded = np.full((n * t, n * t), -np.inf)  # pixels past the image's edge hold nothing
        padded[: self.size, : self.size] = np.where(self.outside, -np.inf, self.z).reshape(
            self.size, self.size)
        levels = [padded.reshape(n, t, n, t).max(axis=(1, 3))]
        while levels[-1].shape[0] > 1:
            a = levels[-1]
            m = a.shape[0] + a.shape[0] % 2
            b = np.full((m, m), -np.inf)
            b[: a.shape[0], : a.shape[0]] = a
            levels.append(b.reshape(m // 2, 2, m // 2, 2).max(axis=(1, 3)))
        self.levels = levels

    def fragments(self, tri, c0, c1, r0, r1, B: int) -> None:
        """Pieces (triangle, box of at most B×B pixel centres) into the buffer, in place.

        Each pixel centre of each box gets barycentric coordinates from the edge functions;
        the fragments inside are sorted by pixel, depth and triangle, and the first of each
        pixel replaces the buffer's where it is nearer (or as near and from an earlier triangle).
        """
        oy, ox = np.divmod(np.arange(B * B), B)
        gx = c0[:, None] + ox[None, :]  # (t, B²) pixel columns, as floats
        gy = r0[:, None] + oy[None, :]
        valid = (gx <= c1[:, None]) & (gy <= r1[:, None])
        b0, b1, b2, area = edge_weights(self.xs[tri], self.ys[tri], gx, gy)
        inside = valid & (area != 0) & (b0 >= 0) & (b1 >= 0) & (b2 >= 0)
        ti, ki = np.nonzero(inside)
        if ti.size == 0:
            return
        b = np.stack([b0[ti, ki], b1[ti, ki], b2[ti, ki]], axis=-1)  # (f, 3)
        d = self.depth[tri[ti]]  # (f, 3)
        if self.perspective:
            # Perspective-correct weights: b_i/z_i, renormalized; depth z = 1/Σ b_i/z_i.
            w = b / d
            z = 1 / w.sum(axis=-1)
            w = w * z[:, None]
        else:
            w, z = b, np.einsum("fc,fc->f", b, d)
        pix = (gy[ti, ki] * self.size + gx[ti, ki]).astype(np.int64)
        which = tri[ti]
        order = np.lexsort((which, z, pix))
        pix, z, which, w = pix[order], z[order], which[order], w[order]
        first = np.ones(pix.size, dtype=bool)
        first[1:] = pix[1:] != pix[:-1]
        pix, z, which, w = pix[first], z[first], which[first], w[first]
        zb, ob = self.z[pix], self.owner[pix]
        nearer = (z < zb) | ((z == zb) & (which < ob))
        pix = pix[nearer]
        self.z[pix], self.owner[pix], self.weights[pix] = z[nearer], which[nearer], w[nearer]



class Planes:
    """Each triangle's depth (orthographic) or reciprocal depth (perspective) as an affine
    function of the pixel coordinates, f = f₀ + a·(x − x₀) + b·(y − y₀), to bound a piece's
    depth from below: an affine function is least at a corner of a box. The margin covers the
    rounding of the edge functions, about ε·(extent²/|A| + 1) of the largest value."""

    def __init__(self, xs, ys, depth, perspective: bool):
        self.perspective = perspective
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            q = 1 / depth if perspective else depth
            x0, y0 = xs[:, 0], ys[:, 0]
            dx1, dx2, dy1, dy2 = xs[:, 1] - x0, xs[:, 2] - x0, ys[:, 1] - y0, ys[:, 2] - y0
            dq1, dq2 = q[:, 1] - q[:, 0], q[:, 2] - q[:, 0]
            area = dx1 * dy2 - dx2 * dy1
            self.a = (dq1 * dy2 - dq2 * dy1) / area
            self.b = (dx1 * dq2 - dx2 * dq1) / area
            extent = np.maximum(np.abs(dx1) + np.abs(dx2), np.abs(dy1) + np.abs(dy2))
            slack = 256 * EPS * (extent * extent / np.abs(area) + 1) * np.abs(q).max(axis=1)
        self.x0, self.y0, self.q0 = x0, y0, q[:, 0]
        self.slack = np.where(np.isfinite(slack), slack, np.inf)

    def lower(self, t, c0, c1, r0, r1) -> np.ndarray:
        """A lower bound of triangle t's depth over the pixel centres of boxes [c0, c1]×[r0, r1]
        (−∞ where none is known)."""
        a, b = self.a[t], self.b[t]
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            if self.perspective:  # depth 1/f is least where f is largest
                x = np.where(a > 0, c1, c0) - self.x0[t]
                y = np.where(b > 0, r1, r0) - self.y0[t]
                top = self.q0[t] + a * x + b * y + self.slack[t]
                bound = np.where(top > 0, 1 / top, np.inf) * (1 - 64 * EPS)
            else:
                x = np.where(a > 0, c0, c1) - self.x0[t]
                y = np.where(b > 0, r0, r1) - self.y0[t]
                bound = self.q0[t] + a * x + b * y - self.slack[t]
        return np.where(np.isfinite(self.slack[t]) & ~np.isnan(bound), bound, -np.inf)


def zbuffer(xs: np.ndarray, ys: np.ndarray, depth: np.ndarray, perspective: bool, size: int,
            tick=None, corners=None):
    """``(owner, weights)``: each pixel's nearest triangle (size², −1 for none) and its
    barycentric weights there (size², 3), perspective-correct in a perspective view.

    ``xs``, ``ys`` (t, 3) are the corners' pixel coordinates, ``depth`` (t, 3) their depth
    along the view (positive in a perspective view); ``tick`` a progress ticker, advanced by
    triangles; ``corners`` optionally (x, y) of the distinct vertices, for the hull.
    """
    buffer = ZBuffer(xs, ys, depth, perspective, size, corners)
    c0, c1, r0, r1 = boxes(xs, ys, size)
    _, _, _, area = edge_weights(xs, ys, 0.0, 0.0)
    with np.errstate(invalid="ignore"):  # NaN corners (none expected) fail every test below
        live = (c0 <= c1) & (r0 <= r1) & (area[:, 0] != 0)
    tri = np.flatnonzero(live)
    if tri.size == 0:
        return buffer.owner, buffer.weights
    # The nearest corner of each triangle, less the rounding of a fragment's depth.
    scale = float(np.max(np.abs(depth[tri])))
    nearest = np.full(len(xs), np.inf)
    nearest[tri] = depth[tri].min(axis=1) - 16 * EPS * scale
    tri = tri[np.argsort(nearest[tri], kind="stable")]
    work = Pieces(buffer, Planes(xs, ys, depth, perspective), nearest, c0, c1, r0, r1)
    start, budget = 0, FIRST_CHUNK
    while start < tri.size:
        chunk = tri[start : start + budget]
        work.start(chunk)
        buffer.refresh()
        if tick is not None:
            tick.advance(chunk.size)
        start, budget = start + chunk.size, min(2 * budget, LAST_CHUNK)
    return buffer.owner, buffer.weights


class Pieces:
    """The pieces of triangles on the tiles of each level, tested and split from coarse to
    fine: a piece is (triangle, level, tile row, tile column), its box the triangle's box
    clipped to that tile."""

    def __init__(self, buffer: ZBuffer, planes: Planes, nearest, c0, c1, r0, r1):
        self.buffer, self.planes, self.nearest = buffer, planes, nearest
        self.c0, self.c1, self.r0, self.r1 = c0, c1, r0, r1

    def tiles_of(self, t, level: int):
        """The range of tiles of ``level`` that triangle t's box covers (inclusive)."""
        side = TILE << level
        return ((self.c0[t] // side).astype(np.int64), (self.c1[t] // side).astype(np.int64),
                (self.r0[t] // side).astype(np.int64), (self.r1[t] // side).astype(np.int64))

    def start(self, tri: np.ndarray) -> None:
        """A chunk of triangles: each starts at the coarsest level where its box covers at most
        2×2 tiles, as up to four pieces."""
        top = len(self.buffer.levels) - 1
        span = np.maximum(self.c1[tri] - self.c0[tri], self.r1[tri] - self.r0[tri])
        level = np.zeros(tri.size, dtype=np.int64)
        while True:
            wide = (span >= (TILE << level)) & (level < top)
            if not np.any(wide):
                break
            level[wide] += 1
        for k in range(top, -1, -1):
            t = tri[level == k]
            if t.size == 0:
                continue
            a0, a1, b0, b1 = self.tiles_of(t, k)
            pieces = [(t, b0 + i, a0 + j) for i in (0, 1) for j in (0, 1)]
            keep = [(b <= b1) & (a <= a1) for (_, b, a), a1, b1 in
                    zip(pieces, [a1] * 4, [b1] * 4, strict=True)]
            t = np.concatenate([p[0][m] for p, m in zip(pieces, keep, strict=True)])
            pr = np.concatenate([p[1][m] for p, m in zip(pieces, keep, strict=True)])
            pc = np.concatenate([p[2][m] for p, m in zip(pieces, keep, strict=True)])
            self.descend(t, k, pr, pc)

    def descend(self, t, level: int, pr, pc) -> None:
        """Test pieces at ``level``; split those left into the tiles of the level below (in
        batches), or rasterize them at level 0."""
        side = TILE << level
        size = self.buffer.size
        c0 = np.maximum(self.c0[t], pc * side)
        c1 = np.minimum(self.c1[t], np.minimum(pc * side + (side - 1), size - 1))
        r0 = np.maximum(self.r0[t], pr * side)
        r1 = np.minimum(self.r1[t], np.minimum(pr * side + (side - 1), size - 1))
        bound = np.maximum(self.nearest[t], self.planes.lower(t, c0, c1, r0, r1))
        alive = ~(bound > self.buffer.levels[level][pr, pc])
        t, pr, pc = t[alive], pr[alive], pc[alive]
        if t.size == 0:
            return
        if level == 0:
            self.rasterize(t, c0[alive], c1[alive], r0[alive], r1[alive])
            return
        # The (up to) four tiles of the level below inside each piece and its triangle's box.
        a0, a1, b0, b1 = self.tiles_of(t, level - 1)
        per = max(1, CHILDREN // 4)
        for s0 in range(0, t.size, per):
            part = slice(s0, s0 + per)
            kids = []
            for i in (0, 1):
                for j in (0, 1):
                    r, c = 2 * pr[part] + i, 2 * pc[part] + j
                    m = (r >= b0[part]) & (r <= b1[part]) & (c >= a0[part]) & (c <= a1[part])
                    kids.append((t[part][m], r[m], c[m]))
            self.descend(np.concatenate([k[0] for k in kids]), level - 1,
                         np.concatenate([k[1] for k in kids]), np.concatenate([k[2] for k in kids]))

    def rasterize(self, t, c0, c1, r0, r1) -> None:
        """Pieces of at most TILE × TILE pixel centres, in batches by the size of their box."""
        span = (np.maximum(c1 - c0, r1 - r0) + 1).astype(np.int64)
        for B in (1 << e for e in range(TILE.bit_length())):  # 1, 2, 4, …, TILE
            which = np.flatnonzero((span <= B) & (span > B // 2))
            per = max(1, CANDIDATES // (B * B))
            for s0 in range(0, which.size, per):
                w = which[s0 : s0 + per]
                self.buffer.fragments(t[w], c0[w], c1[w], r0[w], r1[w], B)
