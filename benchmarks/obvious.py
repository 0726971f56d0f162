"""The obvious float64 Phong code against phongcalc, on the hard cases of tests/test_stability.py.

    .venv/bin/python benchmarks/obvious.py

Prints, for each hard case, the red channel of I_unclamped from

- ``obvious``: the textbook numpy code (``v / norm(v)``, ``2N(N·L) − L``, ``max``, ``**``),
  given the same inputs rounded to float64 (what a program that reads the file with ``float``
  would hold);
- phongcalc in float64 (the point path: exact sign facts, prescaled directions, Dot2 cosines,
  1 − R̂·V̂ = ‖R̂ − V̂‖²/2, exp(n·log1p(−d)));
- the 60-digit mpmath reference of the tests,

and each one's error in units of the tests' tolerance (≤ 1 passes). The numbers are quoted in
``docs/numerics.md``. No timings: this is about answers.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from phongcalc.model.engine import shade  # noqa: E402
from test_stability import HARD, UNIT_ROUNDOFF, floats, reference  # noqa: E402


def obvious_phong(I_a, k_a, k_d, k_s, n, N, V, lights, gate=True, model="phong"):
    """I = I_a·k_a + Σ I_L·k_d·max(0, N̂·L̂) + I_L·k_s·max(0, R̂·V̂)^n, the way a textbook writes it."""
    N = N / np.linalg.norm(N)
    V = V / np.linalg.norm(V)
    I = I_a * k_a
    for I_L, L in lights:
        L = L / np.linalg.norm(L)
        N_dot_L = np.dot(N, L)
        if model == "phong":
            R = 2 * N * N_dot_L - L
            spec = np.dot(R, V)
        else:
            H = (L + V) / np.linalg.norm(L + V)
            spec = np.dot(N, H)
        I = I + I_L * k_d * np.maximum(0, N_dot_L)
        if not gate or N_dot_L > 0:
            I = I + I_L * k_s * np.maximum(0, spec) ** n
    return I


def as_float(x) -> float:
    """x as a program reading the file with float() holds it: 1.8e308 becomes inf."""
    try:
        return float(x)
    except OverflowError:
        return float("inf") if x > 0 else float("-inf")


def as_floats(v):
    return np.array([as_float(x) for x in v], dtype=np.float64)


def obvious_of(problem):
    lights = [(as_floats(lt.I_L), as_floats(problem.light_vector(lt))) for lt in problem.lights]
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        return obvious_phong(
            as_floats(problem.I_a),
            as_floats(problem.k_a),
            as_floats(problem.k_d),
            as_floats(problem.k_s),
            float(problem.n),
            as_floats(problem.N),
            as_floats(problem.V),
            lights,
            problem.gate_specular,
            problem.model,
        )


def main() -> None:
    u = UNIT_ROUNDOFF["float64"]
    print(
        f"{'hard case':40} {'obvious':>12} {'phongcalc':>22} {'reference':>22} "
        f"{'obvious err/tol':>16} {'phongcalc err/tol':>18}"
    )
    worst = 0.0
    for name, problem in HARD.items():
        ref = reference(problem, u)
        want, tol = floats(ref["I"])[0], floats(ref["tol"])[0]
        got = float(shade(problem, "float64").I_unclamped[0])
        obvious = float(obvious_of(problem)[0])
        ratio = abs(got - want) / tol
        worst = max(worst, ratio)
        bad = abs(obvious - want) / tol if np.isfinite(obvious) else float("inf")
        print(
            f"{name:40} {obvious:12.5g} {got!r:>22} {float(want)!r:>22} {bad:16.3g} {ratio:18.3g}"
        )
    print(f"\nphongcalc float64, largest error / tolerance over the hard cases: {worst:.3g}")
    for precision in ("float32", "float16", "mp:50"):
        u, ratios, refused = UNIT_ROUNDOFF[precision], [], []
        for name, problem in HARD.items():
            ref = reference(problem, u)
            try:
                got = shade(problem, precision)
            except Exception as exc:  # float16 cannot hold n = 1e18: a PrecisionError
                refused.append(f"{name} ({type(exc).__name__})")
                continue
            err = np.abs(got.arith.to_float(got.I_unclamped) - floats(ref["I"]))
            tol = floats(ref["tol"])
            ratios.append(float(np.max(np.where(tol > 0, err / np.where(tol > 0, tol, 1), err))))
        print(
            f"phongcalc {precision}: largest error / tolerance {max(ratios):.3g}; refused: "
            f"{', '.join(refused) or 'none'}"
        )
    n18 = 1e18
    for name in ("mirror, n = 1e18", "mirror rounding above 1, n = 1e18"):
        problem = HARD[name]
        N, V = as_floats(problem.N), as_floats(problem.V)
        L = as_floats(problem.lights[0].L)
        N, V, L = (x / np.linalg.norm(x) for x in (N, V, L))
        R = 2 * N * np.dot(N, L) - L
        print(
            f"{name}: obvious R̂·V̂ = {np.dot(R, V)!r}, (R̂·V̂)^1e18 = "
            f"{np.dot(R, V) ** n18:.3g}; phongcalc factor = "
            f"{float(shade(problem, 'float64').lights[0].spec_factor)!r}"
        )
    problem = HARD["N ⟂ L exactly, rounding says +3e-17"]
    N, L = as_floats(problem.N), as_floats(problem.lights[0].L)
    print(
        "N ⟂ L: obvious N̂·L̂ =",
        repr(np.dot(N / np.linalg.norm(N), L / np.linalg.norm(L))),
        "; phongcalc N̂·L̂ =",
        repr(float(shade(problem, "float64").lights[0].N_dot_L)),
    )
    with np.errstate(all="ignore"):
        print(
            "negative exponent n = -1, R̂·V̂ = 0.5: obvious gives",
            0.5**-1.0,
            "(phongcalc refuses n < 0 at load)",
        )


if __name__ == "__main__":
    main()
