"""The cross-check in a real browser: phongcalc's shader on the GPU against phongcalc's numbers.

Headless Chromium (Debian's ``chromium``; WebGL 2 on the CPU through SwiftShader) draws sphere
problems with the shaders of :mod:`phongcalc.gpu.glsl` through three.js (``demo/node_modules``,
``npm ci`` in ``demo/``), reads the pixels back with ``readPixels`` (8 bits per channel) and
writes them into the page, which ``--dump-dom`` prints. phongcalc renders the same scenes with
:func:`phongcalc.pictures.image.render_sphere` (float32, the batch path); every pixel the GPU drew
must
agree within 1/255 per channel.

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


def dump_dom(url: str, tmp_path: Path) -> str:
    """The page's DOM after it has run, from headless Chromium with a fresh profile."""
    profile = tmp_path / "profile"
    profile.mkdir(exist_ok=True)
    run = subprocess.run(
        [CHROMIUM, *FLAGS, f"--user-data-dir={profile}", "--dump-dom", url],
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


def case(name: str, problem, mesh_of=None, effect: str = "model"):
    program = shader_program(problem, effect)
    mesh, mask = sphere_mesh(mesh_of or problem)
    data = {"name": name, "vertex": program.vertex, "fragment": program.fragment}
    return {**data, "uniforms": program.uniforms, **mesh}, mask


def read_back(server, tmp_path, cases) -> dict:
    root, base = server
    page = template_text("check.html")  # the packaged template, as an installed phongcalc has it
    payload = json.dumps({"size": SIZE, "cases": cases}).replace("</", "<\\/")
    name = f"check-{tmp_path.name}.html"
    (root / name).write_text(
        page.replace("__IMPORTMAP__", IMPORTMAP).replace("__CASES__", payload), encoding="utf-8"
    )
    dom = dump_dom(f"{base}/{name}", tmp_path)
    found = re.search(r'<pre id="result">(.*?)</pre>', dom, re.S)
    assert found and found.group(1) != "loading", dom[-2000:]
    results = {}
    for r in json.loads(html.unescape(found.group(1))):
        rgba = np.frombuffer(base64.b64decode(r["pixels"]), np.uint8).reshape(SIZE, SIZE, 4)
        results[r["name"]] = (r["error"], rgba[::-1])  # readPixels' row 0 is the bottom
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


@pytest.fixture(scope="module")
def cross_check(server, tmp_path_factory):
    """Every case drawn in one browser run: (results, {name: (mask, phongcalc image)}, the
    number of distinct programs)."""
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
    # Every problem file's shader must compile and link too (drawn on the Q4 sphere); files
    # whose program is the same text as one before are compiled once.
    seen = {(c["vertex"], c["fragment"]) for c in cases}
    for path in PROBLEMS:
        data, _ = case(f"compile {path.name}", load_problem(path), problems["lecture Q4 (s04)"])
        if (data["vertex"], data["fragment"]) not in seen:
            seen.add((data["vertex"], data["fragment"]))
            cases.append(data)
    return read_back(server, tmp_path, cases), expected, len(seen)


def test_every_shader_compiles_and_links(cross_check):
    results, _, programs = cross_check
    errors = {name: error for name, (error, _) in results.items() if error}
    assert not errors
    assert len(results) == programs > 5


@pytest.mark.parametrize(
    "name", ["lecture Q4 (s04)", "two lights", "spot, Blinn-Phong", "n = 0", "N·L grey"]
)
def test_gpu_pixels_match_phongcalc(cross_check, name):
    results, expected, _ = cross_check
    error, rgba = results[name]
    assert error is None
    mask, image = expected[name]
    drawn = rgba[..., 3] == 255
    assert not (drawn & ~mask).any(), "the GPU drew outside phongcalc's silhouette"
    assert drawn.sum() >= 0.9 * mask.sum()  # only some border pixels are left out
    gpu = rgba[..., :3][drawn].astype(np.float64)
    ours = 255 * image[drawn]
    assert np.abs(gpu - ours).max() <= 1.0  # within 1/255 per channel


def test_lecture_brightest_pixel_on_the_gpu(cross_check):
    """Lecture Q4: the centre pixel, N̂ = L̂ = V̂, I = 1.22 shown as [1, 1, 0]."""
    results, _, _ = cross_check
    _, rgba = results["lecture Q4 (s04)"]
    assert rgba[SIZE // 2, SIZE // 2].tolist() == [255, 255, 0, 255]


def test_demo_page_runs(server, tmp_path):
    """``phongcalc demo --three`` (offline): the page compiles its shader for the sphere and the
    teapot and draws, from nothing but its own folder. (Point P's folder, served by phongcalc's
    own server, is drawn in test_output_files: one browser run fewer here.)"""
    from typer.testing import CliRunner

    from phongcalc.cli import app

    root, base = server
    for name in ("q09-grey-world-point",):
        out = root / f"demo-{name}"
        result = CliRunner().invoke(app, ["demo", name, "--out", str(out), "--three", str(THREE)])
        assert result.exit_code == 0, result.output
        dom = dump_dom(f"{base}/demo-{name}/index.html", tmp_path)
        assert '<output id="status">ok</output>' in dom, dom[-1500:]
