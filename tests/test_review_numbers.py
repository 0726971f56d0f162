"""The review's reproductions (mpmath at 60 digits): every decimal shown is right in each
digit it shows, or carries ≈ or its error, and each derivation's shown inputs give its value.

Truths are computed here in mpmath from the scenes' exact inputs, independently of the engine.
"""

import json
import random
import re
import shutil
import subprocess
from fractions import Fraction

import mpmath
import pytest

from phongcalc.api import load, solve_problem
from phongcalc.explain.steps import derive
from phongcalc.model.engine import shade_exact
from phongcalc.printers.render import render_json, render_latex, render_markdown, shown

mp = mpmath.MPContext()
mp.dps = 60


def scene(N, V, L, k_d=0, k_s=1, n=1, I_L=1):
    return load({
        "problem": {"title": "review"},
        "ambient": {"I_a": 0},
        "material": {"k_a": 0, "k_d": k_d, "k_s": k_s, "n": n},
        "lights": [{"I_L": I_L, "L": L}],
        "geometry": {"N": N, "V": V},
    })


def unit(v):
    v = [mp.mpf(Fraction(x).numerator) / Fraction(x).denominator for x in v]
    r = mp.sqrt(sum(x * x for x in v))
    return [x / r for x in v]


def step(d, key):
    return next(s for s in d.steps if s.key == key and s.value is not None)


def reads(text: str) -> mpmath.mpf:
    """The number a shown decimal stands for: ``1e-09``, ``1 − 5e-17``."""
    m = re.fullmatch(r"(-?\d+) ([−+]) (\S+)", text)
    if m:
        delta = mp.mpf(m.group(3))
        return mp.mpf(m.group(1)) + (delta if m.group(2) == "+" else -delta)
    return mp.mpf(text)


def assert_right_digits(relation: str, truth):
    """``≈ text``: text is truth rounded to its shown significant digits (half an ulp of them);
    ``= text``: text is truth itself."""
    sign, text = relation.split(" ", 1)
    shown_value = reads(text)
    if sign == "=":
        assert shown_value == truth, (relation, truth)
        return
    assert sign == "≈", relation
    m = re.fullmatch(r"(-?\d+) ([−+]) (\S+)", text)
    digits_of = m.group(3) if m else text
    mantissa = digits_of.split("e")[0].replace("-", "").replace(".", "").lstrip("0") or "0"
    gap = (abs(abs(truth - int(m.group(1))) - mp.mpf(m.group(3))) if m
           else abs(truth - reads(text)))
    scale = mp.mpf(m.group(3)) if m else abs(reads(text))
    assert gap <= scale * mp.mpf(10) ** (1 - len(mantissa)) / 2, (relation, truth)


# 1. An exact value beside its decimal: "=" only when the decimal is the value -----------------
@pytest.mark.parametrize("z", ["1e-9", "3e-10"])
def test_exact_cosine_near_a_power_of_ten_is_approximate(z):
    d = solve_problem(scene([0, 0, 1], [0, 0, 1], [1, 0, float(z)], k_d=1, k_s=0))
    truth = unit([1, 0, z])[2]
    value = step(d, "N_dot_L").value
    assert value.beside.startswith("≈ ")
    assert_right_digits(value.beside, truth)
    assert "\\approx" in render_markdown([d]) and " = 1e-09" not in shown(value)


def test_exact_mirror_cosine_reads_one_minus_delta():
    d = solve_problem(scene([0, 0, 1], [1e-8, 0, 1], [0, 0, 1]))
    truth = unit([Fraction("1e-8"), 0, 1])[2]  # R̂ = ⟨0, 0, 1⟩: R̂·V̂ = V̂_z
    value = step(d, "R_dot_V").value
    assert value.beside.startswith("≈ 1 − ")
    assert_right_digits(value.beside, truth)
    assert mp.almosteq(1 - truth, mp.mpf("5e-17"), rel_eps=mp.mpf("1e-10"))


def test_exact_rational_decimal_is_equal_only_when_it_is_the_value():
    d = solve_problem(scene([0, 0, 1], [0, 0, 1], [3, 0, 4], k_d=1, k_s=0))  # N̂·L̂ = 4/5
    assert step(d, "N_dot_L").value.beside == "= 0.8"
    d = solve_problem(scene([0, 0, 1], [0, 0, 1], [1, 0, 1e-9], k_d=1, k_s=0))
    L = step(d, "L_hat").value  # ⟨1/√(1+10⁻¹⁸), 0, …⟩: not 1
    assert L.rounded and L.text.startswith("⟨1 − 5e-19, 0, ")  # shown ≈ (its form is long)
    assert mp.almosteq(1 - unit([1, 0, Fraction("1e-9")])[0], mp.mpf("5e-19"), 1e-12)


# 2. A length whose radicand is a long terminating decimal -------------------------------------
def test_norm_of_L_shows_its_exact_radicand():
    d = solve_problem(scene([0, 0, 1], [0, 0, 1], [1, 0, 1e-9], k_d=1, k_s=0))
    norm = next(a for a in step(d, "L_hat").args if a.name == "norm_L").value
    assert norm.text == "√1.000000000000000001"
    assert mp.mpf(norm.text[1:]) == 1 + mp.mpf(10) ** -18  # it adds up: (‖L‖)² = 1 + 10⁻¹⁸
    assert norm.beside.startswith("≈ 1 + 5e-19")
    obj = json.loads(render_json([d]))[0]
    arg = next(s for s in obj["steps"] if s["key"] == "L_hat")["args"]["norm_L"]
    assert arg["text"] == "√1.000000000000000001"


# 3. float64/float32: R̂·V̂ shown as what was raised; a colour shown wrong is said ------------
@pytest.mark.parametrize("precision", ["float64", "float32"])
def test_power_input_is_the_value_raised(precision):
    d = solve_problem(scene([0, 0, 1], [1e-8, 0, 1], [0, 0, 1], n=10**17), precision)
    cos = step(d, "R_dot_V").value
    assert cos.text.startswith("1 − ")
    factor = step(d, "spec_factor")
    assert factor.inputs.startswith(f"max(0, {cos.text})^")
    gap = mp.mpf(cos.text.split(" ")[2])
    raised = mp.exp(10**17 * mp.log1p(-gap))  # what the shown input gives
    assert abs(raised - mp.mpf(factor.value.text)) <= mp.mpf(10) ** -6 * raised
    truth = (1 - (1 - unit([Fraction("1e-8"), 0, 1])[2])) ** (10**17)
    assert abs(mp.mpf(factor.value.text) - truth) <= max(mp.mpf(factor.value.error), 1e-15)
    obj = json.loads(render_json([d]))[0]
    spec = next(s for s in obj["steps"] if s["key"] == "R_dot_V")
    assert spec["text"] == cos.text


def test_float32_colour_that_reads_wrong_is_warned_in_every_format():
    p = scene([0, 0, 1], [-0.1, 1e-8, 1], [0.1, 0, 1], k_d=0.6, n=10**15)
    d = solve_problem(p, "float32")
    N, L, V = unit([0, 0, 1]), unit([Fraction("0.1"), 0, 1]), unit(
        [Fraction("-0.1"), Fraction("1e-8"), 1])
    NL = sum(a * b for a, b in zip(N, L, strict=True))
    R = [2 * a * NL - b for a, b in zip(N, L, strict=True)]
    truth = mp.mpf("0.6") * NL + sum(a * b for a, b in zip(R, V, strict=True)) ** (10**15)
    assert truth > 1 > float(d.value("I").decimal[0])  # true white, float32 grey
    assert any("#ffffff" in w for w in d.warnings)
    assert "#ffffff" in render_markdown([d]) and "\\#ffffff" in render_latex([d])
    assert any("#ffffff" in w for w in json.loads(render_json([d]))[0]["warnings"])
    assert not solve_problem(p, "mp:30").warnings  # no warning where the colour is right


# 4. The certified fallback: a residue of an exact 0 shows 0 ----------------------------------
def test_certified_fallback_shows_zero_not_a_residue():
    rng = random.Random(7)
    lights = [{"I_L": 1, "position": [0, 0, 5], "spot_direction": [0.1, 0, -1],
               "spot_cutoff": 30, "spot_exponent": 3}]
    for _ in range(3):
        L = [f"0.{rng.randrange(10**24, 10**25)}" for _ in range(3)]
        lights.append({"I_L": 0.001, "L": [float(x) for x in L]})
    p = load({
        "problem": {"title": "review"},
        "ambient": {"I_a": 0}, "material": {"k_a": 0, "k_d": 0.5, "k_s": 0.5, "n": 2},
        "lights": lights, "geometry": {"N": [0, 1, 1], "P": [0, 0, 0], "eye": [0, -3, 5]},
    })
    d, notes = shade_exact(p, then=derive, budget=1e-6)
    assert notes and d.precision.startswith("mp:")
    R = next(s for s in d.steps if s.key == "R_hat" and s.light == 0).value
    # L̂ = ⟨0, 0, 1⟩, N̂ = ⟨0, 1, 1⟩/√2: R̂ = 2N̂(N̂·L̂) − L̂ = ⟨0, 1, 0⟩ exactly
    assert R.text == "⟨0, 1, 0⟩"
    assert ".0," not in R.text and "e-2" not in R.text


# 5. LaTeX of k − δ compiles -------------------------------------------------------------------
def test_latex_of_one_minus_delta_is_ascii_and_compiles(tmp_path):
    d = solve_problem(scene([0, 0, 1], [1e-8, 0, 1], [0, 0, 1]))
    tex = render_latex([d])
    assert "−" not in tex.split(r"\begin{document}")[1]
    assert r"1 - 5 \times 10^{-17}" in tex
    md = render_markdown([d])
    assert not re.search(r"\$[^$]*−[^$]*\$", md)  # no U+2212 in Markdown math
    if shutil.which("pdflatex") is None:
        pytest.skip("pdflatex not installed")
    (tmp_path / "t.tex").write_text(tex)
    run = subprocess.run(["pdflatex", "-halt-on-error", "-interaction=nonstopmode", "t.tex"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout[-2000:]
    assert (tmp_path / "t.pdf").stat().st_size > 0


# 8. The error stated is the shown decimal's distance from the truth, rounded up --------------
def hw():
    return load("problems/hw-two-lights.toml")


@pytest.mark.parametrize("precision", ["float64", "float32", "mp:5"])
def test_errors_bound_the_shown_decimals(precision):
    d = solve_problem(hw(), precision)
    N = unit([3, -3, 1])
    L = unit([1, -1, 1])
    truths = {
        "N_hat": N,
        "N_dot_L": [sum(a * b for a, b in zip(N, L, strict=True))],
        "ambient": [mp.mpf("0.2") * mp.mpf("0.5")] * 3,
    }
    for key, truth in truths.items():
        v = d.value(key, 0 if key == "N_dot_L" else None)
        texts = re.findall(r"-?[\d.]+(?:e[+-]?\d+)?", v.text)
        distance = max(abs(mp.mpf(t) - x) for t, x in zip(texts, truth, strict=True))
        if distance == 0:
            assert not v.error
            continue
        assert v.error is not None and distance <= mp.mpf(v.error), (key, v.text, v.error)
        # rounded up to 2 digits: at most 10 % above the distance
        assert mp.mpf(v.error) <= distance * mp.mpf("1.11") + mp.mpf(10) ** -40


def test_float64_cosine_error_is_not_zero():
    d = solve_problem(hw(), "float64")
    v = d.value("N_dot_L", 0)
    truth = sum(a * b for a, b in zip(unit([3, -3, 1]), unit([1, -1, 1]), strict=True))
    assert v.text == "0.9271726499455306"
    assert mp.nstr(truth, 20) == "0.92717264994553066457"
    assert v.error == pytest.approx(float(abs(truth - mp.mpf(v.text))), rel=0.1)
    assert json.loads(render_json([d]))[0]["errors"]["lights[0].N_dot_L"] == v.error
