"""The browser demo: a page that renders a problem's shader on a sphere and a teapot.

:func:`demo_page` fills the page template (package data, ``phongcalc/templates/page.html``) with
the shaders of :func:`phongcalc.gpu.glsl.shader_program` (Phong and Gouraud shading, a control
switches), their uniforms moved into the demo camera's view coordinates (:func:`demo_layout`),
and a view that draws them: three.js through an import map (the pinned CDN version,
integrity-checked, or a local copy of the three package that :func:`write_demo` copies next to
the page), or, offline, plain WebGL 2 (``templates/webgl2.js`` inlined, phongcalc's teapot mesh
carried in the page), which needs no network, no server and no three.js. :func:`demo_server`
serves the folder on 127.0.0.1 only. Every file copied or served is a regular file of its
folder, never reached through a link out of it (:func:`read_own_file`).

References: three.js manual, "Installation" (import maps); W3C, Subresource Integrity.
"""

from __future__ import annotations

import base64
import html
import json
import os
import re
import stat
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
    """:func:`phongcalc.gpu.view.look_frame` as an array."""
    from phongcalc.gpu.view import look_frame as frame

    return np.array(frame(forward))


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


def teapot_arrays() -> dict:
    """phongcalc's teapot (``meshes/teapot.obj``) for the WebGL 2 view: positions placed within a
    unit reach of the origin, unit normals and triangle indices, as base64 of little-endian
    float32 and uint32 arrays; ``reach`` is the teapot's size beside a sphere of radius 1."""
    from phongcalc.input.bundled import mesh_file
    from phongcalc.input.obj import read_obj
    from phongcalc.pictures.mesh import placed

    mesh = read_obj(mesh_file("teapot"))
    positions = placed(mesh, np.zeros(3), 1.0)
    normals = mesh.normals / np.linalg.norm(mesh.normals, axis=-1, keepdims=True)
    if np.array_equal(mesh.corner_normals, mesh.triangles):  # one normal per vertex: indexed
        indices = mesh.triangles
    else:  # a normal per corner: three vertices of its own per triangle
        positions = positions[mesh.triangles].reshape(-1, 3)
        normals = normals[mesh.corner_normals].reshape(-1, 3)
        indices = np.arange(len(positions)).reshape(-1, 3)
    b64 = lambda a, t: base64.b64encode(np.ascontiguousarray(a, t).tobytes()).decode()  # noqa: E731
    return {
        "positions": b64(positions, "<f4"),
        "normals": b64(normals, "<f4"),
        "indices": b64(indices, "<u4"),
        "reach": 1.1,  # about TeapotGeometry(0.55 r)'s size beside the sphere of radius r
    }


def demo_page(problem: Problem, three_url: str | None = None, offline: bool = False) -> str:
    """The demo page for ``problem``; ``three_url`` is where a copy of the three package is
    served (its ``build/`` and ``examples/``), or None for the pinned CDN version; ``offline``
    draws with plain WebGL 2 instead: no three.js, no network, and no server needed."""
    from phongcalc.input.bundled import template_text

    layout, R, E, notes = demo_layout(problem)
    view = (R.tolist(), E.tolist())  # the demo's camera, looking at its sphere
    programs = {s: shader_program(problem, shading=s, view=view) for s in ("phong", "gouraud")}
    data = {
        "title": title_line(problem),
        "programs": {s: {"vertex": p.vertex, "fragment": p.fragment} for s, p in programs.items()},
        "uniforms": programs["phong"].uniforms,
        "layout": layout,
        "notes": notes,
    }
    if offline:
        importmap = {"imports": {}}
        data["teapot"] = teapot_arrays()
        view, webgl2 = template_text("view-webgl2.html"), template_text("webgl2.js")
        teapot = "phongcalc's teapot mesh"
    else:
        importmap = three_importmap(three_url)
        data["three"] = importmap["imports"]["three"]
        view, webgl2 = template_text("view-three.html"), ""
        teapot = "three.js TeapotGeometry"
    # "</" would end the <script> element early, "<!--" change how it is parsed: every "<" as
    # the JSON escape \u003c (JSON.parse reads the same text).
    scene = json.dumps(data, ensure_ascii=False).replace("<", "\\u003c")
    fill = {
        "__IMPORTMAP__": json.dumps(importmap),
        "__SCENE__": scene,
        "__TITLE__": html.escape(title_line(problem)),
        "__TEAPOT__": teapot,
        "__WEBGL2__": webgl2,
        "__VIEW__": view,
    }
    # One pass, so a title that reads "__SCENE__" stays a title.
    return re.sub("|".join(fill), lambda m: fill[m.group(0)], template_text("page.html"))


class ThreeFolderError(PhongError):
    """A folder given as the three package that cannot be used; ``folder`` is that folder."""

    def __init__(self, folder: Path, message: str):
        self.folder = folder
        super().__init__(message)


class NotThreeError(ThreeFolderError):
    """A folder given as the three package that is not one."""

    def __init__(self, folder: Path):
        super().__init__(
            folder,
            f"{folder}: has no build/three.module.js; give the folder of a three.js copy that has "
            "build/ and examples/ (the three.js release zip, or npm's node_modules/three), or "
            "draw the page offline, which needs no three.js.",
        )


class NotOwnFileError(ThreeFolderError):
    """A file of the folder that is not the folder's own regular file (a link out, a FIFO)."""


MAX_COPY_BYTES = 64 << 20  # three.core.js is 1.5 MB


def read_own_file(folder: Path, name: str) -> bytes:
    """The bytes of ``folder/name`` if it is a regular file inside ``folder``: a symbolic link
    that resolves inside the folder is followed, one that leads out of it (to /etc/shadow, say)
    is refused, and so are FIFOs, devices and folders. A hard link is a file of the folder.

    >>> import tempfile
    >>> d = Path(tempfile.mkdtemp())
    >>> (d / "out.js").symlink_to("/etc/hostname")
    >>> read_own_file(d, "out.js")
    Traceback (most recent call last):
    ...
    phongcalc.gpu.demo.NotOwnFileError: .../out.js: a link to /etc/hostname, outside ...
    """
    from phongcalc.input.toml import read_regular_file

    path = Path(folder) / name
    root, real = os.path.realpath(folder), os.path.realpath(path)
    if os.path.commonpath([root, real]) != root:
        raise NotOwnFileError(
            folder,
            f"{path}: a link to {real}, outside {folder}; phongcalc copies only the folder's "
            "own files: put the file itself there.",
        )
    try:
        info = os.stat(real)
    except OSError:
        info = None  # read_regular_file says what is wrong
    if info is not None and not stat.S_ISREG(info.st_mode) and not stat.S_ISDIR(info.st_mode):
        raise NotOwnFileError(
            folder, f"{path}: is not a regular file (a device or a pipe); put the file there."
        )
    error = lambda message: NotOwnFileError(folder, message)  # noqa: E731
    return read_regular_file(real, "the file itself", error, MAX_COPY_BYTES)


def write_demo(problem: Problem, out: Path, three_dir: Path | None = None, outputs=None,
               offline: bool = False) -> Path:
    """Write ``out/index.html``: three.js from the pinned CDN version, or, with ``three_dir`` (a
    three package folder, as ``node_modules/three``), from a copy of the modules the page loads
    in ``out/three/``; or, ``offline``, a page that draws with plain WebGL 2 and needs nothing
    but itself (not even a server: it opens as a file).

    Every file goes through the output policy (:mod:`phongcalc.output`): an existing
    ``index.html`` is not replaced unless the policy allows it, no link is followed out of
    ``out``. Every file copied from ``three_dir`` is its own regular file (:func:`read_own_file`),
    all read before anything is written.
    """
    from phongcalc.output import current

    if offline and three_dir is not None:
        raise PhongError("an offline page draws without three.js; give a three.js folder or "
                         "offline drawing, not both.")
    if three_dir is not None and not (three_dir / "build" / "three.module.js").is_file():
        raise NotThreeError(three_dir)
    teapot = "examples/jsm/geometries/TeapotGeometry.js"  # the page imports it (the teapot)
    if three_dir is not None and not os.path.lexists(three_dir / teapot):
        raise ThreeFolderError(three_dir, f"{three_dir}: has no {teapot}, which the page "
                               "imports; give the whole three.js folder (build/ and examples/), "
                               "or draw the page offline, which needs no three.js.")
    outputs = outputs or current()
    page_text = demo_page(problem, "./three" if three_dir is not None else None, offline)
    # three.core.js exists only since three.js r170.
    names = [n for n in THREE_FILES if three_dir is not None and os.path.lexists(three_dir / n)]
    copies = {name: read_own_file(three_dir, name) for name in names}
    out = Path(out)
    page = out / "index.html"
    outputs.plan([page] + [out / "three" / name for name in copies], folder=out)
    out = outputs.folder(out)
    for name, data in copies.items():
        target = out / "three" / name
        outputs.folder(target.parent)
        outputs.write_bytes(target, data, folder=out)
    return outputs.write_text(page, page_text, folder=out)


def demo_server(folder: Path, port: int = 8000):
    """An HTTP server on 127.0.0.1 (this machine only) that serves ``folder`` and nothing else.

    Only the folder's own regular files are served: a path that leads out of the folder (``..``,
    a symbolic link), a FIFO, a device or a folder (no listings) is answered 404. Call
    ``serve_forever()`` on the result; ``port`` 0 takes a free port (``server_address[1]``).
    """
    import functools
    import http.server

    root = os.path.realpath(folder)

    class Handler(http.server.SimpleHTTPRequestHandler):
        def send_head(self):
            local = os.path.realpath(self.translate_path(self.path))
            if os.path.isdir(local) and self.path.split("?")[0].endswith("/"):
                local = os.path.realpath(os.path.join(local, "index.html"))  # never a listing
            try:
                regular = stat.S_ISREG(os.stat(local).st_mode)
            except OSError:
                regular = False
            # "..", a link out of the folder, a FIFO (whose open would hang) or a device
            if os.path.commonpath([local, root]) != root or not (regular or os.path.isdir(local)):
                self.send_error(404, "File not found")
                return None
            return super().send_head()

        def list_directory(self, path):
            self.send_error(404, "File not found")  # the folder's pages, not its file names
            return None

        def log_message(self, *args):
            pass

    handler = functools.partial(Handler, directory=root)
    return http.server.ThreadingHTTPServer(("127.0.0.1", port), handler)
