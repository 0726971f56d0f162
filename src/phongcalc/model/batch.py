"""The fast batch path: images shaded chunk by chunk, in the cache.

A whole 2048×2048 image through numpy at once makes every temporary a 50 MB array that lives in
main memory; the same operations on chunks of a few thousand points stay in the CPU cache. The
inputs are laid out channel by channel (x plane, y plane, z plane) so each operation runs over
contiguous memory. In float64 and float32 each chunk goes through the fused kernel
(:mod:`phongcalc.model.kernel`: the engine's model and decisions, colour only, ~20 passes per
point);
a chunk the kernel refuses, and every float16 chunk, through the batch engine
:func:`~phongcalc.model.engine.shade_points`.
"""

from __future__ import annotations

import numpy as np

from phongcalc.errors import PhongError
from phongcalc.model.arith import array_arith_for
from phongcalc.model.arith.numpy import FloatArith
from phongcalc.model.engine import shade_points
from phongcalc.model.kernel import Kernel
from phongcalc.model.plan import plan_scene
from phongcalc.printers.numbers import count_text
from phongcalc.problem import Problem

CHUNK = 32768  # points per engine call (float16); the kernel sizes its chunks to its working set


def directions_as(a, dtype) -> np.ndarray:
    """Direction vectors (..., 3) in ``dtype``; one too long for it is first shortened.

    A direction scaled by a power of two keeps its direction exactly: a vector too long for the
    narrower float (an eye 1e5 away in float16) is brought into [0.5, 1), not cast to inf.
    """
    a = np.asarray(a)
    if a.dtype.kind == "f" and a.dtype.itemsize > np.dtype(dtype).itemsize:
        limit = np.finfo(dtype).max / 8
        # One pass over the data (min and max, not |a| per row) to see whether any is too long.
        if a.size and (a.max() > limit or a.min() < -limit):
            largest = np.max(np.abs(a), axis=-1, keepdims=True)
            a = np.ldexp(a, -np.frexp(np.where(largest > 0, largest, 1.0))[1])
    return np.asarray(a, dtype=dtype)


class PointVectors:
    """Vectors given for every point, handed out chunk by chunk as planes (3, k) in ``dtype``.

    Planes already in that dtype (``planes_array.T``) are sliced without a copy. Anything else
    (rows of x, y, z; float64 for a float32 run) is converted one chunk at a time into one
    buffer that stays in the cache, not into a second whole array: for a 2048² render that
    saves two passes over 80 MB.
    """

    ndim = 2  # as planes are

    def __init__(self, a, dtype, count: int):
        self.dtype = np.dtype(dtype)
        self.rows = np.asarray(a).reshape(count, 3)
        ready = self.rows.T
        self.ready = ready if ready.dtype == self.dtype and ready.flags.c_contiguous else None
        self.buffer = None

    def chunk(self, part: slice) -> np.ndarray:
        if self.ready is not None:
            return self.ready[:, part]
        rows = self.rows[part]
        k = rows.shape[0]
        if self.buffer is None or self.buffer.shape[1] < k:
            self.buffer = np.empty((3, k), self.dtype)
        out = self.buffer[:, :k]
        narrowing = rows.dtype.kind == "f" and rows.dtype.itemsize > self.dtype.itemsize
        if narrowing or rows.dtype.kind != "f":
            rows = directions_as(rows, self.dtype)  # too long for the dtype: shortened first
        np.copyto(out, rows.T, casting="unsafe")
        return out


def shade_image(
    problem: Problem,
    precision,
    N,
    V,
    Ls,
    distances=None,
    lit_masks=None,
    chunk: int | None = None,
    unclamped: bool = False,
):
    """I (clamped, or ``I_unclamped``) of shape (..., 3) for every point, chunk by chunk.

    Parameters
    ----------
    problem : the scene (material, lights); its own point is ignored.
    precision : ``"float64"``, ``"float32"``, ``"float16"`` or a :class:`FloatArith`.
    N : array (..., 3), the surface normals (any nonzero length).
    V : array (..., 3) or one vector (3,), toward the eye.
    Ls : per light, an array (..., 3), one vector (3,), or None for a light the plan drops.
    distances, lit_masks : per light, arrays (...) or None, as for ``shade_points``.
    chunk : points per chunk; by default the kernel's choice (its working set fits in L2).

    The result equals ``shade_points(problem, precision, N, V, Ls, ...).I`` within float
    rounding and meets the same error model (tests/test_batch.py, tests/test_kernel.py).

    >>> from phongcalc.input.toml import load_problem
    >>> p = load_problem("problems/q08-point-p.toml")
    >>> I = shade_image(p, "float32", [[-2, 0, 2], [0, 0, 1]], [0, 0, 1], [[-1, 0, 0]], chunk=1)
    >>> I.shape, I.dtype.name, [round(float(x), 4) for x in I[0]]  # lecture Q8: → [1, 1, 0]
    ((2, 3), 'float32', [1.0, 1.0, 0.0])
    """
    ar = array_arith_for(precision) if isinstance(precision, str) else precision
    if not isinstance(ar, FloatArith):
        raise PhongError(
            f'the batch path runs in float64, float32 or float16, not "{ar.name}"; '
            "use shade() for exact or mp values."
        )
    N = np.asarray(N)
    shape = N.shape[:-1]
    count = int(np.prod(shape))
    def vectors(a):  # one vector for all points as is; one per point converted by chunks
        if a is None:
            return None
        a = np.asarray(a)
        return directions_as(a, ar.dtype) if a.ndim == 1 else PointVectors(a, ar.dtype, count)

    Np = PointVectors(N, ar.dtype, count)
    Vp = vectors(V)
    Lps = [vectors(L) for L in Ls]
    flat = [None if a is None else np.asarray(a).reshape(count) for a in (distances or [])]
    masks = [None if m is None else np.asarray(m, bool).reshape(count) for m in (lit_masks or [])]
    # Stored as planes, like the inputs; zeros, so that a channel the plan leaves out costs
    # nothing (fresh pages are zero already).
    out = np.zeros((3, count), dtype=ar.dtype)
    plan = plan_scene(problem, point=False)  # once, not per chunk
    # float16 stays with the engine: numpy emulates it, so speed is not what it is for.
    kernel = None
    if ar.name != "float16" and count:
        with np.errstate(over="ignore", invalid="ignore"):  # as the engine: checks report
            kernel = Kernel(problem, ar, plan, Vp, Lps, unclamped)
        varying = any(v is not None and v.ndim == 2 for v in [Vp, *Lps])
        chunk = kernel.chunk_size(varying) if chunk is None else chunk
    chunk = max(1, CHUNK if chunk is None else chunk)
    nones = [None] * len(Lps)
    dists = flat if distances is not None else nones
    shadows = masks if lit_masks is not None else nones
    pick = [i for i, lp in enumerate(plan.lights) if lp.included]  # the kernel's lights
    per_light = [(Lps[i], dists[i], shadows[i]) for i in pick]

    def take(a, part):  # one vector for all points, or those of the chunk as planes
        return a if a is None or a.ndim == 1 else a.chunk(part)

    from phongcalc.progress import working  # a line on a terminal only, for a long image

    # The kernel's range checks see any overflow or underflow that matters and refuse such a
    # chunk, so numpy need not warn of them; the engine keeps its own error state.
    state = np.seterr(over="ignore", under="ignore", invalid="ignore", divide="ignore")
    try:
        with working(f"shading {count_text(count)} points ({ar.name})", total=count) as tick:
            for start in range(0, count, chunk):
                tick.advance(start - tick.done)  # the chunks before this one are done
                part = slice(start, start + chunk)
                if kernel is not None and kernel.shade(
                    Np.chunk(part) if kernel.terms else None,  # no light: the normals are unused
                    take(Vp, part),
                    [take(L, part) for L, _, _ in per_light],
                    [None if d is None else d[part] for _, d, _ in per_light],
                    [None if m is None else m[part] for _, _, m in per_light],
                    out[:, part],
                ):
                    continue
                with np.errstate(**state):
                    shading = shade_points(
                        problem,
                        ar,
                        Np.chunk(part).T,
                        None if Vp is None else take(Vp, part).T,
                        [None if L is None else take(L, part).T for L in Lps],
                        [None if d is None else d[part] for d in dists]
                        if distances is not None
                        else None,
                        [None if m is None else m[part] for m in shadows]
                        if lit_masks is not None
                        else None,
                        plan=plan,
                    )
                out[:, part] = (shading.I_unclamped if unclamped else shading.I).T
    finally:
        np.seterr(**state)
    return np.moveaxis(out.reshape((3,) + shape), 0, -1)
