"""What the exit status says: 0 an answer, 1 an answer that differs from the file's [expected]
(or a wrong homework answer), 2 bad input (``tests/test_bad_input.py``).

The answers are the lecture's: point P (question 8) I = [1, 1, 0]; the grey world's sweep
(question 9) I_unclamped = 1.295 at its mirror point.
"""

import json

import pytest
from typer.testing import CliRunner

from conftest import ROOT
from phongcalc.cli import app

runner = CliRunner()
POINT_P = "problems/q08-point-p.toml"


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def wrong_expected(tmp_path, name="wrong.toml", source=POINT_P):
    text = (ROOT / source).read_text(encoding="utf-8")
    assert "I = [1, 1, 0]" in text
    path = tmp_path / name
    path.write_text(text.replace("I = [1, 1, 0]", "I = [1, 0.9, 0]"), encoding="utf-8")
    return path


@pytest.mark.parametrize("fmt", ["text", "json", "markdown"])
def test_solve_exits_1_when_an_expected_answer_differs(tmp_path, fmt):
    """It printed '✗ differs from the expected I' and exited 0: a script over a folder of
    problems could not tell."""
    bad = wrong_expected(tmp_path)
    result = run("solve", POINT_P, bad, "-f", fmt)
    assert result.exit_code == 1, result.stderr
    assert result.stderr == ""  # the answer is shown, as always; nothing is wrong with the input
    if fmt == "json":
        assert [o["matches_expected"] for o in json.loads(result.stdout)] == [True, False]
    elif fmt == "text":
        assert "✗ differs from the expected I" in result.stdout
    assert run("solve", POINT_P, "-f", fmt).exit_code == 0


@pytest.mark.parametrize(
    "source, old, new",
    [
        ("problems/q09-grey-world-sweep.toml", "I_unclamped = [1.295, 1.295, 1.295]",
         "I_unclamped = [1.2, 1.295, 1.295]"),
    ],
)
def test_a_sweeps_differing_expected_answer_exits_1_too(tmp_path, source, old, new):
    text = (ROOT / source).read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "s.toml"
    path.write_text(text.replace(old, new), encoding="utf-8")
    result = run("solve", path)
    assert result.exit_code == 1 and "✗ differs from the expected I_unclamped" in result.stdout
    assert run("solve", source).exit_code == 0


def test_the_commands_give_the_lectures_answer_and_exit_0():
    result = run("solve", POINT_P, "-f", "json", "-p", "float64")
    assert json.loads(result.stdout)[0]["I"] == [1, 1, 0]
    assert run("check", POINT_P, "--answer", "1,1,0").exit_code == 0
    assert run("compare", POINT_P).exit_code == 0
    assert run("shader", POINT_P).exit_code == 0


def test_bare_phongcalc_prints_its_help_not_a_one_line_error():
    """Was the whole help squeezed onto one stderr line, exit 2."""
    result = runner.invoke(app, [], prog_name="phongcalc")
    assert result.exit_code == 0
    assert result.stdout.startswith("Usage: phongcalc") and "solve" in result.stdout
    assert result.stderr == ""
