"""What a picture costs: render time of a sphere problem at 512² and 2048², per stage.

    .venv/bin/python benchmarks/render.py [--problem problems/s03-sphere-darkest.toml]
                                          [--sizes 512 2048] [--repeats 11]

Times, as medians of repeats: the pixel geometry (``image.sphere_geometry``), the shading of the
visible pixels by the batch path (``scene.shade_colours``, i.e. ``batch.shade_image`` and its
fused kernel), and the whole ``image.render_sphere``; with the batch path's
throughput in Mpx/s of shaded (visible) pixels. Prints a Markdown table; the README's table
comes from this script.
"""

from __future__ import annotations

import argparse
import os
import platform

import numpy as np

from phongcalc import load_problem
from phongcalc.answers.bench import best_and_median
from phongcalc.model.samples import shade_colours
from phongcalc.pictures.image import render_sphere, sphere_geometry


def median_time(fn, repeats: int) -> float:
    return best_and_median(fn, repeats)[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--problem", default="problems/s03-sphere-darkest.toml")
    parser.add_argument("--sizes", type=int, nargs="+", default=[512, 2048])
    parser.add_argument("--repeats", type=int, default=11)
    args = parser.parse_args()
    problem = load_problem(args.problem)
    print(
        f"{args.problem}; {platform.processor() or platform.machine()}, "
        f"{os.cpu_count()} cores (one used), Python {platform.python_version()}, "
        f"numpy {np.__version__}; median of {args.repeats}"
    )
    print()
    print("| size | precision | geometry | shading | whole render | batch path |")
    print("|---|---|---|---|---|---|")
    for size in args.sizes:
        mask, _, *inputs = sphere_geometry(problem, size)  # N, V, Ls, distances
        shaded = int(mask.sum())
        t_geometry = median_time(lambda s=size: sphere_geometry(problem, s), args.repeats)
        for precision in ("float32", "float64"):
            t_shade = median_time(
                lambda p=precision, a=inputs: shade_colours(problem, p, *a), args.repeats
            )
            t_all = median_time(
                lambda s=size, p=precision: render_sphere(problem, s, p), args.repeats
            )
            print(
                f"| {size}² | {precision} | {t_geometry * 1e3:.0f} ms | {t_shade * 1e3:.0f} ms | "
                f"{t_all * 1e3:.0f} ms | {shaded / t_shade / 1e6:.1f} Mpx/s |"
            )


if __name__ == "__main__":
    main()
