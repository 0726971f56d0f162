"""Start-up in instructions executed: the ratios of benchmarks/startup.py, free of the load.

    .venv/bin/python benchmarks/instructions.py [command names…]

On a shared machine wall and CPU times move with the load (docs/performance.md states it with
each run); the count of instructions a process executes does not. This runs each command of
``startup.py`` once under valgrind's callgrind (about 50 times slower than natively) and prints
its instructions as a ratio to ``python -c pass``. On this project's machine the ratios agree
with the issue's idle wall-time ratios within a few per cent (``--help`` 10.4× against 10.9×,
the float64 JSON 13.9× against 13.8×, ``list`` 16.8× against 16.6×, before issue 17's work).
Bytecode caching is on in the children, as in startup.py.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from startup import COMMANDS, ENV, ROOT  # noqa: E402


def instructions(argv: list[str]) -> int:
    """Instructions (callgrind's Ir) one run of argv executes, the interpreter's start included."""
    run = subprocess.run(
        ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *argv],
        cwd=ROOT, env=ENV | {"PYTHONHASHSEED": "0"}, stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE, text=True,
    )
    found = re.search(r"Collected : (\d+)", run.stderr)
    if found is None:
        raise SystemExit(f"valgrind gave no count for {argv}: {run.stderr[-500:]}")
    return int(found.group(1))


def main() -> None:
    if shutil.which("valgrind") is None:
        raise SystemExit("benchmarks/instructions.py needs valgrind (apt-get install valgrind).")
    wanted = sys.argv[1:] or list(COMMANDS)
    for argv, _ in COMMANDS.values():  # compile and cache the bytecode first, untimed
        subprocess.run(argv, cwd=ROOT, env=ENV, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
    base = instructions(COMMANDS["python -c pass"][0])
    print(f"Python {sys.version.split()[0]}, instructions under callgrind, "
          f"python -c pass = {base / 1e6:.1f} M\n")
    print("| command | instructions | / `python -c pass` | target |")
    print("|---|---|---|---|")
    for name, (argv, target) in COMMANDS.items():
        if name not in wanted and name != "python -c pass":
            continue
        count = base if name == "python -c pass" else instructions(argv)
        print(f"| `{name}` | {count / 1e6:.1f} M | {count / base:.1f}× | "
              f"{'' if target is None else f'≤ {target}×'} |")
    print(f"\n(load average {', '.join(f'{x:.1f}' for x in os.getloadavg())}: it does not "
          "change the counts)")


if __name__ == "__main__":
    main()
