"""The printers of homework's records: a check, a graded class, a question sheet, an answer key.

Mixins of the format printers (``class TextPrinter(Printer, HomeworkText, ...)``), one
``_print_<Record>`` per record. Text is a list of parts for the terminal, printed in order:
rich renderables (tables, styled lines) and plain strings (a class of more than
:data:`TABLE_ROWS` rows, written as tab-separated lines: a rich table of 10⁵ rows takes
minutes). A graded class's table, summary and reports are drawn by
:mod:`phongcalc.printers.grading`. Every number comes from :mod:`phongcalc.printers.numbers`.
"""

from __future__ import annotations

from phongcalc.printers.escape import terminal
from phongcalc.printers.grading import (  # noqa: F401 (report_object: this module's name before)
    TABLE_ROWS,
    batch_csv,
    batch_json,
    class_rows,
    partial_text,
    report_object,
    summary_lines,
)
from phongcalc.printers.numbers import significant, written_text

TOLERANCE_FROM = {
    "given": "as asked",
    "expected": "the problem's [expected] tolerance",
    "stated": "half a unit in the last digit you gave",
}


def tolerance_line(record) -> str:
    """Which tolerance the verdicts used, and where it came from."""
    tols = sorted({v.given.tolerance for v in record.report.verdicts})
    shown = ", ".join(f"±{significant(t, 3)}" for t in tols)
    return f"Tolerance {shown}: {TOLERANCE_FROM[record.tolerance_from]}."


# Text ------------------------------------------------------------------------------------------
class HomeworkText:
    """Terminal text of homework's records (parts: see the module's docstring)."""

    def _print_CheckVerdict(self, record) -> list:
        from rich.table import Table
        from rich.text import Text

        from phongcalc.printers.shown import shown

        report = record.report
        ref = report.reference
        head = Text(terminal(ref.title), style="bold underline")
        out: list = [Text(" ").join([head, Text(f"  {terminal(record.file)}", style="dim")])]
        table = Table("step", "your answer", "right value", "within", "")
        for v in report.verdicts:
            right = ref.value(v.given.key, v.given.light)
            right_text = shown(right) if right is not None else (v.right_text or "—")
            if v.right is None:
                mark = Text(f"not checked: {v.why_missing}", style="yellow")
            else:
                mark = Text("✓", style="green") if v.ok else Text("✗", style="bold red")
            table.add_row(Text(v.given.label), Text(terminal(v.given.text)), Text(right_text),
                          Text(f"±{significant(v.given.tolerance, 3)}"), mark)
        out.append(table)
        out.append(Text(tolerance_line(record), style="dim"))
        if report.ok:
            return [*out, Text("Right.", style="bold green")]
        first = report.first_wrong
        title = next(
            (s.title for s in ref.steps
             if s.key == first.given.key and s.light == first.given.light),
            first.given.label,
        )
        out.append(Text(f"First wrong step: {first.given.label} ({title}).", style="bold red"))
        if report.mistakes:
            out.append(Text("What explains your numbers:", style="bold"))
            out += [Text(f"  • {m.name}: {m.explanation}") for m in report.mistakes]
        elif report.partial:
            out.append(Text("No catalogued mistake gives all your numbers; what gives most:",
                            style="bold"))
            out += [Text(f"  • {partial_text(m)}") for m in report.partial]
        else:
            out.append(
                Text(
                    "None of phongcalc's catalogued mistakes gives your numbers: look for a "
                    "slip in the arithmetic of that step (a sum, a product, a sign).",
                    style="yellow",
                )
            )
        return out

    def _print_ClassReport(self, record) -> list:
        """Every row of the class in line order (graded ones and those that could not be
        read), then the summary in words."""
        from rich.text import Text

        out = class_rows(record, self.settings.get("width"))
        for line in summary_lines(record.summary):
            style = "bold" if line.endswith("right.") else "dim" if line.startswith("Tol") else ""
            out.append(Text(terminal(line), style=style))
        return out


# Question sheets and the answer key -------------------------------------------------------------
KEY_FIXED = ("id", "variant", "file", "question")


def key_rows(key) -> tuple[list[str], list[list[str]]]:
    """The key as CSV cells: id, variant, file, question, then every step and I."""
    names: list[str] = []
    for e in key.rows:
        names += [n for n in e.steps if n not in names]
    for last in ("I_unclamped", "I"):  # the answers last, I at the end
        if last in names:
            names.remove(last)
            names.append(last)
    header = [*KEY_FIXED, *names]
    rows = []
    for e in key.rows:
        row = [e.id, str(e.variant), e.file, e.question]
        row += [written_text(e.steps[n], 6) if n in e.steps else "" for n in names]
        rows.append(row)
    return header, rows


def key_data(key) -> dict:
    def value(x):
        return list(x) if isinstance(x, tuple) else x

    return {
        "kind": "phongcalc answer key",
        "problem": key.problem,
        "seed": key.seed,
        "places": key.places,
        "tolerance": key.tolerance,
        "same_answer_why": key.same_answer_why,
        "variants": [
            {
                "id": e.id,
                "variant": e.variant,
                "file": e.file,
                "question": e.question,
                "steps": {n: value(x) for n, x in e.steps.items()},
                "asked": list(e.asked),
                "shown": {c: written_text(e.steps[c], key.places) for c in e.asked},
            }
            for e in key.rows
        ],
    }


# JSON and CSV ----------------------------------------------------------------------------------
class HomeworkJson:
    """JSON of homework's records: the contract of docs/grading.md."""

    def _print_CheckVerdict(self, record) -> dict:
        """One student's report: the same object as a row of ``--answers --out x.json``."""
        return {"file": record.file, "title": record.title, **report_object(record.report),
                "tolerance_from": record.tolerance_from}

    def _print_ClassReport(self, record) -> str:
        """The class report's JSON text, streamed (a dict of 10⁵ rows would be encoded twice)."""
        return batch_json(record.answers, record.graded, record.unread, record.summary)

    def _print_AnswerKey(self, key) -> dict:
        return key_data(key)


class HomeworkCsv:
    """CSV of homework's records (formula-safe cells: printers.escape.csv_writer)."""

    def _print_ClassReport(self, record) -> str:
        return batch_csv(record.graded, record.unread)

    def _print_AnswerKey(self, key) -> str:
        import io

        from phongcalc.printers.escape import csv_writer

        out = io.StringIO()
        writer = csv_writer(out, lineterminator="\n")  # an id "=1+1" is no formula
        header, rows = key_rows(key)
        writer.writerow(header)
        writer.writerows(rows)
        return out.getvalue()


class HomeworkMarkdown:
    """Markdown of homework's records."""

    def _print_QuestionSheet(self, sheet) -> str:
        """A question sheet: a name line, the data, what to compute with space for each
        answer; no answer (:mod:`phongcalc.printers.sheets`)."""
        from phongcalc.printers.sheets import markdown_sheet

        return markdown_sheet(sheet)


class HomeworkLatex:
    """LaTeX of homework's records."""

    def _print_QuestionSheet(self, sheet) -> str:
        """The question sheet as a LaTeX document (compiles with pdflatex): a name line, the
        data, what to compute with a box for each answer (:mod:`phongcalc.printers.sheets`)."""
        from phongcalc.printers.sheets import latex_sheet

        return latex_sheet(sheet)
