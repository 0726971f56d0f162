"""One float64 point in-process: the engine on Python floats and on numpy, and the bare formula.

    .venv/bin/python benchmarks/point.py [--rounds 9] [--scenes 200]

Three costs per point, in CPU time (``time.process_time``: on a shared machine wall time
counts the waits for a core), each the median over interleaved rounds:

- ``bare``: the lecture's formula written out in Python floats for one light (normalize N, L,
  V; N̂·L̂; R̂; max(0, R̂·V̂)^n; the sum), on floats given ready: the floor any Python costs;
- ``shade float64``: ``shade(problem, "float64")``, the one loop on Python floats
  (:mod:`phongcalc.model.arith.float`), from the problem's exact fractions to a Shading with
  every value recorded, the plan's signs decided by its float filter (each scene a different
  Problem, so nothing is cached between calls);
- ``shade numpy float64``: ``shade(problem, FloatArith("float64"))``, the same loop on numpy.

Two rows split the clear-sign float64 point into its stages: ``plan_scene`` (the scene's plan
and the point's sign facts, including the float conversion of N, L and V the backend then
reuses) and ``shade_vectors`` (the loop itself, on vectors already converted); the rest of
``shade`` is the call around them.

The scenes are seeded random point scenes restricted to one directional light with clear signs
(no grazing light, no exact mirror: the plan's float filter decides them), plus the same count
with their signs left to the exact fallback in integers (N·L = 0 exactly).
Before issue 22 the float64 point was ``fastpoint.colour`` (a second, hand-inlined copy of the
model, I only): 13.1 µs clear, 18.0 µs fallback, bare 3.5 µs, on this machine.
docs/performance.md quotes this.
"""

from __future__ import annotations

import argparse
import math
import os
import random
import statistics
import sys
import time
from decimal import Decimal
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from phongcalc.input.toml import Where, problem_from_mapping  # noqa: E402
from phongcalc.model.arith import arith_for  # noqa: E402
from phongcalc.model.arith.numpy import FloatArith  # noqa: E402
from phongcalc.model.engine import shade, shade_vectors  # noqa: E402
from phongcalc.model.plan import filtered_facts, plan_scene  # noqa: E402


def bare(N, L, V, I_a, k_a, k_d, k_s, I_L, n):
    """The lecture's formula, one light, Python floats (no guards beyond max(0, ·))."""

    def unit(v):
        s = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
        return (v[0] / s, v[1] / s, v[2] / s)

    N, L, V = unit(N), unit(L), unit(V)
    d = N[0] * L[0] + N[1] * L[1] + N[2] * L[2]
    R = (2 * d * N[0] - L[0], 2 * d * N[1] - L[1], 2 * d * N[2] - L[2])
    s = max(0.0, R[0] * V[0] + R[1] * V[1] + R[2] * V[2]) ** n if d > 0 else 0.0
    d = max(0.0, d)
    return tuple(I_a[c] * k_a[c] + I_L[c] * (k_d[c] * d + k_s[c] * s) for c in range(3))


def scene(rng: random.Random, grazing: bool):
    def vec():
        return [Decimal(str(round(rng.uniform(-3, 3), 2))) for _ in range(3)]

    def colour():
        return [Decimal(rng.choice(("0.2", "0.5", "1", "0.35"))) for _ in range(3)]

    N = vec()
    while not any(N):
        N = vec()
    if grazing:  # L ⟂ N exactly: the float filter cannot settle N·L, the integers do
        L = [N[1], -N[0], Decimal(0)] if N[0] or N[1] else [Decimal(1), Decimal(0), Decimal(0)]
    else:
        L = vec()
    data = {
        "problem": {"title": "bench"},
        "ambient": {"I_a": colour()},
        "material": {"k_a": colour(), "k_d": colour(), "k_s": colour(),
                     "n": Decimal(rng.choice(("1", "10", "50")))},
        "lights": [{"I_L": colour(), "L": L}],
        "geometry": {"N": N, "V": vec()},
    }
    try:
        return problem_from_mapping(data, Where("bench"))
    except Exception:
        return None


def scenes(count: int, grazing: bool, seed: int):
    rng = random.Random(seed)
    out = []
    while len(out) < count:
        p = scene(rng, grazing)
        if p is None:
            continue
        if (filtered_facts(p, p.lights[0].L) is not None) != grazing:  # clear: in floats
            out.append(p)
    return out


def per_point(fn, items) -> float:
    start = time.process_time()
    for item in items:
        fn(item)
    return (time.process_time() - start) / len(items)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=9)
    parser.add_argument("--scenes", type=int, default=200)
    args = parser.parse_args()
    clear = scenes(args.scenes, grazing=False, seed=1)
    doubt = scenes(args.scenes, grazing=True, seed=2)
    floats = [
        (
            tuple(map(float, p.N)), tuple(map(float, p.lights[0].L)), tuple(map(float, p.V)),
            tuple(map(float, p.I_a)), tuple(map(float, p.k_a)), tuple(map(float, p.k_d)),
            tuple(map(float, p.k_s)), tuple(map(float, p.lights[0].I_L)), float(p.n),
        )
        for p in clear
    ]
    numpy64 = FloatArith("float64")
    for p in clear + doubt:  # Python floats give numpy's colour on every one
        got, want = shade(p, "float64").I, tuple(float(x) for x in shade(p, numpy64).I)
        assert all(abs(a - b) <= 1e-12 for a, b in zip(got, want, strict=True)), (got, want)
    py64 = arith_for("float64")
    ready = []  # the loop's inputs, made once: shade_vectors alone is timed on them
    for p in clear:
        Ls = [py64.vector(p.light_vector(light)) for light in p.lights]
        ready.append((p, plan_scene(p), py64.vector(p.N), py64.vector(p.V), Ls))
    load_before = os.getloadavg()
    runs: dict[str, list[float]] = {}
    for _ in range(args.rounds):
        runs.setdefault("bare formula", []).append(per_point(lambda f: bare(*f), floats))
        runs.setdefault("shade float64, clear signs", []).append(
            per_point(lambda p: shade(p, "float64"), clear)
        )
        runs.setdefault("  clear: plan_scene (point facts)", []).append(
            per_point(plan_scene, clear)
        )
        runs.setdefault("  clear: shade_vectors (the loop)", []).append(
            per_point(lambda r: shade_vectors(r[0], py64, *r[1:], [None] * len(r[4])), ready)
        )
        runs.setdefault("shade float64, exact fallback", []).append(
            per_point(lambda p: shade(p, "float64"), doubt)
        )
        runs.setdefault("shade numpy float64", []).append(
            per_point(lambda p: shade(p, numpy64), clear[: max(1, len(clear) // 10)])
        )
    base = statistics.median(runs["bare formula"])
    print(f"{args.rounds} interleaved rounds, {len(clear)} scenes each, CPU time per point, "
          f"Python {sys.version.split()[0]}\n")
    print("| path | median µs | best µs | × bare formula |")
    print("|---|---|---|---|")
    for name, times in runs.items():
        med = statistics.median(times)
        print(f"| {name} | {med * 1e6:.1f} | {min(times) * 1e6:.1f} | {med / base:.1f}× |")
    print(
        f"\nload average (1, 5, 15 min): before {', '.join(f'{x:.1f}' for x in load_before)}; "
        f"after {', '.join(f'{x:.1f}' for x in os.getloadavg())}"
    )


if __name__ == "__main__":
    main()
