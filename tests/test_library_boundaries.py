"""The boundaries of the library (issue 22, item 5): every module of ``src/phongcalc`` is at most
600 lines, and the library's errors name the problem, never a flag of the command line.

Both are read from the source with :mod:`ast`. The library words its fixes in its own terms
(``choose the precision mp:50 or float64``, ``give force=True``) and keeps the setting as data
(:class:`phongcalc.errors.Setting`); ``cli/`` says it with the flag (``--precision``,
``--force``), byte for byte as before, and re-words where a flag is the place (``--three DIR``,
``--effect n-dot-l``). ``input/flags.py`` is the one library module whose places are flags
(``--k-d``, ``--light 2 "L"``): it reads ``eval``'s flags.
"""

import ast
import re
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "phongcalc"
MODULES = sorted(PACKAGE.rglob("*.py"))
FLAG = re.compile(r"(?<![\w-])--[a-z][\w-]*")


def names(paths):
    return [str(p.relative_to(PACKAGE)) for p in paths]


@pytest.mark.parametrize("path", MODULES, ids=names(MODULES))
def test_no_module_is_over_600_lines(path):
    assert len(path.read_text(encoding="utf-8").splitlines()) <= 600


def test_the_modules_are_every_module():
    """The checks see the whole package, subfolders included (model/arith/)."""
    found = set(names(MODULES))
    assert {"errors.py", "output.py", "model/arith/exact.py", "cli/base.py"} <= found
    assert {p.parent for p in PACKAGE.rglob("__init__.py")} <= {p.parent for p in MODULES}


def raised_texts(path: Path) -> list[tuple[int, str]]:
    """The string constants (f-string parts included) of every ``raise`` in the module."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Raise) and node.exc is not None:
            for part in ast.walk(node.exc):
                if isinstance(part, ast.Constant) and isinstance(part.value, str):
                    out.append((node.lineno, part.value))
    return out


def code_texts(path: Path) -> list[tuple[int, str]]:
    """Every string of the module but its docstrings: messages, and the places that a message
    is built from (``place="--answer"``); an f-string whole, each field read as ``x``
    (``f"--{key}"`` is ``--x``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            first = node.body[0] if node.body else None
            if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant):
                skip.add(id(first.value))
        if isinstance(node, ast.JoinedStr):
            skip.update(id(part) for part in node.values)
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.JoinedStr):
            text = "".join(p.value if isinstance(p, ast.Constant) else "x" for p in node.values)
            out.append((node.lineno, text))
        elif isinstance(node, ast.Constant) and type(node.value) is str and id(node) not in skip:
            out.append((node.lineno, node.value))
    return out


def is_library(path: Path) -> bool:
    relative = path.relative_to(PACKAGE)
    return relative.parts[0] != "cli" and relative.as_posix() != "input/flags.py"


LIBRARY = [p for p in MODULES if is_library(p)]

# Strings of the library that name a flag, each for a reason that is no error's fix.
NOT_ERRORS: set[tuple[str, str]] = set()  # none now; an entry needs its reason beside it


@pytest.mark.parametrize("path", LIBRARY, ids=names(LIBRARY))
def test_library_errors_name_no_flag(path):
    flagged = [(line, text) for line, text in raised_texts(path) if FLAG.search(text)]
    assert flagged == []


@pytest.mark.parametrize("path", LIBRARY, ids=names(LIBRARY))
def test_library_strings_name_no_flag(path):
    """No message is built from a flag either: a place or a default given as one."""
    module = path.relative_to(PACKAGE).as_posix()
    flagged = [
        (line, text) for line, text in code_texts(path)
        if FLAG.search(text) and (module, text) not in NOT_ERRORS
    ]
    assert flagged == []


def test_the_exceptions_listed_are_there():
    """Each string allowed above still exists (a stale entry would allow nothing)."""
    for module, text in NOT_ERRORS:
        assert text in [t for _, t in code_texts(PACKAGE / module)], module


def test_the_flag_checks_find_a_flag(tmp_path):
    """The checks can fail: a message that names --mesh is found, and a place given as a flag."""
    module = tmp_path / "m.py"
    module.write_text(
        '"""Docs may name --mesh."""\n'
        'def f(p, place="--answer"):\n    raise ValueError(f"{p}: --mesh needs a [sphere]")\n'
        'def g(key):\n    return f"--{key}"\n'
    )
    assert [text for _, text in raised_texts(module) if FLAG.search(text)] == [
        ": --mesh needs a [sphere]"
    ]
    assert sorted(text for _, text in code_texts(module) if FLAG.search(text)) == [
        "--answer", "--x", "x: --mesh needs a [sphere]"
    ]
