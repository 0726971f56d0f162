"""The TOML reader, tomli 2.3 (compiled), reads problem files as the standard library's tomllib.

tomllib, the reader phongcalc used before, is the reference here: every bundled problem and test
file gives the same mapping (each number the same Decimal, as written), a seeded corpus of
broken copies of them the same syntax error at the same line and column, and the additions of
TOML 1.1, which tomli 2.4 reads, stay syntax errors (pyproject.toml pins below it). The one
difference is the depth of nesting at which a reader gives up (Python's recursion limit, in
tomllib's pure Python; about a thousand levels in tomli's compiled code): both refuse a file
nested thousands deep with the same line (tests/test_bad_input_table.py).
"""

from __future__ import annotations

import random
import tomllib
from decimal import Decimal

import pytest

from conftest import ROOT
from phongcalc.errors import ProblemError
from phongcalc.input.toml import parse_toml

FILES = sorted((ROOT / "problems").glob("*.toml")) + sorted((ROOT / "tests").glob("data/**/*.toml"))


def as_tomllib_reads(text: str, path: str) -> dict | str:
    """What parse_toml gave when it called tomllib: the mapping, or its one-line refusal."""
    try:
        return tomllib.loads(text.removeprefix("\ufeff"), parse_float=Decimal)
    except tomllib.TOMLDecodeError as exc:
        return f"{path}: TOML syntax error: {exc}; fix the syntax there."
    except (ValueError, ArithmeticError):  # Decimal("1e99999999999999999999"), int("9" * 5000)
        return (
            f"{path}: a number is too long or too large to read; give numbers of a workable size."
        )


def as_read(text: str, path: str) -> dict | str:
    try:
        return parse_toml(text, path)
    except ProblemError as exc:
        return str(exc)


def typed(value):
    """A mapping with each value's type beside it: Decimal("1.0") is not the int 1."""
    if isinstance(value, dict):
        return {k: typed(v) for k, v in value.items()}
    if isinstance(value, list):
        return [typed(v) for v in value]
    return (type(value).__name__, str(value))


def test_there_are_files_to_read():
    assert len(FILES) > 20


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_a_bundled_file_reads_as_tomllib_reads_it(path):
    text = path.read_text(encoding="utf-8")
    assert typed(as_read(text, "f.toml")) == typed(as_tomllib_reads(text, "f.toml"))


def broken_copies(seed: int, count: int) -> list[str]:
    """Copies of the bundled files with a character taken out, put in or a run repeated."""
    rng = random.Random(seed)
    texts = [path.read_text(encoding="utf-8") for path in FILES]
    out = []
    for _ in range(count):
        text = rng.choice(texts)
        i = rng.randrange(len(text) + 1)
        kind = rng.random()
        if kind < 0.4:
            out.append(text[:i] + text[i + 1:])
        elif kind < 0.8:
            out.append(text[:i] + rng.choice("[]{}=\"',.#\n\t x0-+e_\\\r\x01é") + text[i:])
        else:
            out.append(text[:i] + text[i:i + rng.randint(1, 20)] * 2 + text[i:])
    return out


@pytest.mark.parametrize("seed", range(8))
def test_a_broken_file_is_refused_with_tomllibs_line(seed):
    refused = 0
    for text in broken_copies(seed, 150):
        got, want = as_read(text, "f.toml"), as_tomllib_reads(text, "f.toml")
        if isinstance(want, str):
            refused += 1
            assert got == want
        else:
            assert typed(got) == typed(want)
    assert refused > 30  # the corpus has syntax errors in it


TOML_1_1 = {  # what TOML 1.1 adds (tomli 2.4 reads each): syntax errors in a problem file
    "newlines in an inline table": '[problem]\ntitle = "t"\n[ambient]\nI_a = { r = 1,\n g = 2 }\n',
    "a trailing comma in an inline table": '[problem]\ntitle = "t"\nx = { a = 1, }\n',
    "the \\e escape": '[problem]\ntitle = "\\e"\n',
    "the \\x escape": '[problem]\ntitle = "\\x41"\n',
    "a time without seconds": "[problem]\ntitle = 07:32\n",
}


@pytest.mark.parametrize("text", TOML_1_1.values(), ids=TOML_1_1.keys())
def test_toml_1_1_additions_are_syntax_errors(text):
    got = as_read(text, "f.toml")
    assert got.startswith("f.toml: TOML syntax error: ")
    assert got == as_tomllib_reads(text, "f.toml")
