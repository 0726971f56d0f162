"""Where the fused kernel's time goes, and the floor no code with its inputs and outputs can beat.

    .venv/bin/python benchmarks/kernel_profile.py [--size 2048] [--repeats 5]

The scene is `phongcalc bench`'s: point P's material, one directional light, the unit sphere
seen orthographically, normals given as float32 planes. Prints three things in Markdown:

1. the floor: one chunked pass that only reads the normals (three planes) and writes two
   colour planes into a fresh result, as the kernel must, timed alone;
2. ``shade_image`` float32 on the same image (best of the repeats);
3. each numpy call of ``phongcalc.model.kernel`` by source line, its share of one image, measured by
   wrapping every numpy function the module calls (in-place operators such as ``x *= y`` are not
   wrapped; they and Python's own work make up the rest);
4. what the kernel avoids or skips: numpy's slow paths (log1p(−1) = −∞, exp into subnormals)
   against the fast ones, the fixed cost of one chunk (chunks of 64 points), and the image with
   normals 4 times longer (the same directions, divided by their length) against unit ones.

The README's breakdown of the 2048² image ("where the time goes") comes from this script.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

import phongcalc.model.kernel as kernel
from phongcalc.answers.bench import point_p, sphere_normals
from phongcalc.model.batch import shade_image


def best(run, repeats: int) -> float:
    run()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times)


def floor_pass(N: np.ndarray, chunk: int = 32768) -> np.ndarray:
    """Read every normal and write two colour planes: the least the kernel's job moves."""
    count = N.shape[1]
    out = np.zeros((3, count), N.dtype)
    tmp = np.empty(chunk, N.dtype)
    for start in range(0, count, chunk):
        x, y, z = N[:, start : start + chunk]
        t = tmp[: x.shape[0]]
        np.add(x, y, out=t)
        t += z
        np.copyto(out[0, start : start + chunk], t)
        np.copyto(out[1, start : start + chunk], t)
    return out


class Timed:
    """numpy, with every call timed by (caller's line, function name)."""

    def __init__(self):
        self.seconds: dict[tuple[int, str], float] = defaultdict(float)

    def __getattr__(self, name):
        f = getattr(np, name)
        if isinstance(f, type) or not callable(f) or name in ("minimum", "maximum"):
            return f  # classes, constants, and ufuncs used for their .reduce
        seconds = self.seconds

        def timed(*args, **kwargs):
            line = sys._getframe(1).f_lineno
            start = time.perf_counter()
            result = f(*args, **kwargs)
            seconds[(line, name)] += time.perf_counter() - start
            return result

        return timed


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=2048)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()

    p = point_p()
    planes, _ = sphere_normals(args.size, "float32")
    N = np.ascontiguousarray(planes.T)
    V, L = np.array([0, 0, 1], "float32"), np.array([-1, 1, 1], "float32")
    pixels = args.size * args.size
    floor = best(lambda: floor_pass(N), args.repeats)
    whole = best(lambda: shade_image(p, "float32", planes, V, [L]), args.repeats)
    print(f"{args.size}² sphere, {N.shape[1]:,} visible pixels, float32, best of {args.repeats}")
    print()
    print("| pass | time | Mpx/s |")
    print("|---|---|---|")
    print(f"| read N, write two colour planes (the floor) | {floor * 1e3:.1f} ms | "
          f"{pixels / floor / 1e6:.0f} |")
    print(f"| shade_image float32 | {whole * 1e3:.1f} ms | {pixels / whole / 1e6:.0f} |")

    timed = Timed()
    kernel.np = timed
    try:
        shade_image(p, "float32", planes, V, [L])
        timed.seconds.clear()
        for _ in range(args.repeats):
            shade_image(p, "float32", planes, V, [L])
    finally:
        kernel.np = np
    source = Path(kernel.__file__).read_text(encoding="utf-8").splitlines()
    print()
    print("| kernel.py line | numpy call | ms per image | share |")
    print("|---|---|---|---|")
    rows = sorted(timed.seconds.items(), key=lambda item: -item[1])
    for (line, name), seconds in rows:
        per_image = seconds / args.repeats
        if per_image < 1e-4:
            continue
        code = source[line - 1].strip().split("#")[0].strip()
        print(f"| {line}: `{code}` | {name} | {per_image * 1e3:.2f} | {per_image / whole:.0%} |")
    listed = sum(timed.seconds.values()) / args.repeats
    print(f"| (the rest: in-place operators, reductions, Python) | | "
          f"{(whole - listed) * 1e3:.2f} | {(whole - listed) / whole:.0%} |")

    print()
    print("| what | time |")
    print("|---|---|")
    x = np.empty(32768, "float32")
    for label, value, f in [("log1p(−0.5)", -0.5, np.log1p), ("log1p(−1) = −∞", -1.0, np.log1p),
                            ("exp(−5)", -5.0, np.exp), ("exp(−100), a subnormal", -100.0, np.exp)]:
        a = np.full(32768, value, "float32")
        with np.errstate(all="ignore"):
            seconds = best(lambda a=a, f=f: [f(a, out=x) for _ in range(20)], args.repeats) / 20
        print(f"| float32 {label} | {seconds / a.size * 1e9:.2f} ns per element |")
    few = np.ascontiguousarray(planes[: 64 * 500])
    per_chunk = best(lambda: shade_image(p, "float32", few, V, [L], chunk=64), args.repeats) / 500
    print(f"| one chunk's fixed cost (chunks of 64 points) | {per_chunk * 1e6:.1f} µs |")
    four = planes * np.float32(4)  # the same directions, exactly (a power of two)
    longer = best(lambda: shade_image(p, "float32", four, V, [L]), args.repeats)
    print(f"| the image, normals of length 4 (divided) | {longer * 1e3:.1f} ms, "
          f"{longer / whole - 1:+.0%} against unit normals |")


if __name__ == "__main__":
    main()
