"""Every number shown is right in each digit it shows, or carries ≈ or its stated error.

What is held here: decimals beside exact values ("=" only when the decimal is the value), values
next to 1 shown as 1 − δ, exact radicands, the stated error of a rounded value (at least the
true error, at most 10 % above it), what a power step shows as its input, the certified
fallback of the exact mode (past its time budget, past Python's 4300-digit limit), mp at 6000
digits, and LaTeX of 1 − δ that compiles.

Where the truths come from: ``tests/oracle.py``, the suite's independent mpmath reference of the
model, evaluated from each scene's exact decimals at 60 digits, or at 600 for the near-mirror
files of ``tests/data`` (the scene files of the wrong-digit reports of issue 13, kept as they
were reported; the reports quoted the same truths from 1500- and 3000-digit evaluations, checked
against the oracle here). A few values are the
lecture's exact forms (point P: I_unclamped = 31/50 + 3√2/10).
"""

import csv
import io
import json
import random
import re
import shutil
import subprocess
import tomllib
from decimal import Decimal
from pathlib import Path

import pytest
from typer.testing import CliRunner

import oracle
from conftest import printed
from oracle import mp, mpf
from phongcalc.api import load, solve_problem
from phongcalc.cli import app
from phongcalc.explain.steps import derive
from phongcalc.input.toml import load_problem
from phongcalc.model.engine import reference_shading, shade, shade_exact
from phongcalc.printers.shown import shown

DATA = Path(__file__).parent / "data"
runner = CliRunner()
FINE = 600  # digits for the near-mirror files: R̂·V̂ = 1 − 5.9e-63 raised to n = 1e62


def scene(N, V, L, k_d=0, k_s=1, n=1, I_L=1):
    return load({
        "problem": {"title": "numbers shown"},
        "ambient": {"I_a": 0},
        "material": {"k_a": 0, "k_d": k_d, "k_s": k_s, "n": n},
        "lights": [{"I_L": I_L, "L": L}],
        "geometry": {"N": N, "V": V},
    })


def step(d, key):
    return next(s for s in d.steps if s.key == key and s.value is not None)


def reads(text: str):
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


def truth_of(path: Path):
    """The grey I_unclamped of a one-light point file, by the oracle at 600 digits."""
    return oracle.shade(path, FINE).I_unclamped[0]


def solve_json(path, *args):
    result = runner.invoke(app, ["solve", str(path), "-f", "json", *args])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    return out[0] if isinstance(out, list) else out


# An exact value beside its decimal: "=" only when the decimal is the value --------------------
@pytest.mark.parametrize("z", ["1e-9", "3e-10"])
def test_exact_cosine_near_a_power_of_ten_is_approximate(z):
    p = scene([0, 0, 1], [0, 0, 1], [1, 0, float(z)], k_d=1, k_s=0)
    d = solve_problem(p)
    truth = oracle.shade(p).lights[0].N_dot_L
    value = step(d, "N_dot_L").value
    assert value.beside.startswith("≈ ")
    assert_right_digits(value.beside, truth)
    assert "\\approx" in printed("markdown", d) and " = 1e-09" not in shown(value)


def test_exact_mirror_cosine_reads_one_minus_delta():
    p = scene([0, 0, 1], [1e-8, 0, 1], [0, 0, 1])
    d = solve_problem(p)
    truth = oracle.shade(p).lights[0].R_dot_V  # R̂ = ⟨0, 0, 1⟩: R̂·V̂ = V̂_z
    value = step(d, "R_dot_V").value
    assert value.beside.startswith("≈ 1 − ")
    assert_right_digits(value.beside, truth)
    assert mp.almosteq(1 - truth, mp.mpf("5e-17"), rel_eps=mp.mpf("1e-10"))


def test_exact_rational_decimal_is_equal_only_when_it_is_the_value():
    d = solve_problem(scene([0, 0, 1], [0, 0, 1], [3, 0, 4], k_d=1, k_s=0))  # N̂·L̂ = 4/5
    assert step(d, "N_dot_L").value.beside == "= 0.8"
    p = scene([0, 0, 1], [0, 0, 1], [1, 0, 1e-9], k_d=1, k_s=0)
    d = solve_problem(p)
    L = step(d, "L_hat").value  # ⟨1/√(1+10⁻¹⁸), 0, …⟩: not 1
    assert L.rounded and L.text.startswith("⟨1 − 5e-19, 0, ")  # shown ≈ (its form is long)
    assert mp.almosteq(1 - oracle.shade(p).lights[0].L_hat[0], mp.mpf("5e-19"), 1e-12)


def test_a_value_next_to_one_is_not_shown_as_one():
    """big30's R̂·V̂ is 1 − 5.9e-63: the text says so instead of '1'."""
    path = DATA / "big30.toml"
    d = derive(shade(load_problem(path)))
    text = d.value("R_dot_V", light=0).text
    with mp.workdps(FINE):
        gap = 1 - oracle.shade(path, FINE).lights[0].R_dot_V
    assert text == f"1 − {mp.nstr(gap, 4)}"  # a long exact form: 4 digits, as beside one


# A length whose radicand is a long terminating decimal -----------------------------------------
def test_norm_of_L_shows_its_exact_radicand():
    d = solve_problem(scene([0, 0, 1], [0, 0, 1], [1, 0, 1e-9], k_d=1, k_s=0))
    norm = next(a for a in step(d, "L_hat").args if a.name == "norm_L").value
    assert norm.text == "√1.000000000000000001"
    assert mp.mpf(norm.text[1:]) == 1 + mp.mpf(10) ** -18  # it adds up: (‖L‖)² = 1 + 10⁻¹⁸
    assert norm.beside.startswith("≈ 1 + 5e-19")
    obj = json.loads(printed("json", d))[0]
    arg = next(s for s in obj["steps"] if s["key"] == "L_hat")["args"]["norm_L"]
    assert arg["text"] == "√1.000000000000000001"



def test_a_length_shown_is_the_root_of_the_exact_squared_length():
    """‖v‖'s radicand (explain/values.squared_norm, in integers) is the oracle's exact v·v, for
    seeded vectors of fractions of every size and sign, and integers."""
    from fractions import Fraction

    from phongcalc.explain.values import squared_norm

    rng = random.Random(3)
    for _ in range(300):
        v = tuple(Fraction(rng.randint(-10**rng.randint(0, 30), 10**12), rng.randint(1, 10**9))
                  for _ in range(3))
        assert squared_norm(v) == oracle.exact_dot(v, v)
    assert squared_norm((3, 0, 4)) == 25

# Near the mirror: the decimals of the answer, and of the power's input -------------------------
def test_the_oracle_agrees_with_the_quoted_high_precision_truths():
    """The oracle against the reports' quoted 1500/3000-digit values (20 digits each)."""
    quoted = {"e12": "0.99451121518927986044", "big30": "0.57672463979555816155",
              "bo20": "0.52868316909113559963"}
    for name, text in quoted.items():
        assert mp.nstr(truth_of(DATA / f"{name}.toml"), 20) == text


@pytest.mark.parametrize("name", ["e12", "big30", "big60", "bo20", "blinn_exact_wrong"])
def test_exact_decimals_are_right_in_every_shown_digit(name):
    """e12/big30/big60: exact printed 0.99451121768857, then max(0, 1)^n = 1; bo20: 7 digits
    off; blinn_exact_wrong: TypeError. Now the decimal and the shown text are the truth's."""
    path = DATA / f"{name}.toml"
    truth = truth_of(path)
    d = derive(shade(load_problem(path)))  # what JSON and every format print from
    assert d.value("I").decimal[0] == pytest.approx(float(truth), rel=1e-15, abs=0)
    # The text of the answer shows the truth rounded to its shown digits, no more, no less.
    text = d.value("I").text.strip("[]").split(", ")[0]
    assert text == mp.nstr(truth, len(text.replace(".", "").lstrip("0")))


@pytest.mark.parametrize("precision", ["float64", "float32"])
def test_power_input_is_the_value_raised(precision):
    p = scene([0, 0, 1], [1e-8, 0, 1], [0, 0, 1], n=10**17)
    d = solve_problem(p, precision)
    cos = step(d, "R_dot_V").value
    assert cos.text.startswith("1 − ")
    factor = step(d, "spec_factor")
    assert factor.inputs.startswith(f"max(0, {cos.text})^")
    gap = mp.mpf(cos.text.split(" ")[2])
    raised = mp.exp(10**17 * mp.log1p(-gap))  # what the shown input gives
    assert abs(raised - mp.mpf(factor.value.text)) <= mp.mpf(10) ** -6 * raised
    truth = oracle.shade(p).lights[0].spec_factor  # (R̂·V̂)^n, R̂·V̂ = V̂_z
    assert abs(mp.mpf(factor.value.text) - truth) <= max(mp.mpf(factor.value.error), 1e-15)
    obj = json.loads(printed("json", d))[0]
    spec = next(s for s in obj["steps"] if s["key"] == "R_dot_V")
    assert spec["text"] == cos.text


def test_a_tiny_exponent_far_from_the_mirror():
    """N = L = z, V = [1, 0, 2⁻⁶⁰], n = 1e-6: R̂·V̂ ≈ 2⁻⁶⁰, the factor 0.99996 (float64 and
    float32 gave 0, taking R̂·V̂ as 1 − (1 − R̂·V̂))."""
    text = f"""
[problem]
title = "tiny n"
[ambient]
I_a = 0
[material]
k_a = 0
k_d = 0
k_s = 1
n = 1e-6
[[lights]]
I_L = 1
L = [0, 0, 1]
[geometry]
N = [0, 0, 1]
V = [1, 0, {mp.nstr(mp.mpf(2) ** -60, 60)}]
"""
    problem = load(tomllib.loads(text, parse_float=Decimal))
    truth = oracle.shade(problem).I_unclamped[0]  # (V̂_z)^1e-6
    for precision, tol in (("float64", 1e-15), ("float32", 1e-6)):
        got = float(shade(problem, precision).I[0])
        assert got == pytest.approx(float(truth), rel=tol)


def test_float32_colour_that_reads_wrong_is_warned_in_every_format():
    p = scene([0, 0, 1], [-0.1, 1e-8, 1], [0.1, 0, 1], k_d=0.6, n=10**15)
    d = solve_problem(p, "float32")
    truth = oracle.shade(p).I_unclamped[0]  # 0.6·N̂·L̂ + (R̂·V̂)^1e15
    assert truth > 1 > float(d.value("I").decimal[0])  # true white, float32 grey
    assert any("#ffffff" in w for w in d.warnings)
    assert "#ffffff" in printed("markdown", d) and "\\#ffffff" in printed("latex", d)
    assert any("#ffffff" in w for w in json.loads(printed("json", d))[0]["warnings"])
    assert not solve_problem(p, "mp:30").warnings  # no warning where the colour is right


# The error stated is the shown decimal's distance from the truth, rounded up -------------------
HW = "problems/hw-two-lights.toml"


@pytest.mark.parametrize("precision", ["float64", "float32", "mp:5"])
def test_errors_bound_the_shown_decimals(precision):
    d = solve_problem(load(HW), precision)
    ref = oracle.shade(HW)
    truths = {"N_hat": ref.N_hat, "N_dot_L": [ref.lights[0].N_dot_L], "ambient": ref.ambient}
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
    d = solve_problem(load(HW), "float64")
    v = d.value("N_dot_L", 0)
    truth = oracle.shade(HW).lights[0].N_dot_L
    assert v.text == "0.9271726499455306"
    assert mp.nstr(truth, 20) == "0.92717264994553066457"
    assert v.error == pytest.approx(float(abs(truth - mp.mpf(v.text))), rel=0.1)
    assert json.loads(printed("json", d))[0]["errors"]["lights[0].N_dot_L"] == v.error


def many_lights(model: str, count: int, seed: int, grey: bool = False):
    """A point lit by ``count`` seeded lights: directional and point lights (some attenuated),
    most in front of the surface, a few behind it; decimals of one to three places. ``grey``:
    white lights (one number each) on a grey material, every colour's channels alike."""
    rng = random.Random(seed)

    def num(low, high):
        return Decimal(str(round(rng.uniform(low, high), rng.randint(1, 3))))

    lights = []
    for _ in range(count):
        light = {"I_L": num(0.01, 0.1) if grey else [num(0.01, 0.1) for _ in range(3)]}
        direction = [num(-1, 1), num(-1, 1), num(-0.3, 1)]
        if rng.random() < 0.5:
            light["L"] = direction
        else:
            light["position"] = [5 * x for x in direction]
            if rng.random() < 0.6:
                light["attenuation"] = [num(0.5, 1), num(0, 0.5), num(0, 0.2)]
        lights.append(light)
    D = Decimal
    return load({
        "problem": {"title": f"{count} lights", "model": model},
        "ambient": {"I_a": D("0.1")},
        "material": {"k_a": D("0.3"), "k_d": D("0.6") if grey else [D("0.6"), D("0.5"), D("0.4")],
                     "k_s": D("0.4"),
                     "n": 12},
        "lights": lights,
        "geometry": {"N": [D("0.1"), D("0.2"), 1], "V": [D("0.3"), D("-0.2"), 1],
                     "P": [0, 0, 0]},
    })


def rounded_up(distance):
    """The distance rounded up to 2 significant digits, as the float nearest that decimal (the
    rule of docs/accuracy.md, in the oracle's mpmath)."""
    with mp.workdps(80):
        e = int(mp.floor(mp.log10(distance))) - 1
        return float(mp.ceil(distance / mp.mpf(10) ** e) * mp.mpf(10) ** e)


@pytest.mark.parametrize(("model", "count", "seed", "grey"),
                         [("phong", 60, 1, False), ("blinn-phong", 20, 2, False),
                          ("phong", 40, 3, True)])
def test_many_lights_float64_errors_are_the_oracles_distances_rounded_up(model, count, seed, grey):
    """Every error a float64 derivation of many lights states is |shown decimal − true value|
    rounded up to 2 significant digits, the true value the oracle's (60 digits), to the last
    digit: 60 lights make some 400 values, each a distance at the float64 rounding's scale.
    Grey lights on a grey material too (each colour's channels formatted once: values.grey)."""
    problem = many_lights(model, count, seed, grey)
    d = solve_problem(problem, "float64")
    truth = oracle.shade(problem)
    checked = 0
    for st in d.steps:
        if st.value is None or st.value.error is None:
            continue
        want = truth[st.key] if st.light is None else truth.lights[st.light][st.key]
        want = want if isinstance(want, list) else [want]
        texts = re.findall(r"-?\d+(?:\.\d+)?(?:e[+-]?\d+)?(?: [−+] \S+?(?=[,⟩\]]|$))?",
                           st.value.text)
        assert len(texts) == len(want), st.value.text
        distance = max(abs(reads(t) - x) for t, x in zip(texts, want, strict=True))
        scale = max(abs(x) for x in want)
        expected = 0.0 if distance <= scale * mp.mpf(10) ** -50 else rounded_up(distance)
        assert st.value.error == expected, (st.key, st.light, st.value.text, st.value.error)
        checked += 1
    assert checked > 6 * count  # every light's steps were checked, not a few


def test_an_error_settled_at_60_digits_is_the_rules_at_many():
    """The stated error is taken from the distance to 60 digits where its 2 digits are settled
    there (explain/errors.settled_error), else by the rule at the reference's digits and more
    (resolved_error): the two give the same error wherever the first answers, for Decimal and
    mpmath references, float64, float32 and 20-digit texts, and references a 2-digit
    distance from the text exactly (a rounding edge) or within the reference's resolution."""
    from decimal import Context

    import numpy as np

    from phongcalc.explain.errors import error_digits, resolved_error, settled_error
    from phongcalc.printers.numbers import float64_text, float_text

    rng = random.Random(5)
    settled = 0
    for case in range(1500):
        digits = rng.choice([30, 82, 142, 290])
        ctx = Context(prec=digits)
        size = 10 ** rng.uniform(-20, 20) if case % 5 == 0 else rng.uniform(0.01, 1.5)
        refs = [ctx.divide(Decimal(repr(size * rng.uniform(-1, 1))), rng.choice([3, 7, 9, 1]))
                for _ in range(rng.choice([1, 3]))]
        text_of = rng.choice([float64_text, lambda x: float_text(x, np.dtype(np.float32)),
                              lambda x: mp.nstr(mp.mpf(x), 20)])
        texts = [text_of(float(r)) for r in refs]
        if case % 4 == 1:  # the reference a 2-digit distance from its text, or just past it
            t = Decimal(texts[0])
            step = Decimal(rng.randint(10, 99)).scaleb(t.adjusted() - rng.randint(15, 19))
            nudge = Decimal(rng.choice([0, 1, -1])).scaleb(t.adjusted() - digits + 12)
            refs[0] = Context(prec=digits + 40).add(t, step + nudge)
        if case % 2:  # the reference in mpmath, at its digits
            with mp.workdps(digits):
                refs = [mp.mpf(str(r)) for r in refs]
        dps_digits = error_digits(digits)[::-1]
        quick = settled_error(texts, refs, *dps_digits)
        if quick is not None:
            settled += 1
            assert quick == resolved_error(texts, refs, *dps_digits), (texts, refs, digits)
    assert settled > 600  # most cases settle at 60 digits: the comparison is not empty


@pytest.mark.parametrize("family", ["zero reference", "exact text", "subnormal", "tie"])
def test_a_settled_error_at_the_edges_is_the_rules(family):
    """settled_error at the edges of its rule, held to resolved_error wherever it answers:
    a reference 0 of any exponent (0E+65: no resolution, the other components decide), texts
    that are their references exactly (the rule's 0), float64's subnormal texts, and a distance
    a 2-digit edge exactly (a tie, left to the rule) or a hair from one."""
    from decimal import Context

    from phongcalc.explain.errors import error_digits, resolved_error, settled_error
    from phongcalc.printers.numbers import float64_text

    rng = random.Random(family)
    answered = 0
    for _ in range(300):
        digits = rng.choice([30, 66, 142])
        ctx = Context(prec=digits, Emin=-(10**6), Emax=10**6)
        xs = [rng.uniform(-1.5, 1.5) for _ in range(1 if family == "tie" else rng.choice([1, 3]))]
        if family == "subnormal":
            xs = [rng.randint(1, 2**20) * 5e-324 * rng.choice([1, -1]) for _ in xs]
        texts = [float64_text(x) for x in xs]
        # each a float64's rounding from its value (a distance of 10⁻¹⁷ of it or so)
        refs = [ctx.add(Decimal(x), ctx.divide(Decimal(x).scaleb(-17) * rng.randint(1, 99), 7))
                for x in xs]
        if family == "zero reference":
            k = rng.randrange(len(xs))
            texts[k] = rng.choice(["0", texts[k]])
            refs[k] = Decimal(0).scaleb(rng.randint(-70, 70))
        elif family == "exact text":
            refs = [Decimal(t).quantize(Decimal(1).scaleb(Decimal(t).adjusted() - 40),
                                        context=Context(prec=100))  # 0s after the digits
                    for t in texts]
        elif family == "tie":
            t = Decimal(texts[0])
            step = Decimal(rng.randint(10, 99)).scaleb(t.adjusted() - rng.randint(15, 19))
            nudge = Decimal(rng.choice([0, 1, -1])).scaleb(step.adjusted() - 7)  # 10⁻⁷ of it
            refs[0] = Context(prec=digits + 40).add(t, step + nudge)
        dps, digits_ = error_digits(digits)[::-1]
        quick = settled_error(texts, refs, dps, digits_)
        if quick is not None:
            answered += 1
            assert quick == resolved_error(texts, refs, dps, digits_), (texts, refs, digits)
        if family == "exact text":
            assert quick == 0.0, (texts, refs)
        if family == "tie" and not nudge:
            assert quick is None, (texts, refs)  # an edge exactly: the rule's to decide
    # each family's cases settle at 60 digits, but for a tie's: the comparison is not empty
    assert answered > (40 if family == "tie" else 100)


@pytest.mark.parametrize("name", ["big60", "bo20"])
@pytest.mark.parametrize("precision", ["float64", "mp:50"])
def test_stated_errors_are_the_true_errors(name, precision):
    """big60: mp:50 and float64 print 0 (truth 0.5767) and said their error was 0."""
    path = DATA / f"{name}.toml"
    truth = float(truth_of(path))
    out = solve_json(path, "-p", precision)
    got = out["I"][0]
    # The error stated is the shown decimal's distance from the truth, rounded up to 2 digits
    # (docs/accuracy.md): at least the true error, at most 10 % above it.
    true_error = abs(got - truth)
    slack = 1e-15 * abs(truth) + 1e-300  # the shown decimal vs the JSON float
    assert true_error - slack <= out["errors"]["I"] <= 1.1 * true_error + slack


def test_the_engines_reference_agrees_with_the_oracle_where_mp50_did_not():
    ref, why = reference_shading(load_problem(DATA / "big60.toml"))
    assert why is None
    with mp.workdps(FINE):
        assert abs(ref.I[0] - truth_of(DATA / "big60.toml")) < mp.mpf(10) ** -40


# The exact mode's certified fallback -----------------------------------------------------------
def test_certified_fallback_shows_zero_not_a_residue():
    rng = random.Random(7)
    lights = [{"I_L": 1, "position": [0, 0, 5], "spot_direction": [0.1, 0, -1],
               "spot_cutoff": 30, "spot_exponent": 3}]
    for _ in range(3):
        L = [f"0.{rng.randrange(10**24, 10**25)}" for _ in range(3)]
        lights.append({"I_L": 0.001, "L": [float(x) for x in L]})
    p = load({
        "problem": {"title": "numbers shown"},
        "ambient": {"I_a": 0}, "material": {"k_a": 0, "k_d": 0.5, "k_s": 0.5, "n": 2},
        "lights": lights, "geometry": {"N": [0, 1, 1], "P": [0, 0, 0], "eye": [0, -3, 5]},
    })
    d, notes = shade_exact(p, then=derive, budget=1e-6)
    assert notes and d.precision.startswith("mp:")
    R = next(s for s in d.steps if s.key == "R_hat" and s.light == 0).value
    # L̂ = ⟨0, 0, 1⟩, N̂ = ⟨0, 1, 1⟩/√2: R̂ = 2N̂(N̂·L̂) − L̂ = ⟨0, 1, 0⟩ exactly
    assert R.text == "⟨0, 1, 0⟩"
    assert ".0," not in R.text and "e-2" not in R.text


def test_exact_falls_back_to_a_certified_value_and_says_so(tmp_path):
    """N = [1e150, 1, 1]: exact refused ("the square root of a 602-digit number"); now the
    certified value, with a warning in the derivation and in JSON."""
    path = tmp_path / "wide.toml"
    path.write_text("""
[problem]
title = "mixed magnitudes"
[ambient]
I_a = 0.1
[material]
k_a = 0.5
k_d = 0.5
k_s = 0.5
n = 3
[[lights]]
I_L = 1
L = [1, 1e-150, 2]
[geometry]
N = [1e150, 1, 1]
V = [3, 1e-140, 1]
""")
    out = solve_json(path)
    assert any("shown instead: mpmath" in w for w in out["warnings"])
    assert out["I"][0] == pytest.approx(float(oracle.shade(path).I_unclamped[0]), rel=1e-15)


def test_exact_past_its_time_budget_falls_back():
    problem = load_problem(DATA / "bo20.toml")
    shading, notes = shade_exact(problem, budget=1e-3)
    assert notes and "budget of 0.001 s" in notes[0]
    with mp.workdps(FINE):
        assert abs(shading.I[0] - truth_of(DATA / "bo20.toml")) < mp.mpf(10) ** -25


def test_an_exact_value_beyond_4300_digits_is_answered_certified(tmp_path, monkeypatch):
    # 200 lights at L = (i, 1, 1): the exact sum's denominator passes Python's str limit and
    # sympy's time; exact mode answers with the certified value and says so.
    import phongcalc.model.engine

    monkeypatch.setattr(phongcalc.model.engine, "EXACT_BUDGET", 1.0)  # the test need not wait 8 s
    lights = "".join(f"\n[[lights]]\nI_L = 1\nL = [{i}, 1, 1]\n" for i in range(200))
    text = (Path("problems/q08-point-p.toml")).read_text(encoding="utf-8")
    text = text[: text.index("[[lights]]")] + lights + text[text.index("[geometry]"):]
    text = text[: text.index("[expected]")]  # 200 lights: not point P's I_unclamped (exit 1)
    path = tmp_path / "many.toml"
    path.write_text(text.replace("N = [-2, 0, 2]", "N = [0, 0, 1]"), encoding="utf-8")
    result = runner.invoke(app, ["solve", str(path), "-f", "json"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)[0]
    assert out["I"] == [1, 1, 0]  # the exact I_unclamped is 31/50 + Σ > 1 in r and g
    assert any("shown instead: mpmath" in w for w in out["warnings"])
    assert "Traceback" not in result.output


def wide_scene(digits: int = 60, lights: int = 4, seed: int = 1) -> dict:
    """Lights whose directions have ``digits``-digit components: the exact sum I_unclamped
    has integers of about 950 digits (60 digits, 4 lights), its other values far fewer."""
    rng = random.Random(seed)

    def number() -> float | str:
        return "0." + "".join(rng.choice("123456789") for _ in range(digits))

    return {
        "problem": {"title": "long exact forms"},
        "ambient": {"I_a": 0.2},
        "material": {"k_a": 0.5, "k_d": 0.5, "k_s": 0.5, "n": 3},
        "lights": [{"I_L": 1, "L": [number(), number(), 1]} for _ in range(lights)],
        "geometry": {"N": [0, 0, 1], "V": [0.25, 0.5, 1]},
    }


@pytest.fixture(scope="module")
def wide():
    """The wide scene, its exact shading (sympy: the surds leave numbers this long to it) and
    the oracle's I_unclamped (grey: one number)."""
    from phongcalc.input.toml import Where, problem_from_mapping

    data = wide_scene()
    for light in data["lights"]:  # the loader reads decimal strings of a TOML file as numbers
        light["L"] = [Decimal(x) if isinstance(x, str) else x for x in light["L"]]
    problem = problem_from_mapping(data, Where("<wide>"))
    return problem, shade(problem), oracle.shade(problem).I_unclamped[0]


def test_an_exact_form_too_long_to_write_is_its_certified_decimal_in_every_format(
        wide, monkeypatch):
    """With Python's limit on str() of an int at its least (640 digits) and the written cap
    below the sum's ~950-digit integers, every format prints: the sum is shown as its decimal
    right in each of 4 digits, JSON carries the count of its digits in place of its form."""
    import sys

    import phongcalc.explain.values as values

    problem, shading, truth = wide
    assert shading.precision == "exact"
    monkeypatch.setattr(values, "EXACT_WRITTEN_DIGITS", 640)
    limit = sys.get_int_max_str_digits()
    sys.set_int_max_str_digits(640)  # str() of a wider integer raises ValueError from here on
    try:
        d = derive(shading)
        outputs = {fmt: printed(fmt, d) for fmt in ("text", "markdown", "latex", "json", "csv")}
    finally:
        sys.set_int_max_str_digits(limit)
    value = d.value("I_unclamped")
    assert value.exact is None and value.exact_code is None and value.exact_digits > 3 * 640
    assert value.rounded and shown(value).startswith("≈ [")
    decimal = value.text.split(",")[0].lstrip("[")
    assert_right_digits(f"≈ {decimal}", truth)
    assert len(decimal.replace(".", "").lstrip("0")) == 4
    text = " ".join(outputs["text"].split())
    assert "I = ambient + Σ diffuse + Σ specular = [1/10, 1/10, 1/10] + " in text
    assert f"≈ {value.text}" in text
    assert f"\\approx {value.latex}" in outputs["markdown"] and value.latex in outputs["latex"]
    (obj,) = json.loads(outputs["json"])
    step_json = next(s for s in obj["steps"] if s["key"] == "I_unclamped")
    assert "exact" not in step_json and step_json["exact_digits"] == value.exact_digits
    assert obj["exact_digits"] == {"I_unclamped": value.exact_digits}
    assert "I_unclamped" not in obj["exact"] and "N_hat" in obj["exact"]
    rows = [r for r in csv.reader(io.StringIO(outputs["csv"])) if r[1] == "I_unclamped"]
    assert rows[0][7] == f"≈ {value.text}" and float(rows[0][3]) == pytest.approx(
        float(truth), rel=1e-15)


def test_an_exact_form_that_can_be_written_stays_in_json(wide):
    """Below the cap the JSON keeps the sum's exact form, which reads back as the value."""
    import sympy

    problem, shading, truth = wide
    d = derive(shading)
    (obj,) = json.loads(printed("json", d))
    code = obj["exact"]["I_unclamped"][0]
    assert len(code) > 2000 and "exact_digits" not in obj
    with mp.workdps(40):
        assert mp.almosteq(mp.mpf(str(sympy.N(sympy.sympify(code), 40))), truth, 1e-35)


@pytest.mark.parametrize("fmt", ["text", "markdown", "latex", "json"])
def test_a_shininess_of_a_million_is_answered_in_every_format(fmt, monkeypatch):
    """shininess_1e6.toml, exact: the highlight max(0, R̂·V̂)^(10^6) with R̂·V̂ ≈ 0.1692 is about
    3.5·10^-771637. Past the exact budget (here 0.5 s: the exact form takes a minute) the
    certified value answers; every format prints, I as the oracle's to the digits shown."""
    import phongcalc.model.engine

    monkeypatch.setattr(phongcalc.model.engine, "EXACT_BUDGET", 0.5)
    path = DATA / "shininess_1e6.toml"
    result = runner.invoke(app, ["solve", str(path), "-f", fmt])
    assert result.exit_code == 0, result.output
    assert "Traceback" not in result.output
    truth = oracle.shade(path)
    assert mp.almosteq(truth.lights[0].spec_factor * mp.mpf(10) ** 771637, 3.505, 1e-3)
    if fmt == "json":
        (doc,) = json.loads(result.stdout)
        I = next(s for s in doc["steps"] if s["key"] == "I")["text"]
        for text, want in zip(I.strip("[]").split(", "), truth.I, strict=True):
            assert_right_digits(f"≈ {text}" if want else "= 0", want)
    else:
        assert "1000000" in result.stdout


def test_a_sphere_pixel_derivation_shows_its_floats_as_every_float64_value():
    """s03's darkest pixel is float64 data (P and N̂ from the raster): its derivation, in
    float64, shows them as every float64 value, by the shortest decimal that reads back as
    the number (no ≈: it is the value), in JSON; the handout shows its numbers to 4 digits."""
    from phongcalc.api import solve

    answer = solve("problems/s03-sphere-darkest.toml")
    (label, d), _ = answer.derivations()
    px = answer.darkest
    N = d.steps[0].args[0].value
    assert d.precision == "float64" and not N.rounded
    assert N.text == "⟨" + ", ".join(repr(x) for x in px.N_hat) + "⟩"
    assert [float(t) for t in N.text.strip("⟨⟩").split(", ")] == list(px.N_hat)
    (obj,) = json.loads(printed("json", answer))
    step_json = obj["derivations"][0]["steps"][0]
    assert step_json["inputs"].startswith(N.text + " / ")
    markdown = printed("markdown", answer)
    four = ", ".join(f"{x:.4g}" for x in px.N_hat)  # 4 significant digits, as a handout shows
    assert f"\\approx \\langle {four} \\rangle" in markdown
    assert repr(px.N_hat[0]) not in markdown


def test_mp_digits_past_pythons_int_str_limit():
    """mp:N for N from ~4320 to 10000 crashed on Python's 4300-digit int-to-str limit."""
    out = solve_json("problems/q08-point-p.toml", "-p", "mp:6000")
    assert out["I"] == [1, 1, 0]  # lecture Q8
    # I_unclamped r = 3√2/10 + 31/50 (the lecture's exact form, steps.derive's doctest).
    assert out["I_unclamped"][0] == pytest.approx(float(3 * mp.sqrt(2) / 10 + mpf("0.62")),
                                                  rel=1e-15)


def test_check_with_n_1e18_is_quick_and_small():
    """hugeint_n_1e18.toml: the mistake (k_s·R̂·V̂)^n raised the Fraction 1/2 to 10^18
    (MemoryError at 2–3 GB); in the arithmetic it is 0. The right answer: R̂·V̂ = 1 exactly
    (lecture Q8's geometry), so the highlight is k_s = 0.5 whatever n."""
    result = runner.invoke(app, ["check", str(DATA / "hugeint_n_1e18.toml"), "--answer", "0.5"])
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert "Traceback" not in result.output
    from phongcalc.model.engine import Variation

    problem = load_problem(DATA / "hugeint_n_1e18.toml")
    base = float(mpf("0.12") + mpf("0.6") / mp.sqrt(2))  # I_a·k_a + I_L·k_d·N̂·L̂
    assert float(oracle.shade(problem).I_unclamped[0]) == pytest.approx(base + 0.5, rel=1e-15)
    s = shade(problem, "float64")
    assert float(s.I_unclamped[0]) == pytest.approx(base + 0.5, rel=1e-15)  # + k_s·1^n
    for precision in ("float64", "mp:30"):
        wrong = shade(problem, precision, Variation(exponent="k_s"))  # + (k_s)^n·1^n = 0
        assert float(wrong.I_unclamped[0]) == pytest.approx(base, rel=1e-15)


# LaTeX of k − δ compiles -------------------------------------------------------------------------
def test_latex_of_one_minus_delta_is_ascii_and_compiles(tmp_path):
    d = solve_problem(scene([0, 0, 1], [1e-8, 0, 1], [0, 0, 1]))
    tex = printed("latex", d)
    assert "−" not in tex.split(r"\begin{document}")[1]
    assert r"1 - 5 \times 10^{-17}" in tex
    md = printed("markdown", d)
    assert not re.search(r"\$[^$]*−[^$]*\$", md)  # no U+2212 in Markdown math
    if shutil.which("pdflatex") is None:
        pytest.skip("pdflatex not installed")
    (tmp_path / "t.tex").write_text(tex)
    run = subprocess.run(["pdflatex", "-halt-on-error", "-interaction=nonstopmode", "t.tex"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout[-2000:]
    assert (tmp_path / "t.pdf").stat().st_size > 0
