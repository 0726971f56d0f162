"""The lecture's answers, at the lecture's own precision, and their exact values separately."""

import numpy as np
import pytest
import sympy as sp

from conftest import PROBLEMS
from phongcalc import derive, load_problem, shade


@pytest.mark.parametrize("path", PROBLEMS, ids=lambda p: p.name)
def test_every_problem_file_replays_its_expected_answer(path):
    problem = load_problem(path)
    assert problem.expected is not None, "every lecture problem states its answer"
    if not problem.is_point:
        pytest.skip("a sweep or sphere: replayed in tests/test_sweep.py and tests/test_sphere.py")
    tol = float(problem.expected.tolerance)
    for precision in ("exact", "float64"):
        shading = shade(problem, precision)
        for key in ("I", "I_unclamped"):
            want = getattr(problem.expected, key)
            got = shading.arith.to_float(getattr(shading, key))
            assert np.allclose(got, [float(x) for x in want], atol=tol, rtol=0), (precision, key)


@pytest.mark.parametrize("path", PROBLEMS, ids=lambda p: p.name)
def test_exact_and_float64_agree_on_every_problem(path):
    problem = load_problem(path)
    exact, f64 = shade(problem, "exact"), shade(problem, "float64")
    for key in ("ambient", "diffuse", "specular", "I_unclamped", "I"):
        want = exact.arith.to_float(getattr(exact, key))
        got = np.asarray(getattr(f64, key), dtype=float)
        # float64 is within a few units of rounding of the exact value.
        assert np.allclose(got, want, rtol=4e-16, atol=4e-16), key


def point_p():
    return derive(shade(load_problem("problems/q08-point-p.toml")))


def test_point_p_at_the_lectures_precision():
    # Lecture Q8: N̂·L̂ ≈ 0.7, R̂ = <0, 0, 1>, R̂·V̂ = 1, I = 0.12 + 0.42 + 0.5 = 1.04 -> [1, 1, 0].
    # The notes round N̂·L̂ to 0.7, so 0.42 and 1.04 hold to the lecture's two decimals only.
    d = point_p()
    assert round(d.value("N_dot_L", 0).decimal, 1) == 0.7
    assert d.value("R_hat", 0).decimal == (0.0, 0.0, 1.0)
    assert d.value("R_dot_V", 0).decimal == 1.0
    assert [round(x, 2) for x in d.value("ambient").decimal] == [0.12, 0.12, 0]
    assert [round(x, 2) for x in d.value("diffuse", 0).decimal] == [0.42, 0.42, 0]
    assert [round(x, 2) for x in d.value("specular", 0).decimal] == [0.5, 0.5, 0]
    assert [round(x, 2) for x in d.value("I_unclamped").decimal] == [1.04, 1.04, 0]
    assert d.value("I").decimal == (1.0, 1.0, 0.0)


def test_point_p_exact_values():
    # Exact derivation (lecture README): N̂ = <-1, 0, 1>/√2, L̂ = <-1, 0, 0>, V̂ = <0, 0, 1>,
    # N̂·L̂ = 1/√2, R̂ = <0, 0, 1>, I = 0.12 + 0.6/√2 + 0.5 = 31/50 + 3√2/10 ≈ 1.0443.
    s = shade(load_problem("problems/q08-point-p.toml"), "exact")
    r2 = sp.sqrt(2)
    assert s.N_hat == (-1 / r2, 0, 1 / r2)
    assert s.V_hat == (0, 0, 1)
    light = s.lights[0]
    assert light.L_hat == (-1, 0, 0)
    assert sp.simplify(light.N_dot_L - 1 / r2) == 0
    assert light.R_hat == (0, 0, 1)
    assert light.spec_dot == 1
    assert light.spec_factor == 1
    assert s.ambient == (sp.Rational(3, 25), sp.Rational(3, 25), 0)
    assert sp.simplify(light.diffuse[0] - sp.Rational(3, 5) / r2) == 0
    assert light.specular == (sp.Rational(1, 2), sp.Rational(1, 2), 0)
    want = sp.Rational(31, 50) + 3 * r2 / 10
    assert sp.simplify(s.I_unclamped[0] - want) == 0 and s.I_unclamped[2] == 0
    assert s.I == (1, 1, 0)
    assert abs(float(want) - 1.0442640687119285) < 1e-15


def test_point_p_derivation_shows_exact_forms():
    d = point_p()
    assert d.value("N_dot_L", 0).exact == "√2/2"
    assert d.value("I_unclamped").exact == "[3√2/10 + 31/50, 3√2/10 + 31/50, 0]"
    assert [s.key for s in d.steps] == [
        "N_hat", "V_hat", "ambient", "L_hat", "N_dot_L", "diffuse", "R_hat", "R_dot_V",
        "spec_factor", "specular", "I_unclamped", "I",
    ]


def test_darkest_and_brightest():
    # Lecture Q3: only ambient, [0.12, 0.12, 0]; Q4: 0.12 + 0.6 + 0.5 = 1.22, clamped to 1.
    dark = shade(load_problem("problems/q03-darkest.toml"))
    assert dark.I_unclamped == (sp.Rational(3, 25), sp.Rational(3, 25), 0)
    bright = shade(load_problem("problems/q04-brightest.toml"))
    assert bright.I_unclamped == (sp.Rational(61, 50), sp.Rational(61, 50), 0)
    assert bright.I == (1, 1, 0)


def test_blue_light_is_black_because_every_product_is_zero():
    # Lecture Q5: "the yellow surface absorbs blue light": black, from the plan alone.
    s = shade(load_problem("problems/q05-blue-light.toml"))
    assert s.I == (0, 0, 0)
    assert s.plan.effects == ()
    assert not s.plan.lights[0].included and "absorbs" in s.plan.lights[0].reason
    assert s.lights[0].L_hat is None  # nothing was computed for the absorbed light


def test_red_light_gives_only_red():
    # Lecture Q6: [0…1, 0, 0]; at the file's point, 0.12 + 0.36 + 0.5·0.6^50 (derived).
    s = shade(load_problem("problems/q06-red-light.toml"))
    assert s.I_unclamped[0] == sp.Rational(12, 25) + sp.Rational(1, 2) * sp.Rational(3, 5) ** 50
    assert s.I_unclamped[1:] == (0, 0)
    assert s.plan.channels == (True, False, False)


def test_white_highlight_with_k_s_one():
    # Lecture Q7: with k_s = [1, 1, 1] the highlight has the light's colour (white).
    s = shade(load_problem("problems/q07-highlight-colour.toml"))
    assert s.specular == (1, 1, 1)
    assert s.I == (1, 1, 1)
