"""Scenes with more than one point: a sweep of the point along a line, and a sphere.

A problem file asks for one of them with a section of its own (read strictly here, registered on
:mod:`phongcalc.load`)::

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

Lights may be directions (``L``) or positions; the eye a position (``[geometry] eye``, so V
changes along the sweep or over the sphere) or a direction (``[geometry] V``: orthographic).
Samples are shaded under the scene's effect plan by :func:`phongcalc.engine.shade_points` (the
batch engine, every value kept: sweeps, the sphere's key pixels) or, for a picture, by
:func:`phongcalc.batch.shade_image` (the fused kernel, colour only); nothing here computes a
term of the model.

The file still stands for one point, so ``shade`` and the derivation work on it: the sweep's
first point, or the sphere's point nearest the eye (its centre pixel).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field, replace
from fractions import Fraction

from . import load
from .errors import ProblemError
from .lazy import lazy_module
from .problem import Light, Problem, Vec, dot, sub

np = lazy_module("numpy", globals(), "np")  # reading a file needs none: `list` stays light

SWEEP_KEYS = ("from", "to", "steps")
SPHERE_KEYS = ("center", "radius", "size")
MAX_STEPS = 100_000
MAX_SIZE = 8192
GEOMETRY_LIMIT = Fraction(10) ** 30  # sphere sizes and positions: they must fit float32
EYE_RADII = 10**6  # beyond, the perspective rays' sphere test cancels away in float64


@dataclass(frozen=True)
class Sweep:
    """The point moves from ``start`` to ``stop`` in ``steps`` samples (both ends included)."""

    start: Vec
    stop: Vec
    steps: int = 201


@dataclass(frozen=True)
class Sphere:
    """A sphere of ``radius`` around ``center``; ``size`` pixels a side when solved."""

    center: Vec
    radius: Fraction
    size: int = 201


def check_section(raw: object, keys: tuple[str, ...], place, required: tuple[str, ...]) -> dict:
    if not isinstance(raw, dict):
        raise ProblemError(f"{place(None)} is {load.describe(raw)}; make it a table.")
    for key in raw:
        if key not in keys:
            raise ProblemError(
                f'{place(None)} unknown key "{key}"; expected one of {load.quoted(keys)}.'
            )
    for key in required:
        if key not in raw:
            raise ProblemError(f'{place(None)} is missing "{key}"; add it.')
    return raw


def read_count(raw: dict, key: str, place, default: int, low: int, high: int, what: str) -> int:
    value = raw.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ProblemError(
            f"{place(key)} is {load.describe(value)}; give {what}, a whole number from {low} "
            f"to {high}."
        )
    return value


def read_sweep(raw: object, place) -> Sweep:
    """``[sweep]``: ``from``, ``to`` (points) and ``steps``; unknown keys are errors."""
    table = check_section(raw, SWEEP_KEYS, place, ("from", "to"))
    start = load.to_vector(table["from"], place("from"), "start point", nonzero=False)
    stop = load.to_vector(table["to"], place("to"), "end point", nonzero=False)
    check_points(place("from"), start, "point")
    check_points(place("to"), stop, "point")
    if start == stop:
        raise ProblemError(f'{place("to")} equals "from"; give a line of nonzero length.')
    steps = read_count(table, "steps", place, 201, 2, MAX_STEPS, "the number of samples")
    return Sweep(start, stop, steps)


def read_sphere(raw: object, place) -> Sphere:
    """``[sphere]``: ``center``, ``radius`` > 0 and ``size`` (pixels a side)."""
    table = check_section(raw, SPHERE_KEYS, place, ("center", "radius"))
    center = load.to_vector(table["center"], place("center"), "centre", nonzero=False)
    radius = load.to_fraction(table["radius"], place("radius"), "a radius > 0")
    if radius <= 0:
        raise ProblemError(f"{place('radius')} must be above 0; give the sphere's radius.")
    # The pixels' geometry squares lengths in float64: keep them far from overflow/underflow.
    if not 1 / GEOMETRY_LIMIT <= radius <= GEOMETRY_LIMIT:
        raise ProblemError(f"{place('radius')} is out of range; give a radius from 1e-30 to 1e30.")
    if any(abs(c) > GEOMETRY_LIMIT for c in center):
        raise ProblemError(f"{place('center')} is out of range; give coordinates within ±1e30.")
    size = read_count(table, "size", place, 201, 1, MAX_SIZE, "the image size in pixels")
    return Sphere(center, radius, size)


def float_direction(v) -> np.ndarray:
    """A direction in float64: first scaled by the exact power of two that brings its largest
    component into [1, 2), so 1e309 or 1e-330 neither overflows nor vanishes (a direction does
    not change when scaled)."""
    from .arith import scaled_direction

    return np.array([float(x) for x in (scaled_direction(v) if any(v) else v)])


FLOAT64_LIMIT = Fraction(sys.float_info.max)


def check_points(place, v, what: str, limit: Fraction = FLOAT64_LIMIT) -> None:
    """A point of a picture or a sweep must be a float64 (the points are computed in it); a
    sphere's and an occluder's within ±1e30 (their pixels square lengths)."""
    if any(abs(c) > limit for c in v):
        bound = "±1e30" if limit == GEOMETRY_LIMIT else "±1.7e308 (float64)"
        raise ProblemError(f"{place} is out of range; give {what} coordinates within {bound}.")


def exact_of(x: np.ndarray) -> Vec:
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
        eye = load.to_vector(geometry["eye"], where("geometry", "eye"), "eye position", False)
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
        toward = load.to_vector(geometry["V"], where("geometry", "V"), "view direction")
    else:
        raise ProblemError(
            f'{where("geometry")} is missing "eye" or "V"; give the eye (perspective) or V '
            "(orthographic view along −V)."
        )
    # ‖u‖ as BLAS's fused dot product rounds it (u·u one fma at a time), in plain floats, of the
    # direction scaled by a power of two first (1e309 or 1e-330 neither overflows nor vanishes).
    from .arith import scaled_direction

    u = [float(x) for x in (scaled_direction(toward) if any(toward) else toward)]
    uu = u[0] * u[0]
    for c in u[1:]:
        uu = float(Fraction(c) * Fraction(c) + Fraction(uu))
    size = math.sqrt(uu)
    r = float(sphere.radius)
    front = [float(c) + r * (x / size) for c, x in zip(sphere.center, u, strict=True)]
    return {"P": exact_of(front), "N": toward}


@dataclass(frozen=True)
class Occluder:
    """A sphere that casts shadows (and is drawn) in a sphere or sweep scene."""

    center: Vec
    radius: Fraction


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
        center = load.to_vector(table["center"], at("center"), "centre", nonzero=False)
        radius = load.to_fraction(table["radius"], at("radius"), "a radius > 0")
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


load.EXTENSION_SECTIONS["sweep"] = read_sweep
load.EXTENSION_SECTIONS["sphere"] = read_sphere
load.EXTENSION_SECTIONS["occluders"] = read_occluders
load.EXTENSION_POINTS["sweep"] = sweep_point
load.EXTENSION_POINTS["sphere"] = sphere_point
load.EXTENSION_POINTS["occluders"] = occluders_point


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
    occluders = problem.extra.get("occluders")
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
    """:func:`~phongcalc.engine.shade_points` on arrays: the full Shading, every value kept."""
    from .arith import FloatArith
    from .batch import directions_as
    from .engine import shade_points

    ar = FloatArith(batch_precision(precision))
    cast = [None if x is None else directions_as(x, ar.dtype) for x in (N, V)]
    Ls = [None if L is None else directions_as(L, ar.dtype) for L in Ls]
    distances = [None if d is None else np.asarray(d, dtype=ar.dtype) for d in distances]
    return shade_points(problem, ar, cast[0], cast[1], Ls, distances, lit_masks)


def shade_colours(
    problem: Problem, precision: str, N, V, Ls, distances, lit_masks=None
) -> np.ndarray:
    """The clamped colours I (k, 3) only, through the chunked driver of the batch path.

    ``phongcalc.batch.shade_image`` runs the fused kernel chunk by chunk (fast, in cache); it
    is the same model, so an image equals :func:`shade_batch`'s ``I`` within float rounding.
    """
    from .batch import shade_image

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
    sweep: Sweep = problem.extra["sweep"]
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

    >>> from phongcalc.load import load_problem
    >>> run = shade_sweep(load_problem("problems/q09-grey-world-sweep.toml"))
    >>> round(float(run.x[100]), 6), round(float(run.I_unclamped[100, 0]), 4)  # lecture Q9
    (0.0, 1.295)
    """
    P, N, V, Ls, distances = sweep_geometry(problem)
    shading = shade_batch(problem, precision, N, V, Ls, distances, shadow_masks(problem, P, Ls))
    sweep: Sweep = problem.extra["sweep"]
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
        sweep: Sweep = problem.extra["sweep"]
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
            text = f"largest {symbol} = {best:.4g}: no exact mirror point on this line"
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
    sphere: Sphere = problem.extra["sphere"]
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


# Answers for solve: a sweep's key points, a sphere's darkest and brightest pixel -------------
def point_derivation(problem: Problem, precision: str):
    """The derivation of the point the file stands for (its keys keep the JSON contract)."""
    from dataclasses import replace

    from .engine import shade
    from .steps import derive

    point = replace(problem, expected=None)  # the file's [expected] is about the sweep/sphere
    reference = None if precision == "exact" else shade(point, "mp:50")
    return derive(shade(point, precision), reference)


def colour_list(c) -> list[float]:
    return [float(x) for x in c]


def colour_text(c) -> str:
    """A triple as shown: given fractions exactly, computed floats to 4 digits."""
    from .numerals import floats_text, fraction_text

    if all(isinstance(x, Fraction) for x in c):
        return "[" + ", ".join(fraction_text(x) for x in c) + "]"
    return floats_text(c)


def equals(c) -> str:
    """``= [0.12, 0.12, 0]``, or ``≈ [1.153, …]`` when the four digits round."""
    from .numerals import rounds

    return ("≈ " if rounds(c) else "= ") + colour_text(c)


def matches(got, want, tolerance) -> bool:
    return bool(np.all(np.abs(np.asarray(got, float) - np.asarray(want, float)) <= tolerance))


class Shows:
    """Jupyter and print() for a sweep's or a sphere's answer: the command line's printers."""

    def _repr_markdown_(self) -> str:
        return self.markdown()

    def __str__(self) -> str:
        from .render import plain_text

        return plain_text([self])


@dataclass
class SweepAnswer(Shows):
    """``solve`` on a sweep: the samples, their key points and the point derivation."""

    run: SweepSamples
    points: list[KeyPoint]
    precision_asked: str  # for the point derivation, made only when JSON asks for it
    checks: dict[str, bool] = field(default_factory=dict)
    expected: dict[str, list[float]] = field(default_factory=dict)

    @property
    def problem(self) -> Problem:
        return self.run.problem

    def peak(self) -> tuple[int, np.ndarray, np.ndarray]:
        """The sample where the total (largest channel, before clamping) is largest."""
        k = int(np.argmax(self.run.I_unclamped.max(axis=-1)))
        return k, self.run.I_unclamped[k], self.run.I[k]

    def json_object(self) -> dict:
        from .render import json_object

        point = point_derivation(self.problem, self.precision_asked)
        obj = with_shadows(json_object(point), self.problem)
        k, unclamped, clamped = self.peak()
        obj["kind"] = "sweep"
        obj["sweep"] = {
            "precision": self.run.precision,
            "from": colour_list(self.problem.extra["sweep"].start),
            "to": colour_list(self.problem.extra["sweep"].stop),
            "steps": len(self.run.s),
            "axis": self.run.axis,
            "key_points": [
                {
                    "name": p.name,
                    "x": p.x,
                    "value": p.value,
                    "until": p.until,
                    "text": p.text,
                }
                for p in self.points
            ],
            "peak": {
                "x": float(self.run.x[k]),
                "P": colour_list(self.run.P[k]),
                "I_unclamped": colour_list(unclamped),
                "I": colour_list(clamped),
            },
        }
        obj["derivations"] = [{"at": label, **json_object(d)} for label, d in self.derivations()]
        return with_checks(obj, self.checks, self.expected)

    def rich_text(self):
        from rich.console import Group
        from rich.text import Text

        from .escape import terminal
        from .plot import chart_sweep

        p, run = self.problem, self.run
        parts = [Text(terminal(p.title), style="bold underline")]
        meta = [p.path] + ([p.source] if p.source else [])
        meta += [f"model: {p.model}", f"precision: {run.precision} (the batch path)"]
        parts.append(Text(terminal("  ·  ".join(meta)), style="dim"))
        if p.reading:
            parts.append(Text(f"Reading: {terminal(p.reading)}", style="italic"))
        sweep: Sweep = p.extra["sweep"]
        parts.append(
            Text(
                f"The point moves from {colour_text(sweep.start)} to {colour_text(sweep.stop)} in "
                f"{sweep.steps} steps; N = {colour_text(p.N)} stays fixed.",
                style="cyan",
            )
        )
        parts.append(chart_sweep(run))
        axis = run.axis or "s"
        for point in self.points:
            line = Text(f"  {point.name:<24}", style="bold")
            if point.until is not None:
                line.append(f"{axis} = {point.x:.4g} … {point.until:.4g}")
            else:
                line.append(f"{axis} = {point.x:.4g}")
            if point.value is not None and not point.text.startswith(("R̂", "N̂", "largest")):
                line.append(f", {point.value:.4g}")
            if point.text:
                line.append(f"  ({point.text})", style="dim")
            parts.append(line)
        parts.extend(check_lines(self.checks, self.expected))
        return Group(*parts)

    def sample_points(self) -> list[tuple[str, int]]:
        """(label, sample) of the places a handout derives in full: the diffuse peak and each
        light's mirror point (the sample nearest it)."""
        run, out = self.run, []
        size = run.diffuse.max(axis=-1)
        if size.max() > 0:
            k = int(np.argmax(size))
            out.append((f"the diffuse peak ({run.axis or 's'} = {run.x[k]:.4g})", k))
        for i, dots in enumerate(run.R_dot_V):
            if dots is None:
                continue
            k = int(np.argmax(dots))
            which = f", light {i + 1}" if len(run.R_dot_V) > 1 else ""
            label = f"the mirror point{which} ({run.axis or 's'} = {run.x[k]:.4g})"
            if all(k != j for _, j in out):
                out.append((label, k))
        return out

    def derivations(self):
        """(label, Derivation) at each of :meth:`sample_points`, in the asked precision."""
        return [
            (label, point_derivation(sweep_sample(self.problem, k), self.precision_asked))
            for label, k in self.sample_points()
        ]

    def scene_lines(self) -> list[str]:
        p, sweep = self.problem, self.problem.extra["sweep"]
        lines = [
            f"The point moves from {colour_text(sweep.start)} to {colour_text(sweep.stop)} in "
            f"{sweep.steps} samples; N = {colour_text(p.N)} stays fixed."
        ]
        return lines + scene_description(p)

    def markdown(self, figure: str | None = None) -> str:
        from .render import derivation_markdown, markdown_text

        p, axis = self.problem, self.run.axis or "s"
        lines = [f"## {markdown_text(p.title)}", ""]
        lines += [handout_meta(p, f"{self.run.precision} (the batch path)"), ""]
        if p.reading:
            lines += [f"> **Reading.** {markdown_text(p.reading)}", ""]
        lines += ["**Scene.** " + markdown_text(" ".join(self.scene_lines())), ""]
        lines += ["**Plan.** " + markdown_text(" ".join(plan_sentences(p))), ""]
        if figure:
            lines += [f"![{markdown_text(p.title)}]({figure})", ""]
        lines += [f"| key point | {axis} | value | note |", "|---|---|---|---|"]
        for kp in self.points:
            where = f"{kp.x:.4g}" + (f" … {kp.until:.4g}" if kp.until is not None else "")
            value = "" if kp.value is None else f"{kp.value:.4g}"
            lines.append(f"| {kp.name} | {where} | {value} | {markdown_text(kp.text)} |")
        lines.append("")
        for label, d in self.derivations():
            lines += [f"### At {markdown_text(label)}", ""]
            lines += [derivation_markdown(d, heading=False)]
        lines += check_markdown(self.checks, self.expected)
        return "\n".join(lines).rstrip() + "\n"

    def latex(self, figure: str | None = None) -> str:
        from .render import derivation_latex, latex_text

        p, axis = self.problem, self.run.axis or "s"
        rows = [
            rf"{latex_text(kp.name)} & {kp.x:.4g}"
            + (f" -- {kp.until:.4g}" if kp.until is not None else "")
            + (rf" & {kp.value:.4g} \\" if kp.value is not None else r" & \\")
            for kp in self.points
        ]
        body = [rf"\section*{{{latex_text(p.title)}}}"]
        body.append(r"\noindent " + latex_text(handout_meta(p, self.run.precision, md=False))
                    + r"\par")
        if p.reading:
            body.append(r"\begin{quote}\textit{Reading.} " + latex_text(p.reading)
                        + r"\end{quote}")
        body.append(r"\noindent\textbf{Scene.} " + latex_text(" ".join(self.scene_lines()))
                    + r"\par")
        body.append(r"\noindent\textbf{Plan.} " + latex_text(" ".join(plan_sentences(p)))
                    + r"\par")
        if figure:
            body.append(latex_figure(figure))
        body += [
            r"\begin{tabular}{lll}",
            rf"key point & ${axis}$ & value \\ \hline",
            *rows,
            r"\end{tabular}",
        ]
        for label, d in self.derivations():
            body.append(rf"\subsection*{{At {latex_text(label)}}}")
            body.append(derivation_latex(d, heading=False))
        body += check_latex(self.checks, self.expected)
        return "\n".join(body)


def sweep_sample(problem: Problem, k: int) -> Problem:
    """The point problem at sample k of a sweep, exactly: P = from + (to − from)·k/(steps − 1)."""
    sweep: Sweep = problem.extra["sweep"]
    t = Fraction(k, sweep.steps - 1)
    P = tuple(a + (b - a) * t for a, b in zip(sweep.start, sweep.stop, strict=True))
    V = sub(problem.eye, P) if problem.eye is not None else problem.V
    title = f"{problem.title}, at P = {colour_text(P)}"
    return replace(problem, P=P, V=V, title=title, extra={}, expected=None)


def scene_description(p: Problem) -> list[str]:
    """The lights and the eye, in words, for a handout."""
    lines = []
    for i, light in enumerate(p.lights):
        where = (
            f"toward L = {colour_text(light.L)}"
            if light.position is None
            else f"at {colour_text(light.position)}"
        )
        extra = []
        if light.attenuation is not None:
            extra.append("attenuation (a, b, c) = " + colour_text(light.attenuation))
        if light.spot_direction is not None:
            extra.append(
                f"a spotlight along D = {colour_text(light.spot_direction)}, cutoff "
                f"{float(light.spot_cutoff):g}°, exponent {float(light.spot_exponent):g}"
            )
        if light.in_shadow:
            extra.append("in shadow")
        tail = f" ({'; '.join(extra)})" if extra else ""
        lines.append(f"Light {i + 1}: I_L = {colour_text(light.I_L)} {where}{tail}.")
    if p.eye is not None:
        lines.append(f"The eye is at {colour_text(p.eye)}.")
    else:
        lines.append(f"The eye looks along −V, V = {colour_text(p.V)} (orthographic).")
    lines.append(
        f"Material: k_a = {colour_text(p.k_a)}, k_d = {colour_text(p.k_d)}, "
        f"k_s = {colour_text(p.k_s)}, n = {float(p.n):g}; I_a = {colour_text(p.I_a)}; "
        f"model {p.model}."
    )
    return lines


def plan_sentences(p: Problem) -> tuple[str, ...]:
    """The scene's effect plan (for every point, not the one the file stands for)."""
    from .plan import plan_scene

    sentences = plan_scene(p, point=False).sentences
    if p.extra.get("occluders"):
        sentences += (f"{len(p.extra['occluders'])} occluder(s) cast shadows.",)
    return sentences


def handout_meta(p: Problem, precision: str, md: bool = True) -> str:
    from .escape import markdown_code
    from .render import markdown_text

    meta = [markdown_code(p.path) if md else p.path]
    meta += [markdown_text(p.source) if md else p.source] if p.source else []
    return " · ".join(meta + [f"model: {p.model}", f"precision: {precision}"])


def latex_figure(figure: str) -> str:
    from .render import latex_path

    return "\n".join(
        [
            r"\begin{center}",
            rf"\includegraphics[width=0.8\linewidth]{{{latex_path(figure)}}}",
            r"\end{center}",
        ]
    )


def check_markdown(checks: dict, expected: dict) -> list[str]:
    out = [""] if checks else []
    for key, ok in checks.items():
        mark = "✓ matches" if ok else "✗ differs from"
        out.append(f"- {mark} the expected {key} = {colour_text(expected[key])}")
    return out


def check_latex(checks: dict, expected: dict) -> list[str]:
    from .render import latex_text

    return [
        r"\noindent "
        + latex_text(f"{'matches' if ok else 'differs from'} the expected {key} = "
                     f"{colour_text(expected[key])}")
        + r"\par"
        for key, ok in checks.items()
    ]


def with_shadows(obj: dict, problem: Problem) -> dict:
    """The point's plan knows no occluders; a picture with them calls for shadows."""
    if problem.extra.get("occluders") and "shadow" not in obj.get("effects", []):
        obj["effects"] = [*obj.get("effects", []), "shadow"]
        obj.get("skipped", {}).pop("shadow", None)
    return obj


def with_checks(obj: dict, checks: dict, expected: dict) -> dict:
    """The picture's [expected] checks (peak, darkest, brightest) in place of the point's."""
    obj.pop("expected", None)
    obj.pop("matches_expected", None)
    if checks:
        obj["expected"] = expected
        obj["matches_expected"] = all(checks.values())
    return obj


def check_lines(checks: dict, expected: dict):
    from rich.text import Text

    out = []
    for key, ok in checks.items():
        mark, style = ("✓ matches", "green") if ok else ("✗ differs from", "bold red")
        out.append(Text(f"{mark} the expected {key} = {colour_text(expected[key])}", style=style))
    return out


def solve_sweep(problem: Problem, precision: str) -> SweepAnswer:
    """Shade the sweep; its ``[expected]`` I and I_unclamped are those of its brightest sample."""
    run = shade_sweep(problem, batch_precision(precision))
    answer = SweepAnswer(run, key_points(run), precision)
    if problem.expected is not None:
        k, unclamped, clamped = answer.peak()
        tol = float(problem.expected.tolerance)
        for key, got in (("I", clamped), ("I_unclamped", unclamped)):
            want = getattr(problem.expected, key)
            if want is not None:
                answer.expected[key] = colour_list(want)
                answer.checks[key] = matches(got, answer.expected[key], tol)
    return answer


@dataclass(frozen=True)
class Pixel:
    """One pixel of a rendered sphere, with the values that explain its colour."""

    row: int
    col: int
    P: tuple[float, ...]
    N_hat: tuple[float, ...]
    I_unclamped: tuple[float, ...]
    I: tuple[float, ...]
    N_dot_L: tuple  # per light, raw (before max(0, ·)); None for a light the plan drops
    R_dot_V: tuple  # per light, raw; N̂·Ĥ for Blinn-Phong

    def json_object(self, model: str) -> dict:
        spec = "R_dot_V" if model == "phong" else "N_dot_H"
        return {
            "pixel": [self.row, self.col],
            "P": list(self.P),
            "N_hat": list(self.N_hat),
            "N_dot_L": list(self.N_dot_L),
            spec: list(self.R_dot_V),
            "I_unclamped": list(self.I_unclamped),
            "I": list(self.I),
        }


@dataclass(frozen=True)
class Analytic:
    """The lecture's analytic answer and whether this scene's image reaches it."""

    I_unclamped: tuple[float, ...]
    I: tuple[float, ...]
    reachable: bool
    reached: bool
    why: str

    @property
    def verdict(self) -> str:
        if self.reached:
            return "reached"
        return "not reached" if self.reachable else "cannot be reached with this light and eye"


@dataclass
class SphereAnswer(Shows):
    """``solve`` on a sphere: the darkest and brightest pixel beside the analytic answers."""

    problem: Problem
    precision: str
    size: int
    darkest: Pixel
    brightest: Pixel
    analytic_darkest: Analytic
    analytic_brightest: Analytic
    precision_asked: str  # for the point derivation, made only when JSON asks for it
    checks: dict[str, bool] = field(default_factory=dict)
    expected: dict[str, list[float]] = field(default_factory=dict)

    def json_object(self) -> dict:
        from .render import json_object

        point = point_derivation(self.problem, self.precision_asked)
        obj = with_shadows(json_object(point), self.problem)
        obj["kind"] = "sphere"
        sphere: Sphere = self.problem.extra["sphere"]
        obj["sphere"] = {
            "center": colour_list(sphere.center),
            "radius": float(sphere.radius),
            "size": self.size,
            "precision": self.precision,
            "view": "orthographic" if self.problem.eye is None else "perspective",
        }
        obj["darkest"] = self.darkest.json_object(self.problem.model)
        obj["brightest"] = self.brightest.json_object(self.problem.model)
        obj["analytic"] = {
            name: {
                "I_unclamped": list(a.I_unclamped),
                "I": list(a.I),
                "reachable": a.reachable,
                "reached": a.reached,
                "why": a.why,
            }
            for name, _, a in self.rows()
        }
        obj["derivations"] = [{"at": label, **json_object(d)} for label, d in self.derivations()]
        return with_checks(obj, self.checks, self.expected)

    def rows(self):
        """(name, pixel, analytic) for the darkest and the brightest pixel."""
        return (
            ("darkest", self.darkest, self.analytic_darkest),
            ("brightest", self.brightest, self.analytic_brightest),
        )

    def pixel_text(self, px: Pixel) -> str:
        spec = "R̂·V̂" if self.problem.model == "phong" else "N̂·Ĥ"

        def dots(values):
            return ", ".join("dropped" if v is None else f"{v:.4g}" for v in values) or "no light"

        return (
            f"pixel (row {px.row}, col {px.col}), N̂·L̂ = {dots(px.N_dot_L)}, "
            f"{spec} = {dots(px.R_dot_V)}"
        )

    def rich_text(self):
        from rich.console import Group
        from rich.text import Text

        from .escape import terminal

        p = self.problem
        parts = [Text(terminal(p.title), style="bold underline")]
        view = "orthographic along −V" if p.eye is None else "perspective from the eye"
        meta = [p.path] + ([p.source] if p.source else [])
        meta += [f"model: {p.model}", f"precision: {self.precision} (the batch path)"]
        parts.append(Text(terminal("  ·  ".join(meta)), style="dim"))
        if p.reading:
            parts.append(Text(f"Reading: {terminal(p.reading)}", style="italic"))
        parts.append(
            Text(f"Rendered {self.size}×{self.size}, {view}; row 0 is the top.", style="cyan")
        )
        for name, px, analytic in self.rows():
            r, g, b = (round(255 * x) for x in px.I)
            line = Text(f"{name.capitalize():<10} ", style="bold")
            line.append("    ", style=f"on rgb({r},{g},{b})")
            line.append(f" I {equals(px.I_unclamped)}", style="bold")
            if px.I_unclamped != px.I:
                line.append(f" → {colour_text(px.I)}", style="bold")
            line.append(f"  at {self.pixel_text(px)}")
            parts.append(line)
            what = "ambient only" if name == "darkest" else "every term at its maximum"
            verdict = analytic.verdict
            style = "green" if analytic.reached else "yellow"
            note = Text(f"{'':<11}analytic ({what}): {colour_text(analytic.I_unclamped)}")
            if analytic.I_unclamped != analytic.I:
                note.append(f" → {colour_text(analytic.I)}")
            note.append(f"; {verdict}: {analytic.why}.", style=style)
            parts.append(note)
        parts.extend(check_lines(self.checks, self.expected))
        return Group(*parts)

    def derivations(self):
        """(label, Derivation) at the darkest and the brightest pixel, from the pixel's point."""
        out = []
        for name, px, _ in self.rows():
            label = f"the {name} pixel (row {px.row}, col {px.col})"
            precision = "float64" if self.precision_asked == "exact" else self.precision_asked
            out.append((label, point_derivation(pixel_problem(self.problem, px), precision)))
        return out

    def scene_lines(self) -> list[str]:
        p, sphere = self.problem, self.problem.extra["sphere"]
        view = "orthographic along −V" if p.eye is None else "perspective from the eye"
        lines = [
            f"A sphere of radius {float(sphere.radius):g} around {colour_text(sphere.center)}, "
            f"rendered {self.size}×{self.size}, {view}; row 0 is the top."
        ]
        return lines + scene_description(p)

    def markdown(self, figure: str | None = None) -> str:
        from .render import derivation_markdown, markdown_text

        p = self.problem
        lines = [f"## {markdown_text(p.title)}", ""]
        lines += [handout_meta(p, f"{self.precision} (the batch path)"), ""]
        if p.reading:
            lines += [f"> **Reading.** {markdown_text(p.reading)}", ""]
        lines += ["**Scene.** " + markdown_text(" ".join(self.scene_lines())), ""]
        lines += ["**Plan.** " + markdown_text(" ".join(plan_sentences(p))), ""]
        if figure:
            lines += [f"![{markdown_text(p.title)}]({figure})", ""]
        lines += ["| pixel | I | where | analytic |", "|---|---|---|---|"]
        for name, px, a in self.rows():
            lines.append(
                f"| {name} | {colour_text(px.I_unclamped)} | {self.pixel_text(px)} | "
                f"{colour_text(a.I_unclamped)} ({a.verdict}: "
                f"{a.why}) |"
            )
        lines.append("")
        for label, d in self.derivations():
            lines += [f"### At {markdown_text(label)}", ""]
            lines += [derivation_markdown(d, heading=False)]
        lines += check_markdown(self.checks, self.expected)
        return "\n".join(lines).rstrip() + "\n"

    def latex(self, figure: str | None = None) -> str:
        from .render import derivation_latex, latex_text

        p = self.problem
        body = [rf"\section*{{{latex_text(p.title)}}}"]
        body.append(r"\noindent " + latex_text(handout_meta(p, self.precision, md=False))
                    + r"\par")
        if p.reading:
            body.append(r"\begin{quote}\textit{Reading.} " + latex_text(p.reading)
                        + r"\end{quote}")
        body.append(r"\noindent\textbf{Scene.} " + latex_text(" ".join(self.scene_lines()))
                    + r"\par")
        body.append(r"\noindent\textbf{Plan.} " + latex_text(" ".join(plan_sentences(p)))
                    + r"\par")
        if figure:
            body.append(latex_figure(figure))
        body.append(r"\begin{itemize}")
        for name, px, a in self.rows():
            body.append(
                rf"\item {name}: "
                + latex_text(f"I = {colour_text(px.I_unclamped)} at {self.pixel_text(px)}")
                + "; analytic "
                + latex_text(f"{colour_text(a.I_unclamped)}, {a.why}.")
            )
        body.append(r"\end{itemize}")
        for label, d in self.derivations():
            body.append(rf"\subsection*{{At {latex_text(label)}}}")
            body.append(derivation_latex(d, heading=False))
        body += check_latex(self.checks, self.expected)
        return "\n".join(body)


def pixel_problem(problem: Problem, px: Pixel) -> Problem:
    """The point problem a pixel shows: its float64 point P and the normal N̂ of the sphere it
    sees there (the main one or an occluder), each light in shadow there marked so."""
    P = tuple(Fraction(x) for x in px.P)
    V = sub(problem.eye, P) if problem.eye is not None else problem.V
    Pa = np.array([px.P])
    Ls, _ = light_arrays(problem, Pa)
    lit = shadow_masks(problem, Pa, Ls)
    lights = tuple(
        replace(light, in_shadow=True) if lit is not None and not lit[i][0] else light
        for i, light in enumerate(problem.lights)
    )
    title = f"{problem.title}, at pixel (row {px.row}, col {px.col})"
    N = tuple(Fraction(x) for x in px.N_hat)
    return replace(problem, P=P, N=N, V=V, lights=lights, title=title, extra={}, expected=None)


def sphere_pixel(k: int, mask, P, shading) -> Pixel:
    """Pixel k of the mask's pixels with the engine's values there (N̂ of the sphere it sees)."""
    rows, cols = np.nonzero(mask)

    def at(values):
        return tuple(None if v is None else float(np.asarray(v)[k]) for v in values)

    return Pixel(
        int(rows[k]),
        int(cols[k]),
        tuple(float(x) for x in P[k]),
        tuple(float(x) for x in np.asarray(shading.N_hat)[k]),
        tuple(float(x) for x in np.asarray(shading.I_unclamped)[k]),
        tuple(float(x) for x in np.asarray(shading.I)[k]),
        at([rec.N_dot_L_raw for rec in shading.lights]),
        at([rec.spec_dot_raw for rec in shading.lights]),
    )


def analytic_extremes(problem: Problem):
    """Ambient only, and every term at its maximum: the lecture's Q3 and Q4 (0.12 and 1.22).

    Both are Shadings of the one engine (in 50-digit mpmath) at a point chosen for them: with no
    light at all, I = I_a·k_a; with N̂ = L̂ = V̂ for every light (N̂·L̂ = R̂·V̂ = N̂·Ĥ = 1),
    I = I_a·k_a + Σ I_L·(k_d + k_s). Attenuation and spotlights can only lower the second, so
    they are left out; a light in shadow stays out.
    """
    from .engine import shade

    toward = (Fraction(0), Fraction(0), Fraction(1))
    dark = replace(problem, lights=(), extra={})
    lights = tuple(Light(I_L=light.I_L, L=toward, in_shadow=light.in_shadow)
                   for light in problem.lights)
    bright = replace(problem, N=toward, V=toward, P=None, lights=lights, extra={})
    return shade(dark, "mp:50"), shade(bright, "mp:50")


def solve_sphere(problem: Problem, precision: str) -> SphereAnswer:
    """Render the sphere at its ``size`` and find its darkest and brightest pixel.

    A pixel's brightness is the sum of its channels before clamping; ties go to the first pixel
    in reading order (row by row from the top).
    """
    from .image import shade_sphere

    sphere: Sphere = problem.extra["sphere"]
    mask, P, shading = shade_sphere(problem, sphere.size, batch_precision(precision))
    if not np.any(mask):
        raise ProblemError(
            f"{problem.path}: [sphere] covers no pixel centre at size {sphere.size}; "
            "give a larger size."
        )
    score = np.asarray(shading.I_unclamped, dtype=np.float64).sum(axis=-1)
    darkest = sphere_pixel(int(np.argmin(score)), mask, P, shading)
    brightest = sphere_pixel(int(np.argmax(score)), mask, P, shading)
    dark, bright = analytic_extremes(problem)
    low, high = dark.I_unclamped, bright.I_unclamped
    eps = 1e-6 if batch_precision(precision) == "float64" else 1e-3
    reached_low = matches(darkest.I_unclamped, colour_list(low), eps)
    reached_high = matches(brightest.I_unclamped, colour_list(high), eps)
    if reached_low:
        why_low = "where every light is behind the surface (N̂·L̂ ≤ 0)"
        if low == high:
            why_low = "every pixel has this colour"
    else:
        why_low = "every visible pixel gets some direct light"
    reachable, why_high = brightest_reachable(problem)
    if low == high:
        reachable, why_high = True, "every pixel has this colour"
    elif reachable and not reached_high:
        why_high += "; no pixel centre falls exactly there (an odd size puts one on the axis)"
    answer = SphereAnswer(
        problem,
        shading.precision,
        sphere.size,
        darkest,
        brightest,
        Analytic(tuple(map(float, low)), tuple(map(float, dark.I)), True, reached_low, why_low),
        Analytic(
            tuple(map(float, high)), tuple(map(float, bright.I)), reachable, reached_high, why_high
        ),
        precision,
    )
    if problem.expected is not None:
        tol = float(problem.expected.tolerance)
        for key in ("darkest", "brightest"):
            want = problem.expected.values.get(key)
            if want is not None:
                got = getattr(answer, key).I
                answer.expected[key] = colour_list(want)
                answer.checks[key] = matches(got, answer.expected[key], tol)
    return answer


def solve_extension(problem: Problem, precision: str):
    """The answer ``solve`` gives for a sweep or a sphere problem."""
    if "sweep" in problem.extra:
        return solve_sweep(problem, precision)
    return solve_sphere(problem, precision)
