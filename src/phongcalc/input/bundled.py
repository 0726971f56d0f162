"""What ships inside the package: the lecture's problems, the demo's page templates and meshes.

The files are package data, read with :mod:`importlib.resources`, so an installed wheel has them
wherever it is run from. In the repository, ``src/phongcalc/problems`` and
``src/phongcalc/templates/*.html`` are symlinks to ``problems/`` and ``demo/*.html``: one copy,
seen from both places. ``tools/make_meshes.py`` writes ``src/phongcalc/meshes/*.obj``.

A bare name that is not a file names a bundled one: ``q08-point-p``, ``q08-point-p.toml``,
``problems/q08-point-p.toml`` (the README's spelling, run from any folder) and the start of
the name alone, ``q08``, are the lecture's question 8 when no such file exists where the
command runs. A name that matches none is told the nearest names. A bundled problem is printed
as ``q08-point-p (bundled)``, never by the folder it is installed in.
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

    A name matches with or without ``suffix`` and with a leading ``problems/`` (or ``meshes/``),
    and as the start of exactly one bundled name (``q08`` is ``q08-point-p``): only a bare name
    is looked up, never a path into another folder. A name that matches nothing comes back as
    given, so the caller's "no such file" names what the user typed (:func:`missing` words it,
    with the nearest names).

    >>> bundled("q08-point-p", "problems", ".toml").name
    'q08-point-p.toml'
    >>> bundled("s03", "problems", ".toml").name
    's03-sphere-darkest.toml'
    >>> bundled("nope", "problems", ".toml")
    PosixPath('nope')
    """
    given = Path(path)
    if str(path) == "-" or exists(given):
        return given
    name = bare_name(path, folder)
    if name is None:
        return given
    stem = name.removesuffix(suffix)
    candidate = package_folder(folder) / (stem + suffix)
    if candidate.is_file():
        return candidate
    starting = [p for p in sorted(package_folder(folder).glob("*" + suffix))
                if p.name.startswith(stem)]
    return starting[0] if stem and len(starting) == 1 else given


def exists(path: Path) -> bool:
    """Whether ``path`` names something; a name the file system refuses (too long) names nothing."""
    try:
        return path.exists()
    except OSError:
        return False


def bare_name(path: Path | str, folder: str) -> str | None:
    """The name a bundled file would have (``problems/q08.toml`` → ``q08.toml``), or ``None``
    for a path into any other folder."""
    parts = PurePosixPath(str(path).replace("\\", "/")).parts
    if len(parts) == 2 and parts[0] == folder:
        parts = parts[1:]
    if len(parts) != 1 or parts[0] in (".", ".."):
        return None
    return parts[0]


def nearest(path: Path | str, folder: str, suffix: str, count: int = 3) -> list[str]:
    """The bundled names nearest ``path`` (those it starts, then the likest by spelling).

    >>> nearest("q08-piont-p", "problems", ".toml")
    ['q08-point-p']
    >>> nearest("q0", "problems", ".toml")[:2]
    ['q03-darkest', 'q04-brightest']
    """
    import difflib

    name = bare_name(path, folder)
    if not name:
        return []
    stem = name.removesuffix(suffix)
    names = [p.name.removesuffix(suffix) for p in sorted(package_folder(folder).glob("*" + suffix))]
    starting = [n for n in names if n.startswith(stem)]
    alike = difflib.get_close_matches(stem, names, n=count, cutoff=0.6)
    return list(dict.fromkeys(starting + alike))[:count]


def missing(path: Path | str, folder: str, suffix: str, what: str, fix: str) -> str:
    """The one line for a name that is no file and no bundled one: the nearest names, or
    ``fix``.

    >>> missing("q08-piont", "problems", ".toml", "problem", "check the path")[9:]
    ': no such file or bundled problem; did you mean q08-point-p? (phongcalc list shows them)'
    """
    near = nearest(path, folder, suffix)
    if not near:
        return f"{path}: no such file; {fix}."
    names = near[0] if len(near) == 1 else ", ".join(near[:-1]) + " or " + near[-1]
    if folder == "problems":
        return f"{path}: no such file or bundled {what}; did you mean {names}? (phongcalc list " \
            "shows them)"
    every = ", ".join(p.stem for p in sorted(package_folder(folder).glob("*" + suffix)))
    return f"{path}: no such file or bundled {what}; did you mean {names}? (bundled: {every})"


def file_name(shown_as: str) -> str:
    """The file name of a problem named as :func:`shown` names it (``q08-point-p (bundled)`` is
    ``q08-point-p.toml``): the name to type in a command, or to name files after.

    >>> file_name("q08-point-p (bundled)"), file_name("hw/a.toml")
    ('q08-point-p.toml', 'a.toml')
    """
    mark = " (bundled)"
    return shown_as.removesuffix(mark) + ".toml" if shown_as.endswith(mark) else Path(shown_as).name


def shown(path: Path | str) -> str:
    """How a problem file is named in what phongcalc prints: a bundled problem by its name
    (``q08-point-p (bundled)``), never by the folder it is installed in; any other as given.

    >>> shown(package_folder("problems") / "q08-point-p.toml")
    'q08-point-p (bundled)'
    >>> shown("problems/q08-point-p.toml")
    'problems/q08-point-p.toml'
    """
    import os

    text = str(path)
    if text == "-" or not text.endswith(".toml"):
        return text
    home = os.path.abspath(package_folder("problems"))
    if os.path.dirname(os.path.abspath(text)) == home:
        return f"{Path(text).stem} (bundled)"
    return text


def problem_file(path: Path | str) -> Path:
    """A problem file: the one given, or the bundled problem of that name."""
    return bundled(path, "problems", ".toml")


def mesh_file(path: Path | str) -> Path:
    """A mesh file: the one given, or the bundled mesh of that name (``teapot``, ``torus``)."""
    return bundled(path, "meshes", ".obj")


def template_text(name: str) -> str:
    """The text of a bundled page template (``page.html``, ``check.html``)."""
    return (files("phongcalc") / "templates" / name).read_text(encoding="utf-8")
