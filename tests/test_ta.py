"""A TA's week: variants worth handing out, question sheets, grading a real class (issue 16).

Three groups: variants (30 of every lecture problem, with distinct displayed answers, computed
here from the engine's own float64 shading and rounded here, not by generate's code); the files
generate writes (sheets without answers, a key that check grades against, no folder names);
grading what spreadsheets write (semicolons, decimal commas, headers, unreadable rows,
duplicates, exit status) and the feedback on the lecture's own rounding of 1/√2 to 0.7.
"""

import csv
import io
import json
import re
import shutil
from dataclasses import replace
from decimal import ROUND_HALF_UP, Decimal
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import VARIED
from phongcalc.cli import app
from phongcalc.homework.generate import fixed_answer, variants
from phongcalc.input.toml import load_problem
from phongcalc.model.engine import shade

runner = CliRunner()
POINT_P = "problems/q08-point-p.toml"


def run(*args):
    return runner.invoke(app, [str(a) for a in args], env={"COLUMNS": "250"})  # no wrapping


def written(value: float, places: int) -> str:
    """A number as a student writes it at the problem's rounding (half up)."""
    q = Decimal(repr(float(value))).quantize(Decimal(1).scaleb(-places), ROUND_HALF_UP)
    return "0" if q == 0 else format(q.normalize(), "f")


def places_of(problem) -> int:
    """0.005 → 2 decimals, 0.001 → 3: the fewest whose half unit is within the tolerance."""
    tol = float(problem.expected.tolerance)
    return next(d for d in range(12) if 0.5 * 10**-d <= tol + 1e-15)


def displayed(problem, places: int) -> tuple:
    """What a student of this variant writes as the answer, computed from the engine."""
    if problem.sphere is not None:
        from phongcalc.answers.sphere import solve_sphere

        small = replace(problem, sphere=replace(problem.sphere, size=31))
        answer = solve_sphere(small, "float64")
        colours = (answer.darkest.I, answer.brightest.I)
    elif problem.sweep is not None:
        from phongcalc.answers.sweep import solve_sweep

        _, unclamped, final = solve_sweep(problem, "float64").peak()
        colours = (unclamped, final)
    else:
        colours = (shade(problem, "float64").I,)
    return tuple(tuple(written(x, places) for x in c) for c in colours)


# Variants -----------------------------------------------------------------------------------
@pytest.mark.parametrize("path", VARIED, ids=lambda p: p.stem)
def test_30_variants_have_distinct_displayed_answers(path):
    """At least 27 of 30 distinct (90 %), none the original's; or the point fixes the answer."""
    original = load_problem(path)
    d = places_of(original)
    vs = variants(original, 2026, 30)
    answers = [displayed(v, d) for v in vs]
    if fixed_answer(original):
        # The blue light on the yellow surface: black in every variant, but the colours asked
        # about differ (which light colour, which material).
        assert len(set(answers)) == 1
        assert len({v.lights[0].I_L for v in vs}) >= 3
        return
    assert len(set(answers)) >= 27, answers
    if original.is_point:
        assert displayed(original, d) not in answers


@pytest.mark.parametrize("name", ["q04-brightest", "q08-point-p", "q07-highlight-colour"])
def test_a_clamped_answer_is_varied_so_that_some_channels_clamp_and_others_not(name):
    original = load_problem(f"problems/{name}.toml")
    for v in variants(original, 11, 6):
        s = shade(v, "float64")
        lit = [float(x) for x, on in zip(s.I_unclamped, s.plan.channels, strict=True) if on]
        assert any(x > 1 for x in lit) and not all(x > 1 for x in lit), lit


def test_a_question_that_does_not_clamp_gets_variants_that_do_not():
    original = load_problem("problems/q03-darkest.toml")
    for v in variants(original, 5, 8):
        assert all(float(x) <= 1 for x in shade(v, "float64").I_unclamped)


# Files: sheets, solutions, the key -------------------------------------------------------------
def generate(tmp_path, path, *extra):
    out = tmp_path / "v"
    result = run("generate", path, "--out", out, *extra)
    assert result.exit_code == 0, result.output
    return out


def test_question_sheets_carry_no_answer_and_files_name_no_folder(tmp_path):
    out = generate(tmp_path, POINT_P, "--count", "3", "--seed", "4")
    key = json.loads((out / "q08-point-p-key.json").read_text(encoding="utf-8"))
    for entry in key["variants"]:
        problem = load_problem(out / entry["file"])
        sheet = (out / entry["question"]).read_text(encoding="utf-8")
        tex = (out / entry["question"].replace(".md", ".tex")).read_text(encoding="utf-8")
        for text in (sheet, tex):
            assert "Answer" not in text and "expected" not in text
            for value in problem.expected.I_unclamped:
                if value not in (0, 1):
                    assert f"{float(value):.4f}".rstrip("0") not in text
        # The sheet gives the variant's own numbers: its normal and its light.
        assert r"$N = \langle " + ", ".join(str(int(x)) for x in problem.N) + r" \rangle$" in sheet
        solution = (out / entry["file"].replace(".toml", ".md")).read_text(encoding="utf-8")
        assert "**Answer.**" in solution
    for f in out.iterdir():
        text = f.read_text(encoding="utf-8")
        assert str(tmp_path) not in text and str(Path.cwd()) not in text, f.name


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex is not installed")
def test_question_sheet_compiles_to_pdf(tmp_path):
    out = generate(tmp_path, "problems/hw-two-lights.toml", "--count", "1", "--pdf")
    pdf = out / "hw-two-lights-v01-question.pdf"
    assert pdf.read_bytes().startswith(b"%PDF")


def test_fixed_answer_sheet_says_why(tmp_path):
    out = generate(tmp_path, "problems/q05-blue-light.toml", "--count", "3")
    why = fixed_answer(load_problem("problems/q05-blue-light.toml"))
    for k in (1, 2, 3):
        sheet = (out / f"q05-blue-light-v0{k}-question.md").read_text(encoding="utf-8")
        assert "every variant has the same answer" in sheet
        assert why.split(",")[0].split(" (")[0][:40] in sheet.replace("\\", "")


def test_sphere_and_sweep_variants_load_and_replay_their_key(tmp_path):
    for path in ("problems/s03-sphere-darkest.toml", "problems/q09-grey-world-sweep.toml"):
        out = generate(tmp_path, path, "--count", "2", "--seed", "3")
        stem = Path(path).stem
        for k in (1, 2):
            result = run("solve", out / f"{stem}-v0{k}.toml", "--format", "json")
            assert result.exit_code == 0, result.output
            obj = json.loads(result.output)
            obj = obj[0] if isinstance(obj, list) else obj
            assert obj["matches_expected"] is True
        rows = list(csv.DictReader(io.StringIO((out / f"{stem}-key.csv").read_text())))
        assert [r["variant"] for r in rows] == ["1", "2"]


def class_rows(key_csv: Path, wrong: set[str], copy: set[str] = frozenset()):
    """A class that answers I_unclamped from the key: right, a slip, or a neighbour's answer."""
    rows = list(csv.DictReader(io.StringIO(key_csv.read_text(encoding="utf-8"))))
    out = []
    for i, r in enumerate(rows):
        mine = r["I_unclamped"]
        if r["id"] in copy:
            mine = rows[(i + 1) % len(rows)]["I_unclamped"]
        if r["id"] in wrong:
            mine = "0.3 0.3 0"
        out.append((r["id"], mine))
    return out


def test_answer_key_grades_each_student_against_their_own_variant(tmp_path):
    roster = tmp_path / "roster.txt"
    roster.write_text("ana\nben\ncho\ndan\neve\n", encoding="utf-8")
    out = generate(tmp_path, POINT_P, "--roster", roster, "--count", "3", "--seed", "8")
    key = out / "q08-point-p-key.csv"
    rows = class_rows(key, wrong={"cho"}, copy={"dan"})
    answers = tmp_path / "class.csv"
    answers.write_text("id,answer\n" + "".join(f'{i},"{a}"\n' for i, a in rows), "utf-8")
    report = tmp_path / "report.json"
    for k in (key, out / "q08-point-p-key.json"):
        result = run("check", k, "--answers", answers, "--unclamped", "--out", report, "--force")
        assert result.exit_code == 1, result.output  # cho and dan are wrong
        obj = json.loads(report.read_text(encoding="utf-8"))
        right = {r["id"]: r["right"] for r in obj["results"]}
        assert right == {"ana": True, "ben": True, "cho": False, "dan": False, "eve": True}
        variant = {r["id"]: r["variant"] for r in obj["results"]}
        assert variant["ana"] == "v01" and variant["dan"] == "v01" and variant["eve"] == "v02"
    # A student the key does not name is reported, not dropped.
    answers.write_text("id,answer\nzed,1\n", encoding="utf-8")
    result = run("check", key, "--answers", answers)
    assert result.exit_code == 1 and 'the id "zed" is not in the key' in result.output


# Reading what spreadsheets write ------------------------------------------------------------
def grade(tmp_path, text, *flags):
    answers = tmp_path / "class.csv"
    answers.write_text(text, encoding="utf-8")
    report = tmp_path / "report.json"
    # --force: a test may grade twice into the same report (the output policy refuses otherwise)
    result = run("check", POINT_P, "--answers", answers, *flags, "--out", report, "--force")
    return result, json.loads(report.read_text(encoding="utf-8"))


def test_semicolon_export_with_decimal_commas(tmp_path):
    """Point P: I_unclamped = 0.62 + 3√2/10 = 1.0443 (exact; lecture Q8 rounds to 1.04)."""
    text = "id;answer\ns1;1,04\ns2;1,0443;1,0443;0\ns3;0,5443\ns4;1,04 1,04 0\n"
    result, obj = grade(tmp_path, text, "--unclamped")
    by_id = {r["id"]: r for r in obj["results"]}
    assert set(by_id) == {"s1", "s2", "s3", "s4"}
    assert by_id["s1"]["answers"][0]["given"] == [1.04, 1.04, 0.0]
    assert [by_id[s]["right"] for s in ("s1", "s2", "s3", "s4")] == [True, True, False, True]
    assert result.exit_code == 1 and obj["summary"]["unreadable"] == 0
    tab, _ = grade(tmp_path, "id\tanswer\ns1\t1,04\n", "--unclamped")
    assert tab.exit_code == 0, tab.output


@pytest.mark.parametrize(
    "text",
    [
        "id,answer\ns1,1,1,0\ns2,\"1,1,0\"\ns3,1 1 0\ns4,1\n",
        "student,r,g,b\ns1,1,1,0\ns2,1,1,0\ns3,1,1,0\ns4,1,1,0\n",
        "s1,1,1,0\ns2,\"1,1,0\"\ns3,1 1 0\ns4,1\n",
        "name;final\ns1;1;1;0\ns2;1 1 0\ns3;1\ns4;1,0 1,0 0\n",
    ],
    ids=["id-answer-unquoted", "student-rgb", "no-header", "semicolon-header"],
)
def test_every_answer_form_with_or_without_a_header(tmp_path, text):
    result, obj = grade(tmp_path, text)
    assert result.exit_code == 0, result.output
    assert obj["summary"]["right"] == 4 and obj["summary"]["unreadable"] == 0


def test_header_is_detected_by_content_and_steps_named_in_it(tmp_path):
    from phongcalc.homework.check import read_answers

    rows, errors = read_answers("a.csv", "who,N_dot_L,answer\nana,0.7071,1\n", "I", 0.005)
    assert not errors and [g.key for g in rows[0].givens] == ["N_dot_L", "I"]
    rows, errors = read_answers("a.csv", "s1,0.7071\ns2,1\n")  # numbers: no header
    assert [r.id for r in rows] == ["s1", "s2"] and not errors


def test_every_unreadable_row_is_in_the_table_and_the_summary(tmp_path):
    lines = ["id,answer"]
    bad = []
    for i in range(200):
        if i % 12 == 5 and len(bad) < 16:
            lines.append(f"s{i},abc")
            bad.append(i + 2)  # line numbers count the header
        else:
            lines.append(f's{i},"1.0443,1.0443,0"' if i % 2 else f"s{i},0.5443")
    result, obj = grade(tmp_path, "\n".join(lines) + "\n", "--unclamped")
    assert result.exit_code == 1
    s = obj["summary"]
    assert s["students"] == 184 and s["unreadable"] == 16
    assert [m["line"] for m in s["malformed"]] == bad
    assert f"16 rows could not be read: lines {', '.join(map(str, bad))}." in result.output
    assert result.output.count("could not be read") >= 17  # each row in the table, + summary


@pytest.mark.parametrize(
    "policy, graded, counted, status",
    [(None, "0.5", 4, 1), ("last", "0.5", 4, 1), ("first", "1", 2, 0), ("error", None, None, 1)],
)
def test_a_repeated_id_is_graded_by_the_stated_policy(tmp_path, policy, graded, counted, status):
    """s1 answers 1 (right: [1, 1, 0]) and resubmits 0.5 (wrong). The default is the last row
    (a resubmission counts); the other row is reported, short, and is not "unreadable"."""
    flags = [] if policy is None else ["--duplicates", policy]
    result, obj = grade(tmp_path, "id,answer\ns1,1\ns2,1\ns1,0.5\n", *flags)
    assert result.exit_code == status, result.output
    by_id = {r["id"]: r for r in obj["results"]}
    if graded is None:
        assert set(by_id) == {"s2"}
    else:
        assert by_id["s1"]["answers"][0]["given"] == [float(graded), float(graded), 0.0]
        assert by_id["s1"]["line"] == counted
    s = obj["summary"]
    assert s["unreadable"] == 0 and s["duplicates_policy"] == (policy or "last")
    skipped = [2, 4] if graded is None else [4 if counted == 2 else 2]
    assert s["duplicates"] == [{"line": n, "id": "s1", "counted_line": counted} for n in skipped]
    out = result.stdout
    assert "could not be read" not in out and f"(duplicates = {policy or 'last'}" in out
    cell = "none graded" if counted is None else f"line {counted} counts"
    assert cell in out  # the table's cell: a few words, not the message
    assert (result.stderr != "") == (policy == "error")  # an error only when asked for one


def test_an_unknown_duplicates_policy_is_refused(tmp_path):
    answers = tmp_path / "class.csv"
    answers.write_text("id,answer\ns1,1\n", encoding="utf-8")
    from test_bad_input import refused

    refused(run("check", POINT_P, "--answers", answers, "--duplicates", "both"),
            '--duplicates "both" is not a choice')
    refused(run("check", POINT_P, "--answer", "1", "--duplicates", "first"),
            "--duplicates says which row of a repeated id counts in --answers")


def test_exit_status_everyone_wrong_is_1_everyone_right_is_0(tmp_path):
    wrong, _ = grade(tmp_path, "id,answer\ns1,0.2\ns2,0.3\n")
    assert wrong.exit_code == 1
    right, _ = grade(tmp_path, "id,answer\ns1,1\ns2,1 1 0\n")
    assert right.exit_code == 0


def test_markup_in_an_id_is_shown_as_text(tmp_path):
    result, obj = grade(tmp_path, "id,answer\n[/],1.04\n[bold]x,1\n")
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert "[/]" in result.output and "[bold]x" in result.output


# Feedback ---------------------------------------------------------------------------------
def test_the_lectures_rounding_of_N_hat_is_named_with_the_digits_lost():
    """Lecture Q8: N̂ = ⟨−1/√2, 0, 1/√2⟩ written ⟨−0.7, 0, 0.7⟩, N̂·L̂ = 0.7, so 1.04 for 1.0443."""
    result = run("check", POINT_P, "--N-hat", "-0.7,0,0.7", "--N-dot-L", "0.7", "--R-dot-V", "1",
                 "--answer", "1.04", "--unclamped", "--tolerance", "0.001")
    assert result.exit_code == 1
    out = result.output
    assert "None of phongcalc's catalogued mistakes" not in out
    assert "N_dot_L_rounded" in out and "Rounding" in out
    assert "0.0071 lost" in out  # 1/√2 − 0.7 = 0.00711
    assert "1 decimal" in out


def test_the_rounding_is_named_in_json_too():
    result = run("check", POINT_P, "--N-hat", "-0.7,0,0.7", "--N-dot-L", "0.7", "--answer",
                 "1.04", "--unclamped", "--tolerance", "0.001", "--format", "json")
    assert result.exit_code == 1
    obj = json.loads(result.output)
    assert obj["right"] is False and obj["first_wrong_step"] == "N_hat"
    assert "N_dot_L_rounded" in [m["name"] for m in obj["mistakes"]]
    right = {a["key"]: a["right_value"] for a in obj["answers"]}
    assert right["I_unclamped"][0] == pytest.approx(0.62 + 0.3 * 2**0.5, abs=1e-12)


def test_check_json_for_one_right_answer():
    result = run("check", POINT_P, "--answer", "1,1,0", "--format", "json")
    assert result.exit_code == 0
    obj = json.loads(result.output)
    assert obj["right"] is True and obj["mistakes"] == []


def test_a_title_is_text_on_the_sheets(tmp_path):
    """A title with a TeX command, HTML and a newline (shared/repro latexinj.toml, nl.toml)."""
    text = Path(POINT_P).read_text(encoding="utf-8").replace(
        'title = "Colour of point P"', 'title = "\\\\input secret <b>bold</b>\\nsecond line"'
    )
    src = tmp_path / "p.toml"
    src.write_text(text, encoding="utf-8")
    out = generate(tmp_path, src, "--count", "1")
    tex = (out / "p-v01-question.tex").read_text(encoding="utf-8")
    assert r"\textbackslash{}input secret" in tex and "\\input" not in tex
    md = (out / "p-v01-question.md").read_text(encoding="utf-8")
    assert "<b>" not in md and md.splitlines()[0].endswith("second line (variant 1)")
    assert load_problem(out / "p-v01.toml").title.startswith("\\input secret <b>bold</b>\n")


# What grading shows: tables that fit, a report and a key that read back ----------------------
TWO_LIGHTS = "problems/hw-two-lights.toml"
LONG_IDS = ("unnormalized_all", "N_dot_L_rounded_2", "exponent_on_k_s", "wrong_length_N")


def mistake_class(tmp_path) -> tuple[Path, dict]:
    """A class of hw-two-lights whose answers are the long-named mistakes' own numbers (6
    digits, computed by the engine under each mistake), under student ids as long."""
    from phongcalc.homework.mistakes import evaluate

    problem = load_problem(TWO_LIGHTS)
    found = {m.name: d for m, d in evaluate(problem)}
    rows = {}
    for name in LONG_IDS:
        x = found[name].value("I_unclamped").decimal[0]
        rows[f"student-{name}-2026-resubmitted"] = f"{x:.6g}"
    answers = tmp_path / "class.csv"
    answers.write_text("id,answer\n" + "".join(f"{i},{a}\n" for i, a in rows.items()), "utf-8")
    return answers, rows


@pytest.mark.parametrize("width", [80, 60, 40])
def test_the_class_table_fits_the_width_and_never_cuts_a_mistake_id(tmp_path, width):
    answers, rows = mistake_class(tmp_path)
    result = runner.invoke(app, ["check", TWO_LIGHTS, "--answers", str(answers), "--unclamped",
                                 "--tolerance", "0.001"], env={"COLUMNS": str(width)})
    assert result.exit_code == 1, result.output
    out = result.stdout
    table = out[:out.index(" of 4 right.")]
    from rich.cells import cell_len

    assert max(cell_len(line) for line in table.splitlines()) <= width
    assert "…" not in out
    for name in LONG_IDS:  # each id whole, on one line, in its student's row
        assert re.search(rf"(^|[ ,│]){name}($|[ ,│])", table, re.M), (name, table)


def test_report_csv_carries_variant_verdict_explanation_and_first_wrong_step(tmp_path):
    """Graded by key: one right, one with L reversed (the catalogue's number), one unread; the
    first seven columns are those of the first report, in their order."""
    from phongcalc.homework.mistakes import BY_NAME, evaluate

    out = generate(tmp_path, POINT_P, "--count", "2", "--seed", "5")
    key = out / "q08-point-p-key.csv"
    entries = list(csv.DictReader(io.StringIO(key.read_text(encoding="utf-8"))))
    v2 = load_problem(out / entries[1]["file"])
    reversed_L = dict((m.name, d) for m, d in evaluate(v2))["L_reversed"]
    wrong = " ".join(f"{x:.6g}" for x in reversed_L.value("I_unclamped").decimal)
    answers = tmp_path / "class.csv"
    answers.write_text(f"id,variant,answer\nana,1,{entries[0]['I_unclamped']}\n"
                       f"ben,v02,{wrong}\ncho,1,abc\n", encoding="utf-8")
    report = tmp_path / "report.csv"
    result = run("check", key, "--answers", answers, "--unclamped", "--out", report)
    assert result.exit_code == 1, result.output
    rows = list(csv.DictReader(io.StringIO(report.read_text(encoding="utf-8"))))
    assert list(rows[0])[:7] == ["id", "line", "right", "answer", "right_value",
                                 "first_wrong_step", "mistakes"]
    assert {"variant", "verdict", "explanation", "first_wrong_answer",
            "first_wrong_right_value", "tolerance"} <= set(rows[0])
    ana, ben, cho = rows
    assert (ana["variant"], ana["verdict"], ana["explanation"]) == ("v01", "right", "")
    assert (ben["variant"], ben["verdict"], ben["first_wrong_step"]) == ("v02", "wrong",
                                                                        "I_unclamped")
    assert "L_reversed" in ben["mistakes"].split(";")
    assert BY_NAME["L_reversed"].explanation in ben["explanation"]
    right = shade(v2, "float64").I_unclamped
    shown = [float(x) for x in ben["first_wrong_right_value"].strip("[]").split(",")]
    assert shown == pytest.approx([float(x) for x in right], abs=5e-4)
    assert float(ben["tolerance"]) == float(v2.expected.tolerance)
    assert cho["verdict"] == "unreadable" and cho["id"] == "cho" and '"abc"' in cho["explanation"]


def test_the_key_csv_reads_back_as_numbers(tmp_path):
    """Every step cell of the key is numbers (a vector "x y z" too: no formula guard on a
    number), the key JSON's values to 6 decimals; phongcalc's own grader reads the key."""
    out = generate(tmp_path, "problems/hw-two-lights.toml", "--count", "4", "--seed", "7")
    key = out / "hw-two-lights-key.csv"
    rows = list(csv.DictReader(io.StringIO(key.read_text(encoding="utf-8"))))
    variants = json.loads((out / "hw-two-lights-key.json").read_text("utf-8"))["variants"]
    negative = 0
    for row, entry in zip(rows, variants, strict=True):
        for name, value in entry["steps"].items():
            numbers = [float(x) for x in row[name].split()]  # ValueError on "'-0.55 …"
            want = value if isinstance(value, list) else [value]
            assert numbers == pytest.approx(want, abs=5e-7), (name, row[name])
            negative += row[name].startswith("-") and len(numbers) == 3
    assert negative > 0  # the case that was prefixed: a vector starting with a minus
    answers = tmp_path / "class.csv"
    answers.write_text("id,answer\n" + "".join(f'{r["id"]},"{r["I_unclamped"]}"\n'
                                                for r in rows), encoding="utf-8")
    result = run("check", key, "--answers", answers, "--unclamped")
    assert result.exit_code == 0, result.output
