"""Variants of a problem: the same question with other, pleasant numbers, one per student.

A variant keeps what the question is about and changes only its numbers: small integers for
vectors, one decimal for coefficients; the same channels absorbed, the same lights in front of
or behind the surface, the highlight visible or not as before (the exact facts of
:mod:`phongcalc.model.plan` must agree), the mirror direction kept where the original looks along
it. What a student writes (the answer at the problem's rounding, and every step the sheet asks
for) differs from every earlier variant's and from the original's wherever the facts allow: a
clamped answer is varied so that some channels clamp and others not (a grey one so that most
do not clamp), and the sheet asks for the sum before the clamp too. A question whose point fixes
the answer (a blue light on a yellow surface is black) varies which colours it asks about, and
its sheet says why every variant has that answer. Sphere and sweep problems keep their geometry
and vary their colours, coefficients and exponent.

Each variant is written as a problem file with its ``[expected]`` answer key, loaded back and
solved exactly; beside it a question sheet without the answer (Markdown and LaTeX), the worked
solution (Markdown), and for the class one answer key (CSV and JSON) that ``phongcalc check
KEY --answers class.csv`` grades against. Variant k depends only on the problem, the seed and k
(not on how many are written), so the same seed gives the same files.
"""

from __future__ import annotations

import random
import re
import tomllib
from dataclasses import dataclass, replace
from decimal import ROUND_HALF_UP, Decimal
from fractions import Fraction
from functools import lru_cache
from math import gcd
from pathlib import Path

from phongcalc.errors import ProblemError
from phongcalc.model.plan import mirror_direction, plan_scene
from phongcalc.problem import Problem, dot

ATTEMPTS = 20000
VALID = 400  # candidates with the right facts looked at before settling for a repeated answer
LARGEST = 9  # no vector component beyond ±9 (a mirror direction can grow large)
SHININESS = (2, 4, 5, 8, 10, 16, 20, 25, 32, 40, 50, 64, 80, 100, 128)
ONE_DECIMAL = tuple(Fraction(k, 10) for k in range(1, 10))


# Pleasant numbers ---------------------------------------------------------------------------------
def small_vector(rng: random.Random, bound: int = 4) -> tuple[Fraction, ...]:
    """Integer components in [−bound, bound], not all zero."""
    while True:
        v = tuple(Fraction(rng.randint(-bound, bound)) for _ in range(3))
        if any(v):
            return v


def reduced(v) -> tuple[Fraction, ...]:
    """An integer vector divided by the gcd of its components."""
    g = 0
    for x in v:
        g = gcd(g, int(x))
    return tuple(Fraction(int(x) // g) for x in v) if g > 1 else tuple(v)


def mirror_of(N, L) -> tuple[Fraction, ...]:
    """An integer vector along R̂ = 2N̂(N̂·L̂) − L̂ (plan's exact r, divided by its common factor).

    Integer vectors (a variant's) are reflected in ints: the same r, without Fractions."""
    if all(x.denominator == 1 for x in (*N, *L)):
        n, m = [int(x) for x in N], [int(x) for x in L]
        NL, NN = sum(a * b for a, b in zip(n, m)), sum(a * a for a in n)  # noqa: B905
        return reduced(tuple(Fraction(2 * NL * a - NN * b) for a, b in zip(n, m)))  # noqa: B905
    return reduced(mirror_direction(N, L))


def pleasant_colour(rng: random.Random, c, choices) -> tuple[Fraction, ...]:
    """A colour like ``c``: zero channels stay zero; a grey stays grey (white light stays white).

    A coloured one (some channel zero, as the lecture's yellow [0.6, 0.6, 0]) gets a number per
    lit channel, so that its channels can differ in the answer: one clamped, another not.
    """
    lit = [x for x in c if x != 0]
    if not lit:
        return tuple(c)
    if len(lit) == 3 and all(x == lit[0] for x in lit):
        x = rng.choice(choices)
        return (x, x, x)
    return tuple(rng.choice(choices) if y != 0 else Fraction(0) for y in c)


@lru_cache(maxsize=64)
def light_choices(c) -> tuple[Fraction, ...]:
    top = max(c)
    scale = max(1, int(-(-top // 1)))  # ⌈max I_L⌉: a light brighter than 1 stays bright
    return tuple(Fraction(k, 10) * scale for k in range(5, 11))


def shininess(rng: random.Random, n: Fraction) -> Fraction:
    if n == 0:
        return n
    return rng.choice(near_shininess(n))


@lru_cache(maxsize=64)
def near_shininess(n: Fraction) -> tuple[Fraction, ...]:
    near = [m for m in SHININESS if n / Fraction(3) <= m <= n * 3] or list(SHININESS)
    return tuple(Fraction(m) for m in near)


# One variant ----------------------------------------------------------------------------------
def int_vector(rng: random.Random, bound: int = 4) -> tuple[int, int, int]:
    """Integer components in [−bound, bound], not all zero (ints: quick to test)."""
    while True:
        v = (rng.randint(-bound, bound), rng.randint(-bound, bound), rng.randint(-bound, bound))
        if any(v):
            return v


def sign(x) -> int:
    return (x > 0) - (x < 0)


def int_facts(n, x) -> tuple[int, bool]:
    """sign(N·L), and whether L is along N (N̂·L̂ = ±1): what a draw must keep, tested first."""
    along = n[1] * x[2] == n[2] * x[1] and n[2] * x[0] == n[0] * x[2] and n[0] * x[1] == n[1] * x[0]
    return sign(n[0] * x[0] + n[1] * x[1] + n[2] * x[2]), along


def pleasant_coefficients(rng: random.Random, problem: Problem) -> dict:
    """New I_a, k_a, k_d, k_s and n for a variant (and no answer key yet)."""
    return dict(
        I_a=pleasant_colour(rng, problem.I_a, tuple(Fraction(k, 10) for k in range(1, 6))),
        k_a=pleasant_colour(rng, problem.k_a, ONE_DECIMAL),
        k_d=pleasant_colour(rng, problem.k_d, ONE_DECIMAL),
        k_s=pleasant_colour(rng, problem.k_s, ONE_DECIMAL),
        n=shininess(rng, problem.n),
        expected=None,
    )


def candidate(
    problem: Problem, rng: random.Random, mirror: list[bool], signs: tuple[int, ...] | None = None
) -> Problem | None:
    """New numbers in the shape of ``problem`` (not yet checked); None at once where the signs
    of N·L differ from ``signs`` (a grazing light is rare: its draws must be cheap)."""
    coefficients = pleasant_coefficients(rng, problem) if not problem.is_point else None
    if not problem.is_point:  # a sphere or a sweep: its geometry is the question; vary the colours
        lights = tuple(
            replace(light, I_L=pleasant_colour(rng, light.I_L, light_choices(light.I_L)))
            for light in problem.lights
        )
        return replace(problem, lights=lights, **coefficients)
    # Geometry first, in ints, so that a draw with other signs costs little.
    n = int_vector(rng)
    p = int_vector(rng, 3) if problem.P is not None else None
    ls = [int_vector(rng) for _ in problem.lights]
    if signs is not None and tuple(int_facts(n, x) for x in ls) != signs:
        return None
    mirrored = [i for i, m in enumerate(mirror) if m]
    N = tuple(Fraction(x) for x in n)
    if mirrored and dot(N, ls[mirrored[0]]) != 0:
        V = mirror_of(N, tuple(Fraction(x) for x in ls[mirrored[0]]))
    else:
        V = tuple(Fraction(x) for x in int_vector(rng))
    P = tuple(Fraction(x) for x in p) if p is not None else None
    lights = []
    for light, L in zip(problem.lights, ls, strict=True):
        L = tuple(Fraction(x) for x in L)
        colour = pleasant_colour(rng, light.I_L, light_choices(light.I_L))
        if light.position is not None:
            position = tuple(a + x for a, x in zip(P, L, strict=True))
            lights.append(replace(light, I_L=colour, position=position))
        else:
            lights.append(replace(light, I_L=colour, L=L))
    coefficients = pleasant_coefficients(rng, problem)
    eye = tuple(a + v for a, v in zip(P, V, strict=True)) if problem.eye is not None else None
    return replace(problem, N=N, V=V, P=P, eye=eye, lights=tuple(lights), **coefficients)


def light_signs(problem: Problem) -> tuple[int, ...]:
    """The sign of N·L for every light: a quick test before the plan's exact facts."""
    return tuple(int_facts(problem.N, problem.light_vector(light)) for light in problem.lights)


def signature(problem: Problem):
    """What a variant must keep: the plan's effects and every light's exact facts."""
    plan = plan_scene(problem)
    return (
        plan.effects,
        plan.channels,
        tuple(
            (
                lp.included,
                lp.diffuse,
                lp.specular,
                lp.gated,
                lp.gate_changes,
                lp.zero_power_zero,
                lp.facts,
            )
            for lp in plan.lights
        ),
    )


def clamped(problem: Problem) -> tuple[bool, ...]:
    return tuple(bool(x > 1) for x in float64_shading(problem).I_unclamped)


# Channel permutations, for a question whose point fixes the answer ----------------------------
PERMUTATIONS = ((0, 1, 2), (1, 2, 0), (2, 0, 1), (0, 2, 1), (2, 1, 0), (1, 0, 2))
CHANNEL_NAMES = ("red", "green", "blue")


def permuted(problem: Problem, order: tuple[int, int, int]) -> Problem:
    """The problem with its colour channels taken in ``order`` (a blue light becomes red, …)."""

    def p(c):
        return tuple(c[i] for i in order)

    lights = tuple(replace(light, I_L=p(light.I_L)) for light in problem.lights)
    return replace(
        problem, I_a=p(problem.I_a), k_a=p(problem.k_a), k_d=p(problem.k_d),
        k_s=p(problem.k_s), lights=lights,
    )


def fixed_answer(problem: Problem) -> str | None:
    """Why every variant has the same answer, or None: with no term left, the answer is black."""
    plan = plan_scene(problem)
    if plan.effects:
        return None
    return (
        "The material reflects none of the colours in the light that reaches it (no ambient "
        "term, every light absorbed), so every variant has the same answer; the variants differ "
        "in which colours of light and material the question asks about."
    )


# The answer a student writes ------------------------------------------------------------------
def places(problem: Problem) -> int:
    """The decimals of the problem's rounding: the fewest whose half unit is within its
    tolerance (0.005 → 2, 0.001 → 3).

    >>> from phongcalc.input.toml import load_problem
    >>> places(load_problem("problems/q08-point-p.toml"))
    2
    """
    tol = problem.expected.tolerance if problem.expected is not None else Fraction(1, 200)
    d = 0
    while Fraction(1, 2) / 10**d > tol and d < 12:
        d += 1
    return d


def rounded(x, d: int) -> str:
    """``x`` to ``d`` decimals, half up, as written: 1.0443 → "1.04", -0.0001 → "0"."""
    q = Decimal(repr(float(x))).quantize(Decimal(1).scaleb(-d), rounding=ROUND_HALF_UP)
    text = format(q.normalize(), "f") if q != 0 else "0"
    return text


def shown(value, d: int) -> str:
    """A step's value as a student writes it: one number, or "r g b" / "x y z"."""
    if isinstance(value, tuple | list):
        return " ".join(rounded(x, d) for x in value)
    return rounded(value, d)


# The steps a question sheet asks for, by the JSON keys of the derivation.
ASKED = ("N_dot_L", "R_dot_V", "N_dot_H", "I_unclamped", "I")
PICTURE_ASKED = {"sphere": ("darkest", "brightest"), "sweep": ("I_unclamped", "I")}


def column(key: str, light: int | None) -> str:
    """The key file's column of a step: ``N_dot_L`` for light 1, ``N_dot_L_light2`` for 2."""
    return key if not light else f"{key}_light{light + 1}"


@dataclass(frozen=True)
class Answers:
    """The answers of one variant: every step's value, and those the sheet asks for."""

    steps: dict[str, object]  # column → value (float or tuple of floats)
    asked: tuple[str, ...]  # the columns the sheet asks for, in order
    point: bool = True  # one point's derivation (False: a sphere's or a sweep's answers)

    def shown(self, d: int) -> tuple[str, ...]:
        return tuple(shown(self.steps[c], d) for c in self.asked)

    def final(self, d: int) -> str:
        """The answer itself: I for one point; every asked colour for a sphere or sweep."""
        if self.point:
            return shown(self.steps["I"], d)
        return " | ".join(self.shown(d))


def point_answers(derivation) -> Answers:
    """Every step of a one-point derivation with a value; the sheet asks the scalars and I."""
    steps, asked = {}, []
    for step in derivation.steps:
        if step.value is None:
            continue
        name = column(step.key, step.light)
        steps[name] = step.value.decimal
        if step.key in ASKED:
            asked.append(name)
    return Answers(steps, tuple(asked))


def picture_expected(problem: Problem) -> tuple[str, ...]:
    """The answers a sphere or sweep question asks for: those its original file expects."""
    kind = "sphere" if problem.sphere is not None else "sweep"
    keys = PICTURE_ASKED[kind]
    if problem.expected is not None:
        if kind == "sphere":
            have = tuple(k for k in keys if k in problem.expected.values)
        else:
            have = tuple(k for k in keys if getattr(problem.expected, k) is not None)
        if have:
            return have
    return keys


def picture_answers(problem: Problem, asked: tuple[str, ...], quick: bool = False) -> Answers:
    """A sphere's darkest and brightest pixel, or a sweep's peak (``quick``: a sphere's analytic
    extremes, for choosing among candidates without rendering each)."""
    from phongcalc.answers.records import analytic_extremes, solve_sphere, solve_sweep

    if problem.sweep is not None:
        _, unclamped, final = solve_sweep(problem, "float64").peak()
        steps = {"I_unclamped": tuple(map(float, unclamped)), "I": tuple(map(float, final))}
    elif quick:
        dark, bright = analytic_extremes(problem, "float64")
        steps = {
            "darkest": tuple(float(x) for x in dark.arith.to_float(dark.I)),
            "brightest": tuple(float(x) for x in bright.arith.to_float(bright.I)),
        }
    else:
        answer = solve_sphere(problem, "float64")
        steps = {"darkest": answer.darkest.I, "brightest": answer.brightest.I}
    return Answers(steps, asked, point=False)


def answers(problem: Problem, quick: bool = False) -> Answers:
    """What a student of this variant writes (in float64: it is rounded for the sheet)."""
    if not problem.is_point:
        return picture_answers(problem, picture_expected(problem), quick)
    from phongcalc.explain.steps import derive

    return point_answers(derive(float64_shading(problem)))


def float64_shading(problem: Problem):
    """The point's float64 shading (Python floats: a variant is chosen among hundreds of
    candidates)."""
    from phongcalc.model.engine import shade

    return shade(problem, "float64")


def clamp_policy(problem: Problem) -> str:
    """How a variant may clamp: "none" where the original does not, "some" (some lit channels
    clamp, others not) where the original does and its colours can differ by channel, else
    "any" (a grey answer: clamped or not)."""
    if not problem.is_point or not any(clamped(problem)):
        return "none" if problem.is_point else "any"
    colours = [problem.I_a, problem.k_a, problem.k_d, problem.k_s]
    colours += [light.I_L for light in problem.lights]
    lit = sum(1 for on in plan_scene(problem).channels if on)
    mixable = any(
        len([x for x in c if x]) in (1, 2) for c in colours
    )  # a coloured input gets a number per channel (pleasant_colour)
    return "some" if lit >= 2 and mixable else "any"


def clamp_ok(problem: Problem, policy: str) -> bool:
    if policy == "any":
        return True
    s = float64_shading(problem)
    lit = [x for x, on in zip(s.I_unclamped, s.plan.channels, strict=True) if on]
    over = [float(x) > 1 for x in lit]
    if policy == "none":
        return not any(over)
    return any(over) and not all(over)


def variants(problem: Problem, seed: int, count: int) -> list[Problem]:
    """Variants 1..count of ``problem`` for ``seed``; each answers differently from those before
    it and from the original, where the question's facts allow.

    >>> from phongcalc.input.toml import load_problem
    >>> p = load_problem("problems/q08-point-p.toml")
    >>> len({answers(v).final(2) for v in variants(p, 2026, 5)})
    5
    """
    d = places(problem)
    fixed = fixed_answer(problem)
    policy = clamp_policy(problem)
    original = answers(problem, quick=True)
    seen_final = {original.final(d)}
    seen_all = {original.shown(d)}
    out = []
    for k in range(1, count + 1):
        base = permuted(problem, PERMUTATIONS[k % 6]) if fixed else problem
        v = draw(base, seed, k, d, policy, seen_final, seen_all, bool(fixed))
        mine = answers(v, quick=True)
        seen_final.add(mine.final(d))
        seen_all.add(mine.shown(d))
        out.append(v)
    return out


def draw(problem: Problem, seed: int, k: int, d: int, policy, seen_final, seen_all, fixed=False):
    """The first candidate with the problem's facts whose answer is new; failing that within
    :data:`VALID` such candidates, the best one seen (a new step, then any). Where the facts
    fix the answer (``fixed``), the first candidate with them."""
    rng = random.Random(f"phongcalc {problem.title} {seed} {k}")
    want = signature(problem)
    mirror = [bool(lp[-1] and lp[-1].mirror) for lp in want[2]]
    signs = light_signs(problem)
    best, best_score, valid = None, (-1,), 0
    for _ in range(ATTEMPTS):
        c = candidate(problem, rng, mirror, None if not problem.is_point else signs)
        if c is None:
            continue
        if problem.is_point and (
            c.N == problem.N and c.V == problem.V and c.lights == problem.lights
        ):
            continue
        if max(abs(x) for x in c.V) > LARGEST:
            continue
        try:
            if signature(c) != want:
                continue
        except (ZeroDivisionError, ProblemError):  # a zero vector: draw again
            continue
        valid += 1
        mine = answers(c, quick=True)
        score = (int(clamp_ok(c, policy)), int(mine.final(d) not in seen_final))
        score += (int(mine.shown(d) not in seen_all),)
        if score > best_score:
            best, best_score = c, score
        if score == (1, 1, 1) or valid >= VALID or fixed:
            break
    if best is None or best_score[0] == 0 and policy == "none":
        raise ProblemError(
            f"{problem.path}: no variant with the same facts (light in front, highlight, clamp) "
            f"in {ATTEMPTS} draws; vary this problem by hand."
        )
    return best


def variant(problem: Problem, seed: int, k: int) -> Problem:
    """Variant ``k`` of ``problem`` for ``seed``: new numbers, the same question.

    >>> from phongcalc.input.toml import load_problem
    >>> p = load_problem("problems/q08-point-p.toml")
    >>> variant(p, 7, 1) == variant(p, 7, 1), variant(p, 7, 1) == variant(p, 7, 2)
    (True, False)
    """
    return variants(problem, seed, k)[-1]


# Writing problem files --------------------------------------------------------------------------
def number_text(q: Fraction) -> str:
    """A Fraction with a finite decimal expansion as text: 0.6, 50, -2."""
    if q.denominator == 1:
        return str(q.numerator)
    d = Decimal(q.numerator) / Decimal(q.denominator)
    return format(d.normalize(), "f")


def number(q: Fraction) -> int | Decimal:
    """The same as a TOML number for tomli-w: an int or an exact Decimal."""
    text = number_text(q)
    return int(text) if q.denominator == 1 else Decimal(text)


def triple(v) -> list:
    return [number(x) for x in v]


def colour(c):
    return number(c[0]) if c[0] == c[1] == c[2] else triple(c)


def key_number(x) -> Decimal:
    """An answer-key value to 4 decimals, as a TOML number."""
    return Decimal(f"{float(x):.4f}".rstrip("0").rstrip("."))


# tomli-w puts every array on lines of its own; a vector reads better on one. Its strings never
# hold a raw newline, so only an array of numbers can match.
NUMBER_ARRAY = re.compile(r"\[\n((?: +[-+0-9.eE]+,\n)+)\]")


def compact_arrays(text: str) -> str:
    return NUMBER_ARRAY.sub(lambda m: "[" + " ".join(m.group(1).split()).rstrip(",") + "]", text)


def picture_sections(problem: Problem, key: Answers) -> dict:
    """The [sweep] or [sphere] (and [[occluders]]) sections and the picture's answer key."""
    doc: dict = {}
    if problem.sweep is not None:
        s = problem.sweep
        doc["sweep"] = {"from": triple(s.start), "to": triple(s.stop), "steps": s.steps}
    if problem.sphere is not None:
        s = problem.sphere
        doc["sphere"] = {"center": triple(s.center), "radius": number(s.radius), "size": s.size}
    occluders = problem.occluders
    if occluders:
        doc["occluders"] = [
            {"center": triple(o.center), "radius": number(o.radius)} for o in occluders
        ]
    doc["expected"] = {name: [key_number(x) for x in key.steps[name]] for name in key.asked}
    return doc


def problem_toml(problem: Problem, source: str) -> str:
    r"""The problem as a problem file, with its answer key under ``[expected]``.

    Written with tomli-w, so any title (quotes, backslashes, newlines, control characters)
    becomes a TOML string that reads back as the same text.

    >>> import tomllib
    >>> from phongcalc.input.toml import load_problem
    >>> p = load_problem("problems/q08-point-p.toml")
    >>> text = problem_toml(replace(p, title='a "b" \\ c\nd'), "s")
    >>> tomllib.loads(text)["problem"]["title"] == 'a "b" \\ c\nd'
    True
    """
    import tomli_w

    from phongcalc.model.engine import shade

    head: dict = {"title": problem.title, "source": source}
    if problem.model != "phong":
        head["model"] = problem.model
    if not problem.gate_specular:
        head["gate_specular"] = False
    doc: dict = {"problem": head, "ambient": {"I_a": colour(problem.I_a)}}
    doc["material"] = {
        "k_a": colour(problem.k_a),
        "k_d": colour(problem.k_d),
        "k_s": colour(problem.k_s),
        "n": number(problem.n),
    }
    lights = []
    for light in problem.lights:
        entry: dict = {"I_L": colour(light.I_L)}
        if light.position is not None:
            entry["position"] = triple(light.position)
        else:
            entry["L"] = triple(light.L)
        if light.attenuation is not None:
            entry["attenuation"] = triple(light.attenuation)
        if light.spot_direction is not None:
            entry["spot_direction"] = triple(light.spot_direction)
            entry["spot_cutoff"] = number(light.spot_cutoff)
            entry["spot_exponent"] = number(light.spot_exponent)
        if light.in_shadow:
            entry["in_shadow"] = True
        lights.append(entry)
    if lights:
        doc["lights"] = lights
    geometry: dict = {}
    if problem.sphere is None:
        geometry["N"] = triple(problem.N)
    if problem.P is not None and problem.is_point:
        geometry["P"] = triple(problem.P)
    if problem.eye is not None:
        geometry["eye"] = triple(problem.eye)
    else:
        geometry["V"] = triple(problem.V)
    doc["geometry"] = geometry
    if not problem.is_point:
        doc |= picture_sections(problem, answers(problem))
    else:
        s = shade(problem, "mp:30")
        doc["expected"] = {
            "I": [key_number(x) for x in s.arith.to_float(s.I)],
            "I_unclamped": [key_number(x) for x in s.arith.to_float(s.I_unclamped)],
        }
    doc["expected"]["tolerance"] = number(tolerance_of(problem))
    comment = "# Written by phongcalc generate; [expected] is the answer key, to 4 decimals.\n"
    return comment + compact_arrays(tomli_w.dumps(doc))


def same_problem(a: Problem, b: Problem) -> bool:
    """The fields a variant file carries, equal in both (the read-back check)."""
    fields = ("title", "I_a", "k_a", "k_d", "k_s", "n", "N", "V", "P", "eye", "lights")
    fields += ("model", "gate_specular")
    if not (a.is_point and b.is_point):
        fields = ("title", "I_a", "k_a", "k_d", "k_s", "n", "lights", "model", "gate_specular")
    return all(getattr(a, f) == getattr(b, f) for f in fields)


def tolerance_of(problem: Problem) -> Fraction:
    return problem.expected.tolerance if problem.expected is not None else Fraction(1, 200)


# Question sheets --------------------------------------------------------------------------------
QUESTION = {
    "N_dot_L": "N̂·L̂, the cosine of the angle of incidence",
    "R_dot_V": "R̂·V̂, with R̂ = 2N̂(N̂·L̂) − L̂",
    "N_dot_H": "N̂·Ĥ, with Ĥ = normalize(L̂ + V̂)",
    "I_unclamped": "I before the clamp to [0, 1], per channel",
    "I": "I as displayed (clamped to [0, 1]), per channel",
    "darkest": "the colour of the darkest pixel of the rendered sphere",
    "brightest": "the colour of the brightest pixel of the rendered sphere",
}


def sheet_givens(problem: Problem) -> list[str]:
    """The data of the question, one line each, as the lecture writes it."""

    def vec(v):
        return "⟨" + ", ".join(number_text(x) for x in v) + "⟩"

    def col(c):
        return "[" + ", ".join(number_text(x) for x in c) + "]"

    out = [f"ambient light I_a = {col(problem.I_a)}"]
    out.append(f"material k_a = {col(problem.k_a)}, k_d = {col(problem.k_d)}, "
               f"k_s = {col(problem.k_s)}, n = {number_text(problem.n)}")
    for i, light in enumerate(problem.lights, start=1):
        where = (
            f"at position {vec(light.position)}" if light.position is not None
            else f"in direction L = {vec(light.L)} (from the surface toward the light)"
        )
        text = f"light {i}: I_L = {col(light.I_L)}, {where}"
        if light.attenuation is not None:
            text += f", attenuation {vec(light.attenuation)}"
        if light.spot_direction is not None:
            cutoff, e = number_text(light.spot_cutoff), number_text(light.spot_exponent)
            toward = vec(light.spot_direction)
            text += f", spotlight toward {toward}, cutoff {cutoff}°, exponent {e}"
        if light.in_shadow:
            text += ", in shadow"
        out.append(text)
    if problem.sphere is not None:
        s = problem.sphere
        out.append(f"a sphere of radius {number_text(s.radius)} at {vec(s.center)}, rendered at "
                   f"{s.size}×{s.size} pixels")
        for o in problem.occluders:
            out.append(f"an occluding sphere of radius {number_text(o.radius)} at {vec(o.center)}")
    elif problem.sweep is not None:
        s = problem.sweep
        out.append(f"the point moves from {vec(s.start)} to {vec(s.stop)} ({s.steps} samples); "
                   f"N = {vec(problem.N)}")
    else:
        out.append(f"surface normal N = {vec(problem.N)}")
        if problem.P is not None:
            out.append(f"surface point P = {vec(problem.P)}")
    if problem.eye is not None:
        out.append(f"eye at {vec(problem.eye)}")
    else:
        out.append(f"view direction V = {vec(problem.V)} (from the surface toward the eye)")
    model = "Blinn-Phong (N̂·Ĥ)" if problem.model == "blinn-phong" else "Phong (R̂·V̂)"
    gate = "on" if problem.gate_specular else "off (the bare formula)"
    out.append(f"model: {model}; specular gate {gate}")
    return out


def sheet_questions(problem: Problem, key: Answers) -> list[str]:
    out = []
    for name in key.asked:
        base, _, light = name.partition("_light")
        text = QUESTION.get(base, base)
        if problem.sweep is not None:
            text = f"{text}, at the brightest point of the sweep"
        if base in ("N_dot_L", "R_dot_V", "N_dot_H") and len(problem.lights) > 1:
            text += f" (light {light or 1})"
        out.append(text)
    return out


def markdown_text(text: str) -> str:
    """Text for Markdown: no raw HTML, no markup from its own characters, on one line."""
    from phongcalc.printers.escape import markdown

    return " ".join(markdown(text).split())  # a newline in a title must not end the heading


def question_markdown(problem: Problem, key: Answers, d: int, note: str | None) -> str:
    """A question sheet: the data and what to compute; no answer."""
    lines = [f"## {markdown_text(problem.title)}", "", "**Given.**", ""]
    lines += [f"- {markdown_text(g)}" for g in sheet_givens(problem)]
    lines += ["", f"**Compute**, rounding to {d} decimals at the end:", ""]
    lines += [f"{i}. {markdown_text(q)}" for i, q in enumerate(sheet_questions(problem, key), 1)]
    if note:
        lines += ["", f"> {markdown_text(note)}"]
    return "\n".join(lines) + "\n"


def sheet_tex(text: str) -> str:
    """Text for the LaTeX sheet: every character printed as itself (a title's ``\\input`` is
    text, not a command), on one line."""
    from phongcalc.printers.render import latex_text  # escapes every special, the backslash too

    return latex_text(" ".join(text.split()))


def question_latex(problem: Problem, key: Answers, d: int, note: str | None) -> str:
    """The question sheet as a LaTeX document (compiles with pdflatex)."""
    latex_text = sheet_tex

    body = [rf"\section*{{{latex_text(problem.title)}}}", r"\paragraph{Given.}", r"\begin{itemize}"]
    body += [rf"\item {latex_text(g)}" for g in sheet_givens(problem)]
    body += [r"\end{itemize}", rf"\paragraph{{Compute}} (rounding to {d} decimals at the end):"]
    body += [r"\begin{enumerate}"]
    body += [rf"\item {latex_text(q)}" for q in sheet_questions(problem, key)]
    body.append(r"\end{enumerate}")
    if note:
        body.append(r"\begin{quote}" + latex_text(note) + r"\end{quote}")
    return "\n".join(
        [
            r"\documentclass{article}",
            r"\usepackage[utf8]{inputenc}",
            r"\usepackage{amsmath}",
            r"\usepackage[margin=2cm]{geometry}",
            r"\begin{document}",
            *body,
            r"\end{document}",
            "",
        ]
    )


# The class's answer key -------------------------------------------------------------------------
KEY_FIXED = ("id", "variant", "file", "question")


def key_rows(entries: list[dict]) -> tuple[list[str], list[list[str]]]:
    """The key as CSV cells: id, variant, file, question, then every step and I."""
    names: list[str] = []
    for e in entries:
        names += [n for n in e["steps"] if n not in names]
    for last in ("I_unclamped", "I"):  # the answers last, I at the end
        if last in names:
            names.remove(last)
            names.append(last)
    header = [*KEY_FIXED, *names]
    rows = []
    for e in entries:
        row = [e["id"], str(e["variant"]), e["file"], e["question"]]
        row += [shown(e["steps"][n], 6) if n in e["steps"] else "" for n in names]
        rows.append(row)
    return header, rows


def key_csv(entries: list[dict]) -> str:
    import io

    out = io.StringIO()
    from phongcalc.printers.escape import csv_writer

    writer = csv_writer(out, lineterminator="\n")  # an id "=1+1" is no formula
    header, rows = key_rows(entries)
    writer.writerow(header)
    writer.writerows(rows)
    return out.getvalue()


def key_json(problem: Problem, seed: int, d: int, entries: list[dict], note) -> str:
    import json

    obj = {
        "kind": "phongcalc answer key",
        "problem": Path(problem.path).name,
        "seed": seed,
        "places": d,
        "tolerance": float(tolerance_of(problem)),
        "same_answer_why": note,
        "variants": entries,
    }
    return json.dumps(obj, indent=2, ensure_ascii=False) + "\n"


def read_roster(path: str | Path) -> list[str]:
    """Student ids, one a line (or the first cell of a CSV row); blank lines and # skipped."""
    from phongcalc.input.toml import read_regular_file, refuse_nul

    ids = []
    raw = read_regular_file(path, "a roster (one student id a line)")  # no FIFO, no 10 GB
    text = refuse_nul(raw, path, "the roster").decode("utf-8-sig")
    for line in text.splitlines():
        cell = line.split(",")[0].split(";")[0].split("\t")[0].strip()
        if cell and not cell.startswith("#"):
            ids.append(cell)
    dup = sorted({x for x in ids if ids.count(x) > 1})
    if dup:
        raise ProblemError(f'{path}: the id "{dup[0]}" appears twice; give each student once.')
    if not ids:
        raise ProblemError(f"{path}: holds no student ids; give one id a line.")
    return ids


def write_variants(
    problem: Problem,
    count: int,
    seed: int,
    out: str | Path,
    roster: list[str] | None = None,
    outputs=None,
) -> list[Path]:
    """Write variants 1..count of ``problem`` into ``out``.

    Per variant ``STEM-vK.toml`` (the problem with its answer key), ``STEM-vK-question.md`` and
    ``.tex`` (the sheet to hand out, no answer), ``STEM-vK.md`` (the worked solution); for the
    class ``STEM-key.csv`` and ``STEM-key.json``. With a ``roster`` of student ids, student i
    gets variant (i mod count) + 1 and the key names them. No written file names an absolute
    path.

    Every file goes through the output policy (:mod:`phongcalc.output`): all names are checked
    before the first is written (no existing file is replaced without ``--force``, no link is
    followed out of ``out``), and each is written atomically. Each problem file is read back
    before it is kept, by tomllib and by phongcalc's loader, and solved: a variant that does
    not read back as the same problem, or whose key does not replay, is never kept.
    """
    from phongcalc.explain.steps import derive
    from phongcalc.input.toml import load_problem
    from phongcalc.model.engine import shade
    from phongcalc.output import current
    from phongcalc.printers.render import render_markdown

    outputs = outputs or current()
    out = Path(out)
    all_variants = variants(problem, seed, count)  # fails before the folder is made
    stem = Path(problem.path).stem if problem.path != "<flags>" else "problem"
    names = [
        f"{stem}-v{k:02d}{ext}"
        for k in range(1, count + 1)
        for ext in (".toml", "-question.md", "-question.tex", ".md")
    ] + [f"{stem}-key.csv", f"{stem}-key.json"]
    outputs.plan([out / name for name in names], folder=out)  # all refused before any is written
    outputs.folder(out)  # after the plan: an interrupt can name every file not written
    d = places(problem)
    note = fixed_answer(problem)
    written, entries = [], []
    for k, v in enumerate(all_variants, start=1):
        v = replace(v, title=f"{problem.title} (variant {k})")
        source = f"phongcalc generate {Path(problem.path).name} --seed {seed}: variant {k}"
        name = f"{stem}-v{k:02d}"
        toml_path = out / f"{name}.toml"
        text = problem_toml(v, source)
        solved_box: list = []

        def read_back(tmp: Path, v=v, text=text, box=solved_box, final=toml_path) -> None:
            tmp.write_text(text, encoding="utf-8")
            try:
                tomllib.loads(tmp.read_text(encoding="utf-8"))
                loaded = load_problem(tmp)
            except (tomllib.TOMLDecodeError, ProblemError) as exc:  # pragma: no cover - a bug
                raise ProblemError(
                    f"{final}: phongcalc wrote a problem file it cannot read back ({exc}); "
                    "not kept; report this bug."
                ) from None
            if not same_problem(loaded, v):  # pragma: no cover - a bug
                raise ProblemError(f"{final}: reads back as another problem; not kept; report it.")
            loaded = replace(loaded, path=final.name)  # the files name no folder
            if not loaded.is_point:
                from phongcalc.answers.records import solve_extension

                solved = solve_extension(loaded, "float64")
                key = picture_answers(loaded, picture_expected(loaded))
            else:
                solved = derive(shade(loaded, "exact"))
                key = point_answers(solved)
            if not all(solved.checks.values()):  # pragma: no cover - the key is the engine's own
                raise ProblemError(f"{final}: the answer key does not replay; report this bug.")
            box += [solved, key]

        outputs.write_with(toml_path, read_back, folder=out)
        solved, key = solved_box
        paths = {
            "md": out / f"{name}.md",
            "question": out / f"{name}-question.md",
            "tex": out / f"{name}-question.tex",
        }
        solution = render_markdown([solved])
        if note:
            solution += f"\n> {note}\n"
        outputs.write_text(paths["question"], question_markdown(v, key, d, note), folder=out)
        outputs.write_text(paths["tex"], question_latex(v, key, d, note), folder=out)
        outputs.write_text(paths["md"], solution, folder=out)
        written += [toml_path, paths["question"], paths["tex"], paths["md"]]
        entries.append(
            {
                "id": f"v{k:02d}",
                "variant": k,
                "file": toml_path.name,
                "question": paths["question"].name,
                "steps": key.steps,
                "asked": list(key.asked),
                "shown": dict(zip(key.asked, key.shown(d), strict=True)),
            }
        )
    if roster:
        entries = [
            dict(entries[i % len(entries)], id=student) for i, student in enumerate(roster)
        ]
    for e in entries:
        e["steps"] = {n: list(x) if isinstance(x, tuple) else x for n, x in e["steps"].items()}
    csv_path, json_path = out / f"{stem}-key.csv", out / f"{stem}-key.json"
    outputs.write_text(csv_path, key_csv(entries), folder=out)
    outputs.write_text(json_path, key_json(problem, seed, d, entries, note), folder=out)
    return [*written, csv_path, json_path]


def compile_pdf(tex: Path) -> Path:
    """``pdflatex`` on a question sheet, in its folder (no shell escape); the PDF's path."""
    import subprocess

    run = subprocess.run(
        ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape", tex.name],
        cwd=tex.parent,
        capture_output=True,
        text=True,
        timeout=120,
    )
    pdf = tex.with_suffix(".pdf")
    if run.returncode != 0 or not pdf.exists():
        raise ProblemError(f"{tex}: pdflatex failed; see {tex.with_suffix('.log').name}.")
    for ext in (".aux", ".log"):
        tex.with_suffix(ext).unlink(missing_ok=True)
    return pdf
