"""``phongcalc list``: a problem's title is text, never markup, and a sweep's answer is not its
first sample. The lecture's grey-world sweep (question 9) expects I = [1, 1, 1] at its mirror
point; its first sample is 0.595. A folder with a bad file is in ``tests/test_bad_input.py``.
"""

from typer.testing import CliRunner

from conftest import ROOT
from phongcalc.cli import app

runner = CliRunner()


def test_list_a_title_with_brackets_is_text_not_markup(tmp_path):
    """Was rich.errors.MarkupError for a title holding "[/b]"."""
    text = (ROOT / "problems/q08-point-p.toml").read_text(encoding="utf-8")
    old = 'title = "Colour of point P"'
    assert old in text
    (tmp_path / "p.toml").write_text(text.replace(old, 'title = "a [/b] c [bold]x"'),
                                     encoding="utf-8")
    result = runner.invoke(app, ["list", str(tmp_path)])
    assert result.exit_code == 0, result.stderr
    assert "[/b]" in result.stdout


def test_list_does_not_show_a_sweeps_first_point_as_its_answer():
    """q09's sweep expects I = [1, 1, 1] (the mirror point); list showed [0.595, …] beside it."""
    result = runner.invoke(app, ["list"], env={"COLUMNS": "200"})
    assert result.exit_code == 0
    [row] = [line for line in result.stdout.splitlines() if "q09-grey-world-sweep" in line]
    assert "0.595" not in row and "sweep: see phongcalc solve" in row
