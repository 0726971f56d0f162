"""Grading a class: wall time and peak memory of ``phongcalc check --answers`` on big classes.

    .venv/bin/python benchmarks/grade.py [--rows 100000] [--step-rows 20000] [--repeats 3]

Writes synthetic classes of point P (lecture Q8) into a temporary folder, as a TA's spreadsheet
would hold them: most students right (at the digits they chose), some with a catalogued
mistake's number, some with the lecture's rounded 0.7, some with a slip no mistake explains,
a few rows unreadable and a few duplicate ids. Three classes:

- ``id,answer``, ROWS rows (comma CSV);
- the same as a semicolon export with decimal commas;
- ``id`` and 8 step columns (N̂, L̂, N̂·L̂, R̂, R̂·V̂, diffuse, specular, I unclamped), STEP_ROWS rows.

Each is graded by the console script in a fresh process with ``--out report.json`` (so the
table goes to a pipe, as in a script); the script reports the median wall time and the peak
resident memory of the child (``ru_maxrss``), with the CPU time of the child beside the wall
time (the machine is shared). The issue's budget: 100,000 rows in 5 s and 300 MB.
"""

from __future__ import annotations

import argparse
import random
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PHONGCALC = str(Path(sys.executable).parent / "phongcalc")
POINT_P = str(ROOT / "problems" / "q08-point-p.toml")


def final_answers() -> list[str]:
    """Answers of I_unclamped a class writes: right at several roundings, mistakes, slips."""
    from phongcalc.homework.mistakes import evaluate
    from phongcalc.input.toml import load_problem

    p = load_problem(POINT_P)
    out = ["1.0443,1.0443,0", "1.04", "1.044 1.044 0", "1.0443", "1.04"] * 4
    for _, d in evaluate(p):
        x = d.value("I_unclamped").decimal[0]
        out.append(f"{x:.4f}")
    return out


def write_class(path: Path, rows: int, semicolon: bool, rng: random.Random) -> None:
    answers = final_answers()
    sep = ";" if semicolon else ","
    lines = [f"id{sep}answer"]
    for i in range(rows):
        r = rng.random()
        if r < 0.001:
            text = "n/a"
        elif r < 0.1:
            text = f"{rng.uniform(0, 2):.3f}"  # a slip: matches nothing
        else:
            text = rng.choice(answers)
        if semicolon:
            text = text.replace(",", " ").replace(".", ",")
        elif "," in text:
            text = f'"{text}"'
        sid = f"s{i}" if rng.random() > 0.0005 else "s1"  # a few duplicate ids
        lines.append(f"{sid}{sep}{text}")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def write_steps_class(path: Path, rows: int, rng: random.Random) -> None:
    """8 step columns: right values at 2–4 digits, the lecture's rounded 0.7, or a slip."""
    head = "id,N_hat,L_hat,N_dot_L,R_hat,R_dot_V,diffuse,specular,I_unclamped"
    right = {
        4: ['"-0.7071,0,0.7071"', '"-1,0,0"', "0.7071", '"0,0,1"', "1", "0.4243", "0.5",
            "1.0443"],
        2: ['"-0.71,0,0.71"', '"-1,0,0"', "0.71", '"0,0,1"', "1", "0.42", "0.5", "1.04"],
        1: ['"-0.7,0,0.7"', '"-1,0,0"', "0.7", '"0,0,1"', "1", "0.42", "0.5", "1.04"],
    }
    lines = [head]
    for i in range(rows):
        cells = list(right[rng.choice((4, 2, 1))])
        if rng.random() < 0.2:  # a slip in the sum
            cells[-1] = f"{rng.uniform(0.5, 1.5):.3f}"
        lines.append(f"s{i}," + ",".join(cells))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def run(args: list[str], repeats: int) -> tuple[float, float, float, float]:
    """(median wall s, median CPU s, best wall s, peak RSS in MB) of a fresh process per run.

    CPU time (user + system of the child) is what an idle machine's wall time would be; on
    this shared machine the wall time also holds the waits for a core."""
    times, cpu, peak = [], [], 0.0
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        proc = subprocess.run(args, capture_output=True, text=True, cwd=ROOT, check=False)
        times.append(time.perf_counter() - t0)
        if proc.returncode not in (0, 1):
            raise SystemExit(f"{' '.join(args)} failed: {proc.stderr.strip()}")
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(usage.ru_utime - before.ru_utime + usage.ru_stime - before.ru_stime)
        peak = max(peak, usage.ru_maxrss / 1024)  # kB on Linux; the largest child so far
    return statistics.median(times), statistics.median(cpu), min(times), peak


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rows", type=int, default=100_000)
    ap.add_argument("--step-rows", type=int, default=20_000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    rng = random.Random(2026)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        classes = {
            f"{args.rows:,} rows, id,answer (comma)": (tmp / "comma.csv", "--unclamped"),
            f"{args.rows:,} rows, semicolon, decimal commas": (tmp / "semi.csv", "--unclamped"),
            f"{args.step_rows:,} rows, 8 step columns": (tmp / "steps.csv", "--unclamped"),
        }
        write_class(tmp / "comma.csv", args.rows, False, rng)
        write_class(tmp / "semi.csv", args.rows, True, rng)
        write_steps_class(tmp / "steps.csv", args.step_rows, rng)
        print(f"phongcalc check --answers, point P (lecture Q8), median of {args.repeats}, "
              "fresh process, --out report.json\n")
        print("| class | wall, median (s) | CPU, median (s) | wall, best (s) | peak memory (MB) |")
        print("|---|---|---|---|---|")
        for name, (path, flag) in classes.items():
            out = tmp / "report.json"
            cmd = [PHONGCALC, "check", POINT_P, "--answers", str(path), flag, "--out", str(out),
                   "--force"]
            median, cpu, best, peak = run(cmd, args.repeats)
            print(f"| {name} | {median:.2f} | {cpu:.2f} | {best:.2f} | {peak:.0f} |")
        cmd = [PHONGCALC, "check", POINT_P, "--answer", "1"]
        median, cpu, best, peak = run(cmd, args.repeats)
        print(f"| (one answer, for scale: start-up, exact derivation) | {median:.2f} | {cpu:.2f} "
              f"| {best:.2f} | — |")


if __name__ == "__main__":
    main()
