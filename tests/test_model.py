"""The model's conventions: the specular gate, 0^0, Blinn-Phong, and scenes without lights."""

import json

import sympy as sp
from typer.testing import CliRunner

from phongcalc import derive, shade
from phongcalc.cli import app
from phongcalc.input.toml import Where, problem_from_mapping


def problem(n=2, L=(0.6, 0, -0.8), V=(-0.6, 0, -0.8), gate=True, model="phong", lights=None):
    data = {
        "problem": {"title": "t", "gate_specular": gate, "model": model},
        "ambient": {"I_a": 0.2},
        "material": {"k_a": [0.6, 0.6, 0], "k_d": [0.6, 0.6, 0], "k_s": [0.5, 0.5, 0], "n": n},
        "lights": [{"I_L": 1, "L": list(L)}] if lights is None else lights,
        "geometry": {"N": [0, 0, 1], "V": list(V)},
    }
    return problem_from_mapping(data, Where("t.toml"))


def test_gate_removes_a_highlight_from_the_unlit_side_and_says_it_changes_the_answer():
    # L behind the surface: N̂·L̂ = −0.8; R̂ = 2N̂(N̂·L̂) − L̂ = (−0.6, 0, −0.8) = V̂, so the bare
    # lecture formula gives max(0, R̂·V̂)^n = 1 and I = 0.12 + 0.5 = 0.62 (exact derivation).
    bare = shade(problem(gate=False))
    assert bare.I_unclamped == (sp.Rational(31, 50), sp.Rational(31, 50), 0)
    gated = shade(problem(gate=True))
    assert gated.I_unclamped == (sp.Rational(3, 25), sp.Rational(3, 25), 0)
    steps = derive(gated).steps
    [spec] = [s for s in steps if s.key == "specular"]
    assert "specular gate is on" in spec.skipped and "changes the answer" in spec.skipped
    notes = [n for s in derive(bare).steps for n in s.notes]
    assert any("gate_specular = false" in n for n in notes)


def test_gate_note_is_absent_where_the_choice_changes_nothing():
    # Eye above the surface: R̂·V̂ < 0, so the gate changes nothing and says nothing about it.
    gated = derive(shade(problem(V=(0, 0, 1))))
    [spec] = [s for s in gated.steps if s.key == "specular"]
    assert "changes the answer" not in spec.skipped
    bare = derive(shade(problem(V=(0, 0, 1), gate=False)))
    assert not any("gate_specular" in n for s in bare.steps for n in s.notes)


def test_zero_exponent_takes_zero_to_the_zero_as_one():
    # n = 0, light in front (N̂·L̂ = 0.8), R̂ = (−0.6, 0, 0.8), V̂ = (1, 0, 0): R̂·V̂ = −0.6 ≤ 0,
    # max(0, R̂·V̂)^0 = 0^0 = 1, so the
    # specular term is I_L·k_s = 0.5: I = 0.12 + 0.48 + 0.5 = 1.1.
    p = problem(n=0, L=(0.6, 0, 0.8), V=(1, 0, 0))
    s = shade(p)
    assert s.lights[0].spec_factor == 1
    assert s.I_unclamped == (sp.Rational(11, 10), sp.Rational(11, 10), 0)
    notes = [n for st in derive(s).steps for n in st.notes]
    assert any("0^0 = 1" in n for n in notes)
    assert float(shade(p, "float64").I_unclamped[0]) == 1.1


def test_blinn_phong_half_vector_at_point_p():
    # Point P with Blinn-Phong: Ĥ = (L̂ + V̂)/‖L̂ + V̂‖ = (−1, 0, 1)/√2 = N̂, so N̂·Ĥ = 1 exactly.
    p = problem_from_mapping(
        {
            "problem": {"title": "P", "model": "blinn-phong"},
            "ambient": {"I_a": 0.2},
            "material": {"k_a": [0.6, 0.6, 0], "k_d": [0.6, 0.6, 0], "k_s": [0.5, 0.5, 0],
                         "n": 50},
            "lights": [{"I_L": 1, "L": [-10, 0, 0]}],
            "geometry": {"N": [-2, 0, 2], "V": [0, 0, 10]},
        },
        Where("p.toml"),
    )
    s = shade(p)
    r2 = sp.sqrt(2)
    assert s.lights[0].H_hat == (-1 / r2, 0, 1 / r2)
    assert s.lights[0].spec_dot == 1 and s.lights[0].plan.facts.mirror
    assert sp.simplify(s.I_unclamped[0] - (sp.Rational(31, 50) + 3 * r2 / 10)) == 0


def test_blinn_phong_with_light_opposite_the_eye_is_a_stated_zero():
    for precision in ("exact", "float64", "float16", "mp:30"):
        s = shade(problem(model="blinn-phong", L=(0, 0, -1), V=(0, 0, 1), gate=False), precision)
        assert float(s.arith.to_float(s.lights[0].spec_factor)) == 0.0
    notes = [n for st in derive(s).steps for n in st.notes]
    assert any("Ĥ is undefined" in n for n in notes)


def test_no_lights_is_ambient_only_in_json():
    result = CliRunner().invoke(app, [
        "eval", "--I-a", "0.2", "--k-a", "0.6,0.6,0", "--k-d", "0.6", "--k-s", "0.5", "--n", "50",
        "--N", "0,0,1", "--V", "0,0,1", "-f", "json"])
    assert result.exit_code == 0, result.output
    [obj] = json.loads(result.output)
    assert obj["lights"] == [] and obj["effects"] == ["ambient"]
    assert obj["I"] == [0.12, 0.12, 0.0]
    assert obj["skipped"]["diffuse"] == "the scene has no lights"
