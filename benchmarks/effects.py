"""What skipped work costs: the effect plan in the batch path, measured in one run.

    .venv/bin/python benchmarks/effects.py [--size 1024] [--repeats 21] [--precision float32]

Shades the lecture's yellow sphere (``problems/s03-sphere-darkest.toml``: orthographic, one
white light) with the batch path (``batch.shade_image``) under four scenes that differ only in
what they call for, and prints a Markdown table of median times and their ratios. The README's
table in "What a scene calls for" comes from this script.
"""

from __future__ import annotations

import argparse
import platform
import statistics
from dataclasses import replace
from fractions import Fraction

import numpy as np

from phongcalc import load_problem
from phongcalc.answers.bench import best_and_median
from phongcalc.model.batch import shade_image
from phongcalc.pictures.image import sphere_geometry
from phongcalc.problem import Light


def median_time(fn, repeats: int) -> float:
    return best_and_median(fn, repeats)[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=1024)
    ap.add_argument("--repeats", type=int, default=21)
    ap.add_argument("--precision", default="float32")
    args = ap.parse_args()

    base = load_problem("problems/s03-sphere-darkest.toml")  # yellow material, white light
    white = base.lights[0]
    blue = Light(I_L=(Fraction(0), Fraction(0), Fraction(1)), L=white.L)
    zero = (Fraction(0),) * 3
    scenes = {
        "ambient + diffuse + specular": base,
        "ambient + diffuse (k_s = 0)": replace(base, k_s=zero),
        "the same with an absorbed blue light added": replace(base, lights=(white, blue),
                                                              k_s=zero),
        "ambient only (no lights)": replace(base, lights=(), k_s=zero),
    }
    _, _, N, V, Ls, _ = sphere_geometry(base, args.size)
    N = N.astype(args.precision)
    V = V[0].astype(args.precision)  # orthographic: one direction for every pixel
    L = Ls[0][0].astype(args.precision)  # a directional light: one direction too
    def shader(problem):
        lights = [L] * len(problem.lights)
        return lambda: shade_image(problem, args.precision, N, V, lights)

    runs = {name: shader(problem) for name, problem in scenes.items()}
    # Rounds interleaved (each scene once per round), so a busy moment of the shared machine
    # slows all four alike; the median round of each is reported.
    samples: dict[str, list[float]] = {name: [] for name in runs}
    for run in runs.values():
        run()  # warm up
    for _ in range(args.repeats):
        for name, run in runs.items():
            samples[name].append(median_time(run, 1))
    times = {name: statistics.median(ts) for name, ts in samples.items()}
    full = times["ambient + diffuse + specular"]
    diffuse = times["ambient + diffuse (k_s = 0)"]
    print(f"{len(N):,} pixels (the visible part of a {args.size}² sphere), {args.precision}, "
          f"median of {args.repeats}; {platform.machine()}, numpy {np.__version__}")
    print()
    print("| scene | time (ms) | vs. with specular | vs. ambient + diffuse |")
    print("|---|---|---|---|")
    for name, t in times.items():
        print(f"| {name} | {t * 1e3:.1f} | {t / full:.2f} | {t / diffuse:.2f} |")


if __name__ == "__main__":
    main()
