"""What a picture costs: render time of a sphere problem at 512² and 2048², per stage; and
of a mesh in its place (``--meshes``).

    .venv/bin/python benchmarks/render.py [--problem problems/s03-sphere-darkest.toml]
                                          [--sizes 512 2048] [--repeats 11]
    .venv/bin/python benchmarks/render.py --meshes [--faces 400000 1000000] [--repeats 3]

``--meshes`` writes OBJ files to a temporary folder: a latitude-longitude sphere of about each
number of faces (``benchmarks/mesh_read.sphere_obj``: small triangles, as a scanned or modelled
mesh has them) and a soup of as many random triangles over as many random vertices (large
triangles over one another hundreds of times: the rasterizer's worst case), and times reading
(``read_obj``) and ``render_mesh`` at 64² and 256² apart (best of the repeats, wall / CPU
seconds, Phong shading, float32 as ``phongcalc render``), and the whole at 256².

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


def soup_obj(faces: int, seed: int = 1) -> str:
    """``faces`` random triangles over as many random vertices in the unit cube."""
    rng = np.random.default_rng(seed)
    V = rng.random((faces, 3))
    F = rng.integers(1, faces + 1, (faces, 3))
    return "".join(f"v {a:.4f} {b:.4f} {c:.4f}\n" for a, b, c in V) + "".join(
        f"f {a} {b} {c}\n" for a, b, c in F)


def meshes(problem, faces: list[int], repeats: int) -> None:
    """The mesh table (see the module docstring)."""
    import tempfile
    import time
    from pathlib import Path

    from mesh_read import sphere_obj

    from phongcalc.input.obj import read_obj
    from phongcalc.pictures.mesh import render_mesh

    def best(fn):
        """The best (wall, CPU) seconds of the repeats: CPU time says what the work costs on
        a machine shared with other work."""
        times = []
        for _ in range(repeats):
            t, c = time.perf_counter(), time.process_time()
            fn()
            times.append((time.perf_counter() - t, time.process_time() - c))
        return min(times)

    def cell(t):
        return f"{t[0]:.2f} s / {t[1]:.2f} s"

    print("| mesh | triangles | file | read | render 64² | render 256² | read + render 256² |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as folder:
        for count in faces:
            for kind, text in (("sphere", sphere_obj(count, False)), ("soup", soup_obj(count))):
                path = Path(folder) / f"{kind}.obj"
                path.write_text(text)
                mesh = read_obj(path)
                t_read = best(lambda p=path: read_obj(p))
                t64 = best(lambda m=mesh: render_mesh(problem, m, 64))
                t256 = best(lambda m=mesh: render_mesh(problem, m, 256))
                both = (t_read[0] + t256[0], t_read[1] + t256[1])
                print(f"| {kind} | {len(mesh.triangles):,} | {path.stat().st_size / 1e6:.0f} MB "
                      f"| {cell(t_read)} | {cell(t64)} | {cell(t256)} | {cell(both)} |",
                      flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--problem", default="problems/s03-sphere-darkest.toml")
    parser.add_argument("--sizes", type=int, nargs="+", default=[512, 2048])
    parser.add_argument("--repeats", type=int, default=None)
    parser.add_argument("--meshes", action="store_true", help="time meshes in the sphere's place")
    parser.add_argument("--faces", type=int, nargs="+", default=[400_000, 1_000_000])
    args = parser.parse_args()
    problem = load_problem(args.problem)
    if args.meshes:
        print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, load "
              f"average {os.getloadavg()[0]:.1f}, numpy {np.__version__}; best of "
              f"{args.repeats or 3}")
        print()
        meshes(problem, args.faces, args.repeats or 3)
        return
    args.repeats = args.repeats or 11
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
