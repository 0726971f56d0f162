"""A class's answers as a CSV (``check --answers``): what reads, and how a bad row is reported.

Spreadsheets save CSVs with a byte-order mark, in UTF-16 ("Unicode text"), with ; as separator;
a bad row is that row's error (exit 1, the other rows graded), never the whole file's. A CSV that
cannot be read at all is bad input: ``tests/test_bad_input.py``. The scene is the lecture's
point P (question 8): I = [1, 1, 0], I_unclamped = 1.04426… (1.04 within the notes' rounding).
"""

import json

import pytest
from typer.testing import CliRunner

from phongcalc.cli import app

runner = CliRunner()
POINT_P = "problems/q08-point-p.toml"


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_a_csv_with_a_bom_still_grades(tmp_path):
    """The BOM is skipped after the regular-file read; lecture Q8's I = (1, 1, 0) is right."""
    answers, out = tmp_path / "class.csv", tmp_path / "report.json"
    answers.write_bytes(b'\xef\xbb\xbfid,answer\ns1,"1,1,0"\ns2,"1,1,1"\n')
    result = run("check", POINT_P, "--answers", answers, "--out", out)
    assert result.exit_code == 1, result.output  # one wrong answer
    rows = json.loads(out.read_text())["results"]
    assert [(r["id"], r["right"]) for r in rows] == [("s1", True), ("s2", False)]


def test_a_utf16_csv_with_its_bom_is_still_read(tmp_path):
    csv = tmp_path / "u.csv"
    csv.write_bytes("id,answer\ns1,1.04\n".encode("utf-16"))  # Excel's "Unicode text"
    result = run("check", POINT_P, "--answers", csv, "--unclamped")
    assert result.exit_code == 0 and "1 of 1 right." in result.stdout


@pytest.mark.parametrize("header", ["id,N_dot_L,N_dot_L_light2", "id,answer,N_dot_L"])
def test_distinct_columns_still_read(tmp_path, header):
    """Light 2's N̂·L̂ is not light 1's (point P has one light: not checked, but read)."""
    csv = tmp_path / "d.csv"
    csv.write_text(f"{header}\ns1,0.7071,1\n" if "light2" not in header else
                   f"{header}\ns1,0.7071,0.5\n")
    result = run("check", POINT_P, "--answers", csv)
    assert result.exit_code in (0, 1) and "repeats" not in result.stderr
    assert "s1" in result.stdout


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
    report = json.loads(out.read_text())
    assert [r["id"] for r in report["results"]] == ["s6"] and report["summary"]["right"] == 1
    assert [m["line"] for m in report["summary"]["malformed"]] == [3, 4, 5]


def test_a_huge_answer_in_a_csv_row_is_that_rows_error(tmp_path):
    answers = tmp_path / "class.csv"
    answers.write_text("id,answer\nalice,1.04\ndan,1e400\n", encoding="utf-8")
    result = run("check", POINT_P, "--answers", answers, "--unclamped")
    assert result.exit_code == 1
    assert result.stderr.splitlines() == [f'{answers}:3: "1e400" is too large; give the value you '
                                          "computed."]
    assert "alice" in result.stdout


# A bad row is one bad row -------------------------------------------------------------------
GOOD_BEFORE = b'id,answer\ns1,"1,1,0"\n'  # line 2: right
GOOD_AFTER = b's3,1 1 0\ns4,"0.5,0.5,0"\n'  # right and wrong, after the bad line(s)


@pytest.mark.parametrize(
    "bad, lines, who, reason",
    [
        (b"s\x002,1", [3], "", "the id holds a NUL byte"),
        (b"s2,1.0\x004", [3], 's2', "cell 2 holds a NUL byte"),
        (b"s2,1.04\x07", [3], "s2", "cell 2 holds the control character \\x07"),
        (b"s2,\x1b[31m1", [3], "s2", "control character \\x1b"),
        (b"s2,1 \xe2\x80\xae0", [3], "s2", "control character \\u202e"),
        (b"\xe9mile,1", [3], "", "the id holds the byte \\xe9, which is not UTF-8"),
        (b"s2," + b"1" * 140_000, [3], "s2", "a cell holds more than 128 KiB"),
        (b's2,"' + b"1" * 140_000, [3], "s2", "a cell holds more than 128 KiB"),
        (b"s2,1\r04", [3], "s2", "carriage return"),
        (b's2,"1.04', [3], "s2", "a quote opened on this line is not closed"),
        (b'"Ana\nSmith",1', [3, 4], "", "quote"),  # a line break inside a cell
    ],
    ids=["nul-id", "nul-cell", "bel", "csi", "bidi", "latin-1", "oversize", "oversize-quoted",
         "cr", "open-quote", "multiline-cell"],
)
def test_an_unreadable_cell_is_that_rows_error_and_the_rest_is_graded(
    tmp_path, bad, lines, who, reason
):
    """One line a student's cell ruins is reported with its line, its id where readable and
    the reason; every other row is graded as before (point P: I = [1, 1, 0])."""
    answers, out = tmp_path / "class.csv", tmp_path / "report.json"
    answers.write_bytes(GOOD_BEFORE + bad + b"\n" + GOOD_AFTER)
    result = run("check", POINT_P, "--answers", answers, "--out", out)
    assert result.exit_code == 1, result.output
    assert "Traceback" not in result.output
    errors = result.stderr.splitlines()
    assert [e.split(":")[1].split(" ")[0] for e in errors] == [str(n) for n in lines]
    assert errors[0].startswith(f"{answers}:{lines[0]}")
    assert reason in errors[0]
    assert (f'(id "{who}")' in errors[0]) == bool(who)
    assert all(len(e) < 300 for e in errors)  # one line each, not the cell
    report = json.loads(out.read_text())
    after = 3 + len(lines)
    assert [(r["id"], r["line"], r["right"]) for r in report["results"]] == [
        ("s1", 2, True), ("s3", after, True), ("s4", after + 1, False)]
    assert [m["line"] for m in report["summary"]["malformed"]] == lines
    assert report["summary"]["unreadable"] == len(lines)


def test_only_a_file_that_is_utf16_throughout_is_taken_for_utf16():
    """A NUL at every other byte is UTF-16 whose mark was cut off (the whole file's encoding:
    tests/test_bad_input_table.py refuses it); one NUL in one student's id is that row's."""
    from phongcalc.homework.spreadsheet import utf16_order

    text = "id,answer\ns1,1.04\ns2,0.5443\n"
    assert utf16_order(text.encode("utf-16-le")) == "utf-16-le"
    assert utf16_order(text.encode("utf-16-be")) == "utf-16-be"
    assert utf16_order(text.encode("utf-8")) is None
    assert utf16_order(b"id,answer\ns1,1\ns\x002,1\n") is None
    assert utf16_order(b"id,answer\n" + b"s\x00,1\n" * 3) is None  # NULs, all at one parity


def test_a_quote_left_open_on_the_last_line_is_that_rows_error(tmp_path):
    answers = tmp_path / "class.csv"
    answers.write_bytes(GOOD_BEFORE + b's2,"1')  # no line end either
    result = run("check", POINT_P, "--answers", answers)
    assert result.exit_code == 1 and "1 of 1 right." in result.stdout
    assert result.stderr.splitlines() == [
        f'{answers}:3 (id "s2"): a quote opened on this line is not closed on it; close it, or '
        "remove it."
    ]
