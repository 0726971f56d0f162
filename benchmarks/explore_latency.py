"""Latency of ``phongcalc explore``: from a key press to the redrawn derivation.

    .venv/bin/python benchmarks/explore_latency.py [--problem q08] [--presses 40]

Drives the app headlessly (Textual's pilot, a 150×45 terminal) on point P and nudges light 1's
L z with → and ← in turn (so N̂·L̂, R̂ and every term change). For each press it measures

- **float64**: from the key press until the float64 derivation, the status, the picture and the
  field list are on the (virtual) screen: the pilot returns once the app has handled the key
  and the screen has been refreshed;
- **exact**: from the key press until the exact derivation (sympy, in the worker thread) is on
  screen, with the rest delay set to its shortest (1 ms), so this is the computation's time;
  in use the app waits for 0.25 s of rest first;

and, apart from the app, the library calls one redraw makes (float64 shade + derive + printer,
and the sphere preview). Prints a Markdown table of medians and 90th percentiles (ms). The
machine is shared: the load average is printed with the table.
"""

from __future__ import annotations

import argparse
import asyncio
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
os.chdir(ROOT)

from phongcalc.explore import model  # noqa: E402
from phongcalc.explore.app import ExploreApp  # noqa: E402

SIZE = (150, 45)


def percentile(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, round(q * (len(xs) - 1)))]


async def float64_presses(path: Path, presses: int) -> tuple[list[float], ...]:
    """(key → on screen, the app's handling of the key alone, a key that does nothing)."""
    app = ExploreApp(model.Scene.open(path), rest=None)
    times, handling, idle = [], [], []
    async with app.run_test(size=SIZE) as pilot:
        await pilot.pause()
        app.fields.cursor = [f.path for f in app.fields.fields].index(("lights", 0, "L", 2))
        for k in range(presses + 2):
            before = app.generation
            t = time.perf_counter()
            await pilot.press("right" if k % 2 == 0 else "left")
            elapsed = time.perf_counter() - t
            assert app.generation == before + 1 and app.shown_precision == "float64"
            t = time.perf_counter()
            app.fields.action_nudge(1 if k % 2 == 0 else -1, False)  # as the binding calls it
            handled = time.perf_counter() - t
            await pilot.pause()
            t = time.perf_counter()
            await pilot.press("f12")  # bound to nothing: the pilot's and a frame's own cost
            nothing = time.perf_counter() - t
            if k >= 2:  # the first presses warm the caches
                times.append(elapsed)
                handling.append(handled)
                idle.append(nothing)
    return times, handling, idle


async def exact_presses(path: Path, presses: int) -> list[float]:
    app = ExploreApp(model.Scene.open(path), rest=0)
    times = []
    async with app.run_test(size=SIZE) as pilot:
        await pilot.pause()
        await app.settled()
        app.fields.cursor = [f.path for f in app.fields.fields].index(("lights", 0, "L", 2))
        for k in range(presses + 2):
            t = time.perf_counter()
            await pilot.press("right" if k % 2 == 0 else "left")
            await app.settled()
            await pilot.pause()
            elapsed = time.perf_counter() - t
            assert app.shown_precision == "exact"
            if k >= 2:
                times.append(elapsed)
    return times


def library_calls(path: Path, repeats: int) -> dict[str, list[float]]:
    scene = model.Scene.open(path)
    field = next(f for f in scene.fields if f.path == ("lights", 0, "L", 2))
    out: dict[str, list[float]] = {"derivation": [], "picture": [], "exact": []}
    for k in range(repeats + 2):
        scene = scene.nudged(field, 1 if k % 2 == 0 else -1)
        problem = scene.problem()
        t = time.perf_counter()
        model.derivation_text(model.derivation(problem, "float64"))
        t1 = time.perf_counter()
        model.picture(problem, 32, text=False)  # as the app asks for it
        t2 = time.perf_counter()
        model.derivation_text(model.derivation(problem, "exact"))
        t3 = time.perf_counter()
        if k >= 2:
            out["derivation"].append(t1 - t)
            out["picture"].append(t2 - t1)
            out["exact"].append(t3 - t2)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--problem", default="q08", help="a problem file or bundled name")
    parser.add_argument("--presses", type=int, default=40)
    args = parser.parse_args()
    path = model.resolve(args.problem)
    rows = []
    calls = library_calls(path, args.presses)
    rows.append(("library: float64 shade + derive + text printer", calls["derivation"]))
    rows.append(("library: sphere preview, 32², batch path", calls["picture"]))
    rows.append(("library: exact shade + derive + text printer", calls["exact"]))
    on_screen, handling, idle = asyncio.run(float64_presses(path, args.presses))
    rows.append(("app: a nudge handled (model, derivation, widgets updated; not painted)",
                 handling))
    rows.append(("key press → float64 derivation on screen", on_screen))
    rows.append(("key press bound to nothing (the pilot's and Textual's floor)", idle))
    rows.append(("key press → exact derivation on screen", asyncio.run(
        exact_presses(path, max(4, args.presses // 4)))))
    load = os.getloadavg()
    print(f"{path.name}, {args.presses} presses, terminal {SIZE[0]}×{SIZE[1]}, "
          f"load average {load[0]:.1f} on {os.cpu_count()} CPUs\n")
    print("| what | median (ms) | 90th percentile (ms) | presses |")
    print("|---|---:|---:|---:|")
    for name, times in rows:
        ms = [1000 * t for t in times]
        print(f"| {name} | {statistics.median(ms):.1f} | {percentile(ms, 0.9):.1f} | {len(ms)} |")


if __name__ == "__main__":
    main()
