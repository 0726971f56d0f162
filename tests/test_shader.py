"""``phongcalc shader`` and ``demo``: only the planned effects, the problem's uniforms, the page.

That the shaders compile, link and agree with phongcalc pixel for pixel is tests/test_browser.py's
part (headless Chromium); here the text and the values are checked.
"""

import json
import math
import re
import subprocess
import sys
from dataclasses import replace
from fractions import Fraction

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import PROBLEMS, ROOT
from phongcalc.cli import app
from phongcalc.errors import PhongError
from phongcalc.gpu.demo import THREE_FILES, THREE_VERSION, demo_page
from phongcalc.gpu.glsl import shader_program
from phongcalc.input.toml import load_problem
from phongcalc.model.engine import shade
from test_bad_input import refused

runner = CliRunner()
POINT_P = "problems/q08-point-p.toml"


def code_of(glsl: str) -> str:
    """The shader without its comments, so a check sees only what the GPU runs."""
    return re.sub(r"//[^\n]*", "", glsl)


def write(tmp_path, body: str):
    path = tmp_path / "p.toml"
    path.write_text(body, encoding="utf-8")
    return load_problem(path)


TWO_LIGHTS = """
[problem]
title = "A point light with attenuation and a spotlight"
[ambient]
I_a = 0.2
[material]
k_a = 0.5
k_d = [0.7, 0.4, 0.2]
k_s = 0.5
n = 10
[[lights]]
I_L = 1
position = [0, 5, 0]
attenuation = [1, 0.5, 0.25]
[[lights]]
I_L = [0.5, 0.5, 1]
position = [3, 0, 0]
spot_direction = [-1, 0, 0]
spot_cutoff = 60
spot_exponent = 2
[geometry]
N = [0, 1, 1]
P = [0, 0, -4]
eye = [0, 0, 0]
"""


def test_point_p_shader_has_each_term_and_the_problem_uniforms():
    """Lecture Q8: I_a = 0.2, k_a = k_d = [0.6, 0.6, 0], k_s = [0.5, 0.5, 0], n = 50."""
    program = shader_program(load_problem(POINT_P))
    code = code_of(program.fragment)
    assert "vec3 R_hat = reflect(-L_hat, N_hat);" in code  # R̂ = reflect(−L̂, N̂), GLSL's incident
    assert "if (N_dot_L > 0.0) I += I_in * k_s * pow0(R_dot_V, n);" in code  # the gate
    assert "I += I_in * k_d * max(0.0, N_dot_L);" in code
    assert "vec3 I = I_a * k_a;" in code
    assert "fragColor = vec4(clamp(I, 0.0, 1.0), 1.0);" in code
    assert program.uniforms == {
        "I_a": [0.2, 0.2, 0.2],
        "k_a": [0.6, 0.6, 0.0],
        "k_d": [0.6, 0.6, 0.0],
        "k_s": [0.5, 0.5, 0.0],
        "n": 50.0,
        "I_L1": [1.0, 1.0, 1.0],
        "L1": [-10.0, 0.0, 0.0],
    }
    for name in program.uniforms:
        assert re.search(rf"uniform (vec3|float) {name};", program.fragment)
    for absent in ("attenuation", "spot", "light_position", "sRGB(", "toneMapping"):
        assert absent not in code


def test_three_js_conventions_in_the_vertex_shader():
    vertex = shader_program(load_problem(POINT_P)).vertex
    assert vertex.startswith("#version 300 es\n")
    for decl in (
        "uniform mat4 modelViewMatrix;",
        "uniform mat4 projectionMatrix;",
        "uniform mat3 normalMatrix;",
        "in vec3 position;",
        "in vec3 normal;",
        "gl_Position = projectionMatrix * P;",
    ):
        assert decl in vertex


def test_comments_name_each_term_as_the_derivation_does():
    fragment = shader_program(load_problem(POINT_P)).fragment
    for words in (
        "Ambient: I_a·k_a.",
        "Diffuse: I_L·k_d·max(0, N̂·L̂).",
        "Reflect L̂ about N̂: R̂ = 2N̂(N̂·L̂) − L̂",
        "Specular: I_L·k_s·max(0, R̂·V̂)^n",
        "Clamp to [0, 1]",
        "0^0 = 1",
    ):
        assert words in fragment


def test_zero_power_zero_is_spelled_out():
    """GLSL ES 3.00 §8.2 leaves pow(0, 0) undefined; the model takes 0^0 = 1."""
    code = code_of(shader_program(load_problem(POINT_P)).fragment)
    assert "if (y == 0.0) return 1.0;" in code
    assert "return x > 0.0 ? pow(x, y) : 0.0;" in code
    assert code.count("pow(") == 1  # every other power goes through pow0


def test_no_specular_code_when_k_s_is_zero():
    problem = replace(load_problem(POINT_P), k_s=(Fraction(0),) * 3)
    program = shader_program(problem)
    code = code_of(program.fragment)
    for absent in ("reflect(", "pow", "V_hat", "k_s", "isOrthographic", "uniform float n;"):
        assert absent not in code
    assert "k_s" not in program.uniforms and "n" not in program.uniforms
    assert "No specular: k_s = 0." in program.fragment
    assert "I = I_a·k_a + Σ_L [ I_L·k_d·max(0, N̂·L̂) ]" in program.fragment


def test_an_absorbed_light_is_dropped():
    """Lecture Q5: the yellow surface absorbs the blue light: black, and no light uniforms."""
    program = shader_program(load_problem("problems/q05-blue-light.toml"))
    assert program.uniforms == {}
    assert "Light 1 drops out: the material absorbs light 1" in program.fragment
    assert "vec3 I = vec3(0.0);" in code_of(program.fragment)
    assert "I_L1" not in code_of(program.fragment)


def test_attenuation_and_spot_only_where_declared(tmp_path):
    program = shader_program(write(tmp_path, TWO_LIGHTS))
    code = code_of(program.fragment)
    assert "uniform vec3 attenuation1;" in code and "attenuation2" not in code
    assert "uniform vec3 spot_direction2;" in code and "spot_direction1" not in code
    assert program.uniforms["attenuation1"] == [1.0, 0.5, 0.25]
    assert program.uniforms["light_position1"] == [0.0, 5.0, 0.0]
    assert program.uniforms["spot_direction2"] == [-1.0, 0.0, 0.0]
    assert program.uniforms["spot_cos_cutoff2"] == pytest.approx(0.5)  # cos 60°
    assert program.uniforms["spot_exponent2"] == 2.0
    assert "float d = length(L);" in code  # the distance only for the attenuated light
    assert code.count("length(L)") == 1


def test_blinn_phong_and_the_gate_off(tmp_path):
    problem = replace(load_problem(POINT_P), model="blinn-phong", gate_specular=False)
    code = code_of(shader_program(problem).fragment)
    assert "reflect(" not in code
    assert "float N_dot_H = length(H) > 0.0 ? dot(N_hat, H) / length(H) : 0.0;" in code
    assert "I += I_in * k_s * pow0(N_dot_H, n);" in code
    assert "if (N_dot_L > 0.0)" not in code


def test_n_dot_l_is_the_lecture_grey_shader():
    program = shader_program(load_problem(POINT_P), "n-dot-l")
    code = code_of(program.fragment)
    assert "float N_dot_L = max(0.0, dot(N_hat, L_hat));" in code
    assert "fragColor = vec4(vec3(N_dot_L), 1.0);" in code
    assert program.uniforms == {"L1": [-10.0, 0.0, 0.0]}


def test_n_dot_l_needs_a_light():
    problem = replace(load_problem(POINT_P), lights=())
    with pytest.raises(PhongError, match="needs a light"):
        shader_program(problem, "n-dot-l")


NO_LIGHT = """
[problem]
title = "Ambient only"
[ambient]
I_a = 0.2
[material]
k_a = 0.5
k_d = 0.5
k_s = 0
n = 1
[geometry]
N = [0, 0, 1]
V = [0, 0, 1]
"""


def test_the_library_names_no_flag_and_the_cli_does(tmp_path):
    """The library says which shader needs a light; the CLI names its flag, as it always has."""
    path = tmp_path / "p.toml"
    path.write_text(NO_LIGHT, encoding="utf-8")
    with pytest.raises(PhongError) as caught:
        shader_program(load_problem(path), "n-dot-l")
    assert str(caught.value) == (
        f"{path}: the n-dot-l shader needs a light; add a [[lights]] table."
    )
    result = runner.invoke(app, ["shader", str(path), "--effect", "n-dot-l"])
    refused(result, line=f"{path}: --effect n-dot-l needs a light; add a [[lights]] table.")


def test_a_folder_that_is_not_three_is_named_without_the_flag_by_the_library(tmp_path):
    from phongcalc.gpu.demo import NotThreeError, write_demo

    with pytest.raises(NotThreeError) as caught:
        write_demo(load_problem(POINT_P), tmp_path / "p", tmp_path)
    assert str(caught.value).startswith(f"{tmp_path}: has no build/three.module.js; give")
    assert not (tmp_path / "p").exists()


def test_a_three_folder_without_the_teapot_module_the_page_imports_is_refused(tmp_path):
    """A copy of three.js with build/ but not examples/: the page would fail to import its
    teapot; refused before anything is written."""
    from phongcalc.gpu.demo import ThreeFolderError, write_demo

    (tmp_path / "three" / "build").mkdir(parents=True)
    (tmp_path / "three" / "build" / "three.module.js").write_text("export {};\n")
    with pytest.raises(ThreeFolderError, match="has no examples/jsm/geometries/TeapotGeometry.js"):
        write_demo(load_problem(POINT_P), tmp_path / "p", tmp_path / "three")
    assert not (tmp_path / "p").exists()


@pytest.mark.parametrize("path", PROBLEMS, ids=lambda p: p.name)
def test_every_problem_gets_a_shader_with_its_uniforms(path):
    program = shader_program(load_problem(path))
    for name, value in program.uniforms.items():
        assert f" {name};" in program.fragment
        assert all(math.isfinite(x) for x in (value if isinstance(value, list) else [value]))


def test_cli_shader_json_gives_vertex_fragment_uniforms():
    result = runner.invoke(app, ["shader", POINT_P, "--format", "json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    program = shader_program(load_problem(POINT_P))
    assert data == {
        "vertex": program.vertex,
        "fragment": program.fragment,
        "uniforms": program.uniforms,
        "shading": "phong",
        "view_matrix": program.view_matrix,
    }


def eye_space_twin(problem):
    """The problem's lights in the shader's view coordinates as model/transform computes eye
    space, exactly: a Transform record with the shader's view matrix (its entries as fractions:
    a translation by −eye has the eye's own) and the identity model."""
    from phongcalc.model import transform as tf
    from phongcalc.problem import Transform

    view = tuple(tuple(Fraction(x) for x in row) for row in shader_program(problem).view_matrix)
    record = Transform(model=tf.identity(), view=view, model_view=view,
                       normal_matrix=tf.normal_matrix(view), P=problem.P or (Fraction(0),) * 3,
                       N=problem.N, lights=problem.lights)
    return tf.eye_geometry(record, Fraction), view


EYES = [p for p in PROBLEMS if (lambda q: q.eye is not None and q.transform is None)(
    load_problem(p))]


@pytest.mark.parametrize("path", EYES, ids=lambda p: p.name)
def test_uniforms_are_the_eye_space_values_of_a_problem_with_an_eye(path):
    """A problem with an eye off the origin (t01: the eye and its point light at (0, 0, 5)) is
    lit on the GPU in view coordinates, the camera at the origin: light_position was the
    problem's own, so t01's light sat 5 units behind the GPU's eye and its highlight was lost.
    The uniforms must be model/transform's eye-space positions and directions under the view
    matrix the output states (the translation by −eye), and shading there gives the engine's
    colour."""
    problem = load_problem(path)
    program = shader_program(problem)
    eye = [float(x) for x in problem.eye]
    assert program.view_matrix == [[1.0, 0.0, 0.0, -eye[0] + 0.0], [0.0, 1.0, 0.0, -eye[1] + 0.0],
                                   [0.0, 0.0, 1.0, -eye[2] + 0.0], [0.0, 0.0, 0.0, 1.0]]
    g, view = eye_space_twin(problem)
    from phongcalc.model import transform as tf

    moved = []
    for i, light in enumerate(problem.lights, start=1):
        if light.position is not None:
            want, name = g["positions"][i - 1], f"light_position{i}"
        else:
            want, name = tf.apply_vector(view, light.L), f"L{i}"
        moved.append(replace(light, **({"position": want} if light.position is not None
                                       else {"L": want})))
        if name in program.uniforms:
            assert program.uniforms[name] == [float(x) for x in want]
    if problem.is_point and problem.triangle is None:  # the engine in eye space: the same colour
        P = tf.apply_point(view, problem.P)
        there = replace(problem, P=P, V=tuple(-x for x in P), eye=(Fraction(0),) * 3,
                        lights=tuple(moved))
        assert shade(there, "exact").I == shade(problem, "exact").I
    if path.name.startswith("t01"):
        assert program.uniforms["light_position1"] == [0.0, 0.0, 0.0]  # at the GPU's eye


def test_a_far_scene_is_moved_to_the_eye_before_its_numbers_are_rounded():
    """P at 10^19, its light 1 above it and the eye 5 above: float64 holds neither 10^19 + 1
    nor 10^19 + 5, so moving the rounded light by the rounded eye gave (0, 3, 0); the exact
    move R·(x − E) is (0, 3, −4)."""
    far = 10**19
    problem = replace(load_problem(POINT_P), P=(0, 0, Fraction(far)), N=(0, 0, 1),
                      eye=(0, 0, Fraction(far + 5)), V=(0, 0, 5))
    problem = replace(problem, lights=(replace(problem.lights[0], L=None,
                                               position=(0, 3, Fraction(far + 1))),))
    assert shader_program(problem).uniforms["light_position1"] == [0.0, 3.0, -4.0]


def test_a_surface_point_past_float32_in_view_coordinates_is_refused_in_one_line(tmp_path):
    """The eye at 2e38 and P at −2e38 each fit a 32-bit float; P seen from the eye, 4e38 away,
    does not: the GPU would draw it at inf."""
    text = (ROOT / POINT_P).read_text(encoding="utf-8").replace(
        "[geometry]\n", "[geometry]\nP = [0, 0, -2e38]\neye = [0, 0, 2e38]\n")
    text = re.sub(r"(?m)^V = .*\n", "", text).replace("L = [-10, 0, 0]", "position = [0, 3, 0]")
    path = tmp_path / "far.toml"
    path.write_text(text, encoding="utf-8")
    refused(runner.invoke(app, ["shader", str(path)]),
            line=f'{path}: [geometry] "P" is beyond a shader\'s 32-bit float (largest 3.4e38) in '
                 "view coordinates, the eye at the origin; move the eye nearer the scene.")


def test_an_orthographic_problem_is_turned_so_that_V_is_plus_z(tmp_path):
    """With V alone (no eye) the GPU's V̂ is (0, 0, 1): the view turns V there, and every
    direction with it, so N̂·L̂, R̂·V̂ are the engine's (a rotation keeps dot products)."""
    problem = replace(write(tmp_path, TWO_LIGHTS), eye=None, P=None,
                      V=(Fraction(1), Fraction(2), Fraction(2)))
    problem = replace(problem, lights=(replace(problem.lights[0], position=None, attenuation=None,
                                               L=(Fraction(0), Fraction(1), Fraction(1))),))
    program = shader_program(problem)
    R = np.array(program.view_matrix)[:3, :3]
    assert R @ np.array([1, 2, 2]) / 3 == pytest.approx([0, 0, 1], abs=1e-15)
    assert np.array(program.uniforms["L1"]) == pytest.approx(R @ [0, 1, 1], abs=1e-15)
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-15, rtol=0)


def test_cli_shader_glsl_prints_both_shaders_and_the_values():
    result = runner.invoke(app, ["shader", POINT_P, "--effect", "n-dot-l"])
    assert result.exit_code == 0, result.output
    assert "// ---- vertex shader (phong.vert) ----" in result.output
    assert "// ---- fragment shader (phong.frag) ----" in result.output
    assert "//   L1 = [-10.0, 0.0, 0.0]" in result.output


def scene_of(page: str) -> dict:
    return json.loads(re.search(r'id="scene">(.*?)</script>', page, re.S).group(1))


def test_demo_page_carries_both_shadings_the_teapot_and_an_import_map():
    page = demo_page(load_problem(POINT_P), "../node_modules/three")
    importmap = json.loads(re.search(r'<script type="importmap">(.*?)</script>', page).group(1))
    assert importmap["imports"]["three"] == "../node_modules/three/build/three.module.js"
    assert "from 'three/addons/geometries/TeapotGeometry.js'" in page
    assert "readPixels" in page and "preserveDrawingBuffer: true" in page
    scene = scene_of(page)
    for shading in ("phong", "gouraud"):
        program = shader_program(load_problem(POINT_P), shading=shading)
        texts = {"vertex": program.vertex, "fragment": program.fragment}
        assert scene["programs"][shading] == texts
        assert scene["uniforms"] == program.uniforms
    assert "'Gouraud: lit per vertex'" in page  # the switch between them
    assert scene["layout"]["orthographic"] is True
    assert "PhongGL" not in page  # the WebGL 2 view is the offline page's


def test_demo_turns_the_scene_into_the_camera_view(tmp_path):
    """A pinhole at the eye looks at the sphere: the centre lands on −z, distances stay."""
    problem = replace(write(tmp_path, TWO_LIGHTS), eye=(Fraction(0), Fraction(0), Fraction(2)))
    scene = scene_of(demo_page(problem, "x"))
    layout, uniforms = scene["layout"], scene["uniforms"]
    assert layout["orthographic"] is False
    # P = (0, 0, −4) is 6 from the eye, so r = 6/5 and C = P − r·N̂.
    assert layout["radius"] == pytest.approx(1.2)
    C = np.array([0, 0, -4]) - 1.2 * np.array([0, 1, 1]) / math.sqrt(2)
    assert layout["center"] == pytest.approx([0, 0, -np.linalg.norm(C - [0, 0, 2])], abs=1e-12)
    light = np.array(uniforms["light_position1"])
    assert np.linalg.norm(light) == pytest.approx(np.linalg.norm(np.array([0, 5, 0]) - [0, 0, 2]))
    spot = np.array(uniforms["spot_direction2"])
    assert np.linalg.norm(spot) == pytest.approx(1.0)
    # Turning preserves angles: the spotlight's direction against the light-to-centre line.
    to_centre = np.array(layout["center"]) - np.array(uniforms["light_position2"])
    original = C - np.array([3, 0, 0])
    cos = lambda a, b: a @ b / np.linalg.norm(a) / np.linalg.norm(b)  # noqa: E731
    assert cos(spot, to_centre) == pytest.approx(cos(np.array([-1, 0, 0]), original))


def test_demo_of_a_view_coordinate_problem_keeps_the_uniforms():
    """Lecture Q8 is in view coordinates already (V along +z): the page's uniforms are the CLI's."""
    scene = scene_of(demo_page(load_problem(POINT_P), "x"))
    assert scene["uniforms"] == shader_program(load_problem(POINT_P)).uniforms


def importmap_of(page: str) -> dict:
    return json.loads(re.search(r'<script type="importmap">(.*?)</script>', page).group(1))


def test_cli_demo_loads_a_pinned_three_with_integrity_and_says_how_to_serve_it(tmp_path):
    """Without --three the page imports the pinned CDN version, every module with its hash."""
    out = tmp_path / "q08"
    result = runner.invoke(app, ["demo", POINT_P, "--out", str(out)])
    assert result.exit_code == 0, result.output
    importmap = importmap_of((out / "index.html").read_text(encoding="utf-8"))
    base = f"https://cdn.jsdelivr.net/npm/three@{THREE_VERSION}/"
    assert importmap["imports"] == {
        "three": base + "build/three.module.js",
        "three/addons/": base + "examples/jsm/",
    }
    assert importmap["integrity"] == {base + name: sri for name, sri in THREE_FILES.items()}
    assert all(re.fullmatch(r"sha384-[A-Za-z0-9+/]{64}", sri) for sri in THREE_FILES.values())
    # The page is all a server needs: serve the output folder alone, on this machine only.
    assert f"python3 -m http.server --bind 127.0.0.1 --directory {out} 8000" in result.output
    assert "http://127.0.0.1:8000/index.html" in result.output
    assert list(out.iterdir()) == [out / "index.html"]


def test_cli_demo_with_a_local_three_copies_the_modules_the_page_imports(tmp_path):
    three = tmp_path / "three"
    for k, name in enumerate(THREE_FILES):
        (three / name).parent.mkdir(parents=True, exist_ok=True)
        (three / name).write_text(f"// module {k}\n", encoding="utf-8")
    out = tmp_path / "page"
    result = runner.invoke(app, ["demo", POINT_P, "--out", str(out), "--three", str(three)])
    assert result.exit_code == 0, result.output
    for name in THREE_FILES:
        assert (out / "three" / name).read_bytes() == (three / name).read_bytes()
    importmap = importmap_of((out / "index.html").read_text(encoding="utf-8"))
    assert importmap == {
        "imports": {
            "three": "./three/build/three.module.js",
            "three/addons/": "./three/examples/jsm/",
        }
    }


def test_the_shader_command_loads_no_numpy():
    """The GLSL is text from the plan: ``phongcalc shader`` imports neither numpy nor sympy
    (the demo page, which places a camera, does)."""
    code = (
        "import sys\n"
        "sys.argv = ['phongcalc', 'shader', 'problems/q08-point-p.toml']\n"
        "from phongcalc.cli import main\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "sys.stderr.write(repr(sorted({'numpy', 'sympy', 'mpmath'} & set(sys.modules))))\n"
    )
    run = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         timeout=120)
    assert run.stdout.startswith("// ---- vertex shader (phong.vert) ----\n")
    assert run.stderr.splitlines()[-1] == "[]"


# Gouraud shading: the lighting in the vertex shader ---------------------------------------------
def test_gouraud_lights_each_vertex_and_passes_the_colour_unclamped():
    """The vertex shader computes the model (the same lines as Phong shading's fragment shader)
    and passes I as a varying, unclamped; the fragment shader only clamps it."""
    problem = load_problem(POINT_P)
    phong, gouraud = shader_program(problem), shader_program(problem, shading="gouraud")
    vertex, fragment = code_of(gouraud.vertex), code_of(gouraud.fragment)
    assert gouraud.uniforms == phong.uniforms and gouraud.shading == "gouraud"
    assert "out vec3 vI;" in vertex and "vI = I;" in vertex and "clamp(" not in vertex
    assert "in vec3 vI;" in fragment
    assert "fragColor = vec4(clamp(vI, 0.0, 1.0), 1.0);" in fragment
    for line in ("vec3 R_hat = reflect(-L_hat, N_hat);", "I += I_in * k_d * max(0.0, N_dot_L);",
                 "if (N_dot_L > 0.0) I += I_in * k_s * pow0(R_dot_V, n);"):
        assert line in vertex and line in code_of(phong.fragment) and line not in fragment
    for name in gouraud.uniforms:  # declared where they are used: the vertex shader
        assert re.search(rf"uniform (vec3|float) {name};", gouraud.vertex)
        assert f" {name};" not in gouraud.fragment
    assert "vec3 vN = normalMatrix * normal;" in vertex
    assert "gl_Position = projectionMatrix * P;" in vertex


def test_gouraud_n_dot_l_is_the_grey_per_vertex():
    program = shader_program(load_problem(POINT_P), "n-dot-l", "gouraud")
    assert "float N_dot_L = max(0.0, dot(N_hat, L_hat));" in code_of(program.vertex)
    assert "vI = vec3(N_dot_L);" in code_of(program.vertex)
    assert program.uniforms == {"L1": [-10.0, 0.0, 0.0]}


def test_an_unknown_shading_is_named():
    with pytest.raises(PhongError, match='shading "flat" is not supported; choose one of phong'):
        shader_program(load_problem(POINT_P), shading="flat")


# shader --out DIR: the two files, read back ------------------------------------------------------
def values_in(glsl: str) -> dict:
    """The uniform values a shader file carries in its closing comments, read back."""
    _, _, values = glsl.partition("// ---- uniform values (view coordinates) ----\n")
    found = re.findall(r"^//   (\w+) = (.*)$", values, re.M)
    return {name: json.loads(value) for name, value in found}


def view_in(glsl: str) -> list:
    """The view matrix the uniform values are stated in, read back."""
    return json.loads(re.search(r"^// view_matrix = (.*) \(problem → view coordinates\)$", glsl,
                                re.M).group(1))


@pytest.mark.parametrize("shading", ["phong", "gouraud"])
def test_shader_out_writes_the_vertex_and_fragment_files(tmp_path, shading):
    out = tmp_path / "shaders"
    result = runner.invoke(app, ["shader", POINT_P, "--shading", shading, "--out", str(out)])
    assert result.exit_code == 0, result.output
    vert, frag = out / f"{shading}.vert", out / f"{shading}.frag"
    assert result.output == f"wrote {vert}\nwrote {frag}\n"
    assert sorted(out.iterdir()) == sorted([vert, frag])
    program = shader_program(load_problem(POINT_P), shading=shading)
    vertex, fragment = vert.read_text(encoding="utf-8"), frag.read_text(encoding="utf-8")
    lighting, other = (vertex, fragment) if shading == "gouraud" else (fragment, vertex)
    assert vertex.startswith(program.vertex) and fragment.startswith(program.fragment)
    assert values_in(lighting) == program.uniforms and values_in(other) == {}
    assert view_in(lighting) == program.view_matrix
    # Without --force an existing file stays; the stream listing is the two files' text.
    before = vert.read_bytes()
    refused(runner.invoke(app, ["shader", POINT_P, "--shading", shading, "--out", str(out)]),
            "--force")
    assert vert.read_bytes() == before
    listing = runner.invoke(app, ["shader", POINT_P, "--shading", shading]).output
    assert program.vertex in listing and program.fragment in listing
    assert values_in(listing) == program.uniforms


def test_shader_out_is_glsl_only(tmp_path):
    result = runner.invoke(app, ["shader", POINT_P, "--out", str(tmp_path), "--format", "json"])
    refused(result, line="--out writes GLSL files; drop --format json, or --out to print the JSON.")


# demo --offline: plain WebGL 2 ----------------------------------------------------------------
def test_the_offline_page_carries_webgl2_and_the_teapot_and_names_no_host(tmp_path):
    import base64

    from phongcalc.input.bundled import mesh_file, template_text
    from phongcalc.input.obj import read_obj
    from phongcalc.pictures.mesh import placed

    out = tmp_path / "off"
    result = runner.invoke(app, ["demo", POINT_P, "--out", str(out), "--offline"])
    assert result.exit_code == 0, result.output
    assert f"open it:  {(out / 'index.html').resolve().as_uri()}" in result.output
    page = (out / "index.html").read_text(encoding="utf-8")
    assert "http://" not in page and "https://" not in page and "from 'three'" not in page
    assert importmap_of(page) == {"imports": {}}
    assert template_text("webgl2.js") in page
    teapot = scene_of(page)["teapot"]
    mesh = read_obj(mesh_file("teapot"))
    decode = lambda key, t: np.frombuffer(base64.b64decode(teapot[key]), t)  # noqa: E731
    positions = decode("positions", "<f4").reshape(-1, 3)
    assert np.array_equal(positions, placed(mesh, np.zeros(3), 1.0).astype(np.float32))
    assert np.array_equal(decode("indices", "<u4").reshape(-1, 3), mesh.triangles)
    normals = decode("normals", "<f4").reshape(-1, 3)
    assert np.allclose(np.linalg.norm(normals, axis=1), 1, atol=1e-6)
    assert np.allclose(np.linalg.norm(positions, axis=1).max(), 1, atol=1e-6)  # unit reach


def test_offline_and_a_three_folder_are_one_or_the_other(tmp_path):
    result = runner.invoke(app, ["demo", POINT_P, "--out", str(tmp_path / "o"), "--offline",
                                 "--three", str(tmp_path)])
    refused(result, line="--offline draws without three.js; drop --three or --offline.")
    assert not (tmp_path / "o").exists()


# demo --three DIR: only the folder's own regular files are copied -------------------------------
def three_folder(tmp_path):
    three = tmp_path / "three"
    for k, name in enumerate(THREE_FILES):
        (three / name).parent.mkdir(parents=True, exist_ok=True)
        (three / name).write_text(f"// module {k}\n", encoding="utf-8")
    return three


def test_a_link_out_of_the_three_folder_is_refused_and_nothing_is_written(tmp_path):
    """A build/three.module.js that links to a file outside DIR (a secret) is not copied into the
    folder a server then publishes: one line names the file, exit 2, no page."""
    three = three_folder(tmp_path)
    secret = tmp_path / "secret.txt"
    secret.write_text("SECRET", encoding="utf-8")
    module = three / "build" / "three.module.js"
    module.unlink()
    module.symlink_to(secret)
    out = tmp_path / "page"
    result = runner.invoke(app, ["demo", POINT_P, "--out", str(out), "--three", str(three)])
    refused(result, line=f"--three {module}: a link to {secret}, outside {three}; phongcalc "
            "copies only the folder's own files: put the file itself there.")
    assert not out.exists()
    # A link through a linked folder is refused the same way.
    module.unlink()
    module.write_text("// ok\n", encoding="utf-8")
    addons = three / "examples" / "jsm" / "geometries"
    for f in addons.iterdir():
        f.unlink()
    addons.rmdir()
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "elsewhere" / "TeapotGeometry.js").write_text("SECRET", encoding="utf-8")
    addons.symlink_to(tmp_path / "elsewhere")
    refused(runner.invoke(app, ["demo", POINT_P, "--out", str(out), "--three", str(three)]),
            "TeapotGeometry.js: a link to", "outside")
    assert not out.exists()
    # A link to nothing outside the folder is not skipped: refused as well.
    core = three / "build" / "three.core.js"
    core.unlink()
    core.symlink_to(tmp_path / "missing.js")
    addons.unlink()
    addons.mkdir()
    (addons / "TeapotGeometry.js").write_text("// teapot\n", encoding="utf-8")
    refused(runner.invoke(app, ["demo", POINT_P, "--out", str(out), "--three", str(three)]),
            line=f"--three {core}: a link to {tmp_path / 'missing.js'}, outside {three}; "
            "phongcalc copies only the folder's own files: put the file itself there.")
    assert not out.exists()


def test_links_inside_the_three_folder_and_hard_links_are_its_own_files(tmp_path):
    three = three_folder(tmp_path)
    module = three / "build" / "three.module.js"
    (three / "build" / "real.js").write_text("// the module itself\n", encoding="utf-8")
    module.unlink()
    module.symlink_to("real.js")  # inside the folder: followed
    core = three / "build" / "three.core.js"
    core.unlink()
    (tmp_path / "core.js").write_text("// core\n", encoding="utf-8")
    import os

    os.link(tmp_path / "core.js", core)  # a hard link is the folder's own file
    linked = tmp_path / "linked-three"
    linked.symlink_to(three)  # the folder given may itself be a link
    out = tmp_path / "page"
    result = runner.invoke(app, ["demo", POINT_P, "--out", str(out), "--three", str(linked)])
    assert result.exit_code == 0, result.output
    copied = out / "three" / "build"
    assert (copied / "three.module.js").read_text(encoding="utf-8") == "// the module itself\n"
    assert (copied / "three.core.js").read_text(encoding="utf-8") == "// core\n"
    assert not (copied / "three.module.js").is_symlink()


def test_a_fifo_in_the_three_folder_is_refused_without_waiting(tmp_path):
    import os

    three = three_folder(tmp_path)
    core = three / "build" / "three.core.js"
    core.unlink()
    os.mkfifo(core)  # opening it would wait for a writer
    out = tmp_path / "page"
    result = runner.invoke(app, ["demo", POINT_P, "--out", str(out), "--three", str(three)])
    refused(result, line=f"--three {core}: is not a regular file (a device or a pipe); put the "
            "file there.")
    assert not out.exists()


def test_the_demo_server_serves_the_folders_own_files_only(tmp_path):
    """A FIFO (whose open would hang the server), a link out and a folder listing are all 404;
    the page and a file reached through a link inside the folder are served."""
    import os
    import threading
    import urllib.error
    import urllib.request

    from phongcalc.gpu.demo import demo_server

    out = tmp_path / "site"
    assert runner.invoke(app, ["demo", POINT_P, "--out", str(out), "--offline"]).exit_code == 0
    os.mkfifo(out / "pipe.js")
    (tmp_path / "secret.txt").write_text("SECRET", encoding="utf-8")
    (out / "leak.txt").symlink_to(tmp_path / "secret.txt")
    (out / "sub").mkdir()
    (out / "sub" / "a.js").write_text("// a\n", encoding="utf-8")
    (out / "b.js").symlink_to("sub/a.js")
    server = demo_server(out, 0)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    base = f"http://127.0.0.1:{server.server_address[1]}"
    try:
        for path in ("/pipe.js", "/leak.txt", "/sub/"):
            with pytest.raises(urllib.error.HTTPError) as err:
                urllib.request.urlopen(base + path, timeout=10)
            assert err.value.code == 404, path
        with urllib.request.urlopen(base + "/b.js", timeout=10) as r:
            assert r.read() == b"// a\n"
        with urllib.request.urlopen(base + "/", timeout=10) as r:
            assert r.read() == (out / "index.html").read_bytes()
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=10)
