"""The model's conventions: the specular gate, 0^0, Blinn-Phong, and scenes without lights."""

import json
import random
from fractions import Fraction

import pytest
import sympy as sp
from typer.testing import CliRunner

import oracle
from phongcalc import derive, shade
from phongcalc.api import solve_problem
from phongcalc.cli import app
from phongcalc.input.toml import Where, problem_from_mapping


def problem(n=2, L=(0.6, 0, -0.8), V=(-0.6, 0, -0.8), gate=True, model="phong", lights=None):
    data = {
        "problem": {"title": "t", "gate_specular": gate, "model": model},
        "ambient": {"I_a": 0.2},
        "material": {"k_a": [0.6, 0.6, 0], "k_d": [0.6, 0.6, 0], "k_s": [0.5, 0.5, 0], "n": n},
        "lights": [{"I_L": 1, "L": list(L)}] if lights is None else lights,
        "geometry": {"N": [0, 0, 1], "V": list(V)},
    }
    return problem_from_mapping(data, Where("t.toml"))


def test_gate_removes_a_highlight_from_the_unlit_side_and_says_it_changes_the_answer():
    # L behind the surface: N̂·L̂ = −0.8; R̂ = 2N̂(N̂·L̂) − L̂ = (−0.6, 0, −0.8) = V̂, so the bare
    # lecture formula gives max(0, R̂·V̂)^n = 1 and I = 0.12 + 0.5 = 0.62 (exact derivation).
    bare = shade(problem(gate=False))
    assert bare.I_unclamped == (sp.Rational(31, 50), sp.Rational(31, 50), 0)
    gated = shade(problem(gate=True))
    assert gated.I_unclamped == (sp.Rational(3, 25), sp.Rational(3, 25), 0)
    steps = derive(gated).steps
    [spec] = [s for s in steps if s.key == "specular"]
    assert "specular gate is on" in spec.skipped and "changes the answer" in spec.skipped
    notes = [n for s in derive(bare).steps for n in s.notes]
    assert any("gate_specular = false" in n for n in notes)


def test_gate_note_is_absent_where_the_choice_changes_nothing():
    # Eye above the surface: R̂·V̂ < 0, so the gate changes nothing and says nothing about it.
    gated = derive(shade(problem(V=(0, 0, 1))))
    [spec] = [s for s in gated.steps if s.key == "specular"]
    assert "changes the answer" not in spec.skipped
    bare = derive(shade(problem(V=(0, 0, 1), gate=False)))
    assert not any("gate_specular" in n for s in bare.steps for n in s.notes)


def test_zero_exponent_takes_zero_to_the_zero_as_one():
    # n = 0, light in front (N̂·L̂ = 0.8), R̂ = (−0.6, 0, 0.8), V̂ = (1, 0, 0): R̂·V̂ = −0.6 ≤ 0,
    # max(0, R̂·V̂)^0 = 0^0 = 1, so the
    # specular term is I_L·k_s = 0.5: I = 0.12 + 0.48 + 0.5 = 1.1.
    p = problem(n=0, L=(0.6, 0, 0.8), V=(1, 0, 0))
    s = shade(p)
    assert s.lights[0].spec_factor == 1
    assert s.I_unclamped == (sp.Rational(11, 10), sp.Rational(11, 10), 0)
    notes = [n for st in derive(s).steps for n in st.notes]
    assert any("0^0 = 1" in n for n in notes)
    assert float(shade(p, "float64").I_unclamped[0]) == 1.1


def test_blinn_phong_half_vector_at_point_p():
    # Point P with Blinn-Phong: Ĥ = (L̂ + V̂)/‖L̂ + V̂‖ = (−1, 0, 1)/√2 = N̂, so N̂·Ĥ = 1 exactly.
    p = problem_from_mapping(
        {
            "problem": {"title": "P", "model": "blinn-phong"},
            "ambient": {"I_a": 0.2},
            "material": {"k_a": [0.6, 0.6, 0], "k_d": [0.6, 0.6, 0], "k_s": [0.5, 0.5, 0],
                         "n": 50},
            "lights": [{"I_L": 1, "L": [-10, 0, 0]}],
            "geometry": {"N": [-2, 0, 2], "V": [0, 0, 10]},
        },
        Where("p.toml"),
    )
    s = shade(p)
    r2 = sp.sqrt(2)
    assert s.lights[0].H_hat == (-1 / r2, 0, 1 / r2)
    assert s.lights[0].spec_dot == 1 and s.lights[0].plan.facts.mirror
    assert sp.simplify(s.I_unclamped[0] - (sp.Rational(31, 50) + 3 * r2 / 10)) == 0


def test_blinn_phong_with_light_opposite_the_eye_is_a_stated_zero():
    for precision in ("exact", "float64", "float16", "mp:30"):
        s = shade(problem(model="blinn-phong", L=(0, 0, -1), V=(0, 0, 1), gate=False), precision)
        assert float(s.arith.to_float(s.lights[0].spec_factor)) == 0.0
    notes = [n for st in derive(s).steps for n in st.notes]
    assert any("Ĥ is undefined" in n for n in notes)


def test_no_lights_is_ambient_only_in_json():
    result = CliRunner().invoke(app, [
        "eval", "--I-a", "0.2", "--k-a", "0.6,0.6,0", "--k-d", "0.6", "--k-s", "0.5", "--n", "50",
        "--N", "0,0,1", "--V", "0,0,1", "-f", "json"])
    assert result.exit_code == 0, result.output
    [obj] = json.loads(result.output)
    assert obj["lights"] == [] and obj["effects"] == ["ambient"]
    assert obj["I"] == [0.12, 0.12, 0.0]
    assert obj["skipped"]["diffuse"] == "the scene has no lights"


# Many lights: the derivation right light by light, and the work linear in the lights ----------
def many_lights(count: int, places: int = 1, n: int = 8) -> dict:
    """A point lit by ``count`` seeded directional lights (decimal strings: the oracle's spec),
    every one in front of the surface. One-decimal directions share few square roots; three
    decimals give nearly every light a root of its own (sums of ``count`` distinct surds)."""
    rng = random.Random(count * 10 + places)
    scale = 10**places
    lights = []
    for _ in range(count):
        L = [rng.randint(-scale + 1, scale - 1), rng.randint(-scale + 1, scale - 1),
             rng.randint(1, scale)]
        lights.append({"I_L": [f"0.00{rng.randint(1, 9)}"] * 3,
                       "L": [str(Fraction(x, scale)) for x in L]})
    return {"I_a": ["0.1"] * 3, "k_a": ["0.5"] * 3, "k_d": ["0.6"] * 3, "k_s": ["0.4"] * 3,
            "n": str(n), "N": ["0", "0", "1"], "V": ["0.3", "-0.2", "1"], "lights": lights}


def many_lights_problem(spec: dict):
    def number(s):
        q = Fraction(s)
        return q.numerator if q.denominator == 1 else float(q)  # 3 decimals: exact in TOML

    data = {
        "problem": {"title": f"{len(spec['lights'])} lights"},
        "ambient": {"I_a": number(spec["I_a"][0])},
        "material": {k: number(spec[k][0]) for k in ("k_a", "k_d", "k_s")}
        | {"n": int(spec["n"])},
        "lights": [{"I_L": number(light["I_L"][0]), "L": [number(x) for x in light["L"]]}
                   for light in spec["lights"]],
        "geometry": {"N": [number(x) for x in spec["N"]], "V": [number(x) for x in spec["V"]]},
    }
    return problem_from_mapping(data, Where("many.toml"))


@pytest.mark.parametrize("count", [25, 100])
@pytest.mark.parametrize("precision", ["exact", "float64"])
def test_a_point_with_many_lights_is_derived_right_light_by_light(count, precision):
    # Every light's N̂·L̂, diffuse term and specular factor, and the sum over all the lights,
    # against the oracle (mpmath at 60 digits): the exact derivation's decimals are the nearest
    # float64 of the exact values (to 1 ulp), float64's within its own rounding.
    spec = many_lights(count)
    truth = oracle.shade(spec)
    d = solve_problem(many_lights_problem(spec), precision)
    assert d.precision == precision and not d.warnings
    # Relative, down to a floor: an exact 0 (R̂ ⟂ V̂) is the oracle's 60-digit residue, 1e-62.
    tol, floor = (2e-16, 1e-30) if precision == "exact" else (1e-13, 1e-3)

    def close(got, want):
        assert abs(got - float(want)) <= tol * max(abs(float(want)), floor), (got, want)

    assert len([s for s in d.steps if s.key == "diffuse"]) == count
    for i, light in enumerate(truth.lights):
        close(d.value("N_dot_L", light=i).decimal, light["N_dot_L"])
        close(d.value("R_dot_V", light=i).decimal, light["R_dot_V"])
        close(d.value("diffuse", light=i).decimal[0], light["diffuse"][0])
        close(d.value("specular", light=i).decimal[0], light["specular"][0])
    close(d.value("I_unclamped").decimal[0], truth.I_unclamped[0])  # the sum over every light


class CountingArith:
    """An arithmetic that counts the engine's calls of each of its operations, passing them on
    to the arithmetic it wraps (a deterministic measure of the engine's work)."""

    def __init__(self, inner):
        self.inner, self.calls = inner, 0

    def __getattr__(self, name):
        attr = getattr(self.inner, name)
        if not callable(attr):
            return attr

        def counted(*args, **kwargs):
            self.calls += 1
            return attr(*args, **kwargs)

        return counted


@pytest.mark.parametrize("precision", ["float64", "float32", "mp:30", "exact"])
def test_the_engine_makes_the_same_calls_for_every_light(precision):
    # The engine's calls of its arithmetic for the same ten lights given once, twice and three
    # times: the second ten add as many calls as the third (a running sum, a search of the
    # lights, a check per pair of lights would add more for the later lights).
    from phongcalc.model.arith import arith_for
    from phongcalc.model.arith.surds import FastExactArith

    block = many_lights(10, places=3, n=1)["lights"]  # the same ten lights again and again

    def calls(count):
        inner = FastExactArith() if precision == "exact" else arith_for(precision)
        ar = CountingArith(inner)
        spec = many_lights(0, n=1) | {"lights": block * (count // 10)}
        shade(many_lights_problem(spec), ar)
        return ar.calls

    c10, c20, c30 = calls(10), calls(20), calls(30)
    assert c30 - c20 == c20 - c10 > 0


def test_exact_sums_of_many_distinct_roots_build_terms_linear_in_the_lights(monkeypatch):
    # Three-decimal directions and n = 1 give each light's diffuse and specular terms square
    # roots of their own, so the sums over L lights have about 2L terms. The terms every Surd
    # is built with are the exact backend's work: a running sum (a copy of the sum so far at
    # each light) builds about L²/2 of them, one pass over the lights about 2L.
    from phongcalc.model import surds as surd_module
    from phongcalc.model.arith.surds import FastExactArith

    built = [0]
    init = surd_module.Surd.__init__

    def counting_init(self, terms):
        built[0] += len(terms)
        init(self, terms)

    monkeypatch.setattr(surd_module.Surd, "__init__", counting_init)

    def terms_built(count):
        built[0] = 0
        s = shade(many_lights_problem(many_lights(count, places=3, n=1)), FastExactArith())
        assert len(s.diffuse[0].terms) > count // 2  # roots of their own: no cancelling
        return built[0]

    t40, t80, t160 = terms_built(40), terms_built(80), terms_built(160)
    assert t160 - t80 <= 2.2 * (t80 - t40)  # linear: 2; a running sum: 4


def test_the_exact_budget_counts_cpu_time_not_waiting():
    # A block that waits (sleeps) 0.3 s spends no CPU time: a 0.1 s budget does not end it;
    # a block that computes is ended by the same budget (BudgetExceeded, CPU or the wall-time
    # backstop of 4 budgets, whichever a busy machine reaches first).
    import time

    from phongcalc.model.engine import BudgetExceeded, time_budget

    with time_budget(0.1):
        time.sleep(0.3)
    with pytest.raises(BudgetExceeded), time_budget(0.1):
        end = time.monotonic() + 30
        while time.monotonic() < end:
            sum(range(1000))
