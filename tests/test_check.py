"""Homework checking: right and wrong answers, the first wrong step, the mistake that explains it.

Three groups, as elsewhere: the catalogue recognised on point P and on a scene made so that every
mistake changes the answer; the public worked examples, rebuilt as scenes that give their
numbers; batch grading with malformed rows, through the CLI.
"""

import csv
import io
import json
from fractions import Fraction
from pathlib import Path

import pytest
from typer.testing import CliRunner

import oracle
from phongcalc.cli import app
from phongcalc.homework.check import check, given, read_answers, reference_derivation
from phongcalc.homework.mistakes import CATALOGUE, evaluate
from phongcalc.input.toml import load_problem
from test_bad_input import finished, refused

runner = CliRunner()
POINT_P = "problems/q08-point-p.toml"
TWO_LIGHTS = "problems/hw-two-lights.toml"


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def scene(tmp_path, name, text):
    path = tmp_path / f"{name}.toml"
    path.write_text(text, encoding="utf-8")
    return path


def changed(d, ref, key):
    got, right = d.value(key).decimal, ref.value(key).decimal
    return max(abs(a - b) for a, b in zip(got, right, strict=True)) > 0.002


def recognised(path):
    """{mistake: recognised?} for the mistakes that change I or I_unclamped of ``path``.

    The student's answer is the mistake's own number to 6 significant digits, checked with
    tolerance 0.001.
    """
    p = load_problem(path)
    ref, evaluated = reference_derivation(p), evaluate(p)
    out = {}
    for mistake, d in evaluated:
        for key in ("I_unclamped", "I"):
            if not changed(d, ref, key):
                continue
            text = ",".join(f"{x:.6g}" for x in d.value(key).decimal)
            report = check(p, [given(key, text, 0.001)], ref, evaluated)
            assert not report.ok
            out[mistake.name] = out.get(mistake.name, False) or mistake.name in {
                m.name for m in report.mistakes
            }
    return out


# The catalogue ------------------------------------------------------------------------------
# Mistakes of eye space and of a triangle's modes: they cannot happen at a plain point.
PIPELINE = {"normal_by_model_view", "world_space", "normal_not_renormalised", "gouraud_for_phong",
            "phong_for_gouraud", "flat_for_phong", "flat_for_gouraud", "phong_for_flat",
            "gouraud_for_flat"}


def test_every_mistake_that_changes_point_p_is_recognised():
    found = recognised(POINT_P)
    assert all(found.values()), found
    # Point P cannot show these: L and V lie along an axis (so the largest component is the
    # length), both dot products are positive, R̂·V̂ = 1 = N̂·Ĥ, and no term exceeds 1.
    unchanged = {m.name for m in CATALOGUE} - set(found) - PIPELINE
    assert unchanged == {
        "wrong_length_L", "wrong_length_V", "no_max0", "gate_toggled", "model_swapped",
        "exponent_dropped", "clamp_terms", "N_dot_L_rounded_2",
    }


def test_every_mistake_changes_and_is_recognised_on_the_two_light_scene():
    found = recognised(TWO_LIGHTS)
    assert set(found) == {m.name for m in CATALOGUE} - PIPELINE
    assert all(found.values()), found


def test_two_light_scene_answer_is_right_in_mpmath():
    """Independent of the engine (the shared oracle, 30 digits): 0.1 + 2·0.7·N̂·L̂₁ +
    2·0.5·(R̂₁·V̂)⁴, light 2 behind the surface."""
    I = oracle.shade(TWO_LIGHTS, digits=30).I_unclamped[0]
    ref = reference_derivation(load_problem(TWO_LIGHTS))
    assert ref.value("I_unclamped").decimal[0] == pytest.approx(float(I), abs=1e-12)


def test_the_lectures_rounding_is_named_when_the_tolerance_is_tight():
    """Lecture Q8 rounds N̂·L̂ = 1/√2 to 0.7 and gets 1.04; exactly 1.0443."""
    result = run("check", POINT_P, "--N-dot-L", "0.7", "--answer", "1.04", "--unclamped",
                 "--tolerance", "0.001")
    assert result.exit_code == 1
    assert "First wrong step: N̂·L̂" in result.output
    assert "N_dot_L_rounded" in result.output
    # Within the file's own tolerance (0.005) the lecture's 1.04 is right.
    assert run("check", POINT_P, "--answer", "1.04", "--unclamped").exit_code == 0


# Diagnosis by consistency across the steps given ---------------------------------------------
def reversed_L_numbers() -> tuple[str, str, str]:
    """N̂·L̂ and R̂·V̂ of light 1 and I (unclamped) of the two-light scene with every L reversed,
    from the oracle (4 decimals, as a student writes them): light 1 then lies behind the
    surface (its terms gated), light 2 in front of it."""
    from dataclasses import replace

    truth = oracle.scene(TWO_LIGHTS)
    lamps = tuple(replace(lamp, L=tuple(-x for x in lamp.L)) for lamp in truth.lights)
    values = oracle.shade(replace(truth, lights=lamps))
    light = values.lights[0]
    return tuple(f"{float(x):.4f}"
                 for x in (light["N_dot_L"], light["R_dot_V"], values.I_unclamped[0]))


def test_a_reversed_L_carried_through_every_step_is_named_L_reversed():
    """A reversed L explains both signs and the sum; the gate drops light 1's highlight, but the
    student's R̂·V̂ of it is the reversed L's (R̂ reverses with L̂)."""
    N_dot_L, R_dot_V, I = reversed_L_numbers()
    assert (N_dot_L, R_dot_V, I) == ("-0.9272", "-0.5141", "0.4591")
    result = run("check", TWO_LIGHTS, f"--N-dot-L={N_dot_L}", f"--R-dot-V={R_dot_V}",
                 "--answer", I, "--unclamped")
    assert result.exit_code == 1
    assert "First wrong step: N̂·L̂" in result.output
    assert "L_reversed" in result.output and "slip" not in result.output
    p = load_problem(TWO_LIGHTS)
    report = check(p, [given("N_dot_L", N_dot_L), given("R_dot_V", R_dot_V),
                       given("I_unclamped", I)])
    assert [m.name for m in report.mistakes] == ["L_reversed"]


def test_a_mistake_giving_most_of_the_numbers_comes_before_a_slip():
    """The same reversed L, then a slip of 0.01 in the sum: L_reversed gives two of the three
    numbers; the slip is in I (unclamped)."""
    N_dot_L, R_dot_V, I = reversed_L_numbers()
    slipped = f"{float(I) + 0.01:.4f}"
    result = run("check", TWO_LIGHTS, f"--N-dot-L={N_dot_L}", f"--R-dot-V={R_dot_V}",
                 "--answer", slipped, "--unclamped")
    assert result.exit_code == 1
    out = " ".join(result.output.split())
    assert "L_reversed gives your N̂·L̂, R̂·V̂ (2 of your 3 numbers), not your I (unclamped)" in out
    assert "look for a slip in I (unclamped)" in out
    obj = json.loads(run("check", TWO_LIGHTS, f"--N-dot-L={N_dot_L}", f"--R-dot-V={R_dot_V}",
                         "--answer", slipped, "--unclamped", "--format", "json").output)
    assert obj["mistakes"] == []
    [partial] = obj["partial_mistakes"]
    assert (partial["name"], partial["misses"]) == ("L_reversed", ["I (unclamped)"])


ROUNDED_VARIANT = """\
[problem]
title = "One light along the normal: I = [0.42, 1, 0.03]"
[ambient]
I_a = 0.2
[material]
k_a = [0.5, 0.5, 0.1]
k_d = [0.3, 0.9, 0.01]
k_s = [0.02, 0.5, 0]
n = 1
[[lights]]
I_L = 1
L = [0, 0, 1]
[geometry]
N = [0, 0, 1]
V = [0, 0, 1]
[expected]
I = [0.42, 1, 0.03]
tolerance = 0.005
"""


def test_an_answer_right_to_the_digits_given_is_named_rounded_not_a_mistake(tmp_path):
    """hw-two-lights: I (unclamped) = 1.4679 (the oracle), 1.47 to 2 decimals where the file
    asks ±0.001; a variant's I = [0.42, 1, 0.03] (exactly: 0.1 + 0.3 + 0.02, clamped 1.5,
    0.02 + 0.01) written to 1 decimal where it asks ±0.005. Named as rounding, with the
    decimals it needs; no mistake the student may not have made (N̂·L̂ rounded, say)."""
    I = oracle.shade(TWO_LIGHTS).I_unclamped[0]
    assert oracle.mp.nstr(I, 3) == "1.47" and abs(I - oracle.mp.mpf("1.47")) > 0.001
    result = run("check", TWO_LIGHTS, "--answer", "1.47", "--unclamped")
    assert result.exit_code == 1
    out = " ".join(result.output.split())
    assert "I_unclamped_rounded" in out and "rounded to 2 decimals" in out
    assert "(±0.001) asks for 3 decimals" in out
    assert "N_dot_L_rounded" not in out and "slip" not in out
    path = scene(tmp_path, "variant", ROUNDED_VARIANT)
    truth = [float(x) for x in oracle.shade(path).I]
    assert truth == pytest.approx([0.42, 1.0, 0.03], abs=1e-15)
    result = run("check", path, "--answer", "0.4,1.0,0.0")
    assert result.exit_code == 1
    out = " ".join(result.output.split())
    assert "I_rounded" in out and "rounded to 1 decimal:" in out and "asks for 2 decimals" in out
    assert [m.name for m in check(load_problem(path), [given("I", "0.4,1.0,0.0", 0.005)])
            .mistakes] == ["I_rounded"]
    assert run("check", path, "--answer", "0.42,1.0,0.03").exit_code == 0


def test_every_verdict_shows_the_tolerance_it_used():
    """The file's [expected] tolerance (point P: 0.005), one asked for, or the digits given."""
    out = run("check", POINT_P, "--answer", "1.04", "--unclamped").output
    assert "±0.005" in out and "Tolerance ±0.005: the problem's [expected] tolerance." in out
    out = run("check", POINT_P, "--answer", "1.04", "--unclamped", "--tolerance", "0.01").output
    assert "Tolerance ±0.01: as asked." in out
    obj = json.loads(run("check", TWO_LIGHTS, "--answer", "1.468", "--unclamped", "--format",
                         "json").output)
    assert obj["tolerance_from"] == "expected"
    assert [a["tolerance"] for a in obj["answers"]] == [0.001]


# The CLI for one student --------------------------------------------------------------------
def test_right_answer_exits_0_and_shows_the_right_value():
    result = run("check", POINT_P, "--answer", "1,1,0")
    assert result.exit_code == 0, result.output
    assert "Right." in result.output and "[1, 1, 0]" in result.output
    assert "Traceback" not in result.output


def test_one_number_answers_every_lit_channel():
    """Point P's material absorbs blue: "1" means [1, 1, 0] there."""
    assert run("check", POINT_P, "--answer", "1").exit_code == 0
    assert run("check", POINT_P, "--answer", "1,1,1").exit_code == 1


def test_wrong_answer_exits_1_and_names_the_mistakes():
    result = run("check", POINT_P, "--answer", "0.5443", "--unclamped")
    assert result.exit_code == 1
    out = result.output
    assert "✗" in out and "1.044" in out
    for name in ("V_reversed", "R_negated", "exponent_on_k_s"):
        assert name in out


def test_first_wrong_step_is_the_earliest_in_the_derivation():
    result = run("check", POINT_P, "--answer", "0.5443", "--unclamped", "--R-hat", "0,0,-1",
                 "--N-hat", "-0.7071,0,0.7071")
    assert result.exit_code == 1
    assert "First wrong step: R̂ (Reflect L̂ about N̂)" in result.output
    assert "R_negated" in result.output and "V_reversed" not in result.output


def test_a_step_the_derivation_skips_is_not_checked():
    """Light 2 of the two-light scene is gated: its R̂ is never computed."""
    p = load_problem(TWO_LIGHTS)
    report = check(p, [given("R_hat", "0,0,1", 0.001, light=1)])
    [v] = report.verdicts
    assert v.right is None and "gate" in v.why_missing and not v.ok


# The public examples ------------------------------------------------------------------------
UNNORMALIZED = """\
[problem]
title = "Unnormalized vectors: 23 where 3.716 is right"
[ambient]
I_a = 0.9
[material]
k_a = 0.7
k_d = 0.7
k_s = 0.7
n = 1
[[lights]]
I_L = 4
L = [2, -2, 2]
[geometry]
N = [-1, -3, 2]
V = [-3, 2, -1]
"""


def test_public_example_unnormalized_vectors_23_for_3_716(tmp_path):
    """Rebuilt scene: exactly 0.63 + 10√42/21 ≈ 3.716; with N, L, V unnormalized 23.03."""
    path = scene(tmp_path, "unnormalized", UNNORMALIZED)
    ref = reference_derivation(load_problem(path))
    assert ref.value("I_unclamped").decimal[0] == pytest.approx(
        float(oracle.mp.mpf("0.63") + 10 * oracle.mp.sqrt(42) / 21), abs=1e-12
    )
    result = run("check", path, "--answer", "23", "--unclamped")
    assert result.exit_code == 1
    assert "3.716" in result.output and "unnormalized_all" in result.output
    assert run("check", path, "--answer", "3.716", "--unclamped").exit_code == 0


NORMAL_045 = """\
[problem]
title = "N = <0, 4, 5>"
[ambient]
I_a = 0.2
[material]
k_a = 0.5
k_d = 0.8
k_s = 0.5
n = 2
[[lights]]
I_L = 1
L = [0, 0, 1]
[geometry]
N = [0, 4, 5]
V = [0, 0, 1]
"""


def test_public_example_0_4_5_normalized_as_0_06_08(tmp_path):
    """⟨0, 0.6, 0.8⟩ is a unit vector, but ⟨0, 3, 4⟩/5: N̂ = ⟨0, 4, 5⟩/√41 ≈ ⟨0, 0.6247, 0.7809⟩.

    The student's answer follows from their N̂ (N̂·L̂ = 0.8, R̂ = ⟨0, 0.96, 0.28⟩, R̂·V̂ = 0.28):
    0.1 + 0.8·0.8 + 0.5·0.28² = 0.7792.
    """
    path = scene(tmp_path, "n045", NORMAL_045)
    args = ["check", path, "--N-hat", "0,0.6,0.8", "--answer", "0.7792", "--unclamped"]
    result = run(*args, "--tolerance", "0.005")
    assert result.exit_code == 1
    out = result.output
    assert "First wrong step: N̂" in out
    assert "own_N_hat" in out and "not parallel" in out and "0.6247" in out
    # Read to the one decimal given, ⟨0, 0.6, 0.8⟩ is N̂ rounded; the sum still shows it.
    out = run(*args).output
    assert "First wrong step: I (unclamped)" in out
    assert "own_N_hat" in out and "keep more digits" in out
    # Dividing by the largest component, 5, instead of √41 gives ⟨0, 0.8, 1⟩.
    p = load_problem(path)
    wrong = [d for m, d in evaluate(p) if m.name == "wrong_length_N"][0]
    assert wrong.value("N_hat").decimal == pytest.approx((0, 0.8, 1))
    answer = ",".join(f"{x:.6g}" for x in wrong.value("I_unclamped").decimal)
    report = check(p, [given("N_hat", "0,0.8,1"), given("I_unclamped", answer)])
    names = [m.name for m in report.mistakes]
    assert "wrong_length_N" in names and "own_N_hat" in names
    own = [m for m in report.mistakes if m.name == "own_N_hat"][0]
    assert "length 1.281" in own.explanation and "divided by 5" in own.explanation


SLIP = """\
[problem]
title = "A slip in a sum"
[ambient]
I_a = 0.3
[material]
k_a = 0.5
k_d = 0.4
k_s = 0.4
n = 2
[[lights]]
I_L = 1
L = [0, 3, 4]
[geometry]
N = [0, 0, 1]
V = [0, 0, 1]
"""


def test_public_example_a_slip_in_a_sum_matches_no_mistake(tmp_path):
    """0.15 + 0.4·0.8 + 0.4·0.8² = 0.726 exactly; 0.663 is a slip that no mistake gives."""
    path = scene(tmp_path, "slip", SLIP)
    ref = reference_derivation(load_problem(path))
    assert ref.value("I").exact == "[363/500, 363/500, 363/500]"  # 0.726
    result = run("check", path, "--answer", "0.663")
    assert result.exit_code == 1
    assert "None of phongcalc's catalogued mistakes gives your numbers" in result.output
    assert "0.726" in result.output


EVEN_EXPONENT = """\
[problem]
title = "max(0, ·) dropped with an even exponent"
[ambient]
I_a = 0.2
[material]
k_a = 0.5
k_d = 0.5
k_s = 0.5
n = 2
[[lights]]
I_L = 1
L = [0, 3, 4]
[geometry]
N = [0, 0, 1]
V = [0, 24, 7]
"""


def test_public_example_dropped_max0_even_exponent_makes_a_highlight(tmp_path):
    """R̂ = ⟨0, −0.6, 0.8⟩, V̂ = ⟨0, 0.96, 0.28⟩: R̂·V̂ = −0.352 < 0, so no highlight: I = 0.5.

    Without max(0, ·), (−0.352)² = 0.123904 makes one: 0.5 + 0.5·0.123904 = 0.561952.
    """
    path = scene(tmp_path, "even", EVEN_EXPONENT)
    p = load_problem(path)
    ref = reference_derivation(p)
    assert ref.value("R_dot_V", light=0).exact == "-44/125"
    assert ref.value("I").decimal == pytest.approx((0.5,) * 3)
    report = check(p, [given("R_dot_V", "-0.352"), given("I", "0.562")])
    assert not report.ok and report.first_wrong.given.key == "I"
    assert [m.name for m in report.mistakes] == ["no_max0"]


# Batch grading ------------------------------------------------------------------------------
CLASS = """\
id,answer
ana,"1.0443,1.0443,0"
ben,0.5443
cho,1.04 1.04 0
dan,0.12
eve,abc
,1.04
fay,1,2
gus,0.9243
hal,0.5443;0.5443;0
"""


def test_batch_grading_reports_malformed_rows_and_grades_the_rest(tmp_path):
    answers = tmp_path / "answers.csv"
    answers.write_text(CLASS, encoding="utf-8")
    out = tmp_path / "report.json"
    result = run("check", POINT_P, "--answers", answers, "--unclamped", "--out", out)
    assert result.exit_code == 1  # malformed rows
    text = result.output
    assert "2 of 6 right" in text
    assert "answers.csv:6:" in text and "answers.csv:7: the student id is empty" in text
    assert "answers.csv:8:" in text
    report = json.loads(out.read_text(encoding="utf-8"))
    by_id = {r["id"]: r for r in report["results"]}
    assert set(by_id) == {"ana", "ben", "cho", "dan", "gus", "hal"}
    assert by_id["ana"]["right"] and by_id["cho"]["right"]
    assert "R_negated" in [m["name"] for m in by_id["ben"]["mistakes"]]
    assert "ambient_dropped" in [m["name"] for m in by_id["gus"]["mistakes"]]
    summary = report["summary"]
    assert summary["right"] == 2 and summary["students"] == 6
    assert summary["mistakes"]["R_negated"] == 2
    assert [m["line"] for m in summary["malformed"]] == [6, 7, 8]


def test_batch_csv_report_and_headerless_rows(tmp_path):
    answers = tmp_path / "a.csv"
    answers.write_text("s1,1,1,0\ns2,0.8\n", encoding="utf-8")
    out = tmp_path / "r.csv"
    result = run("check", POINT_P, "--answers", answers, "--out", out)
    assert result.exit_code == 1, result.output  # s2 is wrong: 1, as docs/grading.md says
    rows = list(csv.DictReader(io.StringIO(out.read_text(encoding="utf-8"))))
    assert [(r["id"], r["right"]) for r in rows] == [("s1", "yes"), ("s2", "no")]


def test_header_columns_may_hold_intermediate_steps():
    rows, errors = read_answers(
        "a.csv", 'id,N_dot_L,answer\ns1,0.7071,"1,1,0"\ns2,0.5,1\n', "I", 0.005
    )
    assert not errors
    p = load_problem(POINT_P)
    report = check(p, list(rows[1].givens))
    assert report.first_wrong.given.key == "N_dot_L"
    bad, errors = read_answers("a.csv", "id,foo\ns1,1\n")
    assert errors[0][1].startswith('a.csv:1: unknown column "foo"')


def test_given_values_keep_their_stated_rounding():
    g = given("I", "23")  # a whole number counts as given to one decimal (docs/grading.md)
    assert g.tolerance == 0.05 and g.rounding == (0.05,)
    assert given("N_dot_L", "0.7").tolerance == pytest.approx(0.05)
    assert Fraction(str(given("N_hat", "0,0.6,0.8").value[2])) == Fraction(4, 5)


def test_installed_console_script_checks_and_exits_1_when_wrong():
    import shutil
    import subprocess

    from conftest import ROOT

    exe = shutil.which("phongcalc", path=str(ROOT / ".venv" / "bin")) or shutil.which("phongcalc")
    if exe is None:
        pytest.skip("the phongcalc console script is not installed")
    proc = subprocess.run([exe, "check", POINT_P, "--answer", "0.12"], capture_output=True,
                          text=True, cwd=ROOT, check=False)
    assert proc.returncode == 1, proc.stderr
    assert "L_reversed" in proc.stdout and proc.stderr == ""
    proc = subprocess.run([exe, "check", POINT_P, "--answer", "1", "--light", "2"],
                          capture_output=True, text=True, cwd=ROOT, check=False)
    refused(finished(proc), "has 1 light(s)")


def test_one_row_report_is_the_array_report():
    """Grader.report (one row, plain floats: check --answer loads no numpy) decides as
    Grader.reports (rows as numpy arrays), on every mistake's answers, right answers and
    multi-step rows of point P and the two-light scene."""
    from phongcalc.homework.check import Grader

    for path in (POINT_P, TWO_LIGHTS):
        p = load_problem(path)
        ref, evaluated = reference_derivation(p), evaluate(p)
        grader = Grader(p, ref, evaluated)
        rows = []
        for d in [ref] + [d for _, d in evaluated]:
            for key in ("I_unclamped", "I", "N_hat", "N_dot_L"):
                light = 0 if key == "N_dot_L" else None
                value = d.value(key, light)
                if value is None:
                    continue
                numbers = value.decimal if isinstance(value.decimal, tuple) else (value.decimal,)
                for digits in (2, 6):
                    text = ",".join(f"{x:.{digits}g}" for x in numbers)
                    rows.append([given(key, text, 0.001, light=light)])
            rows.append(rows[-1] + rows[-3])  # two steps in one row
        assert len(rows) > 40
        for row in rows:
            assert grader.report(row) == grader.reports([row])[0], row


# The records and their printers ------------------------------------------------------------------
HOMEWORK_MODULES = (
    "homework/answers.py", "homework/check.py", "homework/diagnose.py", "homework/generate.py",
    "homework/grade.py", "homework/mistakes.py", "homework/pleasant.py",
    "homework/problem_file.py", "homework/sheets.py", "homework/spreadsheet.py",
    "cli/check.py", "cli/generate.py", "printers/homework.py", "printers/grading.py",
)


def number_formats(path):
    """Every format specification for a number in a module of the package (see formats_in)."""
    from pathlib import Path

    return formats_in((Path(__file__).resolve().parents[1] / "src" / "phongcalc" / path)
                      .read_text("utf-8"))


def formats_in(source: str) -> list[str]:
    """An f-string's ``{x:.4g}``, a call ``format(x, ".4f")``, ``"%.2f" % x``, an ``ljust``."""
    import ast
    import re

    def is_format(node) -> bool:
        if isinstance(node, ast.FormattedValue):
            return node.format_spec is not None
        if isinstance(node, ast.Call):
            name = getattr(node.func, "id", "") or getattr(node.func, "attr", "")
            return name in ("format", "ljust", "rjust")
        return (
            isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mod)
            and isinstance(node.left, ast.Constant) and isinstance(node.left.value, str)
            and re.search(r"%[-+ 0#]*\d*(\.\d+)?[dfgeis]", node.left.value) is not None
        )

    found = [ast.unparse(node) for node in ast.walk(ast.parse(source)) if is_format(node)]
    return found


@pytest.mark.parametrize("path", HOMEWORK_MODULES)
def test_homework_formats_no_number_itself(path):
    """Checks, class reports, sheets and keys show numbers through printers/numbers.py only."""
    assert number_formats(path) == []


def test_number_formats_finds_each_kind():
    """The scan above can fail: each kind of format it looks for, in a module of its own."""
    for code in ('f"{x:.4g}"', 'format(x, ".4f")', '"%.2f" % x', '"a".ljust(4)', 'f"{k:02d}"'):
        assert len(formats_in(code)) == 1, code
    assert formats_in('f"{x} and {y!r}"; "100 %" % ()') == []


def test_check_verdict_and_class_report_print_through_the_printers(tmp_path):
    """The check command's outputs are the printer layer's: JSON of a CheckVerdict, CSV and
    JSON of a ClassReport; no record prints itself."""
    from phongcalc.homework.check import CheckVerdict, check_answers
    from phongcalc.homework.grade import ClassReport, grade_class
    from phongcalc.printers.base import printer_for

    p = load_problem(POINT_P)
    verdict = check_answers(p, POINT_P, {}, {}, "1.04", "I_unclamped")
    assert isinstance(verdict, CheckVerdict) and verdict.exit_status == 0
    result = run("check", POINT_P, "--answer", "1.04", "--unclamped", "--format", "json")
    assert result.stdout == printer_for("json").doprint(verdict)
    text = printer_for("text").doprint(verdict)
    assert text[-1].plain == "Right."
    answers = tmp_path / "class.csv"
    answers.write_text('id,answer\ns1,1.04\ns2,0.5443\ns3,abc\n', encoding="utf-8")
    report = grade_class(answers, "I_unclamped", None, p)
    assert isinstance(report, ClassReport) and report.exit_status == 1
    assert [g.row.id for g in report.graded] == ["s1", "s2"] and len(report.unread) == 1
    for suffix, format in ((".csv", "csv"), (".json", "json")):
        out = tmp_path / f"report{suffix}"
        run("check", POINT_P, "--answers", answers, "--unclamped", "--out", out)
        assert out.read_text(encoding="utf-8") == printer_for(format).doprint(report)
    for record in (verdict, report):
        assert not any(hasattr(record, name) for name in ("print", "show", "text", "to_json"))


# The shader pipeline's mistakes: each named where its numbers are given --------------------
def mistakes_named(path, *args):
    result = run("check", path, *args, "--format", "json")
    assert result.exit_code == 1, result.output
    return {m["name"] for m in json.loads(result.stdout)["mistakes"]}


def test_a_normal_carried_by_the_model_view_matrix_is_named():
    """The stretched sphere with N = M·N = (4, 2, 1): N̂·L̂ = 2/√21, the oracle's colour."""
    truth = oracle.eye_space(oracle.read_mapping("problems/e01-scaled-sphere-normal-matrix.toml"))
    wrong = oracle.shade(oracle.replace(truth.scene, N=truth.N_by_model_view)).I
    answer = ",".join(str(round(float(x), 4)) for x in wrong)
    assert "normal_by_model_view" in mistakes_named(
        "problems/e01-scaled-sphere-normal-matrix.toml", "--answer", answer)


def test_gouraud_for_phong_and_an_unnormalised_normal_are_named():
    """t01: Gouraud's colour for Phong shading's; and the interpolated N = (0, 0, 4) used at its
    length, which makes N·L̂ = 4 (L̂ = (0, 0, 1) from the origin to the light)."""
    modes = oracle.triangle_modes(oracle.read_mapping("problems/t01-gouraud-misses-highlight.toml"))
    gouraud = ",".join(str(round(float(x), 4)) for x in modes["gouraud"][1])
    assert "gouraud_for_phong" in mistakes_named(
        "problems/t01-gouraud-misses-highlight.toml", "--answer", gouraud)
    assert "normal_not_renormalised" in mistakes_named(
        "problems/t01-gouraud-misses-highlight.toml", "--N-dot-L", "4")


@pytest.mark.parametrize("name", ["t01-gouraud-misses-highlight", "t02-flat-black-phong-lit"])
def test_flat_shadings_colour_for_phong_shading_is_named(name):
    """t02 exists to show a face that flat shading leaves black while Phong shading lights the
    point: the black answer is flat shading's, not a reversed L; t01's flat colour the same."""
    path = f"problems/{name}.toml"
    modes = oracle.triangle_modes(oracle.read_mapping(path))
    flat = ",".join(str(round(float(x), 4)) for x in modes["flat"][1])
    assert "flat_for_phong" in mistakes_named(path, "--answer", flat)


def test_phong_for_gouraud_is_named_where_gouraud_is_asked(tmp_path):
    text = Path("problems/t01-gouraud-misses-highlight.toml").read_text(encoding="utf-8")
    text = text.replace('shading = "all"', 'shading = "gouraud"')
    text = text.split("[expected]")[0]
    path = scene(tmp_path, "gouraud-asked", text)
    modes = oracle.triangle_modes(oracle.read_mapping(path))
    right = ",".join(str(round(float(x), 4)) for x in modes["gouraud"][1])
    assert run("check", path, "--answer", right).exit_code == 0
    assert "phong_for_gouraud" in mistakes_named(path, "--answer", "1,0.8,0.8")


# Which steps a triangle's check compares: the points of the mode asked ----------------------------
def mode_asked(tmp_path, name, mode):
    """The bundled triangle ``name`` with ``mode`` asked and no [expected]: (path, mapping)."""
    text = Path(f"problems/{name}.toml").read_text(encoding="utf-8").split("[expected]")[0]
    text = text.replace('shading = "all"\n', "").replace(
        "at = [0.25, 0.25, 0.5]", f'at = [0.25, 0.25, 0.5]\nshading = "{mode}"')
    path = scene(tmp_path, f"{name}-{mode}", text)
    return path, oracle.read_mapping(path)


def lit_at(data, P, N):
    """The oracle's every value at the point P with normal N (V toward the file's eye)."""
    eye = oracle.vector(data["geometry"]["eye"])
    return oracle.shade(oracle.from_mapping(data, N=N, P=P, V=oracle.sub(eye, P)))


def vertex_of(data, k):
    tri = data["triangle"]
    return lit_at(data, oracle.vector(tri["positions"][k]), oracle.vector(tri["normals"][k]))


def text_of(values) -> str:
    return ",".join(f"{float(x):.9f}" for x in (values if isinstance(values, list | tuple)
                                                 else [values]))


def point_flags(values) -> list[str]:
    """Every step of one point as check's flags, the oracle's values to 9 decimals."""
    light = values.lights[0]
    out = ["--N-hat", text_of(values.N_hat), "--V-hat", text_of(values.V_hat), "--ambient",
           text_of(values.ambient), "--L-hat", text_of(light.L_hat), "--N-dot-L",
           text_of(light.N_dot_L), "--diffuse", text_of(light.diffuse), "--specular",
           text_of(light.specular), "--spec-factor", text_of(light.spec_factor)]
    if "R_hat" in light:
        out += ["--R-hat", text_of(light.R_hat), "--R-dot-V", text_of(light.R_dot_V)]
    return out


def answers_of(result) -> dict:
    assert result.exit_code in (0, 1), result.output
    return {a["key"]: a for a in json.loads(result.stdout)["answers"]}


@pytest.mark.parametrize("name", ["t01-gouraud-misses-highlight", "t02-flat-black-phong-lit"])
@pytest.mark.parametrize("k", [0, 1, 2])
def test_a_gouraud_answers_steps_are_its_vertexs(tmp_path, name, k):
    """Gouraud shading lights each vertex and interpolates: vertex k's N̂, V̂, L̂, N̂·L̂, …, its
    unclamped colour, and the interpolated colour, each the oracle's (t01's ambient is 0.1 at
    every vertex: it was shown as [0, 0, 0], and R̂·V̂ said the problem had no light 1)."""
    path, data = mode_asked(tmp_path, name, "gouraud")
    v = vertex_of(data, k)
    g = oracle.triangle_modes(data)["gouraud"][0]
    result = run("check", path, "--vertex", k, *point_flags(v), "--vertex-colour",
                 text_of(v.I_unclamped), "--answer", text_of(g), "--unclamped",
                 "--tolerance", "1e-7", "--format", "json")
    assert result.exit_code == 0, result.output
    got = answers_of(result)
    assert got["ambient"]["right_value"] == pytest.approx([float(x) for x in v.ambient],
                                                          abs=1e-12)
    assert got["vertex_I"]["right_value"] == pytest.approx([float(x) for x in v.I_unclamped],
                                                           abs=1e-12)
    assert got["N_dot_L"]["right_value"] == pytest.approx([float(v.lights[0].N_dot_L)],
                                                          abs=1e-12)


def test_without_its_vertex_a_gouraud_step_is_not_checked_nor_blamed(tmp_path):
    """t01, Gouraud asked: N̂ and R̂·V̂ given without --vertex are neither right nor wrong (the
    oracle's interpolated colour is right: exit 0; N̂ was the first wrong step); a wrong colour
    is the first wrong step, not them; nothing but unchecked steps is refused in one line."""
    path, data = mode_asked(tmp_path, "t01-gouraud-misses-highlight", "gouraud")
    right = text_of(oracle.triangle_modes(data)["gouraud"][1])
    steps = ("--N-hat", "0,0,1", "--R-dot-V", "0.5", "--ambient", "0.1")
    result = run("check", path, *steps, "--answer", right, "--format", "json")
    assert result.exit_code == 0, result.output
    got = answers_of(result)
    for key in ("N_hat", "R_dot_V", "ambient"):
        assert got[key]["right_value"] is None  # the ambient was shown as [0, 0, 0]
        assert got[key]["not_checked"].startswith("Gouraud shading computes")
        assert got[key]["not_checked"].endswith("(--vertex 0, 1 or 2)")  # not "no light 1"
    assert got["I"]["ok"] and json.loads(result.stdout)["right"]
    colour = answers_of(run("check", path, "--vertex-colour", "0.3", "--answer", right,
                            "--format", "json"))["vertex_I"]
    assert colour["right_value"] is None and "(--vertex 0, 1 or 2)" in colour["not_checked"]
    plain = answers_of(run("check", POINT_P, "--vertex-colour", "0.3", "--answer", "1,1,0",
                           "--format", "json"))["vertex_I"]
    assert plain["not_checked"].startswith("only Gouraud shading lights the vertices")
    wrong = run("check", path, *steps, "--answer", "0.2", "--format", "json")
    assert wrong.exit_code == 1
    assert json.loads(wrong.stdout)["first_wrong_step"] == "I"
    line = refused(run("check", path, "--R-dot-V", "0.5"), "none of the values given can be "
                   "checked here")
    assert "--vertex 0, 1 or 2" in line and "--answer" in line


def test_a_mistake_of_a_gouraud_answer_is_made_at_its_three_vertices(tmp_path):
    """t01, Gouraud asked, n left out at each vertex: I = Σ wₖ(I_a·k_a + diffuseₖ +
    I_L·k_s·max(0, R̂·V̂ₖ)) (the oracle's vertex values). At the Phong point R̂·V̂ = 1, where
    leaving n out changes nothing: the catalogue evaluated there never named it."""
    path, data = mode_asked(tmp_path, "t01-gouraud-misses-highlight", "gouraud")
    w = [oracle.exact(x) for x in data["triangle"]["at"]]
    k_s = [oracle.exact(x) for x in data["material"]["k_s"]]
    total = [0, 0, 0]
    for k in range(3):
        v = vertex_of(data, k)
        rv = max(0, v.lights[0].R_dot_V)
        for c in range(3):  # I_L = 1
            total[c] += w[k] * (v.ambient[c] + v.lights[0].diffuse[c] + k_s[c] * rv)
    assert "exponent_dropped" in mistakes_named(path, "--answer", text_of(total), "--unclamped",
                                                "--tolerance", "1e-6")
    right = oracle.triangle_modes(data)["gouraud"][0]
    assert max(abs(a - b) for a, b in zip(total, right, strict=True)) > 0.1


def test_a_flat_answers_steps_are_the_centroids_with_the_face_normal(tmp_path):
    """t02, flat asked: N̂ = (0, 0, 1) (the face normal), L̂ and N̂·L̂ = −1/√101 at the centroid,
    the oracle's; max(0, ·) dropped there gives 0.8·(−1/√101) and is named (at the Phong
    point N̂·L̂ > 0, where dropping it changes nothing)."""
    path, data = mode_asked(tmp_path, "t02-flat-black-phong-lit", "flat")
    third = [Fraction(1, 3)] * 3
    ps = [oracle.vector(p) for p in data["triangle"]["positions"]]
    centroid = tuple(sum(t * p[c] for t, p in zip(third, ps, strict=True)) for c in range(3))
    v = lit_at(data, centroid, (0, 0, 16))
    result = run("check", path, *point_flags(v), "--answer", text_of(v.I), "--tolerance",
                 "1e-7", "--format", "json")
    assert result.exit_code == 0, result.output
    assert answers_of(result)["N_hat"]["right_value"] == [0, 0, 1]
    assert float(v.lights[0].N_dot_L) == pytest.approx(-1 / 101 ** 0.5, abs=1e-15)
    dropped = 0.8 * float(v.lights[0].N_dot_L)
    assert "no_max0" in mistakes_named(path, "--answer", text_of([dropped, dropped, dropped]),
                                       "--unclamped", "--tolerance", "1e-6")


def test_a_vertex_is_refused_where_the_answer_has_no_vertex_steps(tmp_path):
    path, _ = mode_asked(tmp_path, "t02-flat-black-phong-lit", "flat")
    refused(run("check", path, "--vertex", "1", "--N-hat", "0,0,1"), "flat shading's")
    refused(run("check", "problems/t01-gouraud-misses-highlight.toml", "--vertex", "0",
                "--N-hat", "0,0,1"), "Phong shading's")
    refused(run("check", POINT_P, "--vertex", "0", "--answer", "1,1,0"), "has no [triangle]")
    path, _ = mode_asked(tmp_path, "t01-gouraud-misses-highlight", "gouraud")
    refused(run("check", path, "--vertex", "3", "--N-hat", "0,0,1"), "vertices are 0, 1 and 2")


def test_eye_space_steps_and_world_space_vectors_of_a_transform_problem():
    """e02 (point P seen by a camera at (11, 2, 3)): its steps are in eye space, the oracle's
    N̂ = (M₃ₓ₃⁻¹)ᵀN normalized; the world-space N̂ = N/‖N‖ and L̂ are named world_space."""
    path = "problems/e02-point-p-from-camera.toml"
    data = oracle.read_mapping(path)
    truth = oracle.eye_space(data)
    N_eye = oracle.unit(truth.N)
    result = run("check", path, "--N-hat", text_of(N_eye), "--answer", "1,1,0", "--format",
                 "json")
    assert result.exit_code == 0, result.output
    N_world = oracle.unit(oracle.vector(data["geometry"]["N"]))  # the model is a translation
    L_world = oracle.unit(oracle.vector(data["lights"][0]["L"]))
    assert max(abs(a - b) for a, b in zip(N_world, N_eye, strict=True)) > 1
    assert "world_space" in mistakes_named(path, "--N-hat", text_of(N_world), "--L-hat",
                                           text_of(L_world))


def test_a_class_of_a_gouraud_triangle_is_graded_on_what_can_be_checked(tmp_path):
    """A class's N̂·L̂ column on a Gouraud triangle (no vertex named) is not checked: the row
    with the oracle's colour is right, and the table shows that colour as the answer, not the
    unchecked N̂·L̂ (it showed the last step, 0.3, with no right value)."""
    path, data = mode_asked(tmp_path, "t01-gouraud-misses-highlight", "gouraud")
    right = text_of(oracle.triangle_modes(data)["gouraud"][1])
    answers = tmp_path / "class.csv"
    answers.write_text(f'id,answer,N_dot_L\ns1,"{right}",0.3\ns2,0.2,0.3\n', encoding="utf-8")
    out = tmp_path / "report.json"
    result = runner.invoke(app, ["check", str(path), "--answers", str(answers), "--out",
                                 str(out)], env={"COLUMNS": "200"})
    assert result.exit_code == 1, result.output
    [s1] = [line for line in result.stdout.splitlines() if "s1" in line]
    assert right[:6] in s1 and "✓" in s1 and "0.3 " not in s1
    report = json.loads(out.read_text(encoding="utf-8"))
    rows = {r["id"]: r for r in report["results"]}
    assert rows["s1"]["right"] and not rows["s2"]["right"]
    assert rows["s2"]["first_wrong_step"] == "I"


def test_a_phong_answers_steps_are_the_interpolated_points():
    """t01 asks for every mode, so its answer is Phong shading's: the steps at P = Σ wᵢpᵢ with
    N = Σ wᵢnᵢ renormalized, each the oracle's (R̂·V̂ = 1 there: the full highlight)."""
    path = "problems/t01-gouraud-misses-highlight.toml"
    data = oracle.read_mapping(path)
    tri = data["triangle"]
    w = [oracle.exact(x) for x in tri["at"]]
    P, N = ([sum(wi * oracle.vector(v)[c] for wi, v in zip(w, tri[key], strict=True))
             for c in range(3)] for key in ("positions", "normals"))
    v = lit_at(data, P, N)
    assert float(v.lights[0].R_dot_V) == pytest.approx(1, abs=1e-15)
    result = run("check", path, *point_flags(v), "--answer", text_of(v.I), "--tolerance",
                 "1e-7", "--format", "json")
    assert result.exit_code == 0, result.output
    assert answers_of(result)["N_hat"]["right_value"] == [0, 0, 1]


@pytest.mark.parametrize("name", ["e01-scaled-sphere-normal-matrix", "e02-point-p-from-camera"])
def test_a_transform_problems_steps_are_in_eye_space(name):
    """Each step of e01 (a stretched sphere: N̂ after the normal matrix, (1, 2, 1)/√6) and of
    e02 (point P seen from (11, 2, 3)) is the oracle's in eye space (its own inverse, by
    Gauss–Jordan)."""
    path = f"problems/{name}.toml"
    truth = oracle.eye_space(oracle.read_mapping(path))
    v = oracle.shade(truth.scene)
    result = run("check", path, *point_flags(v), "--answer", text_of(v.I), "--tolerance",
                 "1e-7", "--format", "json")
    assert result.exit_code == 0, result.output
    got = answers_of(result)["N_hat"]["right_value"]
    assert got == pytest.approx([float(x) for x in oracle.unit(truth.N)], abs=1e-15)


# A class of a Gouraud triangle: steps at the vertex each row names, never blamed unchecked -------
def gouraud_t01(tmp_path):
    """t01 with Gouraud shading asked: (path, mapping, vertex 0's N̂·L̂ = 15/√630 = √70/14)."""
    path, data = mode_asked(tmp_path, "t01-gouraud-misses-highlight", "gouraud")
    dot = vertex_of(data, 0).lights[0].N_dot_L
    assert float(dot) == pytest.approx(70 ** 0.5 / 14, abs=1e-15)
    return path, data, dot


def grade_class_cli(tmp_path, path, text, *flags):
    """``check PATH --answers class.csv --out report.json`` and the JSON report (or None)."""
    answers, out = tmp_path / "class.csv", tmp_path / "report.json"
    answers.write_text(text, encoding="utf-8")
    out.unlink(missing_ok=True)
    result = runner.invoke(app, ["check", str(path), *map(str, flags), "--answers", str(answers),
                                 "--out", str(out)], env={"COLUMNS": "200"})
    report = json.loads(out.read_text(encoding="utf-8")) if out.exists() else None
    return result, report


@pytest.mark.parametrize("column, cells", [
    ("N_dot_L", ["0.3", "0.5976"]),  # s2's 0.5976 is vertex 0's right √70/14
    ("vertex_I", ['"0.3988 0.2195 0.2195"', '"0.1 0.1 0.1"']),
])
def test_a_class_row_of_only_unchecked_gouraud_steps_is_not_checked_nor_blamed(
        tmp_path, column, cells):
    """Without a vertex, a Gouraud triangle's N̂·L̂ (or a vertex colour) cannot be checked: each
    row says so in the table (?) and in a line on standard error naming the row and "give the
    vertex", is neither right nor wrong in the summary and the reports (JSON null), and a class
    of nothing checkable exits 2, as a single check of it is refused."""
    path, _, _ = gouraud_t01(tmp_path)
    text = f"id,{column}\n" + "".join(f"s{k},{c}\n" for k, c in enumerate(cells, start=1))
    result, report = grade_class_cli(tmp_path, path, text)
    assert result.exit_code == 2, result.output
    assert "✗" not in result.stdout and "none matched" not in result.stdout
    table = [line for line in result.stdout.splitlines() if line.startswith("│ s")]
    assert len(table) == 2 and all("?" in line and "not checked" in line for line in table)
    errors = result.stderr.splitlines()
    assert [e.split(":")[1:3] for e in errors] == [["2", " s1"], ["3", " s2"]]
    assert all("give the vertex" in e and "--vertex" in e for e in errors)
    assert "0 of 2 right (2 not checked)." in result.stdout
    assert "2 rows not checked" in result.stdout
    for row in report["results"]:
        assert row["right"] is None and row["first_wrong_step"] is None
        assert "give the vertex" in row["not_checked"]
        [answer] = row["answers"]
        assert answer["ok"] is None and answer["right_value"] is None
    s = report["summary"]
    assert (s["right"], s["wrong"], s["unexplained"]) == (0, 0, 0)
    assert [r["line"] for r in s["not_checked"]] == [2, 3]
    csv_out = tmp_path / "report.csv"
    runner.invoke(app, ["check", str(path), "--answers", str(tmp_path / "class.csv"), "--out",
                        str(csv_out)])
    rows = list(csv.DictReader(io.StringIO(csv_out.read_text(encoding="utf-8"))))
    assert [(r["right"], r["verdict"]) for r in rows] == [("not checked", "not checked")] * 2


def test_a_class_with_a_row_not_checked_beside_a_right_one_exits_1(tmp_path):
    """The oracle's interpolated colour is right; a row of only N̂·L̂ beside it is not checked
    (not wrong): 1 of 2 right, 0 wrong, exit 1 (not every row could be graded right)."""
    path, data, _ = gouraud_t01(tmp_path)
    right = text_of(oracle.triangle_modes(data)["gouraud"][1])
    result, report = grade_class_cli(tmp_path, path, f'id,answer,N_dot_L\ns1,"{right}",0.3\n'
                                     "s2,,0.3\n")
    assert result.exit_code == 1, result.output
    s = report["summary"]
    assert (s["students"], s["right"], s["wrong"]) == (2, 1, 0)
    assert [r["id"] for r in s["not_checked"]] == ["s2"]
    assert len(result.stderr.splitlines()) == 1 and ":3: s2:" in result.stderr


def test_a_class_is_graded_at_the_vertex_each_row_names(tmp_path):
    """--vertex with --answers was ignored (a wrong N̂·L̂ graded "1 of 1 right"). Now each row's
    "vertex" column names its vertex, --vertex the default: vertex 0's √70/14 and vertex 2's
    19/√442 (the oracle's) are right at their own vertex, √70/14 is wrong at vertex 2, and a
    row without a vertex takes the flag's."""
    path, data, dot = gouraud_t01(tmp_path)
    interpolated = text_of(oracle.triangle_modes(data)["gouraud"][1])
    result, report = grade_class_cli(
        tmp_path, path, f'id,N_dot_L,I\ns2,0.3,"{interpolated}"\n', "--vertex", "0")
    assert result.exit_code == 1, result.output
    [row] = report["results"]
    assert row["first_wrong_step"] == "N_dot_L"
    assert row["answers"][0]["right_value"] == pytest.approx([float(dot)], abs=1e-15)
    two = vertex_of(data, 2).lights[0].N_dot_L
    assert float(two) == pytest.approx(19 / 442 ** 0.5, abs=1e-15)
    text = (f"id,vertex,N_dot_L\ns1,0,{text_of(dot)}\ns2,2,{text_of(two)}\ns3,2,{text_of(dot)}\n"
            f"s4,,{text_of(dot)}\n")
    result, report = grade_class_cli(tmp_path, path, text, "--vertex", "0")
    assert result.exit_code == 1, result.output
    assert {r["id"]: r["right"] for r in report["results"]} == {
        "s1": True, "s2": True, "s3": False, "s4": True}
    assert report["results"][2]["first_wrong_step"] == "N_dot_L"
    assert [r["vertex"] for r in report["results"]] == [0, 2, 2, 0]  # the vertex checked at


def test_a_class_vertex_is_refused_as_a_single_checks_is(tmp_path):
    """--vertex 7, --vertex on a problem without a [triangle], a vertex column there: one line,
    exit 2, as a single check refuses; a row's vertex 7 is that row's error."""
    path, _, dot = gouraud_t01(tmp_path)
    answers = tmp_path / "c.csv"
    answers.write_text("id,N_dot_L,I\ns2,0.3,\"0.4753,0.2501,0.2501\"\n", encoding="utf-8")
    refused(run("check", path, "--vertex", "7", "--answers", answers),
            "--vertex 7: a triangle's vertices are 0, 1 and 2")
    refused(run("check", "q08-point-p", "--vertex", "1", "--answers", answers),
            "--vertex 1:", "has no [triangle]")
    columns = tmp_path / "v.csv"
    columns.write_text("id,vertex,N_dot_L\ns1,1,0.5\n", encoding="utf-8")
    refused(run("check", POINT_P, "--answers", columns), "v.csv:2: vertex 1:", "no [triangle]")
    result, report = grade_class_cli(tmp_path, path, f"id,vertex,N_dot_L\ns1,7,0.5\n"
                                     f"s2,0,{text_of(dot)}\n")
    assert result.exit_code == 1
    assert [r["id"] for r in report["results"]] == ["s2"] and report["results"][0]["right"]
    [bad] = report["summary"]["malformed"]
    assert bad["line"] == 2 and 'vertex "7"' in bad["error"]


@pytest.mark.parametrize("flags, piece", [
    (["--N-dot-L", "0.5976"], "--N-dot-L with --answers: give the class's steps as columns"),
    (["--vertex-colour", "0.3"], "--vertex-colour with --answers"),
    (["--answer", "1,1,0"], "--answer and --answers do not go together"),
    (["--light", "2"], "--light 2 with --answers"),
])
def test_a_single_checks_flags_with_answers_are_refused_not_dropped(tmp_path, flags, piece):
    answers = tmp_path / "c.csv"
    answers.write_text("id,answer\ns1,1.04\n", encoding="utf-8")
    refused(run("check", POINT_P, *flags, "--answers", answers), piece)
    key = tmp_path / "k-key.csv"  # graded by a key, likewise
    key.write_text("id,variant,file\ns1,1,x.toml\n", encoding="utf-8")
    refused(run("check", key, *flags, "--answers", answers), piece)


@pytest.mark.parametrize("name", ["t01-gouraud-misses-highlight", "t02-flat-black-phong-lit"])
@pytest.mark.parametrize("given_mode", ["phong", "gouraud"])
def test_another_modes_answer_for_flat_shading_is_named(tmp_path, name, given_mode):
    """Flat shading asked, Phong shading's (or Gouraud's) colour given, the oracle's to 4
    decimals: phong_for_flat (gouraud_for_flat), never "no catalogued mistake" (t02's 0.7516
    and 0.737) nor only exponent_dropped (t01's [1, 0.8, 0.8])."""
    path, data = mode_asked(tmp_path, name, "flat")
    modes = oracle.triangle_modes(data)
    answer = ",".join(str(round(float(x), 4)) for x in modes[given_mode][1])
    assert max(abs(a - b) for a, b in zip(modes[given_mode][1], modes["flat"][1],
                                          strict=True)) > 0.01
    assert f"{given_mode}_for_flat" in mistakes_named(path, "--answer", answer)
