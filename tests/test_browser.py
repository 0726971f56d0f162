"""The cross-check in a real browser: phongcalc's shader on the GPU against phongcalc's numbers.

Headless Chromium (Debian's ``chromium``; WebGL 2 on the CPU through SwiftShader) draws sphere
problems with the shaders of :mod:`phongcalc.gpu.glsl` through three.js (``demo/node_modules``,
``npm ci`` in ``demo/``), and again through plain WebGL 2 (``webgl2.js``, the offline demo's
view), reads the pixels back with ``readPixels`` (8 bits per channel) and writes them into the
page, which ``--dump-dom`` prints. phongcalc renders the same scenes with
:func:`phongcalc.pictures.image.render_sphere` (float32, the batch path); every pixel the GPU drew
must agree within 1/255 per channel, and the two ways of drawing must agree with each other.

A triangle facing an orthographic camera holds Phong and Gouraud shading to the engine at pixel
centres whose barycentric weights are known exactly (with an orthographic camera, interpolation
in screen space and perspective-correct interpolation are the same): Phong shading to the engine
at the interpolated point and normal, Gouraud shading to the engine's unclamped colours at the
three vertices, interpolated with the weights, then clamped.

The mesh puts one vertex at each pixel centre inside the silhouette, at the sphere point that
pixel sees (:func:`phongcalc.pictures.image.sphere_geometry`), with the exact normal there, and the
camera
is orthographic: the rasterizer then evaluates the fragment shader at those pixel centres, where
the interpolated P and N are the vertex's own, so the GPU and phongcalc shade the same geometry.
Pixels on the mesh's border that no triangle covers (alpha 0) are left out; the test checks that
they are few.

Skips only when Chromium or three.js is missing on this machine; ``.ci/run`` installs both and
sets PHONGCALC_REQUIRE_BROWSER=1, which turns the skip into a failure.
"""

from __future__ import annotations

import base64
import functools
import html
import http.server
import json
import os
import re
import shutil
import subprocess
import threading
from dataclasses import replace
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from conftest import PROBLEMS, ROOT
from phongcalc.gpu.glsl import shader_program
from phongcalc.input.bundled import template_text
from phongcalc.input.toml import load_problem
from phongcalc.model.engine import shade
from phongcalc.pictures.image import render_sphere, sphere_geometry
from phongcalc.problem import Light

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
DEMO_DIR = ROOT / "demo"  # package.json and, after npm ci, node_modules
THREE = DEMO_DIR / "node_modules" / "three"
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-gpu-sandbox",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
SIZE = 65  # odd, so one pixel sits on the axis (lecture Q4's brightest pixel)


def require_browser():
    missing = []
    if not Path(CHROMIUM).exists():
        missing.append("chromium is not installed (apt-get install chromium)")
    if not (THREE / "build" / "three.module.js").is_file():
        missing.append("three.js is not installed (npm ci in demo/)")
    if missing:
        reason = "; ".join(missing) + "; .ci/run installs both"
        if os.environ.get("PHONGCALC_REQUIRE_BROWSER"):
            pytest.fail(reason)
        pytest.skip(reason)


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """A local HTTP server: ``/node_modules/three/…`` from demo/, everything else from a tmp dir."""
    require_browser()
    root = tmp_path_factory.mktemp("pages")

    class Handler(http.server.SimpleHTTPRequestHandler):
        def translate_path(self, path):
            if path.startswith("/node_modules/"):
                return str(DEMO_DIR / path.split("?")[0].lstrip("/"))
            return super().translate_path(path)

        def log_message(self, *args):
            pass

    httpd = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(Handler, directory=str(root))
    )
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield root, f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()
    httpd.server_close()


# No network: every host name but this machine's fails to resolve, as on a machine offline.
OFFLINE = ["--host-resolver-rules=MAP * ~NOTFOUND , EXCLUDE 127.0.0.1"]


def dump_dom(url: str, tmp_path: Path, offline: bool = False) -> str:
    """The page's DOM after it has run, from headless Chromium with a fresh profile."""
    profile = tmp_path / "profile"
    profile.mkdir(exist_ok=True)
    flags = FLAGS + (OFFLINE if offline else [])
    run = subprocess.run(
        [CHROMIUM, *flags, f"--user-data-dir={profile}", "--dump-dom", url],
        capture_output=True,
        text=True,
        timeout=180,  # a guard against a hung browser, not a timing assertion
    )
    assert run.returncode == 0, run.stderr[-2000:]
    return run.stdout


IMPORTMAP = json.dumps({"imports": {"three": "/node_modules/three/build/three.module.js"}})


def sphere_mesh(problem, size: int = SIZE):
    """Vertices at the pixel centres inside the silhouette, two triangles per inner cell."""
    mask, P, N, V, _, _ = sphere_geometry(problem, size)
    assert np.allclose(V / np.linalg.norm(V, axis=-1, keepdims=True), [0, 0, 1])
    index = np.full(mask.shape, -1)
    index[mask] = np.arange(mask.sum())
    a, b = index[:-1, :-1], index[:-1, 1:]  # top left, top right
    c, d = index[1:, :-1], index[1:, 1:]  # bottom left, bottom right
    full = (a >= 0) & (b >= 0) & (c >= 0) & (d >= 0)
    # Counter-clockwise on screen (row 0 at the top): (a, c, b) and (b, c, d).
    triangles = np.concatenate(
        [np.stack([a, c, b], -1)[full], np.stack([b, c, d], -1)[full]]
    ).ravel()
    sphere = problem.sphere
    C, r = np.array([float(x) for x in sphere.center]), float(sphere.radius)
    # OrthographicCamera(left, right, top, bottom, near, far) at the origin, looking along −z.
    camera = [C[0] - r, C[0] + r, C[1] + r, C[1] - r, -C[2] - r - 1, -C[2] + r + 1]
    return {
        "positions": P.ravel().tolist(),
        "normals": N.ravel().tolist(),
        "indices": triangles.tolist(),
        "camera": camera,
    }, mask


def case(name: str, problem, mesh_of=None, effect: str = "model", shading: str = "phong"):
    program = shader_program(problem, effect, shading)
    mesh, mask = sphere_mesh(mesh_of or problem)
    data = {"name": name, "vertex": program.vertex, "fragment": program.fragment}
    return {**data, "uniforms": program.uniforms, **mesh}, mask


def read_back(server, tmp_path, cases) -> dict:
    """Every case drawn in one browser run, by three.js and by plain WebGL 2 (webgl2.js): {renderer:
    {name: (error, rgba)}}; a case with no mesh is only compiled (WebGL 2)."""
    root, base = server
    page = template_text("check.html")  # the packaged template, as an installed phongcalc has it
    fill = {
        "__IMPORTMAP__": IMPORTMAP,
        "__CASES__": json.dumps({"size": SIZE, "cases": cases}).replace("</", "<\\/"),
        "__WEBGL2__": template_text("webgl2.js"),
    }
    name = f"check-{tmp_path.name}.html"
    (root / name).write_text(
        re.sub("|".join(fill), lambda m: fill[m.group(0)], page), encoding="utf-8"
    )
    dom = dump_dom(f"{base}/{name}", tmp_path)
    found = re.search(r'<pre id="result">(.*?)</pre>', dom, re.S)
    assert found and found.group(1) != "loading", dom[-2000:]
    results = {}
    for renderer, drawn in json.loads(html.unescape(found.group(1))).items():
        results[renderer] = {}
        for r in drawn:
            rgba = np.frombuffer(base64.b64decode(r["pixels"]), np.uint8).reshape(SIZE, SIZE, 4)
            results[renderer][r["name"]] = (r["error"], rgba[::-1])  # row 0 is the bottom
    return results


def sphere_problem(tmp_path, name: str, body: str):
    path = tmp_path / f"{name}.toml"
    path.write_text(body, encoding="utf-8")
    return load_problem(path)


TWO_LIGHTS = """
[problem]
title = "Phong: a point light with attenuation and a directional light from behind"
[ambient]
I_a = [0.1, 0.2, 0.3]
[material]
k_a = [0.5, 0.5, 0.5]
k_d = [0.7, 0.4, 0.2]
k_s = [0.6, 0.6, 0.3]
n = 20
[[lights]]
I_L = [1.5, 1.5, 1.5]
position = [-3, 2, 2]
attenuation = [0.5, 0.1, 0.02]
[[lights]]
I_L = [0.3, 0.5, 0.8]
L = [1, -0.5, -1]
[geometry]
V = [0, 0, 1]
[sphere]
center = [0.25, -0.5, -4]
radius = 1.5
"""

SPOT_BLINN = """
[problem]
title = "Blinn-Phong under a spotlight, no specular gate"
model = "blinn-phong"
gate_specular = false
[ambient]
I_a = 0.1
[material]
k_a = 0.2
k_d = [0.2, 0.6, 0.9]
k_s = 0.8
n = 35
[[lights]]
I_L = 1
position = [1, 1, 3]
spot_direction = [-1, -1, -3]
spot_cutoff = 20
spot_exponent = 3
[geometry]
V = [0, 0, 10]
[sphere]
center = [0, 0, 0]
radius = 1
"""

ZERO_POWER = """
[problem]
title = "n = 0: the specular term is I_L·k_s wherever the gate lets light through"
[ambient]
I_a = 0
[material]
k_a = 0
k_d = 0.5
k_s = [0.3, 0.2, 0.1]
n = 0
[[lights]]
I_L = 1
L = [0, 1, 1]
[geometry]
V = [0, 0, 1]
[sphere]
center = [0, 0, -2]
radius = 1
"""


def grey_n_dot_l(problem):
    """The lecture's N·L shader as a problem: only max(0, N̂·L̂) of light 1, as grey."""
    light = problem.lights[0]
    one, zero = (Fraction(1),) * 3, (Fraction(0),) * 3
    bare = Light(I_L=one, L=light.L, position=light.position)
    return replace(problem, I_a=zero, k_a=zero, k_d=one, k_s=zero, lights=(bare,))


# A triangle facing the camera (z = −2), its corners at pixel centres of the SIZE × SIZE image
# that the orthographic camera [−1, 1]² frames: A bottom left, B bottom right, C top left
# (counter-clockwise on screen). Pixel (row r, column c) has its centre at
# x = −1 + (2c + 1)/SIZE, y = 1 − (2r + 1)/SIZE, and the weights u = (c − 4)/57 of B and
# v = (61 − r)/57 of C, 1 − u − v of A, exactly; the centroid is pixel (42, 23).
CORNERS = ((61, 4), (61, 61), (4, 4))  # (row, column) of A, B, C
TRIANGLE = """
[problem]
title = "A triangle: a highlight inside the face, a corner lit past 1"
[ambient]
I_a = 0.1
[material]
k_a = 0.3
k_d = [0.6, 0.35, 0.2]
k_s = [0.7, 0.7, 0.5]
n = 30
[[lights]]
I_L = [1, 1, 1]
L = [0, 0, 1]
[[lights]]
I_L = [3, 1, 0.5]
position = [-1.5, -1.5, 0.5]
attenuation = [0.6, 0.2, 0]
[geometry]
N = [0, 0, 1]
P = [0, 0, -2]
V = [0, 0, 1]
"""


def pixel_centre(row: int, col: int) -> tuple[Fraction, Fraction]:
    return Fraction(-1) + Fraction(2 * col + 1, SIZE), Fraction(1) - Fraction(2 * row + 1, SIZE)


def triangle_scene(tmp_path):
    """The problem, the corners' positions and their normals (any length, tilted away from
    the centroid so that the interpolated normal faces the camera at the centroid only)."""
    problem = sphere_problem(tmp_path, "triangle", TRIANGLE)
    positions = [(*pixel_centre(r, c), Fraction(-2)) for r, c in CORNERS]
    centroid = [sum(p[i] for p in positions) / 3 for i in range(2)]
    normals = [
        (Fraction(3, 2) * (p[0] - centroid[0]), Fraction(3, 2) * (p[1] - centroid[1]),
         Fraction(1 + k, 2))
        for k, p in enumerate(positions)
    ]
    return problem, positions, normals


def triangle_case(name, problem, positions, normals, shading):
    program = shader_program(problem, shading=shading)
    return {
        "name": name,
        "vertex": program.vertex,
        "fragment": program.fragment,
        "uniforms": program.uniforms,
        "positions": [float(x) for p in positions for x in p],
        "normals": [float(x) for n in normals for x in n],
        "indices": [0, 1, 2],
        "camera": [-1, 1, 1, -1, 0.5, 10],
    }


def weights_at(row: int, col: int) -> tuple[Fraction, Fraction, Fraction]:
    (ra, ca), (_, cb), (rc, _) = CORNERS
    u, v = Fraction(col - ca, cb - ca), Fraction(ra - row, ra - rc)
    return 1 - u - v, u, v


def engine_colour(problem, P, N) -> np.ndarray:
    """The engine's unclamped colour at P with normal N, V toward the orthographic camera."""
    at = replace(problem, P=tuple(P), N=tuple(N), V=(Fraction(0), Fraction(0), Fraction(1)))
    return np.array([float(x) for x in shade(at, "float64").I_unclamped])


# Interior pixels on a grid of every third pixel, at least two pixels inside each edge.
INSIDE = [
    (r, c) for r in range(3, 62, 3) for c in range(2, 62, 3)
    if min(weights_at(r, c)) >= Fraction(2, 57)
]


def mixed(weights, colours) -> np.ndarray:
    return sum(float(w) * x for w, x in zip(weights, colours, strict=True))


def triangle_expected(problem, positions, normals, colour=engine_colour):
    """{(row, col): (Phong, Gouraud, Gouraud clamping first)}, phongcalc's colours in [0, 1]."""
    corner = [colour(problem, P, N) for P, N in zip(positions, normals, strict=True)]
    expected = {}
    for r, c in INSIDE:
        w = weights_at(r, c)
        P = [sum(wi * p[i] for wi, p in zip(w, positions, strict=True)) for i in range(3)]
        N = [sum(wi * n[i] for wi, n in zip(w, normals, strict=True)) for i in range(3)]
        expected[r, c] = (
            np.clip(colour(problem, P, N), 0, 1),
            np.clip(mixed(w, corner), 0, 1),
            mixed(w, [np.clip(x, 0, 1) for x in corner]),
        )
    return corner, expected


# The triangle again, in a problem whose eye is not at the origin: the eye at (0, 0, 5), the face
# at z = 3 and a point light near it, as t01 has them (the file's coordinates are not the GPU's
# view coordinates). The GPU draws the face at view_matrix·p, as a modelViewMatrix puts it, with
# the uniforms `shader` states in those coordinates; the engine shades the file's own points.
# No specular (k_s = 0), so an orthographic camera's V̂ changes nothing.
EYE_TRIANGLE = """
[problem]
title = "A triangle seen from an eye off the origin, lit by a point light near its face"
[ambient]
I_a = 0.1
[material]
k_a = 0.3
k_d = [0.9, 0.6, 0.3]
k_s = 0
n = 1
[[lights]]
I_L = [2, 1.5, 1]
position = [-0.6, -0.4, 3.7]
attenuation = [0.3, 0.4, 0]
[[lights]]
I_L = [0.2, 0.3, 0.4]
L = [1, 0, 1]
[geometry]
N = [0, 0, 1]
P = [0, 0, 3]
eye = [0, 0, 5]
"""


def eye_triangle(tmp_path):
    """(problem, the file's corner positions, normals, the positions view_matrix gives)."""
    problem = sphere_problem(tmp_path, "eye", EYE_TRIANGLE)
    _, view_positions, normals = triangle_scene(tmp_path)
    eye = problem.eye
    positions = [tuple(p + e for p, e in zip(q, eye, strict=True)) for q in view_positions]
    view = np.array(shader_program(problem).view_matrix)
    drawn = [tuple(view @ [*map(float, p), 1.0])[:3] for p in positions]
    return problem, positions, normals, drawn


def eye_colour(problem, P, N) -> np.ndarray:
    """The engine's unclamped colour at the file's P with normal N, V = eye − P."""
    at = replace(problem, P=tuple(P), N=tuple(N),
                 V=tuple(e - p for e, p in zip(problem.eye, P, strict=True)))
    return np.array([float(x) for x in shade(at, "float64").I_unclamped])


@pytest.fixture(scope="module")
def cross_check(server, tmp_path_factory):
    """Every case drawn in one browser run by three.js and by plain WebGL 2:
    ({renderer: results}, {name: (mask, phongcalc image)}, the number of distinct programs,
    the triangle's (corner colours, expected pixels))."""
    tmp_path = tmp_path_factory.mktemp("cross")
    problems = {
        "lecture Q4 (s04)": load_problem(ROOT / "problems" / "s04-sphere-brightest.toml"),
        "two lights": sphere_problem(tmp_path, "two", TWO_LIGHTS),
        "spot, Blinn-Phong": sphere_problem(tmp_path, "spot", SPOT_BLINN),
        "n = 0": sphere_problem(tmp_path, "zero", ZERO_POWER),
    }
    cases, expected = [], {}
    for name, problem in problems.items():
        data, mask = case(name, problem)
        cases.append(data)
        expected[name] = (mask, render_sphere(problem, SIZE, "float32"))
    two = problems["two lights"]
    data, mask = case("N·L grey", two, effect="n-dot-l")
    cases.append(data)
    expected["N·L grey"] = (mask, render_sphere(grey_n_dot_l(two), SIZE, "float32"))
    triangle, positions, normals = triangle_scene(tmp_path)
    for shading in ("phong", "gouraud"):
        cases.append(triangle_case(f"triangle, {shading}", triangle, positions, normals, shading))
    eyed, eye_positions, eye_normals, eye_drawn = eye_triangle(tmp_path)
    for shading in ("phong", "gouraud"):
        cases.append(triangle_case(f"eye off the origin, {shading}", eyed, eye_drawn, eye_normals,
                                   shading))
    # The files `shader --out` writes, read back as the GPU reads them: compiled and drawn.
    from typer.testing import CliRunner

    from phongcalc.cli import app

    files = tmp_path / "shaders"
    for shading in ("phong", "gouraud"):
        result = CliRunner().invoke(
            app, ["shader", str(tmp_path / "two.toml"), "--shading", shading, "--out", str(files)]
        )
        assert result.exit_code == 0, result.output
        data, _ = case(f"files, {shading}", two, shading=shading)
        data["vertex"] = (files / f"{shading}.vert").read_text(encoding="utf-8")
        data["fragment"] = (files / f"{shading}.frag").read_text(encoding="utf-8")
        cases.append(data)
    # Every problem file's shaders, both shadings, must compile and link too (with WebGL 2 alone:
    # three.js hands the same text to the same compiler); each program text is compiled once.
    drawn = {(c["vertex"], c["fragment"]) for c in cases}
    compiled = []
    for path in PROBLEMS:
        for shading in ("phong", "gouraud"):
            program = shader_program(load_problem(path), shading=shading)
            if (program.vertex, program.fragment) not in drawn:
                drawn.add((program.vertex, program.fragment))
                compiled.append({"name": f"compile {path.name} {shading}",
                                 "vertex": program.vertex, "fragment": program.fragment,
                                 "uniforms": {}})
    results = read_back(server, tmp_path, cases + compiled)
    expected["eye off the origin"] = (eyed, eye_positions, eye_normals, *triangle_expected(
        eyed, eye_positions, eye_normals, eye_colour))
    return results, expected, len(drawn), triangle_expected(triangle, positions, normals)


RENDERERS = ["three", "webgl2"]


def test_every_shader_compiles_and_links(cross_check):
    results, _, programs, _ = cross_check
    for renderer in RENDERERS:
        errors = {name: error for name, (error, _) in results[renderer].items() if error}
        assert not errors, renderer
    assert len(results["webgl2"]) == programs > 2 * len(PROBLEMS)


@pytest.mark.parametrize("renderer", RENDERERS)
@pytest.mark.parametrize(
    "name", ["lecture Q4 (s04)", "two lights", "spot, Blinn-Phong", "n = 0", "N·L grey"]
)
def test_gpu_pixels_match_phongcalc(cross_check, name, renderer):
    results, expected, _, _ = cross_check
    error, rgba = results[renderer][name]
    assert error is None
    mask, image = expected[name]
    drawn = rgba[..., 3] == 255
    assert not (drawn & ~mask).any(), "the GPU drew outside phongcalc's silhouette"
    assert drawn.sum() >= 0.9 * mask.sum()  # only some border pixels are left out
    gpu = rgba[..., :3][drawn].astype(np.float64)
    ours = 255 * image[drawn]
    assert np.abs(gpu - ours).max() <= 1.0  # within 1/255 per channel


def test_plain_webgl2_draws_what_three_js_draws(cross_check):
    """The offline demo's WebGL 2 view against three.js: the same shaders on the same meshes give
    the same bytes (measured: identical on every case), for every case of the cross-check."""
    results, _, _, _ = cross_check
    assert results["three"].keys() < results["webgl2"].keys()  # the rest only compiled
    for name, (_, three) in results["three"].items():
        _, webgl2 = results["webgl2"][name]
        assert np.abs(three.astype(int) - webgl2.astype(int)).max() <= 1, name


@pytest.mark.parametrize("renderer", RENDERERS)
def test_phong_and_gouraud_shading_on_a_triangle_match_phongcalc(cross_check, renderer):
    """At pixel centres of known barycentric weights: Phong shading is the engine at the
    interpolated P and renormalised N; Gouraud shading the engine's unclamped corner colours,
    interpolated, then clamped (not clamped first: a corner is lit past 1)."""
    results, _, _, (corner, expected) = cross_check
    assert max(x.max() for x in corner) > 1.2  # a corner past 1: clamping first would differ
    for k, shading in enumerate(("phong", "gouraud")):
        error, rgba = results[renderer][f"triangle, {shading}"]
        assert error is None
        for (r, c), colours in expected.items():
            assert rgba[r, c, 3] == 255
            assert np.abs(rgba[r, c, :3] - 255 * colours[k]).max() <= 1.0, (shading, r, c)
    # What the test tells apart: the highlight at the centroid that Gouraud shading misses, and
    # clamping after the interpolation rather than before.
    phong, gouraud, clamped_first = expected[42, 23]
    assert (255 * (phong - gouraud)).max() > 40
    assert max(255 * np.abs(g - f).max() for _, g, f in expected.values()) > 20


@pytest.mark.parametrize("renderer", RENDERERS)
def test_a_problem_whose_eye_is_off_the_origin_is_lit_on_the_gpu_as_phongcalc_lights_it(
        cross_check, renderer):
    """The file's eye at (0, 0, 5), its face at z = 3 and a point light near it: the GPU draws
    in view coordinates (the face at view_matrix·p, z = −2) with `shader`'s uniforms, and each
    pixel of known weights is the engine's colour at the file's own point. Its point light was
    left at the file's (−0.6, −0.4, 3.7), 5.7 units in front of the face instead of 0.7."""
    results, expected, _, _ = cross_check
    problem, positions, normals, corner, pixels = expected["eye off the origin"]
    for k, shading in enumerate(("phong", "gouraud")):
        error, rgba = results[renderer][f"eye off the origin, {shading}"]
        assert error is None
        for (r, c), colours in pixels.items():
            assert rgba[r, c, 3] == 255
            assert np.abs(rgba[r, c, :3] - 255 * colours[k]).max() <= 1.0, (shading, r, c)
    # What the test tells apart: the light left at the file's position, in view coordinates
    # (the uniform unmoved), lights the face otherwise.
    assert shader_program(problem).uniforms["light_position1"] == pytest.approx([-0.6, -0.4, -1.3])
    w = weights_at(42, 23)  # the centroid
    P = [sum(wi * p[i] for wi, p in zip(w, positions, strict=True)) for i in range(3)]
    N = [sum(wi * n[i] for wi, n in zip(w, normals, strict=True)) for i in range(3)]
    eye = problem.eye
    unmoved = replace(problem, eye=(Fraction(0),) * 3)  # the face at z = −2, the lights kept
    wrong = eye_colour(unmoved, [p - e for p, e in zip(P, eye, strict=True)], N)
    assert (255 * np.abs(np.clip(wrong, 0, 1) - pixels[42, 23][0])).max() > 20


def test_lecture_brightest_pixel_on_the_gpu(cross_check):
    """Lecture Q4: the centre pixel, N̂ = L̂ = V̂, I = 1.22 shown as [1, 1, 0]."""
    results, _, _, _ = cross_check
    for renderer in RENDERERS:
        _, rgba = results[renderer]["lecture Q4 (s04)"]
        assert rgba[SIZE // 2, SIZE // 2].tolist() == [255, 255, 0, 255]


def test_demo_page_runs(server, tmp_path):
    """``phongcalc demo --three`` (no network): the page compiles its shaders for the sphere and
    the teapot and draws, in Gouraud shading, from nothing but its own folder. (Point P's folder,
    served by phongcalc's own server, is drawn in test_output_files: one browser run fewer.)"""
    from typer.testing import CliRunner

    from phongcalc.cli import app

    root, base = server
    for name in ("q09-grey-world-point",):
        out = root / f"demo-{name}"
        result = CliRunner().invoke(app, ["demo", name, "--out", str(out), "--three", str(THREE)])
        assert result.exit_code == 0, result.output
        dom = dump_dom(f"{base}/demo-{name}/index.html#gouraud", tmp_path, offline=True)
        assert '<output id="status">ok</output>' in dom, dom[-1500:]
        # The shading switch, opened in Gouraud shading by the address's #gouraud.
        assert '<option value="gouraud" selected="">Gouraud: lit per vertex</option>' in dom


def test_without_a_network_the_page_says_three_js_did_not_load(server, tmp_path):
    """The CDN page on a machine offline: a visible message, not a blank canvas."""
    from typer.testing import CliRunner

    from phongcalc.cli import app

    root, base = server
    out = root / "demo-cdn"
    result = CliRunner().invoke(app, ["demo", "q08-point-p", "--out", str(out)])
    assert result.exit_code == 0, result.output
    dom = dump_dom(f"{base}/demo-cdn/index.html", tmp_path, offline=True)
    shown = re.search(r'<p id="problem" role="alert">(.*?)</p>', dom, re.S)
    assert shown, dom[-1500:]
    assert shown.group(1).startswith(
        "three.js could not be loaded from https://cdn.jsdelivr.net/npm/three@"
    )
    assert "--offline" in shown.group(1)
    assert '<output id="status">not drawn</output>' in dom


def test_the_offline_page_draws_as_a_file_with_no_network(tmp_path):
    """``demo --offline``: opened as a file (no server) with no network, it draws both shadings'
    programs on the sphere and phongcalc's teapot; it names no host at all."""
    from typer.testing import CliRunner

    from phongcalc.cli import app

    require_browser()
    out = tmp_path / "offline"
    result = CliRunner().invoke(app, ["demo", "q08-point-p", "--out", str(out), "--offline"])
    assert result.exit_code == 0, result.output
    page = (out / "index.html").read_text(encoding="utf-8")
    assert "http://" not in page and "https://" not in page
    assert list(out.iterdir()) == [out / "index.html"]
    dom = dump_dom((out / "index.html").as_uri(), tmp_path, offline=True)
    assert '<output id="status">ok</output>' in dom, dom[-1500:]
    assert '<select id="shading">' in dom
    assert '<p id="problem" role="alert" hidden=""></p>' in dom
