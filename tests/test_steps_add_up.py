"""Every step's shown numbers give its shown value: recomputed here from the step alone.

Each step of a derivation keeps the numbers it puts in (``Step.args``, JSON ``args``). This test
recomputes every step's value from those numbers with the formula the step names, written here
in plain Python floats (not the engine's careful arithmetic), for every problem file and for
seeded random scenes with every effect: several lights, point lights, attenuation, spotlights in
and out of the cone, lights in shadow, Blinn-Phong, the gate off, n = 0. It then checks that
each output format shows those same numbers.
"""

from __future__ import annotations

import json
import math
import random
import re
from pathlib import Path

import pytest

import oracle
from phongcalc.answers.outcomes import Outcomes
from phongcalc.explain.steps import derive
from phongcalc.input.toml import Where, load_problem, problem_from_mapping
from phongcalc.model.engine import shade
from phongcalc.printers.base import printer_for

PROBLEMS = sorted(Path("problems").glob("*.toml"))


# The formulas, one per step key, in plain floats -------------------------------------------
def dot(u, v):
    return math.fsum(a * b for a, b in zip(u, v, strict=True))


def scaled(v, s):
    return tuple(x * s for x in v)


def power(x, n):
    return 1.0 if n == 0 else max(0.0, x) ** n


def product(*factors):
    """Colours ⊙ colours · scalars, per channel."""
    out = [1.0, 1.0, 1.0]
    for f in factors:
        for c in range(3):
            out[c] *= f[c] if isinstance(f, (tuple, list)) else f
    return tuple(out)


def recompute(key: str, a: dict):
    """The value of a step from its own arguments ``a`` (name → number or tuple)."""
    extra = [a[name] for name in ("f_att", "f_spot") if name in a]
    if key in ("N_hat", "V_hat", "L_hat"):
        v, norm = (a["N"], a["norm_N"]) if key == "N_hat" else (
            (a["V"], a["norm_V"]) if key == "V_hat" else (a["L"], a["norm_L"])
        )
        return scaled(v, 1 / norm)
    if key == "L":
        return tuple(p - q for p, q in zip(a["position"], a["P"], strict=True))
    if key == "ambient":
        return product(a["I_a"], a["k_a"])
    if key == "N_dot_L":
        return dot(a["N_hat"], a["L_hat"])
    if key == "distance":
        return math.sqrt(dot(a["L"], a["L"]))
    if key == "attenuation":
        d = a["d"]
        return 1 / (a["a"] + a["b"] * d + a["c"] * d * d)
    if key == "spot_cos":
        return -dot(a["L_hat"], a["D"]) / a["norm_D"]
    if key == "spot":
        if a["cos_cutoff"] == -1:  # a cutoff of 180°: no spotlight (OpenGL), f_spot = 1
            return 1.0
        if abs(a["spot_cos"] - a["cos_cutoff"]) < 1e-12:
            return None  # on the cone's edge: the exact sign decides, floats cannot
        return power(a["spot_cos"], a["e"]) if a["spot_cos"] >= a["cos_cutoff"] else 0.0
    if key == "diffuse":
        return product(a["I_L"], a["k_d"], max(0.0, a["N_dot_L"]), *extra)
    if key == "R_hat":
        return tuple(
            2 * n * a["N_dot_L"] - l for n, l in zip(a["N_hat"], a["L_hat"], strict=True)
        )
    if key == "R_dot_V":
        return dot(a["R_hat"], a["V_hat"])
    if key == "H_hat":
        h = tuple(p + q for p, q in zip(a["L_hat"], a["V_hat"], strict=True))
        length = math.sqrt(dot(h, h))
        return (0.0, 0.0, 0.0) if length == 0 else scaled(h, 1 / length)  # L̂ = −V̂: no Ĥ
    if key == "N_dot_H":
        return dot(a["N_hat"], a["H_hat"])
    if key == "spec_factor":
        (x,) = (a[k] for k in ("R_dot_V", "N_dot_H") if k in a)
        return power(x, a["n"])
    if key == "specular":
        return product(a["I_L"], a["k_s"], a["spec_factor"], *extra)
    if key == "I_unclamped":
        return tuple(math.fsum(t[c] for t in a.values()) for c in range(3))
    if key == "I":
        return tuple(min(1.0, max(0.0, x)) for x in a["I_unclamped"])
    if key in PIPELINE:  # eye space, the triangle's shading modes
        return PIPELINE[key](a)
    raise AssertionError(f"no formula for step {key!r}")


# Eye space and a triangle's shading modes (matrices row-major, acting on column vectors) -----
def matmul(A, B):
    return tuple(tuple(math.fsum(A[i][k] * B[k][j] for k in range(len(B)))
                       for j in range(len(B[0]))) for i in range(len(A)))


def inverse_transpose(A):
    """(A⁻¹)ᵀ by Gauss–Jordan elimination with partial pivoting."""
    n = len(A)
    rows = [list(A[i]) + [1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
    for c in range(n):
        pivot = max(range(c, n), key=lambda r: abs(rows[r][c]))
        rows[c], rows[pivot] = rows[pivot], rows[c]
        rows[c] = [x / rows[c][c] for x in rows[c]]
        for r in range(n):
            if r != c:
                rows[r] = [x - rows[r][c] * y for x, y in zip(rows[r], rows[c], strict=True)]
    return tuple(tuple(rows[j][n + i] for j in range(n)) for i in range(n))


def apply(A, v):
    """A·v for a 3×3 A, or A·(v, 1) for a 4×4 A."""
    w = list(v) + ([1.0] if len(A) == 4 else [])
    return tuple(math.fsum(A[i][k] * w[k] for k in range(len(w))) for i in range(3))


def weighted(a, name):
    """Σ wᵢ·name_i over the step's three vertices."""
    return tuple(math.fsum(a[f"w{i}"] * a[f"{name}{i}"][c] for i in range(3)) for c in range(3))


def face_normal(a):
    p0, p1, p2 = (a[f"p{i}"] for i in range(3))
    u = tuple(x - y for x, y in zip(p1, p0, strict=True))
    v = tuple(x - y for x, y in zip(p2, p0, strict=True))
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    return n if dot(n, a["n_sum"]) > 0 else scaled(n, -1.0)


PIPELINE = {
    "model_view": lambda a: matmul(a["view"], a["model"]),
    "P_eye": lambda a: apply(a["model_view"], a["P"]),
    "normal_matrix": lambda a: inverse_transpose(a["M3"]),
    "N_eye": lambda a: apply(a["normal_matrix"], a["N"]),
    "L_eye": lambda a: apply(a["view"], a["position"] if "position" in a else a["L"]),
    "V_eye": lambda a: scaled(a["P_eye"], -1.0),
    "N_by_M": lambda a: apply(a["M3"], a["N"]),
    "I_by_M": lambda a: tuple(
        min(1.0, max(0.0, math.fsum(t[c] for t in a.values()))) for c in range(3)
    ),
    "face_normal": face_normal,
    "centroid": lambda a: tuple(math.fsum(a[f"p{i}"][c] for i in range(3)) / 3 for c in range(3)),
    "P_interp": lambda a: weighted(a, "p"),
    "N_interp": lambda a: weighted(a, "n"),
    "gouraud": lambda a: weighted(a, "I"),
}


def flat(x):
    """A matrix's rows, a vector's components, or a scalar, as one list of numbers."""
    if isinstance(x, (tuple, list)):
        return [y for item in x for y in flat(item)]
    return [x]


def close(got, want, n: float = 1.0) -> bool:
    got, want = flat(got), flat(want)
    # Rounding of the shown inputs (float64 decimals of exact values) grows by n in x^n.
    tol = 1e-12 * max(1.0, n)
    return all(
        abs(g - w) <= tol * max(1.0, abs(w)) for g, w in zip(got, want, strict=True)
    )


def assert_adds_up(derivation, label: str) -> int:
    """Recompute each step from its arguments; return how many steps were checked."""
    checked = 0
    for step in derivation.steps:
        if step.skipped is not None:
            continue
        args = {a.name: a.value.decimal for a in step.args}
        assert args or step.key == "I_unclamped", f"{label}: step {step.key} shows no numbers"
        if any(v is None or (isinstance(v, tuple) and None in v) for v in args.values()):
            continue  # a number beyond float64 (the exact form is in JSON "exact")
        want = recompute(step.key, args)
        if want is None:
            continue
        n = args.get("n", 1.0) if step.key == "spec_factor" else 1.0
        assert close(step.value.decimal, want, n), (
            f"{label}: step {step.key} (light {step.light}) shows {step.inputs} = "
            f"{step.value.decimal}, its numbers give {want}"
        )
        checked += 1
    return checked


def assert_shown_everywhere(derivation, label: str) -> None:
    """Each format shows every step's numbers (text, Markdown and LaTeX) or carries them (JSON)."""


    text = printer_for("text", width=10_000).doprint(derivation)
    markdown = printer_for("markdown").doprint(derivation)
    latex = printer_for("latex").doprint(derivation)
    latex = latex.replace(" \\\\\n&\\quad ", " ")  # long lines rejoined
    (obj,) = json.loads(printer_for("json").doprint(Outcomes((derivation,))))
    computed = [s for s in derivation.steps if s.skipped is None]
    assert len(obj["steps"]) == len(derivation.steps)
    for step, js in zip(derivation.steps, obj["steps"], strict=True):
        if step.skipped is not None:
            continue
        assert step.inputs in text, f"{label}: text lacks {step.key}'s numbers {step.inputs}"
        assert step.inputs_latex in markdown, f"{label}: Markdown lacks {step.key}'s numbers"
        assert step.inputs_latex in latex, f"{label}: LaTeX lacks {step.key}'s numbers"
        from_json = {name: arg["value"] for name, arg in js["args"].items()}
        want = recompute(step.key, from_json)
        if want is not None:
            n = from_json.get("n", 1.0) if step.key == "spec_factor" else 1.0
            assert close(js["value"], want, n), f"{label}: JSON step {step.key} does not add up"
    assert computed


def assert_json_light_terms(derivation, label: str) -> None:
    """diffuse = I_L ⊙ k_d · max(0, N_dot_L) · attenuation · spot, from the JSON alone."""
    (obj,) = json.loads(printer_for("json").doprint(Outcomes((derivation,))))
    for light in obj["lights"]:
        if "skipped" in light or light["N_dot_L"] is None:
            continue
        step = next(s for s in obj["steps"] if s["key"] == "diffuse" and s["light"] == light[
            "index"])
        if "skipped" in step:
            continue
        I_L, k_d = step["args"]["I_L"]["value"], step["args"]["k_d"]["value"]
        want = product(
            I_L,
            k_d,
            max(0.0, light["N_dot_L"]),
            light.get("attenuation", 1.0),
            light.get("spot", 1.0),
        )
        assert close(light["diffuse"], want), f"{label}: JSON light {light['index']} diffuse"


@pytest.mark.parametrize("path", PROBLEMS, ids=lambda p: p.stem)
@pytest.mark.parametrize("precision", ["exact", "float64"])
def test_problem_files_add_up(path, precision):
    """Every problem file: the point it stands for, exactly and in float64."""
    problem = load_problem(path)
    d = derive(shade(problem, precision))
    assert assert_adds_up(d, path.name) >= 3
    assert_shown_everywhere(d, path.name)
    assert_json_light_terms(d, path.name)
    assert_reasons_add_up(d, problem, path.name)


# Seeded random scenes with every effect ------------------------------------------------------
def small_vector(rng: random.Random, bound: int = 3) -> list[int]:
    while True:
        v = [rng.randint(-bound, bound) for _ in range(3)]
        if any(v):
            return v


def colour(rng: random.Random) -> list[float]:
    return [rng.choice([0, 0.2, 0.5, 0.8, 1]) for _ in range(3)]


def random_scene(seed: int) -> dict:
    """A TOML-shaped scene; every effect turns up across seeds."""
    rng = random.Random(seed)
    N = small_vector(rng)
    P = [rng.randint(-2, 2) for _ in range(3)]
    lights = []
    for _ in range(rng.randint(1, 3)):
        light: dict = {"I_L": colour(rng)}
        if rng.random() < 0.5:
            light["L"] = small_vector(rng)
        else:
            light["position"] = [p + d for p, d in zip(P, small_vector(rng, 5), strict=True)]
            if rng.random() < 0.6:
                light["attenuation"] = [1, rng.choice([0, 0.1, 0.5]), rng.choice([0, 0.05, 0.25])]
            if rng.random() < 0.5:
                light["spot_direction"] = small_vector(rng)
                light["spot_cutoff"] = rng.choice([15, 30, 45, 60, 90, 180])
                light["spot_exponent"] = rng.choice([0, 1, 2, 5])
        if rng.random() < 0.1:
            light["in_shadow"] = True
        lights.append(light)
    geometry: dict = {"N": N, "P": P}
    if rng.random() < 0.5:
        geometry["eye"] = [p + d for p, d in zip(P, small_vector(rng, 6), strict=True)]
    else:
        geometry["V"] = small_vector(rng)
    return {
        "problem": {
            "title": f"random scene {seed}",
            "model": rng.choice(["phong", "blinn-phong"]),
            "gate_specular": rng.random() < 0.7,
        },
        "ambient": {"I_a": colour(rng)},
        "material": {
            "k_a": colour(rng),
            "k_d": colour(rng),
            "k_s": colour(rng),
            "n": rng.choice([0, 1, 2, 5, 10, 50, 200]),
        },
        "lights": lights,
        "geometry": geometry,
    }


def scenes(count: int, offset: int = 0):
    for seed in range(offset, offset + count):
        data = random_scene(seed)
        problem = problem_from_mapping(data, Where(f"<random {seed}>"))
        yield seed, problem


def effects_seen(problems) -> set[str]:
    seen = set()
    for p in problems:
        seen.add(p.model)
        seen.add("gate off" if not p.gate_specular else "gate on")
        seen.add("n = 0" if p.n == 0 else "n > 0")
        seen.add("several lights" if len(p.lights) > 1 else "one light")
        for light in p.lights:
            seen.add("point" if light.position is not None else "direction")
            if light.attenuation:
                seen.add("attenuation")
            if light.spot_direction is not None:
                seen.add("spotlight")
            if light.in_shadow:
                seen.add("shadow")
    return seen


# The numbers that say why a term is zero or a light is skipped --------------------------------
# "N̂·L̂ = -1 ≤ 0", "R̂·V̂ ≈ -0.6332 ≤ 0", "−L̂·D̂ = 2√5/5 ≈ 0.8944 < cos 20° = cos(π/9) ≈ 0.9397"
REASON = re.compile(
    r"(?P<sym>−L̂·D̂|N̂·L̂|R̂·V̂|N̂·Ĥ) (?P<rel>[=≈] [^<≥≤]+?) (?P<op>[<≥≤]) "
    r"(?:0|cos (?P<deg>[\d.]+)° (?P<cos>[=≈] [^:;]+?))(?=[:;,]|$| so)"
)
ORACLE_KEY = {"N̂·L̂": "N_dot_L", "R̂·V̂": "R_dot_V", "N̂·Ĥ": "N_dot_H", "−L̂·D̂": "spot_cos"}


def reads(relation: str) -> float:
    """The decimal a relation ends in: ``= 2√5/5 ≈ 0.8944`` → 0.8944, ``= 1/2 = 0.5`` → 0.5,
    ``≈ 1 − 5e-17`` → 1 − 5e-17."""
    last = re.split(r"[=≈] ", relation)[-1].strip()
    m = re.fullmatch(r"(-?\d+) ([−+]) (\S+)", last)
    if m:
        k, delta = float(m.group(1)), float(m.group(3))
        return k - delta if m.group(2) == "−" else k + delta
    return float(last)


def truth(problem, light: int, symbol: str):
    """The oracle's value of a light's dot product (−L̂·D̂ from its L̂ and D)."""
    rec = oracle.shade(problem).lights[light]
    if symbol != "−L̂·D̂":
        return rec[ORACLE_KEY[symbol]]
    D = [oracle.mpf(x) for x in problem.lights[light].spot_direction]
    length = oracle.mp.sqrt(sum(x * x for x in D))
    return -sum(a * b for a, b in zip(rec.L_hat, D, strict=True)) / length


def close_to_shown(shown: float, value, digits_shown: int) -> bool:
    """A decimal shown to ``digits_shown`` significant digits reads as ``value``."""
    value = float(value)
    return abs(shown - value) <= 0.51 * 10.0 ** (1 - digits_shown) * max(abs(value), 1e-300)


def assert_reasons_add_up(derivation, problem, label: str) -> list[str]:
    """Each number a note or a skipped step gives as its reason is the oracle's value, to the
    digits shown, and the comparison it states holds for the numbers shown. Returns the
    symbols checked."""
    checked = []
    for step in derivation.steps:
        for text in (*step.notes, step.skipped or ""):
            for m in REASON.finditer(text):
                shown = reads(m["rel"])
                digits = len(re.sub(r"e.*|[^\d]", "", m["rel"].split(" ")[-1]).lstrip("0"))
                want = truth(problem, step.light, m["sym"])
                value = derivation.value(ORACLE_KEY[m["sym"]], step.light)
                if derivation.precision == "exact":  # right in every digit shown
                    ok = close_to_shown(shown, want, max(digits, 1))
                else:  # the step's own number, within its arithmetic's rounding
                    ok = m["rel"].endswith(value.text) and abs(shown - float(want)) <= (
                        (value.error or 0.0) + 1e-12 * max(1.0, abs(float(want))))
                assert ok, f"{label}: {text!r} shows {m['sym']} as {shown}, the oracle: {want}"
                if m["deg"] is None:
                    other = 0.0
                else:
                    other = reads(m["cos"])
                    cosine = math.cos(math.radians(float(m["deg"])))  # |cos| ≤ 1: 4 decimals
                    assert abs(other - cosine) <= 5.1e-5, f"{label}: {text!r}"
                holds = {"≤": shown <= other, "<": shown < other, "≥": shown >= other}[m["op"]]
                assert holds, f"{label}: {text!r} does not hold for the numbers it shows"
                checked.append(m["sym"] + m["op"])
    return checked


def test_every_reason_for_a_zero_shows_its_number():
    """Across the seeded scenes, each kind of zero says why with its number: a light behind
    the surface (N̂·L̂ ≤ 0, in the diffuse note and the gate's skipped specular), an eye outside
    the highlight (R̂·V̂ or N̂·Ĥ ≤ 0), a point outside a spotlight's cone (−L̂·D̂ < cos)."""
    seen: dict[str, int] = {}
    for seed, problem in scenes(120):
        d = derive(shade(problem, "float64"))
        for kind in assert_reasons_add_up(d, problem, f"seed {seed}"):
            seen[kind] = seen.get(kind, 0) + 1
        skipped = [s for s in d.steps if s.skipped and "outside the cone" in s.skipped]
        for s in skipped:  # the light's own steps before it: L̂, −L̂·D̂, f_spot = 0
            keys = [t.key for t in d.steps if t.light == s.light and t.skipped is None]
            assert keys[-3:] == ["L_hat", "spot_cos", "spot"], (seed, keys)
            assert d.value("spot", s.light).decimal == 0.0
    assert seen.get("N̂·L̂≤", 0) >= 20 and seen.get("−L̂·D̂<", 0) >= 5, seen
    assert seen.get("R̂·V̂≤", 0) + seen.get("N̂·Ĥ≤", 0) >= 5, seen


SPOT_OUTSIDE = {
    "problem": {"title": "a spotlight that misses P"},
    "ambient": {"I_a": 0.2},
    "material": {"k_a": 0.5, "k_d": 0.6, "k_s": 0.5, "n": 10},
    "lights": [
        {"I_L": 1, "position": [1, 0, 2], "attenuation": [1, 0.1, 0.25],
         "spot_direction": [0, 0, -1], "spot_cutoff": 20, "spot_exponent": 1},
        {"I_L": 1, "L": [0, 0, -1]},  # behind the surface
        {"I_L": 1, "L": [1, 0, 0.1]},  # lit, the eye outside its highlight: R̂·V̂ < 0
    ],
    "geometry": {"N": [0, 0, 1], "P": [0, 0, 0], "eye": [3, 0, 1]},
}


@pytest.mark.parametrize("precision", ["exact", "float64", "mp:30"])
def test_a_spotlight_that_misses_the_point_shows_the_comparison(precision):
    """P = 0, light at (1, 0, 2) aimed down −z with a 20° cone: −L̂·D̂ = 2/√5 ≈ 0.8944 <
    cos 20° ≈ 0.9397, so f_spot = 0 and light 1 is skipped, saying so with both numbers.
    Light 2 is behind (N̂·L̂ = −1); light 3 lights P but R̂·V̂ = (−10·3 + 1)/(√101·√10) < 0."""
    problem = problem_from_mapping(SPOT_OUTSIDE, Where("<spot outside>"))
    d = derive(shade(problem, precision))
    assert_adds_up(d, precision)
    assert_shown_everywhere(d, precision)
    kinds = assert_reasons_add_up(d, problem, precision)
    assert sorted(kinds) == sorted(["−L̂·D̂<", "−L̂·D̂<", "N̂·L̂≤", "N̂·L̂≤", "R̂·V̂≤"])
    skip = next(s for s in d.steps if s.key == "light")
    assert "−L̂·D̂" in skip.skipped and "< cos 20°" in skip.skipped
    assert "0.8944" in skip.skipped or "0.894427" in skip.skipped
    assert d.value("spot", 0).decimal == 0.0
    assert d.value("spot_cos", 0).decimal == pytest.approx(2 / math.sqrt(5), rel=1e-15)
    specular = next(s for s in d.steps if s.key == "specular" and s.light == 1)
    assert specular.skipped.startswith("N̂·L̂ = -1 ≤ 0")
    for fmt, said in (("text", skip.skipped), ("markdown", skip.skipped),
                      ("latex", r"\textless{} cos 20$^\circ$")):
        out = printer_for(fmt, width=10_000).doprint(Outcomes((d,)))
        assert said in out, fmt


def test_the_distance_and_the_attenuation_are_two_steps():
    """Light at (1, 0, 2) over P = 0: d = ‖L‖ = √5 ≈ 2.236, then
    f_att = 1/(1 + 0.1·√5 + 0.25·5) = 1/(2.25 + √5/10) ≈ 0.4043, each its own step."""
    problem = problem_from_mapping(SPOT_OUTSIDE | {"lights": [
        SPOT_OUTSIDE["lights"][0] | {"spot_cutoff": 60}]}, Where("<attenuation>"))
    for precision in ("exact", "float64"):
        d = derive(shade(problem, precision))
        assert_adds_up(d, precision)
        distance, attenuation = (next(s for s in d.steps if s.key == k)
                                 for k in ("distance", "attenuation"))
        assert distance.formula == "d = ‖L‖" and "d =" not in attenuation.formula
        assert distance.value.decimal == pytest.approx(math.sqrt(5), rel=1e-15)
        assert attenuation.value.decimal == pytest.approx(1 / (2.25 + math.sqrt(5) / 10),
                                                          rel=1e-15)
        assert [a.name for a in attenuation.args] == ["a", "b", "c", "d"]
        assert attenuation.args[3].value == distance.value  # the d it uses is the d shown
    text = printer_for("text", width=10_000).doprint(d)
    assert "d = ‖L‖ = ‖⟨1, 0, 2⟩‖ = 2.23606797749979" in text


def test_random_scenes_cover_every_effect():
    seen = effects_seen(p for _, p in scenes(240))
    assert {
        "phong", "blinn-phong", "gate off", "n = 0", "several lights", "point", "attenuation",
        "spotlight", "shadow",
    } <= seen


@pytest.mark.parametrize("chunk", range(8))
def test_random_scenes_add_up_in_float64(chunk):
    """240 scenes in float64 (8 chunks of 30), every format."""
    for seed, problem in scenes(30, offset=30 * chunk):
        d = derive(shade(problem, "float64"))
        assert_adds_up(d, f"seed {seed}")
        assert_shown_everywhere(d, f"seed {seed}")
        assert_json_light_terms(d, f"seed {seed}")
        assert_reasons_add_up(d, problem, f"seed {seed}")


def test_the_scenes_hold_spotlights_inside_and_outside_their_cone():
    """The 240 scenes put points inside a cone (a spot step is shown and checked) and outside
    it (the plan drops the light, decided exactly, and the derivation says so)."""
    from phongcalc.model.plan import plan_scene

    inside = outside = 0
    for _, problem in scenes(240):
        for light, lp in zip(problem.lights, plan_scene(problem).lights, strict=True):
            if light.spot_direction is None or light.in_shadow or lp.facts is None:
                continue
            inside += lp.facts.inside_cone is True and lp.included
            outside += lp.facts.inside_cone is False and "outside the cone" in (lp.reason or "")
    assert inside >= 10 and outside >= 10


@pytest.mark.parametrize("chunk", range(3))
def test_random_scenes_add_up_exactly(chunk):
    """A share of such scenes in exact arithmetic (sympy), where the steps show exact forms."""
    for seed, problem in scenes(5, offset=1000 + 5 * chunk):
        d = derive(shade(problem, "exact"))
        assert_adds_up(d, f"seed {seed} exact")
        assert_shown_everywhere(d, f"seed {seed} exact")
        assert_reasons_add_up(d, problem, f"seed {seed} exact")


def test_spot_and_attenuation_appear_in_the_terms_they_scale():
    """The README's spotlight scene: f_spot = 1/2 shows in the diffuse and specular steps."""
    data = {
        "problem": {"title": "spot"},
        "ambient": {"I_a": 0},
        "material": {"k_a": 0, "k_d": 0.6, "k_s": 0.5, "n": 1},
        "lights": [
            {
                "I_L": 1,
                "position": [0, 0, 2],
                "attenuation": [1, 0, 0.25],
                "spot_direction": [0, 0, -1],
                "spot_cutoff": 60,
                "spot_exponent": 1,
            }
        ],
        "geometry": {"N": [0, 0, 1], "P": [0, 0, 0], "eye": [0, 0, 5]},
    }
    d = derive(shade(problem_from_mapping(data, Where("<spot>")), "exact"))
    by_key = {s.key: s for s in d.steps}
    # d = 2: f_att = 1/(1 + 0 + 0.25·4) = 1/2; −L̂·D̂ = 1 ≥ cos 60° = 1/2, f_spot = 1.
    assert by_key["attenuation"].value.exact == "1/2"
    assert by_key["spot_cos"].value.exact == "1"
    assert "f_att" in by_key["diffuse"].formula and "f_spot" in by_key["diffuse"].formula
    assert {"f_att", "f_spot"} <= {a.name for a in by_key["diffuse"].args}
    assert {"f_att", "f_spot"} <= {a.name for a in by_key["specular"].args}
    # I_L·k_d·1·(1/2)·1 = 0.3: the step's value is the product of what it shows.
    assert by_key["diffuse"].value.exact == "[3/10, 3/10, 3/10]"
    assert by_key["diffuse"].inputs == "[1, 1, 1] ⊙ [0.6, 0.6, 0.6] · max(0, 1) · 1/2 · 1"


# A triangle's derivations (flat, the Gouraud vertices and interpolation, Phong shading) ------
TRIANGLES = [p for p in PROBLEMS if "[triangle]" in p.read_text(encoding="utf-8")]


@pytest.mark.parametrize("path", TRIANGLES, ids=lambda p: p.stem)
@pytest.mark.parametrize("precision", ["exact", "float64"])
def test_triangle_derivations_add_up(path, precision):
    from phongcalc.explain.triangle import solve_triangle

    answer = solve_triangle(load_problem(path), precision)
    for label, d in answer.derivations():
        assert assert_adds_up(d, f"{path.name}: {label}") >= 2
        assert_shown_everywhere(d, f"{path.name}: {label}")


def test_a_shadowed_light_says_where_its_ray_meets_the_occluder():
    """s08's point facing the light (N̂ = L̂ on the unit sphere) is shadowed: the ray P + t·L̂
    meets the occluder (centre (−0.866, 0.866, 0.866), radius 0.3) at the t the reason gives,
    the nearer root of |P + t·L̂ − C|² = r² (in mpmath here). A point problem that says
    in_shadow says so."""
    from phongcalc.answers.sphere import point_derivation, point_problem

    facing = [-(3 ** -0.5), 3 ** -0.5, 3 ** -0.5]
    problem = point_problem(load_problem("problems/s08-sphere-shadow.toml"), facing, facing,
                            "facing the light")
    d = point_derivation(problem, "float64")
    (skip,) = [s for s in d.steps if s.key == "light"]
    t_shown = float(re.search(r"meets occluder 1 at t = (\S+)$", skip.skipped).group(1))
    mp = oracle.mp
    P = [mp.mpf(x) for x in facing]
    L = [mp.mpf(-1), mp.mpf(1), mp.mpf(1)]
    u = [x / mp.sqrt(3) for x in L]
    C, r = [mp.mpf("-0.866"), mp.mpf("0.866"), mp.mpf("0.866")], mp.mpf("0.3")
    b = sum(ui * (pi - ci) for ui, pi, ci in zip(u, P, C, strict=True))
    c = sum((pi - ci) ** 2 for pi, ci in zip(P, C, strict=True)) - r * r
    roots = sorted([-b - mp.sqrt(b * b - c), -b + mp.sqrt(b * b - c)])
    t = next(x for x in roots if x > 1e-9)
    assert close_to_shown(t_shown, t, 4)
    data = dict(SPOT_OUTSIDE, lights=[{"I_L": 1, "L": [0, 0, 1], "in_shadow": True}])
    d = derive(shade(problem_from_mapping(data, Where("<shadow>")), "float64"))
    (skip,) = [s for s in d.steps if s.key == "light"]
    assert skip.skipped == "light 1 is in shadow (the problem gives in_shadow = true)"


# What the reader sees: the shown inputs give the shown value, to the digits shown -------------
def shown_number(text: str):
    """A shown number or triple as floats: ``0.383``, ``≈ 1 − 5e-17``, ``3√101/505``,
    ``[1/10, 1/10, 1/10]``, ``⟨-√26/26, 0, 5√26/26⟩`` (√ forms through sympy)."""
    text = text.removeprefix("≈ ").strip()
    if text[0] in "[⟨":
        return tuple(shown_number(t) for t in re.split(r", (?![^(]*\))", text[1:-1]))
    m = re.fullmatch(r"(-?\d+) ([−+]) (\S+)", text)
    if m:
        k, delta = float(m.group(1)), float(m.group(3))
        return k - delta if m.group(2) == "−" else k + delta
    if "√" in text or "/" in text or "^" in text:
        import sympy

        code = re.sub(r"(\d)√", r"\1*√", text).replace("√", "sqrt").replace("^", "**")
        code = re.sub(r"sqrt(\d+(?:\.\d+)?)", r"sqrt(\1)", code).replace("·", "*")
        code = code.replace("π", "pi")
        return float(sympy.sympify(code))
    return float(text)


def digits_of(text: str) -> int:
    """The fewest significant digits among the decimals of a shown value (17 for exact forms)."""
    decimals = re.findall(r"(?<![\d/√])-?(\d+\.\d+|\d+)(?:e[+-]?\d+)?(?![\d/√])", text)
    counts = [len(d.replace(".", "").lstrip("0")) for d in decimals if d.strip("0.")]
    return min([17, *counts]) if "≈" in text else 17


def test_the_shown_inputs_give_the_shown_value_to_the_digits_shown():
    """Every step of the spotlight scene and of a scene whose exact forms are too long to show
    (4-digit decimals in their place), read back from the text alone: its formula over the
    numbers as shown gives the value as shown, within the rounding of the digits shown."""
    from test_numbers_shown import wide_scene

    data = wide_scene(digits=20, lights=2)
    for light in data["lights"]:
        light["L"] = [float(x) if isinstance(x, str) else x for x in light["L"]]
    problems = [problem_from_mapping(SPOT_OUTSIDE, Where("<spot>")),
                problem_from_mapping(data, Where("<wide>"))]
    checked = 0
    for problem in problems:
        d = derive(shade(problem, "exact"))
        for step in d.steps:
            if step.skipped is not None or step.key in ("light",):
                continue
            args = {a.name: shown_number(a.value.text) for a in step.args}
            want = recompute(step.key, args)
            if want is None:
                continue
            got = shown_number(step.value.text)
            texts = [a.value.text for a in step.args] + [step.value.text]
            digits = min(digits_of(("≈ " if a.value.rounded else "") + a.value.text)
                         for a in step.args) if step.args else 17
            digits = min(digits, digits_of(("≈ " if step.value.rounded else "")
                                           + step.value.text))
            n = args.get("n", 1.0) if step.key == "spec_factor" else 1.0
            tol = (len(step.args) + 1) * max(1.0, n) * 0.6 * 10.0 ** (1 - digits)
            size = max([1e-300] + [abs(x) for v in args.values()
                                   for x in (v if isinstance(v, tuple) else (v,))])
            for g, w in zip(*(x if isinstance(x, tuple) else (x,) for x in (got, want)),
                            strict=True):
                assert abs(g - w) <= tol * max(abs(w), size if step.key == "I_unclamped"
                                               else abs(w)) + 1e-300, (step.key, texts, want)
            checked += 1
    assert checked >= 20
