"""The effect plan: what a scene calls for, decided exactly before anything is computed.

Two parts. The scene part depends on the material and the lights only, so it holds for every
point of an image too: which terms, which lights, which RGB channels, whether V is needed. The
point part holds exact facts about one point's geometry, decided in rational arithmetic from the
problem's exact decimals (the sign of N̂·L̂ is the sign of N·L; the sign of R̂·V̂ is the sign of
r·V with r = 2(N·L)N − (N·N)L), so no rounding can put a decision on the wrong side.

The facts are decided as Shewchuk's filtered predicates decide them (:func:`point_facts`): in
floats with a rigorous bound on the rounding error, and exactly, in integers, only when the
bound does not settle the sign (:func:`integer_facts`).

References: Shewchuk, J. R. (1997), Adaptive precision floating-point arithmetic and fast
robust geometric predicates, DCG 18(3); Higham (2002), Accuracy and stability of numerical
algorithms, Thm. 3.1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cached_property
from typing import NamedTuple

from phongcalc.model.arith.float import direction_floats
from phongcalc.problem import Light, Problem, Vec, cross, dot

U = 2.0**-53  # float64's unit roundoff

EFFECTS = ("ambient", "diffuse", "specular", "attenuation", "spotlight", "shadow")
CHANNELS = ("r", "g", "b")


def sign(x) -> int:
    return (x > 0) - (x < 0)


def sign_of_sum_of_roots(a: Fraction, x: Fraction, b: Fraction, y: Fraction) -> int:
    """sign(a/√x + b/√y) for x, y > 0, exactly.

    >>> sign_of_sum_of_roots(Fraction(1), Fraction(2), Fraction(-1), Fraction(3))
    1
    """
    sa, sb = sign(a), sign(b)
    if sa == sb or sb == 0:
        return sa
    if sa == 0:
        return sb
    # Opposite signs: compare |a|/√x with |b|/√y through their squares.
    return sa * sign(a * a * y - b * b * x)


class PointFacts(NamedTuple):
    """Exact facts about one light at one point (a named tuple: one is made per light and
    point, and a frozen dataclass costs microseconds to make)."""

    N_dot_L_sign: int
    spec_sign: int | None = None  # sign of R̂·V̂ (Phong) or N̂·Ĥ (Blinn-Phong)
    mirror: bool = False  # R̂ = V̂ (Phong) or Ĥ = N̂ (Blinn-Phong) exactly
    half_undefined: bool = False  # Blinn-Phong with L̂ = −V̂
    inside_cone: bool | None = None


class LightPlan(NamedTuple):
    """What one light contributes, and why."""

    index: int
    included: bool
    reason: str | None = None
    diffuse: bool = False
    diffuse_reason: str | None = None
    specular: bool = False
    specular_reason: str | None = None
    attenuation: bool = False
    spotlight: bool = False
    shadow: bool = False
    facts: PointFacts | None = None
    gated: bool = False  # specular zeroed by the gate at this point
    gate_changes: bool = False  # ... and the bare lecture formula would give a highlight
    zero_power_zero: bool = False  # n = 0 met max(0, ·) = 0: 0^0 taken as 1


@dataclass
class Plan:
    """The effect plan of a scene (and, for one point, its exact facts). Read it, do not change
    it (not frozen: a frozen dataclass costs microseconds to make, and one is made a point)."""

    ambient: bool
    lights: tuple[LightPlan, ...]
    channels: tuple[bool, bool, bool]
    needs_V: bool
    problem: Problem | None = field(default=None, compare=False, repr=False)

    # What a derivation shows (the effects called for, why the others are not, the plan in
    # words) is made from the fields when first asked for: a point's colour needs none of it.
    @cached_property
    def effects(self) -> tuple[str, ...]:
        """The effects called for, in EFFECTS order."""
        on = [self.ambient, False, False, False, False, False]  # in EFFECTS order
        for lp in self.lights:  # (a field a light: no getattr by name, no generator a light)
            on[1] = on[1] or lp.diffuse
            on[2] = on[2] or lp.specular
            on[3] = on[3] or lp.attenuation
            on[4] = on[4] or lp.spotlight
            on[5] = on[5] or lp.shadow
        return tuple(e for e, called in zip(EFFECTS, on, strict=True) if called)

    @cached_property
    def skipped(self) -> dict[str, str]:
        """Each effect not called for, and why."""
        effects, lights = self.effects, self.lights
        skipped = {} if self.ambient else {"ambient": "I_a·k_a = 0 in every channel"}
        if not lights:
            skipped["diffuse"] = skipped["specular"] = "the scene has no lights"
            return skipped
        if "diffuse" not in effects:
            skipped["diffuse"] = reason_for(lights, "diffuse_reason")
        if "specular" not in effects:
            skipped["specular"] = reason_for(lights, "specular_reason")
        if "attenuation" not in effects:
            skipped["attenuation"] = "no light declares attenuation"
        if "spotlight" not in effects:
            skipped["spotlight"] = "no light is a spotlight"
        if "shadow" not in effects:
            skipped["shadow"] = "nothing casts a shadow"
        return skipped

    @cached_property
    def sentences(self) -> tuple[str, ...]:
        """The plan in words, for the derivation's opening."""
        return tuple(describe(self.problem, self))


def nonzero(c) -> tuple[bool, bool, bool]:
    """Which of three exact numbers are not 0 (a Fraction's own numerator: ``bool`` of a
    Fraction is a Python call, and a point's plan asks about thirty)."""
    try:
        return (c[0]._numerator != 0, c[1]._numerator != 0, c[2]._numerator != 0)
    except AttributeError:  # ints or floats, in a Problem made by hand
        return (c[0] != 0, c[1] != 0, c[2] != 0)


def product_zero(a, b) -> bool:
    """Whether a ⊙ b = 0 in every channel, for nonzero masks a, b (x·y = 0 iff x = 0 or
    y = 0: no product made)."""
    return not ((a[0] and b[0]) or (a[1] and b[1]) or (a[2] and b[2]))


NAMED_ONE_BY_ONE = 5  # more lights than this are named in runs: "lights 1 to 2000"


def names(indices) -> str:
    """The lights of 0-based ``indices`` (ascending) in words: each by name up to
    NAMED_ONE_BY_ONE of them, else as runs of consecutive lights (a scene of 10,000 lights
    says "lights 1 to 10000", not 10,000 names).

    >>> names([0, 2]), names([0, 1, 2, 3, 4, 5, 9]), names(range(7))
    ('light 1 and light 3', 'lights 1 to 6 and light 10', 'lights 1 to 7')
    """
    indices = list(indices)
    if len(indices) <= NAMED_ONE_BY_ONE:
        items = [f"light {i + 1}" for i in indices]
    else:
        runs: list[list[int]] = []
        for i in indices:
            if runs and i == runs[-1][1] + 1:
                runs[-1][1] = i
            else:
                runs.append([i, i])
        items = [f"light {a + 1}" if a == b else f"lights {a + 1} to {b + 1}" for a, b in runs]
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


RECENT_PLANS: dict[tuple[int, bool], tuple[Problem, Plan]] = {}  # the last few, by identity


def plan_scene(problem: Problem, point: bool = True) -> Plan:
    """Derive the plan; with ``point`` also the exact facts of the problem's one point.

    A problem's plan is made once: the float64 point and its reference (two more shadings)
    ask for the same one, and a plan of 10,000 lights costs 75 ms. The last few are kept by
    identity (the Problem is immutable and kept with its plan, so its id is not reused).

    >>> from phongcalc.input.toml import load_problem
    >>> plan_scene(load_problem("problems/q05-blue-light.toml")).effects
    ()
    >>> plan_scene(load_problem("problems/q08-point-p.toml")).effects
    ('ambient', 'diffuse', 'specular')
    """
    key = (id(problem), point)
    seen = RECENT_PLANS.get(key)
    if seen is not None and seen[0] is problem:
        return seen[1]
    plan = make_plan(problem, point)
    if len(RECENT_PLANS) >= 8:
        RECENT_PLANS.clear()
    RECENT_PLANS[key] = (problem, plan)
    return plan


def make_plan(problem: Problem, point: bool) -> Plan:
    """:func:`plan_scene`, worked out."""
    I_a, k_a = nonzero(problem.I_a), nonzero(problem.k_a)
    k_d, k_s = nonzero(problem.k_d), nonzero(problem.k_s)
    ambient = not product_zero(I_a, k_a)
    light_plans, I_Ls = [], []
    frame = point_frame(problem) if point else None  # N and V, the same for every light
    for i, light in enumerate(problem.lights):
        I_L = nonzero(light.I_L)
        I_Ls.append(I_L)
        light_plans.append(plan_light(problem, i, light, point, (I_L, k_d, k_s), frame))
    # A channel is computed where some product in it is nonzero (x·y ≠ 0 iff x ≠ 0 and y ≠ 0).
    r, g, b = I_a[0] and k_a[0], I_a[1] and k_a[1], I_a[2] and k_a[2]
    needs_V = False
    for lp, I_L in zip(light_plans, I_Ls, strict=True):
        if not lp.included:
            continue
        diffuse, specular = lp.diffuse, lp.specular
        needs_V = needs_V or specular
        r = r or (I_L[0] and ((diffuse and k_d[0]) or (specular and k_s[0])))
        g = g or (I_L[1] and ((diffuse and k_d[1]) or (specular and k_s[1])))
        b = b or (I_L[2] and ((diffuse and k_d[2]) or (specular and k_s[2])))
    return Plan(ambient, tuple(light_plans), (bool(r), bool(g), bool(b)), needs_V, problem)


def reason_for(light_plans, attr: str) -> str:
    reasons = []
    for lp in light_plans:
        why = lp.reason if not lp.included else getattr(lp, attr)
        if why and why not in reasons:
            reasons.append(why)
    return "; ".join(reasons) if reasons else "no light calls for it"


def plan_light(problem: Problem, i: int, light: Light, point: bool, masks=None,
               frame=None) -> LightPlan:
    """One light's part of the plan (``masks``: :func:`nonzero` of I_L, k_d and k_s;
    ``frame``: :func:`point_frame`, made here when not given)."""
    I_L, k_d, k_s = masks or (nonzero(light.I_L), nonzero(problem.k_d), nonzero(problem.k_s))
    # product_zero(), written out: a point's plan asks it of every light.
    diffuse = bool((I_L[0] and k_d[0]) or (I_L[1] and k_d[1]) or (I_L[2] and k_d[2]))
    specular = bool((I_L[0] and k_s[0]) or (I_L[1] and k_s[1]) or (I_L[2] and k_s[2]))
    if not diffuse and not specular:
        why = (
            "k_d = k_s = 0"
            if not any(k_d) and not any(k_s)
            else f"the material absorbs light {i + 1}: I_L·k_d = I_L·k_s = 0 in every channel"
        )
        return LightPlan(i, False, why)
    if light.in_shadow:
        return LightPlan(i, False, f"light {i + 1} is in shadow", shadow=True)
    attenuation, spotlight = light.attenuation is not None, light.spot_direction is not None
    diffuse_reason = (
        None
        if diffuse
        else ("k_d = 0" if not any(k_d) else f"I_L·k_d = 0 in every channel for light {i + 1}")
    )
    specular_reason = (
        None
        if specular
        else ("k_s = 0" if not any(k_s) else f"I_L·k_s = 0 in every channel for light {i + 1}")
    )
    if not point:
        return LightPlan(i, True, None, diffuse, diffuse_reason, specular, specular_reason,
                         attenuation, spotlight)
    facts = point_facts(problem, light, frame)
    if facts.inside_cone is False:
        return LightPlan(i, False, f"P lies outside the cone of spotlight {i + 1}",
                         attenuation=attenuation, spotlight=spotlight, facts=facts)
    gated = gate_changes = zero_power_zero = False
    if specular and problem.gate_specular and facts.N_dot_L_sign <= 0:
        gated = True
        gate_changes = (facts.spec_sign or 0) > 0 or not problem.n
        specular = False
        specular_reason = (
            f"light {i + 1} is behind the surface (N̂·L̂ ≤ 0) and the specular gate is on"
        )
    elif specular and not problem.n and (facts.spec_sign or 0) <= 0:
        zero_power_zero = True
    return LightPlan(i, True, None, diffuse, diffuse_reason, specular, specular_reason,
                     attenuation, spotlight, False, facts, gated, gate_changes, zero_power_zero)


def mirror_direction(N, L) -> tuple:
    """r = 2(N·L)N − (N·N)L, exactly rational: R̂ = 2N̂(N̂·L̂) − L̂ is r/‖r‖ (r is R̂·‖N‖²‖L‖)."""
    NL, NN = dot(N, L), dot(N, N)
    return tuple(2 * NL * n - NN * l for n, l in zip(N, L, strict=True))


def point_facts(problem: Problem, light: Light, frame=None) -> PointFacts:
    """Exact signs at the problem's point: the float filter where its error bound settles them,
    the integers where it does not; a spotlight's cone in rational arithmetic (mpmath for a
    cutoff whose cosine is irrational). ``frame``: :func:`point_frame` (made when not given).

    >>> from phongcalc.input.toml import load_problem
    >>> p = load_problem("problems/q08-point-p.toml")
    >>> point_facts(p, p.lights[0])
    PointFacts(N_dot_L_sign=1, spec_sign=1, mirror=True, half_undefined=False, inside_cone=None)
    """
    frame = frame or point_frame(problem)
    L = problem.light_vector(light)
    whole = None if frame.whole is None else integers_of(L)
    if whole is not None:  # small integers (a lecture's, a variant's): exact at once
        facts = integer_facts(problem, L, (frame.whole[0], whole[0], frame.whole[1]))
    else:
        facts = filtered_facts(problem, L, frame) or integer_facts(problem, L)
    if light.spot_direction is None:
        return facts
    inside = inside_cone(L, light.spot_direction, light.spot_cutoff)
    return PointFacts(facts.N_dot_L_sign, facts.spec_sign, facts.mirror, facts.half_undefined,
                      inside)


class Frame(NamedTuple):
    """What the facts of every light at one point share: N and V as the float filter takes
    them (:func:`~phongcalc.model.arith.float.direction_floats`, None where that cannot be
    had), their absolute values and products, and both as small integers where they are."""

    N: tuple | None
    V: tuple | None
    abs_N: tuple = ()
    abs_V: tuple = ()
    NN: float = 0.0  # N·N
    NV: float = 0.0  # N·V
    aNV: float = 0.0  # |N|·|V|
    VV: float = 0.0  # V·V
    whole: tuple | None = None  # (N, V) as ints: :func:`integers_of`
    max_N: float = 0.0  # max |N|
    max_V: float = 0.0  # max |V|


def point_frame(problem: Problem) -> Frame:
    """:class:`Frame` of the problem's point: made once for its every light."""
    whole = integers_of(problem.N, problem.V)
    N, V = direction_floats(problem.N), direction_floats(problem.V)
    if N is None or V is None:
        return Frame(None, None, whole=whole)
    n0, n1, n2, _ = N
    v0, v1, v2, _ = V
    an0, an1, an2, av0, av1, av2 = abs(n0), abs(n1), abs(n2), abs(v0), abs(v1), abs(v2)
    return Frame(N, V, (an0, an1, an2), (av0, av1, av2), n0 * n0 + n1 * n1 + n2 * n2,
                 n0 * v0 + n1 * v1 + n2 * v2, an0 * av0 + an1 * av1 + an2 * av2,
                 v0 * v0 + v1 * v1 + v2 * v2, whole, max(an0, an1, an2), max(av0, av1, av2))


def filtered_facts(problem: Problem, L_exact, frame: Frame | None = None) -> PointFacts | None:
    """The facts decided in float64 with a rigorous error bound, or None where it does not
    settle them.

    N, V, L are the exact vectors scaled by powers of two (signs unchanged: every test is
    homogeneous) and rounded, each component within a relative u of its exact value. A
    polynomial of degree d in them then moves by at most about d·u·Σ|monomials| from its exact
    value, and its float evaluation adds γ_k·Σ|monomials| (Higham, Thm. 3.1): a value beyond
    32u (degree 2) or 48u (degree 4) of Σ|monomials| has the sign of the exact value.
    """
    frame = frame or point_frame(problem)
    L = direction_floats(L_exact)
    if L is None or frame.N is None:
        return None
    n0, n1, n2, _ = frame.N
    l0, l1, l2, _ = L
    v0, v1, v2, _ = frame.V
    # |x·y| is |x|·|y| exactly (rounding is symmetric): each |component| is taken once.
    an0, an1, an2 = frame.abs_N
    av0, av1, av2 = frame.abs_V
    al0, al1, al2 = abs(l0), abs(l1), abs(l2)
    NL = n0 * l0 + n1 * l1 + n2 * l2
    aNL = an0 * al0 + an1 * al1 + an2 * al2
    if not (NL if NL >= 0 else -NL) > 32 * U * aNL + 1e-300:
        return None
    sNL = 1 if NL > 0 else -1
    NV, aNV = frame.NV, frame.aNV
    if problem.model == "phong":
        # The sign of R̂·V̂ is the sign of r·V = 2(N·L)(N·V) − (N·N)(L·V).
        NN = frame.NN
        LV = l0 * v0 + l1 * v1 + l2 * v2
        rV = 2 * NL * NV - NN * LV
        scale = 2 * aNL * aNV + NN * (al0 * av0 + al1 * av1 + al2 * av2)
        if not abs(rV) > 48 * U * scale + 1e-300:  # (underflow counts far below 1e-300)
            return None
        if rV < 0:
            return SETTLED[sNL, -1]
        # R̂ = V̂ exactly only when r ∥ V: unless r×V is far from 0, the exact test.
        r0, r1, r2 = 2 * NL * n0 - NN * l0, 2 * NL * n1 - NN * l1, 2 * NL * n2 - NN * l2
        c = max(abs(r1 * v2 - r2 * v1), abs(r2 * v0 - r0 * v2), abs(r0 * v1 - r1 * v0))
        size = 2 * aNL * frame.max_N + NN * max(al0, al1, al2)
        if c <= 256 * U * size * frame.max_V + 1e-300:
            return None
        return SETTLED[sNL, 1]
    # Blinn-Phong: N̂·Ĥ > 0 needs an exact look at Ĥ ∥ N̂ and at L̂ = −V̂; only the case where
    # both cosines are clearly negative (no highlight) is decided here.
    if sNL < 0 and NV < 0 and abs(NV) > 32 * U * aNV + 1e-300:
        LV = l0 * v0 + l1 * v1 + l2 * v2
        cross_size = max(abs(l1 * v2 - l2 * v1), abs(l2 * v0 - l0 * v2), abs(l0 * v1 - l1 * v0))
        LL, VV = l0 * l0 + l1 * l1 + l2 * l2, frame.VV
        if not (LV < 0 and cross_size <= 64 * U * math.sqrt(LL * VV)):
            return SETTLED[-1, -1]
    return None


# The facts the float filter settles, made once (a named tuple is immutable: one serves all).
SETTLED = {(a, b): PointFacts(a, b) for a in (1, -1) for b in (1, -1)}


WHOLE = 1 << 60  # integer components below this: the integer facts cost less than the filter


def integers_of(*vectors) -> tuple | None:
    """The vectors' components as ints where every one is a Fraction with denominator 1 and
    below :data:`WHOLE` in size (a few products of such ints cost less than the float filter's
    roundings and bounds), else None."""
    out = []
    try:
        for a, b, c in vectors:
            if a._denominator != 1 or b._denominator != 1 or c._denominator != 1:
                return None
            x, y, z = a._numerator, b._numerator, c._numerator
            if not (-WHOLE < x < WHOLE and -WHOLE < y < WHOLE and -WHOLE < z < WHOLE):
                return None
            out.append((x, y, z))
    except (AttributeError, TypeError, ValueError):  # ints, floats or None (made by hand)
        return None
    return tuple(out)


def integers(v) -> tuple[int, int, int]:
    """v times the positive integer that clears its denominators: the same direction, so
    every sign and parallelism test is unchanged (each is homogeneous)."""
    a, b, c = (Fraction(x) for x in v)
    da, db, dc = a.denominator, b.denominator, c.denominator
    m = da if da == db == dc else math.lcm(da, db, dc)
    return (a.numerator * (m // da), b.numerator * (m // db), c.numerator * (m // dc))


def integer_facts(problem: Problem, L_exact, whole=None) -> PointFacts:
    """The facts in integers (exact, and many times faster than fractions): the sign of N̂·L̂
    is the sign of N·L, of R̂·V̂ that of r·V with r = 2(N·L)N − (N·N)L (R̂ = r/‖r‖), of N̂·Ĥ that
    of N·L/‖L‖ + N·V/‖V‖; R̂ = V̂ exactly when r ∥ V, Ĥ ∥ N̂ when L×N/‖L‖ + V×N/‖V‖ = 0.
    (``whole``: N, L and V already as ints, :func:`integers_of`.)"""
    if whole is not None:
        N, L, V = whole
    else:
        N, V, L = integers(problem.N), integers(problem.V), integers(L_exact)
    NL = int_dot(N, L)
    if problem.model == "phong":
        NN = int_dot(N, N)
        r = (2 * NL * N[0] - NN * L[0], 2 * NL * N[1] - NN * L[1], 2 * NL * N[2] - NN * L[2])
        rV = int_dot(r, V)  # R̂ = r/‖r‖
        mirror = rV > 0 and not any(cross(r, V))
        return PointFacts(sign(NL), sign(rV), mirror, False)
    LV, LL, VV, NV = int_dot(L, V), int_dot(L, L), int_dot(V, V), int_dot(N, V)
    if LV < 0 and not any(cross(L, V)):
        return PointFacts(sign(NL), 0, False, True)
    s = sign_of_sum_of_roots(NL, LL, NV, VV)
    c1, c2 = cross(L, N), cross(V, N)
    parallel = (not any(cross(c1, c2)) and int_dot(c1, c2) <= 0
                and int_dot(c1, c1) * VV == int_dot(c2, c2) * LL)
    return PointFacts(sign(NL), s, parallel and s > 0, False)


def int_dot(a, b) -> int:
    """a·b of integer vectors (:func:`phongcalc.problem.dot` is for Fractions)."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


# cos² of the cutoffs whose cosine is a square root of a rational (Niven's theorem: no others).
RATIONAL_COS_SQUARED = {
    0: Fraction(1),
    30: Fraction(3, 4),
    45: Fraction(1, 2),
    60: Fraction(1, 4),
    90: Fraction(0),
}


def inside_cone(L: Vec, D: Vec, cutoff: Fraction) -> bool:
    """Whether −L̂·D̂ ≥ cos(cutoff): the point is inside the spotlight's cone (OpenGL)."""
    if cutoff == 180:
        return True
    x_num = -dot(L, D)  # −L̂·D̂ = x_num / √(L·L D·D)
    den = dot(L, L) * dot(D, D)
    if cutoff in RATIONAL_COS_SQUARED:
        c2 = RATIONAL_COS_SQUARED[int(cutoff)]
        if c2 == 0:
            return x_num >= 0
        return x_num > 0 and x_num * x_num >= c2 * den
    import mpmath

    ctx = mpmath.MPContext()
    ctx.dps = 60
    x = (
        ctx.mpf(x_num.numerator)
        / x_num.denominator
        / ctx.sqrt(ctx.mpf(den.numerator) / den.denominator)
    )
    return bool(x >= ctx.cos(ctx.radians(ctx.mpf(cutoff.numerator) / cutoff.denominator)))


def describe(problem: Problem, plan: Plan) -> list[str]:
    """The plan in words, for the derivation's opening."""
    calls = []
    if plan.ambient:
        calls.append("ambient")
    diffuse = [lp.index for lp in plan.lights if lp.diffuse]
    specular = [lp.index for lp in plan.lights if lp.specular]
    if diffuse:
        calls.append(f"diffuse from {names(diffuse)}")
    if specular:
        calls.append(f"specular from {names(specular)}")
    for effect in ("attenuation", "spotlight"):
        which = [lp.index for lp in plan.lights if lp.included and getattr(lp, effect)]
        if which:
            calls.append(f"{effect} of {names(which)}")
    opening = "This scene calls for: " + ("; ".join(calls) if calls else "nothing at all")
    dropped = {lp.reason for lp in plan.lights if not lp.included}
    skips = [
        f"no {e}, since {why}"
        for e, why in plan.skipped.items()
        if e in ("ambient", "diffuse", "specular") and why not in dropped
    ]
    sentences = [opening + ("; " + "; ".join(skips) if skips else "") + "."]
    for lp in plan.lights:
        if not lp.included:
            sentences.append(f"Light {lp.index + 1} drops out: {lp.reason}.")
    off = [CHANNELS[c] for c in range(3) if not plan.channels[c]]
    if off and any(plan.channels):
        which = " and ".join(off)
        verb = "is" if len(off) == 1 else "are"
        sentences.append(f"Channel {which} {verb} zero in every product, so not computed.")
    elif not any(plan.channels):
        sentences.append("Every product is zero in every channel: the answer is black.")
    if not plan.needs_V and problem.lights:
        sentences.append("V is not needed: nothing here is specular.")
    return sentences
