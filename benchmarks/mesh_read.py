"""What reading an OBJ costs: a generated sphere of about a million triangles, read by the
numpy reader (``obj.parse_obj``) and by the line-by-line one (``obj.parse_obj_by_line``, the
reader before; ``--no-old`` skips it).

    .venv/bin/python benchmarks/mesh_read.py [--triangles 1000000] [--repeats 3] [--no-old]

The file is written to a temporary folder in two forms, ``f a b c`` and ``f a//a b//b c//c``
with ``vn`` lines; times are the best of the repeats of ``read_obj`` (the file's bytes, decoding
and the parse, smooth normals included), wall and CPU. Both readers must give the same arrays.
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

from phongcalc.input import obj


def sphere_obj(triangles: int, normals: bool) -> str:
    """A latitude-longitude sphere of about ``triangles`` triangles (each quad split in two)."""
    lat = max(2, int(np.sqrt(triangles / 4)))
    lon = 2 * lat
    theta = np.pi * np.arange(lat + 1) / lat
    phi = 2 * np.pi * np.arange(lon) / lon
    T, P = np.meshgrid(theta, phi, indexing="ij")
    points = np.stack([np.sin(T) * np.cos(P), np.cos(T), np.sin(T) * np.sin(P)], -1).reshape(-1, 3)
    at = np.arange(len(points)).reshape(lat + 1, lon) + 1
    a, b = at[:-1], np.roll(at[:-1], -1, axis=1)
    c, d = at[1:], np.roll(at[1:], -1, axis=1)
    faces = np.concatenate([np.stack([a, c, d], -1).reshape(-1, 3),
                            np.stack([a, d, b], -1).reshape(-1, 3)])
    lines = [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in points]
    if normals:
        lines += [f"vn {x:.6f} {y:.6f} {z:.6f}" for x, y, z in points]
        lines += [f"f {i}//{i} {j}//{j} {k}//{k}" for i, j, k in faces]
    else:
        lines += [f"f {i} {j} {k}" for i, j, k in faces]
    return "\n".join(lines) + "\n"


def best(fn, repeats: int) -> tuple[float, float]:
    """The best wall and CPU seconds of ``repeats`` calls."""
    wall, cpu = [], []
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - w)
        cpu.append(time.process_time() - c)
    return min(wall), min(cpu)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--triangles", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-old", action="store_true", help="skip the line-by-line reader")
    args = parser.parse_args()
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, numpy {np.__version__}; best of {args.repeats}")
    print()
    print("| faces | triangles | file | numpy reader (wall / CPU) | line by line (wall / CPU) |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as folder:
        for normals in (False, True):
            path = Path(folder) / "sphere.obj"
            path.write_text(sphere_obj(args.triangles, normals))
            new = obj.read_obj(path)
            t_new = best(lambda p=path: obj.read_obj(p), args.repeats)
            old_cell = "—"
            if not args.no_old:
                text = path.read_text()
                old = obj.parse_obj_by_line(text, str(path))
                for f in ("vertices", "triangles", "normals", "corner_normals"):
                    assert np.array_equal(getattr(new, f), getattr(old, f)), f
                t_old = best(lambda t=text: obj.parse_obj_by_line(t, "x"), 1)
                old_cell = f"{t_old[0]:.1f} s / {t_old[1]:.1f} s"
            form = "f a//a b//b c//c, vn" if normals else "f a b c"
            print(f"| {form} | {len(new.triangles):,} | {path.stat().st_size / 1e6:.0f} MB | "
                  f"{t_new[0]:.2f} s / {t_new[1]:.2f} s | {old_cell} |")


if __name__ == "__main__":
    main()
