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
    }


def test_cli_shader_glsl_prints_both_shaders_and_the_values():
    result = runner.invoke(app, ["shader", POINT_P, "--effect", "n-dot-l"])
    assert result.exit_code == 0, result.output
    assert "// ---- vertex shader ----" in result.output
    assert "// ---- fragment shader ----" in result.output
    assert "//   L1 = [-10.0, 0.0, 0.0]" in result.output


def test_demo_page_carries_the_shader_the_teapot_and_an_import_map():
    page = demo_page(load_problem(POINT_P), "../node_modules/three")
    importmap = json.loads(re.search(r'<script type="importmap">(.*?)</script>', page).group(1))
    assert importmap["imports"]["three"] == "../node_modules/three/build/three.module.js"
    assert "from 'three/addons/geometries/TeapotGeometry.js'" in page
    assert "readPixels" in page and "preserveDrawingBuffer: true" in page
    scene = json.loads(re.search(r'id="scene">(.*?)</script>', page, re.S).group(1))
    assert scene["program"]["uniforms"] == shader_program(load_problem(POINT_P)).uniforms
    assert scene["layout"]["orthographic"] is True


def test_demo_turns_the_scene_into_the_camera_view(tmp_path):
    """A pinhole at the eye looks at the sphere: the centre lands on −z, distances stay."""
    problem = replace(write(tmp_path, TWO_LIGHTS), eye=(Fraction(0), Fraction(0), Fraction(2)))
    page = demo_page(problem, "x")
    scene = json.loads(re.search(r'id="scene">(.*?)</script>', page, re.S).group(1))
    layout, uniforms = scene["layout"], scene["program"]["uniforms"]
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
    page = demo_page(load_problem(POINT_P), "x")
    scene = json.loads(re.search(r'id="scene">(.*?)</script>', page, re.S).group(1))
    assert scene["program"]["uniforms"] == shader_program(load_problem(POINT_P)).uniforms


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
    assert run.stdout.startswith("// ---- vertex shader ----\n")
    assert run.stderr.splitlines()[-1] == "[]"
