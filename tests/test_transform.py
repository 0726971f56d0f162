"""Eye space ([transform]): the model-view and normal matrices, and the geometry they carry.

Canonical: the lecture's point P from a camera gives question 8's exact answer; the stretched
sphere's normal matrix is diag(1/2, 1, 1) and M·N its mistake. Seeded random: rational
rotations (Cayley), non-uniform scales, a mirror (negative determinant) and translations,
held to the oracle's own eye space (Gauss–Jordan, exact) and its mpmath shading.
"""

from __future__ import annotations

import json
import random
from fractions import Fraction

import pytest

import oracle
from phongcalc.answers.outcomes import Outcomes
from phongcalc.api import solve
from phongcalc.explain.steps import derive
from phongcalc.input.toml import Where, load_problem, problem_from_mapping
from phongcalc.model import transform as tf
from phongcalc.model.engine import shade
from phongcalc.printers.base import printer_for

E01 = "problems/e01-scaled-sphere-normal-matrix.toml"
E02 = "problems/e02-point-p-from-camera.toml"


def test_point_p_from_a_camera_gives_question_8s_exact_answer():
    here, there = solve(E02), solve("problems/q08-point-p.toml")
    assert here.value("I_unclamped").exact == there.value("I_unclamped").exact
    assert here.value("I_unclamped").exact == "[3√2/10 + 31/50, 3√2/10 + 31/50, 0]"
    step = next(s for s in here.steps if s.key == "model_view")
    assert any("rigid" in note and "equals" in note for note in step.notes)


def test_the_stretched_spheres_normal_matrix_and_the_mistake_beside_it():
    d = solve(E01)
    assert d.value("normal_matrix").decimal[0] == (0.5, 0.0, 0.0)
    assert d.value("N_eye").exact == "⟨1, 2, 1⟩"
    assert d.value("N_by_M").exact == "⟨4, 2, 1⟩"
    truth = oracle.eye_space(oracle.read_mapping(E01))
    wrong = oracle.shade(oracle.replace(truth.scene, N=truth.N_by_model_view))
    for got, want in zip(d.value("I_by_M").decimal, wrong.I, strict=True):
        assert abs(got - float(want)) < 1e-15
    assert solve(E02).value("N_by_M") is None  # a rotation: M·N points as the normal matrix's


def test_the_json_transform_object():
    (obj,) = json.loads(printer_for("json").doprint(Outcomes((solve(E01),))))
    t = obj["transform"]
    assert t["model_view"][2] == [0.0, 0.0, 1.0, -10.0]
    assert t["normal_matrix"][0] == [0.5, 0.0, 0.0]
    assert t["eye_space"]["N"] == [1.0, 2.0, 1.0] and t["eye_space"]["V"] == [-4.0, -2.0, 9.0]
    assert t["eye_space"]["lights"] == [{"L": [0.0, 3.0, 4.0]}]
    assert t["N_by_model_view"] == [4.0, 2.0, 1.0]


# Seeded random transforms -------------------------------------------------------------------
def cayley(rng: random.Random):
    """A rational rotation (I − A)(I + A)⁻¹ of a rational skew matrix A."""
    a, b, c = (Fraction(rng.randint(-3, 3), rng.randint(1, 3)) for _ in range(3))
    A = ((0, -a, b), (a, 0, -c), (-b, c, 0))
    I = tf.identity(3)
    minus = tuple(tuple(I[i][j] - A[i][j] for j in range(3)) for i in range(3))
    plus = tuple(tuple(I[i][j] + A[i][j] for j in range(3)) for i in range(3))
    inv = tuple(tuple(x for x in row) for row in tf.transpose(tf.normal_matrix(
        (*(row + (0,) for row in plus), (0, 0, 0, 1)))))
    return tf.matmul(minus, inv)


def four(R, t=(0, 0, 0)):
    return tuple(tuple(R[i]) + (t[i],) for i in range(3)) + ((0, 0, 0, 1),)


def text(M):
    return [[str(Fraction(x)) for x in row] for row in M]


def random_transform_scene(seed: int) -> dict:
    rng = random.Random(seed)
    R = cayley(rng)
    factors = (Fraction(rng.choice([1, 2, 3, -1, Fraction(1, 2)])) for _ in range(3))
    S = tf.upper3(tf.scale(*factors))
    if seed % 4 == 0:  # a mirror: negative determinant
        S = tuple(tuple(-x if i == 0 else x for x in row) for i, row in enumerate(S))
    model = four(tf.matmul(R, S), tuple(rng.randint(-2, 2) for _ in range(3)))
    view = four(cayley(rng), (0, 0, -8))
    lights = [{"I_L": [1, 1, 1], "L": [rng.randint(-3, 3), rng.randint(1, 3), 2]},
              {"I_L": [0.5, 0.5, 0.5], "position": [rng.randint(-5, 5), 6, rng.randint(-5, 5)],
               "attenuation": [1, 0.1, 0]}]
    return {
        "problem": {"title": f"random transform {seed}"},
        "ambient": {"I_a": "0.1"},
        "material": {"k_a": "1", "k_d": ["0.6", "0.5", "0.4"], "k_s": "0.5", "n": 8},
        "lights": lights,
        "geometry": {"P": [rng.randint(-2, 2) for _ in range(3)],
                     "N": [rng.randint(-2, 2) or 1 for _ in range(3)]},
        "transform": {"model": text(model), "view": text(view)},
    }


def fractions(mapping):
    """The TOML-shaped scene with "p/q" strings as the numbers the loader takes."""
    def conv(x):
        if isinstance(x, dict):
            return {k: conv(v) for k, v in x.items()}
        if isinstance(x, list):
            return [conv(v) for v in x]
        if isinstance(x, str):
            try:
                return Fraction(x)
            except ValueError:  # a title
                return x
        return x
    return conv(mapping)


@pytest.mark.parametrize("seed", range(12))
def test_random_transforms_match_the_oracle(seed):
    data = random_transform_scene(seed)
    problem = problem_from_mapping(fractions(data), Where(f"<random {seed}>"))
    truth = oracle.eye_space(fractions(data))
    assert problem.N == truth.N and problem.P == truth.P and problem.V == truth.V
    assert problem.transform.normal_matrix == truth.normal_matrix
    assert [(lt.L, lt.position) for lt in problem.lights] == [
        (lt.L, lt.position) for lt in truth.lights]
    d = derive(shade(problem, "mp:60"))
    want = oracle.shade(truth.scene)
    for got, w in zip(d.value("I_unclamped").decimal, want.I_unclamped, strict=True):
        assert abs(got - float(w)) <= 1e-15 * max(1.0, abs(float(w)))
    if not tf.is_similarity(problem.transform.model_view):  # the aside: M·N and its colour
        assert d.value("N_by_M").decimal == tuple(float(x) for x in truth.N_by_model_view)


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize(("precision", "tol"), [("float64", 1e-13), ("float32", 2e-5)])
def test_float_precisions_compute_eye_space_in_their_own_numbers(seed, precision, tol):
    """The transform in float64 or float32 (the matrix products and the normal matrix rounded,
    as a vertex shader's are) stays within the precision's rounding of the oracle, and the
    eye-space steps show the rounded vectors with their error against the exact ones."""
    data = random_transform_scene(seed)
    problem = problem_from_mapping(fractions(data), Where(f"<random {seed}>"))
    truth = oracle.eye_space(fractions(data))
    d = derive(shade(problem, precision))
    want = oracle.shade(truth.scene).I_unclamped
    for got, w in zip(d.value("I_unclamped").decimal, want, strict=True):
        assert abs(got - float(w)) <= tol * max(1.0, abs(float(w)))
    N_eye = d.value("N_eye")
    assert N_eye.exact is None and N_eye.error is not None
    for got, w in zip(N_eye.decimal, truth.N, strict=True):
        assert abs(got - float(w)) <= tol * max(1.0, abs(float(w)))
    from phongcalc.model.arith import arith_for
    from phongcalc.model.transform import eye_geometry

    rounded = eye_geometry(problem.transform, arith_for(precision).scalar)["N"]
    assert N_eye.decimal == tuple(float(x) for x in rounded)  # the shading's own numbers


def test_a_mirroring_model_keeps_the_normal_outside():
    """det < 0: the inverse transpose is still what carries normals (its note says so)."""
    data = random_transform_scene(0)
    problem = problem_from_mapping(fractions(data), Where("<mirror>"))
    assert tf.det3(tf.upper3(problem.transform.model_view)) < 0
    d = derive(shade(problem, "float64"))
    assert any("mirrors" in n for s in d.steps if s.key == "normal_matrix" for n in s.notes)


@pytest.mark.parametrize("fmt", ["text", "markdown", "latex", "json"])
def test_every_format_shows_the_eye_space_steps(fmt):
    out = printer_for(fmt).doprint(Outcomes((solve(E01),)))
    assert "N_eye" in out or "N_{eye}" in out
    assert "M₃ₓ₃·N" in out or r"M_{3\times3} N" in out or "N_by_M" in out


def test_the_problem_file_loads_lights_in_world_space():
    p = load_problem(E02)
    assert p.transform.lights[0].L == (0, 0, 10) and p.lights[0].L == (-10, 0, 0)
