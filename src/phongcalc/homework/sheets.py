"""What a class is handed: a question sheet per variant, and the class's answer key.

Both are records of values (the variant, the steps asked for, the answers in floats); the
printers write a sheet as Markdown or LaTeX and the key as CSV or JSON
(:mod:`phongcalc.printers.homework`). :func:`compile_pdf` runs pdflatex on a written sheet.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from phongcalc.errors import ProblemError
from phongcalc.problem import Problem


@dataclass(frozen=True)
class QuestionSheet:
    """A variant's question sheet: its data and what to compute, rounded to ``places``
    decimals at the end; no answer. ``note`` says why every variant has the same answer."""

    problem: Problem
    asked: tuple[str, ...]  # the key's columns asked for: N_dot_L, N_dot_L_light2, I, ...
    places: int
    note: str | None = None


@dataclass(frozen=True)
class KeyRow:
    """One row of the answer key: a variant (or the student given it) and its answers."""

    id: str
    variant: int
    file: str  # the variant's problem file, beside the key
    question: str  # its question sheet
    steps: dict  # column → value (a float, or a tuple of floats)
    asked: tuple[str, ...]


@dataclass(frozen=True)
class AnswerKey:
    """The class's answer key: what ``check KEY --answers class.csv`` grades against."""

    problem: str  # the original's file name
    seed: int
    places: int
    tolerance: float
    same_answer_why: str | None
    rows: tuple[KeyRow, ...]


@dataclass(frozen=True)
class Written:
    """What ``generate`` wrote, for its summary: how many variants of what (``origin``: the
    original as the files name it), where, the files of each (``stem`` + ``per_variant``), the
    key's files; ``paths`` every file, which the summary lists with ``verbose``."""

    origin: str
    count: int
    seed: int
    folder: str
    stem: str
    per_variant: tuple[str, ...]
    key: tuple[str, ...]
    paths: tuple[str, ...]
    roster: int = 0  # the students of the roster the key names (0: none)
    verbose: bool = False


# pdfTeX stamps a PDF with the time it was made and an /ID from it; with these, both come from
# SOURCE_DATE_EPOCH instead (https://reproducible-builds.org/specs/source-date-epoch/), so the
# same sheet gives the same PDF, byte for byte, wherever and whenever it is compiled.
REPRODUCIBLE = {"SOURCE_DATE_EPOCH": "0", "FORCE_SOURCE_DATE": "1"}


def compile_pdf(tex: Path) -> Path:
    """``pdflatex`` on a question sheet, in its folder (no shell escape); the PDF's path. The
    same sheet gives the same bytes (:data:`REPRODUCIBLE`)."""
    import os
    import subprocess

    run = subprocess.run(
        ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape", tex.name],
        cwd=tex.parent,
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, **REPRODUCIBLE},
    )
    pdf = tex.with_suffix(".pdf")
    if run.returncode != 0 or not pdf.exists():
        raise ProblemError(f"{tex}: pdflatex failed; see {tex.with_suffix('.log').name}.")
    for ext in (".aux", ".log"):
        tex.with_suffix(ext).unlink(missing_ok=True)
    return pdf
