"""Values typed on the command line read as written: answers, tolerances and eval's lists.

What a typed answer stands for (docs/grading.md): a number is right within half a unit in its
last digit, a whole number as if given to one decimal, and the mistakes catalogue names only
mistakes within that rounding. The scene is the lecture's point P (question 8): I = [1, 1, 0],
I_unclamped = 0.12 + 0.6/√2 + 0.5 = 1.04426… (the notes round N̂·L̂ to 0.7, so their 1.04 is
rounded); the mistakes' values come from phongcalc.homework.mistakes on point P.
Malformed typed values are bad input: ``tests/test_bad_input.py``.
"""

import json

import pytest
from typer.testing import CliRunner

from phongcalc.cli import app

runner = CliRunner()
POINT_P = "problems/q08-point-p.toml"


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_a_tolerance_is_still_applied():
    """I_unclamped = 0.12 + 0.6/√2 + 0.5 = 1.04426…: 1.04 is off by 0.0043."""
    args = ["check", POINT_P, "--answer", "1.04", "--unclamped"]
    assert run(*args, "--tolerance", "0.004").exit_code == 1
    assert run(*args, "--tolerance", "0.0045").exit_code == 0


def test_a_big_tolerance_is_valid_as_typed():
    """1E+2 is a valid tolerance, only big: the answer is right, as typed."""
    result = run("check", POINT_P, "--answer", "0,0,1", "--tolerance", "1E+2")
    assert result.exit_code == 0, result.stderr


@pytest.mark.parametrize("text", ["1,1,0", "1 1 0", "[1, 1, 0]", "1; 1; 0", "(1,1,0)"])
def test_the_written_forms_of_a_list_still_read(text):
    assert run("check", POINT_P, "--answer", text).exit_code == 0


def test_a_huge_answer_that_is_zero_is_no_traceback():
    """0e400 is 0 (a wrong answer); the stated rounding was 10.0 ** 400, an OverflowError."""
    result = run("check", POINT_P, "--answer", "0e400")
    assert result.exit_code in (1, 2)
    assert result.exception is None or isinstance(result.exception, SystemExit)


def test_a_whole_number_answer_is_not_explained_by_a_mistake_a_tenth_away():
    """'--answer 0' was explained by L_reversed, whose I is [0.12, 0.12, 0]: 0 counted as ±0.5."""
    result = run("check", POINT_P, "--answer", "0", "--format", "json")
    assert result.exit_code == 1
    assert json.loads(result.stdout)["mistakes"] == []


# The stated rounding of docs/grading.md, written out: half a unit in the last digit, a whole
# number as one decimal.
ROUNDING = {"0": 0.05, "1": 0.05, "0.1": 0.05, "0.5": 0.05, "0.54": 0.005, "0.6": 0.05,
            "0.9": 0.05, "0.92": 0.005, "0.12": 0.005, "1.0": 0.05, "0.544": 0.0005,
            "0.545": 0.0005}


def test_the_catalogue_matches_within_the_stated_rounding():
    """Each mistake named is one whose I (phongcalc.homework.mistakes, point P) lies within the
    stated rounding of the answer in every channel, is off the right I, and explains at least
    half of the error; every such mistake is named."""
    from phongcalc.homework.check import Grader, given, parse_numbers
    from phongcalc.homework.mistakes import CATALOGUE, evaluate
    from phongcalc.input.toml import load_problem

    problem = load_problem(POINT_P)
    evaluated = evaluate(problem, CATALOGUE)
    grader = Grader(problem, evaluated=evaluated, precision="mp:50")
    right = (1.0, 1.0, 0.0)
    named = {}
    for text, half in ROUNDING.items():
        g = given("I", text)
        assert g.tolerance == pytest.approx(half) and parse_numbers(text, "")[1] == g.tolerance
        a = (float(text), float(text), 0.0)  # one number: every lit channel (b is dark)
        want = set()
        for mistake, derivation in evaluated:
            got = tuple(float(x) for x in derivation.value("I").decimal)
            near = max(abs(x - y) for x, y in zip(got, a, strict=True)) <= half + 1e-12
            off = max(abs(x - y) for x, y in zip(got, right, strict=True)) > half
            explains = max(abs(x - y) for x, y in zip(got, a, strict=True)) <= max(
                abs(x - y) for x, y in zip(right, a, strict=True)) / 2
            if near and off and explains:
                want.add(mistake.name)
        report = grader.report([g])
        named[text] = {m.name for m in report.mistakes}
        assert named[text] == want, text
    assert "L_reversed" not in named["0"] and "L_reversed" in named["0.1"]  # I = 0.12
    assert "V_reversed" in named["0.5"] and "V_reversed" not in named["0.6"]  # I = 0.5443
    assert "V_reversed" in named["0.544"] and "V_reversed" not in named["0.545"]  # 0.54426


EVAL = ["eval", "--I-a", "0.2", "--k-a", "1", "--k-d", "0.6", "--k-s", "0.4", "--n", "10"]


def test_eval_still_reads_spaced_lists():
    """'1, 2, 3' is the list it always was; N = (0, 0, 1e2) is N̂ = (0, 0, 1)."""
    a = run(*EVAL, "--N", "0, 0, 1e2", "--V", "0,0,1", "--light", "I_L=1 L=0,0,1", "-f", "json")
    b = run(*EVAL, "--N", "0,0,1", "--V", "0,0,1", "--light", "I_L=1 L=0,0,1", "-f", "json")
    assert a.exit_code == b.exit_code == 0
    assert json.loads(a.stdout)[0]["I"] == json.loads(b.stdout)[0]["I"]
