"""How accurate the fused kernel is, against the engine and a 40-digit reference, on a sphere.

    .venv/bin/python benchmarks/kernel_accuracy.py [--size 96] [--precision float32]

Point P's material (k_a = k_d = 0.6, k_s = 0.5, I_a = 0.2), one white light from ⟨−1, 1, 1⟩,
the eye along z, the visible normals of a size² unit sphere given in the working precision. For
n = 50, 1000 and 1e5 it prints the worst |I_unclamped − reference| in units of the precision's
eps (red channel) of: the kernel (``shade_image``), the engine (``shade_points``), and the dot
form 1 + L̂·V̂ − 2(N̂·L̂)(N̂·V̂) computed from the same products, which cancels near the mirror
(for contrast; the kernel uses the mirror frame instead). The reference is computed here in
mpmath from the float inputs' exact values, not by phongcalc. The README's and
docs/numerics.md's accuracy figures for the kernel come from this script.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from fractions import Fraction

import mpmath
import numpy as np

from phongcalc.answers.bench import point_p, sphere_normals
from phongcalc.model.batch import shade_image
from phongcalc.model.engine import shade_points

LIGHT = (-1.0, 1.0, 1.0)


def reference(N: np.ndarray, n: float) -> np.ndarray:
    """I_unclamped (red) at each normal, in 40-digit arithmetic."""
    mp = mpmath.mp
    mp.dps = 40
    L = [mp.mpf(x) for x in LIGHT]
    length = mp.sqrt(sum(x * x for x in L))
    L = [x / length for x in L]
    out = []
    for row in N.astype(np.float64):
        v = [mp.mpf(float(x)) for x in row]
        length = mp.sqrt(sum(x * x for x in v))
        v = [x / length for x in v]
        c = sum(a * b for a, b in zip(v, L, strict=True))
        r_dot_v = 2 * c * v[2] - L[2]  # V = z
        spec = max(r_dot_v, 0) ** mp.mpf(n) if c > 0 else 0
        out.append(float(mp.mpf("0.12") + mp.mpf("0.6") * max(c, 0) + mp.mpf("0.5") * spec))
    return np.array(out)


def dot_form(N: np.ndarray, n: float, dtype) -> np.ndarray:
    """The same model with 1 − R̂·V̂ = 1 + L̂·V̂ − 2(N̂·L̂)(N̂·V̂) in the working precision."""
    f = np.dtype(dtype).type
    L = np.array(LIGHT, dtype)
    L = L / np.linalg.norm(L)
    length = np.linalg.norm(N, axis=1)
    a, e = (N @ L) / length, N[:, 2] / length
    d = f(1) + L[2] - f(2) * a * e
    spec = np.exp(f(n) * np.log1p(-np.clip(d, 0, 1 - np.finfo(dtype).eps / 2))) * (d < 1)
    return f(0.12) + f(0.6) * np.maximum(a, 0) + f(0.5) * spec * (a > 0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=96)
    ap.add_argument("--precision", default="float32")
    args = ap.parse_args()
    dtype = args.precision
    planes, _ = sphere_normals(args.size, dtype)
    N = np.ascontiguousarray(planes)  # rows of the float normals
    V, L = np.array([0, 0, 1], dtype), np.array(LIGHT, dtype)
    eps = float(np.finfo(dtype).eps)
    print(f"{len(N):,} normals of a {args.size}² sphere in {dtype}; worst error of the red "
          "channel against a 40-digit reference, in eps")
    print()
    print("| n | kernel (shade_image) | engine (shade_points) | dot form |")
    print("|---|---|---|---|")
    for n in (50, 1000, 100000):
        p = replace(point_p(), n=Fraction(n))
        want = reference(N, n)
        kernel = shade_image(p, dtype, N, V, [L], unclamped=True)[:, 0]
        every = [np.broadcast_to(x, N.shape) for x in (V, L)]
        engine = shade_points(p, dtype, N, every[0], [every[1]]).I_unclamped[:, 0]
        cancelling = dot_form(N, n, dtype)
        errors = [np.max(np.abs(x.astype(np.float64) - want)) / eps
                  for x in (kernel, engine, cancelling)]
        print(f"| {n:g} | " + " | ".join(f"{e:.1f}" for e in errors) + " |")


if __name__ == "__main__":
    main()
