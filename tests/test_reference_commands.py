"""``compare`` and ``check`` against the formulas and verdicts README states, with the
reference (``tests/oracle.py``) and the seeded random problem files of ``tests/random_scenes.py``.

compare's five rows (the lecture's Phong, Blinn-Phong with 4n, OpenGL's fixed function at an
infinite and a local viewer, three.js's MeshPhongMaterial from its own formula below); check's
verdicts on point P (lecture Q8) and on the reference's own numbers, right and nudged; and
``solve --precision all``, whose errors are the distance to the reference.
"""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import pytest
from typer.testing import CliRunner

import oracle
from oracle import dot, exact_dot, mp, mpf, power, unit
from phongcalc.cli import app
from random_scenes import (
    CASES,
    DIGITS,
    SPECS,
    exact_L,
    exact_V,
    flat,
    fmt,
    reference,
    toml_of,
    vec,
)

runner = CliRunner()

# The exact budget is patient here (conftest.patient_exact_budget); `files` is conftest's.
pytestmark = pytest.mark.usefixtures("patient_exact_budget")


# Group 3: compare and check ---------------------------------------------------------------------
def threejs_reference(spec: dict) -> dict:
    """README "On the GPU", three.js MeshPhongMaterial, from the formula:

    ambient = I_a·k_d/π; diffuse = Σ E·k_d/π; specular = Σ E·F·(n + 2)/(8π)·max(0, N̂·Ĥ)^n with
    E = I_L·att·spot·max(0, N̂·L̂), att = 1/max(d², 0.01) for point lights (three.js's
    getDistanceAttenuation with decay 2 and no cutoff distance), a hard spot cone, and
    F = k_s + (1 − k_s)·2^((−5.55473·v − 6.98316)·v), v = V̂·Ĥ; shown = clamp(sRGB(I)).
    """
    with mp.workdps(DIGITS):
        ref = reference(dict(spec, model="blinn-phong", gate=True))
        pi = mp.pi
        I_a, k_d, k_s = (vec(spec[k]) for k in ("I_a", "k_d", "k_s"))
        ambient = [I_a[c] * k_d[c] / pi for c in range(3)]
        diffuse, specular = [mp.mpf(0)] * 3, [mp.mpf(0)] * 3
        for light, rec in zip(spec["lights"], ref["lights"], strict=True):
            if light.get("in_shadow"):
                continue
            E = max(rec["N_dot_L"], 0)
            if light.get("position") is not None:
                L = [mpf(x) for x in exact_L(spec, light)]
                E /= max(dot(L, L), mpf("0.01"))  # getDistanceAttenuation, decay 2
            if light.get("spot_direction") is not None:
                cos = dot([-x for x in rec["L_hat"]], unit(vec(light["spot_direction"])))
                inside = oracle.inside_cone(cos, exact_L(spec, light), oracle.lamp_of(light))
                E *= 1 if inside else 0
            I_L = vec(light["I_L"])
            H = rec["H_hat"]
            v = min(max(dot(ref["V_hat"], H), 0), 1) if H is not None else 0
            fresnel = mp.mpf(2) ** ((-mpf("5.55473") * v - mpf("6.98316")) * v)
            D = (mpf(spec["n"]) + 2) / (8 * pi) * power(max(rec["N_dot_H"], 0), spec["n"])
            for c in range(3):
                diffuse[c] += I_L[c] * E * k_d[c] / pi
                F = k_s[c] + (1 - k_s[c]) * fresnel
                specular[c] += I_L[c] * E * F * D
        I = [ambient[c] + diffuse[c] + specular[c] for c in range(3)]

        def srgb(x):
            if x <= mpf("0.0031308"):
                return mpf("12.92") * x
            return mpf("1.055") * x ** mpf("0.41666") - mpf("0.055")

        shown = [min(max(srgb(x), 0), 1) for x in I]
        return {
            "ambient": ambient,
            "diffuse": diffuse,
            "specular": specular,
            "I_unclamped": I,
            "shown": shown,
        }


def convention_references(spec: dict) -> list[dict]:
    """The five rows of README's conventions table, each from its stated formula."""
    V_spec = {"V": exact_V(spec)}
    rows = [
        reference(dict(spec, model="phong")),  # the lecture, the problem's own gate
        reference(dict(spec, model="blinn-phong", n=fmt(4 * Fraction(spec["n"])))),
        # OpenGL: Blinn-Phong with the gate on; the infinite viewer looks along V = (0, 0, 1).
        reference(dict(spec, model="blinn-phong", gate=True, V=["0", "0", "1"], eye=None)),
        reference(
            dict(spec, model="blinn-phong", gate=True, V=[fmt(x) for x in V_spec["V"]], eye=None)
        ),
    ]
    for row in rows:
        row["shown"] = row["I"]
    return [*rows, threejs_reference(spec)]


def compare_differences(spec: dict, rows: list[dict]) -> list[str]:
    found = []
    for mine, row in zip(convention_references(spec), rows, strict=True):
        for key in ("ambient", "diffuse", "specular", "I_unclamped", "shown"):
            want, have = flat(mine[key]), flat(row[key])
            if any(abs(w - h) > 1e-12 * max(1, abs(w)) for w, h in zip(want, have, strict=True)):
                found.append(f"{row['name']} {key}: phongcalc {have}, reference {want}")
        pixel = [int(mp.nint(255 * x)) for x in mine["shown"]]
        if list(row["pixel"]) != pixel:
            found.append(f"{row['name']} pixel: phongcalc {row['pixel']}, reference {pixel}")
    return found


def test_compare_rows_follow_the_readme_formulas(files):
    """``phongcalc compare --format json`` for lecture Q8 and seeded random points."""
    q08 = Path(__file__).resolve().parents[1] / "problems/q08-point-p.toml"
    q08_spec = {
        "title": "Colour of point P",
        "model": "phong",
        "gate": True,
        "I_a": ["0.2"] * 3,
        "k_a": ["0.6", "0.6", "0"],
        "k_d": ["0.6", "0.6", "0"],
        "k_s": ["0.5", "0.5", "0"],
        "n": "50",
        "N": ["-2", "0", "2"],
        "V": ["0", "0", "10"],
        "lights": [{"I_L": ["1"] * 3, "L": ["-10", "0", "0"]}],
    }
    cases = [(q08, q08_spec)] + [(files[k], SPECS[k]) for k in range(0, CASES, 3)]
    found = []
    for path, spec in cases:
        result = runner.invoke(app, ["compare", str(path), "--format", "json"])
        assert result.exit_code == 0, result.output
        rows = json.loads(result.stdout)["conventions"]
        assert [r["name"].split(" (")[0].split(",")[0] for r in rows] == [
            "Phong",
            "Blinn-Phong",
            "OpenGL fixed function",
            "OpenGL fixed function",
            "three.js MeshPhongMaterial",
        ]
        found += [f"{path.name}: {d}" for d in compare_differences(spec, rows)]
    assert not found, "\n".join(found)


def test_compare_threejs_clamps_the_falloff_of_a_near_light(tmp_path):
    """Regression: three.js's getDistanceAttenuation is 1/max(d², 0.01) (lights_pars_begin), so a
    point light 0.05 from P is 100× as bright, not 400×."""
    spec = {
        "title": "a near light",
        "model": "phong",
        "gate": True,
        "I_a": ["0.1"] * 3,
        "k_a": ["0.5"] * 3,
        "k_d": ["0.5"] * 3,
        "k_s": ["0.2"] * 3,
        "n": "10",
        "N": ["0", "0", "1"],
        "P": ["0", "0", "0"],
        "eye": ["0", "1", "5"],
        "lights": [{"I_L": ["0.001"] * 3, "position": ["0.03", "0", "0.04"]}],
    }
    path = tmp_path / "near.toml"
    path.write_text(toml_of(spec))
    result = runner.invoke(app, ["compare", str(path), "--format", "json"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.stdout)["conventions"]
    assert compare_differences(spec, rows) == []


def check(*args):
    result = runner.invoke(app, ["check", *map(str, args)])
    assert "Traceback" not in result.output
    return result.exit_code


def triple_text(values, digits=8) -> str:
    return ",".join(f"{float(x):.{digits}f}" for x in values)


def test_check_verdicts_on_point_p():
    """``phongcalc check`` on the README's point P: right, wrong, and the lecture's rounding."""
    q08 = Path(__file__).resolve().parents[1] / "problems/q08-point-p.toml"
    assert check(q08, "--answer", "1,1,0") == 0  # README, Checking homework
    assert check(q08, "--answer", "0.5443", "--unclamped") == 1
    assert check(q08, "--N-dot-L", "0.7071", "--answer", "1.0443", "--unclamped") == 0
    assert (
        check(q08, "--N-dot-L", "0.7", "--answer", "1.04", "--unclamped", "--tolerance", "0.001")
        == 1
    )


def lit_light(spec) -> int | None:
    """The first light of a random file that reaches its point, if any."""
    for i, lt in enumerate(spec["lights"]):
        if not lt.get("in_shadow") and exact_dot(spec["N"], exact_L(spec, lt)) > 0:
            return i
    return None


CHECKED = [k for k, spec in enumerate(SPECS) if lit_light(spec) is not None][:3]


@pytest.mark.parametrize("k", CHECKED)
def test_check_verdicts_on_right_and_wrong_answers(files, k):
    """``phongcalc check``: the reference's own numbers are right, nudged ones are wrong (one
    random file a test, so the workers share them)."""
    spec = SPECS[k]
    ref, i = reference(spec), lit_light(spec)
    I_u = triple_text(ref["I_unclamped"])
    assert check(files[k], "--answer", I_u, "--unclamped") == 0, (k, I_u)
    wrong = triple_text([x + mpf("0.01") for x in ref["I_unclamped"]])
    assert check(files[k], "--answer", wrong, "--unclamped") == 1, (k, wrong)
    N_dot_L = f"{float(ref['lights'][i]['N_dot_L']):.8f}"
    assert check(files[k], "--light", i + 1, "--N-dot-L", N_dot_L) == 0, (k, N_dot_L)
    wrong = f"{float(ref['lights'][i]['N_dot_L']) + 0.001:.8f}"
    assert check(files[k], "--light", i + 1, "--N-dot-L", wrong) == 1, (k, wrong)


def test_three_random_files_are_checked():
    assert len(CHECKED) == 3


def test_precision_all_errors_are_the_distance_to_the_reference(files):
    """``solve --precision all``: each mode's worst error is |I_unclamped − exact| (README)."""
    q08 = Path(__file__).resolve().parents[1] / "problems/q08-point-p.toml"
    args = ["solve", str(q08), str(files[1]), "--precision", "all", "--format", "json"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    with mp.workdps(DIGITS):
        q08_I = [mpf("0.62") + mpf("0.3") * mp.sqrt(2)] * 2 + [mp.mpf(0)]  # lecture Q8
    references = [q08_I, reference(SPECS[1])["I_unclamped"]]
    for obj, I in zip(json.loads(result.stdout), references, strict=True):
        modes = {m["mode"]: m for m in obj["modes"]}
        assert set(modes) >= {"exact", "mp:50", "float64", "float32", "float16"}
        for name, mode in modes.items():
            with mp.workdps(DIGITS):
                true = max(abs(mpf(h) - w) for h, w in zip(mode["I_unclamped"], I, strict=True))
            if name.startswith("mp:"):
                assert mode["error"] < 10.0 ** (2 - int(name[3:])), name
            elif name != "exact":
                assert mode["error"] == pytest.approx(float(true), rel=1e-6, abs=1e-18), name
