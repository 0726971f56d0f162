r"""Write every output a speed-up must keep byte for byte into a folder; diff two such folders.

    .venv/bin/python benchmarks/same_bytes.py write DIR      # before the change
    .venv/bin/python benchmarks/same_bytes.py write DIR2     # after it
    diff -r -I "^wrote \|: exists;" DIR DIR2   # nothing: the same bytes (but the folder named)
    .venv/bin/python benchmarks/same_bytes.py texts DIR      # the in-process part alone
    .venv/bin/python benchmarks/same_bytes.py generate DIR   # generate's files alone

It writes, through the console script (stdout a pipe, no colours asked for): ``phongcalc
list`` at three widths and ``phongcalc solve NAME -p P -f F -o FILE`` of every bundled problem
in float64, float32 and exact, as text, json, markdown and latex; ``solve`` of two problems to
standard output at ``COLUMNS`` 20, 57 and 137; and, in-process, the text printer's plain layout
(``TextPrinter(width=W).doprint``) of every bundled derivation and of 1,000 lights at widths 20
to 137, and of 10,000 lights (``benchmarks/scale.py``'s problem, seeded); and the files of
``phongcalc generate`` for every bundled problem (``--count 6 --seed 11``; point P's 60 of seed
11 and 200 of seed 7, the benchmark's), with what it printed and its exit status (a problem
that has no variants says so, and must go on saying it).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
PHONGCALC = shutil.which("phongcalc", path=str(Path(sys.executable).parent)) or "phongcalc"
PRECISIONS = ("float64", "float32", "exact")
FORMATS = {"text": "txt", "json": "json", "markdown": "md", "latex": "tex"}
WIDTHS = (20, 21, 24, 33, 40, 57, 64, 80, 99, 100, 101, 137)


def console(args: list[str], out: Path, columns: int | None = None) -> None:
    """``phongcalc ARGS`` with stdout a pipe, written to ``out`` with its exit status."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("COLUMNS", "FORCE_COLOR", "TTY_COMPATIBLE", "NO_COLOR")}
    if columns is not None:
        env["COLUMNS"] = str(columns)
    run = subprocess.run([PHONGCALC, *args], cwd=ROOT, env=env, capture_output=True,
                         stdin=subprocess.DEVNULL, timeout=600)
    out.write_bytes(run.stdout + b"\n--- stderr ---\n" + run.stderr
                    + f"\n--- exit {run.returncode} ---\n".encode())


def write(folder: Path) -> None:
    folder.mkdir(parents=True, exist_ok=False)
    names = sorted(p.stem for p in (ROOT / "problems").glob("*.toml"))
    for columns in (50, 80, 300):
        console(["list"], folder / f"list-{columns}.txt", columns)
    for name in names:
        for precision in PRECISIONS:
            for fmt, ext in FORMATS.items():
                target = folder / f"{name}.{precision}.{ext}"
                console(["solve", name, "-p", precision, "-f", fmt, "-o", str(target)],
                        folder / f"{name}.{precision}.{ext}.run")
    for columns in (20, 57, 137):
        console(["solve", "q08-point-p", "hw-two-lights", "-p", "float64"],
                folder / f"stdout-{columns}.txt", columns)
    write_texts(folder)
    write_variants(folder)


def write_variants(folder: Path) -> None:
    """Every bundled problem's ``generate`` files, and what it printed (no progress lines)."""
    runs = [(p.stem, 60 if p.stem == "q08-point-p" else 6, 11)
            for p in sorted((ROOT / "problems").glob("*.toml"))] + [("q08-point-p", 200, 7)]
    out = folder / "generate"
    out.mkdir(parents=True, exist_ok=True)
    for stem, count, seed in runs:
        name = f"{stem}-n{count}-s{seed}"
        run = subprocess.run([PHONGCALC, "generate", stem, "--count", str(count), "--seed",
                              str(seed), "--out", name, "--verbose"], cwd=out,
                             capture_output=True, text=True, check=False)
        printed = "".join(line + "\n" for line in run.stderr.splitlines() if " % (" not in line)
        (out / f"{name}.printed").write_text(
            f"exit {run.returncode}\n--- stdout\n{run.stdout}--- stderr\n{printed}", "utf-8")


def write_texts(folder: Path) -> None:
    """The in-process part: the text printer's plain layout at many widths."""
    sys.path.insert(0, str(HERE))
    from scale import lights_problem

    from phongcalc.api import solve_problem
    from phongcalc.input.toml import load_problem
    from phongcalc.printers.text import TextPrinter

    folder.mkdir(parents=True, exist_ok=True)
    names = sorted(p.stem for p in (ROOT / "problems").glob("*.toml"))
    lights = Path(tempfile.gettempdir()) / "phongcalc-same-bytes"  # named in the output: fixed
    lights.mkdir(exist_ok=True)
    for count in (1000, 10000):
        path = lights / f"l{count}.toml"
        path.write_text(lights_problem(count, seed=count), encoding="utf-8")
    records = {name: solve_problem(load_problem(ROOT / "problems" / f"{name}.toml"), p)
               for name in names for p in PRECISIONS[:1]}
    records["l1000"] = solve_problem(load_problem(lights / "l1000.toml"), "float64")
    for name, record in records.items():
        if type(record).__name__ != "Derivation":
            continue
        with open(folder / f"{name}.widths.txt", "w", encoding="utf-8") as out:
            for width in WIDTHS:
                out.write(f"=== width {width}\n")
                out.write(TextPrinter(width=width).doprint(record))
    record = solve_problem(load_problem(lights / "l10000.toml"), "float64")
    (folder / "l10000.txt").write_text(TextPrinter().doprint(record), encoding="utf-8")


if __name__ == "__main__":
    parts = {"write": write, "texts": write_texts, "generate": write_variants}
    if len(sys.argv) != 3 or sys.argv[1] not in parts:
        sys.exit(__doc__)
    parts[sys.argv[1]](Path(sys.argv[2]))
