"""Warnings: one line on stderr each, a key in JSON, the answer still given (exit 0).

A warning says something true of an answer that is still right: the eye behind the surface
(N̂·V̂ < 0), a coefficient above 1. The scenes are lecture Q8's point P (I = [1, 1, 0], which
faces the eye) and variations of it, with the values stated beside each.
"""

import json

import pytest
from typer.testing import CliRunner

from conftest import ROOT
from phongcalc.cli import app

runner = CliRunner()
POINT_P = "problems/q08-point-p.toml"
POINT_P_TEXT = (ROOT / POINT_P).read_text(encoding="utf-8")

BACK_FACE = """[problem]
title = "eye behind"
[ambient]
I_a = 0.2
[material]
k_a = 0.5
k_d = 0.5
k_s = 0.5
n = 10
[geometry]
N = [0, 0, 1]
V = [0, 1, -1]
[[lights]]
I_L = 1
L = [0, 0, 1]
"""


@pytest.fixture
def back_face(tmp_path):
    """N·V = −1 < 0: the eye is behind the surface."""
    path = tmp_path / "back.toml"
    path.write_text(BACK_FACE)
    return path


@pytest.mark.parametrize("command", [["solve", "-p", "all"], ["compare"]])
def test_the_back_face_warning_in_the_precision_table_and_compare(back_face, command,
                                                                  monkeypatch):
    import phongcalc.answers.bench as bench

    real = bench.compare_modes  # every mode, timed once each (the table's times are not tested)
    monkeypatch.setattr(bench, "compare_modes", lambda p: real(p, repeats=1))
    words = "the eye is behind the surface"
    result = runner.invoke(app, [*command[:1], str(back_face), *command[1:]])
    assert result.exit_code == 0, result.output
    squeezed = "".join(result.stdout.split())  # rich wraps the table's lines, even in a path
    assert words in result.stderr and f"Warning:{back_face}" in squeezed
    result = runner.invoke(app, [*command[:1], str(back_face), *command[1:], "-f", "json"])
    data = json.loads(result.stdout)  # the JSON stays clean, the warning is a key
    warnings = (data[0] if isinstance(data, list) else data)["warnings"]
    assert len(warnings) == 1 and words in warnings[0]
    if command != ["compare"]:
        return
    front = runner.invoke(app, [*command[:1], POINT_P, *command[1:], "-f", "json"])
    data = json.loads(front.stdout)
    assert (data[0] if isinstance(data, list) else data)["warnings"] == []  # lecture Q8 faces
    assert "behind" not in front.stderr


def test_the_eye_behind_the_surface_is_warned_in_every_format(tmp_path):
    path = tmp_path / "back.toml"
    path.write_text("""
[problem]
title = "back face"
[ambient]
I_a = 0.2
[material]
k_a = 0.5
k_d = 0.6
k_s = 0.7
n = 10
[[lights]]
I_L = 1
L = [0, 0, 1]
[geometry]
N = [0, 0, 1]
V = [0, 1, -1]
""")

    def solve_json(path):
        result = runner.invoke(app, ["solve", str(path), "-f", "json"])
        assert result.exit_code == 0, result.output
        return json.loads(result.stdout)[0]

    out = solve_json(path)
    assert any("behind the surface" in w for w in out["warnings"])
    for fmt in ("text", "markdown", "latex", "json"):
        result = runner.invoke(app, ["solve", str(path), "-f", fmt])
        assert result.exit_code == 0
        assert "behind the surface (N̂·V̂ < 0)" in result.stderr
    # An eye in front says nothing of the kind.
    path.write_text(path.read_text().replace("V = [0, 1, -1]", "V = [0, 1, 1]"))
    assert not solve_json(path)["warnings"]


@pytest.mark.parametrize("how", ["file", "flags"])
def test_a_coefficient_above_one_is_allowed_with_a_one_line_warning(tmp_path, how):
    if how == "file":
        text = POINT_P_TEXT.replace("k_d = [0.6, 0.6, 0]", "k_d = [0.6, 1.5, 0]")
        text = text[: text.index("[expected]")]  # its answer is no longer point P's (exit 1)
        path = tmp_path / "bad.toml"
        path.write_text(text, encoding="utf-8")
        result = runner.invoke(app, ["solve", str(path), "-p", "float64", "-f", "json"])
        place = f'{path}: [material] "k_d"'
    else:
        flags = ["--I-a", "0.2", "--k-a", "0.6,0.6,0", "--k-d", "0.6,1.5,0", "--k-s", "0.5,0.5,0",
                 "--n", "50", "--N", "-2,0,2", "--V", "0,0,10", "--light", "I_L=1,1,1 L=-10,0,0"]
        result = runner.invoke(app, ["eval", "-p", "float64", *flags, "-f", "json"],
                               prog_name="phongcalc")
        place = "--k-d"
    assert result.exit_code == 0, result.output
    assert result.stderr.splitlines() == [
        f"warning: {place} is above 1 in a channel: the surface gives out more light than it "
        "receives."
    ]
    assert result.stdout.lstrip().startswith("[")  # the JSON on stdout stays clean


def test_a_wrong_colour_names_a_precision_that_is_enough():
    """big60 (R̂·V̂ = 1 − ε with ε ≈ 1e-120, n = 1e122): mp:50 rounds the highlight to black;
    the true colour (the oracle's, 8 bits a channel) is #939393. The warning names a precision
    that gives that colour, and solving at it gives it with no warning (the old wording sent
    the reader to mp:50, the precision that was wrong)."""
    import re

    import oracle

    path = str(ROOT / "tests/data/big60.toml")
    truth = oracle.shade(path, 600).I
    true_code = "".join(f"{round(255 * float(x)):02x}" for x in truth)
    result = runner.invoke(app, ["solve", path, "-p", "mp:50", "-f", "json"])
    assert result.exit_code == 0, result.output
    (warning,) = json.loads(result.stdout)[0]["warnings"]
    assert f"is not the true one, #{true_code}" in warning and "mp:50." not in warning
    suggested = re.search(r"choose exact or (mp:\d+)", warning).group(1)
    assert int(suggested[3:]) > 50
    again = json.loads(runner.invoke(app, ["solve", path, "-p", suggested, "-f", "json"]).stdout)
    assert again[0]["warnings"] == []
    assert [round(255 * x) for x in again[0]["I"]] == [round(255 * float(x)) for x in truth]
