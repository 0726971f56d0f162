"""The sample points of a problem with more than one point, and their batch shading.

A problem file asks for many points with a section of its own, read by
:mod:`phongcalc.input.sections` into the typed fields ``Problem.sweep``, ``Problem.sphere`` and
``Problem.occluders``::

    [sweep]                      # the point moves along a line; N stays fixed
    from = [-4, 0, 0]
    to = [4, 0, 0]
    steps = 201                  # samples, both ends included (default 201)

    [sphere]                     # a sphere seen from [geometry] eye, or along [geometry] V
    center = [0, 0, 0]
    radius = 1
    size = 201                   # pixels per side for solve's darkest and brightest pixel

    [[occluders]]                # optional, with a sweep or a sphere: spheres that cast shadows
    center = [-0.9, 0.9, 0.9]
    radius = 0.3

This module holds what every such point needs, as float64 arrays: L and V at the points
(:func:`light_arrays`, :func:`view_arrays`), the shadow rays (:func:`shadow_masks`), the batch
shading of many points (:func:`shade_batch`: every value kept, by
:func:`phongcalc.model.engine.shade_points`; :func:`shade_colours`: colour only, by the fused
kernel of :func:`phongcalc.model.batch.shade_image`), the samples of a sweep and its key points,
and whether a sphere's brightest point is reachable. Nothing here computes a term of the model.

The flow runs one way: ``input.sections`` → this module → ``pictures.image`` (the camera and each
pixel's geometry, drawn from these functions) → ``answers`` (what ``solve`` says of a sweep or a
sphere). Nothing here imports the pictures or the answers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from phongcalc.errors import ProblemError
from phongcalc.lazy import lazy_module
from phongcalc.printers.numbers import g4
from phongcalc.problem import Problem, Sphere, Sweep, dot, sub

np = lazy_module("numpy", globals(), "np")  # reading a file needs none: `list` stays light


def float_direction(v) -> np.ndarray:
    """A direction in float64: first scaled by the exact power of two that brings its largest
    component into [1, 2), so 1e309 or 1e-330 neither overflows nor vanishes (a direction does
    not change when scaled)."""
    from phongcalc.model.arith import scaled_direction

    return np.array([float(x) for x in (scaled_direction(v) if any(v) else v)])


def ray_sphere(O: np.ndarray, d: np.ndarray, center, radius: float) -> np.ndarray:
    """The nearest t > 0 where O + t·d̂ (d̂ unit, arrays (k, 3)) meets the sphere, else inf."""
    C = np.asarray(center, dtype=np.float64)
    OC = O - C
    b = np.einsum("ij,ij->i", d, OC)
    c = np.einsum("ij,ij->i", OC, OC) - radius * radius
    disc = b * b - c
    root = np.sqrt(np.where(disc > 0, disc, 0))
    near, far = -b - root, -b + root
    eps = 1e-9 * max(1.0, radius)
    t = np.where(near > eps, near, np.where(far > eps, far, np.inf))
    return np.where(disc > 0, t, np.inf)


def shadow_masks(problem: Problem, P: np.ndarray, Ls) -> list | None:
    """lit_masks for shade_points: False where an occluder lies between P and light i.

    None when the scene has no occluders. A directional light is blocked anywhere along L̂; a
    point light only before it (t < ‖L‖).
    """
    occluders = problem.occluders
    if not occluders:
        return None
    masks = []
    for light, L in zip(problem.lights, Ls, strict=True):
        L = np.broadcast_to(np.asarray(L, dtype=np.float64), P.shape)
        length = np.linalg.norm(L, axis=-1)
        d = L / length[:, None]
        reach = length if light.position is not None else np.full(len(P), np.inf)
        lit = np.ones(len(P), dtype=bool)
        for occ in occluders:
            t = ray_sphere(P, d, [float(x) for x in occ.center], float(occ.radius))
            lit &= ~(t < reach)
        masks.append(lit)
    return masks


# Shading many points through the batch path --------------------------------------------------
def batch_precision(precision: str) -> str:
    """The batch path runs in IEEE floats; exact and mp answers use float64 for it."""
    return precision if precision in ("float64", "float32", "float16") else "float64"


def shade_batch(problem: Problem, precision: str, N, V, Ls, distances, lit_masks=None):
    """:func:`~phongcalc.model.engine.shade_points` on arrays: the full Shading, every value
    kept."""
    from phongcalc.model.arith.numpy import FloatArith
    from phongcalc.model.batch import directions_as
    from phongcalc.model.engine import shade_points

    ar = FloatArith(batch_precision(precision))
    cast = [None if x is None else directions_as(x, ar.dtype) for x in (N, V)]
    Ls = [None if L is None else directions_as(L, ar.dtype) for L in Ls]
    distances = [None if d is None else np.asarray(d, dtype=ar.dtype) for d in distances]
    return shade_points(problem, ar, cast[0], cast[1], Ls, distances, lit_masks)


def shade_colours(
    problem: Problem, precision: str, N, V, Ls, distances, lit_masks=None
) -> np.ndarray:
    """The clamped colours I (k, 3) only, through the chunked driver of the batch path.

    ``phongcalc.model.batch.shade_image`` runs the fused kernel chunk by chunk (fast, in cache); it
    is the same model, so an image equals :func:`shade_batch`'s ``I`` within float rounding.
    """
    from phongcalc.model.batch import shade_image

    def one(a):  # a broadcast vector goes in as one vector: no array of copies
        broadcast = a is not None and a.ndim == 2 and len(a) and a.strides[0] == 0
        return a[0] if broadcast else a  # (an empty image has no a[0])

    Ls = [one(L) for L in Ls]
    return shade_image(problem, batch_precision(precision), N, one(V), Ls, distances, lit_masks)


def light_arrays(problem: Problem, P: np.ndarray):
    """L (toward each light) and its distance at points P (k, 3); None where not needed."""
    Ls, distances = [], []
    for light in problem.lights:
        if light.position is None:
            Ls.append(np.broadcast_to(float_direction(light.L), P.shape))
            distances.append(None)
            continue
        L = np.array([float(x) for x in light.position]) - P
        d = np.hypot(np.hypot(L[..., 0], L[..., 1]), L[..., 2])  # no overflow near 1e308
        Ls.append(L)
        distances.append(d if light.attenuation is not None else None)
    return Ls, distances


def view_arrays(problem: Problem, P: np.ndarray) -> np.ndarray:
    """V (toward the eye) at points P: eye − P, or the fixed V of an orthographic view."""
    if problem.eye is None:
        return np.broadcast_to(float_direction(problem.V), P.shape)
    return np.array([float(x) for x in problem.eye]) - P


# Sweeps ---------------------------------------------------------------------------------------
@dataclass
class SweepSamples:
    """The terms at each sample of a sweep: arrays of shape (steps, 3) or (steps,)."""

    problem: Problem
    precision: str
    s: np.ndarray  # distance from "from" along the line
    P: np.ndarray
    axis: str | None  # "x", "y" or "z" when the line runs along one axis
    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    I_unclamped: np.ndarray
    I: np.ndarray
    N_dot_L: list = field(default_factory=list)  # per light, raw (before max(0, ·))
    R_dot_V: list = field(default_factory=list)  # per light, raw; N̂·Ĥ for Blinn-Phong

    @property
    def x(self) -> np.ndarray:
        """The coordinate to plot against: the axis the line runs along, else the distance."""
        if self.axis is None:
            return self.s
        return self.P[:, "xyz".index(self.axis)]


def sweep_geometry(problem: Problem, t=None):
    """Points P (steps, 3) of the sweep and N, V, Ls, distances there.

    P_k = from + t_k·(to − from) with t_k = k/(steps − 1) (or the given ``t``, in [0, 1]); N is
    the file's, the same at every point.
    """
    sweep: Sweep = problem.sweep
    start = np.array([float(x) for x in sweep.start])
    stop = np.array([float(x) for x in sweep.stop])
    samples = t is None
    t = np.linspace(0.0, 1.0, sweep.steps) if samples else np.asarray(t, dtype=np.float64)
    P = start + t[:, None] * (stop - start)
    if samples:
        P[-1] = stop
    N = np.broadcast_to(float_direction(problem.N), P.shape)
    V = view_arrays(problem, P)
    Ls, distances = light_arrays(problem, P)
    where = f"{problem.path}: [sweep]"
    if problem.eye is not None and np.any(np.all(V == 0, axis=-1)):
        raise ProblemError(f"{where} passes through the eye; move the line or the eye.")
    for i, L in enumerate(Ls):
        if np.any(np.all(L == 0, axis=-1)):
            raise ProblemError(f"{where} passes through light {i + 1}; move the line or the light.")
    return P, N, V, Ls, distances


def shade_sweep(problem: Problem, precision: str = "float64") -> SweepSamples:
    """Shade every sample of the sweep with the batch path.

    >>> from phongcalc.input.toml import load_problem
    >>> run = shade_sweep(load_problem("problems/q09-grey-world-sweep.toml"))
    >>> round(float(run.x[100]), 6), round(float(run.I_unclamped[100, 0]), 4)  # lecture Q9
    (0.0, 1.295)
    """
    P, N, V, Ls, distances = sweep_geometry(problem)
    shading = shade_batch(problem, precision, N, V, Ls, distances, shadow_masks(problem, P, Ls))
    sweep: Sweep = problem.sweep
    direction = np.array([float(b - a) for a, b in zip(sweep.start, sweep.stop, strict=True)])
    d = P - P[0]
    s = np.hypot(np.hypot(d[:, 0], d[:, 1]), d[:, 2])  # hypot: a line to 1e308 does not overflow
    moving = [c for c in range(3) if direction[c] != 0]
    axis = "xyz"[moving[0]] if len(moving) == 1 else None

    def full(x):
        return np.broadcast_to(np.asarray(x, dtype=np.float64), P.shape).copy()

    N_dot_L, R_dot_V = [], []
    for rec in shading.lights:
        N_dot_L.append(None if rec.N_dot_L_raw is None else np.asarray(rec.N_dot_L_raw, float))
        R_dot_V.append(None if rec.spec_dot_raw is None else np.asarray(rec.spec_dot_raw, float))
    return SweepSamples(
        problem,
        shading.precision,
        s,
        P,
        axis,
        full(shading.ambient),
        full(shading.diffuse),
        full(shading.specular),
        full(shading.I_unclamped),
        full(shading.I),
        N_dot_L,
        R_dot_V,
    )


def refine_peak(run: SweepSamples, light: int, k: int, rounds: int = 4, points: int = 101):
    """Where R̂·V̂ (N̂·Ĥ) of ``light`` is largest near sample k: finer and finer grids between
    the neighbouring samples, each shaded by the batch path. Returns (x, the dot product)."""
    problem = run.problem
    dt = 1 / (len(run.s) - 1)
    lo, hi = max(0.0, (k - 1) * dt), min(1.0, (k + 1) * dt)
    for _ in range(rounds):
        t = np.linspace(lo, hi, points)
        P, N, V, Ls, distances = sweep_geometry(problem, t)
        lit = shadow_masks(problem, P, Ls)
        shading = shade_batch(problem, run.precision, N, V, Ls, distances, lit)
        dots = np.asarray(shading.lights[light].spec_dot_raw, dtype=np.float64)
        j = int(np.argmax(dots))
        width = (hi - lo) / (points - 1)
        lo, hi = max(0.0, t[j] - width), min(1.0, t[j] + width)
    if run.axis is None:
        sweep: Sweep = problem.sweep
        length = math.hypot(*(float(c) for c in sub(sweep.stop, sweep.start)))  # no overflow
        return float(t[j] * length), float(dots[j])
    return float(P[j, "xyz".index(run.axis)]), float(dots[j])


@dataclass(frozen=True)
class KeyPoint:
    """A named place on the sweep: where a term peaks, the mirror point, a clamp interval."""

    name: str
    x: float
    value: float | None = None
    until: float | None = None  # the end of an interval (clamping)
    text: str = ""


def key_points(run: SweepSamples) -> list[KeyPoint]:
    """Where each term peaks, where R̂·V̂ is largest (1 at the mirror point), where I clamps.

    A term's size at a sample is its largest channel. Positions are sample positions, so they are
    exact to within one step.
    """
    x = run.x
    where = run.axis or "s"
    points = []
    flat = np.ptp(run.ambient.max(axis=-1)) == 0
    for name, term in (
        ("ambient", run.ambient),
        ("diffuse", run.diffuse),
        ("specular", run.specular),
        ("total", run.I_unclamped),
    ):
        size = term.max(axis=-1)
        k = int(np.argmax(size))
        if name == "ambient" and flat:
            points.append(KeyPoint(name, float(x[0]), float(size[0]), float(x[-1]), "constant"))
            continue
        if size[k] == 0:
            points.append(KeyPoint(name, float(x[k]), 0.0, text="zero everywhere"))
            continue
        points.append(KeyPoint(f"{name} peak", float(x[k]), float(size[k])))
    symbol = "R̂·V̂" if run.problem.model == "phong" else "N̂·Ĥ"
    close = 1e-9 if run.precision == "float64" else 1e-5
    for i, dots in enumerate(run.R_dot_V):
        if dots is None:
            continue
        k = int(np.argmax(dots))
        label = f"mirror point, light {i + 1}" if len(run.R_dot_V) > 1 else "mirror point"
        if dots[k] >= 1 - close:
            points.append(KeyPoint(label, float(x[k]), float(dots[k]), text=f"{symbol} = 1"))
            continue
        at, best = refine_peak(run, i, k)
        if best >= 1 - close:
            text = f"{symbol} = 1 between samples"
        else:
            text = f"largest {symbol} = {g4(best)}: no exact mirror point on this line"
        points.append(KeyPoint(label, at, best, text=text))
    over = np.any(run.I_unclamped > 1, axis=-1)
    if np.any(over):
        # Runs of consecutive clamped samples, each reported as an interval.
        edges = np.flatnonzero(np.diff(np.concatenate([[0], over.astype(int), [0]])))
        for a, b in zip(edges[::2], edges[1::2], strict=True):
            points.append(
                KeyPoint("total clamps", float(x[a]), 1.0, float(x[b - 1]), "I > 1, shown as 1")
            )
    else:
        points.append(KeyPoint("total clamps", float(x[0]), None, text="nowhere: I ≤ 1"))
    del where
    return points


# Spheres --------------------------------------------------------------------------------------
def brightest_reachable(problem: Problem) -> tuple[bool, str]:
    """Whether one point of the sphere has N̂·L̂ = 1 for every light and R̂·V̂ = 1, exactly.

    Both hold at a point only where N̂ = L̂ = V̂: every light and the eye lie on one ray from the
    centre (a direction ``L`` or an orthographic ``V`` counts as a point at infinity).
    """
    sphere: Sphere = problem.sphere
    eye_dir = sub(problem.eye, sphere.center) if problem.eye is not None else problem.V
    for i, light in enumerate(problem.lights):
        to_light = light.L if light.position is None else sub(light.position, sphere.center)
        parallel = not any(
            a * b - c * d
            for a, b, c, d in (
                (to_light[1], eye_dir[2], to_light[2], eye_dir[1]),
                (to_light[2], eye_dir[0], to_light[0], eye_dir[2]),
                (to_light[0], eye_dir[1], to_light[1], eye_dir[0]),
            )
        )
        if not (parallel and dot(to_light, eye_dir) > 0):
            return False, (
                f"light {i + 1} is not in the eye's direction from the centre, and N̂·L̂ = 1 "
                "with R̂·V̂ = 1 needs L̂ = V̂"
            )
        if light.position is not None and dot(to_light, to_light) <= sphere.radius**2:
            return False, f"light {i + 1} is inside the sphere"
    return True, "at the point facing the eye, where N̂ = L̂ = V̂"


