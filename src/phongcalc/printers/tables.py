"""The printers of tables: a point under four conventions, a bench run, every precision.

Mixins of the format printers (``class TextPrinter(Printer, HomeworkText, TablesText)``), one
``_print_<Record>`` per record. Text is a string, or (for the rich tables of a bench) a list of
parts printed in order; columns are laid out by rich, never padded by hand. Every number comes
from :mod:`phongcalc.printers.numbers`.
"""

from __future__ import annotations

from phongcalc.printers.escape import json_text, terminal
from phongcalc.printers.numbers import (
    pixel_text,
    table_decimal,
)


def aligned(rows: list[list[str]], indent: int = 0, gap: int = 2) -> list[str]:
    """Rows of cells as lines, each column as wide as its widest cell and ``gap`` spaces
    between columns (no trailing spaces): a rich table without borders, rendered to text."""
    import io

    from rich.console import Console
    from rich.table import Table

    table = Table(box=None, show_header=False, show_edge=False, pad_edge=False,
                  padding=(0, gap, 0, 0))
    for _ in rows[0]:
        table.add_column(no_wrap=True, overflow="ignore")
    for row in rows:
        table.add_row(*row)
    out = io.StringIO()
    console = Console(file=out, width=1_000_000, color_system=None, highlight=False,
                      markup=False, emoji=False)
    console.print(table)
    return [(" " * indent + line).rstrip() for line in out.getvalue().split("\n")[:-1]]


# A point under four conventions --------------------------------------------------------------
COMPARE_HEAD = ["convention", "ambient", "diffuse", "specular", "I (unclamped)", "shown", "8-bit"]


def rgb(c) -> str:
    return " ".join(table_decimal(x) for x in c)


def compare_text(record, width: int | None = None) -> str:
    """The table, plain text: one row per convention, r g b per column.

    Where the table is wider than ``width`` (a terminal's columns), each convention is a block of
    its own instead, one value per line, and the formulas and notes are wrapped to ``width``.
    """
    rows = record.conventions
    body = [
        [r.name, rgb(r.ambient), rgb(r.diffuse), rgb(r.specular), rgb(r.I_unclamped),
         rgb(r.shown), " ".join(pixel_text(x) for x in r.pixel)]
        for r in rows
    ]
    head = COMPARE_HEAD
    widths = [max(len(row[i]) for row in [head, *body]) for i in range(len(head))]
    lines = [f"{record.title}: one point under four conventions (float64, r g b)", ""]
    if width is None or sum(widths) + 2 * (len(widths) - 1) <= width:
        lines += aligned([head, *body])
    else:  # stacked: a block per convention, a line per column
        for row in body:
            lines.append(row[0])
            lines += aligned([list(pair) for pair in zip(head[1:], row[1:], strict=True)], 2)
            lines.append("")
        lines.pop()
    lines.append("")

    def wrapped(text: str, indent: str) -> list[str]:
        if width is None:
            return [indent + text]
        import textwrap

        return textwrap.wrap(
            text, max(width, 20), initial_indent=indent, subsequent_indent=indent + "    "
        )

    for r in rows:
        lines += wrapped(f"{r.name}: {r.formula}  [{r.source}]", "")
        for note in r.notes:
            lines += wrapped(f"- {note}", "  ")
    said = "".join(f"Warning: {message}\n" for message in record.warnings)
    return terminal("\n".join(lines) + "\n" + said)


def convention_data(c) -> dict:
    return {
        "name": c.name,
        "formula": c.formula,
        "source": c.source,
        "ambient": list(c.ambient),
        "diffuse": list(c.diffuse),
        "specular": list(c.specular),
        "I_unclamped": list(c.I_unclamped),
        "shown": list(c.shown),
        "pixel": list(c.pixel),
        "notes": list(c.notes),
    }


class TablesText:
    """Terminal text of the tables (settings: ``width``, the terminal's columns or None)."""

    def _print_CompareTable(self, record) -> str:
        return compare_text(record, self.settings.get("width"))


class TablesMarkdown:
    """Markdown of the tables, for the README."""


class TablesJson:
    """JSON of the tables: values, never prose."""

    def _print_CompareTable(self, record) -> str:
        import json

        data = {
            "file": record.file,
            "title": record.title,
            "conventions": [convention_data(r) for r in record.conventions],
            "warnings": list(record.warnings),
        }
        return json_text(json.dumps(data, indent=2, ensure_ascii=False)) + "\n"
