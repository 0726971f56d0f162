"""A triangle three ways: flat, Gouraud and Phong shading, each held to the oracle.

Canonical: the highlight Gouraud misses (t01: Phong shading's mirror point, exactly
[1.1, 0.8, 0.8]) and the face flat shading leaves black (t02). Seeded random triangles:
every mode against :func:`oracle.triangle_modes` (its own face normal, interpolation and
mpmath shading), in exact and float64.
"""

from __future__ import annotations

import json
import random
from fractions import Fraction

import pytest

import oracle
from phongcalc.answers.outcomes import Outcomes
from phongcalc.api import solve
from phongcalc.explain.triangle import solve_triangle
from phongcalc.input.toml import Where, problem_from_mapping
from phongcalc.printers.base import printer_for

T01 = "problems/t01-gouraud-misses-highlight.toml"
T02 = "problems/t02-flat-black-phong-lit.toml"


def assert_modes_match(answer, data, tol):
    truth = oracle.triangle_modes(data)
    for mode in answer.modes:
        d = answer.mode(mode)
        unclamped = d.value("gouraud" if mode == "gouraud" else "I_unclamped").decimal
        for got, want in zip(unclamped, truth[mode][0], strict=True):
            assert abs(got - float(want)) <= tol * max(1.0, abs(float(want))), mode
        for got, want in zip(d.value("I").decimal, truth[mode][1], strict=True):
            assert abs(got - float(want)) <= tol, mode
    if answer.vertices:
        for d, want in zip(answer.vertices, truth["vertex_colours"], strict=True):
            assert all(abs(g - float(w)) <= tol for g, w in
                       zip(d.value("I_unclamped").decimal, want, strict=True))


def test_gouraud_misses_the_highlight_phong_shading_shows():
    a = solve(T01)
    assert a.phong.value("I_unclamped").exact == "[11/10, 4/5, 4/5]"
    assert a.mode("gouraud").I[0] < 0.5  # the vertices see no highlight: interpolated, none
    assert any(s.startswith("A highlight inside the face") for s in a.comparison)
    assert_modes_match(a, oracle.read_mapping(T01), 1e-15)


def test_a_face_flat_shading_leaves_black_is_lit_by_phong_shading():
    a = solve(T02)
    assert a.flat.I == (0.0, 0.0, 0.0)
    assert a.flat.value("face_normal").exact == "⟨0, 0, 16⟩"
    assert a.phong.I[0] > 0.75 and all(a.checks.values())
    assert any("face normal turns away" in s for s in a.comparison)
    assert_modes_match(a, oracle.read_mapping(T02), 1e-15)


def test_the_json_shading_object_has_the_modes_asked():
    (obj,) = json.loads(printer_for("json").doprint(Outcomes((solve(T01),))))
    assert obj["kind"] == "triangle"
    assert set(obj["shading"]) == {"flat", "gouraud", "phong"}
    assert obj["shading"]["phong"]["I_unclamped"] == [1.1, 0.8, 0.8]
    assert obj["shading"]["phong"]["N_hat"] == [0.0, 0.0, 1.0]
    assert len(obj["shading"]["gouraud"]["vertex_colours"]) == 3
    assert [d["at"] for d in obj["derivations"]][-1].startswith("Phong shading")


# Seeded random triangles ---------------------------------------------------------------------
def random_triangle(seed: int, shading: str = "all") -> dict:
    rng = random.Random(seed)

    def v(lo=-3, hi=3):
        return [rng.randint(lo, hi) for _ in range(3)]

    while True:
        ps = [v() for _ in range(3)]
        u = [ps[1][c] - ps[0][c] for c in range(3)]
        w = [ps[2][c] - ps[0][c] for c in range(3)]
        face = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
        if any(face):
            break
    ns = [[f + rng.randint(-2, 2) for f in face] for _ in range(3)]
    a, b = rng.randint(1, 5), rng.randint(1, 5)
    at = [Fraction(a, a + b + 2), Fraction(b, a + b + 2), Fraction(2, a + b + 2)]
    eye = [2 * f + rng.randint(-2, 2) for f in face]
    return {
        "problem": {"title": f"random triangle {seed}",
                    "model": rng.choice(["phong", "blinn-phong"])},
        "ambient": {"I_a": Fraction(1, 10)},
        "material": {"k_a": 1, "k_d": [Fraction(3, 5), Fraction(1, 2), Fraction(2, 5)],
                     "k_s": Fraction(1, 2), "n": rng.choice([1, 5, 20])},
        "lights": [{"I_L": 1, "L": v(-4, 4) or [0, 0, 1]},
                   {"I_L": Fraction(1, 2), "position": [7, 5, 9]}],
        "triangle": {"positions": ps, "normals": ns, "at": at, "shading": shading},
        "geometry": {"eye": eye},
    }


def loaded(data):
    try:
        return problem_from_mapping(data, Where("<random triangle>"))
    except Exception as exc:  # a degenerate draw (a zero normal sum, L of zero length)
        pytest.skip(str(exc))


@pytest.mark.parametrize("seed", range(8))
def test_random_triangles_in_float64_match_the_oracle(seed):
    data = random_triangle(seed)
    answer = solve_triangle(loaded(data), "float64")
    assert_modes_match(answer, data, 1e-12)


# Seeds whose model is Phong's: exact without sympy (a Blinn-Phong seed takes sympy seconds).
@pytest.mark.parametrize(("seed", "mode"), [(0, "flat"), (1, "gouraud"), (3, "phong"), (4, "all")])
def test_random_triangles_exactly_match_the_oracle(seed, mode):
    data = random_triangle(seed, shading=mode)
    answer = solve_triangle(loaded(data), "exact")
    assert answer.modes == ((mode,) if mode != "all" else ("flat", "gouraud", "phong"))
    assert all(d.precision == "exact" for _, d in answer.derivations())
    assert_modes_match(answer, data, 1e-15)


@pytest.mark.parametrize("fmt", ["text", "markdown", "latex", "json"])
def test_every_format_prints_a_triangles_modes(fmt):
    out = printer_for(fmt).doprint(Outcomes((solve(T02),)))
    for words in ("Flat shading", "Gouraud shading", "Phong shading"):
        assert words in out, (fmt, words)
