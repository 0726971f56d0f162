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
from pathlib import Path

import pytest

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
    raise AssertionError(f"no formula for step {key!r}")


def close(got, want, n: float = 1.0) -> bool:
    got = got if isinstance(got, (tuple, list)) else (got,)
    want = want if isinstance(want, (tuple, list)) else (want,)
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
    d = derive(shade(load_problem(path), precision))
    assert assert_adds_up(d, path.name) >= 3
    assert_shown_everywhere(d, path.name)
    assert_json_light_terms(d, path.name)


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
