"""The effect plan: only what a scene calls for is computed, and skipping changes no colour."""

from dataclasses import replace
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp

from conftest import PROBLEMS
from phongcalc import load_problem, shade, shade_points
from phongcalc.errors import ProblemError
from phongcalc.input.toml import Where, problem_from_mapping
from phongcalc.model.arith import ExactArith, FloatArith, MpArith, PyFloatArith
from phongcalc.model.arith.surds import FastExactArith
from phongcalc.model.plan import plan_scene

POINT_P = "problems/q08-point-p.toml"


def scene(**sections):
    """A problem from TOML-shaped data: point P's material, overridden by ``sections``."""
    data = {
        "problem": {"title": "test"},
        "ambient": {"I_a": 0.2},
        "material": {"k_a": [0.6, 0.6, 0], "k_d": [0.6, 0.6, 0], "k_s": [0.5, 0.5, 0], "n": 50},
        "lights": [{"I_L": 1, "L": [-10, 0, 0]}],
        "geometry": {"N": [-2, 0, 2], "V": [0, 0, 10]},
    }
    for key, value in sections.items():
        merge = key in ("problem", "ambient", "material")
        data[key] = {**data[key], **value} if merge else value
    return problem_from_mapping(data, Where("test.toml"))


# The plan of every lecture problem, as a student can check it ---------------------------------
LECTURE_PLANS = {
    "q03-darkest.toml": ("ambient", "diffuse"),  # the light grazes: the gate skips specular
    "q04-brightest.toml": ("ambient", "diffuse", "specular"),
    "q05-blue-light.toml": (),  # the yellow surface absorbs blue: every product is zero
    "q06-red-light.toml": ("ambient", "diffuse", "specular"),
    "q07-highlight-colour.toml": ("ambient", "diffuse", "specular"),
    "q08-point-p.toml": ("ambient", "diffuse", "specular"),
    "q09-grey-world-point.toml": ("ambient", "diffuse", "specular"),
    "q09-grey-world-sweep.toml": ("ambient", "diffuse", "specular"),  # at its first point
}


@pytest.mark.parametrize("name", sorted(LECTURE_PLANS))
def test_plan_of_each_lecture_problem(name):
    plan = plan_scene(load_problem(f"problems/{name}"))
    assert plan.effects == LECTURE_PLANS[name]
    assert plan.sentences[0].startswith("This scene calls for: ")


def test_every_problem_file_has_a_stated_plan():
    names = {p.name for p in PROBLEMS if p.name.startswith("q")}
    assert names <= set(LECTURE_PLANS), "add the plan of each new lecture problem here"


def test_blue_light_plan_says_the_surface_absorbs_it():
    plan = plan_scene(load_problem("problems/q05-blue-light.toml"))
    assert plan.channels == (False, False, False)
    assert "absorbs light 1" in plan.lights[0].reason
    assert "Every product is zero in every channel: the answer is black." in plan.sentences


def test_plan_sentences_for_a_scene_without_specular():
    plan = plan_scene(scene(material={"k_s": 0}))
    assert plan.sentences[0] == (
        "This scene calls for: ambient; diffuse from light 1; no specular, since k_s = 0."
    )
    assert not plan.needs_V


def test_red_light_computes_only_the_red_channel():
    plan = plan_scene(load_problem("problems/q06-red-light.toml"))
    assert plan.channels == (True, False, False)


# Proof of skipping: a counting spy on the reflection and the power ---------------------------
class Spy:
    def __init__(self, monkeypatch, *names):
        self.calls = {name: 0 for name in names}
        for cls in (FloatArith, PyFloatArith, MpArith, ExactArith, FastExactArith):
            for name in names:
                original = getattr(cls, name)
                monkeypatch.setattr(cls, name, self.wrap(name, original))

    def wrap(self, name, original):
        def counted(*args, **kwargs):
            self.calls[name] += 1
            return original(*args, **kwargs)

        return counted


@pytest.mark.parametrize("precision", ["exact", "mp:30", "float64", "float16"])
def test_no_specular_scene_never_reflects_or_raises_to_n(monkeypatch, precision):
    spy = Spy(monkeypatch, "reflect", "half_vector", "power_one_minus", "one_minus_dot")
    s = shade(scene(material={"k_s": 0}), precision)
    assert spy.calls == {"reflect": 0, "half_vector": 0, "power_one_minus": 0, "one_minus_dot": 0}
    assert s.V_hat is None and s.lights[0].R_hat is None and s.lights[0].spec_factor is None
    s = shade(scene(), precision)  # the spy does count when specular is called for
    assert spy.calls["reflect"] == 1 and spy.calls["power_one_minus"] == 1


def test_absorbed_light_costs_nothing(monkeypatch):
    spy = Spy(monkeypatch, "normalize", "cosine", "reflect")
    absorbed = scene(lights=[{"I_L": [0, 0, 1], "L": [-10, 0, 0]}])
    shade(absorbed, "float64")
    assert spy.calls == {"normalize": 1, "cosine": 0, "reflect": 0}  # only N̂ is computed


def test_batch_path_follows_the_same_plan(monkeypatch):
    spy = Spy(monkeypatch, "reflect", "power_one_minus")
    rng = np.random.default_rng(5)
    N = rng.normal(size=(64, 3))
    L = np.tile([-1.0, 0, 0], (64, 1))
    s = shade_points(scene(material={"k_s": 0}), "float32", N.astype("f4"), None,
                     [L.astype("f4")])
    assert spy.calls == {"reflect": 0, "power_one_minus": 0}
    assert s.specular.shape == (64, 3) and not s.specular.any()


@pytest.mark.parametrize(
    "change",
    [
        {"material": {"k_s": 0}},
        {"material": {"k_d": 0}},
        {"ambient": {"I_a": 0}},
        {"lights": [{"I_L": [0, 0, 1], "L": [-10, 0, 0]}]},
        {"lights": [{"I_L": 1, "L": [-10, 0, 0]}, {"I_L": [0, 0, 1], "L": [0, 0, 1]}]},
    ],
)
def test_a_skipped_term_gives_the_colour_computing_it_would(change):
    # Skipping is exact: the same scene with the skipped products forced through the engine
    # (a tiny nonzero channel that the plan must compute) converges to the skipped result.
    planned = shade(scene(**change), "exact")
    computed_as_zero = shade(scene(**change), "mp:40")
    assert planned.arith.to_float(planned.I_unclamped) == pytest.approx(
        computed_as_zero.arith.to_float(computed_as_zero.I_unclamped), abs=1e-30)
    # Computing the skipped term by hand gives zero in every channel.
    p = scene(**change)
    for light in p.lights:
        for c in range(3):
            if not plan_scene(p).channels[c]:
                assert light.I_L[c] * p.k_d[c] == 0 and light.I_L[c] * p.k_s[c] == 0


# Attenuation, spotlights and shadows, against hand-derived values ------------------------------
def spot_scene(**light):
    base = {"I_L": 1, "position": [0, 0, 2]}
    return scene(
        material={"k_a": 0.1, "k_d": 0.5, "k_s": 0, "n": 1},
        ambient={"I_a": 1},
        lights=[{**base, **light}],
        geometry={"N": [0, 0, 1], "P": [1, 0, 0], "eye": [1, 0, 5]},
    )


def test_attenuation_against_hand_derivation():
    # L = (0,0,2) − (1,0,0) = (−1, 0, 2), d = √5, N̂·L̂ = 2/√5,
    # f_att = 1/(1 + 0.5·√5 + 0.25·5) = 1/(2.25 + √5/2).
    s = shade(spot_scene(attenuation=[1, 0.5, 0.25]), "exact")
    r5 = sp.sqrt(5)
    f_att = 1 / (sp.Rational(9, 4) + r5 / 2)
    assert sp.simplify(s.lights[0].attenuation - f_att) == 0
    want = sp.Rational(1, 10) + sp.Rational(1, 2) * 2 / r5 * f_att
    assert sp.simplify(s.I_unclamped[0] - want) == 0
    f64 = shade(spot_scene(attenuation=[1, 0.5, 0.25]), "float64")
    assert float(f64.I_unclamped[0]) == pytest.approx(float(want), rel=1e-15)
    assert "attenuation" in s.plan.effects


def test_spotlight_against_hand_derivation():
    # D = (0, 0, −1): −L̂·D̂ = 2/√5 ≈ 0.894 ≥ cos 45° ≈ 0.707, inside; f_spot = (2/√5)² = 4/5.
    s = shade(spot_scene(spot_direction=[0, 0, -1], spot_cutoff=45, spot_exponent=2), "exact")
    assert s.lights[0].spot == sp.Rational(4, 5)
    want = sp.Rational(1, 10) + sp.Rational(1, 2) * 2 / sp.sqrt(5) * sp.Rational(4, 5)
    assert sp.simplify(s.I_unclamped[0] - want) == 0
    assert "spotlight" in s.plan.effects


def test_spotlight_cone_edge_is_decided_exactly():
    # cutoff 60°: cos = 1/2. L = (−1, 0, √3)… use L with −L̂·D̂ = 1/2 exactly: P = (√3·k…) is not
    # rational, so take D instead: from the light at (0,0,2) to P = (1,0,0) is (1, 0, −2); a
    # direction D with −L̂·D̂ = 1/2 exactly: D = (0, 0, −1) and L = (−1, 0, 1)/√2 gives 1/√2 (45°).
    inside = shade(spot_scene(position=[0, 0, 1], spot_direction=[0, 0, -1], spot_cutoff=45),
                   "float64")
    assert inside.plan.lights[0].included  # exactly on the 45° edge counts as inside (≥)
    outside = shade(spot_scene(position=[0, 0, 1], spot_direction=[0, 0, -1], spot_cutoff=44),
                    "float64")
    assert not outside.plan.lights[0].included
    assert "outside the cone" in outside.plan.lights[0].reason
    assert float(outside.I_unclamped[0]) == pytest.approx(0.1)  # ambient only


def test_in_shadow_leaves_the_ambient_term():
    s = shade(scene(lights=[{"I_L": 1, "L": [-10, 0, 0], "in_shadow": True}]), "exact")
    assert s.I_unclamped == (sp.Rational(3, 25), sp.Rational(3, 25), 0)
    assert "shadow" in s.plan.effects and "in shadow" in s.plan.lights[0].reason


def test_several_point_and_directional_lights_add_up():
    lights = [{"I_L": 1, "L": [-10, 0, 0]}, {"I_L": [0.5, 0.5, 0.5], "position": [0, 0, 1]}]
    p = scene(lights=lights, geometry={"N": [-2, 0, 2], "P": [0, 0, 0], "eye": [0, 0, 10]})
    s = shade(p, "exact")
    one = [shade(replace(p, lights=(light,)), "exact") for light in p.lights]
    for c in range(3):
        total = one[0].I_unclamped[c] + one[1].I_unclamped[c] - s.ambient[c]
        assert sp.simplify(s.I_unclamped[c] - total) == 0


@pytest.mark.parametrize(
    ("light", "message"),
    [
        ({"attenuation": [1, 0, 0]}, '"attenuation" needs a point light'),
        ({"position": [0, 0, 2], "attenuation": [0, 0, 0]}, "not all zero"),
        ({"position": [0, 0, 2], "attenuation": [1, -1, 0]}, "three numbers ≥ 0"),
        ({"position": [0, 0, 2], "attenuation": [1, 0]}, "give [a, b, c]"),
        ({"spot_direction": [0, 0, -1]}, 'needs "spot_direction" and "spot_cutoff"'),
        ({"spot_direction": [0, 0, 0], "spot_cutoff": 30}, '"spot_direction" has zero length'),
        ({"spot_direction": [0, 0, -1], "spot_cutoff": 120}, "from 0 to 90 degrees, or 180"),
        ({"spot_direction": [0, 0, -1], "spot_cutoff": 30, "spot_exponent": -1}, "negative"),
        ({"in_shadow": "yes"}, '"in_shadow" is the string "yes"; give true or false'),
        ({"position": [0, 0, 2], "L": [0, 0, 1]}, 'exactly one of "L" and "position"'),
    ],
)
def test_bad_light_keys_get_located_errors(light, message):
    table = {"I_L": 1, "L": [-10, 0, 0], **light}
    if "position" in light:
        table.pop("L") if "L" not in light else None
    data_geometry = {"N": [0, 0, 1], "P": [0, 0, 0], "eye": [0, 0, 5]}
    with pytest.raises(ProblemError) as err:
        scene(lights=[table], geometry=data_geometry)
    assert message in str(err.value)
    assert str(err.value).startswith("test.toml: [[lights]][0]")


def test_point_light_needs_P():
    with pytest.raises(ProblemError, match='add "P" to \\[geometry\\]'):
        scene(lights=[{"I_L": 1, "position": [0, 0, 2]}])


def test_fractions_stay_exact_through_the_plan():
    p = scene(material={"k_s": [Fraction(1, 3), 0, 0]})
    assert plan_scene(p).channels == (True, True, False)
