"""``phongcalc list``: the problems of a folder as a record, for every printer.

A :class:`Listing` holds a row per problem file: its name, title, source, kind (point, sweep or
sphere), the file's own expected I and phongcalc's float64 I (points only: a sweep's or a
sphere's answer is not one colour), or the one-line error that file gives. The record imports
neither sympy nor numpy: ``list`` stays quick.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from phongcalc.errors import PhongError


@dataclass(frozen=True)
class Row:
    """One problem file of the listing."""

    file: str
    title: str = ""
    source: str = ""
    kind: str = "point"  # "point" | "sweep" | "sphere"
    expected: tuple[float, ...] | None = None  # the file's [expected] I
    I: tuple[float, ...] | None = None  # phongcalc's float64 I at the file's point
    error: str | None = None  # the one-line error reading or solving the file gives


@dataclass(frozen=True)
class Listing:
    """The problems of one folder, in file-name order."""

    folder: str
    bundled: bool = False  # the lecture's problems that ship inside the package
    rows: tuple[Row, ...] = field(default_factory=tuple)

    @property
    def errors(self) -> list[str]:
        return [r.error for r in self.rows if r.error is not None]


def list_problems(folder: Path, bundled: bool = False) -> Listing:
    """Read every ``*.toml`` of ``folder``; a file that fails becomes a row with its error."""
    from phongcalc.input.toml import load_problem
    from phongcalc.model.engine import shade

    rows = []
    for path in sorted(folder.glob("*.toml")):
        try:
            problem = load_problem(path)
            kind = "sweep" if problem.sweep is not None else (
                "sphere" if problem.sphere is not None else "point"
            )
            kind = "triangle" if problem.triangle is not None else kind  # a colour per mode
            colour = (
                shade(problem, "float64").I if problem.is_point and kind == "point" else None
            )
            want = problem.expected.I if problem.expected and problem.expected.I else None
            rows.append(
                Row(
                    path.name,
                    problem.title,
                    problem.source or "",
                    kind,
                    tuple(float(x) for x in want) if want else None,
                    colour,
                )
            )
        except PhongError as exc:  # every error names its file (the model's do not)
            text = str(exc)
            rows.append(Row(path.name, error=text if text.startswith(f"{path}:") else
                            f"{path}: {text}"))
    return Listing(str(folder), bundled, tuple(rows))
