"""The pictures against a brute force of the model, pixel by pixel and sample by sample.

Each sphere problem (problems/s0*.toml) is shaded here by the formula in float64 numpy over the
same pixels (orthographic along −z, shadows by ray against every occluder), written from README's
description and not from phongcalc's batch path; the lecture's grey-world sweep (question 9) by
the reference (``tests/oracle.py``) at every sample, whose extremes are its key points and whose
mirror point is the lecture's 0.8 + 0.35√2.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest
from typer.testing import CliRunner

from random_scenes import (
    differences,
    fmt,
    reference,
    solve_json,
)

runner = CliRunner()

# The exact budget is patient here (conftest.patient_exact_budget); `files` is conftest's.
pytestmark = pytest.mark.usefixtures("patient_exact_budget")


# Group 2: the pictures, by brute force -----------------------------------------------------------
SPHERES = sorted(Path(__file__).resolve().parents[1].glob("problems/s0*.toml"))


def sphere_brute_force(data: dict):
    """Every pixel of a sphere problem (orthographic along −V = −z), shaded by the formula.

    Pixel centres x = (col + 0.5)/size·2 − 1, y = 1 − (row + 0.5)/size·2 on [−h, h]² around the
    centre, h = r or, with occluders, the least half-width that holds each of them too
    (docs/pictures.md, Spheres); each pixel shows the nearest of the sphere and the occluders; a
    point whose ray toward a light meets another sphere is in its shadow. float64 numpy, written
    here from the formula, not phongcalc's batch path.
    """
    import numpy as np

    def arr(v):
        v = v if isinstance(v, list) else [v] * 3
        return np.array([float(Fraction(str(x))) for x in v])

    geometry, material = data["geometry"], data["material"]
    assert [float(x) for x in geometry["V"]] == [0, 0, 1], "the brute force is orthographic +z"
    sphere = data["sphere"]
    size, C, r = sphere["size"], arr(sphere["center"]), float(sphere["radius"])
    balls = [(C, r)] + [(arr(o["center"]), float(o["radius"])) for o in data.get("occluders", [])]
    h = max(np.hypot(*(c - C)[:2]) + rho for c, rho in balls)
    col, row = np.meshgrid(np.arange(size), np.arange(size))
    x = C[0] + h * ((col + 0.5) / size * 2 - 1)
    y = C[1] + h * (1 - (row + 0.5) / size * 2)
    z = np.full(x.shape, -np.inf)
    owner = np.full(x.shape, -1)
    for k, (c, rho) in enumerate(balls):
        h2 = rho**2 - (x - c[0]) ** 2 - (y - c[1]) ** 2
        zk = np.where(h2 >= 0, c[2] + np.sqrt(np.maximum(h2, 0)), -np.inf)
        nearer = zk > z
        z, owner = np.where(nearer, zk, z), np.where(nearer, k, owner)
    P = np.stack([x, y, np.where(owner >= 0, z, 0)], axis=-1)
    centres = np.array([c for c, _ in balls])[np.maximum(owner, 0)]
    radii = np.array([rho for _, rho in balls])[np.maximum(owner, 0)]
    N_hat = (P - centres) / radii[..., None]
    N_hat /= np.linalg.norm(N_hat, axis=-1, keepdims=True)
    V_hat = np.array([0.0, 0.0, 1.0])
    I = np.broadcast_to(arr(data["ambient"]["I_a"]) * arr(material["k_a"]), P.shape).copy()
    k_d, k_s, n = arr(material["k_d"]), arr(material["k_s"]), float(material["n"])
    gate = data["problem"].get("gate_specular", True)
    for light in data["lights"]:
        L_hat = arr(light["L"]) / np.linalg.norm(arr(light["L"]))
        lit = np.ones(x.shape, bool)
        for k, (c, rho) in enumerate(balls):  # shadows: the ray P + t·L̂, t > 0, meets ball k
            D = P - c
            b = D @ L_hat
            disc = b**2 - (np.sum(D * D, axis=-1) - rho**2)
            hit = (disc >= 0) & (-b + np.sqrt(np.maximum(disc, 0)) > 1e-9) & (owner != k)
            hit &= np.sum(D * D, axis=-1) > rho**2 * (1 + 1e-12)  # P outside ball k
            lit &= ~hit
        N_dot_L = N_hat @ L_hat
        R_hat = 2 * N_dot_L[..., None] * N_hat - L_hat
        R_dot_V = R_hat @ V_hat
        diffuse = np.where(lit, np.maximum(N_dot_L, 0), 0)
        with np.errstate(divide="ignore"):
            spec = np.where(R_dot_V > 0, np.maximum(R_dot_V, 0) ** n, 1.0 if n == 0 else 0.0)
        spec = np.where(lit & ((N_dot_L > 0) | (not gate)), spec, 0)
        I += arr(light["I_L"]) * (k_d * diffuse[..., None] + k_s * spec[..., None])
    return owner >= 0, P, I


@pytest.mark.parametrize("path", SPHERES, ids=[p.stem for p in SPHERES])
def test_sphere_darkest_and_brightest_agree_with_a_brute_force(path):
    import tomllib

    import numpy as np

    data = tomllib.loads(path.read_text())
    drawn, P, I = sphere_brute_force(data)
    total = np.where(drawn, I.sum(axis=-1), np.nan)
    [obj] = solve_json([path], "float64")
    for which, best in (("darkest", np.nanmin(total)), ("brightest", np.nanmax(total))):
        got = obj[which]
        row, col = got["pixel"]
        assert drawn[row, col]
        assert np.allclose(got["P"], P[row, col], atol=1e-12)
        assert np.allclose(got["I_unclamped"], I[row, col], atol=1e-12), (which, I[row, col])
        assert abs(sum(got["I_unclamped"]) - best) < 1e-12, (which, best)
        assert np.allclose(got["I"], np.clip(I[row, col], 0, 1), atol=1e-12)
        expected = data.get("expected", {}).get(which)  # the problem's own answer
        if expected is not None:
            assert np.allclose(got["I"], expected, atol=data["expected"]["tolerance"])


@pytest.mark.parametrize("path", SPHERES, ids=[p.stem for p in SPHERES])
def test_sphere_image_agrees_with_the_brute_force_pixel_by_pixel(path):
    import tomllib

    import numpy as np

    from phongcalc.input.toml import load_problem
    from phongcalc.pictures.image import render_sphere

    data = tomllib.loads(path.read_text())
    drawn, _, I = sphere_brute_force(data)
    rgb = render_sphere(load_problem(path), data["sphere"]["size"], "float64", (0.25,) * 3)
    want = np.where(drawn[..., None], np.clip(I, 0, 1), 0.25)
    off = np.abs(rgb - want).max(axis=-1) > 1e-12
    assert off.sum() == 0, (off.sum(), np.argwhere(off)[:5])


def sweep_spec(data: dict, P) -> dict:
    """The reference's problem dict for one sample P of a sweep file (grey colours expanded)."""

    def col(v):
        return [str(x) for x in (v if isinstance(v, list) else [v] * 3)]

    material, geometry = data["material"], data["geometry"]
    lights = []
    for light in data["lights"]:
        entry = {
            k: (col(v) if k == "I_L" else [str(x) for x in v] if isinstance(v, list) else v)
            for k, v in light.items()
        }
        lights.append(entry)
    return {
        "model": data["problem"].get("model", "phong"),
        "gate": data["problem"].get("gate_specular", True),
        "I_a": col(data["ambient"]["I_a"]),
        **{k: col(material[k]) for k in ("k_a", "k_d", "k_s")},
        "n": str(material["n"]),
        "N": [str(x) for x in geometry["N"]],
        "P": [fmt(x) for x in P],
        "eye": [str(x) for x in geometry["eye"]],
        "lights": lights,
    }


def test_sweep_key_points_agree_with_the_reference():
    """q09: every sample of the sweep by the reference; the key points are its extremes."""
    import tomllib

    path = Path(__file__).resolve().parents[1] / "problems/q09-grey-world-sweep.toml"
    data = tomllib.loads(path.read_text())
    sweep = data["sweep"]
    a, b = [Fraction(str(x)) for x in sweep["from"]], [Fraction(str(x)) for x in sweep["to"]]
    steps = sweep["steps"]
    samples = []
    for k in range(steps):
        P = [a[i] + (b[i] - a[i]) * Fraction(k, steps - 1) for i in range(3)]
        samples.append((P, reference(sweep_spec(data, P))))
    [obj] = solve_json([path], "exact")
    # The point keys are the sweep's first point.
    first = dict(sweep_spec(data, samples[0][0]), title=obj["title"])
    assert differences(first, obj, "exact") == []
    points = {p["name"]: p for p in obj["sweep"]["key_points"]}

    def peak(term):
        k = max(range(steps), key=lambda k: max(samples[k][1][term]))
        return float(samples[k][0][0]), float(max(samples[k][1][term]))

    for name, term in (
        ("diffuse peak", "diffuse"),
        ("specular peak", "specular"),
        ("total peak", "I_unclamped"),
    ):
        x, value = peak(term)
        assert points[name]["x"] == pytest.approx(x, abs=1e-12), name
        assert points[name]["value"] == pytest.approx(value, abs=1e-12), name
    assert points["ambient"]["value"] == pytest.approx(float(samples[0][1]["ambient"][0]))
    # The mirror point: R̂·V̂ = 1 there (a sample here: x = 0).
    mirror = points["mirror point"]["x"]
    k = min(range(steps), key=lambda k: abs(float(samples[k][0][0]) - mirror))
    assert float(samples[k][1]["lights"][0]["R_dot_V"]) == pytest.approx(1, abs=1e-15)
    assert max(float(s["lights"][0]["R_dot_V"]) for _, s in samples) <= 1
    # Where the total clamps: the first and the last sample above 1.
    above = [float(P[0]) for P, s in samples if max(s["I_unclamped"]) > 1]
    clamps = points["total clamps"]
    assert (clamps["x"], clamps["until"]) == pytest.approx((above[0], above[-1]), abs=1e-12)
    assert len(above) == round((above[-1] - above[0]) / 0.04) + 1  # one interval
    # The lecture's Q9 answer at the mirror point: 0.8 + 0.35√2.
    assert points["total peak"]["value"] == pytest.approx(0.8 + 0.35 * 2**0.5, abs=1e-12)


def test_sweep_figure_marks_the_darkest_and_brightest_sample_of_the_reference():
    """q09's figure marks the samples of least and greatest Σ I_unclamped: by the reference,
    x = 4 (the far end, ambient and a little diffuse) and x = 0 (the mirror point)."""
    import tomllib

    import numpy as np

    from phongcalc.input.toml import load_problem
    from phongcalc.model.samples import shade_sweep
    from phongcalc.pictures.plot import lines_sweep

    path = Path(__file__).resolve().parents[1] / "problems/q09-grey-world-sweep.toml"
    data = tomllib.loads(path.read_text())
    sweep = data["sweep"]
    a, b = [Fraction(str(x)) for x in sweep["from"]], [Fraction(str(x)) for x in sweep["to"]]
    steps = sweep["steps"]
    xs, totals = [], []
    for k in range(steps):
        P = [a[i] + (b[i] - a[i]) * Fraction(k, steps - 1) for i in range(3)]
        xs.append(float(P[0]))
        totals.append(float(sum(reference(sweep_spec(data, P))["I_unclamped"])))
    lines = lines_sweep(shade_sweep(load_problem(path)))
    assert lines["darkest"][0] == xs[int(np.argmin(totals))] == 4.0
    assert lines["brightest"][0] == xs[int(np.argmax(totals))] == 0.0
    assert lines["brightest"][1] == pytest.approx(0.8 + 0.35 * 2**0.5, abs=1e-12)
