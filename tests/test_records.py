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
from test_bad_input import refused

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
        refused(result, "missing section [ambient]", quiet_stdout=False)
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


# The printer layer: one printer per format, one method per record ------------------------------
RECORD_CLASSES = ("Outcomes", "Failure", "Derivation", "SweepAnswer", "SphereAnswer", "Listing")


@pytest.mark.parametrize("fmt", ["text", "markdown", "latex", "json", "csv"])
def test_every_printer_prints_every_record(fmt):
    """A printer of each format has a _print_ method for each record solve and list give."""
    from phongcalc.printers.base import printer_for

    printer = printer_for(fmt)
    missing = [c for c in RECORD_CLASSES if not hasattr(printer, f"_print_{c}")]
    assert missing in ([], ["Outcomes"]), missing  # CSV and JSON: Outcomes where it applies


def test_no_record_prints_itself():
    """The records hold values: no method of theirs returns text of a format."""
    from phongcalc.answers.sphere import SphereAnswer
    from phongcalc.answers.sweep import SweepAnswer
    from phongcalc.explain.steps import Derivation

    for record in (Derivation, SweepAnswer, SphereAnswer):
        own = set(vars(record))
        assert not own & {"markdown", "latex", "rich_text", "json_object", "_repr_markdown_",
                          "_repr_latex_", "__str__"}, record


def test_the_protocol_of_every_solve_record():
    """.I, .warnings and the display methods, for a point, a sweep and a sphere alike."""
    import phongcalc

    for name in ("q08-point-p", "q09-grey-world-sweep", "s03-sphere-darkest"):
        record = phongcalc.solve(f"problems/{name}.toml")
        assert len(record.I) == 3 and all(isinstance(x, float) for x in record.I)
        assert isinstance(record.warnings, tuple)
        assert record._repr_markdown_().startswith("## ")
        assert record._repr_latex_().startswith("$$\\begin{aligned}")
        assert str(record).splitlines()[0] == record.problem.title if hasattr(
            record, "problem") else str(record).startswith(record.title)


def test_the_csv_of_a_sweep_is_what_solve_csv_writes(tmp_path):
    from typer.testing import CliRunner

    from phongcalc.answers.sweep import solve_sweep
    from phongcalc.cli import app
    from phongcalc.input.toml import load_problem
    from phongcalc.printers.base import printer_for

    path = "problems/q09-grey-world-sweep.toml"
    result = CliRunner().invoke(app, ["solve", path, "--csv", str(tmp_path / "q9.csv")])
    assert result.exit_code == 0, result.output
    answer = solve_sweep(load_problem(path), "exact")
    written = (tmp_path / "q9.csv").read_bytes().decode("utf-8")
    assert written == printer_for("csv").doprint(answer) and written.count("\r\n") == 202


def test_csv_of_several_files_is_one_table_of_values():
    import csv
    import io

    from phongcalc.answers.outcomes import Failure, Outcomes
    from phongcalc.api import solve
    from phongcalc.printers.base import printer_for

    d = solve("problems/q08-point-p.toml", "float64")
    text = printer_for("csv").doprint(Outcomes((d, Failure("bad.toml", "bad.toml: no [ambient]"))))
    rows = list(csv.reader(io.StringIO(text)))
    assert rows[0] == ["file", "key", "light", "r_or_value", "g", "b", "error", "text"]
    assert ["problems/q08-point-p.toml", "I", "", "1.0", "1.0", "0.0", "0.0", "[1, 1, 0]"] in rows
    assert rows[-1][:2] == ["bad.toml", "error"]


def test_the_text_printer_gives_plain_text_or_a_renderable():
    from phongcalc.api import solve
    from phongcalc.printers.base import printer_for

    d = solve("problems/q08-point-p.toml")
    plain = printer_for("text").doprint(d)
    assert plain == str(d) and "\x1b" not in plain
    from rich.cells import cell_len

    assert max(cell_len(line) for line in plain.splitlines()) <= 100
    assert hasattr(printer_for("text", terminal=True).doprint(d), "__rich_console__")
    narrow = printer_for("text", width=60).doprint(d)
    assert max(cell_len(line) for line in narrow.splitlines()) <= 60


@pytest.mark.parametrize("precision", ["exact", "float64"])
def test_a_derivations_steps_and_values_cannot_change_and_copy_when_changed(precision):
    """A Step, its Args and its Value are immutable (a value a given shares between steps
    cannot be changed under another step); ``_replace`` makes a changed copy, as the handout
    printer's rounded inputs and a triangle's renamed steps are made."""
    import phongcalc

    d = phongcalc.solve("problems/q08-point-p.toml", precision)
    step = next(s for s in d.steps if s.key == "N_dot_L")
    for record, name in ((step, "key"), (step.args[0], "value"), (step.value, "text")):
        with pytest.raises(AttributeError):
            setattr(record, name, None)
    shown = step.value.text  # the lecture's √2/2: exactly, or its float64 to 10⁻¹⁵
    assert (shown == "√2/2") if precision == "exact" else abs(float(shown) - 0.5**0.5) < 1e-15
    copy = step._replace(value=step.value._replace(text="0.7071"))
    assert (copy.value.text, copy.key, copy.args) == ("0.7071", "N_dot_L", step.args)
    assert step.value.text == shown == d.value("N_dot_L", light=0).text
