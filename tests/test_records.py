"""Every command answers in every format it lists: the records and their printers.

``list`` is a record (:class:`phongcalc.answers.listing.Listing`) with a printer per format; the
JSON
is read back by json, the Markdown is a table with a row per file.
"""

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import PROBLEMS
from phongcalc.cli import app

runner = CliRunner()


def list_in(fmt: str, *args: str):
    result = runner.invoke(app, ["list", *args, "--format", fmt], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    return result.stdout


def test_list_json_holds_every_problem_with_the_lecture_answers():
    data = json.loads(list_in("json"))
    by_file = {p["file"]: p for p in data["problems"]}
    assert sorted(by_file) == sorted(p.name for p in PROBLEMS)
    # Lecture Q8: I = [1, 1, 0] (0.62 + 3√2/10 clamped); Q5: a blue light on yellow is black.
    assert by_file["q08-point-p.toml"]["I"] == [1.0, 1.0, 0.0]
    assert by_file["q05-blue-light.toml"]["I"] == [0.0, 0.0, 0.0]
    assert by_file["q09-grey-world-sweep.toml"]["kind"] == "sweep"
    assert by_file["q09-grey-world-sweep.toml"]["I"] is None  # a sweep is not one colour
    for p in data["problems"]:
        if p["expected_I"] is not None and p["I"] is not None:
            assert max(abs(a - b) for a, b in zip(p["I"], p["expected_I"], strict=True)) < 0.01


def test_list_markdown_is_a_table_with_a_row_per_file():
    md = list_in("markdown").splitlines()
    rows = [line for line in md if line.startswith("| `")]
    assert len(rows) == len(PROBLEMS)
    assert all(line.count(" | ") == 4 for line in rows)


def test_list_text_shows_every_file_name_whole():
    text = list_in("text")
    for p in PROBLEMS:
        assert p.name in text


def test_list_reports_a_bad_file_in_every_format(tmp_path):
    (tmp_path / "good.toml").write_text(Path("problems/q08-point-p.toml").read_text())
    (tmp_path / "bad.toml").write_text("[problem]\ntitle = 'x'\n")
    for fmt in ("text", "markdown", "json"):
        result = runner.invoke(app, ["list", str(tmp_path), "--format", fmt])
        assert result.exit_code == 2
        assert "missing section [ambient]" in result.stderr
    data = json.loads(runner.invoke(app, ["list", str(tmp_path), "-f", "json"]).stdout)
    assert [p["file"] for p in data["problems"]] == ["bad.toml", "good.toml"]
    assert "error" in data["problems"][0] and "error" not in data["problems"][1]


@pytest.mark.parametrize("fmt", ["text", "markdown", "latex", "json"])
def test_solve_answers_in_every_format(fmt):
    result = runner.invoke(app, ["solve", "problems/q08-point-p.toml", "--format", fmt])
    assert result.exit_code == 0, result.output
    if fmt == "json":
        assert json.loads(result.stdout)[0]["I"] == [1.0, 1.0, 0.0]
    else:
        assert "3" in result.stdout and "10" in result.stdout  # 3√2/10 in its format's spelling
