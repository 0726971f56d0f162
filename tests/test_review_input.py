"""An independent review's bad inputs, each a sample of a class: one line on stderr naming the
option, file or line and the fix, exit status 2; never a traceback, never a silent answer.

The base scene is the lecture's point P (question 8): I = [1, 1, 0], I_unclamped =
[1.04, 1.04, 0], N̂·L̂ = 1/√2 (the notes round it to 0.7).
"""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from phongcalc.cli import app

runner = CliRunner()
POINT_P = "problems/q08-point-p.toml"


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def one_line_error(result, *pieces, code=2):
    """Exit ``code``, exactly one line on stderr holding every piece, no traceback."""
    assert result.exit_code == code, (result.exit_code, result.stdout, result.stderr)
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    lines = result.stderr.splitlines()
    assert len(lines) == 1, lines
    for piece in pieces:
        assert piece in lines[0], (piece, lines[0])
    assert "Traceback" not in result.stdout + result.stderr
    return lines[0]


# 6. Integer options out of range: said at the option, before anything is written or served ---
@pytest.mark.parametrize("port", ["99999", "-1", "65536", "10" * 30])
def test_demo_port_out_of_range_is_refused_before_the_page(tmp_path, port):
    """Was OverflowError from bind() after index.html was written, exit 1."""
    out = tmp_path / "d"
    result = run("demo", POINT_P, "--out", out, "--serve", "--port", port)
    one_line_error(result, f"--port {int(port)}: give a port from 0 to 65535")
    assert not out.exists()  # refused while the flags were read
    one_line_error(run("demo", POINT_P, "--out", out, "--port", port), "--port")  # no --serve


@pytest.mark.parametrize(
    "args, piece",
    [
        (["bench", "--repeats", "0"], "--repeats 0: give a number of repeats from 1 to"),
        (["bench", "--repeats", "10" * 20], "--repeats 1010"),
        (["bench", "--random", "-1"], "--random -1: give a number of points from 0 to"),
        (["bench", "--random", "100000000000"], "--random 100000000000"),
        (["bench", "--sizes", "256,,1024"], '--sizes "256,,1024"'),
        (["bench", "--sizes", "256,"], '--sizes "256,"'),
        (["render", "s03-sphere-darkest", "--size", "0"], "--size"),
        (["render", "s03-sphere-darkest", "--size", "9" * 30], "--size"),
        (["generate", POINT_P, "--count", "0"], "--count 0"),
        (["generate", POINT_P, "--count", "9" * 30], "--count"),
        (["check", POINT_P, "--answer", "1", "--light", "0"], "--light 0"),
        (["check", POINT_P, "--answer", "1", "--light", "-5"], "--light -5"),
        (["check", POINT_P, "--answer", "1", "--light", "9" * 30], "--light"),
        (["demo", POINT_P, "--out", "x", "--port", "1.5"], "--port"),
    ],
)
def test_every_integer_option_is_range_checked(tmp_path, monkeypatch, args, piece):
    monkeypatch.chdir(tmp_path)  # nothing may be written; if it were, not into the checkout
    from conftest import ROOT

    args = [str(ROOT / a) if a.startswith("problems/") else a for a in args]
    one_line_error(run(*args), piece)
    assert not any(tmp_path.iterdir())


# 10. Messages quote a number as it was typed -------------------------------------------------
@pytest.mark.parametrize(
    "text, piece",
    [
        ("1e-400", "--tolerance 1e-400 is out of range"),  # was "--tolerance 0 must be above 0"
        ("1e400", "--tolerance 1e400 is out of range"),  # was "--tolerance inf is not finite"
        ("-1e-400", "--tolerance -1e-400 must be above 0"),
        ("0.0", "--tolerance 0.0 must be above 0"),
        ("1E+2", "--tolerance 1E+2"),
        ("nan", "--tolerance nan is not a finite number"),
        ("-inf", "--tolerance -inf is not a finite number"),
        ("abc", "--tolerance abc is not a number"),
    ],
)
def test_tolerance_errors_quote_the_text_typed(text, piece):
    if text == "1E+2":  # a valid tolerance, only big: the answer is right, as typed
        result = run("check", POINT_P, "--answer", "0,0,1", "--tolerance", text)
        assert result.exit_code == 0, result.stderr
        return
    one_line_error(run("check", POINT_P, "--answer", "1,1,0", "--tolerance", text), piece)


def test_a_tolerance_is_still_applied():
    """I_unclamped = 0.12 + 0.6/√2 + 0.5 = 1.04426…: 1.04 is off by 0.0043."""
    args = ["check", POINT_P, "--answer", "1.04", "--unclamped"]
    assert run(*args, "--tolerance", "0.004").exit_code == 1
    assert run(*args, "--tolerance", "0.0045").exit_code == 0


# 7. An answer list with an empty component is no answer --------------------------------------
@pytest.mark.parametrize(
    "flag, text",
    [
        ("--answer", "1,,1,0"),
        ("--answer", "1,1,0,"),
        ("--answer", ",1,1,0"),
        ("--answer", "1;;0;0"),
        ("--answer", "[1, 1, 0,]"),
        ("--N-dot-L", "0.7,"),
        ("--N-hat", "-0.7071,,0,0.7071"),
        ("--diffuse", ",0.42"),
    ],
)
def test_an_empty_component_is_an_error_not_an_answer(flag, text):
    """'1,,1,0' was read as 1,1,0 (Right, exit 0) and '0.7,' as 0.7."""
    line = one_line_error(run("check", POINT_P, flag, text), f'{flag}: "{text}" has an empty')
    assert "give" in line


@pytest.mark.parametrize("text", ["1,1,0", "1 1 0", "[1, 1, 0]", "1; 1; 0", "(1,1,0)"])
def test_the_written_forms_of_a_list_still_read(text):
    assert run("check", POINT_P, "--answer", text).exit_code == 0


def test_a_csv_cell_with_an_empty_component_is_that_rows_error(tmp_path):
    """s7,"1,1,0," was graded ✓; now it is unreadable, as any malformed row (exit 1)."""
    csv = tmp_path / "c.csv"
    csv.write_text('id,answer\ns6,"1,1,0"\ns7,"1,1,0,"\ns8,"0.7,"\ns9,",1,1,0"\n')
    out = tmp_path / "r.json"
    result = run("check", POINT_P, "--answers", csv, "--out", out)
    assert result.exit_code == 1, result.stderr
    lines = result.stderr.splitlines()
    assert [x.split(":")[1] for x in lines] == ["3", "4", "5"]  # one line per bad row
    assert all("has an empty component" in x for x in lines)
    import json

    report = json.loads(out.read_text())
    assert [r["id"] for r in report["results"]] == ["s6"] and report["summary"]["right"] == 1
    assert [m["line"] for m in report["summary"]["malformed"]] == [3, 4, 5]


# 9. A whole number is given to one decimal, for right or wrong and for the mistakes alike -----
def test_a_whole_number_answer_is_not_explained_by_a_mistake_a_tenth_away():
    """'--answer 0' was explained by L_reversed, whose I is [0.12, 0.12, 0]: 0 counted as ±0.5."""
    result = run("check", POINT_P, "--answer", "0", "--format", "json")
    assert result.exit_code == 1
    import json

    assert json.loads(result.stdout)["mistakes"] == []


# The stated rounding of docs/grading.md, written out: half a unit in the last digit, a whole
# number as one decimal.
ROUNDING = {"0": 0.05, "1": 0.05, "0.1": 0.05, "0.5": 0.05, "0.54": 0.005, "0.6": 0.05,
            "0.9": 0.05, "0.92": 0.005, "0.12": 0.005, "1.0": 0.05, "0.544": 0.0005,
            "0.545": 0.0005}


def test_the_catalogue_matches_within_the_stated_rounding():
    """Each mistake named is one whose I (phongcalc.homework.mistakes, point P) lies within the
    stated
    rounding of the answer in every channel, is off the right I, and explains at least half
    of the error; every such mistake is named."""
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


# 11. Two header cells for one value: which is the student's? ---------------------------------
@pytest.mark.parametrize(
    "header, piece",
    [
        ("id,N_dot_L,N_dot_L", 'column 3 "N_dot_L" repeats column 2 "N_dot_L"'),
        ("id,N_dot_L,n_dot_l", 'column 3 "n_dot_l" repeats column 2 "N_dot_L"'),
        ("id,N_dot_L,N_dot_L_light1", 'column 3 "N_dot_L_light1" repeats column 2 "N_dot_L"'),
        ("id,answer,I", 'column 3 "I" repeats column 2 "answer"'),
        ("id,r,red", 'column 3 "red" repeats column 2 "r"'),
        ("id,answer,r", 'column 2 "answer" and column 3 "r" both hold the final answer'),
        ("id,variant,version", 'column 3 "version" repeats column 2 "variant"'),
        ("student;N_hat;N_hat", 'column 3 "N_hat" repeats column 2 "N_hat"'),
    ],
)
def test_a_duplicate_column_is_an_error_on_the_header_line(tmp_path, header, piece):
    """id,N_dot_L,N_dot_L graded both columns; now nothing is graded."""
    sep = ";" if ";" in header else ","
    csv = tmp_path / "d.csv"
    csv.write_text(f"{header}\n" + sep.join(["s1", "0.7", "0.8"]) + "\n")
    one_line_error(run("check", POINT_P, "--answers", csv), f"{csv}:1: {piece}", "keep one")
    assert "s1" not in run("check", POINT_P, "--answers", csv).stdout


@pytest.mark.parametrize("header", ["id,N_dot_L,N_dot_L_light2", "id,answer,N_dot_L"])
def test_distinct_columns_still_read(tmp_path, header):
    """Light 2's N̂·L̂ is not light 1's (point P has one light: not checked, but read)."""
    csv = tmp_path / "d.csv"
    csv.write_text(f"{header}\ns1,0.7071,1\n" if "light2" not in header else
                   f"{header}\ns1,0.7071,0.5\n")
    result = run("check", POINT_P, "--answers", csv)
    assert result.exit_code in (0, 1) and "repeats" not in result.stderr
    assert "s1" in result.stdout


def test_an_answer_key_with_a_duplicate_column_is_an_error(tmp_path):
    key = tmp_path / "k-key.csv"
    key.write_text("id,variant,file,file\nv01,1,a.toml,b.toml\n")
    csv = tmp_path / "c.csv"
    csv.write_text("id,answer\nv01,1\n")
    one_line_error(run("check", key, "--answers", csv), f'{key}:1: the column "file" appears')


# 14. UTF-16 without a byte-order mark: NUL bytes, not lines of "\x00a\x00n…" -----------------
NUL = "NUL bytes: UTF-16 without a byte-order mark?"


@pytest.mark.parametrize("codec", ["utf-16-be", "utf-16-le"])
def test_a_utf16_csv_without_bom_is_one_line(tmp_path, codec):
    """Every line was '"\\x00a\\x00n…" is not an answer', exit 1."""
    csv = tmp_path / "u.csv"
    csv.write_bytes("id,answer\ns1,1.04\n".encode(codec))
    one_line_error(run("check", POINT_P, "--answers", csv), f"{csv}: not UTF-8 ({NUL})",
                   "save the CSV as UTF-8")


def test_a_utf16_csv_with_its_bom_is_still_read(tmp_path):
    csv = tmp_path / "u.csv"
    csv.write_bytes("id,answer\ns1,1.04\n".encode("utf-16"))  # Excel's "Unicode text"
    result = run("check", POINT_P, "--answers", csv, "--unclamped")
    assert result.exit_code == 0 and "1 of 1 right." in result.stdout


@pytest.mark.parametrize("how", ["utf-16-le", "nul"])
def test_a_problem_file_with_nul_bytes_is_one_line(tmp_path, how):
    from conftest import ROOT

    text = (ROOT / POINT_P).read_text(encoding="utf-8")
    path = tmp_path / "p.toml"
    path.write_bytes(text.encode(how) if how != "nul" else text.encode() + b"\x00")
    for command in ("solve", "check", "shader"):
        extra = ["--answer", "1"] if command == "check" else []
        one_line_error(run(command, path, *extra), f"{path}: not UTF-8 ({NUL})")
    result = runner.invoke(app, ["solve", "-"], input=path.read_bytes())
    one_line_error(result, f"<stdin>: not UTF-8 ({NUL})")


def test_a_utf16_roster_or_key_is_one_line(tmp_path):
    roster = tmp_path / "r.txt"
    roster.write_bytes("ana\nben\n".encode("utf-16-be"))
    out = tmp_path / "v"
    one_line_error(run("generate", POINT_P, "--roster", roster, "--out", out),
                   f"{roster}: not UTF-8 ({NUL})")
    assert not out.exists()
    key = tmp_path / "k-key.csv"
    key.write_bytes("id,variant,file\nv01,1,a.toml\n".encode("utf-16-le"))
    csv = tmp_path / "c.csv"
    csv.write_text("id,answer\nv01,1\n")
    one_line_error(run("check", key, "--answers", csv), f"{key}: not UTF-8 ({NUL})")


# 13. eval's errors name its flags, never a file's sections -----------------------------------
BASE = ["eval", "--I-a", "0.2", "--k-a", "1", "--k-d", "0.6", "--k-s", "0.4", "--n", "10",
        "--N", "0,0,1"]


@pytest.mark.parametrize(
    "flags, message",
    [
        (["--V", "0,0,1", "--light", "I_L=1 position=1,2,3"],
         '--light 1 "position" needs the surface point; give --P X,Y,Z.'),
        (["--eye", "0,0,5", "--light", "I_L=1 L=0,1,1"],
         "--eye needs --P; give --P X,Y,Z (the surface point)."),
        (["--eye", "0,0,5", "--P", "0,0,0", "--V", "0,0,1", "--light", "I_L=1 L=0,1,1"],
         "--eye given with --V; give either --V or --eye and --P."),
        (["--light", "I_L=1 L=0,1,1"],
         "phongcalc eval: missing --V; give --V X,Y,Z (toward the eye), or --eye and --P."),
    ],
)
def test_eval_errors_name_the_flags(flags, message):
    """A point light without --P said 'add "P" to [geometry]': eval has no [geometry]."""
    line = one_line_error(run(*BASE, *flags), message)
    assert line == message
    assert "[" not in line  # no [geometry], [[lights]], ... in a flag's message


@pytest.mark.parametrize(
    "old, new, message",
    [
        ("V = [0, 0, 10]", "", '[[lights]][0] "position" needs the surface point; add "P" to '
         "[geometry]."),
        ("V = [0, 0, 10]", "eye = [0, 0, 5]", '[geometry] "eye" needs "P"; add "P" to '
         "[geometry] (the surface point)."),
        ("V = [0, 0, 10]", "", '[geometry] is missing "V"; add "V" to [geometry] (toward the '
         'eye), or "eye" and "P".'),
    ],
)
def test_the_same_in_a_file_names_its_sections(tmp_path, old, new, message):
    from conftest import ROOT

    text = (ROOT / POINT_P).read_text(encoding="utf-8").replace(old, new)
    if "position" in message:  # the lecture's light as a point light
        text = text.replace("L = [-10, 0, 0]", "position = [-10, 0, 5]").replace(
            "N = [-2, 0, 2]", "N = [-2, 0, 2]\nV = [0, 0, 10]")
    path = tmp_path / "p.toml"
    path.write_text(text, encoding="utf-8")
    one_line_error(run("solve", path), f"{path}: {message}")


# 15. solve's exit status says whether each file's [expected] answer matches ------------------
def wrong_expected(tmp_path, name="wrong.toml", source=POINT_P):
    from conftest import ROOT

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
        import json

        assert [o["matches_expected"] for o in json.loads(result.stdout)] == [True, False]
    elif fmt == "text":
        assert "✗ differs from the expected I" in result.stdout
    assert run("solve", POINT_P, "-f", fmt).exit_code == 0


def test_solve_bad_input_still_exits_2_before_a_differing_answer(tmp_path):
    bad = wrong_expected(tmp_path)
    broken = tmp_path / "broken.toml"
    broken.write_text("[problem]\n", encoding="utf-8")
    result = run("solve", bad, broken)
    assert result.exit_code == 2
    assert len(result.stderr.splitlines()) == 1 and str(broken) in result.stderr


@pytest.mark.parametrize(
    "source, old, new",
    [
        ("problems/q09-grey-world-sweep.toml", "I_unclamped = [1.295, 1.295, 1.295]",
         "I_unclamped = [1.2, 1.295, 1.295]"),
    ],
)
def test_a_sweeps_differing_expected_answer_exits_1_too(tmp_path, source, old, new):
    from conftest import ROOT

    text = (ROOT / source).read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "s.toml"
    path.write_text(text.replace(old, new), encoding="utf-8")
    result = run("solve", path)
    assert result.exit_code == 1 and "✗ differs from the expected I_unclamped" in result.stdout
    assert run("solve", source).exit_code == 0


# 10 (the class): eval's numbers are quoted as typed too ---------------------------------------
@pytest.mark.parametrize(
    "flags, message",
    [
        (["--N", "1e5", "--V", "0,0,1"], "--N is 1e5; give surface normal as [x, y, z]."),
        (["--N", "1 2 3", "--V", "0,0,1"], '--N is the string "1 2 3"; give surface normal'),
        (["--N", "0,0,1", "--V", "0,0,1", "--P", "0,0,0", "--light",
          "I_L=1 position=0,0,1 spot_direction=0,0,-1 spot_cutoff=90.0000000000000000001"],
         '--light 1 "spot_cutoff" is 90.0000000000000000001; give an angle from 0 to 90'),
        (["--N", "0,0,1", "--V", "0,0,1", "--light", "I_L=1 L=0,0,1 spot_direction=0,0,-1 "
          "spot_cutoff=1e2"], '"spot_cutoff" is 1e2; give an angle'),
    ],
)
def test_eval_quotes_numbers_as_typed(flags, message):
    """'--N 1e5' said 'is 1E+5'; '--N "1 2 3"' said 'is 123'; a cut-off of 90 + 1e-19 said
    'is 90', a valid angle."""
    base = [a for a in BASE if a not in ("--N", "0,0,1")]
    one_line_error(run(*base, *flags), message)


def test_eval_still_reads_spaced_lists():
    """'1, 2, 3' is the list it always was; N = (0, 0, 1e2) is N̂ = (0, 0, 1)."""
    a = run(*BASE[:-2], "--N", "0, 0, 1e2", "--V", "0,0,1", "--light", "I_L=1 L=0,0,1", "-f",
            "json")
    b = run(*BASE, "--V", "0,0,1", "--light", "I_L=1 L=0,0,1", "-f", "json")
    assert a.exit_code == b.exit_code == 0
    import json

    assert json.loads(a.stdout)[0]["I"] == json.loads(b.stdout)[0]["I"]
