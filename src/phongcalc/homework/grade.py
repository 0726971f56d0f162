"""Grading a class: every student's row checked, against one problem or each against its own
variant (the answer key ``phongcalc generate`` writes), and the class's summary.

:func:`grade_class` reads the class's spreadsheet and returns a :class:`ClassReport`, which the
printers show (text table, CSV and JSON reports); nothing here prints.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from phongcalc.errors import ProblemError
from phongcalc.homework.answers import default_tolerance
from phongcalc.homework.diagnose import Grader, Report
from phongcalc.homework.spreadsheet import Row, Unread, read_answers_file, read_table
from phongcalc.printers.numbers import numbered
from phongcalc.problem import Problem


@dataclass(slots=True)  # not frozen: 10⁵ of them are made, and frozen init is slow
class Graded:
    row: Row
    report: Report
    variant: str | None = None  # the key's variant this row was graded against
    vertex: int | None = None  # a Gouraud triangle's vertex its steps were checked at


def grade(problem: Problem, rows: list[Row], grader: Grader | None = None,
          vertex: int | None = None, vertices: dict[int, int] | None = None,
          vertex_hint: str | None = None) -> list[Graded]:
    """Check every row, computing the right steps (in 50 digits) and the catalogue once per
    vertex: a Gouraud triangle's steps are the vertex's each row names (``vertices``: line →
    vertex, from its "vertex" column), else ``vertex``'s."""
    vertices = vertices or {}
    groups: dict[int | None, list[int]] = {}
    for j, row in enumerate(rows):
        groups.setdefault(vertices.get(row.line, vertex), []).append(j)
    out: list = [None] * len(rows)
    for v, members in groups.items():
        by = grader if grader is not None and grader.vertex == v else Grader(
            problem, precision="mp:50", vertex=v, vertex_hint=vertex_hint)
        for j, report in zip(members, by.reports([rows[j].givens for j in members]),
                             strict=True):
            out[j] = Graded(rows[j], report, None, v)
    return out


def row_vertices(problem: Problem, rows: list[Row], path: str):
    """({line: vertex} of the rows whose "vertex" column names one, [Unread] of the rows whose
    vertex is not 0, 1 or 2). A vertex column where the answer has no vertex steps (no
    Gouraud triangle) refuses the file in one line."""
    from phongcalc.homework.lookup import vertex_error
    from phongcalc.model.triangle import checked_mode

    named = [row for row in rows if row.vertex is not None]
    if not named:
        return {}, []
    if problem.triangle is None or checked_mode(problem) != "gouraud":  # the file's error
        vertex_error(problem, named[0].vertex.strip(), f"{path}:{named[0].line}: vertex")
    out, unread = {}, []
    for row in named:
        text = row.vertex.strip()
        if text in ("0", "1", "2"):
            out[row.line] = int(text)
            continue
        reason = (f'vertex "{text}": a triangle\'s vertices are 0, 1 and 2 (p0, p1 and p2 of '
                  "the derivation); give one of them.")
        unread.append(Unread(row.line, f"{path}:{row.line}: {reason}", row.id, reason=reason))
    return out, unread


# Grading against a class's answer key (written by ``phongcalc generate``) ---------------------
@dataclass(frozen=True)
class KeyEntry:
    """One row of an answer key: a student (or variant) id, its variant and problem file."""

    id: str
    variant: str
    file: str


def read_key(path) -> list[KeyEntry]:
    """The rows of ``STEM-key.csv`` or ``STEM-key.json``: id, variant, file (relative to the
    key's folder)."""
    import csv
    import io
    import json
    from pathlib import Path

    from phongcalc.input.toml import read_regular_file, refuse_nul

    path = Path(path)
    try:
        raw = read_regular_file(path, "the answer key")
        text = refuse_nul(raw, path, "the key").decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ProblemError(f"{path}: not UTF-8 text; give the key generate wrote.") from None
    try:
        if path.suffix.lower() == ".json":
            obj = json.loads(text)
            raw = obj["variants"]
        else:
            reader = csv.DictReader(io.StringIO(text))
            names = [n.strip() for n in reader.fieldnames or []]
            twice = next((n for k, n in enumerate(names) if n in names[:k]), None)
            if twice is not None:  # DictReader would keep the last, silently
                raise ProblemError(
                    f'{path}:1: the column "{twice}" appears twice; keep one of them (or give '
                    "the key generate wrote)."
                )
            raw = list(reader)
        entries = [KeyEntry(str(r["id"]), str(r["variant"]), str(r["file"])) for r in raw]
    except ProblemError:
        raise
    except (ValueError, KeyError, TypeError):
        raise ProblemError(
            f'{path}: not an answer key (each row needs "id", "variant" and "file"); give the '
            "STEM-key.csv or .json that phongcalc generate wrote."
        ) from None
    if not entries:
        raise ProblemError(f"{path}: the answer key has no rows; run phongcalc generate again.")
    for e in entries:
        if Path(e.file).is_absolute() or ".." in Path(e.file).parts:
            raise ProblemError(
                f'{path}: the file "{e.file}" is not beside the key; keep the key with its '
                "variants."
            )
    return entries


def variant_label(text: str) -> str:
    """"v01", "1", "01" and "V1" all name variant 1."""
    m = re.fullmatch(r"[vV]?0*(\d+)", text.strip())
    return m.group(1) if m else text.strip()


def grade_by_key(key_path, rows: list[Row], path: str = "answers", vertex: int | None = None,
                 vertices: dict[int, int] | None = None, vertex_hint: str | None = None):
    """Grade each row against its own variant: by its "variant" column, else by its id in the
    key (a Gouraud triangle's steps at the vertex as :func:`grade`). Returns (graded, unread):
    a row whose id or variant the key lacks is unread."""
    from pathlib import Path

    from phongcalc.input.toml import load_problem

    key_path = Path(key_path)
    entries = read_key(key_path)
    by_id = {e.id: e for e in entries}
    by_variant = {variant_label(e.variant): e for e in entries}
    groups: dict[str, list[Row]] = {}
    unread: list[Unread] = []
    chosen: dict[str, KeyEntry] = {}
    for row in rows:
        entry = (
            by_variant.get(variant_label(row.variant)) if row.variant is not None
            else by_id.get(row.id)
        )
        if entry is None:
            what = f'variant "{row.variant}"' if row.variant is not None else f'id "{row.id}"'
            reason = (f"the {what} is not in the key {key_path.name}; give the id the key names "
                      "(or a variant column).")
            unread.append(Unread(row.line, f"{path}:{row.line}: {reason}", row.id,
                                 reason=reason))
            continue
        label = variant_label(entry.variant)
        chosen[label] = entry
        groups.setdefault(label, []).append(row)
    graded: list[Graded] = []
    for label, members in groups.items():
        problem = load_problem(key_path.parent / chosen[label].file)
        for g in grade(problem, members, vertex=vertex, vertices=vertices,
                       vertex_hint=vertex_hint):
            graded.append(Graded(g.row, g.report, f"v{numbered(int(label))}" if label.isdigit()
                                 else label, g.vertex))
    graded.sort(key=lambda g: g.row.line)
    return graded, unread


def unread_list(errors) -> list[Unread]:
    """Unreadable rows as :class:`Unread` (also from (line, message) pairs)."""
    return [e if isinstance(e, Unread) else Unread(e[0], e[1]) for e in errors]


def summary(graded: list[Graded], errors, policy: str = "last",
            tolerance: float | None = None) -> dict:
    """How many are right, how often each mistake matched, which rows could not be read.

    ``unreadable`` counts the rows that could not be read (a repeated id's other rows are
    ``duplicates``, not unreadable), and ``malformed`` lists every row not graded with its line
    and kind (the key of the first release, kept).
    """
    from collections import Counter

    unread = unread_list(errors)
    counts: Counter = Counter()
    unexplained = right = unchecked = 0
    shared = Counter(id(g.report) for g in graded)  # a report shared by many: counted once
    reports = {id(g.report): g.report for g in graded}
    for key, times in shared.items():
        report = reports[key]
        if report.ok:
            right += times
        elif not report.checked:  # neither right nor wrong: never counted as wrong
            unchecked += times
        elif report.mistakes:
            for m in report.mistakes:
                counts[m.name] += times
        else:
            unexplained += times
    rows = [u for u in unread if u.kind == "unreadable"]
    return {
        "students": len(graded),
        "right": right,
        "wrong": len(graded) - right - unchecked,
        "mistakes": dict(counts.most_common()),
        "unexplained": unexplained,
        "unreadable": len(rows),
        "duplicates": [
            {"line": u.line, "id": u.id, "counted_line": u.counted}
            for u in unread if u.kind == "duplicate"
        ],
        "duplicates_policy": policy,
        "tolerance": tolerance,
        "malformed": [{"line": u.line, "error": u.message, "kind": u.kind} for u in unread],
        "not_checked": [
            {"line": g.row.line, "id": g.row.id, "reason": g.report.not_checked}
            for g in graded if not g.report.checked
        ],
    }


def not_checked_lines(graded: list[Graded], path: str) -> list[tuple[int, str]]:
    """(line, message) per row none of whose values can be checked here: the row, and why."""
    return [
        (g.row.line, f"{path}:{g.row.line}: {g.row.id}: none of the row's values can be "
                     f"checked here ({g.report.not_checked}); it is neither right nor wrong.")
        for g in graded if not g.report.checked
    ]


def exit_status(graded: list[Graded], errors, policy: str = "last") -> int:
    """0 when every row was read and every student is right; 2 when rows were graded but
    none of their values can be checked here (the class's columns are the wrong steps for
    this answer, as a single check of them is refused); 1 otherwise (someone wrong, a row
    unreadable or not checked, a repeated id under ``duplicates = "error"``). A repeated id
    whose row the policy chose (the last or the first) is graded and reported, but is no
    failure."""
    failing = [u for u in errors if u.kind != "duplicate" or policy == "error"]
    if graded and not any(g.report.checked for g in graded):
        return 2
    return 0 if not failing and all(g.report.ok for g in graded) else 1


@dataclass
class ClassReport:
    """A graded class: each row's report (in line order), the rows not graded, the summary."""

    answers: str  # the class's file, as given
    graded: list[Graded]
    unread: list[Unread]
    by_variant: bool = False  # graded against an answer key's variants
    summary: dict = field(default_factory=dict)
    duplicates: str = "last"  # which row of a repeated id was graded (spreadsheet.DUPLICATES)

    @property
    def exit_status(self) -> int:
        return exit_status(self.graded, self.unread, self.duplicates)


def grade_class(
    answers, answer_key: str = "I", tolerance: float | None = None,
    problem: Problem | None = None, key_file=None, duplicates: str = "last",
    vertex: int | None = None, vertex_place: str = "vertex",
) -> ClassReport:
    """Grade the class in the file ``answers`` against ``problem``, or with ``key_file`` (an
    answer key) each row against its own variant (which share the original's tolerance and
    model). ``duplicates``: which row of a repeated id is graded ("last", "first", "error":
    none). ``vertex``: a Gouraud triangle's vertex the class's steps are for, where a row
    names none in a "vertex" column (``vertex_place``: where it was given, for errors)."""
    from phongcalc.homework.lookup import vertex_error
    from phongcalc.input.toml import load_problem

    text = read_answers_file(answers)
    if key_file is not None:
        problem = load_problem(key_file.parent / read_key(key_file)[0].file)
    if vertex is not None:
        vertex_error(problem, vertex, vertex_place)
    tol = default_tolerance(problem, tolerance)
    rows, errors = read_table(str(answers), text, answer_key, tol, problem, duplicates)
    if not rows and not errors:
        raise ProblemError(f"{answers}: holds no answers; give one row per student, as s1,1.04.")
    vertices, bad = row_vertices(problem, rows, str(answers))
    if bad:
        lines = {u.line for u in bad}
        rows = [row for row in rows if row.line not in lines]
        errors = sorted(errors + bad, key=lambda u: u.line)
    hint = f'a column "vertex" of 0, 1 or 2, or {vertex_place} for every row'
    if key_file is not None:
        graded, unknown = grade_by_key(key_file, rows, str(answers), vertex, vertices, hint)
        errors = sorted(errors + unknown, key=lambda u: u.line)
    else:
        graded = grade(problem, rows, vertex=vertex, vertices=vertices, vertex_hint=hint)
    return ClassReport(str(answers), graded, errors, key_file is not None,
                       summary(graded, errors, duplicates, tol), duplicates)
