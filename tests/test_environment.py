"""The edge of the program: a closed standard input, a full standard output, an encoding that
cannot hold the model's symbols. Each gives one located line and an exit status, never a
traceback (the console script itself, in a fresh process, as a user runs it)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXE = shutil.which("phongcalc", path=str(Path(sys.executable).parent))
POINT_P = "problems/q08-point-p.toml"

pytestmark = pytest.mark.skipif(EXE is None, reason="the console script is not installed")


def run(args, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, **env):
    return subprocess.run(
        [EXE, *args], cwd=ROOT, stdin=stdin, stdout=stdout, stderr=subprocess.PIPE,
        env={**os.environ, **env}, timeout=60,
    )


def test_a_closed_standard_input_is_one_line():
    proc = subprocess.run(
        f"exec {EXE} solve - <&-", shell=True, cwd=ROOT, capture_output=True, text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "<stdin>: standard input is closed; give a problem file or pipe one in."
    ]


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="no /dev/full here")
@pytest.mark.parametrize("args", [
    ["solve", POINT_P], ["solve", POINT_P, "-f", "json"], ["list"], ["shader", POINT_P],
    ["compare", POINT_P], ["--help"],
])
def test_a_full_standard_output_is_one_line_and_exit_1(args):
    with open("/dev/full", "w") as full:
        proc = run(args, stdout=full)
    stderr = proc.stderr.decode()
    assert proc.returncode == 1 and "Traceback" not in stderr
    assert stderr.splitlines() == [
        "phongcalc: standard output cannot be written (No space left on device); "
        "write to a file with room, or check the pipe."
    ]


@pytest.mark.parametrize("encoding", ["ascii", "latin-1"])
@pytest.mark.parametrize(
    "args", [["solve", POINT_P], ["list"], ["solve", "-f", "markdown", POINT_P]]
)
def test_an_encoding_without_the_symbols_replaces_them(encoding, args):
    proc = run(args, PYTHONIOENCODING=encoding)
    assert proc.returncode == 0 and b"Traceback" not in proc.stderr, proc.stderr
    text = proc.stdout.decode(encoding)
    assert "Colour of point P" in text or "q08-point-p.toml" in text
    if args[0] == "solve":  # the values themselves are ASCII: the answer survives
        assert "[1, 1, 0]" in text
