"""phongcalc's numbers against an independent reference: the model written out in mpmath.

The reference (:func:`reference`) is the suite's one independent reference, ``tests/oracle.py``:
the lecture's formula evaluated in 60-digit mpmath straight from the problem's decimals, with
README's conventions and nothing of phongcalc's code:

    I = I_a·k_a + Σ_L [ I_L·k_d·max(0, N̂·L̂) + I_L·k_s·max(0, R̂·V̂)^n ],  R̂ = 2N̂(N̂·L̂) − L̂

L toward the light, V toward the eye; the specular gate (no specular where N̂·L̂ ≤ 0) unless
``gate_specular = false``; 0^0 = 1; Blinn-Phong Ĥ = normalize(L̂ + V̂), N̂·Ĥ = 0 where L̂ = −V̂;
point lights L = position − P, attenuation 1/(a + b·d + c·d²); OpenGL spotlights
max(0, −L̂·D̂)^e inside −L̂·D̂ ≥ cos(cutoff), else 0, and 1 for a cutoff of 180 (no spotlight,
OpenGL 2.1 §2.14.1); a light in shadow adds nothing. The three.js row of ``compare`` has its own
formula here (:func:`threejs_reference`), built on the oracle's vectors.

Three groups, as the house style asks: seeded random problem files (every kind of light, both
models, the gate on and off, n from 0 to 500, grazing, back-lit and mirror cases) solved through
the CLI and the library in every precision; the sphere and sweep problems against a brute force
of the reference over the same pixels and samples; ``compare`` and ``check`` against the
formulas and verdicts stated in README.
"""

from __future__ import annotations

import json
import random
from decimal import Decimal
from decimal import localcontext as decimal_context
from fractions import Fraction
from pathlib import Path

import pytest
from typer.testing import CliRunner

import oracle
from oracle import EXACT_COS_SQUARED, dot, exact_dot, mp, mpf, power, unit
from phongcalc.cli import app

runner = CliRunner()
DIGITS = oracle.DIGITS
vec = oracle.mp_vector


# The reference: tests/oracle.py ------------------------------------------------------------------
def reference(spec: dict) -> oracle.Values:
    """The model at one point (:func:`oracle.shade`), from a problem given as a plain dict of exact
    decimals: I_a, k_a, k_d, k_s (colours), n, model, gate, N, and V or (P, eye), and ``lights``
    (each I_L, L or position, optional attenuation, spot_direction, spot_cutoff, spot_exponent,
    in_shadow). Every quantity of the JSON contract, raw dot products before max(0, ·)."""
    return oracle.shade(spec, DIGITS)


def exact_V(spec):
    if spec.get("V") is not None:
        return [Fraction(x) for x in spec["V"]]
    return [Fraction(e) - Fraction(p) for e, p in zip(spec["eye"], spec["P"], strict=True)]


def exact_L(spec, light):
    if light.get("L") is not None:
        return [Fraction(x) for x in light["L"]]
    return [Fraction(q) - Fraction(p) for q, p in zip(light["position"], spec["P"], strict=True)]


# Seeded random problem files --------------------------------------------------------------------
def decimal(rng: random.Random, low: float, high: float) -> str:
    """A random decimal with 1 to 3 digits after the point in [low, high]."""
    digits = rng.randint(1, 3)
    scale = 10**digits
    k = rng.randint(round(low * scale), round(high * scale))
    text = f"{k / scale:.{digits}f}"
    return "0.0" if float(text) == 0 else text


def colour(rng, high=1.0):
    if rng.random() < 0.25:
        return [decimal(rng, 0, high)] * 3
    return [decimal(rng, 0, high) if rng.random() < 0.85 else "0" for _ in range(3)]


def vector(rng, size=5.0):
    while True:
        v = [decimal(rng, -size, size) for _ in range(3)]
        if any(Fraction(x) for x in v):
            return v


def fmt(x) -> str:
    """An exact Fraction as a decimal string (its denominator divides a power of 10 here)."""
    x = Fraction(x)
    with decimal_context(prec=80):
        text = format(Decimal(x.numerator) / Decimal(x.denominator), "f")
    assert Fraction(text) == x, x
    return text


def perpendicular(rng, N):
    """An exact vector perpendicular to N: N × a random vector (grazing light)."""
    a, b = [Fraction(x) for x in N], [Fraction(x) for x in vector(rng)]
    c = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
    return [fmt(x) for x in c] if any(c) else perpendicular(rng, N)


def mirror_of(N, L):
    """r = 2(N·L)N − (N·N)L: the exact mirror direction of L about N (R̂ = r̂)."""
    N, L = [Fraction(x) for x in N], [Fraction(x) for x in L]
    nl, nn = exact_dot(N, L), exact_dot(N, N)
    return [fmt(2 * nl * N[i] - nn * L[i]) for i in range(3)]


def random_spec(rng: random.Random, case: int) -> dict:
    """One problem: every kind of light, both models, gate on/off, n in [0, 500]."""
    pointwise = rng.random() < 0.6  # P and eye given, so point lights are possible
    N = vector(rng)
    spec = {
        "title": f"random case {case}",
        "model": rng.choice(["phong", "blinn-phong"]),
        "gate": rng.random() < 0.7,
        "I_a": colour(rng),
        "k_a": colour(rng),
        "k_d": colour(rng),
        "k_s": colour(rng),
        "n": rng.choice(["0", "1", "2", str(rng.randint(0, 500)), decimal(rng, 0, 40)]),
        "N": N,
    }
    if pointwise:
        spec["P"], spec["eye"] = vector(rng), vector(rng)
        V = [fmt(Fraction(e) - Fraction(p)) for e, p in zip(spec["eye"], spec["P"], strict=True)]
        if not any(Fraction(x) for x in V):
            spec["eye"] = [fmt(Fraction(spec["P"][0]) + 1), *spec["P"][1:]]
    else:
        spec["V"] = vector(rng)
    lights = []
    for _ in range(rng.randint(0, 3)):
        light = {"I_L": colour(rng, 2.0)}
        kind = rng.choice(
            ["directional", "point", "attenuated", "spot", "grazing", "backlit", "mirror", "shadow"]
        )
        if kind in ("point", "attenuated") and pointwise or kind == "spot" and pointwise:
            light["position"] = vector(rng, 9)
            if light["position"] == spec["P"]:
                light["position"] = [fmt(Fraction(spec["P"][0]) + 2), *spec["P"][1:]]
        elif kind == "grazing":
            light["L"] = perpendicular(rng, N)
        elif kind == "backlit":
            light["L"] = [
                fmt(-Fraction(x) + Fraction(d) / 10) for x, d in zip(N, vector(rng, 1), strict=True)
            ]
            if not any(Fraction(x) for x in light["L"]):
                light["L"] = [fmt(-Fraction(x)) for x in N]
        else:
            light["L"] = vector(rng)
        if kind == "attenuated" and "position" in light:
            light["attenuation"] = [decimal(rng, 0, 2) for _ in range(3)]
            if not any(Fraction(x) for x in light["attenuation"]):
                light["attenuation"][0] = "1"
        if kind == "spot":
            L = exact_L(spec, light)
            # Aim the cone near −L so that some points are inside, some outside.
            light["spot_direction"] = [
                fmt(-x + Fraction(d)) for x, d in zip(L, vector(rng, 2), strict=True)
            ]
            if not any(Fraction(x) for x in light["spot_direction"]):
                light["spot_direction"] = [fmt(-x) for x in L]
            light["spot_cutoff"] = rng.choice(["180", str(rng.randint(0, 90)), decimal(rng, 5, 60)])
            light["spot_exponent"] = rng.choice(["0", "1", decimal(rng, 0, 20)])
        if kind == "shadow":
            light["in_shadow"] = True
        if kind == "mirror" and not pointwise:
            spec["V"] = mirror_of(N, light["L"])  # R̂ = V̂ exactly (or, if behind, R̂ = V̂ too)
            if not any(Fraction(x) for x in spec["V"]):
                spec["V"] = vector(rng)
        if kind == "mirror" and spec["model"] == "blinn-phong" and not pointwise:
            spec["V"] = [fmt(-Fraction(x) * 2) for x in light["L"]]  # L̂ = −V̂: Ĥ undefined
        lights.append(light)
    spec["lights"] = lights
    return spec


def toml_of(spec: dict) -> str:
    def arr(v):
        return "[" + ", ".join(v) + "]"

    lines = [
        "[problem]",
        f'title = "{spec["title"]}"',
        f'model = "{spec["model"]}"',
        f"gate_specular = {'true' if spec['gate'] else 'false'}",
        "[ambient]",
        f"I_a = {arr(spec['I_a'])}",
        "[material]",
        *(f"{k} = {arr(spec[k])}" for k in ("k_a", "k_d", "k_s")),
        f"n = {spec['n']}",
    ]
    for light in spec["lights"]:
        lines.append("[[lights]]")
        for key, value in light.items():
            if isinstance(value, bool):
                lines.append(f"{key} = {'true' if value else 'false'}")
            elif isinstance(value, list):
                lines.append(f"{key} = {arr(value)}")
            else:
                lines.append(f"{key} = {value}")
    lines += ["[geometry]", f"N = {arr(spec['N'])}"]
    for key in ("V", "P", "eye"):
        if spec.get(key) is not None:
            lines.append(f"{key} = {arr(spec[key])}")
    return "\n".join(lines) + "\n"


def edge(title: str, **changes) -> dict:
    """A known-hard case: a unit scene (N = V = +z, one white light) with the changes given."""
    base = {
        "title": title,
        "model": "phong",
        "gate": True,
        "I_a": ["0.2"] * 3,
        "k_a": ["0.6"] * 3,
        "k_d": ["0.6"] * 3,
        "k_s": ["0.5"] * 3,
        "n": "10",
        "N": ["0", "0", "1"],
        "V": ["0", "0", "1"],
        "lights": [],
    }
    spec = {**base, **changes}
    if "P" in spec:
        del spec["V"]
    return spec


def light(L=None, position=None, **keys) -> dict:
    where = {"L": L} if L is not None else {"position": position}
    return {"I_L": ["1"] * 3, **where, **keys}


P0, EYE = ["0", "0", "0"], ["0", "0", "3"]
EDGES = [
    # Spot cones whose boundary the exact decimals meet: inside, since −L̂·D̂ ≥ cos(cutoff).
    edge(
        "spot 90, D ⟂ L",
        lights=[
            light(
                ["0", "0", "1"], spot_direction=["1", "0", "0"], spot_cutoff="90", spot_exponent="0"
            )
        ],
    ),
    edge(
        "spot 0, D = −L",
        lights=[
            light(
                ["0.3", "0.1", "0.7"],
                spot_cutoff="0",
                spot_direction=["-0.9", "-0.3", "-2.1"],
                spot_exponent="3",
            )
        ],
    ),
    edge(
        "spot 45 on the boundary",
        P=P0,
        eye=EYE,
        lights=[
            light(
                position=["0", "0", "2"],
                spot_direction=["1", "0", "-1"],
                spot_cutoff="45",
                spot_exponent="2",
            )
        ],
    ),
    edge(
        "spot 30 outside",
        lights=[light(["0", "0", "1"], spot_direction=["0", "0", "1"], spot_cutoff="30")],
    ),
    edge(
        "spot 180",
        lights=[
            light(
                ["0", "0", "1"],
                spot_direction=["0", "0", "1"],
                spot_cutoff="180",
                spot_exponent="1",
            )
        ],
    ),
    # 0^0 = 1 and the gate.
    edge("n = 0, back-lit, gate off", n="0", gate=False, lights=[light(["0.3", "0.1", "-0.7"])]),
    edge("n = 0, back-lit, gate on", n="0", lights=[light(["0.3", "0.1", "-0.7"])]),
    edge("n = 0, grazing, gate off", n="0", gate=False, lights=[light(["1", "0", "0"])]),
    edge(
        "n = 0.5, R̂·V̂ < 0, gate off",
        n="0.5",
        gate=False,
        V=["1", "0", "-1"],
        lights=[light(["1", "0", "0.2"])],
    ),
    edge(
        "grazing, gate off, highlight",
        n="2",
        gate=False,
        V=["-1", "0", "0.001"],
        lights=[light(["1", "0", "0"])],
    ),
    # Blinn-Phong where L̂ = −V̂: Ĥ undefined, N̂·Ĥ = 0.
    edge(
        "Blinn-Phong, L̂ = −V̂, n = 0",
        model="blinn-phong",
        n="0",
        gate=False,
        V=["0", "0.6", "-0.8"],
        lights=[light(["0", "-0.3", "0.4"])],
    ),
    edge(
        "Blinn-Phong, L̂ = −V̂, n = 3",
        model="blinn-phong",
        n="3",
        gate=False,
        V=["0", "0.6", "-0.8"],
        lights=[light(["0", "-0.3", "0.4"])],
    ),
    # The mirror direction and large exponents.
    edge("mirror, n = 500", n="500", V=["0.6", "0", "0.8"], lights=[light(["-0.6", "0", "0.8"])]),
    edge(
        "near the mirror, n = 499.999",
        n="499.999",
        V=["0.6", "0", "0.8"],
        lights=[light(["-0.6", "0.001", "0.8"])],
    ),
    # Attenuation, shadow, coefficients above 1.
    edge(
        "attenuation c only",
        P=["0.1", "0.2", "0.3"],
        eye=["0", "0", "5"],
        lights=[light(position=["1", "2", "3"], attenuation=["0", "0", "0.5"])],
    ),
    edge(
        "one light in shadow, gate off",
        gate=False,
        lights=[light(["0.3", "0.1", "-0.7"], in_shadow=True), light(["0.3", "0.1", "0.7"])],
    ),
    edge(
        "k and I above 1",
        k_d=["1.5"] * 3,
        I_a=["2"] * 3,
        lights=[{"I_L": ["2"] * 3, "L": ["0.3", "0.1", "0.7"]}],
    ),
]
SEED, RANDOM_CASES = 2026, 30
SPECS = [random_spec(random.Random(SEED * 1000 + k), k) for k in range(RANDOM_CASES)] + EDGES
CASES = len(SPECS)


# Comparing --------------------------------------------------------------------------------------
POINT_KEYS = ("N_hat", "V_hat", "ambient", "diffuse", "specular", "I_unclamped", "I")
LIGHT_VALUES = (
    "L_hat",
    "N_dot_L",
    "attenuation",
    "spot",
    "R_hat",
    "R_dot_V",
    "H_hat",
    "N_dot_H",
    "spec_factor",
    "diffuse",
    "specular",
)
CONTRIBUTIONS = ("diffuse", "specular")  # a null here is a zero contribution
EPS = {
    "exact": 1e-15,
    "mp:30": 1e-30,
    "float64": 2.0**-52,
    "float32": 2.0**-23,
    "float16": 2.0**-10,
}


def flat(value):
    if value is None:
        return None
    if hasattr(value, "shape") and value.shape:  # a numpy array from the library
        value = list(value.reshape(-1))
    return [float(x) for x in value] if isinstance(value, list | tuple) else [float(value)]


def tolerance(precision: str, spec: dict, key: str) -> float:
    """The error model: a few units of roundoff per operation, times n where ^n amplifies it.

    The exact mode's decimals are float64 roundings of exact values (1e-12 asked for).
    """
    if precision == "exact":
        return 1e-12
    n = float(Fraction(spec["n"]))
    amplify = 1 + n if key in ("spec_factor", "specular", "diffuse", "I_unclamped", "I") else 1
    exponents = [float(Fraction(lt.get("spot_exponent", 0))) for lt in spec["lights"]]
    amplify += max(exponents, default=0)
    # JSON carries float64 decimals, and sums the lights' terms in float64.
    return 16 * max(EPS[precision], 2.0**-52) * amplify


def differences(spec: dict, got: dict, precision: str) -> list[str]:
    """Every key of the JSON contract that leaves the reference by more than the error model."""
    ref = reference(spec)
    found = []

    def compare(place: str, key: str, mine, theirs, contribution: bool):
        want = flat(mine)
        have = flat(theirs)
        if have is None:
            if contribution:
                have = [0.0] * len(want)
            else:
                return  # not needed by the plan (checked through the contributions)
        if want is None:
            if any(abs(x) > 1e-12 for x in have):
                found.append(f"{place}{key}: phongcalc {have}, reference has none")
            return
        scale = [max(1.0, abs(w)) for w in want]
        tol = tolerance(precision, spec, key)
        if len(want) != len(have) or any(
            abs(w - h) > tol * s for w, h, s in zip(want, have, scale, strict=False)
        ):
            found.append(f"{place}{key} [{precision}]: phongcalc {have}, reference {want}")

    for key in POINT_KEYS:
        compare("", key, ref[key], got.get(key), key in ("ambient", *CONTRIBUTIONS))
    entries = {entry["index"]: entry for entry in got["lights"]}
    for i, mine in enumerate(ref["lights"]):
        entry = entries.get(i, {})
        for key in LIGHT_VALUES:
            if key not in mine:
                if entry.get(key) is not None:
                    found.append(f"lights[{i}].{key}: unexpected {entry[key]}")
                continue
            compare(f"lights[{i}].", key, mine[key], entry.get(key), key in CONTRIBUTIONS)
    return found


def exact_differences(spec: dict, got: dict) -> list[str]:
    """The sympy strings under ``exact`` parse and equal the reference to 30 digits."""
    import sympy

    ref, found = reference(spec), []

    def check(place, key, code, mine):
        codes = code if isinstance(code, list) else [code]
        values = mine if isinstance(mine, list) else [mine]
        if mine is None:
            values = [0] * len(codes)
        for c, (text, want) in enumerate(zip(codes, values, strict=True)):
            value = sympy.sympify(text).evalf(40)
            with mp.workdps(DIGITS):
                tol = mp.mpf(10) ** -30 * max(1, abs(want))
                if not value.is_real or abs(mp.mpf(str(value)) - want) > tol:
                    found.append(f"exact {place}{key}[{c}]: {text} = {value}, reference {want}")

    for key, code in got.get("exact", {}).items():
        check("", key, code, ref[key])
    for entry in got["lights"]:
        for key, code in entry.get("exact", {}).items():
            check(f"lights[{entry['index']}].", key, code, ref["lights"][entry["index"]].get(key))
    return found


@pytest.fixture(autouse=True)
def patient_exact_budget(monkeypatch):
    """The exact budget is wall time (8 s): on a loaded machine a slower random file here
    (≤ 3 s idle) could cross it and come back certified, which these tests would read as a
    wrong precision. They get 120 s; elsewhere (fuzz: any input) the budget stays 8 s."""
    from phongcalc.model import engine

    monkeypatch.setattr(engine, "EXACT_BUDGET", 120.0)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("reference")
    paths = []
    for k, spec in enumerate(SPECS):
        path = folder / f"case{k:02d}.toml"
        path.write_text(toml_of(spec))
        paths.append(path)
    return paths


def solve_json(paths, precision: str) -> list[dict]:
    result = runner.invoke(
        app, ["solve", *map(str, paths), "--format", "json", "--precision", precision]
    )
    assert "Traceback" not in result.output
    assert "NaN" not in result.output
    return json.loads(result.stdout)


def integer_exponents(spec: dict) -> bool:
    exponents = [spec["n"], *(lt.get("spot_exponent", "0") for lt in spec["lights"])]
    return all(Fraction(e).denominator == 1 for e in exponents)


def agreement(paths, specs, objects, precision: str) -> list[str]:
    """What in the JSON of ``paths`` differs from the reference of ``specs``."""
    assert len(objects) == len(specs)
    found = []
    for path, spec, obj in zip(paths, specs, objects, strict=True):
        assert "error" not in obj, obj
        assert obj["precision"] == precision and obj["model"] == spec["model"]
        assert obj["title"] == spec["title"] and obj["file"] == str(path)
        found += [f"{obj['file']}: {d}" for d in differences(spec, obj, precision)]
    return found


# Group 1: seeded random and known-hard problem files, through the CLI and the library ----------
@pytest.mark.parametrize("precision", ["mp:30", "float64", "float32", "float16"])
def test_solve_json_agrees_with_the_reference(files, precision):
    found = agreement(files, SPECS, solve_json(files, precision), precision)
    assert not found, "\n".join(found)


EXACT_SHARES = 4  # sympy is slow: the files in shares, which the test workers run side by side


@pytest.mark.parametrize("share", range(EXACT_SHARES))
def test_exact_json_agrees_with_the_reference_and_its_strings_parse(files, share):
    """Exact: the decimals agree, and every string under ``exact`` (top level and per light)
    is sympy syntax for the value (non-integer exponents: a regression case below)."""
    chosen = range(share, CASES, EXACT_SHARES)
    paths, specs = [files[k] for k in chosen], [SPECS[k] for k in chosen]
    objects = solve_json(paths, "exact")
    found = agreement(paths, specs, objects, "exact")
    for spec, obj in zip(specs, objects, strict=True):
        if integer_exponents(spec):
            assert obj["exact"].keys() >= {"I_unclamped", "I", "N_hat"}
            found += [f"{obj['file']}: {d}" for d in exact_differences(spec, obj)]
    assert not found, "\n".join(found)


def test_exact_strings_of_non_integer_exponents_parse(tmp_path):
    """Regression: n = 0.5001 at R̂·V̂ = √2/2 is kept unexpanded by the exact arithmetic and
    must print as (sqrt(2)/2)**(5001/10000) ≈ 0.841, not (sqrt(2)/2)**5001/10000 ≈ 0."""
    spec = {
        "title": "non-integer n",
        "model": "phong",
        "gate": True,
        "I_a": ["0.2"] * 3,
        "k_a": ["0.6"] * 3,
        "k_d": ["0.6"] * 3,
        "k_s": ["0.5"] * 3,
        "n": "0.5001",
        "N": ["0", "0", "1"],
        "V": ["0", "0", "1"],
        "lights": [{"I_L": ["1"] * 3, "L": ["1", "0", "1"]}],
    }
    path = tmp_path / "n05001.toml"
    path.write_text(toml_of(spec))
    [obj] = solve_json([path], "exact")
    assert exact_differences(spec, obj) == []


def test_library_shade_agrees_with_the_reference():
    """engine.shade (one point, exact facts) in float64, against the reference."""
    import tomllib

    from phongcalc.api import load
    from phongcalc.model.engine import shade

    found = []
    for k, spec in enumerate(SPECS):
        problem = load(tomllib.loads(toml_of(spec)))
        s = shade(problem, "float64")
        ref = reference(spec)
        for key in ("ambient", "I_unclamped", "I"):
            got = s.arith.to_float(getattr(s, key))
            tol = tolerance("float64", spec, key)
            for w, h in zip(flat(ref[key]), flat(got), strict=True):
                if abs(w - h) > tol * max(1, abs(w)):
                    found.append(f"case {k} {key}: shade {h}, reference {w}")
    assert not found, "\n".join(found)


def on_a_boundary(spec, light) -> bool:
    """A grazing light, or a cone whose cutoff the decimals can meet exactly: the batch path
    decides these on rounded values (float cos(90°) is 6e-17), the point path on exact facts."""
    cutoff = light.get("spot_cutoff")
    exact_cone = cutoff is not None and Fraction(cutoff) in EXACT_COS_SQUARED
    return exact_cone or exact_dot(spec["N"], exact_L(spec, light)) == 0


def test_batch_path_agrees_with_the_reference():
    """engine.shade_points on each problem's point (no exact facts: the guards are decided on
    computed values, so lights on a boundary are left out here)."""
    import tomllib

    import numpy as np

    from phongcalc.api import load
    from phongcalc.model.engine import shade_points

    found = []
    for k, spec in enumerate(SPECS):
        if any(on_a_boundary(spec, lt) for lt in spec["lights"]):
            continue
        problem = load(tomllib.loads(toml_of(spec)))
        Ls = [np.array([[float(x) for x in problem.light_vector(lt)]]) for lt in problem.lights]
        distances = [np.array([np.linalg.norm(L)]) for L in Ls]
        lit = [np.array([not lt.in_shadow]) for lt in problem.lights]
        s = shade_points(
            problem,
            "float64",
            np.array([[float(x) for x in problem.N]]),
            np.array([[float(x) for x in problem.V]]),
            Ls,
            distances,
            lit,
        )
        ref = reference(spec)
        got = np.asarray(s.I_unclamped, dtype=float).reshape(-1)[:3]
        tol = tolerance("float64", spec, "I_unclamped")
        for w, h in zip(flat(ref["I_unclamped"]), got, strict=True):
            if abs(w - h) > tol * max(1, abs(w)):
                found.append(f"case {k} I_unclamped: shade_points {h}, reference {w}")
    assert not found, "\n".join(found)


# Group 2: the pictures, by brute force -----------------------------------------------------------
SPHERES = sorted(Path(__file__).resolve().parents[1].glob("problems/s0*.toml"))


def sphere_brute_force(data: dict):
    """Every pixel of a sphere problem (orthographic along −V = −z), shaded by the formula.

    Pixel centres x = (col + 0.5)/size·2 − 1, y = 1 − (row + 0.5)/size·2 on [−r, r]² around the
    centre (README, Spheres); each pixel shows the nearest of the sphere and the occluders; a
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
    col, row = np.meshgrid(np.arange(size), np.arange(size))
    x = C[0] + r * ((col + 0.5) / size * 2 - 1)
    y = C[1] + r * (1 - (row + 0.5) / size * 2)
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


def spot_file(tmp_path, cutoff):
    path = tmp_path / "spot.toml"
    path.write_text(f"""
[problem]
title = "spot"
[ambient]
I_a = 0.2
[material]
k_a = 0.5
k_d = 0.6
k_s = 0.7
n = 10
[[lights]]
I_L = 1
position = [3, 0, 4]
spot_direction = [0, 0, 1]
spot_cutoff = {cutoff}
spot_exponent = 2
[geometry]
P = [0, 0, 0]
N = [0, 0, 1]
eye = [0, 1, 3]
""")
    return path


def test_spot_cutoff_180_is_no_spotlight(tmp_path):
    """OpenGL 2.1 §2.14.1: spot = 1 when the cutoff is 180, whatever exponent and direction.
    The truth: the lecture's formula with no spot factor (phongcalc gave 0.1)."""
    from phongcalc.answers.compare import compare
    from phongcalc.gpu.shader import shader_program
    from phongcalc.input.toml import load_problem

    path = spot_file(tmp_path, 180)
    truth = float(oracle.shade(path).I_unclamped[0])
    no_spot = oracle.shade(dict(
        I_a=["0.2"] * 3, k_a=["0.5"] * 3, k_d=["0.6"] * 3, k_s=["0.7"] * 3, n="10",
        N=["0", "0", "1"], P=["0", "0", "0"], eye=["0", "1", "3"],
        lights=[{"I_L": ["1"] * 3, "position": ["3", "0", "4"]}]))
    assert truth == float(no_spot.I_unclamped[0])  # the oracle's rule, stated again
    for precision in ("exact", "float64", "mp:30"):
        [obj] = solve_json([path], precision)
        assert obj["I"][0] == pytest.approx(truth, rel=1e-15)
    # The compare table's lecture row and the GLSL both follow the rule.
    rows = compare(load_problem(path))
    assert rows[0].I_unclamped[0] == pytest.approx(truth, rel=1e-15)
    code = shader_program(load_problem(path)).fragment
    assert "spot_cos_cutoff1 == -1.0 ? 1.0" in code
    # A real cone (90°, the widest): the point, at −L̂·D̂ = −4/5, is outside it: ambient only.
    [obj] = solve_json([spot_file(tmp_path, 90)], "exact")
    assert obj["I"][0] == pytest.approx(0.1, rel=1e-15)
    assert float(oracle.shade(spot_file(tmp_path, 90)).I_unclamped[0]) == pytest.approx(0.1)
