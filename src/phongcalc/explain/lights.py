"""The steps of one light: its direction, the diffuse term, the mirror direction, the highlight.

Each function adds the steps of one part of the lecture's formula for one light to a
:class:`~phongcalc.explain.steps.Builder` (``b``), in the order the lecture takes them;
:func:`light_steps` calls them in turn. Every step keeps the numbers it puts in as
:class:`~phongcalc.explain.values.Arg` values; its formula is the printers'.
"""

from __future__ import annotations

from phongcalc.explain.values import Arg, Value
from phongcalc.model.engine import LightShading, Shading, spot
from phongcalc.printers.numbers import fraction_text, g4, triple_text
from phongcalc.printers.shown import relation


class LightContext:
    """What the steps of one light share: the builder, the light and its records, and the tag
    after each title (`` (light 2)`` where there is more than one light)."""

    __slots__ = ("b", "shading", "rec", "ref", "i", "light", "tag")

    def __init__(self, b, shading: Shading, rec: LightShading, ref: LightShading | None):
        self.b, self.shading, self.rec, self.ref = b, shading, rec, ref
        self.i = rec.index
        lights = shading.problem.lights
        self.light = lights[self.i]
        self.tag = f" (light {self.i + 1})" if len(lights) > 1 else ""

    def ref_of(self, name: str):
        return self.ref and getattr(self.ref, name, None)

    def add(self, key, title, x, kind, args=(), notes=(), ref=None, form=()) -> Value:
        """A step of this light, titled with its tag, its error against ``ref`` (a name of
        the reference's LightShading, ``key``'s own by default)."""
        ref_x = None if self.ref is None else getattr(self.ref, ref or key, None)
        return self.b.add(key, title + self.tag, x, kind, ref_x, args, notes, self.i, form)

    def skip(self, key, title, why):
        self.b.skip(key, title + self.tag, why, light=self.i)


# The symbol of max(0, ·)^n of each cosine (a string made once, not at each light)
SPEC_FACTOR_SYMBOLS = {sym: f"max(0, {sym})^n" for sym in ("R̂·V̂", "N̂·Ĥ")}


def light_steps(b, shading: Shading, rec: LightShading, ref: LightShading | None):
    """The steps of one light, in the lecture's order; a light the plan drops is one step."""
    c = LightContext(b, shading, rec, ref)
    lp = rec.plan
    if not lp.included:
        why = lp.reason
        if lp.facts is not None and lp.facts.inside_cone is False:
            why += ": " + outside_cone_steps(c)
        elif lp.shadow:
            why += shadow_reason(c)
        else:  # the material absorbs it: the products that are 0
            p = shading.problem
            why += (f" (I_L = {triple_text(c.light.I_L)}, k_d = {triple_text(p.k_d)}, "
                    f"k_s = {triple_text(p.k_s)})")
        b.skip("light", f"Light {c.i + 1}", why, light=c.i)
        return
    # L̂ and N̂·L̂ are put into several steps: each Arg made once
    L_hat = Arg("L_hat", "L̂", direction_steps(c))
    N_dot_L = Arg("N_dot_L", "N̂·L̂", incidence_step(c, L_hat))
    factors: tuple[Arg, ...] = ()  # f_att, f_spot: they scale the diffuse and the specular term
    if lp.attenuation:
        factors += (attenuation_step(c),)
    if lp.spotlight:
        factors += (spotlight_steps(c, L_hat),)
    I_L = b.given_arg("I_L", "I_L", c.light.I_L, "colour")
    diffuse_step(c, I_L, N_dot_L, factors)
    if not lp.specular:
        why = lp.specular_reason
        if lp.gated:  # the number that closes the gate
            why = (f"N̂·L̂ {relation(N_dot_L.value)} ≤ 0: light {c.i + 1} is behind the surface, "
                   "and the specular gate is on")
        if lp.gated and lp.gate_changes:
            why += (
                "; this changes the answer: the bare lecture formula (gate_specular = false) "
                "would give a highlight here"
            )
        c.skip("specular", "Specular term", why)
        return
    specular_steps(c, I_L, L_hat, N_dot_L, factors)


def shadow_reason(c: LightContext) -> str:
    """Why a light is in shadow at P: the occluder the ray from P toward it meets first and
    where (t along L̂, in float64 as the picture's shadow test takes it), or the problem's
    own ``in_shadow = true``."""
    import math

    p = c.shading.problem
    hits = []
    if p.occluders:
        import numpy as np

        from phongcalc.model.samples import ray_sphere

        L = [float(x) for x in p.light_vector(c.light)]
        length = math.sqrt(sum(x * x for x in L))
        P, d = np.array([[float(x) for x in p.P]]), np.array([[x / length for x in L]])
        for k, occ in enumerate(p.occluders):
            t = float(ray_sphere(P, d, [float(x) for x in occ.center], float(occ.radius))[0])
            if math.isfinite(t):
                hits.append((t, k))
    if not hits:
        return " (the problem gives in_shadow = true)"
    t, k = min(hits)
    before = f", before the light at ‖L‖ = {g4(length)}" if c.light.position is not None else ""
    return f": the ray from P toward it meets occluder {k + 1} at t = {g4(t)}{before}"


def direction_steps(c: LightContext, L_hat=None) -> Value:
    """L = position − P for a point light, then L̂ = L / ‖L‖ (``L_hat``: its Value, for a
    light the engine computed nothing for)."""
    p, fmt, light = c.shading.problem, c.b.fmt, c.light
    L = p.light_vector(light)
    if light.position is not None:
        # L = position − P is exact whatever the precision: both are numbers of the problem.
        L_given = c.add("L", "Direction toward the light", fmt.given(L, "vector"), "vector",
                        (Arg("position", "position", fmt.given(light.position, "vector")),
                         Arg("P", "P", fmt.given(p.P, "vector"))))
    else:
        L_given = fmt.given(L, "vector")
    return c.add("L_hat", "Normalize the direction toward the light",
                 c.rec.L_hat if L_hat is None else L_hat, "vector",
                 (Arg("L", "L", L_given), Arg("norm_L", "‖L‖", fmt.norm(L))))


def incidence_step(c: LightContext, L_hat: Arg) -> Value:
    """N̂·L̂, the cosine of the angle of incidence (before max(0, ·))."""
    facts = c.rec.plan.facts
    value = c.b.fmt.value(c.rec.N_dot_L_raw, "scalar", c.ref_of("N_dot_L_raw"))
    notes = []
    sign = facts.N_dot_L_sign if facts else None
    if sign is not None and sign <= 0:
        where = "grazes the surface" if sign == 0 else "is behind the surface"
        notes.append(f"N̂·L̂ {relation(value)} ≤ 0, so max(0, N̂·L̂) = 0: the light {where}, "
                     "so it gives no diffuse light.")
    return c.add("N_dot_L", "Cosine of the angle of incidence", value, "scalar",
                 (c.b.shared_arg("N_hat", "N̂"), L_hat), notes)


def attenuation_step(c: LightContext) -> Arg:
    """d = ‖L‖, the distance to the light; then f_att = 1/(a + b·d + c·d²)."""
    fmt, light = c.b.fmt, c.light
    L = c.shading.problem.light_vector(light)
    d = c.add("distance", "Distance to the light", c.rec.distance, "scalar",
              (Arg("L", "L", fmt.given(L, "vector")),))
    a, b, cc = light.attenuation
    f_att = c.add("attenuation", "Distance attenuation", c.rec.attenuation, "scalar",
                  (Arg("a", "a", fmt.given(a, "scalar")), Arg("b", "b", fmt.given(b, "scalar")),
                   Arg("c", "c", fmt.given(cc, "scalar")), Arg("d", "d", d)))
    return Arg("f_att", "f_att", f_att)


def outside_cone_steps(c: LightContext) -> str:
    """The steps that drop a spotlight whose cone leaves P out (L̂, −L̂·D̂ and f_spot = 0),
    and the comparison that does, for the skipped light's reason. The engine computes nothing
    for a light the plan drops: its own :func:`~phongcalc.model.engine.spot` gives the numbers
    shown, in the derivation's arithmetic (and the reference's, for their errors)."""
    L = c.shading.problem.light_vector(c.light)

    def spot_of(shading):
        ar = shading.arith
        with ar.context():
            v = ar.vector(L, direction=True)
            return (ar.normalize(v), *spot(ar, c.light, v, c.rec.plan.facts))

    mine = spot_of(c.shading)
    ref = spot_of(c.b.reference) if c.b.reference is not None else (None, None, None)
    fmt = c.b.fmt
    L_hat = Arg("L_hat", "L̂", direction_steps(c, fmt.value(mine[0], "vector", ref[0])))
    spot_cos = fmt.value(mine[1], "scalar", ref[1])
    spotlight_steps(c, L_hat, spot_cos, fmt.value(mine[2], "scalar", ref[2]))
    shown = {a.name: a.value for a in c.b.steps[-1].args}  # the spot step's own numbers
    return cone_comparison(shown["spot_cos"], c.light.spot_cutoff, shown["cos_cutoff"], "<")


def cone_comparison(spot_cos: Value, cutoff, cos_cut: Value, op: str) -> str:
    """``−L̂·D̂ ≈ 0.8944 < cos 20° ≈ 0.9397``: the comparison that puts P in or out of a cone."""
    return f"−L̂·D̂ {relation(spot_cos)} {op} cos {fraction_text(cutoff)}° {relation(cos_cut)}"


def spotlight_steps(c: LightContext, L_hat: Arg, spot_cos=None, f_spot=None) -> Arg:
    """−L̂·D̂, then f_spot = max(0, −L̂·D̂)^e inside the cone (0 outside, 1 for 180°)."""
    fmt, light = c.b.fmt, c.light
    D = light.spot_direction
    spot_cos = c.add("spot_cos", "Angle from the spotlight's axis",
                     c.rec.spot_cos if spot_cos is None else spot_cos, "scalar",
                     (L_hat, Arg("D", "D", fmt.given(D, "vector")),
                      Arg("norm_D", "‖D‖", fmt.norm(D))))
    cutoff = light.spot_cutoff
    cos_cut = fmt.value(c.shading.arith.cos_degrees(cutoff), "scalar")
    facts = c.rec.plan.facts
    inside = facts.inside_cone if facts else None
    args = (
        Arg("spot_cos", "−L̂·D̂", spot_cos),
        Arg("cos_cutoff", f"cos {fraction_text(cutoff)}°", cos_cut),
        Arg("e", "e", fmt.given(light.spot_exponent, "scalar")),
    )
    if cutoff == 180:  # OpenGL 2.1 §2.14.1: a cutoff of 180° is no spotlight at all
        note = "spot_cutoff = 180° is no spotlight (OpenGL): f_spot = 1 whatever −L̂·D̂ and e."
        case = "no_cone"
    elif inside is False:
        note = (cone_comparison(spot_cos, cutoff, cos_cut, "<")
                + ": the point is outside the cone, so the spotlight gives it no light.")
        case = "outside"
    else:
        note = cone_comparison(spot_cos, cutoff, cos_cut, "≥") + ": the point is inside the cone."
        case = "inside"
    f_spot = c.add("spot", "Spotlight factor", c.rec.spot if f_spot is None else f_spot,
                   "scalar", args, (note,), form=(case,))
    return Arg("f_spot", "f_spot", f_spot)


def diffuse_step(c: LightContext, I_L: Arg, N_dot_L: Arg, factors: tuple[Arg, ...]) -> None:
    """I_L·k_d·max(0, N̂·L̂), times f_att and f_spot where the light has them."""
    lp = c.rec.plan
    if not lp.diffuse:
        c.skip("diffuse", "Diffuse term", lp.diffuse_reason)
        return
    k_d = c.b.given_arg("k_d", "k_d", c.shading.problem.k_d, "colour")
    c.add("diffuse", "Diffuse term", c.rec.diffuse, "colour", (I_L, k_d, N_dot_L, *factors))


def specular_steps(c, I_L: Arg, L_hat: Arg, N_dot_L: Arg, factors: tuple[Arg, ...]) -> None:
    """R̂ (or Ĥ), the cosine R̂·V̂ (or N̂·Ĥ), its power and the specular term."""
    p, fmt, rec = c.shading.problem, c.b.fmt, c.rec
    facts = rec.plan.facts
    if p.model == "phong":
        key, sym, pair = mirror_step(c, L_hat, N_dot_L)
    else:
        key, sym, pair = half_vector_step(c, L_hat)
    notes = []
    spec_value = fmt.near_one(rec.spec_dot_raw, getattr(rec, "spec_gap", None),
                              c.ref_of("spec_dot_raw"))
    if spec_value is None:
        spec_value = fmt.value(rec.spec_dot_raw, "scalar", c.ref_of("spec_dot_raw"))
    if facts and facts.mirror:
        notes.append(f"{sym} = 1 exactly: the eye looks straight along the mirror direction.")
    elif facts and (facts.spec_sign or 0) <= 0:
        notes.append(f"{sym} {relation(spec_value)} ≤ 0, so max(0, {sym}) = 0: the eye is "
                     "outside the highlight's half-space.")
    title = ("Cosine of the angle to the mirror direction" if p.model == "phong"
             else "Cosine of the angle between N̂ and the half vector")
    spec_cos = c.add(key, title, spec_value, "scalar", pair, notes)
    # Raise to the shininess n: max(0, R̂·V̂)^n
    notes = []
    if rec.plan.zero_power_zero:
        notes.append(
            "n = 0 and max(0, ·) = 0: phongcalc takes 0^0 = 1 (IEEE 754 pow, C, Python "
            "and numpy do), so the specular term is I_L·k_s wherever the gate lets it "
            "through."
        )
    bare_highlight = facts and ((facts.spec_sign or 0) > 0 or p.n == 0)
    if not p.gate_specular and facts and facts.N_dot_L_sign <= 0 and bare_highlight:
        notes.append(
            "gate_specular = false: the bare lecture formula gives a highlight even though "
            "the light is behind the surface."
        )
    form = (key,)
    factor = c.add("spec_factor", "Raise to the shininess n", rec.spec_factor, "scalar",
                   (Arg(key, sym, spec_cos), c.b.given_arg("n", "n", p.n, "scalar")), notes,
                   form=form)
    # The specular term: I_L·k_s·max(0, R̂·V̂)^n
    c.add("specular", "Specular term", rec.specular, "colour",
          (I_L, c.b.given_arg("k_s", "k_s", p.k_s, "colour"),
           Arg("spec_factor", SPEC_FACTOR_SYMBOLS[sym], factor), *factors), form=form)


def mirror_step(c: LightContext, L_hat: Arg, N_dot_L: Arg):
    """Reflect L̂ about N̂: R̂ = 2N̂(N̂·L̂) − L̂; the cosine to take is then R̂·V̂."""
    b = c.b
    R_hat = c.add("R_hat", "Reflect L̂ about N̂", c.rec.R_hat, "vector",
                  (b.shared_arg("N_hat", "N̂"), N_dot_L, L_hat))
    return "R_dot_V", "R̂·V̂", (Arg("R_hat", "R̂", R_hat), b.shared_arg("V_hat", "V̂"))


def half_vector_step(c: LightContext, L_hat: Arg):
    """Blinn-Phong's half vector Ĥ = (L̂ + V̂) / ‖L̂ + V̂‖; the cosine to take is then N̂·Ĥ."""
    facts = c.rec.plan.facts
    notes = []
    if facts and facts.half_undefined:
        notes.append(
            "L̂ = −V̂, so L̂ + V̂ = 0 and Ĥ is undefined; phongcalc takes N̂·Ĥ = 0 (no highlight)."
        )
    H_hat = c.add("H_hat", "Half vector between L̂ and V̂", c.rec.H_hat, "vector",
                  (L_hat, c.b.shared_arg("V_hat", "V̂")), notes)
    return "N_dot_H", "N̂·Ĥ", (c.b.shared_arg("N_hat", "N̂"), Arg("H_hat", "Ĥ", H_hat))
