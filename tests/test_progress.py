"""Progress of long work: a transient line on a terminal's stderr, never in captured output."""

import io
import time

import numpy as np
import pytest
from rich.console import Console
from typer.testing import CliRunner

from phongcalc import progress
from phongcalc.cli import app

runner = CliRunner()
SPHERE = "problems/s03-sphere-darkest.toml"


@pytest.fixture
def fake_terminal(monkeypatch):
    """stderr as a terminal (a rich Console forced to one, into a StringIO); lines at once."""
    screen = io.StringIO()
    monkeypatch.setattr(progress, "terminal_console",
                        lambda: Console(file=screen, force_terminal=True, width=120))
    monkeypatch.setattr(progress, "AFTER", 0)
    return screen


def test_long_work_shows_a_line_and_erases_it(fake_terminal):
    with progress.working("counting sheep", total=4) as tick:
        for _ in range(4):
            tick.advance()
            time.sleep(0.02)
    shown = fake_terminal.getvalue()
    assert "counting sheep" in shown
    assert progress.Display.progress is None and progress.Display.depth == 0  # stopped


def test_nothing_shows_before_the_work_takes_half_a_second(monkeypatch):
    screen = io.StringIO()
    monkeypatch.setattr(progress, "terminal_console",
                        lambda: Console(file=screen, force_terminal=True, width=120))
    assert progress.AFTER == 0.5
    with progress.working("quick", total=2) as tick:
        tick.advance(2)
    assert screen.getvalue() == ""


def test_no_terminal_no_line(monkeypatch):
    class TTY(io.StringIO):
        def isatty(self):
            return True

    monkeypatch.setattr("sys.stderr", TTY())
    monkeypatch.delenv("PHONGCALC_PROGRESS", raising=False)
    assert progress.terminal_console() is not None
    monkeypatch.setenv("PHONGCALC_PROGRESS", "0")  # the switch off
    assert progress.terminal_console() is None
    monkeypatch.delenv("PHONGCALC_PROGRESS")
    monkeypatch.setattr("sys.stderr", io.StringIO())  # a pipe, a file: no terminal
    assert progress.terminal_console() is None


def test_an_image_shows_its_chunks_and_is_the_same_without(fake_terminal, monkeypatch):
    from phongcalc import load_problem
    from phongcalc.pictures.image import render_sphere

    problem = load_problem(SPHERE)
    with_line = render_sphere(problem, 96, "float32")
    assert "shading" in fake_terminal.getvalue() and "points (float32)" in fake_terminal.getvalue()
    monkeypatch.setattr(progress, "terminal_console", lambda: None)
    assert np.array_equal(with_line, render_sphere(problem, 96, "float32"))


@pytest.mark.parametrize("args", [
    ["solve", SPHERE, "-f", "json"],
    ["solve", "problems/q08-point-p.toml"],
    ["render", SPHERE, "--size", "24", "--force", "--out"],
])
def test_command_output_is_byte_identical_with_and_without_progress(args, fake_terminal,
                                                                    monkeypatch, tmp_path):
    png = tmp_path / "s.png"
    args = [*args, str(png)] if args[-1] == "--out" else args
    shown = runner.invoke(app, args)
    assert shown.exit_code == 0, shown.output
    picture = png.read_bytes() if png.exists() else None
    assert fake_terminal.getvalue()  # a line was up (at once, AFTER = 0)
    monkeypatch.setattr(progress, "terminal_console", lambda: None)
    plain = runner.invoke(app, args)
    assert shown.stdout_bytes == plain.stdout_bytes and shown.stderr_bytes == plain.stderr_bytes
    assert picture == (png.read_bytes() if png.exists() else None)


def test_captured_output_never_has_a_line(monkeypatch, tmp_path):
    """Under CliRunner (as in any pipe) stderr is no terminal: nothing, even for long work."""
    monkeypatch.setattr(progress, "AFTER", 0)
    out = str(tmp_path / "a.png")
    result = runner.invoke(app, ["render", SPHERE, "--size", "24", "--out", out])
    assert result.exit_code == 0, result.output
    assert "rendering" not in result.stderr and "shading" not in result.stderr


def test_a_mesh_read_and_rasterised_with_a_line(fake_terminal, tmp_path):
    from phongcalc import load_problem
    from phongcalc.input.obj import read_obj
    from phongcalc.pictures.mesh import render_mesh

    obj = tmp_path / "t.obj"
    obj.write_text("v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n")
    render_mesh(load_problem(SPHERE), read_obj(obj), 16)
    shown = fake_terminal.getvalue()
    assert "reading" in shown and "rasterising 1 triangles" in shown


def test_the_line_comes_once_the_work_has_taken_long_enough(monkeypatch):
    screen = io.StringIO()
    monkeypatch.setattr(progress, "terminal_console",
                        lambda: Console(file=screen, force_terminal=True, width=120))
    monkeypatch.setattr(progress, "AFTER", 0.05)
    with progress.working("slow work"):
        time.sleep(0.5)  # ten times AFTER: the timer's thread has shown the line
    assert "slow work" in screen.getvalue()


def test_the_exact_budget_has_its_line(fake_terminal):
    """sympy's exact arithmetic runs under the budget, with its line (Blinn-Phong: a point the
    sympy-free path of phongcalc.model.surds leaves to sympy)."""
    from dataclasses import replace

    from phongcalc import load_problem
    from phongcalc.model import engine

    blinn = replace(load_problem("problems/q08-point-p.toml"), model="blinn-phong")
    shading, notes = engine.shade_exact(blinn)
    assert notes == ()
    assert f"exact arithmetic (budget {engine.EXACT_BUDGET:g} s)" in fake_terminal.getvalue()


def test_the_sympy_free_exact_point_is_quick_and_shows_no_line(fake_terminal):
    from phongcalc import load_problem
    from phongcalc.model import engine

    shading, notes = engine.shade_exact(load_problem("problems/q08-point-p.toml"))
    assert notes == () and type(shading.arith).__name__ == "FastExactArith"
    assert fake_terminal.getvalue() == ""


def test_in_a_pipe_long_work_that_asks_for_lines_gets_one_per_tenth(monkeypatch):
    """``lines=True`` (generate's): with no terminal, a line on stderr per 10 % of the total,
    once the work has taken AFTER; none without ``lines``, none with PHONGCALC_PROGRESS=0."""
    pipe = io.StringIO()
    monkeypatch.setattr("sys.stderr", pipe)
    monkeypatch.setattr(progress, "AFTER", 0)
    monkeypatch.delenv("PHONGCALC_PROGRESS", raising=False)
    with progress.working("counting sheep", total=40, lines=True) as tick:
        for _ in range(40):
            tick.advance()
    lines = pipe.getvalue().splitlines()
    assert [line.split(" (")[0] for line in lines] == [
        f"counting sheep: {p} %" for p in range(10, 101, 10)
    ]
    assert all(line.endswith(" s)") or line.endswith(" ms)") or line.endswith(" µs)")
               for line in lines)
    pipe.seek(0), pipe.truncate()
    with progress.working("quiet", total=40) as tick:
        tick.advance(40)
    monkeypatch.setenv("PHONGCALC_PROGRESS", "0")
    with progress.working("off", total=40, lines=True) as tick:
        tick.advance(40)
    assert pipe.getvalue() == ""


def test_lines_wait_for_the_work_to_take_half_a_second(monkeypatch):
    pipe = io.StringIO()
    monkeypatch.setattr("sys.stderr", pipe)
    monkeypatch.delenv("PHONGCALC_PROGRESS", raising=False)
    assert progress.AFTER == 0.5
    with progress.working("quick", total=10, lines=True) as tick:
        tick.advance(10)
    assert pipe.getvalue() == ""


def test_generate_in_a_pipe_shows_its_tenths_and_prints_the_same(monkeypatch, tmp_path):
    """generate's lines go to stderr only: stdout and every file are the same without them."""
    monkeypatch.setattr(progress, "AFTER", 0)
    args = ["generate", "q08-point-p", "--count", "5", "--seed", "2"]
    shown = runner.invoke(app, [*args, "--out", str(tmp_path / "a")], env={"COLUMNS": "200"})
    assert shown.exit_code == 0, shown.output
    lines = shown.stderr.splitlines()
    assert lines[-1].startswith("generate q08-point-p (bundled), 5 variants: 100 % (")
    assert len(lines) == 10  # drawing 5 and writing 5: a line per 10 %
    plain = runner.invoke(app, [*args, "--out", str(tmp_path / "b")],
                          env={"COLUMNS": "200", "PHONGCALC_PROGRESS": "0"})
    assert plain.stderr == ""
    assert shown.stdout.replace(str(tmp_path / "a"), "") == plain.stdout.replace(
        str(tmp_path / "b"), "")
    for f in (tmp_path / "a").iterdir():
        assert f.read_bytes() == (tmp_path / "b" / f.name).read_bytes()


def test_generate_on_a_terminal_shows_a_bar(fake_terminal, tmp_path):
    from phongcalc import load_problem
    from phongcalc.homework.generate import write_variants

    write_variants(load_problem("problems/q08-point-p.toml"), 2, 1, tmp_path / "v")
    assert "generate q08-point-p.toml, 2 variants" in fake_terminal.getvalue()  # as given
    assert progress.Display.progress is None  # erased, stopped
