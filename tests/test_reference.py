"""phongcalc's numbers against an independent reference: the model written out in mpmath.

The reference (:func:`reference`) is the suite's one independent reference, ``tests/oracle.py``:
the lecture's formula evaluated in 60-digit mpmath straight from the problem's decimals, with
README's conventions and nothing of phongcalc's code:

    I = I_a·k_a + Σ_L [ I_L·k_d·max(0, N̂·L̂) + I_L·k_s·max(0, R̂·V̂)^n ],  R̂ = 2N̂(N̂·L̂) − L̂

L toward the light, V toward the eye; the specular gate (no specular where N̂·L̂ ≤ 0) unless
``gate_specular = false``; 0^0 = 1; Blinn-Phong Ĥ = normalize(L̂ + V̂), N̂·Ĥ = 0 where L̂ = −V̂;
point lights L = position − P, attenuation 1/(a + b·d + c·d²); OpenGL spotlights
max(0, −L̂·D̂)^e inside −L̂·D̂ ≥ cos(cutoff), else 0, and 1 for a cutoff of 180 (no spotlight,
OpenGL 2.1 §2.14.1); a light in shadow adds nothing. The three.js row of ``compare`` has its own
formula here (:func:`threejs_reference`), built on the oracle's vectors.

Three groups, as the house style asks: here, seeded random and known-hard problem files
(``tests/random_scenes.py``: every kind of light, both models, the gate on and off, n from 0 to
500, grazing, back-lit and mirror cases) solved through the CLI and the library in every
precision; in ``tests/test_reference_pictures.py`` the sphere and sweep problems against a brute
force over the same pixels and samples; in ``tests/test_reference_commands.py`` ``compare`` and
``check`` against the formulas and verdicts stated in README.
"""

from __future__ import annotations

from fractions import Fraction

import pytest
from typer.testing import CliRunner

import oracle
from oracle import EXACT_COS_SQUARED, exact_dot
from random_scenes import (
    CASES,
    SPECS,
    agreement,
    exact_differences,
    exact_L,
    flat,
    integer_exponents,
    reference,
    solve_json,
    tolerance,
    toml_of,
)

runner = CliRunner()

# The exact budget is patient here (conftest.patient_exact_budget); `files` is conftest's.
pytestmark = pytest.mark.usefixtures("patient_exact_budget")


# Group 1: seeded random and known-hard problem files, through the CLI and the library ----------
@pytest.mark.parametrize("precision", ["mp:30", "float64", "float32", "float16"])
def test_solve_json_agrees_with_the_reference(files, precision):
    found = agreement(files, SPECS, solve_json(files, precision), precision)
    assert not found, "\n".join(found)


EXACT_SHARES = 4  # sympy is slow: the files in shares, which the test workers run side by side


@pytest.mark.parametrize("share", range(EXACT_SHARES))
def test_exact_json_agrees_with_the_reference_and_its_strings_parse(files, share):
    """Exact: the decimals agree, and every string under ``exact`` (top level and per light)
    is sympy syntax for the value (non-integer exponents: a regression case below)."""
    chosen = range(share, CASES, EXACT_SHARES)
    paths, specs = [files[k] for k in chosen], [SPECS[k] for k in chosen]
    objects = solve_json(paths, "exact")
    found = agreement(paths, specs, objects, "exact")
    for spec, obj in zip(specs, objects, strict=True):
        if integer_exponents(spec):
            assert obj["exact"].keys() >= {"I_unclamped", "I", "N_hat"}
            found += [f"{obj['file']}: {d}" for d in exact_differences(spec, obj)]
    assert not found, "\n".join(found)


def test_exact_strings_of_non_integer_exponents_parse(tmp_path):
    """Regression: n = 0.5001 at R̂·V̂ = √2/2 is kept unexpanded by the exact arithmetic and
    must print as (sqrt(2)/2)**(5001/10000) ≈ 0.841, not (sqrt(2)/2)**5001/10000 ≈ 0."""
    spec = {
        "title": "non-integer n",
        "model": "phong",
        "gate": True,
        "I_a": ["0.2"] * 3,
        "k_a": ["0.6"] * 3,
        "k_d": ["0.6"] * 3,
        "k_s": ["0.5"] * 3,
        "n": "0.5001",
        "N": ["0", "0", "1"],
        "V": ["0", "0", "1"],
        "lights": [{"I_L": ["1"] * 3, "L": ["1", "0", "1"]}],
    }
    path = tmp_path / "n05001.toml"
    path.write_text(toml_of(spec))
    [obj] = solve_json([path], "exact")
    assert exact_differences(spec, obj) == []


def test_library_shade_agrees_with_the_reference():
    """engine.shade (one point, exact facts) in float64, against the reference."""
    import tomllib

    from phongcalc.api import load
    from phongcalc.model.engine import shade

    found = []
    for k, spec in enumerate(SPECS):
        problem = load(tomllib.loads(toml_of(spec)))
        s = shade(problem, "float64")
        ref = reference(spec)
        for key in ("ambient", "I_unclamped", "I"):
            got = s.arith.to_float(getattr(s, key))
            tol = tolerance("float64", spec, key)
            for w, h in zip(flat(ref[key]), flat(got), strict=True):
                if abs(w - h) > tol * max(1, abs(w)):
                    found.append(f"case {k} {key}: shade {h}, reference {w}")
    assert not found, "\n".join(found)


def on_a_boundary(spec, light) -> bool:
    """A grazing light, or a cone whose cutoff the decimals can meet exactly: the batch path
    decides these on rounded values (float cos(90°) is 6e-17), the point path on exact facts."""
    cutoff = light.get("spot_cutoff")
    exact_cone = cutoff is not None and Fraction(cutoff) in EXACT_COS_SQUARED
    return exact_cone or exact_dot(spec["N"], exact_L(spec, light)) == 0


def test_batch_path_agrees_with_the_reference():
    """engine.shade_points on each problem's point (no exact facts: the guards are decided on
    computed values, so lights on a boundary are left out here)."""
    import tomllib

    import numpy as np

    from phongcalc.api import load
    from phongcalc.model.engine import shade_points

    found = []
    for k, spec in enumerate(SPECS):
        if any(on_a_boundary(spec, lt) for lt in spec["lights"]):
            continue
        problem = load(tomllib.loads(toml_of(spec)))
        Ls = [np.array([[float(x) for x in problem.light_vector(lt)]]) for lt in problem.lights]
        distances = [np.array([np.linalg.norm(L)]) for L in Ls]
        lit = [np.array([not lt.in_shadow]) for lt in problem.lights]
        s = shade_points(
            problem,
            "float64",
            np.array([[float(x) for x in problem.N]]),
            np.array([[float(x) for x in problem.V]]),
            Ls,
            distances,
            lit,
        )
        ref = reference(spec)
        got = np.asarray(s.I_unclamped, dtype=float).reshape(-1)[:3]
        tol = tolerance("float64", spec, "I_unclamped")
        for w, h in zip(flat(ref["I_unclamped"]), got, strict=True):
            if abs(w - h) > tol * max(1, abs(w)):
                found.append(f"case {k} I_unclamped: shade_points {h}, reference {w}")
    assert not found, "\n".join(found)



def spot_file(tmp_path, cutoff):
    path = tmp_path / "spot.toml"
    path.write_text(f"""
[problem]
title = "spot"
[ambient]
I_a = 0.2
[material]
k_a = 0.5
k_d = 0.6
k_s = 0.7
n = 10
[[lights]]
I_L = 1
position = [3, 0, 4]
spot_direction = [0, 0, 1]
spot_cutoff = {cutoff}
spot_exponent = 2
[geometry]
P = [0, 0, 0]
N = [0, 0, 1]
eye = [0, 1, 3]
""")
    return path


def test_spot_cutoff_180_is_no_spotlight(tmp_path):
    """OpenGL 2.1 §2.14.1: spot = 1 when the cutoff is 180, whatever exponent and direction.
    The truth: the lecture's formula with no spot factor (phongcalc gave 0.1)."""
    from phongcalc.answers.compare import compare
    from phongcalc.gpu.glsl import shader_program
    from phongcalc.input.toml import load_problem

    path = spot_file(tmp_path, 180)
    truth = float(oracle.shade(path).I_unclamped[0])
    no_spot = oracle.shade(dict(
        I_a=["0.2"] * 3, k_a=["0.5"] * 3, k_d=["0.6"] * 3, k_s=["0.7"] * 3, n="10",
        N=["0", "0", "1"], P=["0", "0", "0"], eye=["0", "1", "3"],
        lights=[{"I_L": ["1"] * 3, "position": ["3", "0", "4"]}]))
    assert truth == float(no_spot.I_unclamped[0])  # the oracle's rule, stated again
    for precision in ("exact", "float64", "mp:30"):
        [obj] = solve_json([path], precision)
        assert obj["I"][0] == pytest.approx(truth, rel=1e-15)
    # The compare table's lecture row and the GLSL both follow the rule.
    rows = compare(load_problem(path))
    assert rows[0].I_unclamped[0] == pytest.approx(truth, rel=1e-15)
    code = shader_program(load_problem(path)).fragment
    assert "spot_cos_cutoff1 == -1.0 ? 1.0" in code
    # A real cone (90°, the widest): the point, at −L̂·D̂ = −4/5, is outside it: ambient only.
    [obj] = solve_json([spot_file(tmp_path, 90)], "exact")
    assert obj["I"][0] == pytest.approx(0.1, rel=1e-15)
    assert float(oracle.shade(spot_file(tmp_path, 90)).I_unclamped[0]) == pytest.approx(0.1)
