"""From the calculator to the GPU: the problem's model as a GLSL ES 3.00 vertex + fragment shader.

The shader that lights computes, in view coordinates, the same model as
:func:`phongcalc.model.engine.shade`: the fragment shader per pixel for Phong shading (P and N
interpolated, N renormalised), or the vertex shader per vertex for Gouraud shading (the colour
passed unclamped as a varying, interpolated by the rasterizer and clamped in the fragment shader):

    I = I_a·k_a + Σ_L [ I_L·k_d·max(0, N̂·L̂) + I_L·k_s·max(0, R̂·V̂)^n ],  R̂ = reflect(−L̂, N̂)

with the same conventions: L points from the surface point toward the light, V toward the eye;
the specular gate (no highlight where N̂·L̂ ≤ 0) unless the problem turns it off; 0^0 = 1, spelled
out because GLSL leaves ``pow(0.0, 0.0)`` undefined; Ĥ = normalize(L̂ + V̂) for Blinn-Phong, with
N̂·Ĥ = 0 where L̂ = −V̂; the sum clamped to [0, 1], written with no sRGB encoding and no tone
mapping. Only what the scene's effect plan (:func:`phongcalc.model.plan.plan_scene` with
``point=False``) calls for is written: no specular code when k_s = 0, no uniform for a light the
material absorbs, attenuation and the spot cone only for the lights that declare them.

The shaders follow three.js's conventions for a ``RawShaderMaterial`` (the lecture's built-in
uniforms ``modelViewMatrix``, ``projectionMatrix``, ``normalMatrix`` and attributes ``position``,
``normal``; ``isOrthographic``, which three.js sets for every ``ShaderMaterial``). They start with
``#version 300 es`` for plain WebGL 2; three.js writes that line itself, so remove it and pass
``glslVersion: THREE.GLSL3``.

References: lecture, question 10 (three.js built-in uniforms; the N·L grey shader); Khronos, The
OpenGL ES Shading Language 3.00, §8.2 (``pow``), §8.5 (``reflect``); three.js ``WebGLProgram``.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from fractions import Fraction

from phongcalc.errors import PhongError
from phongcalc.model.plan import plan_scene
from phongcalc.problem import Light, Problem

EFFECTS = ("model", "n-dot-l")
SHADINGS = ("phong", "gouraud")  # where the lighting runs: per fragment, or per vertex


@dataclass(frozen=True)
class ShaderProgram:
    """A vertex and a fragment shader and the values of their uniforms.

    ``uniforms`` maps each uniform the shaders declare (three.js's built-ins aside) to a float
    or an ``[x, y, z]`` list, in view coordinates. ``shading`` is where the lighting runs:
    "phong" in the fragment shader, "gouraud" in the vertex shader.
    """

    vertex: str
    fragment: str
    uniforms: dict[str, float | list[float]] = field(default_factory=dict)
    shading: str = "phong"
    view_matrix: list = field(default_factory=list)  # problem → view coordinates (gpu.view)

    def to_json(self) -> str:
        return json.dumps(
            {
                "vertex": self.vertex,
                "fragment": self.fragment,
                "uniforms": self.uniforms,
                "shading": self.shading,
                "view_matrix": self.view_matrix,
            },
            indent=2,
            ensure_ascii=False,
        )

    @property
    def lighting_stage(self) -> str:
        """The shader that declares the uniforms: the fragment shader, or Gouraud's vertex one."""
        return self.vertex if self.shading == "gouraud" else self.fragment


def uniform_values(program: ShaderProgram) -> str:
    """The uniforms' values as GLSL comments (so a file or stream that ends with them is still
    GLSL), or "" when the shaders have none."""
    values = "\n".join(f"//   {k} = {json.dumps(v)}" for k, v in program.uniforms.items())
    view = f"// view_matrix = {json.dumps(program.view_matrix)} (problem → view coordinates)\n"
    head = "// ---- uniform values (view coordinates) ----\n" + view
    return head + values + "\n" if values else ""


def glsl_listing(program: ShaderProgram) -> str:
    """``phongcalc shader``'s GLSL output: both shaders, then the uniforms' values as comments
    (so the text is still GLSL). Each separator names the file ``shader --out`` writes."""
    vert, frag = shader_files(program)
    values = uniform_values(program)
    return (
        f"// ---- vertex shader ({vert}) ----\n"
        + program.vertex
        + f"\n// ---- fragment shader ({frag}) ----\n"
        + program.fragment
        + ("\n" + values if values else "")
    )


def shader_files(program: ShaderProgram) -> dict[str, str]:
    """``phongcalc shader --out DIR``'s files: ``phong.vert`` and ``phong.frag`` (or
    ``gouraud.*``), the uniforms' values as comments at the end of the shader that declares them.

    >>> from phongcalc.input.toml import load_problem
    >>> files = shader_files(shader_program(load_problem("problems/q08-point-p.toml")))
    >>> list(files), files["phong.frag"].splitlines()[-1]
    (['phong.vert', 'phong.frag'], '//   L1 = [-10.0, 0.0, 0.0]')
    """
    values = uniform_values(program)
    vertex, fragment = program.vertex, program.fragment
    if values and program.shading == "gouraud":
        vertex += "\n" + values
    elif values:
        fragment += "\n" + values
    return {f"{program.shading}.vert": vertex, f"{program.shading}.frag": fragment}


def json_listing(program: ShaderProgram) -> str:
    """``phongcalc shader --format json``: the shaders and the uniforms' values as one object."""
    from phongcalc.printers.escape import json_text

    return json_text(program.to_json()) + "\n"


LISTINGS = {"glsl": glsl_listing, "json": json_listing}  # shader's --format → its text


def vec(v) -> list[float]:
    return [float(x) for x in v]


BUILT_INS = """\
// three.js's built-in uniforms and attributes (lecture, question 10).
uniform mat4 modelViewMatrix;   // = camera.matrixWorldInverse * object.matrixWorld
uniform mat4 projectionMatrix;  // = camera.projectionMatrix
uniform mat3 normalMatrix;      // = inverse transpose of modelViewMatrix
in vec3 position;               // vertex position, object coordinates
in vec3 normal;                 // vertex normal, object coordinates
"""

VERTEX_PHONG = (
    """\
#version 300 es
// phongcalc: {title}
// Vertex shader (GLSL ES 3.00 for WebGL 2; three.js RawShaderMaterial conventions).
// It only carries P and N into view coordinates: the lighting is per pixel, in the fragment shader
// (Phong shading).

"""
    + BUILT_INS.replace("{", "{{").replace("}", "}}")
    + """
out vec3 vP;                    // the surface point P, view coordinates
out vec3 vN;                    // the surface normal N, view coordinates (any length)

void main() {{
  vec4 P = modelViewMatrix * vec4(position, 1.0);
  vP = P.xyz;
  vN = normalMatrix * normal;
  gl_Position = projectionMatrix * P;
}}
"""
)

FRAGMENT_GOURAUD = """\
#version 300 es
precision highp float;
// phongcalc: {title}
// Fragment shader of Gouraud shading: the colour the vertex shader computed at each vertex,
// unclamped, interpolated across the triangle by the rasterizer, and clamped here for display.

in vec3 vI;  // the interpolated colour, unclamped
out vec4 fragColor;

void main() {{
  // Clamp to [0, 1] for display.
  fragColor = vec4(clamp(vI, 0.0, 1.0), 1.0);
}}
"""

SPECULAR_TERMS = {
    "phong": ("I_L·k_s·max(0, R̂·V̂)^n", "R̂ = reflect(−L̂, N̂)"),
    "blinn-phong": ("I_L·k_s·max(0, N̂·Ĥ)^n", "Ĥ = normalize(L̂ + V̂)"),
}
MODEL_NAMES = {"phong": "Phong", "blinn-phong": "Blinn-Phong"}

POW0 = """
// max(0, x)^y with 0^0 = 1: GLSL leaves pow(0.0, 0.0) undefined, so it is spelled out here.
float pow0(float x, float y) {
  if (y == 0.0) return 1.0;
  return x > 0.0 ? pow(x, y) : 0.0;
}
"""


def equation(problem: Problem, plan) -> str:
    """The model's equation with only the terms the plan calls for."""
    terms = ["I_a·k_a"] if plan.ambient else []
    per_light = []
    if any(lp.diffuse for lp in plan.lights if lp.included):
        per_light.append("I_L·k_d·max(0, N̂·L̂)")
    if plan.needs_V:
        per_light.append(SPECULAR_TERMS[problem.model][0])
    if per_light:
        terms.append("Σ_L [ " + " + ".join(per_light) + " ]")
    text = "I = " + (" + ".join(terms) if terms else "0")
    return text + (", " + SPECULAR_TERMS[problem.model][1] if plan.needs_V else "")


def title_line(problem: Problem) -> str:
    from phongcalc.printers.escape import one_line

    text = " ".join(one_line(problem.title).split())  # no ESC, bidi control or newline
    # A backslash at the end of a // comment line continues the comment onto the next line of
    # code (GLSL ES 3.00 §3.2): show it as the look-alike "∖".
    return re.sub(r"\\+$", lambda m: "∖" * len(m.group(0)), text)


def shader_program(
    problem: Problem, effect: str = "model", shading: str = "phong", view=None
) -> ShaderProgram:
    """The problem's lighting as a vertex + fragment shader (``effect`` "model" or "n-dot-l").

    ``shading`` "phong" lights each fragment (P and N interpolated, N renormalised); "gouraud"
    lights each vertex in the vertex shader and passes the colour, unclamped, as a varying that
    the rasterizer interpolates and the fragment shader clamps. The uniforms are in the view
    coordinates of ``view`` (R, E), by default :func:`phongcalc.gpu.view.shader_view`.

    >>> from phongcalc.input.toml import load_problem
    >>> program = shader_program(load_problem("problems/q08-point-p.toml"))
    >>> "reflect(-L_hat, N_hat)" in program.fragment, program.uniforms["n"]
    (True, 50.0)
    >>> "reflect(" in shader_program(load_problem("problems/q05-blue-light.toml")).fragment
    False
    >>> gouraud = shader_program(load_problem("problems/q08-point-p.toml"), shading="gouraud")
    >>> "reflect(" in gouraud.vertex, "reflect(" in gouraud.fragment
    (True, False)
    """
    if effect not in EFFECTS:
        raise PhongError(f'effect "{effect}" is not supported; choose one of {", ".join(EFFECTS)}.')
    if shading not in SHADINGS:
        raise PhongError(
            f'shading "{shading}" is not supported; choose one of {", ".join(SHADINGS)}.'
        )
    check_float32(problem)
    lighting = n_dot_l_lighting(problem) if effect == "n-dot-l" else model_lighting(problem)
    title = title_line(problem)
    if shading == "gouraud":
        vertex, fragment = gouraud_vertex(title, lighting), FRAGMENT_GOURAUD.format(title=title)
    else:
        vertex, fragment = VERTEX_PHONG.format(title=title), phong_fragment(title, lighting)
    from phongcalc.gpu import view as camera

    R, E = view if view is not None else camera.shader_view(problem)
    positions = {f"light_position{k}": light.position
                 for k, light in enumerate(problem.lights, start=1) if light.is_point}
    moved = camera.view_uniforms(lighting.uniforms, R, E, positions)
    points = [(place, camera.moved_point(R, x, E)) for place, x in camera.surface_points(problem)]
    camera.check_fits(lighting.uniforms, moved, float(FLOAT32_MAX), problem.path, points)
    return ShaderProgram(vertex, fragment, moved, shading, camera.view_matrix(R, E))


@dataclass(frozen=True)
class Lighting:
    """One effect's lighting as lines of GLSL, for whichever stage runs it.

    ``body`` is the statements of ``main()`` that compute the colour from ``vP`` and ``N_hat``
    (the point and the unit normal, view coordinates); ``colour`` is its expression after them;
    ``clamped`` says whether the display clamp applies (the N·L grey is in [0, 1] already).
    """

    what: str  # "Phong", "Blinn-Phong", "the lecture's N·L shader"
    head: list[str]  # comment lines: the equation and the conventions
    declarations: list[str]  # the uniforms
    helpers: list[str]  # functions (pow0)
    body: list[str]
    colour: str
    clamped: bool
    uniforms: dict


NORMALIZE = {  # shading → N̂ from N, and why N is not unit length there
    "phong": [
        "// Normalize N (interpolation shortens it): N̂ = N/‖N‖.",
        "vec3 N_hat = normalize(vN);",
    ],
    "gouraud": [
        "// Normalize N (the normal matrix may change its length): N̂ = N/‖N‖.",
        "vec3 N_hat = normalize(vN);",
    ],
}


def indented(lines: list[str], by: str = "  ") -> list[str]:
    return [by + x if x else x for x in lines]


def stage_head(stage: str, lighting: Lighting, how: str, clamp: str) -> list[str]:
    """The comment lines at the top of the stage that lights: what, how often, the equation."""
    lines = [f"// {stage}: {lighting.what} {how}, in view coordinates (GLSL ES 3.00, WebGL 2)."]
    if lighting.clamped:
        lines += lighting.head[:1] + [f"// {clamp}; no sRGB encoding, no tone mapping."]
        return lines + lighting.head[1:]
    return lines + lighting.head + ["// No sRGB encoding, no tone mapping."]


def phong_fragment(title: str, lighting: Lighting) -> str:
    """Phong shading: the lighting in the fragment shader, on the interpolated P and N."""
    lines = ["#version 300 es", "precision highp float;", f"// phongcalc: {title}"]
    lines += stage_head("Fragment shader", lighting, "per pixel (Phong shading)",
                        "then clamped to [0, 1]")
    lines += ["// L points from the surface point toward the light, V toward the eye.", ""]
    lines += lighting.declarations
    lines += [
        "",
        "in vec3 vP;  // the surface point P, view coordinates",
        "in vec3 vN;  // the surface normal N, view coordinates",
        "out vec4 fragColor;",
    ]
    lines += lighting.helpers
    lines += ["", "void main() {"] + indented(NORMALIZE["phong"] + lighting.body)
    if lighting.clamped:
        lines += [
            "",
            "  // Clamp to [0, 1] for display.",
            f"  fragColor = vec4(clamp({lighting.colour}, 0.0, 1.0), 1.0);",
        ]
    else:
        lines.append(f"  fragColor = vec4({lighting.colour}, 1.0);")
    return "\n".join(lines + ["}", ""])


def gouraud_vertex(title: str, lighting: Lighting) -> str:
    """Gouraud shading: the lighting in the vertex shader, the colour out unclamped."""
    lines = ["#version 300 es", f"// phongcalc: {title}"]
    lines += stage_head(
        "Vertex shader", lighting, "per vertex (Gouraud shading)",
        "left unclamped: the rasterizer interpolates it across the triangle and the\n"
        "// fragment shader clamps it to [0, 1]",
    )
    lines += ["// L points from the surface point toward the light, V toward the eye.", ""]
    lines += BUILT_INS.splitlines() + [""] + lighting.declarations
    lines += ["", "out vec3 vI;  // the colour at this vertex, unclamped"]
    lines += lighting.helpers
    lines += [
        "",
        "void main() {",
        "  // P and N in view coordinates.",
        "  vec4 P = modelViewMatrix * vec4(position, 1.0);",
        "  vec3 vP = P.xyz;",
        "  vec3 vN = normalMatrix * normal;",
        "  gl_Position = projectionMatrix * P;",
    ]
    lines += indented(NORMALIZE["gouraud"] + lighting.body)
    lines += ["", "  // Out unclamped: interpolated, then clamped in the fragment shader."]
    lines += [f"  vI = {lighting.colour};", "}", ""]
    return "\n".join(lines)


def n_dot_l_lighting(problem: Problem) -> Lighting:
    """The lecture's first shader: max(0, N̂·L̂) of the first light, as a grey level."""
    if not problem.lights:
        raise PhongError(
            f"{problem.path}: the n-dot-l shader needs a light; add a [[lights]] table."
        )
    light = problem.lights[0]
    body = light_vector_lines(light, 1, distance=False)
    body += [
        "// max(0, N̂·L̂): the cosine of the angle of incidence, as a grey level.",
        "float N_dot_L = max(0.0, dot(N_hat, L_hat));",
    ]
    return Lighting(
        what="the lecture's N·L shader",
        head=["// Basic diffuse illumination as a grey level (question 10), for light 1."],
        declarations=light_uniform_lines(light, 1, ambient_only=True),
        helpers=[],
        body=body,
        colour="vec3(N_dot_L)",
        clamped=False,
        uniforms=light_uniforms(light, 1, with_colour=False),
    )


def light_uniform_lines(light: Light, i: int, ambient_only: bool = False) -> list[str]:
    """The uniforms of light ``i`` (1-based): its colour, direction or position, and so on."""
    lines = []
    kind = "point light" if light.is_point else "directional light"
    lines.append(
        f"// Light {i}: a {kind}" + (", a spotlight" if light.spot_direction else "") + "."
    )
    if not ambient_only:
        lines.append(f"uniform vec3 I_L{i};             // its intensity I_L")
    if light.is_point:
        lines.append(f"uniform vec3 light_position{i};  // its position, view coordinates")
    else:
        lines.append(f"uniform vec3 L{i};               // toward the light, view coordinates")
    if ambient_only:
        return lines
    if light.attenuation is not None:
        lines.append(f"uniform vec3 attenuation{i};     // (a, b, c): 1/(a + b·d + c·d²)")
    if light.spot_direction is not None:
        lines.append(f"uniform vec3 spot_direction{i};  // D, from the light into the scene")
        lines.append(f"uniform float spot_cos_cutoff{i}; // cos(spot_cutoff)")
        lines.append(f"uniform float spot_exponent{i};")
    return lines


def light_uniforms(light: Light, i: int, with_colour: bool = True) -> dict:
    uniforms: dict[str, float | list[float]] = {}
    if with_colour:
        uniforms[f"I_L{i}"] = vec(light.I_L)
    if light.is_point:
        uniforms[f"light_position{i}"] = vec(light.position)
    else:
        uniforms[f"L{i}"] = vec(light.L)
    if not with_colour:
        return uniforms
    if light.attenuation is not None:
        uniforms[f"attenuation{i}"] = vec(light.attenuation)
    if light.spot_direction is not None:
        uniforms[f"spot_direction{i}"] = vec(light.spot_direction)
        uniforms[f"spot_cos_cutoff{i}"] = spot_cos_cutoff(light.spot_cutoff)
        uniforms[f"spot_exponent{i}"] = float(light.spot_exponent)
    return uniforms


def spot_cos_cutoff(cutoff: Fraction) -> float:
    """cos(cutoff) for the cone test −L̂·D̂ ≥ cos(cutoff); −1 for 180° (no cone)."""
    if cutoff == 180:
        return -1.0
    if cutoff == 90:
        return 0.0
    return math.cos(math.radians(float(cutoff)))


def light_vector_lines(light: Light, i: int, distance: bool) -> list[str]:
    if light.is_point:
        lines = [
            "// L = light position − P, then L̂ = L/‖L‖.",
            f"vec3 L = light_position{i} - vP;",
        ]
        if distance:
            lines.append("float d = length(L);  // the light's distance")
        lines.append("vec3 L_hat = normalize(L);")
        return lines
    return [
        "// L̂ = L/‖L‖ (a directional light: the same L at every point).",
        f"vec3 L_hat = normalize(L{i});",
    ]


FLOAT32_MAX = Fraction((2**24 - 1) << 104)  # the largest float32, (2 − 2^−23)·2^127 ≈ 3.4e38


def check_float32(problem: Problem) -> None:
    """Every value that becomes a uniform must fit a GLSL ``float`` (32 bits; inf on the GPU)."""
    values = [("I_a", problem.I_a), ("k_a", problem.k_a), ("k_d", problem.k_d)]
    values += [("k_s", problem.k_s), ("n", (problem.n,))]
    for i, light in enumerate(problem.lights):
        for key in ("I_L", "L", "position", "attenuation", "spot_direction"):
            if getattr(light, key) is not None:
                values.append((f"[[lights]][{i}] {key}", getattr(light, key)))
        values.append((f"[[lights]][{i}] spot_exponent", (light.spot_exponent,)))
    for what, xs in values:
        if any(abs(x) > FLOAT32_MAX for x in xs):
            raise PhongError(
                f'{problem.path}: "{what}" is beyond a shader\'s 32-bit float (largest 3.4e38); '
                "give a smaller value."
            )


def model_lighting(problem: Problem) -> Lighting:
    """The model's lighting, with only the planned effects."""
    plan = plan_scene(problem, point=False)
    head = [f"//   {equation(problem, plan)}"]
    # The plan's sentences, but those about the derivation's bookkeeping (a shader works on vec3,
    # so a zero channel costs nothing; a dropped light is named where its uniforms would be).
    head += [f"// {s}" for s in plan.sentences if not s.startswith(("Channel", "Light "))]
    if plan.needs_V and problem.gate_specular:
        head.append("// The specular gate is on: no highlight from a light behind the surface.")
    elif plan.needs_V:
        head.append("// The specular gate is off: the bare lecture formula.")
    lines: list[str] = []
    uniforms: dict[str, float | list[float]] = {}
    any_diffuse = any(lp.diffuse for lp in plan.lights if lp.included)
    if plan.needs_V:
        lines.append(
            "uniform bool isOrthographic;  // set by three.js: true for an orthographic camera"
        )
    if plan.ambient:
        lines += [
            "uniform vec3 I_a;  // the ambient light",
            "uniform vec3 k_a;  // ambient reflectance",
        ]
        uniforms["I_a"] = vec(problem.I_a)
        uniforms["k_a"] = vec(problem.k_a)
    if any_diffuse:
        lines.append("uniform vec3 k_d;  // diffuse reflectance")
        uniforms["k_d"] = vec(problem.k_d)
    if plan.needs_V:
        lines += [
            "uniform vec3 k_s;  // specular reflectance",
            "uniform float n;   // the shininess exponent",
        ]
        uniforms["k_s"] = vec(problem.k_s)
        uniforms["n"] = float(problem.n)
    for lp, light in zip(plan.lights, problem.lights, strict=True):
        if not lp.included:
            lines.append(f"// Light {lp.index + 1} drops out: {lp.reason}.")
            continue
        lines += light_uniform_lines(light, lp.index + 1)
        uniforms.update(light_uniforms(light, lp.index + 1))
    helpers = []
    if plan.needs_V or any(lp.included and lp.spotlight for lp in plan.lights):
        helpers = POW0.splitlines()
    body = []
    if plan.needs_V:
        body += [
            "// V̂ toward the eye: the eye at the origin of view coordinates, or along +z for an",
            "// orthographic camera.",
            "vec3 V_hat = isOrthographic ? vec3(0.0, 0.0, 1.0) : normalize(-vP);",
        ]
    if plan.ambient:
        body += ["// Ambient: I_a·k_a.", "vec3 I = I_a * k_a;"]
    else:
        body += [f"// No ambient, since {plan.skipped['ambient']}.", "vec3 I = vec3(0.0);"]
    for lp, light in zip(plan.lights, problem.lights, strict=True):
        if lp.included:
            terms = light_lines(problem, lp, light, lp.index + 1)
            body += ["", f"{{ // Light {lp.index + 1}"] + indented(terms) + ["}"]
    return Lighting(
        what=f"the {MODEL_NAMES[problem.model]} model",
        head=head,
        declarations=lines,
        helpers=helpers,
        body=body,
        colour="I",
        clamped=True,
        uniforms=uniforms,
    )


def light_lines(problem: Problem, lp, light: Light, i: int) -> list[str]:
    """One light's terms, one line per step of the derivation."""
    lines = light_vector_lines(light, i, distance=lp.attenuation)
    lines += [
        "// N̂·L̂, the cosine of the angle of incidence.",
        "float N_dot_L = dot(N_hat, L_hat);",
        "// Light reaching the point: I_L (· attenuation · spot factor).",
        f"vec3 I_in = I_L{i};",
    ]
    if lp.attenuation:
        lines += [
            "// Attenuation: 1/(a + b·d + c·d²) (OpenGL).",
            f"I_in *= 1.0 / (attenuation{i}.x + attenuation{i}.y * d + attenuation{i}.z * d * d);",
        ]
    if lp.spotlight:
        lines += [
            "// Spotlight: max(0, −L̂·D̂)^exponent inside the cone, 0 outside (OpenGL 1.x, §2.14.1);",
            "// a cutoff of 180° (cos = −1) is no spotlight: the factor is 1 (OpenGL, Mesa).",
            f"float spot_cos = dot(-L_hat, normalize(spot_direction{i}));",
            f"I_in *= spot_cos_cutoff{i} == -1.0 ? 1.0"
            f" : spot_cos >= spot_cos_cutoff{i} ? pow0(spot_cos, spot_exponent{i}) : 0.0;",
        ]
    if lp.diffuse:
        lines += [
            "// Diffuse: I_L·k_d·max(0, N̂·L̂).",
            "I += I_in * k_d * max(0.0, N_dot_L);",
        ]
    else:
        lines.append(f"// No diffuse: {lp.diffuse_reason}.")
    if not lp.specular:
        lines.append(f"// No specular: {lp.specular_reason}.")
        return lines
    if problem.model == "phong":
        lines += [
            "// Reflect L̂ about N̂: R̂ = 2N̂(N̂·L̂) − L̂ = reflect(−L̂, N̂).",
            "vec3 R_hat = reflect(-L_hat, N_hat);",
            "float R_dot_V = dot(R_hat, V_hat);",
        ]
        term = "pow0(R_dot_V, n)"
        what = "Specular: I_L·k_s·max(0, R̂·V̂)^n"
    else:
        lines += [
            "// The half vector: Ĥ = (L̂ + V̂)/‖L̂ + V̂‖; where L̂ = −V̂ it is undefined: N̂·Ĥ = 0.",
            "vec3 H = L_hat + V_hat;",
            "float N_dot_H = length(H) > 0.0 ? dot(N_hat, H) / length(H) : 0.0;",
        ]
        term = "pow0(N_dot_H, n)"
        what = "Specular: I_L·k_s·max(0, N̂·Ĥ)^n"
    if problem.gate_specular:
        lines += [
            f"// {what}, gated: none where N̂·L̂ ≤ 0.",
            f"if (N_dot_L > 0.0) I += I_in * k_s * {term};",
        ]
    else:
        lines += [f"// {what} (no gate).", f"I += I_in * k_s * {term};"]
    return lines
