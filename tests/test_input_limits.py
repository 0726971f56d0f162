"""Valid input at the ends of what numbers hold gives the answer of the same scene at ordinary
size: directions scale exactly, spheres and lines far out or tiny are drawn as at unit size,
and nothing prints NaN, Infinity or a numpy overflow warning.

The truths are scale invariance (a direction does not change when its vector is scaled; an
orthographic picture does not depend on the sphere's size) checked against the same scene at
unit size, and the lecture's values: point P (question 8) I = [1, 1, 0]; s03's brightest pixel
0.12 + 0.6·cos(27.4°) + 0.5 ≈ 1.153 (lecture question 3's sphere, its reading). Input beyond
those ends is refused: ``tests/test_bad_input.py``.
"""

import json
import tomllib
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import ROOT
from phongcalc.cli import app

runner = CliRunner()
DATA = Path(__file__).parent / "data"
POINT_P = "problems/q08-point-p.toml"
SWEEP = "problems/q09-grey-world-sweep.toml"
SPHERE = "problems/s03-sphere-darkest.toml"


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def solve_json(path, *args):
    result = run("solve", path, "-f", "json", *args)
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    return out[0] if isinstance(out, list) else out


def with_text(tmp_path, source, old, new, name="p.toml"):
    text = (ROOT / source).read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / name
    path.write_text(text.replace(old, new), encoding="utf-8")
    return path


def test_a_problem_file_with_a_bom_solves(tmp_path):
    """Lecture Q8 behind a UTF-8 byte-order mark (Windows editors write one)."""
    bom = tmp_path / "bom.toml"
    bom.write_bytes(b"\xef\xbb\xbf" + (ROOT / POINT_P).read_bytes())
    assert solve_json(bom)["I"] == [1, 1, 0]  # lecture Q8


# Points and lines --------------------------------------------------------------------------------
def test_compare_prints_huge_terms_briefly(tmp_path):
    """k_d = 1e308 printed 300-digit columns; the terms are now in e-notation."""
    path = with_text(tmp_path, POINT_P, "k_d = [0.6, 0.6, 0]", "k_d = [1e308, 1e308, 1e308]")
    result = run("compare", path)
    assert result.exit_code == 0
    assert "7.071e+307" in result.stdout
    assert max(len(line) for line in result.stdout.splitlines()) < 400


def test_demo_with_a_normal_of_1e400_is_drawn_without_nan(tmp_path):
    """Was OverflowError: the demo turned N into floats before normalizing it."""
    path = with_text(tmp_path, POINT_P, "N = [-2, 0, 2]", "N = [-2e400, 0, 2e400]")
    result = run("demo", path, "--out", tmp_path / "demo")
    assert result.exit_code == 0, result.stderr
    page = (tmp_path / "demo" / "index.html").read_text(encoding="utf-8")
    assert "NaN" not in page and "Infinity" not in page


def test_a_sweep_to_1e308_prints_no_overflow_warning(tmp_path):
    """numpy's norm overflowed (RuntimeWarning on stderr) for the distances along the line and
    to the point light; hypot does not."""
    text = (ROOT / SWEEP).read_text(encoding="utf-8").replace("to = [4, 0, 0]",
                                                               "to = [1e308, 0, 1e308]")
    text = text[: text.index("[expected]")]  # another line: the peak is not q9's (exit 1)
    path = tmp_path / "far.toml"
    path.write_text(text, encoding="utf-8")
    result = run("solve", path, "-p", "float64", "-f", "json")
    assert result.exit_code == 0
    assert result.stderr == ""
    assert "NaN" not in result.stdout and "Infinity" not in result.stdout


# Spheres -----------------------------------------------------------------------------------------
def test_a_sphere_seen_along_1e309_is_the_sphere_seen_along_x(tmp_path):
    """sv.toml: V = [1e309, 0, 0] ended in OverflowError; a direction scales exactly."""
    text = (DATA / "sv.toml").read_text()
    text = text[: text.index("[expected]")]  # s03's pixels, seen along another V (exit 1)
    (tmp_path / "far.toml").write_text(text)
    far = solve_json(tmp_path / "far.toml")
    text = text.replace("V = [1e309, 0, 0]", "V = [1, 0, 0]")
    (tmp_path / "unit.toml").write_text(text)
    near = solve_json(tmp_path / "unit.toml")
    assert far["darkest"] == near["darkest"] and far["brightest"] == near["brightest"]


@pytest.mark.parametrize("name", ["sphere_1e8", "sphere_far_tiny"])
def test_a_far_tiny_sphere_is_the_unit_sphere_scaled(name, tmp_path):
    """A sphere at [1e8, 0, 0] of radius 1e-8 rendered its brightest pixel at 0.636 instead of
    1.153 (P − C was rounding alone). The truth: shading depends on N̂ only (V and L fixed
    directions), so every pixel is the unit sphere's at the origin, computed in the same way;
    and the brightest is near the lecture's 0.12 + 0.6·cos(27.4°) + 0.5 ≈ 1.153 (s03's reading)."""
    far = solve_json(DATA / f"{name}.toml")["brightest"]
    text = (DATA / f"{name}.toml").read_text()
    data = tomllib.loads(text)
    centre = "center = [" + ",".join(str(c) for c in data["sphere"]["center"]) + "]"
    for old in (centre, "center = [1e8,0,0]", "center = [1e30,1e30,0]"):
        text = text.replace(old, "center = [0, 0, 0]")
    text = text.replace(f"radius = {data['sphere']['radius']}", "radius = 1")
    text = text.replace("radius = 1e-8", "radius = 1").replace("radius = 1e-30", "radius = 1")
    (tmp_path / "unit.toml").write_text(text)
    unit_sphere = solve_json(tmp_path / "unit.toml")["brightest"]
    assert far["pixel"] == unit_sphere["pixel"]
    assert far["I_unclamped"][0] == pytest.approx(unit_sphere["I_unclamped"][0], rel=1e-12)
    assert far["I_unclamped"][0] == pytest.approx(1.153, abs=5e-4)


def test_a_sphere_scaled_by_1e_29_renders_exactly_as_s03(tmp_path):
    """Orthographic: the picture does not depend on the sphere's size."""
    out = []
    for scale in ("1", "1e-29", "1e29"):
        path = with_text(tmp_path, SPHERE, "radius = 1", f"radius = {scale}", f"{scale}.toml")
        png = tmp_path / f"{scale}.png"
        result = run("render", path, "--size", "16", "--out", png)
        assert result.exit_code == 0 and "Warning" not in result.stderr, result.stderr
        out.append(png.read_bytes())
    assert out[0] == out[1] == out[2]


def test_float16_render_with_a_far_eye_is_not_a_wrong_colour(tmp_path):
    """V = eye − P ≈ 9e5 overflowed float16 (largest 65504) to inf: pixels off by 90/255.
    Directions are now shortened by a power of two before the cast."""
    path = with_text(tmp_path, SPHERE, "V = [0, 0, 1]", "eye = [0, 0, 9e5]", "s.toml")
    images = {}
    for precision in ("float16", "float32"):
        png = tmp_path / f"{precision}.png"
        result = run("render", path, "--size", "16", "--out", png, "-p", precision)
        assert result.exit_code == 0 and "Warning" not in result.stderr, result.stderr
        images[precision] = png.read_bytes()
    assert images["float16"] == images["float32"]
