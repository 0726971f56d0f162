"""Import discipline: which heavy modules each everyday command loads, in a fresh process.

The start-up targets of docs/performance.md rest on this, not on timings (those live in
benchmarks/startup.py): ``--help``, ``list`` and a float64 point load neither sympy, nor
mpmath, nor numpy; the exact path loads sympy (and mpmath, which sympy imports) but no numpy;
no command loads matplotlib, or pydantic (typer 0.29 would, for every parameter).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("numpy", "sympy", "mpmath", "matplotlib", "pydantic")
POINT_P = "problems/q08-point-p.toml"

PROBE = """
import json, sys
sys.argv = ["phongcalc", *json.loads(sys.argv[1])]
from phongcalc.cli import main
try:
    main()
except SystemExit:
    pass
heavy = sorted(({m.split(".")[0] for m in sys.modules} | set(sys.modules))
               & set(json.loads(sys.argv_heavy)))
sys.__stderr__.write("\\nLOADED " + json.dumps(heavy) + "\\n")
"""

CASES = {
    "help": (["--help"], set()),
    "list": (["list"], set()),
    "solve-float64-json": (["solve", POINT_P, "--format", "json", "--precision", "float64"], set()),
    "solve-exact-text": (["solve", POINT_P], set()),  # phongcalc.model.surds: no sympy
    "check": (["check", POINT_P, "--answer", "1,1,0"], set()),
}


def loaded(args: list[str], heavy=HEAVY) -> set[str]:
    code = PROBE.replace("json.loads(sys.argv_heavy)", repr(list(heavy)))
    run = subprocess.run(
        [sys.executable, "-c", code, json.dumps(args)],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )
    line = [x for x in run.stderr.splitlines() if x.startswith("LOADED ")]
    assert line, run.stderr[-2000:]
    return set(json.loads(line[-1][len("LOADED "):]))


@pytest.mark.parametrize("name", CASES)
def test_heavy_modules_per_command(name):
    args, allowed = CASES[name]
    assert loaded(args) == allowed


@pytest.mark.parametrize("name", ["help", "list", "solve-float64-json"])
def test_light_commands_load_no_rich(name):
    """--help, list (its output not a terminal: plaintext.listing_plain) and a float64 JSON
    point print without rich's console and table (≈ 3× python -c pass of imports)."""
    assert loaded(CASES[name][0], heavy=("rich.console", "rich.table", "rich.text")) == set()


def test_float64_json_output_is_the_engines():
    """The light process prints what the engine would: the same JSON document."""
    from conftest import printed
    from phongcalc.explain.steps import derive
    from phongcalc.input.toml import load_problem
    from phongcalc.model.engine import reference_shading, shade

    run = subprocess.run(
        [sys.executable, "-m", "phongcalc", "solve", POINT_P, "--format", "json",
         "--precision", "float64"],
        cwd=ROOT, capture_output=True, text=True, timeout=120,
    )
    assert run.returncode == 0, run.stderr
    problem = load_problem(POINT_P)
    reference = reference_shading(problem)[0]
    assert run.stdout == printed("json", derive(shade(problem, "float64"), reference))
