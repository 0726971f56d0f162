"""The batch path's fused kernel (phongcalc.model.kernel) against the 60-digit reference and the
engine.

The kernel computes the engine's model in fewer passes. It must meet the engine's error model
(tests/test_stability.py's reference: K·u per term, plus the factor's sensitivity near the
mirror direction) at every pixel, decide max(0, ·) and the gate as the engine does, hand the
chunks it does not do to the engine, and compute only what the effect plan calls for.
"""

from __future__ import annotations

import re
from dataclasses import replace
from fractions import Fraction

import numpy as np
import pytest

import phongcalc.model.batch as batch
from phongcalc.answers.bench import sphere_normals
from phongcalc.errors import PrecisionError
from phongcalc.model.batch import shade_image
from phongcalc.model.engine import shade_points
from phongcalc.model.kernel import Kernel, mirror_frame
from phongcalc.problem import Light
from test_stability import UNIT_ROUNDOFF, batch_cases, floats, floor, reference, scene

EPS = {"float64": 2.0**-52, "float32": 2.0**-23}
WHITE = (1, 1, 1)
FRONT = (-1, 1, 1)  # L̂·V̂ > 0: the sign check is skipped, the gate idle where N̂·V̂ ≥ 0
BEHIND = (-1, 0.5, -0.3)  # L̂·V̂ < 0: a highlight can sit at the terminator; signs are checked


def engine_refused(monkeypatch):
    """Make any chunk that reaches the engine fail the test: the kernel must do them all."""

    def refuse(*args, **kwargs):
        raise AssertionError("a chunk went to the engine")

    monkeypatch.setattr(batch, "shade_points", refuse)


def count_calls(monkeypatch, *names):
    """Count the calls of these Kernel methods (a dict that fills as the test runs)."""
    calls = dict.fromkeys(names, 0)
    for name in names:
        real = getattr(Kernel, name)

        def spy(self, *args, _real=real, _name=name, **kwargs):
            calls[_name] += 1
            return _real(self, *args, **kwargs)

        monkeypatch.setattr(Kernel, name, spy)
    return calls


def pixel_problem(p, N, V, L):
    """The problem at one pixel, with the pixel's float inputs as exact fractions."""
    exact = [tuple(Fraction(float(x)) for x in v) for v in (N, V, L)]
    return replace(p, N=exact[0], V=exact[1], lights=(replace(p.lights[0], L=exact[2]),))


def assert_meets_the_error_model(p, precision, N, V, L, got):
    u = UNIT_ROUNDOFF[precision]
    for i in range(len(N)):
        ref = reference(pixel_problem(p, N[i], V, L), u)
        want, tol = floats(ref["I"]), floats(ref["tol"]) + floor(precision)
        err = np.abs(got[i].astype(np.float64) - want)
        assert np.all(err <= tol), (i, N[i], got[i], want, err / tol)


SPHERE_CASES = [
    # (n, model, gate, light): every path the kernel takes for one light and a distant eye
    ("1", "phong", True, FRONT),  # u^n does not underflow: a mask for d ≥ 1
    ("7", "phong", True, FRONT),  # clamp gives exactly 0 from here on
    ("50", "phong", True, FRONT),  # the mirror frame, unit normals, the gate idle
    ("1000", "phong", True, FRONT),
    ("1e5", "phong", True, FRONT),
    ("50", "phong", False, FRONT),  # no gate at all
    ("50", "phong", True, BEHIND),  # signs near N̂·L̂ = 0 settled by the engine's cosine
    ("0", "phong", True, BEHIND),  # 0^0 = 1: the factor is the gate itself
    ("50", "blinn-phong", True, FRONT),
    ("1000", "blinn-phong", False, BEHIND),
]


@pytest.mark.parametrize("precision", ["float32", "float64"])
@pytest.mark.parametrize(("n", "model", "gate", "light"), SPHERE_CASES)
def test_kernel_meets_the_engine_error_model_on_a_sphere(
    monkeypatch, precision, n, model, gate, light
):
    engine_refused(monkeypatch)
    p = scene([0, 0, 1], [0, 0, 1], [(WHITE, light)], n=n, model=model, gate=gate)
    N, _ = sphere_normals(20, precision)
    N = np.asarray(N)
    V, L = np.array([0, 0, 1], precision), np.array(light, precision)
    got = shade_image(p, precision, N, V, [L], unclamped=True, chunk=64)
    assert_meets_the_error_model(p, precision, N, V, L, got)


def near_mirror_normals(n: float, count: int = 120):
    """Normals at angles 0 to 4/√n from the half vector of FRONT and V = z: R̂ near V̂."""
    H = np.array(FRONT) / np.sqrt(3) + [0, 0, 1]
    H /= np.linalg.norm(H)
    w = np.cross(H, [1.0, 0, 0])
    w /= np.linalg.norm(w)
    angles = np.linspace(0, 4 / np.sqrt(n), count)
    return np.cos(angles)[:, None] * H + np.sin(angles)[:, None] * w


@pytest.mark.parametrize("precision", ["float32", "float64"])
@pytest.mark.parametrize("n", ["50", "1000", "1e5"])
def test_kernel_meets_the_error_model_near_the_mirror(monkeypatch, precision, n):
    engine_refused(monkeypatch)
    p = scene([0, 0, 1], [0, 0, 1], [(WHITE, FRONT)], n=n)
    N = near_mirror_normals(float(n)).astype(precision)
    V, L = np.array([0, 0, 1], precision), np.array(FRONT, precision)
    got = shade_image(p, precision, N, V, [L], unclamped=True)
    assert_meets_the_error_model(p, precision, N, V, L, got)


def test_near_the_mirror_the_dot_form_fails_the_error_model():
    # Why the kernel uses the mirror frame: 1 − R̂·V̂ = 1 + L̂·V̂ − 2(N̂·L̂)(N̂·V̂) from the same
    # float32 dot products cancels near the mirror and misses the error model there.
    p = scene([0, 0, 1], [0, 0, 1], [(WHITE, FRONT)], n="1e5")
    N = near_mirror_normals(1e5).astype("float32")
    V, L = np.array([0, 0, 1], "float32"), np.array(FRONT, "float32")
    L_hat = L / np.linalg.norm(L)
    length = np.linalg.norm(N, axis=1)
    a, e = (N @ L_hat) / length, (N @ V) / length
    d = np.float32(1) + L_hat @ V - np.float32(2) * a * e
    factor = np.exp(np.float32(1e5) * np.log1p(-np.clip(d, 0, 1)))
    red = np.float32(0.12) + np.float32(0.6) * a + np.float32(0.5) * factor
    got = np.stack([red, red, np.zeros_like(red)], axis=1)
    with pytest.raises(AssertionError):
        assert_meets_the_error_model(p, "float32", N, V, L, got)


@pytest.mark.parametrize(
    ("L", "V"),
    [
        ((-1, 1, 1), (0, 0, 1)),
        ((0.3, -0.2, 0.9), (0.3, -0.2, 0.9)),  # L̂ = V̂: the plane of L̂ and V̂ is undefined
        ((0.3, -0.2, 0.9), (-0.3, 0.2, -0.9)),  # L̂ = −V̂
        ((1, 1e-9, 0), (1, 0, 0)),  # nearly parallel
        ((2, -1, 0.5), (-1, 3, 2)),
    ],
)
def test_mirror_frame_gives_one_minus_R_dot_V(L, V):
    L_hat, V_hat = (np.array(v, float) / np.linalg.norm(v) for v in (L, V))
    x, y = mirror_frame(L_hat, V_hat)
    N = np.random.default_rng(3).normal(size=(200, 3))
    N /= np.linalg.norm(N, axis=1, keepdims=True)
    c = N @ L_hat
    R = 2 * c[:, None] * N - L_hat
    np.testing.assert_allclose((N @ x) ** 2 + (N @ y) ** 2, 1 - R @ V_hat, rtol=0, atol=1e-13)


@pytest.mark.parametrize("precision", ["float32", "float64"])
def test_kernel_hard_cases_match_the_reference(precision):
    # Huge, tiny and subnormal vectors go to the engine; N ⟂ L, grazing light, the mirror and
    # (anti)parallel vectors stay in the kernel, with the engine's sign decisions.
    for name, (problem, N, V, L) in batch_cases(precision).items():
        got = shade_image(problem, precision, N, V[0], [L[0]], unclamped=True)[0]
        ref = reference(problem, UNIT_ROUNDOFF[precision])
        want, tol = floats(ref["I"]), floats(ref["tol"]) + floor(precision)
        err = np.abs(got.astype(np.float64) - want)
        assert np.all(err <= tol), (name, got, want, err / tol)


def scene_with_every_effect(model="phong", gate=True):
    """Two point lights (one attenuated, one a spotlight), coloured channels, n = 20."""
    p = scene([0, 0, 1], [0, 0, 1], [(WHITE, [0, 0, 1])], n="20", model=model, gate=gate)
    f = Fraction
    lamp = Light(
        I_L=(f(9, 10), f(1, 2), f(1, 5)),
        L=(f(0), f(0), f(1)),
        position=(f(2), f(3), f(4)),
        attenuation=(f(1), f(1, 10), f(1, 100)),
    )
    spot = Light(
        I_L=(f(1, 5), f(3, 5), f(1)),
        L=(f(0), f(0), f(1)),
        position=(f(-3), f(1), f(5)),
        spot_direction=(f(3), f(-1), f(-5)),
        spot_cutoff=f(40),
        spot_exponent=f(3),
    )
    return replace(
        p, lights=(lamp, spot), k_d=(f(3, 5), f(2, 5), f(1, 5)), k_s=(f(1, 2), f(1, 4), f(3, 4))
    )


@pytest.mark.parametrize("precision", ["float32", "float64"])
@pytest.mark.parametrize(
    ("model", "gate"), [("phong", True), ("phong", False), ("blinn-phong", True)]
)
def test_kernel_equals_the_engine_with_every_effect(monkeypatch, precision, model, gate):
    # Per-point V (a perspective eye) and L (point lights), distances, a shadow mask and
    # three different channels: each pixel as shade_points gives it, within rounding.
    p = scene_with_every_effect(model, gate)
    rng = np.random.default_rng(7)
    P = rng.uniform(-1, 1, size=(500, 3)) * [1, 1, 0.2]
    N = rng.normal(size=(500, 3)) + [0, 0, 1.5]
    eye = np.array([0.0, 0.0, 6.0])
    V = eye - P
    Ls = [np.array([float(x) for x in light.position]) - P for light in p.lights]
    distances = [np.linalg.norm(L, axis=1) for L in Ls]
    shadows = [rng.random(500) > 0.2, rng.random(500) > 0.2]
    cast = [a.astype(precision) for a in (N, V, *Ls)]
    engine = shade_points(p, precision, cast[0], cast[1], cast[2:], distances, shadows).I_unclamped
    engine_refused(monkeypatch)
    got = shade_image(
        p, precision, *cast[:2], cast[2:], distances, shadows, unclamped=True, chunk=128
    )
    np.testing.assert_allclose(got, engine, rtol=0, atol=64 * EPS[precision])
    assert np.ptp(got, axis=0).min() > 0.1  # the scene is lit and coloured, not all zero


def test_kernel_follows_the_effect_plan(monkeypatch):
    # No specular: the kernel never computes a gap or a power; with specular it does.
    calls = count_calls(monkeypatch, "gap", "specular")
    N, _ = sphere_normals(32, "float32")
    V, L = np.array([0, 0, 1], "float32"), np.array(FRONT, "float32")
    matte = scene([0, 0, 1], [0, 0, 1], [(WHITE, FRONT)], k_s="0")
    shade_image(matte, "float32", N, V, [L])
    assert calls == {"gap": 0, "specular": 0}
    shade_image(scene([0, 0, 1], [0, 0, 1], [(WHITE, FRONT)]), "float32", N, V, [L])
    assert calls["gap"] > 0 and calls["specular"] > 0


def test_kernel_refuses_an_exponent_its_precision_cannot_hold():
    p = scene([0, 0, 1], [0, 0, 1], [(WHITE, FRONT)], n="1e39")
    N, _ = sphere_normals(8, "float32")
    with pytest.raises(PrecisionError, match="float32 cannot represent the exponent n"):
        shade_image(p, "float32", N, np.array([0, 0, 1], "f4"), [np.array(FRONT, "f4")])


def test_ambient_only_and_absorbed_lights_cost_nothing_and_equal_the_engine(monkeypatch):
    base = scene([0, 0, 1], [0, 0, 1], [(WHITE, FRONT)])
    blue = Light(I_L=(Fraction(0), Fraction(0), Fraction(1)), L=base.lights[0].L)
    absorbed = replace(base, lights=(blue,))  # k = [0.6, 0.6, 0]: nothing of blue is kept
    N = np.random.default_rng(2).normal(size=(300, 3))
    V, L = np.array([0, 0, 1.0]), np.array(FRONT, float)
    calls = count_calls(monkeypatch, "squares")
    for p in (replace(base, lights=()), absorbed):
        Ls = [L] * len(p.lights)
        cast = [np.broadcast_to(x, N.shape).astype("f4") for x in Ls]
        want = shade_points(p, "float32", N.astype("f4"), V.astype("f4"), cast).I
        got = shade_image(p, "float32", N, V, Ls)
        np.testing.assert_array_equal(got, want)  # 0.12 in red and green: I_a·k_a, clamped
    assert calls["squares"] == 0  # N is not even normalized


def test_float64_rows_too_long_for_float32_are_shortened_chunk_by_chunk():
    # Rows of float64 beyond float32's range go into float32 a chunk at a time, each shortened
    # by a power of two (a direction does not change), never cast to infinity.
    p = scene([0, 0, 1], [0, 0, 1], [(WHITE, FRONT)])
    N = np.random.default_rng(4).normal(size=(1000, 3)) + [0, 0, 1.5]
    V, L = np.array([0, 0, 1.0]), np.array(FRONT, float)
    plain = shade_image(p, "float32", N, V, [L], chunk=128)
    huge = shade_image(p, "float32", N * 1e300, V * 1e300, [L * 1e300], chunk=128)
    np.testing.assert_allclose(huge, plain, rtol=0, atol=8 * EPS["float32"])
    assert np.isfinite(huge).all() and plain.max() > 0.5


def test_unit_normals_skip_the_division_and_keep_the_error_model(monkeypatch):
    # Normals of unit length to within 4u are used as they are (OpenGL without GL_NORMALIZE);
    # the same normals times 4 (the same directions, exactly) are divided by their length. Both
    # meet the error model, and only the second computes 1/‖N‖.
    p = scene([0, 0, 1], [0, 0, 1], [(WHITE, FRONT)], n="1000")
    V, L = np.array([0, 0, 1], "float32"), np.array(FRONT, "float32")
    calls = count_calls(monkeypatch, "inverse_length")
    N = np.concatenate([np.asarray(sphere_normals(16, "float32")[0]),
                        near_mirror_normals(1000.0).astype("float32")])
    got = shade_image(p, "float32", N, V, [L], unclamped=True)
    assert calls["inverse_length"] == 0
    assert_meets_the_error_model(p, "float32", N, V, L, got)
    longer = shade_image(p, "float32", N * np.float32(4), V, [L], unclamped=True)
    assert calls["inverse_length"] > 0
    assert_meets_the_error_model(p, "float32", N, V, L, longer)


def test_only_the_normals_length_decides_the_unit_shortcut():
    # A first light given per point with unit-length L, a second one constant: the second's
    # 1 − R̂·V̂ must still be divided by ‖N‖² when N is not of unit length (a regression: the
    # flag once came from the last vector squared, here L₁).
    p = scene([0, 0, 1], [0, 0, 1], [(WHITE, BEHIND), (WHITE, FRONT)], n="50")
    rng = np.random.default_rng(8)
    N = (rng.normal(size=(400, 3)) + [0, 0, 2]) * 3
    L1 = rng.normal(size=(400, 3))
    L1 /= np.linalg.norm(L1, axis=1, keepdims=True)
    V, L2 = np.array([0, 0, 1.0]), np.array(FRONT, float)
    every = [np.broadcast_to(x, N.shape) for x in (L2, V)]
    cast = [a.astype("float32") for a in (N, L1, *every)]
    want = shade_points(p, "float32", cast[0], cast[3], cast[1:3]).I_unclamped
    got = shade_image(p, "float32", N, V, [L1, L2], unclamped=True)
    np.testing.assert_allclose(got, want, rtol=0, atol=64 * EPS["float32"])


@pytest.mark.parametrize("precision", ["float32", "float64"])
@pytest.mark.parametrize("angle", [0.0, 1e-12, 1e-9, 1e-5, 1e-2])
@pytest.mark.parametrize("lengths", [(1, 1), (-3, 1), (-1, 2)])
def test_a_rim_light_nearly_opposite_the_eye(precision, angle, lengths):
    # L̂ ≈ −V̂ (h → 0): a mirror frame built in floats had Ĥ off by u/h, so float64 colours
    # were off by 1/h ulps (a review found 6.5e8 ulp at 1e-9 rad). Built from the given
    # directions in decimal arithmetic it is exact, down to exactly opposite vectors of
    # different lengths. The gate is off, so the highlight at the rim shows.
    p = scene([0, 0, 1], [0, 0, 1], [(WHITE, FRONT)], n="20", gate=False)
    d = np.array([0.2, -0.3, 1.0])
    turn = np.array([1.0, 0.4, 0.0]) * angle
    V, L = (lengths[0] * d).astype(precision), (-(lengths[1] * d) + turn).astype(precision)
    N = np.random.default_rng(6).normal(size=(400, 3)).astype(precision)
    got = shade_image(p, precision, N, V, [L], unclamped=True)
    every = [np.broadcast_to(x, N.shape) for x in (V, L)]
    want = shade_points(p, precision, N, every[0], [every[1]]).I_unclamped
    np.testing.assert_allclose(got, want, rtol=0, atol=64 * EPS[precision])
    assert got.max() > 0.5  # the rim's highlight is there


def test_an_exponent_beyond_float64_is_refused_in_one_line_and_ignored_without_specular():
    p = replace(scene([0, 0, 1], [0, 0, 1], [(WHITE, FRONT)]), n=Fraction(10**350))
    N, V, L = np.array([[0, 0.6, 0.8]]), np.array([0, 0, 1.0]), np.array(FRONT, float)
    with pytest.raises(PrecisionError, match="float64 cannot represent the exponent n"):
        shade_image(p, "float64", N, V, [L])
    matte = replace(p, k_s=(Fraction(0),) * 3)
    engine = shade_points(matte, "float64", N, V[None], [L[None]]).I
    np.testing.assert_allclose(shade_image(matte, "float64", N, V, [L]), engine, atol=1e-15)


def test_attenuation_is_checked_and_clamped_as_the_engine_does():
    # API input the loader refuses (a negative coefficient; a zero distance with a = 0) must
    # still give the engine's answers: a clamped colour never below 0, and the engine's error
    # for an attenuation it cannot compute even where the light reaches no point.
    f = Fraction
    lamp = Light(I_L=(f(1),) * 3, L=(f(0), f(0), f(1)), attenuation=(f(1), f(-1), f(0)))
    p = replace(scene([0, 0, 1], [0, 0, 1], [(WHITE, FRONT)]), lights=(lamp,))
    N, V, L = np.array([[0, 0, 1.0]]), np.array([0, 0, 1.0]), np.array([0.3, 0.2, 1.0])
    got = shade_image(p, "float64", N, V, [L], [np.array([3.0])])
    assert got.min() >= 0
    engine = shade_points(p, "float64", N, V[None], [L[None]], [np.array([3.0])]).I
    np.testing.assert_allclose(got, engine, atol=1e-15)
    unusable = Light(I_L=(f(1),) * 3, L=(f(0), f(0), f(1)), attenuation=(f(0), f(1), f(0)))
    dark = replace(p, lights=(unusable,))
    with pytest.raises(PrecisionError, match="overflowed computing the attenuation"):
        shade_image(dark, "float64", N, V, [-L], [np.array([0.0])])  # behind N: unlit


@pytest.mark.parametrize(
    ("L", "V"),
    [([0, 0, 0], [0, 0, 1]), ([np.nan, 0, 1], [0, 0, 1]), ([np.inf, 0, 1], [0, 0, 1]),
     ([-1, 1, 1], [0, 0, 0]), ([-1, 1, 1], [np.nan, 0, 1])],
)
def test_a_zero_or_non_finite_constant_vector_gets_the_engines_answer(L, V):
    # The kernel hands such a scene to the engine, which answers in one line (a regression:
    # building the mirror frame of a zero or NaN vector raised decimal.InvalidOperation).
    p = scene([0, 0, 1], [0, 0, 1], [(WHITE, FRONT)])
    N = np.asarray(sphere_normals(8, "float32")[0])
    L, V = np.array(L, "float32"), np.array(V, "float32")
    every = [np.broadcast_to(x, N.shape) for x in (V, L)]
    with np.errstate(all="ignore"):
        try:
            want = shade_points(p, "float32", N, every[0], [every[1]]).I
        except PrecisionError as error:
            with pytest.raises(PrecisionError, match=re.escape(str(error))):
                shade_image(p, "float32", N, V, [L])
            return
    np.testing.assert_array_equal(shade_image(p, "float32", N, V, [L]), want)
