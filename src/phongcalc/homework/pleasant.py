"""Pleasant numbers in the shape of a problem: one candidate variant, and what it must keep.

A candidate keeps what the question is about and changes only its numbers: small integers for
vectors, one decimal for coefficients; the same channels absorbed (a grey stays grey), the
mirror direction kept where the original looks along it. :func:`signature` is what a variant
must keep: the plan's effects, every light's exact facts (:mod:`phongcalc.model.plan`) and the
side of the surface the eye is on (a point seen from the front stays a front face: no variant of
a lecture question is a back face, which a renderer would not show).
:mod:`phongcalc.homework.generate` draws candidates until one also answers differently.
"""

from __future__ import annotations

import random
from dataclasses import replace
from fractions import Fraction
from functools import lru_cache
from math import gcd

from phongcalc.model.plan import mirror_direction, plan_scene
from phongcalc.problem import Problem, dot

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


def int_dot(a, b) -> int:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def int_mirror(n, m) -> tuple[int, int, int]:
    """:func:`mirror_of` of two integer vectors, in ints (a candidate's, before it is kept)."""
    NL, NN = int_dot(n, m), int_dot(n, n)
    r = [2 * NL * a - NN * b for a, b in zip(n, m)]  # noqa: B905
    g = gcd(*r)
    return tuple(x // g for x in r) if g > 1 else tuple(r)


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
    problem: Problem, rng: random.Random, mirror: list[bool], signs: tuple[int, ...] | None = None,
    eye: int | None = None, largest: int | None = None,
) -> Problem | None:
    """New numbers in the shape of ``problem`` (not yet checked); None at once where the signs
    of N·L differ from ``signs`` (a grazing light is rare: its draws must be cheap), the sign
    of N·V from ``eye`` (the eye on the other side of the surface) or V has a component beyond
    ``largest`` (a mirror direction can grow large): before its colours are drawn."""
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
    if mirrored and int_dot(n, ls[mirrored[0]]) != 0:
        v = int_mirror(n, ls[mirrored[0]])
    else:
        v = int_vector(rng)
    if eye is not None and sign(int_dot(n, v)) != eye:
        return None
    if largest is not None and max(abs(x) for x in v) > largest:
        return None
    N, V = tuple(Fraction(x) for x in n), tuple(Fraction(x) for x in v)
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


def eye_side(problem: Problem) -> int | None:
    """sign(N·V) of a point: 1 a front face, −1 a back face (None for a sphere or a sweep,
    whose points face every way)."""
    return sign(dot(problem.N, problem.V)) if problem.is_point else None


def signature(problem: Problem, plan=None):
    """What a variant must keep: the plan's effects, every light's exact facts and the side of
    the surface the eye is on (``plan``: the problem's, if already made)."""
    plan = plan or plan_scene(problem)
    return (
        eye_side(problem),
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
