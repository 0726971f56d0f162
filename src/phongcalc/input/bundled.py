"""What ships inside the package: the lecture's problems, the demo's page templates and meshes.

The files are package data, read with :mod:`importlib.resources`, so an installed wheel has them
wherever it is run from. In the repository, ``src/phongcalc/problems`` and
``src/phongcalc/templates/*.html`` are symlinks to ``problems/`` and ``demo/*.html``: one copy,
seen from both places. ``tools/make_meshes.py`` writes ``src/phongcalc/meshes/*.obj``.

A bare name that is not a file names a bundled one: ``q08-point-p``, ``q08-point-p.toml`` and
``problems/q08-point-p.toml`` (the README's spelling, run from any folder) are the lecture's
question 8 when no such file exists where the command runs.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path, PurePosixPath


def package_folder(name: str) -> Path:
    """The folder of bundled files ``name`` (problems, templates, meshes) inside the package."""
    return Path(str(files("phongcalc") / name))


def bundled_problems() -> list[Path]:
    """The lecture's problem files that ship with phongcalc, sorted by name.

    >>> [p.name for p in bundled_problems()][:2]
    ['e01-scaled-sphere-normal-matrix.toml', 'e02-point-p-from-camera.toml']
    """
    return sorted(package_folder("problems").glob("*.toml"))


def bundled_meshes() -> list[Path]:
    """The OBJ meshes that ship with phongcalc (``render --mesh NAME``)."""
    return sorted(package_folder("meshes").glob("*.obj"))


def bundled(path: Path | str, folder: str, suffix: str) -> Path:
    """``path`` itself when it exists (or is ``-``); else the bundled file it names, if any.

    A name matches with or without ``suffix`` and with a leading ``problems/`` (or ``meshes/``):
    only a bare name is looked up, never a path into another folder. A name that matches nothing
    comes back as given, so the caller's "no such file" names what the user typed.

    >>> bundled("q08-point-p", "problems", ".toml").name
    'q08-point-p.toml'
    >>> bundled("nope", "problems", ".toml")
    PosixPath('nope')
    """
    given = Path(path)
    if str(path) == "-" or given.exists():
        return given
    parts = PurePosixPath(str(path).replace("\\", "/")).parts
    if len(parts) == 2 and parts[0] == folder:
        parts = parts[1:]
    if len(parts) != 1 or parts[0] in (".", ".."):
        return given
    name = parts[0] if parts[0].endswith(suffix) else parts[0] + suffix
    candidate = package_folder(folder) / name
    return candidate if candidate.is_file() else given


def problem_file(path: Path | str) -> Path:
    """A problem file: the one given, or the bundled problem of that name."""
    return bundled(path, "problems", ".toml")


def mesh_file(path: Path | str) -> Path:
    """A mesh file: the one given, or the bundled mesh of that name (``teapot``, ``torus``)."""
    return bundled(path, "meshes", ".obj")


def template_text(name: str) -> str:
    """The text of a bundled page template (``page.html``, ``check.html``)."""
    return (files("phongcalc") / "templates" / name).read_text(encoding="utf-8")
