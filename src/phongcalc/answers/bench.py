"""What accuracy costs in time: every precision on one problem or on a fixed, seeded suite.

Every number here comes from the one engine (:func:`~phongcalc.model.engine.shade` for a point,
:func:`~phongcalc.model.batch.shade_image` for many): a mode's error is the distance of its
I_unclamped from the exact (sympy) value, measured in 50-digit mpmath so that a float64 error
of 1e-17 is not lost in rounding; its time is the median of repeated evaluations, each of the
exact ones with sympy's cache cleared first (a CLI call is always cold).

The only other shading code is :func:`obvious_shade`, the plain whole-array numpy code a
student writes first; it is here to be measured against, not to be used.

References: issue 4 ("Show what accuracy costs in time"); Ogita, Rump and Oishi (2005),
Accurate sum and dot product, SIAM J. Sci. Comput. 26(6) for the compensated dot product.
"""

from __future__ import annotations

import os
import platform
import random
import statistics
import time
from dataclasses import dataclass, field, replace
from fractions import Fraction
from pathlib import Path

import numpy as np

from phongcalc.errors import PhongError
from phongcalc.model.batch import shade_image
from phongcalc.model.engine import shade, shade_points
from phongcalc.problem import Problem

MODES = ("exact", "mp:50", "mp:20", "float64", "float32", "float16")
BATCH_MODES = ("float64", "float32", "float16")
SIZES = (256, 1024, 2048)
ERROR_DIGITS = 50


# One problem in every mode ------------------------------------------------------------------
@dataclass
class ModeResult:
    """One precision on one problem: the colour, its error against exact, the time it took."""

    mode: str
    I: tuple[float, ...] | None = None
    I_unclamped: tuple[float, ...] | None = None
    error: float | None = None  # worst channel of |I_unclamped − exact|
    seconds: float | None = None  # median time of one evaluation (shade)
    failure: str | None = None  # the message where the mode cannot represent the problem


def to_mpf(ar, x, mp):
    """A value of any backend as an mpmath number, without losing its digits."""
    if ar.exact:
        from phongcalc.model.arith.exact import certified  # right in every digit, whatever n does

        return mp.mpf(str(certified(x, ERROR_DIGITS + 5).value))
    if hasattr(ar, "mp"):
        return mp.mpf(x)
    return mp.mpf(float(x))


def colour_error(shading, exact, mp) -> float:
    """max over channels of |I_unclamped − I_unclamped(exact)|, in 50 digits."""
    worst = mp.mpf(0)
    for a, b in zip(shading.I_unclamped, exact.I_unclamped, strict=True):
        worst = max(worst, abs(to_mpf(shading.arith, a, mp) - to_mpf(exact.arith, b, mp)))
    return float(worst)


def time_shade(problem: Problem, mode: str, repeats: int) -> tuple[object, float]:
    """The shading and the median seconds of ``repeats`` evaluations (sympy cache cleared)."""
    times, shading = [], None
    clear = None
    if mode == "exact":
        from sympy.core.cache import clear_cache

        clear = clear_cache
    for _ in range(repeats):
        if clear:
            clear()
        start = time.perf_counter()
        shading = shade(problem, mode)
        times.append(time.perf_counter() - start)
    return shading, statistics.median(times)


def repeats_for(mode: str, base: int) -> int:
    return max(1, base // 10) if mode == "exact" else max(1, base // 3) if "mp" in mode else base


def compare_modes(
    problem: Problem, modes=MODES, repeats: int = 21, exact_shading=None
) -> list[ModeResult]:
    """Every mode on one problem, against its exact shading.

    >>> from phongcalc.input.toml import load_problem
    >>> rows = compare_modes(load_problem("problems/q08-point-p.toml"), repeats=1)
    >>> [(r.mode, r.error < 1e-2) for r in rows if r.mode in ("exact", "float16")]
    [('exact', True), ('float16', True)]
    """
    import mpmath

    mp = mpmath.MPContext()
    mp.dps = ERROR_DIGITS
    if exact_shading is None:
        exact_shading, _ = time_shade(problem, "exact", 1)
    rows = []
    for mode in modes:
        try:
            shading, seconds = time_shade(problem, mode, repeats_for(mode, repeats))
        except PhongError as exc:
            rows.append(ModeResult(mode, failure=str(exc)))
            continue
        ar = shading.arith
        rows.append(
            ModeResult(
                mode,
                tuple(float(x) for x in ar.to_float(shading.I)),
                tuple(float(x) for x in ar.to_float(shading.I_unclamped)),
                colour_error(shading, exact_shading, mp),
                seconds,
            )
        )
    return rows


@dataclass(frozen=True)
class ProblemModes:
    """One problem in every mode: its file, title and warnings beside the rows."""

    file: str
    title: str
    warnings: tuple[str, ...]
    rows: tuple[ModeResult, ...]


@dataclass(frozen=True)
class EveryPrecision:
    """``solve --precision all``: each problem in every mode, timed (the record it prints)."""

    problems: tuple[ProblemModes, ...]


def every_precision(problems: list[Problem]) -> EveryPrecision:
    """:func:`compare_modes` of each problem, as the record ``--precision all`` prints."""
    return EveryPrecision(
        tuple(
            ProblemModes(p.path, p.title, tuple(p.warnings), tuple(compare_modes(p)))
            for p in problems
        )
    )


# The suite ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Case:
    name: str
    group: str  # "lecture" | "random" | "hard"
    problem: Problem


def point_p() -> Problem:
    """The lecture's point P (question 8, N read as ⟨−2, 0, 2⟩), built without a file."""
    from phongcalc.problem import Light

    f = Fraction
    return Problem(
        title="point P",
        I_a=(f(1, 5),) * 3,
        k_a=(f(3, 5), f(3, 5), f(0)),
        k_d=(f(3, 5), f(3, 5), f(0)),
        k_s=(f(1, 2), f(1, 2), f(0)),
        n=f(50),
        N=(f(-2), f(0), f(2)),
        V=(f(0), f(0), f(10)),
        lights=(Light(I_L=(f(1),) * 3, L=(f(-10), f(0), f(0))),),
        source="lecture, question 8",
    )


def with_geometry(p: Problem, title: str, N, V, L, n=None) -> Problem:
    lights = (replace(p.lights[0], L=tuple(Fraction(x) for x in L)),)
    return replace(
        p,
        title=title,
        N=tuple(Fraction(x) for x in N),
        V=tuple(Fraction(x) for x in V),
        lights=lights,
        n=p.n if n is None else Fraction(n),
        expected=None,
        P=None,
        eye=None,
    )


def hard_cases() -> list[Case]:
    """The stability issue's hard inputs: huge and tiny vectors, grazing light, n = 1e18."""
    p = point_p()
    big, tiny = Fraction(10) ** 200, Fraction(1, 10**200)
    scale = [(x * big for x in v) for v in (p.N, p.V, p.lights[0].L)]
    shrink = [(x * tiny for x in v) for v in (p.N, p.V, p.lights[0].L)]
    eps = Fraction(1, 10**8)
    return [
        Case("P, vectors ×1e200", "hard", with_geometry(p, "P ×1e200", *scale)),
        Case("P, vectors ×1e-200", "hard", with_geometry(p, "P ×1e-200", *shrink)),
        Case(
            "grazing light, N̂·L̂ ≈ 1e-8",
            "hard",
            with_geometry(p, "grazing", (0, 0, 1), (0, 0, 1), (1, 0, eps)),
        ),
        Case(
            "n = 1e18 at the mirror direction",
            "hard",
            with_geometry(p, "mirror, n = 1e18", (0, 0, 1), (-1, 0, 1), (1, 0, 1), 10**18),
        ),
    ]


def random_cases(count: int = 8, seed: int = 4) -> list[Case]:
    """Seeded well-conditioned points: small integer vectors, N̂·L̂ and R̂·V̂ away from 0.

    The two cosines are the engine's own (float64), not a second computation of them.
    """
    rng = random.Random(seed)
    p, cases = point_p(), []
    while len(cases) < count:
        N, L, V = ([rng.randint(-9, 9) for _ in range(3)] for _ in range(3))
        if not all(any(v) for v in (N, L, V)):
            continue
        problem = with_geometry(p, "r", N, V, L)
        light = shade(problem, "float64").lights[0]
        if light.N_dot_L_raw > 0.2 and abs(light.spec_dot_raw) > 0.2:
            n = rng.choice([1, 5, 20, 50])
            cases.append(Case(f"random {len(cases)}", "random", replace(problem, n=Fraction(n))))
    return cases


def lecture_cases(folder: Path = Path("problems")) -> list[Case]:
    """The lecture's problem files (q*.toml) that describe one point."""
    from phongcalc.input.toml import load_problem

    cases = []
    for path in sorted(folder.glob("q*.toml")):
        try:
            cases.append(Case(path.stem, "lecture", load_problem(path)))
        except PhongError:
            continue  # a file of another kind (a sweep, say) is not a point
    if not cases:
        cases.append(Case("q08 point P", "lecture", point_p()))
    return cases


def suite(folder: Path = Path("problems"), random_count: int = 8, seed: int = 4) -> list[Case]:
    return lecture_cases(folder) + random_cases(random_count, seed) + hard_cases()


# Batch throughput -----------------------------------------------------------------------------
def sphere_normals(size: int, dtype="float64"):
    """Normals of the unit sphere seen orthographically along −z (V = ⟨0, 0, 1⟩ everywhere).

    >>> N, inside = sphere_normals(4)
    >>> N.shape, int(inside.sum())
    ((12, 3), 12)
    """
    c = (np.arange(size) + 0.5) / size * 2 - 1
    x, y = np.meshgrid(c, -c)
    r2 = x * x + y * y
    inside = r2 < 1
    # Stored as x, y, z planes (a transposed view): the batch path reads them without a copy.
    N = np.stack([x[inside], y[inside], np.sqrt(1 - r2[inside])]).astype(dtype)
    return N.T, inside


def obvious_shade(problem: Problem, N, V, L):
    """The obvious whole-array float64 code, one light, for comparison only.

    What a first implementation writes: normalize with ``np.linalg.norm``, ``np.sum(·, axis=-1)``
    dot products, R = 2N(N·L) − L, ``max(0, R·V) ** n``, no gate, no guards.
    """
    c = np.array
    with np.errstate(all="ignore"):
        N = N / np.linalg.norm(N, axis=-1, keepdims=True)
        V = V / np.linalg.norm(V, axis=-1, keepdims=True)
        L = L / np.linalg.norm(L, axis=-1, keepdims=True)
        N_dot_L = np.sum(N * L, axis=-1, keepdims=True)
        R = 2 * N_dot_L * N - L
        R_dot_V = np.sum(R * V, axis=-1, keepdims=True)
        I_L = c([float(x) for x in problem.lights[0].I_L])
        k_a, k_d, k_s, I_a = (
            c([float(x) for x in v]) for v in (problem.k_a, problem.k_d, problem.k_s, problem.I_a)
        )
        return (
            I_a * k_a
            + I_L * k_d * np.maximum(N_dot_L, 0)
            + I_L * k_s * np.maximum(R_dot_V, 0) ** float(problem.n)
        )


@dataclass
class Throughput:
    path: str  # "shade_image float32", "obvious float64", ...
    size: int
    seconds: float  # best of the repeats
    median: float
    repeats: int
    cores: float = 1.0  # CPU time over wall time of the repeats: 1.0 is one core
    times_obvious: float | None = None  # the faster obvious float64 layout's best / this best

    @property
    def mpx_per_s(self) -> float:
        return self.size * self.size / self.seconds / 1e6


def best_and_median(run, repeats: int) -> tuple[float, float]:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times), statistics.median(times)


def throughput(sizes=SIZES, repeats: int = 5, modes=BATCH_MODES) -> list[Throughput]:
    """Mpx/s of a whole size×size sphere image (background pixels count; 78.5 % are shaded).

    The runs of one size are interleaved, round after round, so that a busy moment of a shared
    machine slows all of them alike; each reports its best and its median round. The obvious
    code runs on both layouts of the normals (rows of x, y, z and planes) and the faster counts.
    """
    p = point_p()
    L, V = np.array([-1.0, 1.0, 1.0]), np.array([0.0, 0.0, 1.0])
    out = []
    from phongcalc.pictures.image import check_memory

    for size in sizes:
        check_memory(p, size, "solve")  # the whole-array runs: refuse 8192² up front
        planes64, _ = sphere_normals(size)
        rows64 = np.ascontiguousarray(planes64)
        runs = {
            "obvious float64 (whole array, rows)": lambda N=rows64: obvious_shade(p, N, V, L),
            "obvious float64 (whole array, planes)": lambda N=planes64: obvious_shade(p, N, V, L),
        }
        if size <= 1024:
            runs["shade_points float64 (whole array)"] = lambda N=planes64: (
                shade_points(p, "float64", N, V, [L]).I
            )
        for mode in modes:
            if mode == "float16" and size > 1024:
                continue  # numpy emulates float16 arithmetic: seconds per image
            N, Vm, Lm = planes64.astype(mode), V.astype(mode), L.astype(mode)
            runs[f"shade_image {mode}"] = lambda N=N, m=mode, V=Vm, L=Lm: shade_image(
                p, m, N, V, [L]
            )
        times: dict[str, list[float]] = {name: [] for name in runs}
        cpu: dict[str, float] = {name: 0.0 for name in runs}
        for run in runs.values():
            run()  # warm up
        for r in range(repeats):
            for name, run in runs.items():
                slow = "float16" in name or "points" in name
                if slow and r >= max(1, repeats // 3):
                    continue
                start, start_cpu = time.perf_counter(), time.process_time()
                run()
                times[name].append(time.perf_counter() - start)
                cpu[name] += time.process_time() - start_cpu
        obvious = min(min(ts) for name, ts in times.items() if name.startswith("obvious"))
        for name, ts in times.items():
            out.append(
                Throughput(
                    name, size, min(ts), statistics.median(ts), len(ts),
                    cores=cpu[name] / sum(ts),
                    times_obvious=obvious / min(ts),
                )
            )
    return out


# Stability: the robust float64 path against the obvious code, on the hard cases ---------------
@dataclass
class Stability:
    case: str
    robust_error: float | None
    obvious_error: float | None  # None where the obvious code gives NaN or ∞
    robust_seconds: float  # median of the repeats, as for the obvious code
    obvious_seconds: float


def stability(cases=None, repeats: int = 21) -> list[Stability]:
    import mpmath

    mp = mpmath.MPContext()
    mp.dps = ERROR_DIGITS
    rows = []
    for case in cases if cases is not None else hard_cases():
        p = case.problem
        exact, _ = time_shade(p, "exact", 1)
        robust, robust_s = time_shade(p, "float64", repeats)

        def obvious(p=p):
            vecs = [np.array([float(x) for x in v])[None] for v in (p.N, p.V, p.lights[0].L)]
            return obvious_shade(p, *vecs)[0]

        _, obvious_s = best_and_median(obvious, repeats)  # the median, as time_shade gives
        got = obvious()
        if np.all(np.isfinite(got)):
            ref = [to_mpf(exact.arith, x, mp) for x in exact.I_unclamped]
            obvious_error = float(
                max(abs(mp.mpf(float(a)) - b) for a, b in zip(got, ref, strict=True))
            )
        else:
            obvious_error = None
        rows.append(
            Stability(
                case.name, colour_error(robust, exact, mp), obvious_error, robust_s, obvious_s
            )
        )
    return rows


# The whole benchmark --------------------------------------------------------------------------
@dataclass
class ModeSummary:
    mode: str
    worst_error: float | None
    median_error: float | None
    median_seconds: float | None
    cases: int
    failures: list[str] = field(default_factory=list)


@dataclass
class BenchRun:
    """A whole bench run: the record ``phongcalc bench`` prints."""

    machine: dict
    suite: list[str]
    modes: list[ModeSummary]
    throughput: list[Throughput]
    stability: list[Stability]


def machine() -> dict:
    """Which machine this ran on: CPU model, cores, load, Python and numpy."""
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = None
    threads = {
        k: os.environ[k] for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS") if k in os.environ
    }
    return {
        "cpu": model,
        "cpus": os.cpu_count(),
        "load_average_1min": load,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "threads": "numpy ufuncs run on one thread" + (f"; {threads}" if threads else ""),
    }


def run_bench(
    folder: Path = Path("problems"),
    repeats: int = 21,
    sizes=SIZES,
    random_count: int = 8,
    seed: int = 4,
    modes=MODES,
) -> BenchRun:
    """The suite in every mode, the batch throughput and the robust-vs-obvious comparison."""
    cases = suite(folder, random_count, seed)
    per_mode: dict[str, list[ModeResult]] = {m: [] for m in modes}
    failures: dict[str, list[str]] = {m: [] for m in modes}
    for case in cases:
        exact, _ = time_shade(case.problem, "exact", 1)
        for row in compare_modes(case.problem, modes, repeats, exact_shading=exact):
            if row.failure:
                failures[row.mode].append(f"{case.name}: {row.failure}")
            else:
                per_mode[row.mode].append(row)
    summaries = []
    for m in modes:
        rows = per_mode[m]
        errors = [r.error for r in rows]
        times = [r.seconds for r in rows]
        summaries.append(
            ModeSummary(
                m,
                max(errors) if errors else None,
                statistics.median(errors) if errors else None,
                statistics.median(times) if times else None,
                len(rows),
                failures[m],
            )
        )
    return BenchRun(
        machine(),
        [f"{c.group}: {c.name}" for c in cases],
        summaries,
        throughput(sizes, repeats=max(5, repeats // 3)) if sizes else [],
        stability(repeats=repeats),
    )


def plot(report: BenchRun, path) -> None:
    """Error against time, log–log, one point per mode (exact drawn at the floor, 1e-50)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4), dpi=120)
    for m in report.modes:
        if m.median_seconds is None:
            continue
        err = max(m.worst_error or 0, 1e-50)
        ax.scatter(m.median_seconds, err, s=40)
        label = m.mode + (" (error 0)" if not m.worst_error else "")
        ax.annotate(label, (m.median_seconds, err), textcoords="offset points", xytext=(6, 4))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("median time of one evaluation [s]")
    ax.set_ylabel("worst |I_unclamped − exact| over the suite")
    ax.set_title("phongcalc: what accuracy costs in time")
    ax.grid(True, which="major", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
