"""The effect plan: what a scene calls for, decided exactly before anything is computed.

Two parts. The scene part depends on the material and the lights only, so it holds for every
point of an image too: which terms, which lights, which RGB channels, whether V is needed. The
point part holds exact facts about one point's geometry, decided in rational arithmetic from the
problem's exact decimals (the sign of N̂·L̂ is the sign of N·L; the sign of R̂·V̂ is the sign of
r·V with r = 2(N·L)N − (N·N)L), so no rounding can put a decision on the wrong side.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

from phongcalc.problem import Light, Problem, Vec, cross, dot

EFFECTS = ("ambient", "diffuse", "specular", "attenuation", "spotlight", "shadow")
CHANNELS = ("r", "g", "b")


def sign(x: Fraction) -> int:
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


@dataclass(frozen=True)
class PointFacts:
    """Exact facts about one light at one point."""

    N_dot_L_sign: int
    spec_sign: int | None = None  # sign of R̂·V̂ (Phong) or N̂·Ĥ (Blinn-Phong)
    mirror: bool = False  # R̂ = V̂ (Phong) or Ĥ = N̂ (Blinn-Phong) exactly
    half_undefined: bool = False  # Blinn-Phong with L̂ = −V̂
    inside_cone: bool | None = None


@dataclass(frozen=True)
class LightPlan:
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


@dataclass(frozen=True)
class Plan:
    """The effect plan of a scene (and, for one point, its exact facts)."""

    ambient: bool
    lights: tuple[LightPlan, ...]
    channels: tuple[bool, bool, bool]
    needs_V: bool
    effects: tuple[str, ...]
    skipped: dict[str, str] = field(default_factory=dict)
    sentences: tuple[str, ...] = ()


def product_zero(a, b) -> bool:
    return all(x * y == 0 for x, y in zip(a, b, strict=True))


def names(indices) -> str:
    items = [f"light {i + 1}" for i in indices]
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def plan_scene(problem: Problem, point: bool = True) -> Plan:
    """Derive the plan; with ``point`` also the exact facts of the problem's one point.

    >>> from phongcalc.input.toml import load_problem
    >>> plan_scene(load_problem("problems/q05-blue-light.toml")).effects
    ()
    >>> plan_scene(load_problem("problems/q08-point-p.toml")).effects
    ('ambient', 'diffuse', 'specular')
    """
    ambient = not product_zero(problem.I_a, problem.k_a)
    light_plans = []
    for i, light in enumerate(problem.lights):
        light_plans.append(plan_light(problem, i, light, point))
    included = [lp for lp in light_plans if lp.included]
    channels = tuple(
        problem.I_a[c] * problem.k_a[c] != 0
        or any(
            (lp.diffuse and problem.lights[lp.index].I_L[c] * problem.k_d[c] != 0)
            or (lp.specular and problem.lights[lp.index].I_L[c] * problem.k_s[c] != 0)
            for lp in included
        )
        for c in range(3)
    )
    needs_V = any(lp.specular for lp in included)
    effects, skipped = [], {}
    if ambient:
        effects.append("ambient")
    else:
        skipped["ambient"] = "I_a·k_a = 0 in every channel"
    for effect in ("diffuse", "specular", "attenuation", "spotlight", "shadow"):
        if any(getattr(lp, effect) for lp in light_plans):
            effects.append(effect)
    if not problem.lights:
        skipped["diffuse"] = skipped["specular"] = "the scene has no lights"
    else:
        if "diffuse" not in effects:
            skipped["diffuse"] = reason_for(light_plans, "diffuse_reason")
        if "specular" not in effects:
            skipped["specular"] = reason_for(light_plans, "specular_reason")
        if "attenuation" not in effects:
            skipped["attenuation"] = "no light declares attenuation"
        if "spotlight" not in effects:
            skipped["spotlight"] = "no light is a spotlight"
        if "shadow" not in effects:
            skipped["shadow"] = "nothing casts a shadow"
    plan = Plan(ambient, tuple(light_plans), channels, needs_V, tuple(effects), skipped)
    return Plan(**{**plan.__dict__, "sentences": tuple(describe(problem, plan))})


def reason_for(light_plans, attr: str) -> str:
    reasons = []
    for lp in light_plans:
        why = lp.reason if not lp.included else getattr(lp, attr)
        if why and why not in reasons:
            reasons.append(why)
    return "; ".join(reasons) if reasons else "no light calls for it"


def plan_light(problem: Problem, i: int, light: Light, point: bool) -> LightPlan:
    k_d, k_s = problem.k_d, problem.k_s
    diffuse = not product_zero(light.I_L, k_d)
    specular = not product_zero(light.I_L, k_s)
    base = dict(
        index=i,
        attenuation=light.attenuation is not None,
        spotlight=light.spot_direction is not None,
    )
    if not diffuse and not specular:
        why = (
            "k_d = k_s = 0"
            if not any(k_d) and not any(k_s)
            else f"the material absorbs light {i + 1}: I_L·k_d = I_L·k_s = 0 in every channel"
        )
        return LightPlan(included=False, reason=why, index=i)
    if light.in_shadow:
        return LightPlan(included=False, reason=f"light {i + 1} is in shadow", index=i, shadow=True)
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
        return LightPlan(
            included=True,
            diffuse=diffuse,
            specular=specular,
            diffuse_reason=diffuse_reason,
            specular_reason=specular_reason,
            **base,
        )
    facts = point_facts(problem, light)
    if facts.inside_cone is False:
        return LightPlan(
            included=False,
            reason=f"P lies outside the cone of spotlight {i + 1}",
            facts=facts,
            **base,
        )
    gated = gate_changes = zero_power_zero = False
    if specular and problem.gate_specular and facts.N_dot_L_sign <= 0:
        gated = True
        gate_changes = (facts.spec_sign or 0) > 0 or problem.n == 0
        specular = False
        specular_reason = (
            f"light {i + 1} is behind the surface (N̂·L̂ ≤ 0) and the specular gate is on"
        )
    elif specular and problem.n == 0 and (facts.spec_sign or 0) <= 0:
        zero_power_zero = True
    return LightPlan(
        included=True,
        diffuse=diffuse,
        specular=specular,
        facts=facts,
        diffuse_reason=diffuse_reason,
        specular_reason=specular_reason,
        gated=gated,
        gate_changes=gate_changes,
        zero_power_zero=zero_power_zero,
        **base,
    )


def mirror_direction(N, L) -> tuple:
    """r = 2(N·L)N − (N·N)L, exactly rational: R̂ = 2N̂(N̂·L̂) − L̂ is r/‖r‖ (r is R̂·‖N‖²‖L‖)."""
    NL, NN = dot(N, L), dot(N, N)
    return tuple(2 * NL * n - NN * l for n, l in zip(N, L, strict=True))


def point_facts(problem: Problem, light: Light) -> PointFacts:
    """Exact signs at the problem's point, in rational arithmetic."""
    N, V, L = problem.N, problem.V, problem.light_vector(light)
    LL, VV = dot(L, L), dot(V, V)
    NL = dot(N, L)
    inside = None
    if light.spot_direction is not None:
        inside = inside_cone(L, light.spot_direction, light.spot_cutoff)
    if problem.model == "phong":
        r = mirror_direction(N, L)  # R̂ = r/‖r‖
        rV = dot(r, V)
        mirror = rV > 0 and not any(cross(r, V))
        return PointFacts(sign(NL), sign(rV), mirror, False, inside)
    NV = dot(N, V)
    half_undefined = dot(L, V) < 0 and not any(cross(L, V))
    if half_undefined:
        return PointFacts(sign(NL), 0, False, True, inside)
    s = sign_of_sum_of_roots(NL, LL, NV, VV)
    c1, c2 = cross(L, N), cross(V, N)
    # Ĥ ∥ N̂ exactly when L×N/‖L‖ + V×N/‖V‖ = 0.
    parallel = not any(cross(c1, c2)) and dot(c1, c2) <= 0 and dot(c1, c1) * VV == dot(c2, c2) * LL
    return PointFacts(sign(NL), s, parallel and s > 0, False, inside)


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
