"""``phongcalc compare``: each convention against values derived by hand from its formula.

The formulas are in :mod:`phongcalc.answers.compare` (and the README's "On the GPU"); the numbers
below
are worked out here with ``math`` from the scene's data, not from phongcalc.
"""

import json
import math
from dataclasses import replace
from fractions import Fraction

import pytest
from typer.testing import CliRunner

from phongcalc.answers.compare import compare, schlick_fresnel, srgb_encode
from phongcalc.cli import app
from phongcalc.input.toml import load_problem

runner = CliRunner()
POINT_P = "problems/q08-point-p.toml"
R2 = math.sqrt(2)


def schlick(k_s: float, v: float) -> float:
    """three.js r187 F_Schlick with f90 = 1, by hand."""
    f = 2 ** ((-5.55473 * v - 6.98316) * v)
    return k_s * (1 - f) + f


def srgb(x: float) -> float:
    return 12.92 * x if x <= 0.0031308 else 1.055 * x**0.41666 - 0.055


def by_name(rows):
    return {r.name.split(" (")[0].split(",")[0]: r for r in rows} | {r.name: r for r in rows}


def test_point_p_under_every_convention():
    """Lecture Q8: L̂ = <-1,0,0>, V̂ = <0,0,1>, N̂ = <-1,0,1>/√2, so N̂·L̂ = 1/√2 and R̂ = V̂, Ĥ = N̂."""
    rows = compare(load_problem(POINT_P))
    assert len(rows) == 5
    lecture = 0.12 + 0.6 / R2 + 0.5  # 0.62 + 3√2/10 ≈ 1.0443, the notes' 1.04
    for r in rows[:4]:  # Phong, Blinn-Phong 4n and both OpenGL viewers: the mirror point
        assert r.I_unclamped[0] == pytest.approx(lecture, abs=1e-12)
        assert r.I_unclamped[2] == 0
        assert r.shown == (1.0, 1.0, 0.0) and r.pixel == (255, 255, 0)
    three = rows[4]
    # three.js: ambient I_a·k_d/π; diffuse (N̂·L̂)·k_d/π; specular (N̂·L̂)·F·(n + 2)/(8π)·(N̂·Ĥ)^n
    # with V̂·Ĥ = 1/√2 and N̂·Ĥ = 1.
    ambient = 0.2 * 0.6 / math.pi
    diffuse = 0.6 / (R2 * math.pi)
    specular_rg = schlick(0.5, 1 / R2) * 52 / (8 * math.pi) / R2
    specular_b = schlick(0.0, 1 / R2) * 52 / (8 * math.pi) / R2  # k_s = 0: Fresnel alone
    assert three.ambient == pytest.approx((ambient, ambient, 0), abs=1e-12)
    assert three.diffuse == pytest.approx((diffuse, diffuse, 0), abs=1e-12)
    assert three.specular == pytest.approx((specular_rg, specular_rg, specular_b), abs=1e-12)
    total = ambient + diffuse + specular_rg
    assert total == pytest.approx(0.9082, abs=5e-5)
    assert three.shown == pytest.approx((srgb(total), srgb(total), srgb(specular_b)), abs=1e-12)
    assert three.pixel == (244, 244, 20)


def off_mirror():
    """N = L = <0,0,1>, V = <1,0,1>: R̂ = N̂, the angle between R̂ and V̂ is 45°, Ĥ is 22.5° off N̂."""
    p = load_problem(POINT_P)
    zero, one = (Fraction(0),) * 3, (Fraction(1),) * 3
    z = (Fraction(0), Fraction(0), Fraction(1))
    light = replace(p.lights[0], I_L=one, L=z)
    return replace(
        p,
        I_a=zero,
        k_a=zero,
        k_d=zero,
        k_s=one,
        n=Fraction(2),
        N=z,
        V=(Fraction(1), Fraction(0), Fraction(1)),
        lights=(light,),
    )


def test_off_the_mirror_direction_the_conventions_differ():
    rows = compare(off_mirror())
    phong, blinn4, gl_inf, gl_local, three = rows
    cos_half = math.cos(math.radians(22.5))  # N̂·Ĥ = cos 22.5° = √((1 + 1/√2)/2)
    assert phong.specular[0] == pytest.approx(0.5, abs=1e-12)  # (R̂·V̂)² = cos² 45°
    assert blinn4.specular[0] == pytest.approx(cos_half**8, abs=1e-12)  # ((1 + 1/√2)/2)^4
    assert blinn4.specular[0] == pytest.approx(0.530790, abs=1e-6)
    assert gl_inf.specular[0] == pytest.approx(1.0, abs=1e-12)  # V = (0,0,1): Ĥ = N̂
    assert gl_local.specular[0] == pytest.approx(cos_half**2, abs=1e-12)
    # three.js: E = 1, F = 1 (k_s = 1), (2 + 2)/(8π)·cos² 22.5°.
    spec = 4 / (8 * math.pi) * cos_half**2
    assert three.specular[0] == pytest.approx(spec, abs=1e-12)
    assert three.specular[0] == pytest.approx(0.135847, abs=1e-6)
    assert three.shown[0] == pytest.approx(srgb(spec), abs=1e-12)


def test_opengl_notes_a_shininess_above_128():
    rows = compare(replace(load_problem(POINT_P), n=Fraction(200)))
    assert any("[0, 128]" in note for note in rows[2].notes)
    assert not any("[0, 128]" in note for note in compare(load_problem(POINT_P))[2].notes)


def test_three_js_point_lights_fall_off_as_inverse_square(tmp_path):
    """A PointLight of decay 2 at distance 2 straight above the normal: E = 1/4."""
    path = tmp_path / "p.toml"
    path.write_text(
        """
[problem]
title = "point light at distance 2"
[ambient]
I_a = 0
[material]
k_a = 0
k_d = 1
k_s = 0
n = 1
[[lights]]
I_L = 1
position = [0, 0, 2]
attenuation = [1, 0, 0]
[geometry]
N = [0, 0, 1]
P = [0, 0, 0]
eye = [0, 0, 5]
""",
        encoding="utf-8",
    )
    three = compare(load_problem(path))[4]
    assert three.diffuse[0] == pytest.approx(0.25 / math.pi, abs=1e-12)
    assert any("1/d²" in note for note in three.notes)
    # Ĥ = N̂ = V̂, so F = Fresnel at V̂·Ĥ = 1 alone (k_s = 0): 2^−12.53789.
    spec = 0.25 * 2 ** (-5.55473 - 6.98316) * 3 / (8 * math.pi)
    assert three.specular[0] == pytest.approx(spec, rel=1e-12)


def test_helpers_against_the_three_js_formulas():
    assert schlick_fresnel([0.5, 0, 1], 1 / R2).tolist() == pytest.approx(
        [schlick(0.5, 1 / R2), schlick(0, 1 / R2), 1.0]
    )
    assert srgb_encode(0.002) == pytest.approx(0.002 * 12.92)
    assert srgb_encode(1.0) == pytest.approx(1.0, abs=1e-4)  # 0.41666 is three.js's 1/2.4


def test_cli_compare_text_and_json():
    result = runner.invoke(app, ["compare", POINT_P])
    assert result.exit_code == 0, result.output
    for words in (
        "Phong (lecture)",
        "Blinn-Phong, n' = 4n = 200",
        "OpenGL fixed function",
        "three.js MeshPhongMaterial",
        "cos^(4n)(θ/2) ≈ cos^n(θ)",
        "§2.14.1",
        "244 244  20",
    ):
        assert words in result.output
    result = runner.invoke(app, ["compare", POINT_P, "--format", "json"])
    data = json.loads(result.output)
    assert [c["pixel"] for c in data["conventions"]][-1] == [244, 244, 20]
    assert data["conventions"][0]["I_unclamped"][0] == pytest.approx(0.62 + 0.3 * R2)


# The record and its printers -------------------------------------------------------------------
@pytest.mark.parametrize(
    "path",
    ["answers/compare.py", "answers/bench.py", "cli/compare.py", "cli/bench.py",
     "printers/tables.py"],
)
def test_tables_format_no_number_themselves(path):
    """Comparisons and bench runs show numbers through printers/numbers.py only, and lay no
    table out by hand (no ljust): the scan of tests/test_check.py."""
    from test_check import number_formats

    assert number_formats(path) == []


def test_compare_prints_through_the_printers(monkeypatch):
    """The command's text and JSON are the printers' output for the CompareTable record."""
    monkeypatch.delenv("COLUMNS", raising=False)  # a pipe without COLUMNS: whole rows
    from phongcalc.answers.compare import CompareTable, compare_table
    from phongcalc.printers.base import printer_for

    table = compare_table(load_problem(POINT_P), POINT_P)
    assert isinstance(table, CompareTable) and len(table.conventions) == 5
    for format in ("text", "json"):
        result = runner.invoke(app, ["compare", POINT_P, "--format", format])
        assert result.stdout == printer_for(format, width=None).doprint(table)
    stacked = printer_for("text", width=60).doprint(table)
    assert "\n  I (unclamped)  1.0443 1.0443 0.0000\n" in stacked


def test_aligned_columns_are_as_wide_as_their_widest_cell():
    """printers.tables.aligned: each column padded to its widest cell, two spaces between,
    no trailing space; seeded random cells against the padding written out by hand."""
    import random

    from phongcalc.printers.tables import aligned

    rng = random.Random(22)
    for _ in range(50):
        columns = rng.randint(1, 5)
        rows = [
            ["".join(rng.choice("ab [/]0.9-") for _ in range(rng.randint(0, 9)))
             for _ in range(columns)]
            for _ in range(rng.randint(1, 6))
        ]
        widths = [max(len(r[i]) for r in rows) for i in range(columns)]
        want = [
            "  ".join(c + " " * (w - len(c)) for c, w in zip(r, widths, strict=True)).rstrip()
            for r in rows
        ]
        assert aligned(rows) == want, rows


def test_a_triangle_gets_opengls_row_clamped_per_vertex_then_interpolated():
    """OpenGL's fixed function: Σ wᵢ·clamp(Iᵢ), against the oracle's vertices; its flat face is
    the last vertex's colour. Vertex 0 faces a light of intensity 2 (its colour clips at 1.6),
    the others lean away: clamping first gives (1 + 2·0.159…)/3, not (1.6 + 2·0.159…)/3."""
    import oracle
    from phongcalc.answers.compare import compare
    from phongcalc.input.toml import Where, problem_from_mapping

    data = {"problem": {"title": "one bright vertex"}, "ambient": {"I_a": 0},
            "material": {"k_a": 1, "k_d": Fraction(4, 5), "k_s": 0, "n": 1},
            "lights": [{"I_L": 2, "L": [0, 0, 1]}],
            "triangle": {"positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]],
                         "normals": [[0, 0, 1], [10, 0, 1], [0, 10, 1]],
                         "at": [Fraction(1, 3)] * 3},
            "geometry": {"eye": [0, 0, 4]}}
    truth = oracle.triangle_modes(data)
    row = compare(problem_from_mapping(data, Where("<one bright vertex>")))[-1]
    assert row.name == "OpenGL fixed function, triangle"
    for got, want in zip(row.shown, truth["opengl"][1], strict=True):
        assert abs(got - float(want)) < 1e-14
    assert row.shown[0] < float(truth["gouraud"][1][0]) - 0.1  # the clamp order shows
    assert "[0.1592, 0.1592, 0.1592]" in row.notes[1]  # the last vertex: 2·0.8·1/√101
    assert abs(float(truth["opengl_flat"][1][0]) - 1.6 / 101 ** 0.5) < 1e-15
