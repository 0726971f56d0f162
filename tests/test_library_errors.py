"""Errors from Python name the problem and the fix in the library's terms, never a flag; the
command line says the same error with its flag, byte for byte as it always has (issue 22,
item 5). The source-wide check is ``tests/test_library_boundaries.py``; the CLI's messages for
every bad input are held by ``tests/test_bad_input.py`` and ``tests/test_output_safety.py``.
"""

import re

import pytest
from typer.testing import CliRunner

import phongcalc
from conftest import ROOT
from phongcalc import errors
from phongcalc.api import load
from phongcalc.cli import app
from phongcalc.cli.base import FLAGS, said
from phongcalc.errors import PhongError, PrecisionError, ProblemError, Setting, SettingError
from phongcalc.model.arith import PRECISION_CHOICES
from phongcalc.output import OutputError, Outputs

POINT_P = ROOT / "problems" / "q08-point-p.toml"
FLAG = re.compile(r"(?<![\w-])--[a-z][\w-]*")
# ‖N‖² has 1202 digits: beyond sympy in reasonable time (tests/test_stability.py's hard case).
BEYOND_SYMPY = """[problem]
title = "1e300 beside 1e-300 in one vector"
[ambient]
I_a = [0.2, 0.2, 0.2]
[material]
k_a = [0.6, 0.6, 0]
k_d = [0.6, 0.6, 0]
k_s = [0.5, 0.5, 0]
n = 50
[[lights]]
I_L = [1, 1, 1]
L = [-1e-300, 1e-300, 0]
[geometry]
N = [-1e300, 1e-300, 1e300]
V = [1e-300, 0, 1]
"""


@pytest.fixture
def beyond_sympy(tmp_path):
    path = tmp_path / "beyond.toml"
    path.write_text(BEYOND_SYMPY, encoding="utf-8")
    return path

runner = CliRunner()


def stderr_line(*args) -> str:
    result = runner.invoke(app, [str(a) for a in args])
    assert result.exit_code == 2, result.output
    return " ".join(result.stderr.split())


@pytest.mark.parametrize("precision, message", [
    ("mp:abc", 'precision "mp:abc" needs a digit count from 5 to 10000; write mp:DIGITS, e.g. '
               "mp:50."),
    ("mp:DIGITS", 'precision "mp:DIGITS" needs a digit count from 5 to 10000; write mp:DIGITS, '
                  "e.g. mp:50."),
    ("float128", 'precision "float128" is not supported; choose one of exact, mp:DIGITS, '
                 "float64, float32, float16."),
    ("all", 'precision "all" is not supported; choose one of exact, mp:DIGITS, float64, '
            "float32, float16."),  # solve --precision all is the command line's table
])
def test_solve_with_an_unknown_precision_names_the_setting_not_the_flag(precision, message):
    with pytest.raises(SettingError) as caught:
        phongcalc.solve(str(POINT_P), precision=precision)
    assert str(caught.value) == message
    assert isinstance(caught.value, ValueError)  # a bad argument, as Python has it
    assert not FLAG.search(str(caught.value))


@pytest.mark.parametrize("precision, line", [
    ("mp:abc", '--precision "mp:abc" needs a digit count from 5 to 10000; write mp:DIGITS, e.g. '
               "mp:50."),
    ("float128", '--precision "float128" is not supported; choose one of exact, mp:DIGITS, '
                 "float64, float32, float16, all."),
    # Was a KeyError's traceback: "mp:DIGITS" is the list's placeholder, not a backend.
    ("mp:DIGITS", '--precision "mp:DIGITS" needs a digit count from 5 to 10000; write '
                  "mp:DIGITS, e.g. mp:50."),
])
def test_the_command_line_says_the_same_error_with_its_flag(precision, line):
    assert stderr_line("solve", POINT_P, "--precision", precision) == line


def test_exact_out_of_reach_says_choose_the_precision(beyond_sympy):
    from phongcalc.model.engine import shade

    problem = load(beyond_sympy)
    with pytest.raises(PrecisionError) as caught:
        shade(problem, "exact")
    text = str(caught.value)
    assert text.endswith("is beyond sympy in reasonable time; choose the precision mp:50 or "
                         "float64.")
    assert not FLAG.search(text)
    assert said(caught.value) == text.replace("the precision", "--precision")


def test_exact_out_of_reach_on_the_command_line_names_the_flag(beyond_sympy):
    line = stderr_line("solve", beyond_sympy, "--precision", "all")
    assert line == ("exact: the square root of a 1202-digit number (more than 300) is beyond "
                    "sympy in reasonable time; choose --precision mp:50 or float64.")


def test_an_existing_file_says_force_true_and_the_command_line_force(tmp_path):
    target = tmp_path / "out.md"
    target.write_text("mine", encoding="utf-8")
    with pytest.raises(OutputError) as caught:
        Outputs().write_text(target, "new")
    assert str(caught.value) == (f"{target}: exists; phongcalc does not replace files: give "
                                 "force=True to replace it, or choose another name.")
    assert said(caught.value) == (f"{target}: exists; phongcalc does not replace files: give "
                                  "--force to replace it, or choose another name.")
    assert stderr_line("solve", POINT_P, "-f", "markdown", "--out", target) == said(caught.value)
    assert target.read_text(encoding="utf-8") == "mine"


def test_check_with_nothing_to_check_says_an_answer():
    from phongcalc.homework.check import check_answers

    problem = load(POINT_P)
    with pytest.raises(ProblemError) as caught:
        check_answers(problem, "q08", {}, {})
    assert str(caught.value) == ("check: nothing to check; give an answer r,g,b (or an "
                                 "intermediate value).")
    assert stderr_line("check", POINT_P) == ("check: nothing to check; give --answer r,g,b (or "
                                             "an intermediate value).")
    with pytest.raises(ProblemError, match=r'^answer: "1,1" is not an answer'):
        check_answers(problem, "q08", {}, {}, "1,1")
    assert stderr_line("check", POINT_P, "--answer", "1,1").startswith('--answer: "1,1" is not')


def test_every_setting_the_library_names_has_the_command_lines_words():
    """A setting the CLI had no flag for would reach a user in the library's words."""
    settings = [v for v in vars(errors).values() if isinstance(v, Setting)]
    assert {s.name for s in settings} <= set(FLAGS)
    assert PRECISION_CHOICES.name not in FLAGS  # solve's and eval's list adds "all" (cli/solve)


def test_a_renamed_error_keeps_its_type_and_settings():
    error = OutputError("/tmp/.x.png: exists; give ", errors.FORCE, " to replace it.")
    renamed = error.renamed("/tmp/.x.png", "x.png")
    assert type(renamed) is OutputError
    assert str(renamed) == "x.png: exists; give force=True to replace it."
    assert said(renamed) == "x.png: exists; give --force to replace it."


def test_an_error_without_settings_reads_the_same_everywhere():
    error = PhongError("plain: nothing to word.")
    assert str(error) == said(error) == "plain: nothing to word."
    assert error.args == ("plain: nothing to word.",)


def test_a_failure_in_solves_json_says_the_flag(monkeypatch):
    """solve's record of a file that failed holds the command line's words, as its stderr."""
    import json

    import phongcalc.api

    def out_of_reach(problem, precision):
        raise PrecisionError("exact: out of reach", instead="mp:50 or float64")

    monkeypatch.setattr(phongcalc.api, "solve_problem", out_of_reach)
    result = runner.invoke(app, ["solve", str(POINT_P), "--format", "json"])
    assert result.exit_code == 2
    line = f"{POINT_P}: exact: out of reach; choose --precision mp:50 or float64."
    assert json.loads(result.stdout)[0]["error"] == line
    assert result.stderr.strip() == line
