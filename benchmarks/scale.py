"""How phongcalc's cost grows with the work: lights of one point, variants, faces of a mesh.

    .venv/bin/python benchmarks/scale.py [--only lights|variants|faces] [--quick]

Each row runs the console script as a user would, in a temporary folder, and reports its wall
time and its CPU time (the child's user + system time: on a shared machine the wall time
counts the waits for a core):

- lights: ``phongcalc solve FILE -p float64`` and ``-p exact`` (the text derivation, printed to
  a file) for a point lit by 1, 10, 100, 1,000 and 10,000 directional lights (seeded: one-decimal
  directions in front of the surface, so the exact form stays in Q(√r₁, √r₂, …)), and float64
  again with six-decimal directions, none alike (nothing a repeated number saves);
- variants: ``phongcalc generate q08-point-p --count N`` for 10, 100 and 1,000 variants;
- faces: ``phongcalc render s03-sphere-darkest --mesh FILE.obj --size 256`` for a generated
  sphere of 10k, 100k and 1M triangles;
- stages: the lights' rows taken apart, in-process: the CPU time per light of reading the
  file, the engine, the float64 point's decimal reference, the derivation, and each printer,
  at 1,000 and 10,000 lights (``--no-gc``: with the garbage collector off).

Under each table, the fitted growth: the least-squares slope of log(CPU time) against
log(size) (1 is linear; the start-up, about 0.25 s, pulls it below 1 at small sizes, so the
slope is also given over the larger half of the rows, and for the time beyond the first row's
against the size beyond it). ``--quick`` stops at 1,000 lights,
100 variants and 100k faces. docs/performance.md ("Scale") quotes the lights table.
"""

from __future__ import annotations

import argparse
import gc
import math
import os
import platform
import random
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
PHONGCALC = shutil.which("phongcalc", path=str(Path(sys.executable).parent)) or "phongcalc"


def lights_problem(count: int, seed: int = 0, distinct: bool = False) -> str:
    """A point problem (TOML) lit by ``count`` directional lights, seeded: directions with one
    decimal, every light in front of the surface (N = ⟨0, 0, 1⟩), intensities 0.001 to 0.009.
    One-decimal directions repeat (there are 3,610 of them): ``distinct`` draws directions and
    intensities of six decimals instead (no two directions alike at 10,000 lights)."""
    rng = random.Random(seed)
    lines = [
        "[problem]", f'title = "One point, {count} lights"', "",
        "[ambient]", "I_a = 0.1", "",
        "[material]", "k_a = 0.5", "k_d = 0.6", "k_s = 0.4", "n = 8", "",
        "[geometry]", "N = [0, 0, 1]", "V = [0.3, -0.2, 1]", "",
    ]
    for _ in range(count):
        if distinct:
            x, y, z = (rng.randint(-10**6, 10**6), rng.randint(-10**6, 10**6),
                       rng.randint(50_000, 10**6))
            lines += ["[[lights]]", f"I_L = {rng.randint(500, 9000) / 10**6}",
                      f"L = [{x / 10**6}, {y / 10**6}, {z / 10**6}]", ""]
            continue
        x, y, z = rng.randint(-9, 9), rng.randint(-9, 9), rng.randint(1, 10)
        lines += ["[[lights]]", f"I_L = 0.00{rng.randint(1, 9)}",
                  f"L = [{x / 10}, {y / 10}, {z / 10}]", ""]
    return "\n".join(lines)


# The children's environment: bytecode cached as an installed phongcalc has it (a shell with
# PYTHONDONTWRITEBYTECODE=1 recompiles every changed module at each run: 0.1 s or more).
CHILD_ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def run(args: list[str], cwd: Path) -> tuple[float, float]:
    """(wall, CPU) seconds of one run of the console script; its output goes to a file."""
    before = os.times()
    start = time.perf_counter()
    with open(cwd / "stdout.txt", "wb") as out:
        done = subprocess.run([PHONGCALC, *args], cwd=cwd, stdout=out, stderr=subprocess.PIPE,
                              check=False, env=CHILD_ENV)
    wall = time.perf_counter() - start
    after = os.times()
    if done.returncode != 0:
        raise SystemExit(f"phongcalc {' '.join(args)}: exit {done.returncode}\n"
                         + done.stderr.decode(errors="replace"))
    cpu = (after.children_user - before.children_user) + (
        after.children_system - before.children_system)
    return wall, cpu


def slope(rows: list[tuple[int, float]]) -> float:
    """The least-squares slope of log(time) against log(size)."""
    xs = [math.log(n) for n, _ in rows]
    ys = [math.log(max(t, 1e-6)) for _, t in rows]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sxx


def growth(rows: list[tuple[int, float]]) -> str:
    """The fitted exponent over all rows and over the larger half."""
    if len(rows) < 2:
        return "growth: too few rows to fit"
    said = f"fitted growth (CPU time ∝ size^k): k = {slope(rows):.2f} over every row"
    if len(rows) < 3:
        return said
    upper = rows[-max(2, (len(rows) + 1) // 2):]
    said += f", {slope(upper):.2f} over the largest {len(upper)}"
    n0, t0 = rows[0]
    # The start-up (the first row) taken off, where the row lies above it by more than noise.
    beyond = [(n - n0, t - t0) for n, t in rows[1:] if t - t0 > 0.05]
    if len(beyond) < 2:
        return said
    return f"{said}; the time beyond the first row's ∝ (size − {n0:,})^{slope(beyond):.2f}"


def table(title: str, unit: str, rows: list[tuple[int, float, float]], micro=False) -> None:
    print(f"\n{title}\n")
    n0, _, cpu0 = rows[0]
    one, scale = unit.removesuffix("s"), 1e6 if micro else 1e3
    print(f"| {unit} | wall (s) | CPU (s) | CPU per {one} beyond the first row "
          f"({'µs' if micro else 'ms'}) |")
    print("|---:|---:|---:|---:|")
    for n, wall, cpu in rows:
        each = f"{scale * (cpu - cpu0) / (n - n0):.3f}" if n > n0 else "—"
        print(f"| {n:,} | {wall:.2f} | {cpu:.2f} | {each} |")
    print("\n" + growth([(n, cpu) for n, _, cpu in rows]), flush=True)


def bench_lights(work: Path, quick: bool) -> None:
    sizes = [1, 10, 100, 1000] if quick else [1, 10, 100, 1000, 10000]
    for precision, distinct in (("float64", False), ("float64", True), ("exact", False)):
        rows = []
        for n in sizes:
            path = work / f"lights-{n}.toml"
            path.write_text(lights_problem(n, seed=n, distinct=distinct), encoding="utf-8")
            wall, cpu = run(["solve", path.name, "-p", precision], work)
            rows.append((n, wall, cpu))
        kind = ", every light's numbers distinct" if distinct else ""
        table(f"phongcalc solve FILE -p {precision} (text, to a file{kind})", "lights", rows)


def bench_variants(work: Path, quick: bool) -> None:
    rows = []
    for n in [10, 100] if quick else [10, 100, 1000]:
        out = work / f"variants-{n}"
        wall, cpu = run(["generate", "q08-point-p", "--count", str(n), "--seed", "7",
                         "--out", out.name], work)
        rows.append((n, wall, cpu))
    table("phongcalc generate q08-point-p --count N", "variants", rows)


def bench_faces(work: Path, quick: bool) -> None:
    sys.path.insert(0, str(HERE))
    from mesh_read import sphere_obj  # the benchmarks' generated sphere

    rows = []
    for n in [10_000, 100_000] if quick else [10_000, 100_000, 1_000_000]:
        path = work / f"sphere-{n}.obj"
        path.write_text(sphere_obj(n, normals=False), encoding="utf-8")
        wall, cpu = run(["render", "s03-sphere-darkest", "--mesh", path.name, "--size", "256",
                         "--out", f"sphere-{n}.png", "--force"], work)
        rows.append((n, wall, cpu))
    table("phongcalc render s03-sphere-darkest --mesh FILE.obj --size 256", "faces", rows,
          micro=True)


class Clock:
    """CPU times of calls, in order."""

    def __init__(self):
        self.times: list[float] = []

    def time(self, fn, *args):
        start = time.process_time()
        result = fn(*args)
        self.times.append(time.process_time() - start)
        return result


def bench_stages(work: Path, quick: bool) -> None:
    """In-process CPU time of each stage of one float64 and one exact solve, per light: what
    the lights' rows above are made of."""
    import rich.console  # noqa: F401  (imported before the clock: its import is start-up)
    import rich.text  # noqa: F401

    from phongcalc.api import solve_problem
    from phongcalc.explain.steps import derive
    from phongcalc.input.toml import load_problem
    from phongcalc.model.engine import shade
    from phongcalc.model.reference import decimal_reference
    from phongcalc.printers.base import printer_for

    formats = ("text", "json", "markdown", "latex")
    print("\nStages in-process, CPU ms per light (float64: the engine, its decimal reference, "
          "the derivation with each value's error; exact: shade and derive together)\n")
    print("| lights | precision | load | shade | reference | derive | "
          + " | ".join(formats) + " |")
    print("|---:|---|" + "---:|" * (4 + len(formats)))
    for n in [1000] if quick else [1000, 10000]:
        path = work / f"stages-{n}.toml"
        path.write_text(lights_problem(n, seed=n), encoding="utf-8")
        for precision in ("float64", "exact"):
            clock = Clock()
            problem = clock.time(load_problem, path)
            if precision == "float64":
                shading = clock.time(shade, problem, "float64")
                reference = clock.time(decimal_reference, problem, shading)
                record = clock.time(derive, shading, reference)
            else:
                clock.times += [math.nan, math.nan]
                record = clock.time(solve_problem, problem, "exact")
            for fmt in formats:
                clock.time(printer_for(fmt).doprint, record)
            cells = ["—" if math.isnan(x) else f"{1000 * x / n:.3f}" for x in clock.times]
            print(f"| {n:,} | {precision} | " + " | ".join(cells) + " |", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", choices=("lights", "variants", "faces", "stages"))
    parser.add_argument("--quick", action="store_true", help="smaller sizes only")
    parser.add_argument("--no-gc", action="store_true",
                        help="stages: with Python's garbage collector off")
    args = parser.parse_args()
    print(f"phongcalc scale benchmark: {platform.python_implementation()} "
          f"{platform.python_version()}, {os.cpu_count()} cores, load average "
          f"{os.getloadavg()[0]:.1f}; {PHONGCALC}")
    benches = {"lights": bench_lights, "variants": bench_variants, "faces": bench_faces,
               "stages": bench_stages}
    if args.no_gc:
        gc.disable()
    with tempfile.TemporaryDirectory(prefix="phongcalc-scale-") as tmp:
        run(["solve", "q08-point-p"], Path(tmp))  # the bytecode written once, before any row
        for name, bench in benches.items():
            if args.only in (None, name):
                bench(Path(tmp), args.quick)


if __name__ == "__main__":
    main()
