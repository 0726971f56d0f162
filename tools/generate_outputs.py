"""Every bundled problem's ``phongcalc generate`` files, written into one folder, to diff before
and after a change that must not change them (a speed-up):

    .venv/bin/python tools/generate_outputs.py /tmp/before   # on the old code
    .venv/bin/python tools/generate_outputs.py /tmp/after    # on the new code
    diff -r /tmp/before /tmp/after && echo same

Per problem the files of ``--count 6 --seed 11`` (60 variants of point P, and point P's 200 of
seed 7, the benchmark's), and what the command printed with its exit code (a problem that has no
variants says so, and must go on saying it).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RUNS = [(p.stem, 60 if p.stem == "q08-point-p" else 6, 11)
        for p in sorted((ROOT / "problems").glob("*.toml"))]
RUNS.append(("q08-point-p", 200, 7))


def main() -> None:
    if len(sys.argv) != 2:
        raise SystemExit("usage: tools/generate_outputs.py FOLDER (made anew)")
    out = Path(sys.argv[1])
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    exe = Path(sys.executable).parent / "phongcalc"
    for stem, count, seed in RUNS:
        name = f"{stem}-n{count}-s{seed}"
        run = subprocess.run(
            [str(exe), "generate", stem, "--count", str(count), "--seed", str(seed),
             "--out", name, "--verbose"],
            cwd=out, capture_output=True, text=True, check=False,
        )
        printed = "".join(line + "\n" for line in run.stderr.splitlines() if " % (" not in line)
        (out / f"{name}.printed").write_text(
            f"exit {run.returncode}\n--- stdout\n{run.stdout}--- stderr\n{printed}", "utf-8"
        )
        print(name, "exit", run.returncode)


if __name__ == "__main__":
    main()
