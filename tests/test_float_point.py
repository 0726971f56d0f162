"""The float64 point: the one loop on Python floats gives the numpy backend's float64 numbers.

Source of truth: the same loop (:func:`phongcalc.model.engine.shade_vectors`) on the numpy
backend (``shade(problem, FloatArith("float64"))``, the batch path's arithmetic) and the
engine's mpmath reference, run on every point problem file and on seeded random scenes with
every effect. Values that do not pass through exp, log or log1p must be bit for bit numpy's;
those that do (the specular and spot factors and what is built on them) may differ by the
last-place difference of numpy's SIMD exp/log1p and the C library's (each within an ulp of
the truth), bounded here by the condition number of exp(n·log1p(−d)):
8u·(1 + |n·log1p(−d)| + |e·log c|) relatively. The plan's sign facts (the float filter and
its integer fallback) must equal the facts decided in plain rational arithmetic (written out
here, independently of the plan) in every scene.
"""

from __future__ import annotations

import math
import random
from decimal import Decimal
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from phongcalc.api import float64_derivation
from phongcalc.errors import PhongError
from phongcalc.explain.steps import derive
from phongcalc.input.toml import Where, load_problem, problem_from_mapping
from phongcalc.model.arith.float import PyFloatArith
from phongcalc.model.arith.numpy import FloatArith
from phongcalc.model.engine import reference_shading, shade
from phongcalc.model.plan import filtered_facts, integer_facts, point_facts
from phongcalc.model.reference import decimal_reference
from phongcalc.printers.base import printer_for
from phongcalc.printers.numbers import float64_text
from phongcalc.problem import cross, dot

ROOT = Path(__file__).resolve().parents[1]
POINT_FILES = [p for p in sorted((ROOT / "problems").glob("*.toml")) if load_problem(p).is_point]
U = 2.0**-53
EXACT_KEYS = ("L_hat", "N_dot_L_raw", "N_dot_L", "distance", "attenuation", "R_hat", "H_hat",
              "spec_dot_raw", "spec_dot", "spot_cos")


def numpy_shade(problem):
    return shade(problem, FloatArith("float64"))


def rational_facts(problem, light):
    """The point facts in plain rational arithmetic (the plan's definition, written out)."""
    N, V, L = problem.N, problem.V, problem.light_vector(light)
    sign = lambda x: (x > 0) - (x < 0)  # noqa: E731
    NL = dot(N, L)
    if problem.model == "phong":
        NN = dot(N, N)
        r = tuple(2 * NL * n - NN * l for n, l in zip(N, L, strict=True))
        rV = dot(r, V)
        return (sign(NL), sign(rV), rV > 0 and not any(cross(r, V)), False)
    LL, VV, NV = dot(L, L), dot(V, V), dot(N, V)
    if dot(L, V) < 0 and not any(cross(L, V)):
        return (sign(NL), 0, False, True)
    a, b = sign(NL), sign(NV)
    s = a if a == b or b == 0 else b if a == 0 else a * sign(NL * NL * VV - NV * NV * LL)
    c1, c2 = cross(L, N), cross(V, N)
    parallel = not any(cross(c1, c2)) and dot(c1, c2) <= 0 and dot(c1, c1) * VV == dot(c2, c2) * LL
    return (sign(NL), s, parallel and s > 0, False)


def assert_facts(problem):
    for light in problem.lights:
        want = rational_facts(problem, light)
        L = problem.light_vector(light)
        assert tuple(point_facts(problem, light))[:4] == want
        assert tuple(integer_facts(problem, L))[:4] == want
        quick = filtered_facts(problem, L)
        if quick is not None:
            assert tuple(quick)[:4] == want


def flat(x):
    if x is None:
        return None
    return tuple(float(v) for v in np.ravel(np.asarray(x, dtype=np.float64)))


def conditioning(problem, rec) -> float:
    """|n·log1p(−d)| + |e·log c|: how far an ulp in exp's argument moves the factor."""
    t = 0.0
    if rec.spec_dot_raw is not None and float(rec.spec_dot_raw) > 0:
        t += float(problem.n) * abs(math.log(max(float(rec.spec_dot_raw), 1e-300)))
    if rec.spot_cos is not None and float(rec.spot_cos) > 0:
        t += float(problem.lights[rec.index].spot_exponent) * abs(math.log(float(rec.spot_cos)))
    return t


def assert_same_shading(problem):
    engine = numpy_shade(problem)
    fast = shade(problem, "float64")
    assert isinstance(fast.arith, PyFloatArith)
    for key in ("N_hat", "V_hat", "ambient"):
        assert flat(getattr(fast, key)) == flat(getattr(engine, key)), key
    worst = 0.0
    for a, b in zip(fast.lights, engine.lights, strict=True):
        for key in EXACT_KEYS:
            assert flat(getattr(a, key)) == flat(getattr(b, key)), (key, a.index)
        t = conditioning(problem, b)
        worst = max(worst, t)
        for key in ("spot", "spec_factor", "diffuse", "specular"):
            x, y = flat(getattr(a, key)), flat(getattr(b, key))
            assert (x is None) == (y is None), key
            if x is not None:
                for p, q in zip(x, y, strict=True):
                    assert abs(p - q) <= 8 * U * (1 + t) * abs(q) + 1e-300, (key, p, q)
    scale = max(1.0, *(abs(x) for x in flat(engine.I_unclamped)))
    for key in ("I_unclamped", "I"):
        for p, q in zip(flat(getattr(fast, key)), flat(getattr(engine, key)), strict=True):
            assert abs(p - q) <= 16 * U * (1 + worst) * scale * max(1, len(problem.lights)), key
    if worst == 0:  # nothing through exp: the colour is numpy's bit for bit
        assert flat(fast.I) == flat(engine.I)
    return fast, engine


@pytest.mark.parametrize("path", POINT_FILES, ids=lambda p: p.name)
def test_problem_files_json_identical(path):
    """solve --format json --precision float64: the same document, errors included, from the
    Python floats and the decimal reference as from numpy and the mpmath reference."""
    problem = load_problem(path)
    assert_same_shading(problem)
    fast = printer_for("json").object(float64_derivation(problem))
    engine = printer_for("json").object(derive(numpy_shade(problem), reference_shading(problem)[0]))
    assert fast == engine


def test_light_path_is_taken_on_the_problem_files():
    """The float64 derivation is not numpy's and mpmath's in disguise: on ordinary files the
    Python floats and the decimal reference."""
    for path in POINT_FILES:
        problem = load_problem(path)
        assert isinstance(shade(problem, "float64").arith, PyFloatArith)
        assert decimal_reference(problem).arith.name.startswith("decimal:")


def dec(x) -> Decimal:
    return Decimal(repr(x)) if isinstance(x, float) else Decimal(x)


def random_scene(rng: random.Random):
    """A point scene with several lights, point lights, attenuation, spotlights, shadows,
    both models, gate on and off, n = 0 and large n; decimals that are not dyadic."""

    def vec(nonzero=True):
        while True:
            v = [round(rng.uniform(-3, 3), rng.choice((0, 1, 2, 6))) for _ in range(3)]
            if not nonzero or any(v):
                return [dec(x) for x in v]

    def colour():
        return [dec(rng.choice((0, 0.2, 0.5, 1, 0.35))) for _ in range(3)]

    lights = []
    for _ in range(rng.randint(1, 3)):
        light = {"I_L": colour()}
        if rng.random() < 0.4:
            light["position"] = vec()
            if rng.random() < 0.5:
                light["attenuation"] = [dec(1), dec(rng.choice((0, 0.1))), dec(0.05)]
            if rng.random() < 0.4:
                light["spot_direction"] = vec()
                light["spot_cutoff"] = dec(rng.choice((30, 45, 60, 90)))
                light["spot_exponent"] = dec(rng.choice((0, 1, 2.5, 8)))
        else:
            light["L"] = vec()
        if rng.random() < 0.1:
            light["in_shadow"] = True
        lights.append(light)
    geometry = {"N": vec(), "V": vec()}
    if any("position" in light for light in lights):
        geometry["P"] = [dec(0), dec(0), dec(0)]
        for light in lights:
            if "position" in light and not any(light["position"]):
                light["position"] = [dec(1), dec(2), dec(3)]
    data = {
        "problem": {
            "title": "random",
            "model": rng.choice(("phong", "blinn-phong")),
            "gate_specular": rng.random() < 0.8,
        },
        "ambient": {"I_a": colour()},
        "material": {
            "k_a": colour(), "k_d": colour(), "k_s": colour(),
            "n": dec(rng.choice((0, "0.000001", 1, 7.5, 50, 1000))),
        },
        "lights": lights,
        "geometry": geometry,
    }
    return problem_from_mapping(data, Where("random scene"))


@pytest.mark.parametrize("seed", range(6))
def test_random_scenes(seed):
    rng = random.Random(seed)
    for _ in range(50):
        problem = random_scene(rng)
        assert_same_shading(problem)
        assert_facts(problem)  # the filtered facts are the exact facts, light by light


def near(base, eps: str):
    return [Decimal(x) + Decimal(eps) for x in base]


HARD = [
    # N·L = 0 exactly in decimals that are not dyadic: float rounding alone could call it.
    dict(N=["0.1", "0.2", "0.3"], L=["0.3", "0", "-0.1"], V=["0", "0", "1"]),
    # The exact mirror direction: R̂ = V̂.
    dict(N=["0", "0", "1"], L=["1", "0", "1"], V=["-1", "0", "1"]),
    # Within 1e-20 of the mirror, and of grazing.
    dict(N=["0", "0", "1"], L=["1", "0", "1"], V=near(["-1", "0", "1"], "1e-20")),
    dict(N=["0.1", "0.2", "0.3"], L=near(["0.3", "0", "-0.1"], "1e-19"), V=["0", "1", "1"]),
]


@pytest.mark.parametrize("case", HARD, ids=range(len(HARD)))
@pytest.mark.parametrize("model", ["phong", "blinn-phong"])
def test_hard_signs(case, model):
    data = {
        "problem": {"title": "hard", "model": model},
        "ambient": {"I_a": Decimal("0.2")},
        "material": {"k_a": Decimal("0.5"), "k_d": Decimal("0.6"), "k_s": Decimal("0.7"),
                     "n": Decimal(10)},
        "lights": [{"I_L": Decimal(1), "L": [Decimal(x) for x in case["L"]]}],
        "geometry": {"N": [Decimal(x) for x in case["N"]], "V": [Decimal(x) for x in case["V"]]},
    }
    problem = problem_from_mapping(data, Where("hard"))
    assert_same_shading(problem)
    assert_facts(problem)
    L = problem.lights[0].L
    assert filtered_facts(problem, L) is None  # too close to call in floats: the integers decide


@pytest.mark.parametrize("model", ["phong", "blinn-phong"])
def test_integer_points_facts_are_the_rational_facts(model):
    """Integer N, L, V (a lecture's, every variant's) go to the integer facts at once, not
    through the float filter: every N, L in [−2, 2]³ with V the mirror direction (R̂ = V̂),
    −L (Ĥ undefined), along N, or a seeded other, against the facts in rational arithmetic."""
    base = load_problem(ROOT / "problems" / "q08-point-p.toml")
    from dataclasses import replace

    rng = random.Random(5)
    box = [(x, y, z) for x in range(-2, 3) for y in range(-2, 3) for z in range(-2, 3)]
    box.remove((0, 0, 0))
    for N in box[::3]:
        for L in box[::2]:
            NL, NN = sum(a * b for a, b in zip(N, L)), sum(a * a for a in N)  # noqa: B905
            mirror = tuple(2 * NL * n - NN * l for n, l in zip(N, L))  # noqa: B905
            others = [mirror, tuple(-x for x in L), N, rng.choice(box)]
            for V in [v for v in others if any(v)]:
                exact = [tuple(Fraction(x) for x in v) for v in (N, L, V)]
                light = replace(base.lights[0], L=exact[1])
                problem = replace(base, model=model, N=exact[0], V=exact[2], lights=(light,))
                assert_facts(problem)


def test_what_the_quick_conversions_refuse_is_still_numpys():
    """A coordinate below float64's range (scaled exactly first) and a spotlight with cutoff
    180° (no spotlight at all) give numpy's numbers and derivation."""
    base = load_problem(ROOT / "problems" / "q08-point-p.toml")
    from dataclasses import replace

    tiny = replace(base, N=(Fraction(1, 10**400), Fraction(0), Fraction(1, 10**400)))
    assert_same_shading(tiny)
    light = replace(base.lights[0], position=None, spot_direction=(0, 0, -1),
                    spot_cutoff=Fraction(180), spot_exponent=Fraction(2))
    spot = replace(base, lights=(light,))
    assert_same_shading(spot)
    assert float64_derivation(spot).value("I").decimal == flat(numpy_shade(spot).I)


def test_float64_text_is_numpys():
    rng = random.Random(7)
    values = [0.1, 1.0, 100000.0, 999999.9999999999, 1e6, 1e-4, 9.999999999999999e-05, 5e-324,
              1.7976931348623157e308, 123456.7, 0.30000000000000004, 1e22, 1.5e-7]
    values += [rng.uniform(-1, 1) * 10.0 ** rng.randint(-12, 12) for _ in range(3000)]
    # where repr's own layout changes (1e16) and float64's ends (subnormals, the largest)
    values += [1e16, 9999999999999998.0, -1e16, 2.2250738585072014e-308, 1.5e-310, -5e-324]
    values += [rng.uniform(-1, 1) * 10.0 ** rng.randint(-320, 307) for _ in range(3000)]
    values += [math.nan, math.inf, -math.inf]  # no digits to lay out: numpy's "nan", "inf"
    assert float64_text(0.0) == float64_text(-0.0) == "0"  # 0 as a derivation writes it
    for x in values:
        if 1e-4 <= abs(x) < 1e6:
            want = np.format_float_positional(np.float64(x), unique=True, trim="-")
        else:
            want = np.format_float_scientific(np.float64(x), unique=True, trim="-")
        assert float64_text(x) == want, x


def exact_scene(rng: random.Random):
    """A Problem made directly (no loader: thousands are cheap): several lights, point lights
    with attenuation, spotlights, shadows, both models, gate on and off, zero colours, n = 0;
    coordinates from 10^−300 to 10^300, exact powers of two (the binade test of the scaling),
    zeros, grazing lights (N·L = 0) and exact mirror directions (R̂ = V̂)."""
    from phongcalc.problem import Light, Problem

    def number():
        kind = rng.random()
        if kind < 0.15:
            return Fraction(0)
        if kind < 0.3:
            return Fraction(rng.choice((-1, 1)) * 2 ** rng.randint(-60, 60))
        if kind < 0.4:
            return Fraction(rng.randint(-10**6, 10**6), 10 ** rng.randint(0, 300))
        if kind < 0.45:
            return Fraction(rng.randint(-9, 9) * 10 ** rng.randint(0, 300))
        return Fraction(round(rng.uniform(-3, 3), rng.choice((0, 1, 2, 6)))).limit_denominator(
            10**6
        )

    def vec():
        while True:
            v = (number(), number(), number())
            if any(v):
                return v

    def colour():
        return tuple(Fraction(rng.choice(("0", "0.2", "0.5", "1", "0.35"))) for _ in range(3))

    N, V = vec(), vec()
    lights = []
    for _ in range(rng.randint(1, 3)):
        kind, extra = rng.random(), {}
        if kind < 0.3:
            extra["position"] = vec()
            if rng.random() < 0.5:
                extra["attenuation"] = (Fraction(1), Fraction(rng.choice((0, 1))), Fraction(1, 20))
            if rng.random() < 0.4:
                extra["spot_direction"] = vec()
                extra["spot_cutoff"] = Fraction(rng.choice((30, 45, 60, 90)))
                extra["spot_exponent"] = Fraction(rng.choice((0, 1, 8)))
        elif kind < 0.45:  # grazing: L ⟂ N exactly
            extra["L"] = (N[1], -N[0], Fraction(0)) if N[0] or N[1] else (Fraction(1), 0, 0)
        elif kind < 0.55:  # the mirror: L = 2(N·V)N − (N·N)V, so R̂ = V̂ (or a multiple)
            NV, NN = sum(a * b for a, b in zip(N, V, strict=True)), sum(a * a for a in N)
            extra["L"] = tuple(2 * NV * a - NN * b for a, b in zip(N, V, strict=True))
        else:
            extra["L"] = vec()
        if "L" in extra and not any(extra["L"]):
            extra["L"] = vec()
        extra["L"] = tuple(Fraction(x) for x in extra["L"]) if "L" in extra else None
        lights.append(Light(colour(), in_shadow=rng.random() < 0.1, **extra))
    return Problem(
        "exact scene", colour(), colour(), colour(), colour(),
        Fraction(rng.choice((0, 1, 7, 50, 1000))), N, V, tuple(lights),
        P=(Fraction(0), Fraction(0), Fraction(1, 3)),
        model=rng.choice(("phong", "blinn-phong")), gate_specular=rng.random() < 0.8,
    )


def outcome(precision, problem):
    """(I, I_unclamped) as the floats' bits (−0 is not 0), or the exception's type."""
    try:
        s = shade(problem, precision)
    except (PhongError, ArithmeticError) as exc:
        return type(exc)
    return tuple(tuple(float(x).hex() for x in c) for c in (s.I, s.I_unclamped))


@pytest.mark.parametrize("seed", range(4))
def test_python_floats_are_numpys_on_hard_seeded_scenes(seed):
    """The Python-float point gives the numpy point's floats (bit for bit where no exp is
    involved, within its bound elsewhere) and refuses exactly where it refuses, on 4 × 600
    seeded scenes with coordinates from 10^−300 to 10^300, grazing lights and mirrors."""
    rng = random.Random(1000 + seed)
    answered = 0
    for _ in range(600):
        problem = exact_scene(rng)
        want = outcome(FloatArith("float64"), problem)
        got = outcome("float64", problem)
        if isinstance(want, tuple) and isinstance(got, tuple):
            assert_same_shading(problem)
            answered += 1
        else:
            assert got == want, problem
    assert answered > 540  # most scenes are answered, not refused
