"""A sphere's answer: its darkest and brightest pixel beside the lecture's analytic answers.

:class:`SphereAnswer` holds the two pixels of the rendered sphere (every number from the one
engine, :func:`phongcalc.pictures.image.shade_sphere`), the analytic extremes (ambient only,
every term at its maximum: the lecture's Q3 and Q4) and, on request, the full derivation at
each pixel. It holds values only: the printers of :mod:`phongcalc.printers` show it.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from fractions import Fraction

from phongcalc.answers.sweep import colour_list, matches, point_derivation, scene_plan
from phongcalc.errors import ProblemError
from phongcalc.lazy import lazy_module
from phongcalc.model.samples import batch_precision, brightest_reachable, light_arrays, shadow_masks
from phongcalc.printers.base import Printable
from phongcalc.problem import POINT, Light, Problem, Sphere, sub

np = lazy_module("numpy", globals(), "np")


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
    ties: int = 1  # the pixels as dark (or as bright) as this one, itself included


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
class SphereAnswer(Printable):
    """``solve`` on a sphere: the darkest and brightest pixel beside the analytic answers.

    As every answer of :func:`phongcalc.solve`: ``.I`` is the colour shown at the brightest
    pixel (floats), ``.warnings`` the problem's, and it prints itself through the printers.
    """

    problem: Problem
    precision: str
    size: int
    darkest: Pixel
    brightest: Pixel
    analytic_darkest: Analytic
    analytic_brightest: Analytic
    precision_asked: str  # for the point derivation, made only when a printer asks for it
    checks: dict[str, bool] = field(default_factory=dict)
    expected: dict[str, list[float]] = field(default_factory=dict)

    @property
    def picture_precision(self) -> str:
        return self.precision

    @property
    def I(self) -> tuple[float, ...]:  # noqa: E743 - the lecture's name
        """The displayed colour at the brightest pixel."""
        return tuple(self.brightest.I)

    @property
    def warnings(self) -> tuple[str, ...]:
        return self.problem.warnings

    def point_derivation(self):
        """The derivation at the file's own point (the JSON's point keys)."""
        return point_derivation(self.problem, self.precision_asked)

    @property
    def plan(self) -> tuple[str, ...]:
        """The scene's effect plan, for every pixel."""
        return scene_plan(self.problem)

    def rows(self):
        """(name, pixel, analytic) for the darkest and the brightest pixel."""
        return (
            ("darkest", self.darkest, self.analytic_darkest),
            ("brightest", self.brightest, self.analytic_brightest),
        )

    def derivations(self):
        """(label, Derivation) at the darkest and the brightest pixel, from the pixel's point."""
        out = []
        for name, px, _ in self.rows():
            label = f"the {name} pixel (row {px.row}, col {px.col})"
            precision = "float64" if self.precision_asked == "exact" else self.precision_asked
            out.append((label, point_derivation(pixel_problem(self.problem, px), precision)))
        return out


def pixel_problem(problem: Problem, px: Pixel) -> Problem:
    """The point problem a pixel shows: its float64 point P and the normal N̂ of the sphere it
    sees there (the main one or an occluder), each light in shadow there marked so."""
    return point_problem(problem, px.P, px.N_hat, f"at pixel (row {px.row}, col {px.col})")


def point_problem(problem: Problem, P, N, where: str) -> Problem:
    """The point problem of a scene's point P (floats, taken exactly) with normal N: V toward
    the eye there, each light in shadow there (an occluder in the way) marked so."""
    Pa = np.array([[float(x) for x in P]])
    P = tuple(Fraction(float(x)) for x in P)
    V = sub(problem.eye, P) if problem.eye is not None else problem.V
    Ls, _ = light_arrays(problem, Pa)
    lit = shadow_masks(problem, Pa, Ls)
    lights = tuple(
        replace(light, in_shadow=True) if lit is not None and not lit[i][0] else light
        for i, light in enumerate(problem.lights)
    )
    title = f"{problem.title}, {where}"
    N = tuple(Fraction(float(x)) for x in N)
    return replace(problem, P=P, N=N, V=V, lights=lights, title=title,  # its occluders kept:
                   **(POINT | {"occluders": problem.occluders}), expected=None)  # a shadow's why


def score_noise(problem: Problem, N, V, eps: float = 2.0**-52):
    """A bound on each pixel's brightness error from its geometry alone (one per pixel).

    Where a pixel's ray meets the sphere at the angle θ to the normal, the rounding of the ray
    and of the intersection moves N̂ by about ε/cos θ (near the rim z = √(1 − x² − y²) takes
    the rounding of 1 − x² − y², so two mirror-image pixels differ by up to 200·ε at s04's
    rim); the brightness changes by at most G = Σ lights Σ channels I_L·(k_d + 2n·k_s) per unit
    change of N̂. The bound is 4·G·ε/cos θ (cos θ at least √ε: a grazing ray), ε float64's:
    the geometry is float64's in every precision (a shading's own rounding is the 4·ε of
    :func:`representative`)."""
    N, V = np.asarray(N, dtype=np.float64), np.asarray(V, dtype=np.float64)
    cos = np.abs(np.sum(N * V, axis=-1)) / (
        np.linalg.norm(N, axis=-1) * np.linalg.norm(V, axis=-1))
    n = float(problem.n)
    G = sum(float(light.I_L[c]) * (float(problem.k_d[c]) + 2 * n * float(problem.k_s[c]))
            for light in problem.lights for c in range(3))
    return 4 * G * eps / np.maximum(cos, np.sqrt(eps))


def representative(score, mask, P, sphere: Sphere, darkest: bool, eps: float, noise=0.0):
    """``(k, ties)``: the pixel (index among the mask's) that stands for the darkest (or the
    brightest) and how many pixels tie with it.

    Pixels tie whose score is within 4·ε·max(1, |score|) of the extreme (ε of the shading's
    arithmetic: the same colour computed by the same steps), widened by the error bound of
    each pixel's geometry and of the extreme's (``noise``, :func:`score_noise`): mirror-image
    pixels of a symmetric scene, whose true colours are equal, tie. Of the ties on the main
    sphere (on an occluder only where none is on it), the most central is the one deepest
    inside them: the region is worn away one pixel at a time from its edge (a pixel goes when
    one of its four neighbours is not a tie) and the last pixels left are the deepest; of
    those, the one nearest their centre of mass, and the first in reading order among as near.
    """
    at = int(np.argmin(score) if darkest else np.argmax(score))
    best = float(score[at])
    noise = np.broadcast_to(np.asarray(noise, dtype=np.float64), score.shape)
    tied = np.abs(score - best) <= 4 * eps * max(1.0, abs(best)) + noise + noise[at]
    C = np.array([float(x) for x in sphere.center])
    r = float(sphere.radius)
    on_main = np.abs(np.linalg.norm(P - C, axis=-1) - r) <= 1e-9 * r
    pool = tied & on_main if np.any(tied & on_main) else tied
    region = np.zeros(mask.shape, dtype=bool)
    region[mask] = pool
    while True:  # wear one pixel off the edge of every tied region
        inner = region.copy()
        inner[1:] &= region[:-1]
        inner[:-1] &= region[1:]
        inner[:, 1:] &= region[:, :-1]
        inner[:, :-1] &= region[:, 1:]
        inner[0], inner[-1], inner[:, 0], inner[:, -1] = False, False, False, False
        if not inner.any():
            break
        region = inner
    rows, cols = np.nonzero(region)
    far = (rows - rows.mean()) ** 2 + (cols - cols.mean()) ** 2
    k = int(np.argmin(far))
    index = np.cumsum(mask.ravel()) - 1  # each pixel's index among the mask's
    return int(index[rows[k] * mask.shape[1] + cols[k]]), int(tied.sum())


def sphere_pixel(k: int, mask, P, shading, ties: int = 1) -> Pixel:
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
        ties,
    )


def analytic_extremes(problem: Problem, precision: str = "mp:50"):
    """Ambient only, and every term at its maximum: the lecture's Q3 and Q4 (0.12 and 1.22).

    Both are Shadings of the one engine (in 50-digit mpmath) at a point chosen for them: with no
    light at all, I = I_a·k_a; with N̂ = L̂ = V̂ for every light (N̂·L̂ = R̂·V̂ = N̂·Ĥ = 1),
    I = I_a·k_a + Σ I_L·(k_d + k_s). Attenuation and spotlights can only lower the second, so
    they are left out; a light in shadow stays out.
    """
    from phongcalc.model.engine import shade

    toward = (Fraction(0), Fraction(0), Fraction(1))
    dark = replace(problem, lights=(), **POINT)
    lights = tuple(Light(I_L=light.I_L, L=toward, in_shadow=light.in_shadow)
                   for light in problem.lights)
    bright = replace(problem, N=toward, V=toward, P=None, lights=lights, **POINT)
    return shade(dark, precision), shade(bright, precision)


def representative_of(mask, P, shading, problem: Problem, darkest: bool):
    """The arguments of :func:`sphere_pixel` for the darkest (or brightest) pixel."""
    I_unclamped = np.asarray(shading.I_unclamped)
    eps = float(np.finfo(I_unclamped.dtype).eps) if I_unclamped.dtype.kind == "f" else 2.0**-52
    score = I_unclamped.astype(np.float64).sum(axis=-1)
    noise = score_noise(problem, shading.N_hat, shading.V_hat)
    k, ties = representative(score, mask, P, problem.sphere, darkest, eps, noise)
    return k, mask, P, shading, ties


def solve_sphere(problem: Problem, precision: str) -> SphereAnswer:
    """Render the sphere at its ``size`` and find its darkest and brightest pixel.

    A pixel's brightness is the sum of its channels before clamping; of pixels that tie, the
    answer takes the most central one on the main sphere (:func:`representative`) and says how
    many tie.
    """
    from phongcalc.pictures.image import shade_sphere

    sphere: Sphere = problem.sphere
    mask, P, shading = shade_sphere(problem, sphere.size, batch_precision(precision))
    if not np.any(mask):
        raise ProblemError(
            f"{problem.path}: [sphere] covers no pixel centre at size {sphere.size}; "
            "give a larger size."
        )
    darkest, brightest = (sphere_pixel(*representative_of(mask, P, shading, problem, dark))
                          for dark in (True, False))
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
