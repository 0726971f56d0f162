"""Sweeps: the lecture's Q9 sketch as numbers, every sample from the batch path."""

import csv
import json
from dataclasses import replace
from fractions import Fraction

import numpy as np
import pytest
from typer.testing import CliRunner

import oracle
from phongcalc import load_problem, shade
from phongcalc.answers.sweep import solve_sweep
from phongcalc.cli import app
from phongcalc.errors import ProblemError
from phongcalc.input.toml import Where, problem_from_mapping
from phongcalc.model.samples import key_points, shade_sweep
from phongcalc.pictures.plot import lines_sweep
from phongcalc.problem import POINT

Q9 = "problems/q09-grey-world-sweep.toml"


def q9_by_hand(x: float):
    """Lecture Q9 from the shared oracle at 40 digits (the file read by tomllib, not the loader):
    flat surface y = 0, N = ⟨0, 1, 0⟩, light at (−2, 2, 0), eye at (2, 2, 0), k_a = 0.1,
    k_d = k_s = 0.7, n = 100, all intensities 1; the sample at P = (x, 0, 0)."""
    truth = oracle.shade(oracle.from_toml(Q9).at((x, 0, 0)), digits=40)
    [light] = truth.lights
    terms = (truth.ambient[0], truth.diffuse[0], truth.specular[0], light.R_dot_V)
    return tuple(float(v) for v in terms)


# Canonical: the lecture's scene ---------------------------------------------------------------
def test_q9_terms_match_an_independent_mpmath_computation():
    run = shade_sweep(load_problem(Q9), "float64")
    for k in (0, 37, 50, 99, 100, 101, 163, 200):
        a, d, s, rv = q9_by_hand(float(run.x[k]))
        assert run.ambient[k, 0] == pytest.approx(a, abs=1e-15)
        assert run.diffuse[k, 0] == pytest.approx(d, rel=1e-13, abs=1e-15)
        assert run.specular[k, 0] == pytest.approx(s, rel=1e-12, abs=1e-15)
        assert run.R_dot_V[0][k] == pytest.approx(rv, abs=1e-14)


def test_q9_key_points():
    # Lecture Q9 scene: constant ambient 0.1; the diffuse hump peaks under the light (x = −2,
    # N̂·L̂ = 1, 0.7); the specular peak and the mirror point R̂·V̂ = 1 are at x = 0, where the
    # total is 0.1 + 0.7/√2 + 0.7 = 0.8 + 0.35√2 ≈ 1.295 (exact derivation) and clamps to 1.
    points = {p.name: p for p in key_points(shade_sweep(load_problem(Q9)))}
    assert points["ambient"].text == "constant" and points["ambient"].value == pytest.approx(0.1)
    assert points["diffuse peak"].x == -2 and points["diffuse peak"].value == pytest.approx(0.7)
    assert points["specular peak"].x == 0 and points["specular peak"].value == pytest.approx(0.7)
    assert points["mirror point"].x == 0 and points["mirror point"].value == pytest.approx(1)
    assert points["total peak"].value == pytest.approx(0.8 + 0.35 * 2**0.5, abs=1e-12)
    clamp = points["total clamps"]
    assert clamp.x < 0 < clamp.until


def test_a_sample_equals_shade_at_the_same_point():
    # One engine: the batch path's sample k is the single-point engine at P_k.
    problem = load_problem(Q9)
    run = shade_sweep(problem, "float64")
    for k in (3, 100, 150):
        P = tuple(Fraction(float(c)) for c in run.P[k])
        V = tuple(e - p for e, p in zip(problem.eye, P, strict=True))
        point = replace(problem, P=P, V=V, **POINT)
        want = shade(point, "exact").arith.to_float(shade(point, "exact").I_unclamped)
        assert np.allclose(run.I_unclamped[k], want, rtol=0, atol=1e-13)


def test_lines_feed_the_plot_and_csv_the_same_numbers():
    run = shade_sweep(load_problem(Q9))
    lines = lines_sweep(run)
    assert lines["mirror"] == [0.0] and lines["clamp"] == 1.0 and lines["xlabel"] == "x"
    assert np.array_equal(lines["total"], run.I_unclamped.max(axis=-1))


def test_solve_replays_the_expected_total_at_the_peak():
    answer = solve_sweep(load_problem(Q9), "exact")
    assert answer.checks == {"I": True, "I_unclamped": True}


# The command line -----------------------------------------------------------------------------
def test_solve_shows_the_chart_and_key_points():
    result = CliRunner().invoke(app, ["solve", Q9])
    assert result.exit_code == 0, result.output
    assert "mirror point" in result.output and "R̂·V̂ = 1" in result.output
    assert "total clamps" in result.output and "Traceback" not in result.output


def test_solve_writes_plot_and_csv(tmp_path):
    png, table = tmp_path / "q9.png", tmp_path / "q9.csv"
    result = CliRunner().invoke(app, ["solve", Q9, "--plot", str(png), "--csv", str(table)])
    assert result.exit_code == 0, result.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    rows = list(csv.reader(table.open()))
    assert len(rows) == 202 and rows[0][:4] == ["s", "x", "y", "z"]
    assert "light1_R_dot_V" in rows[0]
    middle = dict(zip(rows[0], rows[101], strict=True))
    assert float(middle["x"]) == 0 and float(middle["light1_R_dot_V"]) == pytest.approx(1)


def test_json_keeps_the_point_contract_and_adds_the_sweep():
    result = CliRunner().invoke(app, ["solve", Q9, "--format", "json"])
    obj = json.loads(result.output)[0]
    for key in ("file", "title", "N_hat", "V_hat", "lights", "I_unclamped", "I", "effects"):
        assert key in obj
    assert obj["kind"] == "sweep" and obj["matches_expected"] is True
    names = [p["name"] for p in obj["sweep"]["key_points"]]
    assert "mirror point" in names and obj["sweep"]["peak"]["x"] == 0


# Known-bad input: strict [sweep] ---------------------------------------------------------------
def sweep_scene(sweep, geometry=None):
    data = {
        "problem": {"title": "t"},
        "ambient": {"I_a": 1},
        "material": {"k_a": 0.1, "k_d": 0.7, "k_s": 0.7, "n": 100},
        "lights": [{"I_L": 1, "position": [-2, 2, 0]}],
        "geometry": geometry or {"N": [0, 1, 0], "eye": [2, 2, 0]},
        "sweep": sweep,
    }
    return problem_from_mapping(data, Where("t.toml"))


@pytest.mark.parametrize(
    "sweep, geometry, message",
    [
        ({"from": [0, 0, 0], "to": [1, 0, 0], "step": 3}, None, '[sweep] unknown key "step"'),
        ({"from": [0, 0, 0], "to": [1, 0, 0], "steps": 1}, None, '[sweep] "steps" is 1'),
        ({"from": [0, 0, 0], "to": [0, 0, 0]}, None, '[sweep] "to" equals "from"'),
        ({"to": [1, 0, 0]}, None, '[sweep] is missing "from"'),
        ({"from": [0, 0], "to": [1, 0, 0]}, None, '[sweep] "from" is a list of 2'),
        (
            {"from": [0, 0, 0], "to": [1, 0, 0]},
            {"N": [0, 1, 0], "eye": [2, 2, 0], "P": [0, 0, 0]},
            '[geometry] "P" is not used by a sweep',
        ),
        (
            {"from": [0, 0, 0], "to": [1, 0, 0]},
            {"eye": [2, 2, 0]},
            '[geometry] is missing "N"',
        ),
    ],
)
def test_bad_sweeps_get_located_one_line_errors(sweep, geometry, message):
    with pytest.raises(ProblemError) as err:
        sweep_scene(sweep, geometry)
    assert message in str(err.value) and "\n" not in str(err.value)
    assert str(err.value).startswith("t.toml: ")


def test_a_sweep_through_the_light_is_an_error():
    problem = sweep_scene(
        {"from": [-4, 2, 0], "to": [4, 2, 0], "steps": 5}, {"N": [0, 1, 0], "eye": [2, 5, 0]}
    )
    with pytest.raises(ProblemError, match=r"t.toml: \[sweep\] passes through light 1"):
        shade_sweep(problem)


def test_an_occluder_shadows_the_sweep_under_the_light():
    # A sphere of radius 0.5 at (−2, 1, 0), between the light (−2, 2, 0) and the surface below
    # it: under the light only the ambient 0.1 is left; the mirror point x = 0 still sees the
    # light (its ray passes 0.71 from the occluder's centre).
    problem = load_problem(Q9)
    shadowed = replace(problem, occluders=occluder((-2, 1, 0), 0.5))
    run = shade_sweep(shadowed)
    under = int(np.flatnonzero(run.x == -2)[0])
    assert run.I_unclamped[under] == pytest.approx([0.1] * 3, abs=1e-15)
    assert run.I_unclamped[100, 0] == pytest.approx(0.8 + 0.35 * 2**0.5, abs=1e-12)


def occluder(center, radius):
    from phongcalc.problem import Occluder

    return (Occluder(tuple(Fraction(c) for c in center), Fraction(radius)),)


def test_a_mirror_point_between_samples_is_found_by_refining():
    # With 200 samples no sample sits at x = 0; the batch path on finer grids finds it there.
    problem = load_problem(Q9)
    sweep = replace(problem.sweep, steps=200)
    run = shade_sweep(replace(problem, sweep=sweep, occluders=()))
    assert not np.any(run.x == 0)
    mirror = next(p for p in key_points(run) if p.name == "mirror point")
    assert mirror.x == pytest.approx(0, abs=1e-6) and mirror.value == pytest.approx(1, abs=1e-9)
    assert mirror.text == "R̂·V̂ = 1 between samples"


def test_a_line_without_a_mirror_point_says_so():
    # Light (−2, 2, 0) and eye (2, 2, 3) at the same height: R̂ = V̂ only at the point halfway
    # between them seen from above, (0, 0, 1.5), which this line at z = 1 misses.
    problem = sweep_scene({"from": [-4, 0, 1], "to": [4, 0, 1]}, {"N": [0, 1, 0], "eye": [2, 2, 3]})
    mirror = next(p for p in key_points(shade_sweep(problem)) if p.name == "mirror point")
    assert mirror.value < 1 - 1e-6 and "no exact mirror point on this line" in mirror.text
