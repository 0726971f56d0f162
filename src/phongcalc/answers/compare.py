"""One point under four conventions: the lecture's Phong, Blinn-Phong, OpenGL, three.js.

Each convention is a transform of the problem plus, where it needs one, a documented formula
over the values :func:`phongcalc.model.engine.shade` records; none computes a term of the model
again.
All in float64; colours are linear until a convention's own output encoding.

- **Phong (the lecture)**: the problem with ``model = "phong"``.
- **Blinn-Phong, n′ = 4n**: ``model = "blinn-phong"`` with the exponent 4n, the rule of thumb that
  gives a highlight of about the same size. With V̂ in the plane of L̂ and N̂, the angle θ/2 between
  N̂ and Ĥ is half the angle θ between R̂ and V̂, and cos^{4n}(θ/2) ≈ exp(−nθ²/2) ≈ cos^n(θ) near
  the highlight.
- **OpenGL fixed function** (OpenGL 2.1 spec, §2.14.1):
  c = e_cm + a_cm·a_cs + Σ_i att_i·spot_i·[a_cm·a_cli + (n ⊙ VP_pli)·d_cm·d_cli
  + f_i·(n ⊙ ĥ_i)^{s_rm}·s_cm·s_cli], with ĥ_i = normalize(VP_pli + VP_e) for a local viewer or
  normalize(VP_pli + (0, 0, 1)) for the infinite viewer (the default, GL_LIGHT_MODEL_LOCAL_VIEWER
  false), f_i = 1 where n ⊙ VP_pli ≠ 0 (the specular gate), then clamped to [0, 1]. With the
  problem's I_a as the global ambient a_cs, per-light ambient a_cli = 0 (the default),
  d_cli = s_cli = I_L, a_cm = k_a, d_cm = k_d, s_cm = k_s, s_rm = n, e_cm = 0, the light's
  attenuation and spot as declared, this is Blinn-Phong with the gate on, and for the infinite
  viewer V = (0, 0, 1). GL evaluates it per vertex and interpolates the colour (Gouraud).
- **three.js MeshPhongMaterial** (r155 and later; read off r187's ``lights_phong_pars_fragment``,
  ``bsdfs``, ``lights_pars_begin``, ``colorspace_pars_fragment``), for
  ``MeshPhongMaterial({color: k_d, specular: k_s, shininess: n})`` with an ``AmbientLight(I_a)``
  and a ``DirectionalLight`` or ``PointLight`` (decay 2) or ``SpotLight`` (penumbra 0) of colour
  I_L and intensity 1, colours given as linear values (``new Color(r, g, b)``):

      ambient  = I_a · k_d/π                           (RE_IndirectDiffuse: BRDF_Lambert = c/π)
      diffuse  = Σ_i E_i · k_d/π,  E_i = I_L·att_i·spot_i·max(0, N̂·L̂)   (irradiance, physical units)
      specular = Σ_i E_i · F_i · (n + 2)/(8π) · max(0, N̂·Ĥ)^n
               F_i = k_s + (1 − k_s)·2^((−5.55473·v − 6.98316)·v),  v = max(0, V̂·Ĥ)  (F_Schlick)
      shown    = clamp(sRGB(I)),  sRGB(x) = 1.055·x^0.41666 − 0.055 (12.92·x for x ≤ 0.0031308)

  (n + 2)/(8π) is BRDF_BlinnPhong's G·D = 0.25 · (1/π)(n/2 + 1). The ambient light is reflected
  with the diffuse colour (the material has no k_a); att_i = 1/max(d², 0.01) (decay 2,
  ``getDistanceAttenuation``; the problem's [a, b, c] has no three.js counterpart) and the spot
  cone is hard (no exponent). Since r155
  light intensities are physical: a light of intensity π·I_L (and an AmbientLight of π·I_a) gives
  the lecture's diffuse and ambient terms.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, replace
from fractions import Fraction

import numpy as np

from phongcalc.errors import PhongError
from phongcalc.model.engine import shade
from phongcalc.printers.numbers import significant
from phongcalc.problem import Problem


@dataclass(frozen=True)
class Convention:
    """The point's terms under one convention (linear, per RGB channel) and what is shown."""

    name: str
    formula: str
    source: str
    ambient: tuple[float, float, float]
    diffuse: tuple[float, float, float]
    specular: tuple[float, float, float]
    I_unclamped: tuple[float, float, float]
    shown: tuple[float, float, float]  # on screen, in [0, 1]: clamped (and encoded)
    notes: tuple[str, ...] = ()

    @property
    def pixel(self) -> tuple[int, int, int]:
        """The 8-bit value a readback gives: round(255·shown)."""
        return tuple(int(round(255 * c)) for c in self.shown)


def triple(x) -> tuple[float, float, float]:
    return tuple(float(c) for c in np.broadcast_to(np.asarray(x, dtype=np.float64), (3,)))


def clamp_unit(c) -> tuple[float, float, float]:
    return tuple(min(1.0, max(0.0, x)) for x in c)


def from_shading(name: str, formula: str, source: str, problem: Problem, notes=()) -> Convention:
    """A convention that is the model itself, on a transformed problem."""
    s = shade(problem, "float64")
    I = triple(s.I_unclamped)
    return Convention(
        name,
        formula,
        source,
        triple(s.ambient),
        triple(s.diffuse),
        triple(s.specular),
        I,
        triple(s.I),
        tuple(notes),
    )


def lecture_phong(problem: Problem) -> Convention:
    """The lecture's model, with the problem's own gate."""
    return from_shading(
        "Phong (lecture)",
        "I_a·k_a + Σ I_L·k_d·max(0, N̂·L̂) + I_L·k_s·max(0, R̂·V̂)^n",
        "lecture, question 1; Phong 1975",
        replace(problem, model="phong"),
    )


def blinn_phong_4n(problem: Problem) -> Convention:
    """Blinn-Phong with n′ = 4n (rule of thumb: about the same highlight size)."""
    n4 = 4 * problem.n
    if n4 > sys.float_info.max:  # float(n4) would overflow: the row is computed in float64
        raise PhongError(
            f'{problem.path}: [material] "n" is too large for the Blinn-Phong row (4n is beyond '
            "float64's 1.8e308); give n ≤ 4e307."
        )
    return from_shading(
        f"Blinn-Phong, n' = 4n = {significant(float(n4))}",
        "I_a·k_a + Σ I_L·k_d·max(0, N̂·L̂) + I_L·k_s·max(0, N̂·Ĥ)^(4n)",
        "Blinn 1977; 4n: cos^(4n)(θ/2) ≈ cos^n(θ) near the highlight",
        replace(problem, model="blinn-phong", n=n4),
    )


def opengl(problem: Problem, local_viewer: bool) -> Convention:
    """OpenGL 1.x/2.x fixed-function lighting (§2.14.1) as Blinn-Phong with the gate on."""
    notes = ["per vertex; the colour is interpolated across a triangle (Gouraud)"]
    if problem.n > 128:
        notes.append(
            "GL_SHININESS must lie in [0, 128]; glMaterial rejects n = "
            f"{significant(float(problem.n))}"
        )
    V = problem.V if local_viewer else (Fraction(0), Fraction(0), Fraction(1))
    viewer = "local viewer, V = eye − P" if local_viewer else "infinite viewer, V = (0, 0, 1)"
    return from_shading(
        f"OpenGL fixed function ({'local' if local_viewer else 'infinite'} viewer)",
        "a_cm·a_cs + Σ att·spot·[(n⊙VP)·d_cm·d_cli + f·(n⊙ĥ)^s_rm·s_cm·s_cli], " + viewer,
        "OpenGL 2.1 specification, §2.14.1",
        replace(problem, model="blinn-phong", gate_specular=True, V=V),
        notes,
    )


# three.js's F_Schlick (bsdfs / common chunk, r187).
SCHLICK_A, SCHLICK_B = 5.55473, 6.98316


def schlick_fresnel(k_s, v_dot_h: float) -> np.ndarray:
    """F = k_s + (1 − k_s)·2^((−5.55473·v − 6.98316)·v), three.js's F_Schlick with f90 = 1."""
    v = min(1.0, max(0.0, float(v_dot_h)))
    fresnel = 2.0 ** ((-SCHLICK_A * v - SCHLICK_B) * v)
    k = np.asarray([float(x) for x in k_s])
    return k * (1.0 - fresnel) + fresnel


def srgb_encode(x: float) -> float:
    """three.js's sRGBTransferOETF: 1.055·x^0.41666 − 0.055, or 12.92·x for x ≤ 0.0031308."""
    return 12.92 * x if x <= 0.0031308 else 1.055 * x**0.41666 - 0.055


def threejs_phong(problem: Problem) -> Convention:
    """three.js MeshPhongMaterial (r155+): the problem as a three.js scene would light it."""
    # The transform: Blinn-Phong; ambient reflected with k_d; point lights decay as
    # 1/max(d², 0.01) (getDistanceAttenuation, decay 2: a constant 100 within 0.1 of the light);
    # hard spot cones. k_s = 1 only makes the engine record max(0, N̂·Ĥ)^n for every light:
    # three.js's Fresnel term reflects some light even where k_s = 0.
    one = (Fraction(1),) * 3

    def falloff(light):
        if not light.is_point:
            return None
        d2 = sum((q - p) ** 2 for q, p in zip(light.position, problem.P, strict=True))
        zero, hundredth = Fraction(0), Fraction(1, 100)
        return (hundredth, zero, zero) if d2 < hundredth else (zero, zero, Fraction(1))

    lights = tuple(
        replace(light, attenuation=falloff(light), spot_exponent=Fraction(0))
        for light in problem.lights
    )
    scene = replace(
        problem, model="blinn-phong", gate_specular=True, k_a=problem.k_d, k_s=one, lights=lights
    )
    s = shade(scene, "float64")
    ambient = np.asarray(triple(s.ambient)) / math.pi
    diffuse = np.asarray(triple(s.diffuse)) / math.pi
    specular = np.zeros(3)
    n = float(problem.n)
    for rec, light in zip(s.lights, lights, strict=True):
        if rec.spec_factor is None:
            continue
        # E = I_L·att·spot·max(0, N̂·L̂): the irradiance; then E·F·(n + 2)/(8π)·max(0, N̂·Ĥ)^n.
        E = np.asarray(triple([float(x) for x in light.I_L])) * float(rec.N_dot_L)
        for factor in (rec.attenuation, rec.spot):
            if factor is not None:
                E = E * float(factor)
        v_dot_h = float(np.dot(np.asarray(s.V_hat, float), np.asarray(rec.H_hat, float)))
        F = schlick_fresnel(problem.k_s, v_dot_h)
        specular = specular + E * F * (n + 2) / (8 * math.pi) * float(rec.spec_factor)
    I = ambient + diffuse + specular
    notes = [
        "light intensities are physical since r155: intensity π·I_L gives the lecture's diffuse",
        "output is sRGB-encoded (renderer.outputColorSpace = SRGBColorSpace, the default)",
    ]
    if any(light.attenuation is not None for light in problem.lights):
        notes.append(
            "three.js has no [a, b, c] attenuation: point lights decay as 1/d², "
            "capped at 100 within 0.1 of the light"
        )
    elif any(light.is_point for light in problem.lights):
        notes.append("point lights decay as 1/d², capped at 100 within 0.1 (decay 2, the default)")
    if problem.n == 0:
        notes.append("three.js leaves pow(0, 0) to the GPU")
    return Convention(
        "three.js MeshPhongMaterial",
        "I_a·k_d/π + Σ E·k_d/π + E·F·(n+2)/(8π)·max(0, N̂·Ĥ)^n, E = I_L·max(0, N̂·L̂), sRGB",
        "three.js r155+ (r187): lights_phong_pars_fragment, bsdfs, colorspace_pars_fragment",
        triple(ambient),
        triple(diffuse),
        triple(specular),
        triple(I),
        clamp_unit(srgb_encode(x) for x in I),
        tuple(notes),
    )


@dataclass(frozen=True)
class CompareTable:
    """The point of one problem under each convention: the record ``phongcalc compare`` prints."""

    file: str
    title: str
    conventions: tuple[Convention, ...]
    warnings: tuple[str, ...] = ()


def compare_table(problem: Problem, file: str) -> CompareTable:
    """:func:`compare` as a record, with the problem's title and warnings."""
    return CompareTable(file, problem.title, tuple(compare(problem)), tuple(problem.warnings))


def compare(problem: Problem) -> list[Convention]:
    """The problem's point under each convention, in the order of the README's table.

    >>> from phongcalc.input.toml import load_problem
    >>> rows = compare(load_problem("problems/q08-point-p.toml"))
    >>> [round(r.I_unclamped[0], 4) for r in rows]  # lecture Q8: 0.62 + 3√2/10 ≈ 1.0443
    [1.0443, 1.0443, 1.0443, 1.0443, 0.9082]
    """
    rows = [
        lecture_phong(problem),
        blinn_phong_4n(problem),
        opengl(problem, local_viewer=False),
        opengl(problem, local_viewer=True),
        threejs_phong(problem),
    ]
    if problem.triangle is not None:  # a triangle: how OpenGL interpolates its vertices
        rows.append(opengl_triangle(problem))
    return rows


def opengl_triangle(problem: Problem) -> Convention:
    """OpenGL's fixed function on a triangle (OpenGL 2.1 §2.14, §2.19): each vertex lit by the
    problem's model and its colour clamped to [0, 1] *before* it is interpolated, Σ wᵢ·clamp(Iᵢ)
    (phongcalc's Gouraud interpolates the unclamped colours, then clamps); with
    ``glShadeModel(GL_FLAT)`` the face takes its provoking vertex's colour, the last one."""
    from phongcalc.model.triangle import interpolate_colours, shade_vertices
    from phongcalc.printers.numbers import triple_text

    shadings, _ = shade_vertices(problem, "float64")
    ar, w = shadings[0].arith, problem.triangle.at
    terms = [interpolate_colours(ar, [getattr(s, key) for s in shadings], w)
             for key in ("ambient", "diffuse", "specular")]
    smooth = triple(interpolate_colours(ar, [s.I for s in shadings], w))
    gouraud = interpolate_colours(ar, [s.I_unclamped for s in shadings], w)
    return Convention(
        "OpenGL fixed function, triangle",
        "Σ wᵢ·clamp(Iᵢ) (each vertex clamped, then interpolated); flat: clamp(I₂)",
        "OpenGL 2.1 §2.14 and §2.19 (the provoking vertex is the last)",
        *(triple(t) for t in terms),
        smooth,
        smooth,
        ("the vertices' colours clamped, then interpolated at the weights; phongcalc's Gouraud "
         "interpolates them unclamped and clamps after: "
         + triple_text(triple(ar.color_clamp(gouraud))),
         f"glShadeModel(GL_FLAT): the face is its provoking (last) vertex's colour, "
         f"{triple_text(triple(shadings[2].I))}"),
    )
