"""The oracle itself (tests/oracle.py) against values that do not come from phongcalc.

Canonical: every point problem file's own ``[expected]`` answer (the lecture's questions and the
homework scene, at their stated tolerance), and the lecture's exact forms: point P (question 8)
I_unclamped = 31/50 + 3√2/10, the grey world's mirror point (question 9) 0.8 + 0.35√2 along its
sweep. Known-hard: the conventions README states for the edges of the model (0^0 = 1, the gate,
Ĥ undefined where L̂ = −V̂, a spot cutoff of 180, a light in shadow, clamping). Seeded random:
invariants of the formula (scaling a vector changes nothing; each term in its range).
"""

import random
import tomllib
from fractions import Fraction

import pytest

import oracle
from conftest import PROBLEMS
from oracle import mp, mpf

POINTS = [p for p in PROBLEMS if not any(f"[{s}]" in p.read_text() for s in
                                        ("sweep", "sphere", "transform", "triangle"))]
PIPELINE = [p for p in PROBLEMS if "[transform]" in p.read_text() or "[triangle]" in p.read_text()]


@pytest.mark.parametrize("path", POINTS, ids=lambda p: p.name)
def test_the_oracle_replays_every_point_files_expected_answer(path):
    expected = tomllib.loads(path.read_text(encoding="utf-8"))["expected"]
    truth = oracle.shade(path)
    for key in ("I", "I_unclamped"):
        want = expected[key] if isinstance(expected[key], list) else [expected[key]] * 3
        for got, w in zip(truth[key], want, strict=True):
            assert abs(got - mpf(str(w))) <= mpf(str(expected["tolerance"])), (key, got, w)


def test_point_p_is_the_lectures_exact_value():
    truth = oracle.shade("problems/q08-point-p.toml")
    exact = mpf("0.62") + 3 * mp.sqrt(2) / 10  # 31/50 + 3√2/10
    assert abs(truth.I_unclamped[0] - exact) < mpf(10) ** -55
    assert truth.I_unclamped[2] == 0 and [float(x) for x in truth.I] == [1, 1, 0]
    assert abs(truth.lights[0].N_dot_L - 1 / mp.sqrt(2)) < mpf(10) ** -55  # 1/√2, not 0.7


def test_the_grey_world_sweep_peaks_at_the_mirror_point():
    """Question 9: the point moves from x = −4 to 4; at x = 0, R̂·V̂ = 1 and I = 0.8 + 0.35√2."""
    sweep = oracle.from_toml("problems/q09-grey-world-sweep.toml")
    mirror = oracle.shade(sweep.at([0, 0, 0]))
    assert abs(mirror.lights[0].R_dot_V - 1) < mpf(10) ** -55
    assert abs(mirror.I_unclamped[0] - (mpf("0.8") + mpf("0.35") * mp.sqrt(2))) < mpf(10) ** -55
    for x in ("-4", "-1", "0.5", "3"):
        assert oracle.shade(sweep.at([Fraction(x), 0, 0])).I_unclamped[0] < mirror.I_unclamped[0]


def edge(**changes):
    """A unit scene (N = V = +z, one white light along L) with the changes given."""
    spec = {"I_a": ["0.2"] * 3, "k_a": ["0.5"] * 3, "k_d": ["0.6"] * 3, "k_s": ["0.5"] * 3,
            "n": "10", "N": [0, 0, 1], "V": [0, 0, 1],
            "lights": [{"I_L": ["1"] * 3, "L": [0, 0, 1]}]}
    light = changes.pop("light", {})
    spec["lights"] = [{**spec["lights"][0], **light}]
    return oracle.shade({**spec, **changes})


def test_the_conventions_at_the_edges_of_the_model():
    ambient = mpf("0.1")
    # n = 0: 0^0 = 1, so a back-lit light still has a factor of 1 where the gate is off.
    backlit = {"L": [0, 1, -1]}
    assert edge(n="0", gate=False, light=backlit).lights[0].spec_factor == 1
    assert edge(n="0", light=backlit).lights[0].spec_factor == 0  # the gate: N̂·L̂ ≤ 0
    assert edge(n="0", light=backlit).I_unclamped[0] == ambient
    # A grazing light (N·L = 0 exactly) is unlit: no diffuse, no gated highlight.
    grazing = edge(light={"L": [1, 0, 0]})
    assert grazing.diffuse[0] == 0 and grazing.specular[0] == 0
    # Blinn-Phong where L̂ = −V̂: Ĥ undefined, N̂·Ĥ = 0.
    opposite = edge(model="blinn-phong", gate=False, V=[0, 3, -4], light={"L": [0, -3, 4]})
    assert opposite.lights[0].H_hat is None and opposite.lights[0].N_dot_H == 0
    # A spot cutoff of 180 is no spotlight (OpenGL 2.1 §2.14.1); 90 is a cone.
    spot = {"position": [3, 0, 4], "spot_direction": [0, 0, 1], "spot_exponent": "2"}
    point = {"P": [0, 0, 0], "eye": [0, 1, 3], "V": None}
    none = edge(**point, light={"position": [3, 0, 4], "L": None})
    assert edge(**point, light={**spot, "spot_cutoff": 180, "L": None}).I == none.I
    assert edge(**point, light={**spot, "spot_cutoff": 90, "L": None}).I_unclamped[0] == ambient
    # A light in shadow adds nothing; I is clamped to [0, 1], I_unclamped is not.
    assert edge(light={"in_shadow": True}).I_unclamped[0] == ambient
    bright = edge(k_d=["2"] * 3)
    assert abs(bright.I_unclamped[0] - mpf("2.6")) < mpf(10) ** -55 and bright.I[0] == 1


@pytest.mark.parametrize("seed", range(5))
def test_seeded_random_scenes_keep_the_formulas_invariants(seed):
    """Scaling N, V or L by a positive number changes no term; each term lies in its range."""
    rng = random.Random(seed)

    def vec():
        return [Fraction(rng.randint(-9, 9), rng.randint(1, 9)) for _ in range(2)] + [
            Fraction(rng.randint(1, 9))]

    spec = {"I_a": ["0.2"] * 3, "k_a": ["0.5"] * 3, "k_d": ["0.6"] * 3, "k_s": ["0.5"] * 3,
            "n": str(rng.randint(0, 60)), "N": vec(), "V": vec(),
            "model": rng.choice(["phong", "blinn-phong"]), "gate": rng.random() < 0.5,
            "lights": [{"I_L": ["1"] * 3, "L": vec()} for _ in range(2)]}
    base = oracle.shade(spec)
    k = Fraction(rng.randint(1, 10**6), rng.randint(1, 10**6))
    scaled = dict(spec, N=[k * x for x in spec["N"]], V=[k * x for x in spec["V"]],
                  lights=[dict(lt, L=[k * x for x in lt["L"]]) for lt in spec["lights"]])
    again = oracle.shade(scaled)
    for a, b in zip(base.I_unclamped, again.I_unclamped, strict=True):
        assert abs(a - b) < mpf(10) ** -50
    for light in base.lights:
        assert 0 <= light.spec_factor <= 1 + mpf(10) ** -50
        assert -1 - mpf(10) ** -50 <= light.N_dot_L <= 1 + mpf(10) ** -50
    assert all(0 <= x <= 1 for x in base.I)


@pytest.mark.parametrize("path", PIPELINE, ids=lambda p: p.name)
def test_the_oracle_replays_the_eye_space_and_triangle_files_expected_answers(path):
    """Eye space (its own Gauss–Jordan normal matrix) and the triangle's modes (the one
    [expected] is about: Phong shading's for all) against each file's [expected]."""
    data = oracle.read_mapping(path)
    expected = data["expected"]
    if "transform" in data:
        truth = oracle.shade(oracle.eye_space(data).scene)
        got = {"I": truth.I, "I_unclamped": truth.I_unclamped}
    else:
        mode = data["triangle"].get("shading", "all")
        unclamped, clamped = oracle.triangle_modes(data)["phong" if mode == "all" else mode]
        got = {"I": clamped, "I_unclamped": unclamped}
    for key in ("I", "I_unclamped"):
        if key in expected:
            for g, w in zip(got[key], expected[key], strict=True):
                assert abs(g - mpf(str(w))) <= mpf(str(expected["tolerance"])), (key, g, w)


def test_point_p_from_a_camera_is_question_8_in_eye_space():
    """gluLookAt by hand: camera at (11, 2, 3) looking at (1, 2, 3), up +y: rows s = (0, 0, −1),
    u = (0, 1, 0), −f = (1, 0, 0); the world normal (2, 0, 2) becomes (−2, 0, 2)."""
    e = oracle.eye_space(oracle.read_mapping("problems/e02-point-p-from-camera.toml"))
    assert e.N == (-2, 0, 2) and e.V == (0, 0, 10) and e.lights[0].L == (-10, 0, 0)
    truth = oracle.shade(e.scene)
    assert abs(truth.I_unclamped[0] - (mpf("0.62") + 3 * mp.sqrt(2) / 10)) < mpf(10) ** -55


def test_the_normal_matrix_of_a_scale_is_its_reciprocal():
    """diag(2, 1, 1): the inverse transpose is diag(1/2, 1, 1); M·N is the mistake."""
    e = oracle.eye_space(oracle.read_mapping("problems/e01-scaled-sphere-normal-matrix.toml"))
    assert e.normal_matrix[0][0] == Fraction(1, 2) and e.N == (1, 2, 1)
    assert e.N_by_model_view == (4, 2, 1)


def test_a_triangle_of_equal_normals_gives_flat_equal_to_phong_at_the_centroid():
    """Known case: equal vertex normals along the face normal, a directional light and V the
    same everywhere (a far eye is not needed: diffuse only): every mode is one colour."""
    data = {"problem": {"title": "t"}, "ambient": {"I_a": "0.1"},
            "material": {"k_a": "1", "k_d": "0.5", "k_s": "0", "n": "1"},
            "lights": [{"I_L": "1", "L": ["1", "2", "2"]}],
            "triangle": {"positions": [["0", "0", "0"], ["1", "0", "0"], ["0", "1", "0"]],
                         "normals": [["0", "0", "3"]] * 3,
                         "at": ["1/3", "1/3", "1/3"]},
            "geometry": {"eye": ["0", "0", "5"]}}
    modes = oracle.triangle_modes(data)
    want = mpf("0.1") + mpf("0.5") * 2 / 3
    for mode in ("flat", "gouraud", "phong", "opengl"):
        assert all(abs(x - want) < mpf(10) ** -50 for x in modes[mode][0]), mode
