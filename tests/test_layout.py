"""The input, pictures, GPU and explorer folders read as the pipeline (issue 22, item 5).

Two properties of the source, read with :mod:`ast`: no module of these folders is over 600
lines, and the errors their library code raises name the problem or the file, never a flag of
the command line (the CLI re-words where a flag is the place: ``--three DIR``,
``--effect n-dot-l``). ``input/flags.py`` is the one module whose places are flags.
"""

import ast
import re
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "phongcalc"
FOLDERS = ("input", "pictures", "gpu", "explore")
MODULES = sorted(
    [p for folder in FOLDERS for p in (PACKAGE / folder).glob("*.py")]
    + [PACKAGE / "model" / "samples.py"]
)
FLAG = re.compile(r"(?<![\w-])--[a-z][\w-]*")


def names(paths):
    return [str(p.relative_to(PACKAGE)) for p in paths]


@pytest.mark.parametrize("path", MODULES, ids=names(MODULES))
def test_no_module_is_over_600_lines(path):
    assert len(path.read_text(encoding="utf-8").splitlines()) <= 600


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


LIBRARY = [p for p in MODULES if p.name != "flags.py"]


@pytest.mark.parametrize("path", LIBRARY, ids=names(LIBRARY))
def test_library_errors_name_no_flag(path):
    flagged = [(line, text) for line, text in raised_texts(path) if FLAG.search(text)]
    assert flagged == []


def test_the_flag_check_finds_a_flag(tmp_path):
    """The check can fail: a message that names --mesh is found."""
    module = tmp_path / "m.py"
    module.write_text('def f(p):\n    raise ValueError(f"{p}: --mesh needs a [sphere]")\n')
    assert [text for _, text in raised_texts(module) if FLAG.search(text)] == [
        ": --mesh needs a [sphere]"
    ]
