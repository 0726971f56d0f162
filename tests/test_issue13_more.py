"""Issue 13, the rest: a device or a FIFO as a CSV, the back-face warning in the tables."""

import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

from phongcalc.cli import app

runner = CliRunner()
POINT_P = "problems/q08-point-p.toml"


@pytest.mark.parametrize("kind", ["device", "fifo", "folder", "missing"])
def test_a_csv_that_is_no_regular_file_is_one_line(tmp_path, kind):
    """check --answers read /dev/zero until memory ran out and a FIFO waited for a writer."""
    path = {"device": Path("/dev/zero"), "folder": tmp_path, "missing": tmp_path / "no.csv",
            "fifo": tmp_path / "class.csv"}[kind]
    if kind == "fifo":
        os.mkfifo(path)
    words = {"device": "not a regular file", "fifo": "not a regular file",
             "folder": "is a directory", "missing": "no such file"}[kind]
    result = runner.invoke(app, ["check", POINT_P, "--answers", str(path)])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert words in result.stderr and len(result.stderr.strip().splitlines()) == 1
    assert result.stdout == ""


def test_an_answer_key_that_is_a_fifo_is_one_line(tmp_path):
    key = tmp_path / "q-key.csv"
    os.mkfifo(key)
    answers = tmp_path / "class.csv"
    answers.write_text("id,answer\ns1,1.04\n")
    result = runner.invoke(app, ["check", str(key), "--answers", str(answers)])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert "not a regular file" in result.stderr


def test_a_csv_with_a_bom_still_grades(tmp_path):
    """The BOM is skipped after the regular-file read; lecture Q8's I = (1, 1, 0) is right."""
    import json

    answers, out = tmp_path / "class.csv", tmp_path / "report.json"
    answers.write_bytes(b'\xef\xbb\xbfid,answer\ns1,"1,1,0"\ns2,"1,1,1"\n')
    result = runner.invoke(app, ["check", POINT_P, "--answers", str(answers), "--out", str(out)])
    assert result.exit_code == 1, result.output  # one wrong answer
    rows = json.loads(out.read_text())["results"]
    assert [(r["id"], r["right"]) for r in rows] == [("s1", True), ("s2", False)]


BACK_FACE = """[problem]
title = "eye behind"
[ambient]
I_a = 0.2
[material]
k_a = 0.5
k_d = 0.5
k_s = 0.5
n = 10
[geometry]
N = [0, 0, 1]
V = [0, 1, -1]
[[lights]]
I_L = 1
L = [0, 0, 1]
"""


@pytest.fixture
def back_face(tmp_path):
    """N·V = −1 < 0: the eye is behind the surface."""
    path = tmp_path / "back.toml"
    path.write_text(BACK_FACE)
    return path


@pytest.mark.parametrize("command", [["solve", "-p", "all"], ["compare"]])
def test_the_back_face_warning_in_the_precision_table_and_compare(back_face, command,
                                                                  monkeypatch):
    import phongcalc.answers.bench as bench

    real = bench.compare_modes  # every mode, timed once each (the table's times are not tested)
    monkeypatch.setattr(bench, "compare_modes", lambda p: real(p, repeats=1))
    words = "the eye is behind the surface"
    result = runner.invoke(app, [*command[:1], str(back_face), *command[1:]])
    assert result.exit_code == 0, result.output
    squeezed = "".join(result.stdout.split())  # rich wraps the table's lines, even in a path
    assert words in result.stderr and f"Warning:{back_face}" in squeezed
    result = runner.invoke(app, [*command[:1], str(back_face), *command[1:], "-f", "json"])
    import json

    data = json.loads(result.stdout)  # the JSON stays clean, the warning is a key
    warnings = (data[0] if isinstance(data, list) else data)["warnings"]
    assert len(warnings) == 1 and words in warnings[0]
    if command != ["compare"]:
        return
    front = runner.invoke(app, [*command[:1], POINT_P, *command[1:], "-f", "json"])
    data = json.loads(front.stdout)
    assert (data[0] if isinstance(data, list) else data)["warnings"] == []  # lecture Q8 faces
    assert "behind" not in front.stderr
