"""Hard cases stay numerically stable: every precision against an independent mpmath reference.

The reference (:func:`reference`) is the shared oracle, ``tests/oracle.py``: the lecture's
formula in mpmath at 60 significant digits from the exact decimal inputs, written without any of
phongcalc's code, its signs (the max guards, the gate) decided on the exact rational dot products.

Tolerances follow the error model of ``docs/numerics.md``: with u the unit roundoff of the
precision (2⁻⁵³, 2⁻²⁴, 2⁻¹¹; 10⁻⁴⁹ for mp:50), a cosine is within K·u absolutely, the ambient
and diffuse terms within K·u relatively, and the specular factor s^n (s = R̂·V̂ = 1 − d) within
K·u relatively plus the change of s^n when s moves by δs = K·u·(√(2d) + d): an error of u in the
components of R̂ moves d = ‖R̂ − V̂‖²/2 by about u·√(2d), so the factor moves by about
n·u·√(2d)·s^(n−1). At the mirror (d = 0) that is nothing; for large n and d it is n·u, the
"n·2⁻⁵³" of the issue. K = 8 covers the few roundings of each step.
"""

from __future__ import annotations

from decimal import Decimal, localcontext
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import oracle
from phongcalc.errors import PrecisionError
from phongcalc.input.toml import Where, problem_from_mapping
from phongcalc.model.engine import shade, shade_points

K = 8
UNIT_ROUNDOFF = {"float64": 2.0**-53, "float32": 2.0**-24, "float16": 2.0**-11, "mp:50": 1e-49}
PRECISIONS = tuple(UNIT_ROUNDOFF)
FLOATS = ("float64", "float32", "float16")


# The scene of lecture question 8 (point P), the hard cases are variations of it ----------------
def scene(N, V, lights, n="50", model="phong", gate=True, k_s="0.5"):
    """A problem through the loader: numbers as exact decimals, lights as (I_L, L) pairs."""
    dec = lambda v: [decimal(x) for x in v]  # noqa: E731
    data = {
        "problem": {"title": "hard case", "model": model, "gate_specular": gate},
        "ambient": {"I_a": Decimal("0.2")},
        "material": {
            "k_a": dec(["0.6", "0.6", "0"]),
            "k_d": dec(["0.6", "0.6", "0"]),
            "k_s": dec([k_s, k_s, "0"]),
            "n": Decimal(str(n)),
        },
        "lights": [{"I_L": dec(I_L), "L": dec(L)} for I_L, L in lights],
        "geometry": {"N": dec(N), "V": dec(V)},
    }
    return problem_from_mapping(data, Where("hard case"))


def decimal(x) -> Decimal:
    """x as an exact Decimal (a Fraction with a power-of-two denominator is a finite decimal)."""
    if isinstance(x, Fraction):
        with localcontext(prec=400):
            return Decimal(x.numerator) / Decimal(x.denominator)
    return Decimal(str(x))


def scaled(v, s):
    return [str(Decimal(str(x)) * Decimal(s)) for x in v]


WHITE = (1, 1, 1)
P_N, P_V, P_L = (-2, 0, 2), (0, 0, 10), (-10, 0, 0)
POINT_P = 0.62 + 0.3 * 2**0.5  # lecture Q8: 0.12 + 0.6/√2 + 0.5, exactly 0.62 + 3√2/10

HARD = {
    # Scale: a direction does not change when its vector is scaled.
    "point P ×1e200": scene(
        scaled(P_N, "1e200"), scaled(P_V, "1e200"), [(WHITE, scaled(P_L, "1e200"))]
    ),
    "point P ×1e-200": scene(
        scaled(P_N, "1e-200"), scaled(P_V, "1e-200"), [(WHITE, scaled(P_L, "1e-200"))]
    ),
    "point P ×5e-324": scene(
        scaled(P_N, "2.5e-324"), scaled(P_V, "5e-325"), [(WHITE, scaled(P_L, "5e-325"))]
    ),
    "point P at 1.8e308": scene(
        scaled(P_N, "0.9e308"), scaled(P_V, "1.8e307"), [(WHITE, scaled(P_L, "1.8e307"))]
    ),
    "point P mixed 1e300, 1e-300": scene(
        scaled(P_N, "1e300"), scaled(P_V, "1e-300"), [(WHITE, scaled(P_L, "5e-324"))]
    ),
    "1e300 beside 1e-300 in one vector": scene(
        ["-1e300", "1e-300", "1e300"], ["1e-300", "0", "1"], [(WHITE, ["-1e-300", "1e-300", "0"])]
    ),
    # The mirror direction, R̂·V̂ = 1 exactly: the factor is exactly 1 for any n.
    "mirror, n = 1e18": scene(P_N, P_V, [(WHITE, P_L)], n="1e18"),
    # Here the obvious code's R̂·V̂ rounds to 1 + 2⁻⁵², and (1 + 2⁻⁵²)^1e18 = 2.7e96.
    "mirror rounding above 1, n = 1e18": scene(
        [-3, -3, 0], [0, -1, 0], [(WHITE, [-10, 0, 0])], n="1e18"
    ),
    "mirror off by 1e-9, n = 1e18": scene(
        [0, 0, 1], ["-1e-9", 0, 1], [(WHITE, ["2e-9", 0, 1])], n="1e18"
    ),
    "near mirror, n = 1e4": scene(
        [0, 0, 1], ["-0.01", 0, 1], [(WHITE, ["0.01", "0.001", 1])], n="1e4"
    ),
    # Grazing light, and N̂·L̂ from cancellation.
    "grazing N̂·L̂ = +1e-17": scene([0, 0, 1], ["-1", 0, "1e-17"], [(WHITE, [1, 0, "1e-17"])]),
    "grazing N̂·L̂ = -1e-17": scene([0, 0, 1], ["-1", 0, "-1e-17"], [(WHITE, [1, 0, "-1e-17"])]),
    "grazing -1e-17, no gate": scene(
        [0, 0, 1], ["-1", 0, "1e-17"], [(WHITE, [1, 0, "-1e-17"])], gate=False
    ),
    "N ⟂ L exactly, rounding says +3e-17": scene(
        ["0.1", "0.2", "0.3"], ["-0.3", 0, "0.1"], [(WHITE, ["0.3", 0, "-0.1"])]
    ),
    "N·L = 3e-17 lost in rounding L": scene(
        [1, 1, 0], [1, -1, 0], [(WHITE, [-1, "1.00000000000000003", 0])]
    ),
    # L along N, against N, and nearly along N (cancellation in R̂).
    "L parallel to N": scene([0, 0, 1], [0, 0, 1], [(WHITE, [0, 0, 5])]),
    "L antiparallel to N": scene([0, 0, 1], [0, 0, 1], [(WHITE, [0, 0, -5])]),
    "L antiparallel, no gate, n = 0": scene(
        [0, 0, 1], [0, 0, 1], [(WHITE, [0, 0, -5])], n=0, gate=False
    ),
    "L ≈ N": scene([0, 0, 1], ["-3e-9", 0, 1], [(WHITE, ["1e-9", 0, 1])], n=1000),
    # Tiny and zero exponents.
    "n = 1e-6": scene([0, 0, 1], [1, 0, 1], [(WHITE, [-1, 0, 2])], n="1e-6"),
    "n = 1e-6, R̂·V̂ = 0": scene([0, 0, 1], [0, 1, 0], [(WHITE, [-1, 0, 1])], n="1e-6"),
    "n = 0": scene([0, 0, 1], [1, 0, 1], [(WHITE, [-1, 0, 2])], n=0),
    "n = 0, R̂·V̂ < 0 (0^0 = 1)": scene([0, 0, 1], [-1, 0, 1], [(WHITE, [-1, 0, 1])], n=0),
    # Blinn-Phong, with Ĥ undefined (L̂ = −V̂) and Ĥ = N̂.
    "Blinn-Phong, L̂ = −V̂": scene(
        [0, 0, 1], [1, 0, 1], [(WHITE, [-1, 0, -1])], model="blinn-phong", gate=False
    ),
    "Blinn-Phong, L̂ = −V̂, n = 0": scene(
        [1, 0, 0], [1, 0, 1], [(WHITE, [-1, 0, -1])], n=0, model="blinn-phong", gate=False
    ),
    "Blinn-Phong, Ĥ = N̂, n = 1e18": scene(
        [0, 0, 1], [1, 0, 1], [(WHITE, [-3, 0, 3])], n="1e18", model="blinn-phong"
    ),
    # Several lights, grazing and ordinary.
    "three lights, grazing and ordinary": scene(
        [0, 0, 1],
        [0, 1, 1],
        [
            (WHITE, [1, 0, "1e-17"]),
            ((0.5, 0.5, 0.5), [0, -1, 1]),
            ((2, 1, 0), ["-1e-300", 0, "-1e-300"]),
        ],
        n=7,
    ),
}


# The reference: tests/oracle.py (the model at 60 digits), with the error model's tolerances ----
def reference(p, u=2.0**-53):
    """Per channel I_unclamped and its tolerance, and per light (N̂·L̂, factor, its tolerance).

    The values are the oracle's (:func:`oracle.shade`, 60 digits from the exact inputs); the
    tolerances are this file's error model (K·u per term, plus the factor's sensitivity).
    """
    mp = oracle.mp
    exact = oracle.from_problem(p)
    truth = oracle.shade(exact)
    Ku = mp.mpf(K * u)
    tol = [Ku * x for x in truth.ambient]
    lights = []
    for light, lamp, rec in zip(p.lights, exact.lights, truth.lights, strict=True):
        lit = oracle.exact_dot(exact.N, exact.light_vector(lamp)) > 0
        s = min(rec.R_dot_V if p.model == "phong" else rec.N_dot_H, mp.mpf(1))
        d = 1 - s
        factor = rec.spec_factor
        factor_tol = Ku * factor
        if factor and p.n != 0:
            n = oracle.mpf(p.n)
            ds = Ku * (mp.sqrt(2 * abs(d)) + abs(d))
            moved = [mp.power(min(max(s + e, mp.mpf(0)), mp.mpf(1)), n) for e in (ds, -ds)]
            factor_tol += max(abs(m - factor) for m in moved)
        for c in range(3):
            tol[c] += Ku * rec.diffuse[c] + oracle.mpf(light.I_L[c] * p.k_s[c]) * factor_tol
        NL = max(rec.N_dot_L, mp.mpf(0)) if lit else mp.mpf(0)
        lights.append(dict(N_dot_L=NL, factor=factor, factor_tol=factor_tol, s=s, d=d))
    return dict(I=truth.I_unclamped, tol=tol, lights=lights)


def floats(x):
    return np.asarray([float(v) for v in x], dtype=np.float64)


def floor(precision):
    """The absolute floor: a term below the precision's smallest number rounds to 0."""
    if precision.startswith("mp"):
        return 0.0
    return float(np.finfo(np.dtype(precision)).smallest_subnormal) * 4


def assert_close(shading, ref, precision, where=""):
    u = UNIT_ROUNDOFF[precision]
    got = np.asarray(shading.arith.to_float(shading.I_unclamped), dtype=np.float64)
    want, tol = floats(ref["I"]), floats(ref["tol"]) + floor(precision)
    assert np.all(np.isfinite(got)), where
    err = np.abs(got - want)
    assert np.all(err <= tol), (where, got, want, err / tol)
    for rec, rl in zip(shading.lights, ref["lights"], strict=True):
        if rec.N_dot_L is not None:
            NL = float(shading.arith.to_float(rec.N_dot_L))
            assert abs(NL - float(rl["N_dot_L"])) <= K * u + floor(precision), (where, NL)
        if rec.spec_factor is not None:
            f, want_f = float(shading.arith.to_float(rec.spec_factor)), float(rl["factor"])
            assert abs(f - want_f) <= float(rl["factor_tol"]) + floor(precision), (where, f, want_f)


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("name", HARD)
def test_hard_case_matches_the_60_digit_reference(name, precision):
    problem = HARD[name]
    ref = reference(problem, UNIT_ROUNDOFF[precision])
    try:
        shading = shade(problem, precision)
    except PrecisionError as exc:
        # Only float16 may refuse, and only for an n it cannot hold (largest 65504).
        assert precision == "float16" and problem.n > 65504, exc
        assert "float16 cannot represent the exponent n = 1e+18 (largest 65504)" in str(exc)
        return
    assert_close(shading, ref, precision, name)


@pytest.mark.parametrize("precision", PRECISIONS)
def test_scaled_point_p_keeps_the_lecture_answer(precision):
    """Point P scaled by 1e200, 1e-200, down to subnormals and up to 1.8e308: 0.62 + 3√2/10."""
    u = UNIT_ROUNDOFF[precision]
    for name in (
        "point P ×1e200",
        "point P ×1e-200",
        "point P ×5e-324",
        "point P at 1.8e308",
        "point P mixed 1e300, 1e-300",
    ):
        got = shade(HARD[name], precision).arith.to_float(shade(HARD[name], precision).I_unclamped)
        assert abs(float(got[0]) - POINT_P) <= K * u * 1.1 + (1e-15 if precision == "mp:50" else 0)


@pytest.mark.parametrize("precision", PRECISIONS)
def test_the_mirror_direction_gives_exactly_one_for_any_n(precision):
    for name in (
        "mirror, n = 1e18",
        "mirror rounding above 1, n = 1e18",
        "Blinn-Phong, Ĥ = N̂, n = 1e18",
    ):
        problem = HARD[name]
        if precision == "float16":
            with pytest.raises(PrecisionError, match="float16 cannot represent the exponent n"):
                shade(problem, precision)
            continue
        [light] = shade(problem, precision).lights
        assert light.spec_factor == 1, (name, precision)


@pytest.mark.parametrize("name", HARD)
def test_exact_arithmetic_finishes_every_hard_case_and_prints_it(name):
    """Exact (sympy) too: (3√10/10)^(10^18) stays a power instead of being expanded."""
    from conftest import printed
    from phongcalc.cli.solve import solve_problem

    problem = HARD[name]
    ref = reference(problem, 1e-40)
    if name == "1e300 beside 1e-300 in one vector":  # ‖N‖² has 1202 digits: sympy would crawl
        with pytest.raises(PrecisionError, match="1202-digit number .* mp:50 or float64"):
            shade(problem, "exact")
        return
    outcome = solve_problem(problem, "exact")
    for fmt in ("text", "json", "latex"):
        printed(fmt, outcome)
    got = shade(problem, "exact")
    I = got.arith.to_float(got.I_unclamped)
    assert np.allclose(I, floats(ref["I"]), rtol=1e-15, atol=1e-300), name


def test_mirror_with_huge_n_away_from_the_exact_mirror_keeps_n_times_u():
    """d = 5e-19 and n = 1e18: the factor e^(-0.5·...) to within n·√(2d)·u, not n·u."""
    problem = HARD["mirror off by 1e-9, n = 1e18"]
    ref = reference(problem)
    f = float(shade(problem, "float64").lights[0].spec_factor)
    want = float(ref["lights"][0]["factor"])
    assert 0.1 < want < 0.9  # the case is not trivial: neither 0 nor 1
    assert abs(f - want) / want < 1e-6  # n·√(2d)·u = 1e18 · 1e-9 · 1.1e-16 ≈ 1.1e-7


def test_cancellation_with_exact_float_inputs_keeps_relative_accuracy():
    """N·L = 2⁻⁵² exactly, from 1 + (2⁻⁵² − 1): Dot2 keeps it to a few ulps, relatively."""
    problem = scene([1, 1, 1], [0, 0, 1], [(WHITE, [1, Fraction(1, 2**52) - 1, 0])])
    ref = reference(problem)
    NL = float(shade(problem, "float64").lights[0].N_dot_L)
    want = float(ref["lights"][0]["N_dot_L"])
    assert want == pytest.approx(2**-52 / (3**0.5 * 2**0.5), rel=1e-14)
    assert abs(NL - want) <= 4 * 2**-53 * want


def test_gate_decided_on_the_exact_sign_not_on_rounding():
    """N ⟂ L exactly: no highlight (the obvious code sees N̂·L̂ = +2.8e-17 and lights it)."""
    got = shade(HARD["N ⟂ L exactly, rounding says +3e-17"], "float64")
    assert float(got.I_unclamped[0]) == pytest.approx(0.12, abs=1e-16)
    assert got.lights[0].N_dot_L == 0 and got.lights[0].specular is None  # gated by the plan
    # N·L = 3e-17 exactly, though L rounds to a vector with N·L = 0: the gate is open.
    got = shade(HARD["N·L = 3e-17 lost in rounding L"], "float64")
    assert float(got.I_unclamped[0]) == pytest.approx(0.62, abs=1e-15)


@pytest.mark.parametrize("precision", FLOATS)
def test_a_mirror_cosine_of_exactly_zero_is_zero_and_its_power_is_of_zero(precision):
    """R̂ ⟂ V̂ exactly: R̂ = ⟨−2, 2, 1⟩/3 for L = ⟨0.4, −0.4, 0.2⟩ and N = ẑ, V ∝ ⟨0.3, −0.2, 1⟩,
    R·V ∝ −0.2 − 0.4/3 + 1/3 = 0. float32's dot of the rounded vectors is +6.6e-08: the
    derivation showed that, said it was ≤ 0 and raised it to n = 1 to give 0."""
    from phongcalc.explain.steps import derive

    problem = scene([0, 0, 1], [Fraction(3, 10), Fraction(-2, 10), 1],
                    [(WHITE, [Fraction(4, 10), Fraction(-4, 10), Fraction(2, 10)])], n="1")
    assert oracle.exact_dot((-2, 2, 1), (Fraction(3, 10), Fraction(-2, 10), 1)) == 0
    shading = shade(problem, precision)
    [light] = shading.lights
    assert light.spec_dot_raw == 0 and light.spec_factor == 0
    steps = {s.key: s for s in derive(shading).steps if s.key}
    assert steps["R_dot_V"].value.text == "0"
    [cosine, _] = steps["spec_factor"].args
    assert cosine.value.text == "0"  # max(0, 0)^1 = 0: the power's input is the cosine shown


def test_blinn_phong_with_undefined_half_vector_is_a_stated_zero_never_nan():
    for name, factor in (("Blinn-Phong, L̂ = −V̂", 0), ("Blinn-Phong, L̂ = −V̂, n = 0", 1)):
        for precision in PRECISIONS:
            [light] = shade(HARD[name], precision).lights
            assert light.spec_dot == 0 and light.spec_factor == factor, (name, precision)


@pytest.mark.parametrize("precision", FLOATS)
def test_float_overflow_is_refused_with_a_clear_message(precision):
    """A colour beyond the precision's range: PrecisionError, never inf or NaN."""
    big = {"float16": "40000", "float32": "2e38", "float64": "1e308"}[precision]
    problem = scene(
        [0, 0, 1], [0, 0, 1], [((big, big, big), [0, 0, 1]), ((big, big, big), [0, 0, 1])], k_s="1"
    )
    with np.errstate(all="raise"), pytest.raises(PrecisionError) as info:
        shade(problem, precision)
    message = str(info.value)
    assert message == f"{precision} overflowed computing the colour; choose a wider precision."
    # A value that does not fit at all is named, with its size.
    problem = scene([0, 0, 1], [0, 0, 1], [(("1e400", 1, 1), [0, 0, 1])])
    with pytest.raises(PrecisionError, match=f"{precision} cannot represent I_L = 1.000e\\+400"):
        shade(problem, precision)


def test_a_far_point_light_with_attenuation_needs_no_square_of_its_distance():
    """d = 1e200: d² overflows float64, 1/(1 + d) = 1e-200 does not."""
    data = {
        "problem": {"title": "far light"},
        "ambient": {"I_a": 0},
        "material": {"k_a": 0, "k_d": 1, "k_s": 0, "n": 1},
        "lights": [{"I_L": 1, "position": [0, 0, Decimal("1e200")], "attenuation": [1, 1, 0]}],
        "geometry": {"N": [0, 0, 1], "P": [0, 0, 0], "eye": [0, 0, 1]},
    }
    problem = problem_from_mapping(data, Where("far light"))
    got = float(shade(problem, "float64").I_unclamped[0])
    assert got == pytest.approx(1e-200, rel=4 * 2**-53)


# The batch path: the same hard cases as arrays, signs decided on computed values ---------------
def batch_cases(precision):
    """(problem with the inputs' exact float values, N, V, Ls) for the batch path."""
    dtype = np.dtype(precision)
    info = np.finfo(dtype)
    big, small, sub = float(info.max) / 16, float(info.tiny), float(info.smallest_subnormal)
    cases = {
        "point P ×max/16": (P_N, P_V, P_L, big / 10),
        "point P ×tiny": (P_N, P_V, P_L, small),
        "point P ×subnormal": ((-1, 0, 1), (0, 0, 1), (-1, 0, 0), sub),
        "mirror, n = 1e4": (P_N, P_V, P_L, 1.0),
        "grazing": ((0, 0, 1), (-1, 0, 2**-40), (1, 0, 2**-40), 1.0),
        "N ⟂ L": ((0.1, 0.2, 0.3), (-0.3, 0, 0.1), (0.3, 0, -0.1), 1.0),
        "antiparallel": ((0, 0, 1), (0, 0, 1), (0, 0, -5), 1.0),
        "parallel": ((0, 0, 1), (0, 0, 1), (0, 0, 5), 1.0),
    }
    out = {}
    for name, (N, V, L, s) in cases.items():
        arrays = [np.asarray(v, dtype=dtype) * dtype.type(s) for v in (N, V, L)]
        exact = [[Fraction(float(x)) for x in a] for a in arrays]
        # The exact problem holds the arrays' exact values (a Fraction of each float).
        problem = scene(
            [0, 0, 1], [0, 0, 1], [(WHITE, [0, 0, 1])], n="1e4" if "mirror" in name else 50
        )
        problem = problem.__class__(
            **{
                **problem.__dict__,
                "N": tuple(exact[0]),
                "V": tuple(exact[1]),
                "lights": (
                    problem.lights[0].__class__(I_L=problem.lights[0].I_L, L=tuple(exact[2])),
                ),
            }
        )
        out[name] = (problem, *[a[None, :] for a in arrays])
    return out


@pytest.mark.parametrize("precision", FLOATS)
def test_batch_path_hard_cases_match_the_reference(precision):
    for name, (problem, N, V, L) in batch_cases(precision).items():
        with np.errstate(over="raise", invalid="raise", divide="raise"):
            shading = shade_points(problem, precision, N, V, [L])
        ref = reference(problem, UNIT_ROUNDOFF[precision])
        got = shading.I_unclamped[0].astype(np.float64)
        want, tol = floats(ref["I"]), floats(ref["tol"]) + floor(precision)
        err = np.abs(got - want)
        assert np.all(err <= tol), (name, got, want, err / tol)


def test_batch_path_exact_mirror_with_huge_n_is_one_minus_n_u_squared():
    """In a batch R̂ is rounded, so d = O(u²) at the exact mirror: the factor is 1 − O(n·u²)."""
    problem = HARD["mirror, n = 1e18"]
    N, V, L = (np.array([v], dtype=np.float64) for v in (P_N, P_V, P_L))
    f = float(shade_points(problem, "float64", N, V, [L]).lights[0].spec_factor[0])
    assert 1 - f <= 1e18 * 2.0**-106 * 8


# Properties, over seeded random inputs (hypothesis) --------------------------------------------
component = st.integers(-(10**6), 10**6).map(lambda k: Fraction(k, 1000))
vector = st.tuples(component, component, component).filter(any)
brightness = st.integers(0, 4000).map(lambda k: Fraction(k, 1000))


def problem_of(N, V, Ls, I_Ls, n=Fraction(20), model="phong"):
    data = {
        "problem": {"title": "random", "model": model},
        "ambient": {"I_a": Decimal("0.2")},
        "material": {"k_a": Decimal("0.3"), "k_d": Decimal("0.6"), "k_s": Decimal("0.5"), "n": n},
        "lights": [{"I_L": I_L, "L": list(L)} for I_L, L in zip(I_Ls, Ls, strict=True)],
        "geometry": {"N": list(N), "V": list(V)},
    }
    return problem_from_mapping(data, Where("random"))


@settings(max_examples=60, deadline=None)
@given(vector, vector, vector)
def test_unit_vectors_and_the_mirror_identity(N, V, L):
    """‖N̂‖ = 1, ‖R̂‖ = 1 and N̂·R̂ = N̂·L̂ (R̂ is L̂ mirrored about N̂), to a few ulps."""
    u = 2.0**-53
    s = shade(problem_of(N, V, [L], [1]), "float64")
    N_hat = np.asarray(s.N_hat, dtype=np.float64)
    assert abs(np.linalg.norm(N_hat) - 1) <= 4 * u
    rec = s.lights[0]
    if rec.R_hat is not None:
        R_hat = np.asarray(rec.R_hat, dtype=np.float64)
        assert abs(np.linalg.norm(R_hat) - 1) <= 4 * u
        assert abs(N_hat @ R_hat - float(rec.N_dot_L_raw)) <= 8 * u


@settings(max_examples=40, deadline=None)
@given(
    vector,
    vector,
    vector,
    st.integers(-1070, 1020),
    st.sampled_from("NVL"),
    st.sampled_from(["float64", "float32", "mp:50"]),
)
def test_scaling_a_vector_by_a_power_of_two_leaves_the_colour_unchanged(
    N, V, L, k, which, precision
):
    base = shade(problem_of(N, V, [L], [1]), precision)
    scale = Fraction(2) ** k
    N2, V2, L2 = (
        [x * scale for x in v] if name == which else v
        for name, v in zip("NVL", (N, V, L), strict=True)
    )
    moved = shade(problem_of(N2, V2, [L2], [1]), precision)
    assert np.array_equal(
        base.arith.to_float(base.I_unclamped), moved.arith.to_float(moved.I_unclamped)
    )


@settings(max_examples=40, deadline=None)
@given(vector, vector, st.lists(vector, min_size=1, max_size=3), st.data())
def test_each_term_lies_in_its_range_and_brighter_light_never_darkens(N, V, Ls, data):
    I_Ls = [data.draw(brightness) for _ in Ls]
    s = shade(problem_of(N, V, Ls, I_Ls), "float64")
    ambient = np.asarray(s.ambient, dtype=np.float64)
    assert np.all(ambient == np.float64(0.2) * np.float64(0.3))
    for rec, I_L in zip(s.lights, I_Ls, strict=True):
        if rec.diffuse is not None:
            diffuse = np.asarray(rec.diffuse)
            assert np.all((diffuse >= 0) & (diffuse <= float(I_L) * 0.6 * (1 + 4e-16)))
            assert 0 <= rec.N_dot_L <= 1
        if rec.specular is not None:
            specular = np.asarray(rec.specular)
            assert np.all((specular >= 0) & (specular <= float(I_L) * 0.5 * (1 + 4e-16)))
            assert 0 <= rec.spec_factor <= 1
    I = np.asarray(s.I)
    assert np.all((I >= 0) & (I <= 1))
    # A brighter light (any one of them) never makes the colour darker, in any channel.
    i = data.draw(st.integers(0, len(Ls) - 1))
    brighter = list(I_Ls)
    brighter[i] += data.draw(brightness)
    t = shade(problem_of(N, V, Ls, brighter), "float64")
    assert np.all(np.asarray(t.I_unclamped) >= np.asarray(s.I_unclamped))
