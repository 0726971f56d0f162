"""``phongcalc list``: a problem's title is text, never markup, and a sweep's answer is not its
first sample. The lecture's grey-world sweep (question 9) expects I = [1, 1, 1] at its mirror
point; its first sample is 0.595. A folder with a bad file is in ``tests/test_bad_input.py``;
here every error of a folder's files, whoever raises it (the reader or the model), names its
file.
"""

import json

import pytest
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


BROKEN = {  # file → (the line of q08 changed, what it becomes): each refused by another stage
    "syntax.toml": ("n = 50", "n = "),  # the TOML parser
    "exponent.toml": ("n = 50", "n = 1e400"),  # the model: float64 cannot take the exponent
    "normal.toml": ("N = [-2, 0, 2]", "N = [0, 0, 0]"),  # the reader of [geometry]
    "material.toml": ("[material]", "[materials]"),  # the reader of the sections
}


@pytest.mark.parametrize("fmt", ["text", "json"])
def test_every_error_of_a_listed_folder_names_its_file(tmp_path, fmt):
    """The model's out-of-range exponent was listed as "float64 cannot represent the exponent
    n = 1e+400 …", with no file: of four bad files, the reader of which is not said."""
    text = (ROOT / "problems/q08-point-p.toml").read_text(encoding="utf-8")
    for name, (old, new) in BROKEN.items():
        assert old in text
        (tmp_path / name).write_text(text.replace(old, new), encoding="utf-8")
    (tmp_path / "good.toml").write_text(text, encoding="utf-8")
    result = runner.invoke(app, ["list", str(tmp_path), "--format", fmt])
    assert result.exit_code == 2
    lines = result.stderr.splitlines()
    assert sorted(line.split(": ")[0] for line in lines) == sorted(
        str(tmp_path / name) for name in BROKEN)
    assert any("cannot represent the exponent" in line for line in lines)
    if fmt == "json":
        rows = {r["file"]: r for r in json.loads(result.stdout)["problems"]}
        for name in BROKEN:
            assert rows[name]["error"].startswith(f"{tmp_path / name}: ")
        assert rows["good.toml"]["I"] == [1, 1, 0]  # q08's answer, the lecture's
