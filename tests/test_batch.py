"""The chunked batch path equals the single-point engine, pixel for pixel, within rounding.

Three groups (pbrt's habit): canonical inputs (lecture Q8 as a batch of one), known-hard inputs
(vectors scaled by 1e±200), and seeded random points checked against ``shade`` point by point.
"""

from __future__ import annotations

from dataclasses import replace
from fractions import Fraction

import numpy as np
import pytest

from phongcalc.answers.bench import obvious_shade, point_p, sphere_normals
from phongcalc.errors import PhongError
from phongcalc.model.batch import shade_image
from phongcalc.model.engine import shade, shade_points
from phongcalc.problem import Light

EPS = {"float64": 2.0**-52, "float32": 2.0**-23, "float16": 2.0**-10}


def two_light_scene():
    p = point_p()
    red = Light(I_L=(Fraction(1), Fraction(1, 2), Fraction(0)), L=(Fraction(1), Fraction(2), 3))
    return replace(p, lights=(p.lights[0], red), n=Fraction(20))


def random_points(count: int, seed: int):
    """Seeded N, V, L₀, L₁ with N̂·L̂ and R̂·V̂ away from 0, where the plan's guards agree."""
    rng = np.random.default_rng(seed)
    N, V = rng.normal(size=(count, 3)), rng.normal(size=(count, 3))
    V[:, 2] = np.abs(V[:, 2]) + 0.5
    N[:, 2] = np.abs(N[:, 2]) + 0.5
    L0 = rng.normal(size=(count, 3)) + N
    L1 = rng.normal(size=(count, 3)) + N
    return N, V, L0, L1


@pytest.mark.parametrize("mode", ["float64", "float32", "float16"])
def test_chunks_equal_one_call_of_shade_points(mode):
    p = two_light_scene()
    N, V, L0, L1 = (a.astype(mode) for a in random_points(1001, seed=1))
    whole = shade_points(p, mode, N, V, [L0, L1]).I
    for chunk in (7, 256, 5000):
        got = shade_image(p, mode, N, V, [L0, L1], chunk=chunk)
        assert got.dtype == np.dtype(mode) and got.shape == whole.shape
        np.testing.assert_allclose(got, whole, rtol=0, atol=4 * EPS[mode])


@pytest.mark.parametrize("mode", ["float64", "float32", "float16"])
def test_batch_equals_the_single_point_engine_pixel_for_pixel(mode):
    p = two_light_scene()
    N, V, L0, L1 = random_points(40, seed=2)
    N, V, L0, L1 = (a.astype(mode) for a in (N, V, L0, L1))
    batch = shade_image(p, mode, N, V, [L0, L1], chunk=16, unclamped=True)
    for i in range(len(N)):
        exact_inputs = [tuple(Fraction(float(x)) for x in a[i]) for a in (N, V, L0, L1)]
        lights = tuple(
            replace(light, L=L) for light, L in zip(p.lights, exact_inputs[2:], strict=True)
        )
        q = replace(p, N=exact_inputs[0], V=exact_inputs[1], lights=lights)
        one = shade(q, mode).I_unclamped
        # Both round the same model; 1 + n·(R̂·V̂ rounding) ulps apart at most (n = 20).
        np.testing.assert_allclose(batch[i], one, rtol=0, atol=64 * EPS[mode], err_msg=str(i))


def test_lecture_point_p_as_a_batch_of_one():
    # Lecture Q8: I = 0.62 + 3√2/10 ≈ 1.0443 in red and green, clamped to [1, 1, 0].
    p = point_p()
    I = shade_image(p, "float64", [[-2, 0, 2]], [0, 0, 10], [[-10, 0, 0]], unclamped=True)
    np.testing.assert_allclose(I[0], [0.62 + 0.3 * 2**0.5, 0.62 + 0.3 * 2**0.5, 0], atol=1e-15)


@pytest.mark.parametrize("scale", [1e200, 1e-200])
def test_huge_and_tiny_vectors_shade_as_the_unscaled_ones(scale):
    p = two_light_scene()
    N, V, L0, L1 = random_points(300, seed=3)
    plain = shade_image(p, "float64", N, V, [L0, L1])
    scaled = shade_image(p, "float64", N * scale, V * scale, [L0 * scale, L1 * scale], chunk=64)
    np.testing.assert_allclose(scaled, plain, rtol=0, atol=8 * EPS["float64"])


def test_one_vector_for_every_point_broadcasts():
    p = point_p()
    N, inside = sphere_normals(64)
    V, L = np.array([0.0, 0.0, 1.0]), np.array([-1.0, 1.0, 1.0])
    got = shade_image(p, "float32", N, V, [L], chunk=500)
    full = shade_points(p, "float32", N, np.broadcast_to(V, N.shape), [np.broadcast_to(L, N.shape)])
    np.testing.assert_allclose(got, full.I, rtol=0, atol=4 * EPS["float32"])
    assert got.shape == (int(inside.sum()), 3)


def test_the_obvious_baseline_agrees_where_it_is_well_conditioned():
    # The benchmark's baseline must compute the same model where nothing is hard.
    p = point_p()
    N, _ = sphere_normals(32)
    V, L = np.array([0.0, 0.0, 1.0]), np.array([-1.0, 1.0, 1.0])
    lit = N @ L > 0.1
    robust = shade_image(p, "float64", N[lit], V, [L], unclamped=True)
    np.testing.assert_allclose(obvious_shade(p, N[lit], V, L), robust, rtol=0, atol=1e-12)


def test_the_batch_path_refuses_exact_arithmetic():
    with pytest.raises(PhongError, match="float64, float32 or float16"):
        shade_image(point_p(), "exact", [[0, 0, 1]], [0, 0, 1], [[0, 0, 1]])
