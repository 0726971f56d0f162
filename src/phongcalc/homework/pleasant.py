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

from phongcalc.model.arith.float import as_float
from phongcalc.model.plan import mirror_direction, plan_scene
from phongcalc.problem import Problem, dot

SHININESS = (2, 4, 5, 8, 10, 16, 20, 25, 32, 40, 50, 64, 80, 100, 128)
ONE_DECIMAL = tuple(Fraction(k, 10) for k in range(1, 10))


# Random draws -------------------------------------------------------------------------------
# ``rng.randint(a, b)`` is a + below(rng, b − a + 1) and ``rng.choice(s)`` is s[below(rng, len(s))]
# (CPython draws them so; tests/test_generate.py holds the streams equal). Drawn here from
# ``getrandbits``, a candidate's integers cost a third of what randint's three calls a number
# did (a variant is chosen among hundreds of candidates), and a seed's variants depend on no
# Python version's randint.
def below(rng: random.Random, n: int) -> int:
    """A uniform integer in [0, n): k = n.bit_length() random bits, until they are below n."""
    k = n.bit_length()
    r = rng.getrandbits(k)
    while r >= n:
        r = rng.getrandbits(k)
    return r


def pick(rng: random.Random, choices):
    """One of ``choices``, uniformly (``rng.choice``)."""
    return choices[below(rng, len(choices))]


# Pleasant numbers ---------------------------------------------------------------------------------
def small_vector(rng: random.Random, bound: int = 4) -> tuple[Fraction, ...]:
    """Integer components in [−bound, bound], not all zero."""
    return tuple(Fraction(x) for x in int_vector(rng, bound))


def reduced(v) -> tuple[Fraction, ...]:
    """An integer vector divided by the gcd of its components."""
    g = 0
    for x in v:
        g = gcd(g, int(x))
    return tuple(Fraction(int(x) // g) for x in v) if g > 1 else tuple(v)


def int_dot(a, b) -> int:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def int_mirror(n, m, NL: int | None = None) -> tuple[int, int, int]:
    """:func:`mirror_of` of two integer vectors, in ints (a candidate's, before it is kept;
    ``NL``: n·m, if already made)."""
    n0, n1, n2 = n
    m0, m1, m2 = m
    if NL is None:
        NL = n0 * m0 + n1 * m1 + n2 * m2
    NN, NL2 = n0 * n0 + n1 * n1 + n2 * n2, 2 * NL
    a, b, c = NL2 * n0 - NN * m0, NL2 * n1 - NN * m1, NL2 * n2 - NN * m2
    g = gcd(a, b, c)
    return (a // g, b // g, c // g) if g > 1 else (a, b, c)


def mirror_of(N, L) -> tuple[Fraction, ...]:
    """An integer vector along R̂ = 2N̂(N̂·L̂) − L̂ (plan's exact r, divided by its common factor).

    Integer vectors (a variant's) are reflected in ints: the same r, without Fractions."""
    if all(x.denominator == 1 for x in (*N, *L)):
        n, m = [int(x) for x in N], [int(x) for x in L]
        NL, NN = sum(a * b for a, b in zip(n, m)), sum(a * a for a in n)  # noqa: B905
        return reduced(tuple(Fraction(2 * NL * a - NN * b) for a, b in zip(n, m)))  # noqa: B905
    return reduced(mirror_direction(N, L))


ZERO = Fraction(0)
AMBIENT = tuple(Fraction(k, 10) for k in range(1, 6))
SMALL = tuple(Fraction(i) for i in range(-40, 41))  # the ints of a candidate's vectors, made once


def exact(v) -> tuple[Fraction, ...]:
    """An integer vector as Fractions."""
    return tuple(SMALL[x + 40] if -40 <= x <= 40 else Fraction(x) for x in v)


def colour_shape(c) -> tuple[bool, ...]:
    """How :func:`pleasant_colour` varies ``c``: () for a grey (one number for the three
    channels), else which channels get a number each (none: black stays black)."""
    lit = [x for x in c if x != 0]
    if len(lit) == 3 and all(x == lit[0] for x in lit):
        return ()
    return tuple(x != 0 for x in c)


def pleasant_colour(rng: random.Random, c, choices, shape=None) -> tuple[Fraction, ...]:
    """A colour like ``c``: zero channels stay zero; a grey stays grey (white light stays white).

    A coloured one (some channel zero, as the lecture's yellow [0.6, 0.6, 0]) gets a number per
    lit channel, so that its channels can differ in the answer: one clamped, another not.
    (``shape``: :func:`colour_shape` of c, if already made.)
    """
    shape = colour_shape(c) if shape is None else shape
    if not shape:
        x = pick(rng, choices)
        return (x, x, x)
    return tuple(pick(rng, choices) if lit else ZERO for lit in shape)


@lru_cache(maxsize=64)
def light_choices(c) -> tuple[Fraction, ...]:
    top = max(c)
    scale = max(1, int(-(-top // 1)))  # ⌈max I_L⌉: a light brighter than 1 stays bright
    return tuple(Fraction(k, 10) * scale for k in range(5, 11))


@lru_cache(maxsize=64)
def near_shininess(n: Fraction) -> tuple[Fraction, ...]:
    near = [m for m in SHININESS if n / Fraction(3) <= m <= n * 3] or list(SHININESS)
    return tuple(Fraction(m) for m in near)


# One variant ----------------------------------------------------------------------------------
def int_vector(rng: random.Random, bound: int = 4) -> tuple[int, int, int]:
    """Integer components in [−bound, bound], not all zero (ints: quick to test); each is
    ``rng.randint(-bound, bound)``, :func:`below` written out (most candidates are turned down
    on these alone)."""
    width = 2 * bound + 1
    k, bits = width.bit_length(), rng.getrandbits
    while True:
        x = bits(k)
        while x >= width:
            x = bits(k)
        y = bits(k)
        while y >= width:
            y = bits(k)
        z = bits(k)
        while z >= width:
            z = bits(k)
        if x != bound or y != bound or z != bound:
            return x - bound, y - bound, z - bound


def sign(x) -> int:
    return (x > 0) - (x < 0)


def int_facts(n, x) -> tuple[int, bool]:
    """sign(N·L), and whether L is along N (N̂·L̂ = ±1): what a draw must keep, tested first."""
    along = n[1] * x[2] == n[2] * x[1] and n[2] * x[0] == n[0] * x[2] and n[0] * x[1] == n[1] * x[0]
    return sign(n[0] * x[0] + n[1] * x[1] + n[2] * x[2]), along


class Draws:
    """The candidates of one problem: what :meth:`candidate` draws, worked out once (each
    colour's shape and choices, the shininess's, the light the eye looks along), since a
    variant is chosen among hundreds of candidates.

    A candidate is new numbers in the shape of ``problem`` (not yet checked); None at once
    where the signs of N·L differ from ``signs`` (a grazing light is rare: its draws must be
    cheap), the sign of N·V from ``eye`` (the eye on the other side of the surface) or V has a
    component beyond ``largest`` (a mirror direction can grow large): before its colours are
    drawn. The draws, in order: N, P, each light's L, V (unless along a mirror direction), each
    light's colour, I_a, k_a, k_d, k_s, n (a sphere or a sweep: the colours only, I_a … n
    first)."""

    def __init__(self, problem: Problem, mirror: list[bool], signs: tuple | None = None,
                 eye: int | None = None, largest: int | None = None):
        self.problem, self.signs, self.eye, self.largest = problem, signs, eye, largest
        self.colours = [(c, colour_shape(c), choices) for c, choices in (
            (problem.I_a, AMBIENT), (problem.k_a, ONE_DECIMAL), (problem.k_d, ONE_DECIMAL),
            (problem.k_s, ONE_DECIMAL))]
        self.lights = [(light, colour_shape(light.I_L), light_choices(light.I_L))
                       for light in problem.lights]
        self.shininess = near_shininess(problem.n) if problem.n != 0 else None
        self.mirrored = next((i for i, m in enumerate(mirror) if m), None)
        self.point, self.has_P = problem.is_point, problem.P is not None

    def coefficients(self, rng: random.Random) -> dict:
        """New I_a, k_a, k_d, k_s and n for a variant (and no answer key yet)."""
        I_a, k_a, k_d, k_s = (pleasant_colour(rng, c, choices, shape)
                              for c, shape, choices in self.colours)
        n = pick(rng, self.shininess) if self.shininess else self.problem.n
        return dict(I_a=I_a, k_a=k_a, k_d=k_d, k_s=k_s, n=n, expected=None)

    def candidate(self, rng: random.Random) -> Problem | None:
        problem = self.problem
        if not self.point:  # a sphere or a sweep: its geometry is the question
            coefficients = self.coefficients(rng)
            lights = tuple(replace(light, I_L=pleasant_colour(rng, light.I_L, choices, shape))
                           for light, shape, choices in self.lights)
            return replace(problem, lights=lights, **coefficients)
        # Geometry first, in ints, so that a draw with other signs costs little: each light's
        # sign of N·L, then whether it lies along N (int_facts, written out), before the next.
        n = int_vector(rng)
        p = int_vector(rng, 3) if self.has_P else None
        ls = [int_vector(rng) for _ in self.lights]
        if self.signs is not None:
            n0, n1, n2 = n
            for (x0, x1, x2), (want, along) in zip(ls, self.signs, strict=True):
                d = n0 * x0 + n1 * x1 + n2 * x2
                if (d > 0) - (d < 0) != want or along != (
                    n1 * x2 == n2 * x1 and n2 * x0 == n0 * x2 and n0 * x1 == n1 * x0
                ):
                    return None
        m = self.mirrored
        NL = None if m is None else int_dot(n, ls[m])
        v = int_mirror(n, ls[m], NL) if NL else int_vector(rng)
        if self.eye is not None:
            d = n[0] * v[0] + n[1] * v[1] + n[2] * v[2]
            if (d > 0) - (d < 0) != self.eye:
                return None
        top = self.largest
        if top is not None and not (-top <= v[0] <= top and -top <= v[1] <= top
                                    and -top <= v[2] <= top):
            return None
        lights = []
        for (light, shape, choices), L in zip(self.lights, ls, strict=True):
            colour = pleasant_colour(rng, light.I_L, choices, shape)
            if light.position is not None:
                lights.append(changed(light, I_L=colour, position=exact(
                    (p[0] + L[0], p[1] + L[1], p[2] + L[2]))))
            else:
                lights.append(changed(light, I_L=colour, L=exact(L)))
        coefficients = self.coefficients(rng)
        eye = exact((p[0] + v[0], p[1] + v[1], p[2] + v[2])) if problem.eye is not None else None
        return changed(problem, N=exact(n), V=exact(v), P=exact(p) if p is not None else None,
                       eye=eye, lights=tuple(lights), **coefficients)


def changed(record, **fields):
    """``dataclasses.replace(record, **fields)`` for the frozen scene records (a Problem, a
    Light: every field in ``__init__``, no ``__post_init__``), made as a copy of the record's
    fields with these set: a fifth of replace's cost, and a candidate makes two."""
    new = object.__new__(type(record))
    state = new.__dict__
    state.update(record.__dict__)
    for name in fields:
        if name not in state:
            raise TypeError(f"{type(record).__name__} has no field {name}")
    state.update(fields)
    return new


def candidate(
    problem: Problem, rng: random.Random, mirror: list[bool], signs: tuple[int, ...] | None = None,
    eye: int | None = None, largest: int | None = None,
) -> Problem | None:
    """One candidate of :class:`Draws` (made for this one draw)."""
    return Draws(problem, mirror, signs, eye, largest).candidate(rng)


NEVER_CLAMPS = 1 - 1e-6  # far beyond float64's rounding of a sum of a few products


def never_clamps(problem: Problem, plan) -> bool:
    """Whether no channel the plan computes can exceed 1 at all: I_a·k_a + Σ I_L·(k_d + k_s)
    below 1 in each (every cosine and every highlight's factor max(0, ·)^n is at most 1; a
    light with attenuation, which can exceed 1, or a negative n makes no such promise). Its
    float64 shading does not clamp either (:data:`NEVER_CLAMPS` is far below its rounding):
    a candidate whose variant must clamp is turned down without it (tests/test_generate.py
    holds the promise against the shadings)."""
    if problem.n < 0 or any(light.attenuation is not None for light in problem.lights):
        return False
    f = as_float  # (a Fraction's own integers: float() goes through its properties)
    I_a, k_a, k_d, k_s = problem.I_a, problem.k_a, problem.k_d, problem.k_s
    for c, on in enumerate(plan.channels):
        if not on:
            continue
        total, k = f(I_a[c]) * f(k_a[c]), f(k_d[c]) + f(k_s[c])
        for light in problem.lights:
            total += f(light.I_L[c]) * k
        if not total < NEVER_CLAMPS:
            return False
    return True


def light_signs(problem: Problem) -> tuple[int, ...]:
    """The sign of N·L for every light: a quick test before the plan's exact facts."""
    return tuple(int_facts(problem.N, problem.light_vector(light)) for light in problem.lights)


def eye_side(problem: Problem) -> int | None:
    """sign(N·V) of a point: 1 a front face, −1 a back face (None for a sphere or a sweep,
    whose points face every way)."""
    return sign(dot(problem.N, problem.V)) if problem.is_point else None


def signature(problem: Problem, plan=None, side=None):
    """What a variant must keep: the plan's effects, every light's exact facts and the side of
    the surface the eye is on (``plan``, ``side``: the problem's, if already known)."""
    plan = plan or plan_scene(problem)
    return (
        eye_side(problem) if side is None else side,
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
