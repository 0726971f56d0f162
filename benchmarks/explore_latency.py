"""Latency of ``phongcalc explore``: from a key press to the redrawn derivation on screen.

    .venv/bin/python benchmarks/explore_latency.py [--problem q08] [--presses 40]

Runs the app headlessly (a 150×45 terminal) on point P and nudges light 1's L z with → and ←
in turn (so N̂·L̂, R̂ and every term change). A key press is posted to the app as the terminal
driver posts it, and the clock stops when the frame that shows its result has been composed
and encoded as the escape sequences a terminal would be sent (the headless driver skips that
step; here it is done, and thrown away, so the time is what a terminal session pays). Rows:

- **float64**: key → the frame with the float64 derivation, the field, the status and the
  sphere of the new scene, one press at a time (the app idle before each);
- **held key**: presses every 33 ms (a terminal's key repeat), key → the frame that shows it,
  for every press (a press the app coalesced into a later frame counts until that frame);
- **exact**: key → the frame with the exact derivation (sympy, in the worker thread), with the
  rest delay at its shortest (1 ms), so this is the computation's time; in use the app first
  waits for the scene to rest;

and, apart from the app, the library calls one redraw makes. Prints a Markdown table of medians
and 90th percentiles (ms) with the load average: the machine is shared.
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

from textual import events  # noqa: E402

from phongcalc.explore import model, views  # noqa: E402
from phongcalc.explore.app import ExploreApp  # noqa: E402

SIZE = (150, 45)
FIELD = ("lights", 0, "L", 2)


def percentile(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, round(q * (len(xs) - 1)))]


class Frames:
    """Every frame the app composes: (time it was encoded, what it showed)."""

    def __init__(self, app: ExploreApp):
        self.app, self.log = app, []
        display = app._display

        def timed(screen, renderable):
            display(screen, renderable)
            if renderable is not None and screen is app.screen:
                if hasattr(renderable, "render_segments"):
                    renderable.render_segments(app.console)  # what a terminal would be sent
                self.log.append((time.perf_counter(), shown(app)))

        app._display = timed

    async def until(self, test, since: int, timeout: float = 30.0) -> float:
        """The time of the first frame from ``since`` on whose state passes ``test``."""
        end = time.perf_counter() + timeout
        while time.perf_counter() < end:
            for t, state in self.log[since:]:
                if test(state):
                    return t
            await asyncio.sleep(0.0005)
        raise TimeoutError("no frame showed the press")


def shown(app: ExploreApp) -> tuple:
    """(the scene's generation on screen, its precision)."""
    return (getattr(app, "shown_generation", app.generation), app.shown_precision)


def press(app: ExploreApp, k: int) -> None:
    key = "right" if k % 2 == 0 else "left"
    app.post_message(events.Key(key, None))


async def start(app: ExploreApp, pilot) -> Frames:
    await pilot.pause()
    app.fields.cursor = [f.path for f in app.fields.fields].index(FIELD)
    frames = Frames(app)
    await pilot.pause()
    return frames


async def idle(pilot, app) -> None:
    await pilot.pause()
    await asyncio.sleep(0.05)


async def float64_presses(path: Path, presses: int) -> list[float]:
    app = ExploreApp(model.Scene.open(path), rest=None)
    times = []
    async with app.run_test(size=SIZE) as pilot:
        frames = await start(app, pilot)
        for k in range(presses + 2):
            await idle(pilot, app)
            target, since = app.generation + 1, len(frames.log)
            t = time.perf_counter()
            press(app, k)
            done = await frames.until(lambda s, g=target: s[0] >= g, since)
            if k >= 2:  # the first presses warm the caches
                times.append(done - t)
    return times


async def held_key(path: Path, presses: int, period: float = 1 / 30) -> list[float]:
    app = ExploreApp(model.Scene.open(path), rest=None)
    async with app.run_test(size=SIZE) as pilot:
        frames = await start(app, pilot)
        await idle(pilot, app)
        first, since = app.generation + 1, len(frames.log)
        sent = []
        t0 = time.perf_counter()
        for k in range(presses):
            while time.perf_counter() < t0 + k * period:
                await asyncio.sleep(0.0005)
            sent.append(time.perf_counter())
            press(app, 2 * (k // 2) + k % 2)  # →, ←, →, …
        await frames.until(lambda s: s[0] >= first + presses - 1, since)
        log = frames.log[since:]
    # A press is shown by the first frame whose generation has reached it.
    return [next(t for t, s in log if s[0] >= first + k) - sent[k] for k in range(presses)]


async def exact_presses(path: Path, presses: int) -> list[float]:
    app = ExploreApp(model.Scene.open(path), rest=0)
    times = []
    async with app.run_test(size=SIZE) as pilot:
        await app.settled()
        frames = await start(app, pilot)
        for k in range(presses + 2):
            await app.settled()
            await idle(pilot, app)
            target, since = app.generation + 1, len(frames.log)
            t = time.perf_counter()
            press(app, k)
            done = await frames.until(lambda s, g=target: s[0] >= g and s[1] == "exact", since)
            if k >= 2:
                times.append(done - t)
    return times


def library_calls(path: Path, repeats: int) -> dict[str, list[float]]:
    scene = model.Scene.open(path)
    field = next(f for f in scene.fields if f.path == FIELD)
    out: dict[str, list[float]] = {"derivation": [], "picture": [], "exact": []}
    for k in range(repeats + 2):
        scene = scene.nudged(field, 1 if k % 2 == 0 else -1)
        problem = scene.problem()
        t = time.perf_counter()
        views.derivation_text(views.derivation(problem, "float64"))
        t1 = time.perf_counter()
        views.picture(problem, 32, text=False)  # as the app asks for it
        t2 = time.perf_counter()
        views.derivation_text(views.derivation(problem, "exact"))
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
    load = [os.getloadavg()[0]]
    rows = []
    calls = library_calls(path, args.presses)
    rows.append(("library: float64 shade + derive + text printer", calls["derivation"]))
    rows.append(("library: sphere preview, 32², batch path", calls["picture"]))
    rows.append(("library: exact shade + derive + text printer", calls["exact"]))
    rows.append(("key press → float64 derivation on screen",
                 asyncio.run(float64_presses(path, args.presses))))
    rows.append(("held key (a press every 33 ms) → its frame",
                 asyncio.run(held_key(path, args.presses))))
    rows.append(("key press → exact derivation on screen",
                 asyncio.run(exact_presses(path, max(4, args.presses // 4)))))
    load.append(os.getloadavg()[0])
    print(f"{path.name}, {args.presses} presses, terminal {SIZE[0]}×{SIZE[1]}, load average "
          f"{load[0]:.1f} before, {load[1]:.1f} after, on {os.cpu_count()} CPUs\n")
    print("| what | median (ms) | 90th percentile (ms) | presses |")
    print("|---|---:|---:|---:|")
    for name, times in rows:
        ms = [1000 * t for t in times]
        print(f"| {name} | {statistics.median(ms):.1f} | {percentile(ms, 0.9):.1f} | {len(ms)} |")


if __name__ == "__main__":
    main()
