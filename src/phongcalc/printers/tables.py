"""The printers of tables: a point under four conventions, a bench run, every precision.

Mixins of the format printers (``class TextPrinter(Printer, HomeworkText, TablesText)``), one
``_print_<Record>`` per record. Text is a string, or (for the rich tables of a bench) a list of
parts printed in order; columns are laid out by rich, never padded by hand. Every number comes
from :mod:`phongcalc.printers.numbers`.
"""

from __future__ import annotations

from phongcalc.printers.escape import terminal
from phongcalc.printers.numbers import (
    colour_digits_text,
    error_cell,
    fixed,
    json_rounded,
    pixel_text,
    seconds_text,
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


# A bench run ---------------------------------------------------------------------------------
def machine_text(m: dict) -> str:
    load = m["load_average_1min"]
    shared = f" (load {fixed(load, 2)} at start)" if load is not None else ""
    return (
        f"Machine: {m['cpu']}, {m['cpus']} CPUs{shared}, Python {m['python']}, "
        f"numpy {m['numpy']}; {m['threads']}."
    )


def bench_text(report) -> list:
    """The run as rich tables (parts: rich renderables, printed in order)."""
    from rich.table import Table
    from rich.text import Text

    out: list = [Text.from_markup(machine_text(report.machine))]
    groups: dict[str, int] = {}
    for s in report.suite:
        g = s.split(":")[0]
        groups[g] = groups.get(g, 0) + 1
    out.append(Text.from_markup(
        "suite: " + ", ".join(f"{n} {g}" for g, n in groups.items()) + " points."
    ))
    table = Table(
        "mode",
        "worst error",
        "median error",
        "median time / evaluation",
        "points",
        title="Accuracy and time, per precision",
        caption="error: |I_unclamped − exact| (worst channel), 50-digit mpmath",
    )
    for s in report.modes:
        note = f" ({len(s.failures)} cannot)" if s.failures else ""
        table.add_row(
            s.mode,
            error_cell(s.worst_error),
            error_cell(s.median_error),
            seconds_text(s.median_seconds),
            f"{s.cases}{note}",
        )
    out.append(table)
    if report.throughput:
        table = Table(
            "path",
            "size",
            "best",
            "median",
            "Mpx/s (best)",
            "× obvious",
            "cores",
            title="Batch throughput: a whole sphere image",
            caption="every pixel of size² counts; 78.5 % lie on the sphere. × obvious: the "
            "faster obvious float64 layout's best time over this one's. cores: CPU time / wall.",
        )
        for t in report.throughput:
            table.add_row(
                t.path,
                f"{t.size}²",
                seconds_text(t.seconds),
                seconds_text(t.median),
                fixed(t.mpx_per_s, 1),
                fixed(t.times_obvious, 1),
                fixed(t.cores, 2),
            )
        out.append(table)
    table = Table(
        "hard case",
        "robust float64 error",
        "obvious float64 error",
        "robust time",
        "obvious time",
        title="What stability costs (one point)",
    )
    for s in report.stability:
        obvious = "NaN/∞" if s.obvious_error is None else error_cell(s.obvious_error)
        table.add_row(
            s.case,
            error_cell(s.robust_error),
            obvious,
            seconds_text(s.robust_seconds),
            seconds_text(s.obvious_seconds),
        )
    out.append(table)
    for s in report.modes:
        for f in s.failures:
            out.append(Text.from_markup(f"{s.mode}: {f}", style="dim"))
    return out


def bench_markdown(report) -> str:
    """The same tables as Markdown, for the README."""
    lines = [
        machine_text(report.machine),
        "",
        "| mode | worst error | median error | median time of one evaluation | points |",
        "|---|---|---|---|---|",
    ]
    for s in report.modes:
        note = f" ({len(s.failures)} cannot)" if s.failures else ""
        lines.append(
            f"| {s.mode} | {error_cell(s.worst_error)} | {error_cell(s.median_error)} | "
            f"{seconds_text(s.median_seconds)} | {s.cases}{note} |"
        )
    if report.throughput:
        lines += [
            "",
            "| batch path | image | best | median | Mpx/s (best) | × obvious | cores |",
            "|---|---|---|---|---|---|---|",
        ]
        for t in report.throughput:
            lines.append(
                f"| {t.path} | {t.size}² | {seconds_text(t.seconds)} | "
                f"{seconds_text(t.median)} | {fixed(t.mpx_per_s, 1)} | "
                f"{fixed(t.times_obvious, 1)} | {fixed(t.cores, 2)} |"
            )
    lines += [
        "",
        "| hard case (one point) | robust float64 error | obvious float64 error | robust time "
        "| obvious time |",
        "|---|---|---|---|---|",
    ]
    for s in report.stability:
        obvious = "NaN" if s.obvious_error is None else error_cell(s.obvious_error)
        lines.append(
            f"| {s.case} | {error_cell(s.robust_error)} | {obvious} | "
            f"{seconds_text(s.robust_seconds)} | {seconds_text(s.obvious_seconds)} |"
        )
    for s in report.modes:
        lines += [f"\n{s.mode}: {f}" for f in s.failures]
    return "\n".join(lines) + "\n"


def bench_data(report) -> dict:
    return {
        "machine": report.machine,
        "suite": report.suite,
        "error": "worst channel of |I_unclamped − exact|, in 50-digit mpmath",
        "time": "median seconds of one evaluation (shade), sympy's cache cleared for exact",
        "modes": [vars(m) for m in report.modes],
        "throughput": [
            dict(
                vars(t),
                mpx_per_s=json_rounded(t.mpx_per_s, 2),
                cores=json_rounded(t.cores, 2),
                times_obvious=None if t.times_obvious is None else json_rounded(t.times_obvious, 2),
            )
            for t in report.throughput
        ],
        "stability": [vars(s) for s in report.stability],
    }


# Every precision on one problem (solve --precision all) ----------------------------------------
def precision_text(record) -> list:
    """One table per problem: mode, colour, worst error against exact, time of one evaluation."""
    from rich.table import Table
    from rich.text import Text

    out: list = []
    for p in record.problems:
        table = Table(
            "mode",
            "I_unclamped",
            "I",
            "worst error vs exact",
            "time of one evaluation",
            title=Text(terminal(f"{p.title} ({p.file}): every precision")),  # not markup
            caption="error: worst channel of |I_unclamped − exact|; time: median of repeated "
            "shade() calls, sympy's cache cleared for exact",
        )
        for r in p.rows:
            if r.failure:
                table.add_row(r.mode, Text(terminal(r.failure), style="red"), "", "", "")
            else:
                table.add_row(
                    r.mode,
                    colour_digits_text(r.I_unclamped),
                    colour_digits_text(r.I),
                    error_cell(r.error),
                    seconds_text(r.seconds),
                )
        out.append(table)
        for message in p.warnings:  # in the output too, as solve's text has them
            out.append(Text(f"Warning: {terminal(message)}", style="yellow"))
    return out


class TablesText:
    """Terminal text of the tables (settings: ``width``, the terminal's columns or None)."""

    def _print_CompareTable(self, record) -> str:
        return compare_text(record, self.settings.get("width"))

    def _print_BenchRun(self, record) -> list:
        return bench_text(record)

    def _print_EveryPrecision(self, record) -> list:
        return precision_text(record)


class TablesMarkdown:
    """Markdown of the tables, for the README."""

    def _print_BenchRun(self, record) -> str:
        return bench_markdown(record)


class TablesJson:
    """JSON of the tables: values, never prose."""

    def _print_CompareTable(self, record) -> dict:
        return {
            "file": record.file,
            "title": record.title,
            "conventions": [convention_data(r) for r in record.conventions],
            "warnings": list(record.warnings),
        }

    def _print_BenchRun(self, record) -> dict:
        return bench_data(record)

    def _print_EveryPrecision(self, record) -> list:
        return [
            {"file": p.file, "title": p.title, "modes": [vars(r) for r in p.rows],
             "warnings": list(p.warnings)}
            for p in record.problems
        ]
