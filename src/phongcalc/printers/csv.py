"""CSV: tables of numbers (a sweep's samples, a derivation's values, the listing), one header row.

Numbers are written as their shortest round trip (:func:`phongcalc.printers.numbers.cell`);
every cell goes through :func:`phongcalc.printers.escape.csv_cell` (no cell a spreadsheet reads
as a formula).
"""

from __future__ import annotations

import csv
import io

from phongcalc.answers.outcomes import Failure
from phongcalc.printers.base import Printer
from phongcalc.printers.escape import csv_row
from phongcalc.printers.homework import HomeworkCsv
from phongcalc.printers.numbers import cell
from phongcalc.printers.shown import shown

CHANNELS = "rgb"
VALUE_HEAD = ["file", "key", "light", "r_or_value", "g", "b", "error", "text"]


def table(header, rows) -> str:
    """The rows as CSV text, ``\\r\\n`` line ends as :mod:`csv` writes them."""
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    writer.writerow(csv_row(header))
    for row in rows:
        writer.writerow(csv_row(cell(x) for x in row))
    return buffer.getvalue()


def components(value) -> list:
    """A value's components (one for a scalar), padded to three."""
    xs = [value.decimal] if value.kind == "scalar" else list(value.decimal)
    return xs + [None] * (3 - len(xs))


def sweep_columns(run) -> tuple[list[str], list]:
    """The sweep's numbers, a column per quantity: P, each term per channel, I, the dots."""
    header = ["s", "x", "y", "z"]
    columns = [run.s, run.P[:, 0], run.P[:, 1], run.P[:, 2]]
    for name in ("ambient", "diffuse", "specular", "I_unclamped", "I"):
        term = getattr(run, name)
        for c, channel in enumerate(CHANNELS):
            header.append(f"{name}_{channel}")
            columns.append(term[:, c])
    spec = "R_dot_V" if run.problem.model == "phong" else "N_dot_H"
    for i, (nl, sv) in enumerate(zip(run.N_dot_L, run.R_dot_V, strict=True)):
        for name, values in (("N_dot_L", nl), (spec, sv)):
            if values is not None:
                header.append(f"light{i + 1}_{name}")
                columns.append(values)
    return header, columns


class CsvPrinter(Printer, HomeworkCsv):
    """The csv printer: one ``_print_<Record>`` method per record it prints."""

    format = "csv"

    def _print_Outcomes(self, outcomes) -> str:
        """One table of every derivation's values (a sweep or a sphere: its own, apart)."""
        rows, tables = [], []
        for out in outcomes:
            if hasattr(out, "steps"):
                rows += self.value_rows(out)
            elif isinstance(out, Failure):
                rows.append([out.file, "error", None, None, None, None, out.error, None])
            else:
                tables.append(self.doprint(out))
        return "".join([table(VALUE_HEAD, rows)] * bool(rows) + tables)

    def value_rows(self, out) -> list:
        """A row per value: its float64s, its error, and its text as the derivation shows it
        (the certified decimal of a value beyond float64 or of an exact form too long)."""
        return [
            [out.file, s.key, s.light, *components(s.value), s.value.error,
             shown(s.value, error=False)]
            for s in out.steps
            if s.value is not None
        ]

    def _print_Derivation(self, out) -> str:
        return table(VALUE_HEAD, self.value_rows(out))

    def _print_Failure(self, failure) -> str:
        return table(["file", "error"], [[failure.file, failure.error]])

    def _print_SweepAnswer(self, answer) -> str:
        """One row per sample, as ``solve --csv`` writes it."""
        import numpy as np

        header, columns = sweep_columns(answer.run)
        rows = [[float(v) for v in row] for row in np.column_stack(columns)]
        return table(header, rows)

    def _print_SphereAnswer(self, answer) -> str:
        """The darkest and the brightest pixel: where, P, N̂ and the colour."""
        head = ["pixel", "row", "col", *(f"{q}_{c}" for q in ("P", "N_hat") for c in "xyz")]
        head += [f"{q}_{c}" for q in ("I_unclamped", "I") for c in CHANNELS]
        rows = [
            [name, px.row, px.col, *px.P, *px.N_hat, *px.I_unclamped, *px.I]
            for name, px, _ in answer.rows()
        ]
        return table(head, rows)

    def _print_Listing(self, listing) -> str:
        head = ["file", "title", "source", "kind", "expected_r", "expected_g", "expected_b",
                "I_r", "I_g", "I_b", "error"]
        rows = [
            [r.file, r.title, r.source, r.kind, *(r.expected or (None,) * 3),
             *(r.I or (None,) * 3), r.error]
            for r in listing.rows
        ]
        return table(head, rows)
