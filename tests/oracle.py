"""The one independent high-precision reference the tests share: the Phong model in mpmath.

    I = I_a·k_a + Σ_L att·spot·[ I_L·k_d·max(0, N̂·L̂) + I_L·k_s·max(0, R̂·V̂)^n ],
    R̂ = 2N̂(N̂·L̂) − L̂   (Blinn-Phong: N̂·Ĥ with Ĥ = normalize(L̂ + V̂) in place of R̂·V̂)

per RGB channel, then I = min(1, max(0, I_unclamped)) for display, evaluated at ``digits``
significant digits (:data:`DIGITS` = 60 unless asked) straight from the scene's exact decimals.

README's conventions, stated once here: ``L`` points from the surface point toward the light,
``V`` toward the eye, ``N`` away from the surface, none of them of unit length; a point light has
L = position − P and, with ``attenuation = (a, b, c)``, the factor 1/(a + b·d + c·d²), d = ‖L‖;
a spotlight (OpenGL 2.1 §2.14.1) the factor max(0, −L̂·D̂)^e inside its cone −L̂·D̂ ≥ cos(cutoff),
0 outside, and 1 for a cutoff of 180 (no spotlight); the specular gate (no highlight where
N̂·L̂ ≤ 0) unless ``gate_specular = false``; 0^0 = 1 (IEEE 754 pow: n = 0 makes the specular
factor 1 wherever the gate lets it through); Ĥ is undefined where L̂ = −V̂, and N̂·Ĥ = 0 there; a
light ``in_shadow`` adds nothing.

The signs that choose a branch are decided exactly, on the fractions, never on rounded values:
N·L > 0 for max(0, N̂·L̂) and the gate; r·V > 0 with r = 2(N·L)N − (N·N)L (so R̂ = r/(‖N‖²‖L‖))
for max(0, R̂·V̂); N·L/‖L‖ + N·V/‖V‖ > 0 for max(0, N̂·Ĥ); L = −t·V for an undefined Ĥ; and the
cone's boundary where cos²(cutoff) is rational (0°, 30°, 45°, 60°, 90°).

Independent of: all of phongcalc. This module imports nothing from it; the engine, the plan,
the arithmetics (float, Decimal, mp, surds, sympy), the batch kernel, the steps and the printers
are what it checks. A scene comes from a problem file read here with :mod:`tomllib`
(:func:`from_toml`, not phongcalc's loader), from a Problem's exact fields (:func:`from_problem`:
the loader's plain data, read by attribute name), or from a plain dict of decimal strings
(:func:`from_spec`, the form the seeded random tests generate). :func:`shade` takes any of them.

Arithmetic on the values returned is mpmath's: do it in :data:`mp` (60 digits, a context of its
own that no test's ``mpmath.mp.dps = …`` changes), inside ``mp.workdps(d)`` for more.

>>> point_P = {"I_a": ["0.2"] * 3, "k_a": ["0.6", "0.6", "0"], "k_d": ["0.6", "0.6", "0"],
...            "k_s": ["0.5", "0.5", "0"], "n": "50", "N": ["-2", "0", "2"],
...            "V": ["0", "0", "10"], "lights": [{"I_L": ["1"] * 3, "L": ["-10", "0", "0"]}]}
>>> truth = shade(point_P)  # lecture Q8: I = 31/50 + 3√2/10, clamped to [1, 1, 0]
>>> mp.nstr(truth.I_unclamped[0], 20), [float(x) for x in truth.I]
('1.0442640687119285146', [1.0, 1.0, 0.0])
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, replace
from decimal import Decimal
from fractions import Fraction
from pathlib import Path

import mpmath

DIGITS = 60
mp = mpmath.MPContext()
mp.dps = DIGITS

Triple = tuple[Fraction, Fraction, Fraction]


# The scene: exact fractions, whatever it was read from -------------------------------------------
@dataclass(frozen=True)
class Lamp:
    """One light: ``I_L`` and a direction ``L`` or a ``position`` (then L = position − P)."""

    I_L: Triple
    L: Triple | None = None
    position: Triple | None = None
    attenuation: Triple | None = None
    spot_direction: Triple | None = None
    spot_cutoff: Fraction | None = None
    spot_exponent: Fraction = Fraction(0)
    in_shadow: bool = False


@dataclass(frozen=True)
class Scene:
    """One surface point to shade. ``V`` is given, or ``eye`` and ``P`` (then V = eye − P)."""

    I_a: Triple
    k_a: Triple
    k_d: Triple
    k_s: Triple
    n: Fraction
    N: Triple
    lights: tuple[Lamp, ...] = ()
    V: Triple | None = None
    P: Triple | None = None
    eye: Triple | None = None
    model: str = "phong"
    gate: bool = True

    def at(self, P) -> Scene:
        """The same scene at another surface point (a sweep's sample); V follows if eye is set."""
        return replace(self, P=vector(P))

    def view(self) -> Triple:
        """V, or eye − P."""
        if self.V is not None:
            return self.V
        return sub(self.eye, self.P)

    def light_vector(self, lamp: Lamp) -> Triple:
        """L, or position − P."""
        return lamp.L if lamp.L is not None else sub(lamp.position, self.P)


def exact(x) -> Fraction:
    """A number as a Fraction: int, Fraction, Decimal, a decimal string, or a float (its exact
    binary value: write decimals as strings)."""
    if isinstance(x, bool):
        raise TypeError(f"{x!r} is no number")
    return Fraction(x)


def vector(v) -> Triple | None:
    return None if v is None else tuple(exact(x) for x in v)


def colour(v) -> Triple:
    """A colour as (r, g, b); one number is grey."""
    return vector(v) if isinstance(v, list | tuple) else (exact(v),) * 3


def lamp_of(light: Mapping) -> Lamp:
    cutoff = light.get("spot_cutoff")
    return Lamp(
        I_L=colour(light["I_L"]),
        L=vector(light.get("L")),
        position=vector(light.get("position")),
        attenuation=vector(light.get("attenuation")),
        spot_direction=vector(light.get("spot_direction")),
        spot_cutoff=None if cutoff is None else exact(cutoff),
        spot_exponent=exact(light.get("spot_exponent", 0)),
        in_shadow=bool(light.get("in_shadow", False)),
    )


def from_spec(spec: Mapping) -> Scene:
    """A scene from a flat dict: I_a, k_a, k_d, k_s, n, N, V or (P, eye), lights, model, gate."""
    return Scene(
        **{k: colour(spec[k]) for k in ("I_a", "k_a", "k_d", "k_s")},
        n=exact(spec["n"]),
        N=vector(spec["N"]),
        lights=tuple(lamp_of(light) for light in spec["lights"]),
        V=vector(spec.get("V")),
        P=vector(spec.get("P")),
        eye=vector(spec.get("eye")),
        model=spec.get("model", "phong"),
        gate=spec.get("gate", True),
    )


def from_toml(path) -> Scene:
    """A scene from a problem file, read here (tomllib, decimals kept exact), not by the loader.

    A sweep file gives its first sample (P = ``[sweep] from``); use :meth:`Scene.at` for others.
    """
    data = tomllib.loads(Path(path).read_text(encoding="utf-8-sig"), parse_float=Decimal)
    problem, material, geometry = data["problem"], data["material"], data["geometry"]
    P = geometry.get("P", data.get("sweep", {}).get("from"))
    return Scene(
        I_a=colour(data["ambient"]["I_a"]),
        **{k: colour(material[k]) for k in ("k_a", "k_d", "k_s")},
        n=exact(material["n"]),
        N=vector(geometry["N"]),
        lights=tuple(lamp_of(light) for light in data.get("lights", [])),
        V=vector(geometry.get("V")),
        P=vector(P),
        eye=vector(geometry.get("eye")),
        model=problem.get("model", "phong"),
        gate=problem.get("gate_specular", True),
    )


def from_problem(problem) -> Scene:
    """A scene from an object with a Problem's fields (exact fractions), read by name only."""
    fields = Lamp.__dataclass_fields__
    lamps = tuple(Lamp(**{k: getattr(light, k) for k in fields}) for light in problem.lights)
    eye = getattr(problem, "eye", None)
    return Scene(
        **{k: tuple(getattr(problem, k)) for k in ("I_a", "k_a", "k_d", "k_s", "N")},
        n=problem.n,
        lights=lamps,
        V=None if eye is not None else problem.V,  # V = eye − P recomputed here
        P=getattr(problem, "P", None),
        eye=eye,
        model=problem.model,
        gate=problem.gate_specular,
    )


def scene(source) -> Scene:
    """A Scene, a spec dict, a problem file's path, or a Problem."""
    if isinstance(source, Scene):
        return source
    if isinstance(source, Mapping):
        return from_spec(source)
    if isinstance(source, str | os.PathLike):
        return from_toml(source)
    return from_problem(source)


# Exact facts ------------------------------------------------------------------------------------
def sub(a, b) -> Triple:
    return tuple(x - y for x, y in zip(a, b, strict=True))


def exact_dot(a, b) -> Fraction:
    return sum((exact(x) * exact(y) for x, y in zip(a, b, strict=True)), Fraction(0))


def sign(q) -> int:
    return (q > 0) - (q < 0)


def antiparallel(a, b) -> bool:
    """a = −t·b for some t > 0, exactly."""
    cross = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
    return not any(cross) and exact_dot(a, b) < 0


def sign_over_roots(a: Fraction, p: Fraction, b: Fraction, q: Fraction) -> int:
    """sign(a/√p + b/√q) for p, q > 0, exactly (squares compared where the signs differ)."""
    if sign(a) == sign(b) or b == 0:
        return sign(a)
    if a == 0:
        return sign(b)
    return sign(a) * sign(a * a * q - b * b * p)


# cos² of the cutoffs whose cosine a rational cone can meet exactly: decided on fractions.
EXACT_COS_SQUARED = {
    Fraction(0): Fraction(1),
    Fraction(30): Fraction(3, 4),
    Fraction(45): Fraction(1, 2),
    Fraction(60): Fraction(1, 4),
    Fraction(90): Fraction(0),
}


def inside_cone(cos, L, lamp: Lamp) -> bool:
    """−L̂·D̂ ≥ cos(cutoff): exactly where the boundary can be met, else in mpmath.

    ``cos`` is −L̂·D̂ in mpmath, ``L`` the exact vector toward the light.
    """
    cutoff = exact(lamp.spot_cutoff)
    if cutoff == 180:
        return True
    if cutoff in EXACT_COS_SQUARED:
        D = lamp.spot_direction
        s = -exact_dot(L, D)
        return s >= 0 and s * s >= EXACT_COS_SQUARED[cutoff] * exact_dot(L, L) * exact_dot(D, D)
    return cos >= mp.cos(mp.radians(mpf(cutoff)))


# The model in mpmath ------------------------------------------------------------------------------
class Values(dict):
    """Named values, as a dict (``ref["I"]``) and as attributes (``ref.I``)."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None


def mpf(x):
    """An exact number in mpmath at the working precision (one rounding); an mpf as it is."""
    if hasattr(x, "_mpf_"):
        return mp.mpf(x)
    q = exact(x)
    return mp.mpf(q.numerator) / q.denominator


def mp_vector(v):
    return [mpf(x) for x in v]


def dot(a, b):
    return mp.fsum(x * y for x, y in zip(a, b, strict=True))


def norm(v):
    return mp.sqrt(dot(v, v))


def unit(v):
    """v / ‖v‖ in mpmath, from exact components."""
    w = mp_vector(v)
    length = norm(w)
    return [x / length for x in w]


def power(base, e):
    """base^e with 0^0 = 1 (IEEE 754 pow)."""
    e = mpf(e)
    if e == 0:
        return mp.mpf(1)
    return mp.mpf(0) if base == 0 else mp.power(base, e)


def shade(source, digits: int = DIGITS) -> Values:
    """The model at one point, at ``digits`` significant digits.

    Returns every quantity of phongcalc's JSON contract as mpmath numbers: ``N_hat``, ``V_hat``,
    ``ambient``, ``diffuse``, ``specular`` (summed over the lights), ``I_unclamped``, ``I``, and
    ``lights``, one entry per light with ``L_hat``, ``N_dot_L``, ``R_hat`` and ``R_dot_V``
    (Phong) or ``H_hat`` (None where undefined) and ``N_dot_H`` (Blinn-Phong), ``attenuation``
    and ``spot`` where the light has them, ``spec_factor``, ``diffuse`` and ``specular``. Dot
    products are raw, before max(0, ·).
    """
    with mp.workdps(digits):
        return _shade(scene(source))


def _shade(s: Scene) -> Values:
    V = s.view()
    N_hat, V_hat = unit(s.N), unit(V)
    I_a, k_a, k_d, k_s = (mp_vector(c) for c in (s.I_a, s.k_a, s.k_d, s.k_s))
    zero3 = [mp.mpf(0)] * 3
    out = Values(N_hat=N_hat, V_hat=V_hat, ambient=[I_a[c] * k_a[c] for c in range(3)])
    diffuse_sum, specular_sum, lights = list(zero3), list(zero3), []
    for lamp in s.lights:
        L = s.light_vector(lamp)
        I_L = mp_vector(lamp.I_L)
        # Normalize the direction toward the light; the cosine of incidence.
        L_hat = unit(L)
        N_dot_L = dot(N_hat, L_hat)
        lit = exact_dot(s.N, L) > 0  # N̂·L̂ > 0, decided on the fractions
        rec = Values(L_hat=L_hat, N_dot_L=N_dot_L)
        # The light reaching the point: I_L · attenuation · spot.
        scale = mp.mpf(1)
        if lamp.attenuation is not None:
            a, b, c = mp_vector(lamp.attenuation)
            d = norm(mp_vector(L))
            rec["distance"], rec["attenuation"] = d, 1 / (a + b * d + c * d * d)
            scale *= rec["attenuation"]
        if lamp.spot_direction is not None:
            if lamp.spot_cutoff is None:
                raise ValueError("a spotlight needs spot_cutoff")
            cos = -dot(L_hat, unit(lamp.spot_direction))
            if lamp.spot_cutoff == 180:  # no spotlight (OpenGL 2.1 §2.14.1)
                rec["spot"] = mp.mpf(1)
            elif inside_cone(cos, L, lamp):
                facing = -exact_dot(L, lamp.spot_direction) > 0
                rec["spot"] = power(cos if facing else 0, lamp.spot_exponent)
            else:
                rec["spot"] = mp.mpf(0)
            scale *= rec["spot"]
        if s.model == "phong":
            # Reflect L̂ about N̂: R̂ = 2N̂(N̂·L̂) − L̂; its sign against V̂ from r = 2(N·L)N − (N·N)L.
            R_hat = [2 * N_dot_L * N_hat[i] - L_hat[i] for i in range(3)]
            rec["R_hat"], rec["R_dot_V"] = R_hat, dot(R_hat, V_hat)
            NL, NN = exact_dot(s.N, L), exact_dot(s.N, s.N)
            r = [2 * NL * exact(s.N[i]) - NN * exact(L[i]) for i in range(3)]
            spec_dot = rec["R_dot_V"] if exact_dot(r, V) > 0 else 0
        elif s.model == "blinn-phong":
            # The halfway vector Ĥ = normalize(L̂ + V̂), undefined where L̂ = −V̂.
            if antiparallel(L, V):
                rec["H_hat"], rec["N_dot_H"] = None, mp.mpf(0)
                spec_dot = 0
            else:
                H = [L_hat[i] + V_hat[i] for i in range(3)]
                rec["H_hat"] = [x / norm(H) for x in H]
                rec["N_dot_H"] = dot(N_hat, rec["H_hat"])
                facing = sign_over_roots(
                    exact_dot(s.N, L), exact_dot(L, L), exact_dot(s.N, V), exact_dot(V, V)
                )
                spec_dot = rec["N_dot_H"] if facing > 0 else 0
        else:
            raise ValueError(f"no model {s.model!r}")
        # Raise to the shininess; the gate and the shadow.
        spec_factor = power(spec_dot, s.n)
        if (s.gate and not lit) or lamp.in_shadow:
            spec_factor = mp.mpf(0)
        diffuse_factor = N_dot_L if lit and not lamp.in_shadow else 0
        rec["spec_factor"] = spec_factor
        rec["diffuse"] = [I_L[c] * k_d[c] * diffuse_factor * scale for c in range(3)]
        rec["specular"] = [I_L[c] * k_s[c] * spec_factor * scale for c in range(3)]
        for c in range(3):
            diffuse_sum[c] += rec["diffuse"][c]
            specular_sum[c] += rec["specular"][c]
        lights.append(rec)
    out["lights"] = lights
    out["diffuse"], out["specular"] = diffuse_sum, specular_sum
    # Sum the terms; clamp to [0, 1] for display.
    out["I_unclamped"] = [out["ambient"][c] + diffuse_sum[c] + specular_sum[c] for c in range(3)]
    out["I"] = [min(max(x, mp.mpf(0)), mp.mpf(1)) for x in out["I_unclamped"]]
    return out


# Eye space and a triangle's three shading modes --------------------------------------------------
# Read from the file's own TOML; every matrix exact (Fractions), inverted by Gauss–Jordan (not the
# cofactors phongcalc uses), then lit by :func:`shade` above.
def matrix(rows) -> tuple:
    return tuple(tuple(exact(x) for x in row) for row in rows)


def mat_mul(A, B) -> tuple:
    return tuple(tuple(sum(A[i][k] * B[k][j] for k in range(len(B))) for j in range(len(B[0])))
                 for i in range(len(A)))


def inverse(A) -> tuple:
    """A⁻¹ by Gauss–Jordan elimination, exactly."""
    n = len(A)
    rows = [list(A[i]) + [Fraction(int(i == j)) for j in range(n)] for i in range(n)]
    for c in range(n):
        pivot = next(r for r in range(c, n) if rows[r][c] != 0)
        rows[c], rows[pivot] = rows[pivot], rows[c]
        rows[c] = [x / rows[c][c] for x in rows[c]]
        for r in range(n):
            if r != c and rows[r][c] != 0:
                rows[r] = [x - rows[r][c] * y for x, y in zip(rows[r], rows[c], strict=True)]
    return tuple(tuple(row[n:]) for row in rows)


def transposed(A) -> tuple:
    return tuple(zip(*A, strict=True))


def linear(A, v) -> Triple:
    return tuple(sum(A[i][k] * v[k] for k in range(3)) for i in range(3))


def affine(A, p) -> Triple:
    return tuple(sum(A[i][k] * p[k] for k in range(3)) + A[i][3] for i in range(3))


def rational_root(q: Fraction) -> Fraction:
    """√q, which must be rational (the look_at cameras the tests use)."""
    root = mp.sqrt(mpf(q))
    guess = Fraction(mp.nstr(root, 40, strip_zeros=False)).limit_denominator(10**12)
    assert guess * guess == q, q
    return guess


def look_at_matrix(eye, target, up) -> tuple:
    """gluLookAt's view matrix: rows s, u, −f and the eye moved to the origin."""
    f = sub(target, eye)
    f = tuple(x / rational_root(exact_dot(f, f)) for x in f)
    s = (f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0])
    s = tuple(x / rational_root(exact_dot(s, s)) for x in s)
    u = (s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2], s[0] * f[1] - s[1] * f[0])
    rows = [(*a, -exact_dot(a, eye)) for a in (s, u, tuple(-x for x in f))]
    return (*rows, (Fraction(0), Fraction(0), Fraction(0), Fraction(1)))


@dataclass(frozen=True)
class EyeSpace:
    """The way to eye space, and the scene lit there."""

    model_view: tuple
    normal_matrix: tuple
    P: Triple
    N: Triple
    V: Triple
    lights: tuple
    scene: Scene
    N_by_model_view: Triple


def eye_space(data: Mapping) -> EyeSpace:
    """A TOML mapping with [transform]: P and N in object space, lights in world space."""
    t, g = data["transform"], data["geometry"]
    model = matrix(t.get("model", [[int(i == j) for j in range(4)] for i in range(4)]))
    if "view" in t:
        view = matrix(t["view"])
    else:
        look = t["look_at"]
        view = look_at_matrix(*(vector(look[k]) for k in ("eye", "target", "up")))
    M = mat_mul(view, model)
    M3 = tuple(row[:3] for row in M[:3])
    normal = transposed(inverse(M3))
    P, N = affine(M, vector(g["P"])), linear(normal, vector(g["N"]))
    lamps = []
    for light in data.get("lights", []):
        lamp = lamp_of(light)
        lamps.append(replace(
            lamp,
            L=None if lamp.L is None else linear(view, lamp.L),
            position=None if lamp.position is None else affine(view, lamp.position),
            spot_direction=None if lamp.spot_direction is None
            else linear(view, lamp.spot_direction),
        ))
    base = from_mapping(data, N=N, P=P, V=tuple(-x for x in P), lights=tuple(lamps))
    return EyeSpace(M, normal, P, N, base.V, tuple(lamps), base, linear(M3, vector(g["N"])))


def from_mapping(data: Mapping, **geometry) -> Scene:
    """A scene from a TOML mapping's material, with the geometry given here."""
    problem, material = data["problem"], data["material"]
    fields = {"lights": tuple(lamp_of(light) for light in data.get("lights", []))} | geometry
    return Scene(
        I_a=colour(data["ambient"]["I_a"]),
        **{k: colour(material[k]) for k in ("k_a", "k_d", "k_s")},
        n=exact(material["n"]),
        model=problem.get("model", "phong"),
        gate=problem.get("gate_specular", True),
        **fields,
    )


def triangle_modes(data: Mapping) -> dict:
    """{mode: (I_unclamped, I)} of a [triangle] mapping: flat (the face normal turned to Σ nᵢ,
    lit at the centroid), gouraud (Σ wᵢ·I_unclamped at the vertices, then the clamp), phong
    (P and N interpolated, N renormalized by the model) and opengl (Σ wᵢ·clamp(Iᵢ); its flat
    face the last vertex's clamped colour, as ``opengl_flat``)."""
    tri, eye = data["triangle"], vector(data["geometry"]["eye"])
    ps = [vector(p) for p in tri["positions"]]
    ns = [vector(n) for n in tri["normals"]]
    w = [exact(x) for x in tri["at"]]

    def lit(P, N):
        return shade(from_mapping(data, N=N, P=P, V=sub(eye, P)))

    def mix(vs, weights):
        return tuple(sum(wi * v[c] for wi, v in zip(weights, vs, strict=True)) for c in range(3))

    u, v = sub(ps[1], ps[0]), sub(ps[2], ps[0])
    face = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    if exact_dot(face, mix(ns, [1, 1, 1])) < 0:
        face = tuple(-x for x in face)
    third = [Fraction(1, 3)] * 3
    flat = lit(mix(ps, third), face)
    vertices = [lit(p, n) for p, n in zip(ps, ns, strict=True)]
    clamp = lambda c: tuple(min(mp.mpf(1), max(mp.mpf(0), x)) for x in c)  # noqa: E731
    g = tuple(mp.fsum(wi * vx.I_unclamped[c] for wi, vx in zip(w, vertices, strict=True))
              for c in range(3))
    gl = tuple(mp.fsum(wi * vx.I[c] for wi, vx in zip(w, vertices, strict=True)) for c in range(3))
    phong = lit(mix(ps, w), mix(ns, w))
    return {
        "flat": (flat.I_unclamped, flat.I),
        "gouraud": (g, clamp(g)),
        "phong": (phong.I_unclamped, phong.I),
        "opengl": (gl, gl),
        "opengl_flat": (vertices[2].I, vertices[2].I),
        "vertex_colours": [vx.I_unclamped for vx in vertices],
    }


def read_mapping(path) -> dict:
    """A problem file's TOML, numbers as Decimal (read here, not by phongcalc's loader)."""
    return tomllib.loads(Path(path).read_text(encoding="utf-8-sig"), parse_float=Decimal)
