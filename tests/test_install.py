"""phongcalc as an installed command: package data, help conventions, stdin, output that adapts.

A student runs phongcalc from their own folder, not from a checkout: these tests change the
working folder to an empty one and check that the lecture's problems, the demo's templates and
the meshes come from the package. Building the wheel and installing it into a fresh venv is slow,
so ``.ci/run`` does that (and runs the same commands from a temporary folder), not pytest.
"""

from __future__ import annotations

import base64
import hashlib
import json
import os
import re
import subprocess
import sys
from importlib import metadata
from importlib.util import module_from_spec, spec_from_file_location
from pathlib import Path

import numpy as np
import pytest
import typer.main
from typer.testing import CliRunner

from conftest import PROBLEMS, ROOT
from phongcalc import __version__
from phongcalc.cli import ORDER, app
from phongcalc.input.bundled import bundled_meshes, bundled_problems, package_folder, template_text

runner = CliRunner()
# Neither a forced terminal nor a forced width from the environment the tests run in.
PLAIN = {"FORCE_COLOR": None, "TTY_COMPATIBLE": None, "NO_COLOR": None, "COLUMNS": None}


def run(*args, env=None, input=None):
    return runner.invoke(app, [str(a) for a in args], env={**PLAIN, **(env or {})}, input=input)


@pytest.fixture
def elsewhere(tmp_path, monkeypatch):
    """An empty folder outside the checkout, as the working folder."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def solved_json(*args, **kw) -> list[dict]:
    result = run("solve", *args, "-f", "json", **kw)
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


# Package data --------------------------------------------------------------------------------
def test_the_package_carries_the_lecture_problems_and_the_demo_templates():
    """One copy in the repository: the package's files are problems/ and demo/*.html."""
    assert [p.name for p in bundled_problems()] == [p.name for p in PROBLEMS]
    for p in bundled_problems():
        assert p.read_bytes() == (ROOT / "problems" / p.name).read_bytes()
    for name in ("page.html", "check.html", "view-three.html", "view-webgl2.html", "webgl2.js"):
        assert template_text(name) == (ROOT / "demo" / name).read_text(encoding="utf-8")
    assert {p.name for p in bundled_meshes()} == {"teapot.obj", "torus.obj"}


@pytest.mark.parametrize("columns", [20, 30, 60, 120])
def test_list_from_another_folder_shows_every_bundled_problem_whole(elsewhere, columns):
    from phongcalc.input.toml import load_problem

    result = run("list", env={"COLUMNS": str(columns)})
    assert result.exit_code == 0, result.output
    flat = " ".join(result.output.replace("│", " ").split())
    assert "shipped with phongcalc" in flat
    for p in bundled_problems():  # the name one types, never cut with "…", at any width
        if columns > len(p.name):  # whole on its line
            assert re.search(rf"(^|[\s│]){re.escape(p.name)}[\s│]", result.output, re.M), p.name
        else:  # folded onto the next line, every character kept
            assert p.name in result.output.replace("\n", "")
        if columns < 90:  # too narrow for five columns: a block per problem, nothing dropped
            assert f"title: {load_problem(p).title}" in flat
    assert "…" not in result.output
    assert ("┃ file" in result.output) == (columns >= 90)


def test_the_installed_console_script_lists_from_another_folder(elsewhere):
    """The console script of this venv, as a student runs it (no CliRunner in between)."""
    exe = Path(sys.executable).with_name("phongcalc")
    env = {k: v for k, v in os.environ.items() if k not in PLAIN}
    proc = subprocess.run(
        [exe, "list"], capture_output=True, text=True, cwd=elsewhere, env=env, check=False
    )
    assert proc.returncode == 0, proc.stderr
    assert all(p.name in proc.stdout for p in bundled_problems())


@pytest.mark.parametrize("name", ["q08-point-p", "q08-point-p.toml", "problems/q08-point-p.toml"])
def test_a_bare_name_solves_the_bundled_problem(elsewhere, name):
    """Lecture Q8 from any folder: I = [1, 1, 0], as the file's [expected] says."""
    [out] = solved_json(name)
    assert out["I"] == [1, 1, 0] and out["matches_expected"]
    assert out == solved_json(package_folder("problems") / "q08-point-p.toml")[0]


def test_a_file_of_that_name_wins_over_the_bundled_one(elsewhere):
    text = (ROOT / "problems" / "q08-point-p.toml").read_text(encoding="utf-8")
    text = text.replace("I_a = [0.2, 0.2, 0.2]", "I_a = [0, 0, 0]")
    assert "I_a = [0, 0, 0]" in text
    text = text[: text.index("[expected]")]  # no ambient: not point P's answer (solve exits 1)
    (elsewhere / "q08-point-p.toml").write_text(text, encoding="utf-8")
    [mine] = solved_json("q08-point-p.toml")
    [bundled] = solved_json("q08-point-p")
    assert mine["file"] == "q08-point-p.toml" and mine != bundled


def test_every_command_takes_a_bundled_name(elsewhere):
    assert run("check", "q08-point-p", "--answer", "1,1,0").exit_code == 0
    assert run("check", "q08-point-p", "--answer", "0.5,1,0").exit_code == 1
    assert "#version 300 es" in run("shader", "q08-point-p").stdout
    assert "Phong (lecture)" in run("compare", "q08-point-p").stdout
    assert run("demo", "q08-point-p", "--out", "page").exit_code == 0
    assert (elsewhere / "page" / "index.html").is_file()


# Standard input ------------------------------------------------------------------------------
def test_solve_dash_reads_the_problem_from_standard_input(elsewhere):
    text = (ROOT / "problems" / "q08-point-p.toml").read_text(encoding="utf-8")
    [piped] = solved_json("-", input=text)
    [named] = solved_json(ROOT / "problems" / "q08-point-p.toml")
    assert piped["file"] == "<stdin>"
    assert {**piped, "file": None} == {**named, "file": None}


# Help conventions ------------------------------------------------------------------------------
def test_version_long_and_short():
    for flag in ("--version", "-V"):
        result = run(flag)
        assert result.exit_code == 0
        assert result.output == f"phongcalc {__version__}\n"
    assert metadata.version("phongcalc") == __version__  # pyproject.toml reads the same number


def test_the_command_list_is_in_the_students_order_with_whole_descriptions():
    result = run("--help")
    assert result.exit_code == 0
    commands = result.output.split("Commands:")[1].split("Examples:")[0]
    names = re.findall(r"^  (\w+)  ", commands, re.M)
    assert names[: len(ORDER)] == list(ORDER)  # later commands (explore) follow them
    assert "..." not in commands and "…" not in commands
    flat = " ".join(commands.split())
    group = typer.main.get_command(app)
    for name in ORDER:  # each one-line description in full: the help's first paragraph
        first = " ".join(group.commands[name].help.split("\n\n")[0].split())
        assert f"{name} {first}" in flat


def test_completion_is_offered():
    result = run("--help")
    assert "--install-completion" in result.output and "--show-completion" in result.output
    # What the shell asks for as one types "phongcalc so<TAB>" (bash's protocol).
    exe = Path(sys.executable).with_name("phongcalc")
    env = {**os.environ, "_PHONGCALC_COMPLETE": "complete_bash"}
    env |= {"COMP_WORDS": "phongcalc so", "COMP_CWORD": "1"}
    proc = subprocess.run([exe], capture_output=True, text=True, env=env, check=False)
    assert proc.stdout.split() == ["solve"]


@pytest.mark.parametrize("command", ORDER)
def test_every_command_has_examples_readable_metavars_and_short_help(command):
    long, short = run(command, "--help"), run(command, "-h")
    assert long.exit_code == 0 and long.output == short.output
    text = long.output
    assert "Examples:" in text
    examples = text.split("Examples:")[1].split("Arguments:")[0].split("Options:")[0]
    assert f"phongcalc {command}" in examples
    for unreadable in ("<list[", "<str>", "<path>", "<int>", "<float>", "{"):
        assert unreadable not in text, (command, unreadable)


def test_generate_shows_its_defaults():
    text = run("generate", "--help").output
    flat = " ".join(text.split())
    for default in ("[default: 0]", "[default: variants]"):  # --seed, --out
        assert default in flat
    assert re.search(r"--count COUNT .*\(default 1\b", flat)  # said in words: it depends


def test_solve_shows_file_dot_dot_dot():
    text = run("solve", "--help").output
    assert "Usage: phongcalc solve [OPTIONS] FILE..." in text
    assert "\n  FILE...  " in text


# Output that adapts to where it goes -----------------------------------------------------------
S04 = "s04-sphere-brightest"


def test_render_in_a_terminal_draws_true_colour_half_blocks(elsewhere):
    result = run("render", S04, "--size", "8", env={"FORCE_COLOR": "1"})
    assert result.exit_code == 0, result.output
    assert result.output.count("▀") == 32  # 8 columns × 8 rows / 2 rows per character
    assert "\x1b[38;2;" in result.output  # 24-bit colour


def test_render_with_no_color_draws_a_character_ramp(elsewhere):
    from phongcalc.input.toml import load_problem
    from phongcalc.pictures.image import RAMP, preview_ramp, render_sphere

    result = run("render", S04, "--size", "9", env={"FORCE_COLOR": "1", "NO_COLOR": "1"})
    assert result.exit_code == 0, result.output
    assert "\x1b" not in result.output and "▀" not in result.output
    lines = result.output.rstrip("\n").split("\n")
    assert len(lines) == 5 and all(len(line) == 9 for line in lines)  # 9 rows: 5 pairs
    assert set(result.output) <= set(RAMP + "\n")
    problem = load_problem(package_folder("problems") / f"{S04}.toml")
    assert result.output.rstrip("\n") == preview_ramp(render_sphere(problem, 9))


def test_the_ramp_is_the_bt709_luminance_of_each_pair_of_rows():
    """Lecture Q4's centre colour [1, 1, 0] (clamped from 1.22): Y = 0.2126 + 0.7152 = 0.9278,
    step round(0.9278·9) = 8 of 0–9, "%"; black " ", white "@"; grey 0.4, step 3.6 → 4, "="."""
    from phongcalc.pictures.image import preview_ramp

    pixels = np.array([[[1.22, 1.22, 0], [0, 0, 0], [1, 1, 1], [0.4, 0.4, 0.4]]] * 2)
    assert preview_ramp(pixels) == "% @="
    # One row pair averages: black over white is grey 0.5, step 4.5 → 4 (round half to even).
    assert preview_ramp(np.array([[[0, 0, 0]], [[1, 1, 1]]])) == "="
    assert preview_ramp(np.ones((3, 1, 3))) == "@\n="  # an odd row pairs with black


def test_compare_stacks_below_the_terminal_width(elsewhere):
    wide = run("compare", "q08-point-p")  # a pipe: whole rows, as before
    row = next(line for line in wide.output.splitlines() if line.startswith("Phong (lecture)"))
    assert len(row) > 120 and "255 255   0" in row
    narrow = run("compare", "q08-point-p", env={"COLUMNS": "100"})
    assert narrow.exit_code == 0
    assert max(len(line) for line in narrow.output.splitlines()) <= 100
    # The same numbers, a line per column: lecture Q8's ambient, 0.2·0.6 = 0.12 per lit channel.
    block = narrow.output.split("Phong (lecture)\n")[1].split("\n\n")[0]
    assert "  ambient        0.1200 0.1200 0.0000" in block
    assert "  8-bit          255 255   0" in block


# The demo's three.js -----------------------------------------------------------------------------
def test_three_is_pinned_to_the_version_demo_installs():
    from phongcalc.gpu.demo import THREE_VERSION

    package = json.loads((ROOT / "demo" / "package.json").read_text(encoding="utf-8"))
    lock = json.loads((ROOT / "demo" / "package-lock.json").read_text(encoding="utf-8"))
    assert package["dependencies"]["three"] == THREE_VERSION
    assert lock["packages"]["node_modules/three"]["version"] == THREE_VERSION


def test_the_integrity_hashes_are_those_of_the_npm_package_files():
    """SRI: "sha384-" + base64 of the SHA-384 digest of each file the page loads."""
    from phongcalc.gpu.demo import THREE_FILES

    three = ROOT / "demo" / "node_modules" / "three"
    if not (three / "build" / "three.module.js").is_file():
        if os.environ.get("PHONGCALC_REQUIRE_BROWSER"):
            pytest.fail("three.js is not installed (npm ci --prefix demo)")
        pytest.skip("three.js is not installed (npm ci --prefix demo); .ci/run installs it")
    for name, sri in THREE_FILES.items():
        digest = hashlib.sha384((three / name).read_bytes()).digest()
        assert sri == "sha384-" + base64.b64encode(digest).decode("ascii"), name


# The shipped meshes ------------------------------------------------------------------------------
def make_meshes():
    spec = spec_from_file_location("make_meshes", ROOT / "tools" / "make_meshes.py")
    module = module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_shipped_meshes_are_what_the_script_writes(tmp_path, monkeypatch):
    tool = make_meshes()
    monkeypatch.setattr(tool, "OUT", tmp_path)
    tool.main()
    for name in ("teapot.obj", "torus.obj"):
        assert (tmp_path / name).read_bytes() == (package_folder("meshes") / name).read_bytes()


def test_the_teapot_passes_through_the_corners_of_newells_patches():
    """A Bézier patch interpolates its four corner control points (segments = 1: the corners)."""
    tool = make_meshes()
    points, normals, _ = tool.teapot(segments=1)
    numbers = [float(x) for x in tool.VERTICES.split()]
    control = np.reshape(numbers, (-1, 3))
    patches = [[int(i) for i in line.split(",")] for line in tool.PATCHES.strip().splitlines()]
    corners = np.array([[control[p[k]] for k in (0, 3, 12, 15)] for p in patches])
    x, y, z = corners[..., 0], corners[..., 1], corners[..., 2]
    expected = np.stack([x, z - 3.15 / 2, -y], axis=-1)  # z up → y up, as the script says
    assert np.allclose(np.reshape(points, (32, 4, 3)), expected, atol=1e-12)
    assert np.allclose(np.linalg.norm(normals, axis=-1), 1)


def test_the_teapot_normals_point_out_of_the_pot():
    """Around the body's widest band (|y| < 0.4, away from the handle and the spout), the
    normal leans away from the axis: its radial part is positive."""
    from phongcalc.input.obj import read_obj

    mesh = read_obj(package_folder("meshes") / "teapot.obj")
    P = mesh.vertices[mesh.triangles.ravel()]
    N = mesh.normals[mesh.corner_normals.ravel()]
    band = (np.abs(P[:, 1]) < 0.4) & (np.abs(P[:, 0]) < 1.5)
    assert band.sum() > 100
    assert np.all(N[band, 0] * P[band, 0] + N[band, 2] * P[band, 2] > 0)


def test_the_torus_normals_are_exact():
    from phongcalc.input.obj import read_obj

    mesh = read_obj(package_folder("meshes") / "torus.obj")
    P = mesh.vertices[mesh.triangles.ravel()]
    N = mesh.normals[mesh.corner_normals.ravel()]
    ring = P * [1, 0, 1] / np.hypot(P[:, 0], P[:, 2])[:, None]  # R = 1: the tube's centre
    assert np.allclose(N, (P - ring) / 0.4, atol=5e-5)  # 5 decimals in the file


def test_render_with_the_bundled_teapot_by_name(elsewhere):
    """README: render … --mesh teapot.obj, from a folder that holds no teapot.obj."""
    from matplotlib.image import imread

    from phongcalc.input.obj import read_obj
    from phongcalc.input.toml import load_problem
    from phongcalc.pictures.mesh import render_mesh

    result = run("render", S04, "--mesh", "teapot.obj", "--size", "24", "--out", "t.png")
    assert result.exit_code == 0, result.output
    png = imread(elsewhere / "t.png")[..., :3]
    problem = load_problem(package_folder("problems") / f"{S04}.toml")
    rgb = render_mesh(problem, read_obj(package_folder("meshes") / "teapot.obj"), 24)
    assert np.allclose(png, np.round(rgb * 255) / 255, atol=1 / 255 + 1e-6)
    assert 0.2 < np.mean(png.sum(axis=-1) > 0) < 0.8  # a teapot, not a blank or a full frame
