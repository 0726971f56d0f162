"""Whole-process start-up of phongcalc, as ratios to a bare ``python -c pass``.

    .venv/bin/python benchmarks/startup.py [--repeats 15]

Runs each command as a fresh process (the console script next to this Python), round-robin:
every repeat runs every command once, in order, so a busy moment on a shared machine hits all
of them alike. Prints a Markdown table of the median and best wall times, the median's ratio
to ``python -c pass`` and the issue-17 target, then the load average before and after (the
machine may be shared: read the ratios, not the milliseconds). docs/performance.md quotes it.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PHONGCALC = str(Path(sys.executable).parent / "phongcalc")
POINT_P = "problems/q08-point-p.toml"

# name: (argv, target ratio to python -c pass, or None)
COMMANDS = {
    "python -c pass": ([sys.executable, "-c", "pass"], None),
    "import typer, rich.console": ([sys.executable, "-c", "import typer, rich.console"], None),
    "import numpy": ([sys.executable, "-c", "import numpy"], None),
    "import sympy": ([sys.executable, "-c", "import sympy"], None),
    "phongcalc --help": ([PHONGCALC, "--help"], 8),
    "phongcalc solve q08 (exact, text)": ([PHONGCALC, "solve", POINT_P], 35),
    "phongcalc solve q08 --format json --precision float64": (
        [PHONGCALC, "solve", POINT_P, "--format", "json", "--precision", "float64"],
        12,
    ),
    "phongcalc check q08 --answer 1,1,0": ([PHONGCALC, "check", POINT_P, "--answer", "1,1,0"], 35),
    "phongcalc list": ([PHONGCALC, "list"], 12),
}


# Children cache their bytecode as a user's Python does (an agent's shell may set
# PYTHONDONTWRITEBYTECODE, which makes every run compile phongcalc's sources again).
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def wall_time(argv: list[str]) -> tuple[float, float]:
    """(wall seconds, CPU seconds: user + system) of one fresh process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(
        argv, cwd=ROOT, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15)
    args = parser.parse_args()
    load_before = os.getloadavg()
    results: dict[str, list[float]] = {name: [] for name in COMMANDS}
    cpu: dict[str, list[float]] = {name: [] for name in COMMANDS}
    for argv, _ in COMMANDS.values():  # warm the disk cache once, untimed
        wall_time(argv)
    for _ in range(args.repeats):
        for name, (argv, _) in COMMANDS.items():
            wall, used = wall_time(argv)
            results[name].append(wall)
            cpu[name].append(used)
    load_after = os.getloadavg()
    base = statistics.median(results["python -c pass"])
    cpu_base = statistics.median(cpu["python -c pass"])
    print(f"{args.repeats} interleaved runs each, Python {sys.version.split()[0]}, "
          f"{os.cpu_count()} CPUs\n")
    print("| command | median | best | median / `python -c pass` | target | met | CPU ratio |")
    print("|---|---|---|---|---|---|---|")
    for name, times in results.items():
        med = statistics.median(times)
        target = COMMANDS[name][1]
        met = "" if target is None else ("yes" if med / base <= target else "**no**")
        shown = "" if target is None else f"≤ {target}×"
        cpu_ratio = statistics.median(cpu[name]) / cpu_base
        print(
            f"| `{name}` | {med * 1e3:.0f} ms | {min(times) * 1e3:.0f} ms | "
            f"{med / base:.1f}× | {shown} | {met} | {cpu_ratio:.1f}× |"
        )
    print(
        "\nCPU ratio: the median user + system CPU time of the process over that of "
        "`python -c pass`; unlike wall time it does not count waiting for a core."
    )
    print(
        f"\nload average (1, 5, 15 min): before {', '.join(f'{x:.1f}' for x in load_before)}; "
        f"after {', '.join(f'{x:.1f}' for x in load_after)}"
    )


if __name__ == "__main__":
    main()
