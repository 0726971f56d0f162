"""The seeded random and known-hard problem files that tests/test_reference*.py check phongcalc
against, and how they are compared with the reference (``tests/oracle.py``).

:data:`SPECS`: 30 seeded random problems (every kind of light, both models, the gate on and off,
n from 0 to 500, grazing, back-lit and mirror cases) and the known-hard :data:`EDGES`, as plain
dicts of exact decimals; :func:`toml_of` writes one as a problem file, :func:`write_files` all of
them. :func:`differences` lists every key of the JSON contract that leaves the reference by more
than the error model of :func:`tolerance`. Not a test module: the helpers the three share.
"""

from __future__ import annotations

import json
import random
from decimal import Decimal
from decimal import localcontext as decimal_context
from fractions import Fraction
from pathlib import Path

from typer.testing import CliRunner

import oracle
from oracle import exact_dot, mp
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


def write_files(folder: Path) -> list[Path]:
    """Every spec of :data:`SPECS` as ``caseNN.toml`` in ``folder``."""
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
