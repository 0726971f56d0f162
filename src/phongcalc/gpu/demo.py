"""The browser demo: a page that renders a problem's shader on a sphere and a teapot.

:func:`demo_page` fills the page template (package data, ``phongcalc/templates/page.html``) with
the shaders of :func:`phongcalc.gpu.glsl.shader_program`, their uniforms moved into the demo
camera's view coordinates (:func:`demo_layout`), and an import map for three.js: the pinned CDN
version, integrity-checked, or a local copy of the three package that :func:`write_demo` copies
next to the page so the folder works offline. :func:`demo_server` serves the folder on
127.0.0.1 only.

References: three.js manual, "Installation" (import maps); W3C, Subresource Integrity.
"""

from __future__ import annotations

import html
import json
import os
import re
from pathlib import Path

import numpy as np

from phongcalc.errors import PhongError
from phongcalc.gpu.glsl import FLOAT32_MAX, shader_program, title_line
from phongcalc.problem import Problem

# three.js as its docs load it: an import map to a pinned version on a public CDN. Each module the
# page loads carries its Subresource Integrity hash, the sha384 of that file of the npm package
# (demo/package-lock.json pins the same version; tests/test_install.py recomputes the hashes from
# demo/node_modules). jsDelivr serves the npm package's files unchanged.
THREE_VERSION = "0.187.0"
THREE_CDN = f"https://cdn.jsdelivr.net/npm/three@{THREE_VERSION}"
THREE_FILES = {
    "build/three.module.js": (
        "sha384-T/E3B9AvPtLn5PKD7aTSFqizQcA4kHDfU0lub7u0fvM4w9BMGcSb3yI7r5LqMAMn"
    ),
    "build/three.core.js": (
        "sha384-drH6BueSlcvoXCwAqWkNJvXwu2Ax3mnGOmZnIXaomedIw+uXSP9Bf/XIUINgLUW+"
    ),
    "examples/jsm/geometries/TeapotGeometry.js": (
        "sha384-wDksznkASOaU8cFi5W5CQfr7pM2td5SAD4NFiAqm6M45FhCECrt4tAGNmX/JDJVG"
    ),
}


def three_importmap(three_url: str | None = None) -> dict:
    """The page's import map: three.js from ``three_url`` (a local copy), or the pinned CDN one.

    >>> m = three_importmap()
    >>> m["imports"]["three"] == THREE_CDN + "/build/three.module.js" and len(m["integrity"])
    3
    >>> three_importmap("./three")["imports"]["three/addons/"]
    './three/examples/jsm/'
    """
    base = (three_url or THREE_CDN).rstrip("/") + "/"
    importmap = {
        "imports": {
            "three": base + "build/three.module.js",
            "three/addons/": base + "examples/jsm/",
        }
    }
    if three_url is None:  # a local copy may be another version: no hashes for it
        importmap["integrity"] = {base + name: sri for name, sri in THREE_FILES.items()}
    return importmap


def look_frame(forward: np.ndarray) -> np.ndarray:
    """The rotation into a camera's view coordinates: rows right, up and −forward.

    right = forward × ŷ and up = right × forward (−ẑ in ŷ's place when looking along ±y), as
    :func:`phongcalc.pictures.image.camera_for` has them, so a view along −z keeps x, y and z.
    """
    forward = forward / np.linalg.norm(forward)
    world_up = np.array([0.0, 1.0, 0.0])
    if abs(forward[1]) > 1 - 1e-12:
        world_up = np.array([0.0, 0.0, -1.0])
    right = np.cross(forward, world_up)
    right /= np.linalg.norm(right)
    return np.array([right, np.cross(right, forward), -forward])


def demo_layout(problem: Problem) -> tuple[dict, np.ndarray, np.ndarray, list[str]]:
    """Where the demo puts its sphere and how its camera sees the scene: ``(layout, R, E, notes)``.

    The demo's camera sits at the origin of its view coordinates and looks along −z; a point x
    of the problem is at R·(x − E) there (a direction d at R·d). A sphere problem's sphere is
    drawn where the file puts it; a point problem's sphere is placed so that its point with
    normal N̂ is P (or, with no P, around (0, 0, −5)). With an eye (or P and V), the camera is a
    pinhole at the eye looking at the sphere; otherwise it looks along −V (orthographic). Where
    the problem is already in view coordinates (eye at the origin looking along −z, or V along
    +z), R is the identity and E the origin.
    """
    notes = []
    sphere = problem.sphere
    for what, v in (("P", problem.P), ("eye", problem.eye)):
        if v is not None and any(abs(x) > FLOAT32_MAX for x in v):
            raise PhongError(
                f'{problem.path}: [geometry] "{what}" is beyond the demo\'s 32-bit floats '
                "(largest 3.4e38); give a smaller position."
            )
    vec_of = lambda v: np.array([float(x) for x in v])  # noqa: E731
    # A direction is scaled exactly to a largest component of 1 first, so 1e400 fits a float.
    unit_of = lambda v: vec_of([x / max(abs(c) for c in v) for x in v])  # noqa: E731
    N_hat = unit_of(problem.N) / np.linalg.norm(unit_of(problem.N))
    eye = vec_of(problem.eye) if problem.eye is not None else None
    if eye is None and problem.P is not None and sphere is None:
        eye = vec_of(problem.P) + vec_of(problem.V)
    if sphere is not None:
        center, radius = vec_of(sphere.center), float(sphere.radius)
    elif problem.P is not None:
        P = vec_of(problem.P)
        radius = float(np.linalg.norm(P - eye)) / 5
        center = P - radius * N_hat
        notes.append("The sphere's point with normal N̂ is the problem's P.")
    else:
        center, radius = np.array([0.0, 0.0, -5.0]), 1.0
    if eye is None:
        R, E = look_frame(-unit_of(problem.V)), np.zeros(3)
        notes.append("Orthographic camera along −V: V̂ is the same at every pixel.")
    else:
        R, E = look_frame(center - eye), eye
        notes.append("Perspective camera at the eye: V̂ = normalize(eye − P) per pixel.")
    if not np.allclose(R, np.eye(3)) or np.any(E):
        notes.append("The scene is turned into the camera's view coordinates for the page.")
    layout = {
        "center": (R @ (center - E)).tolist(),
        "radius": radius,
        "orthographic": eye is None,
    }
    return layout, R, E, notes


def view_uniforms(uniforms: dict, R: np.ndarray, E: np.ndarray) -> dict:
    """The uniforms in the demo camera's view coordinates: positions R·(x − E), directions R·d."""
    moved = dict(uniforms)
    for name, value in uniforms.items():
        if name.startswith("light_position"):
            moved[name] = (R @ (np.asarray(value) - E)).tolist()
        elif re.fullmatch(r"(L|spot_direction)\d+", name):
            moved[name] = (R @ np.asarray(value)).tolist()
    return moved


def demo_page(problem: Problem, three_url: str | None = None) -> str:
    """The demo page for ``problem``; ``three_url`` is where a copy of the three package is
    served (its ``build/`` and ``examples/``), or None for the pinned CDN version."""
    from phongcalc.input.bundled import template_text

    program = shader_program(problem)
    layout, R, E, notes = demo_layout(problem)
    uniforms = view_uniforms(program.uniforms, R, E)
    importmap = three_importmap(three_url)
    data = {
        "title": title_line(problem),
        "program": {"vertex": program.vertex, "fragment": program.fragment, "uniforms": uniforms},
        "layout": layout,
        "notes": notes,
    }
    # "</" would end the <script> element early, "<!--" change how it is parsed: every "<" as
    # the JSON escape \u003c (JSON.parse reads the same text).
    scene = json.dumps(data, ensure_ascii=False).replace("<", "\\u003c")
    fill = {
        "__IMPORTMAP__": json.dumps(importmap),
        "__SCENE__": scene,
        "__TITLE__": html.escape(title_line(problem)),
    }
    # One pass, so a title that reads "__SCENE__" stays a title.
    return re.sub("|".join(fill), lambda m: fill[m.group(0)], template_text("page.html"))


class NotThreeError(PhongError):
    """A folder given as the three package that is not one; ``folder`` is that folder."""

    def __init__(self, folder: Path):
        self.folder = folder
        super().__init__(
            f"{folder}: has no build/three.module.js; give the three package's folder "
            "(npm ci --prefix demo puts it in demo/node_modules/three)."
        )


def write_demo(problem: Problem, out: Path, three_dir: Path | None = None, outputs=None) -> Path:
    """Write ``out/index.html``: three.js from the pinned CDN version, or, with ``three_dir`` (a
    three package folder, as ``node_modules/three``), from a copy of the modules the page loads
    in ``out/three/``, so that the folder works offline and is all a server needs.

    Every file goes through the output policy (:mod:`phongcalc.output`): an existing
    ``index.html`` is not replaced unless the policy allows it, no link is followed out of ``out``.
    """
    from phongcalc.output import current

    if three_dir is not None and not (three_dir / "build" / "three.module.js").is_file():
        raise NotThreeError(three_dir)
    outputs = outputs or current()
    page_text = demo_page(problem, "./three" if three_dir is not None else None)
    # three.core.js exists only since three.js r170.
    files = [n for n in THREE_FILES if three_dir is not None and (three_dir / n).is_file()]
    out = Path(out)
    page = out / "index.html"
    outputs.plan([page] + [out / "three" / name for name in files], folder=out)
    out = outputs.folder(out)
    for name in files:
        target = out / "three" / name
        outputs.folder(target.parent)
        outputs.write_bytes(target, (three_dir / name).read_bytes(), folder=out)
    return outputs.write_text(page, page_text, folder=out)


def demo_server(folder: Path, port: int = 8000):
    """An HTTP server on 127.0.0.1 (this machine only) that serves ``folder`` and nothing else.

    A path that leads out of the folder (``..``, a symbolic link) is answered 404. Call
    ``serve_forever()`` on the result; ``port`` 0 takes a free port (``server_address[1]``).
    """
    import functools
    import http.server

    root = os.path.realpath(folder)

    class Handler(http.server.SimpleHTTPRequestHandler):
        def send_head(self):
            local = os.path.realpath(self.translate_path(self.path))
            if os.path.commonpath([local, root]) != root:  # "..", or a link out of the folder
                self.send_error(404, "File not found")
                return None
            return super().send_head()

        def log_message(self, *args):
            pass

    handler = functools.partial(Handler, directory=root)
    return http.server.ThreadingHTTPServer(("127.0.0.1", port), handler)
