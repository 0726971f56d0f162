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
