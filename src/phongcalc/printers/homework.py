"""The printers of homework's records: a check, a graded class, a question sheet, an answer key.

Mixins of the format printers (``class TextPrinter(Printer, HomeworkText, ...)``), one
``_print_<Record>`` per record. Text is a list of parts for the terminal, printed in order:
rich renderables (tables, styled lines) and plain strings (a class of more than
:data:`TABLE_ROWS` rows, written as tab-separated lines: a rich table of 10⁵ rows takes
minutes). Every number comes from :mod:`phongcalc.printers.numbers`.
"""

from __future__ import annotations

from phongcalc.printers.escape import terminal
from phongcalc.printers.numbers import numbers_text, significant, terminating_text, written_text

TABLE_ROWS = 500  # beyond, a plain listing


def lines_text(lines: list[int], most: int = 20) -> str:
    """"3, 9, 12" (and "… and 4 more" beyond ``most``)."""
    shown = ", ".join(str(x) for x in lines[:most])
    return shown + (f" … and {len(lines) - most} more" if len(lines) > most else "")


COUNTS = {
    "last": "the last row of each is graded (duplicates = last: a resubmission replaces the "
    "earlier row)",
    "first": "the first row of each is graded (duplicates = first)",
    "error": "no row of them is graded (duplicates = error)",
}


def summary_lines(s: dict) -> list[str]:
    """The summary in words, every row accounted for."""
    out = [f"{s['right']} of {s['students']} right."]
    if s["mistakes"]:
        out.append("Mistakes: " + ", ".join(f"{n} ×{c}" for n, c in s["mistakes"].items()) + ".")
    if s["unexplained"]:
        n = s["unexplained"]
        out.append(f"{n} wrong answer{'s match' if n != 1 else ' matches'} no catalogued "
                   "mistake.")
    bad = [m["line"] for m in s["malformed"] if m["kind"] == "unreadable"]
    if bad:
        n = len(bad)
        out.append(f"{n} row{'s' if n != 1 else ''} could not be read: "
                   f"line{'s' if n != 1 else ''} {lines_text(bad)}.")
    dup = s["duplicates"]
    if dup:
        ids = list(dict.fromkeys(d["id"] for d in dup))
        which = ", ".join(ids[:20]) + ("…" if len(ids) > 20 else "")
        n = len(ids)
        policy = s.get("duplicates_policy", "last")
        out.append(f"{n} id{'s' if n != 1 else ''} on more than one row ({which}): "
                   f"{COUNTS[policy]}.")
    tol = s.get("tolerance")
    out.append(
        "Tolerance: half a unit in the last digit each student gave." if tol is None
        else f"Tolerance: ±{significant(tol, 3)}."
    )
    return out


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


def partial_text(m) -> str:
    """A mistake that gives some of the student's numbers, and where the slip then is."""
    n, total = len(m.explains), len(m.explains) + len(m.misses)
    return (
        f"{m.name} gives your {', '.join(m.explains)} ({n} of your {total} numbers), not your "
        f"{', '.join(m.misses)}: {m.explanation} After it, look for a slip in "
        f"{m.misses[0]}."
    )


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


def unread_cells(e) -> tuple[str, str]:
    """The table's two cells of a row not graded: what it is, and why (short: the full
    message, with the file, is on standard error)."""
    if e.kind == "duplicate":
        keep = "none graded" if e.counted is None else f"line {e.counted} counts"
        return f"line {e.line}: repeated id", keep
    return f"line {e.line}: could not be read", e.short


def class_rows(record, width: int | None = None) -> list:
    """The table of the class (a plain listing beyond :data:`TABLE_ROWS` rows); where even its
    narrowest layout is wider than ``width`` (a terminal's columns), a block per student."""
    from rich.table import Table
    from rich.text import Text

    by_variant = record.by_variant
    entries = [(g.row.line, g) for g in record.graded] + [(u.line, u) for u in record.unread]
    entries.sort(key=lambda e: e[0])
    head = ["id", *(["variant"] if by_variant else []), "answer", "right value", "",
            "first wrong step", "mistakes"]
    rows = []
    memo: dict = {}  # a report shared by many students is formatted once
    longest = len("mistakes")  # the widest mistake id: its column is never narrower
    word = len("step")  # the widest word of a step's label ("(unclamped)"), likewise
    for _, e in entries:
        if hasattr(e, "report"):
            shown = memo.get(id(e.report))
            if shown is None:
                final = e.report.verdicts[-1]
                first = e.report.first_wrong
                ids = [m.name for m in e.report.mistakes]
                longest = max([longest, *map(len, ids)])
                if first is not None:
                    word = max([word, *map(len, first.given.label.split())])
                names = ", ".join(ids)
                if not e.report.ok and not names:
                    names = "none matched"
                shown = memo[id(e.report)] = (
                    [final.given.text, numbers_text(final.right)],
                    e.report.ok,
                    ["" if first is None else first.given.label, names],
                )
            cells, ok, rest = shown
            rows.append(([e.row.id, *([e.variant or ""] if by_variant else []), *cells], ok, rest))
        else:
            what, why = unread_cells(e)
            rows.append((
                [e.id, *([""] if by_variant else []), what, ""], None, ["", why]
            ))
    if len(rows) > TABLE_ROWS:
        marks = {None: "?", True: "✓", False: "✗"}
        return [  # in chunks: one string of 10⁵ lines is large
            "".join(
                "\t".join(terminal(x) for x in [*c, marks[ok], *r]) + "\n"
                for c, ok, r in rows[k:k + 5000]
            )
            for k in range(0, len(rows), 5000)
        ]
    cells_of = [[*cells, "✓", *rest] for cells, _, rest in rows]
    widths = column_widths(head, cells_of, width, {"mistakes": longest, "first wrong step": word})
    if widths is False:
        return [stacked(head, rows, width)]
    table = Table()
    for k, name in enumerate(head):  # a cell wraps at spaces (folds a word wider than it)
        table.add_column(name, overflow="fold", width=None if widths is None else widths[k])
    for cells, ok, rest in rows:
        if ok is None:
            mark = Text("?", style="yellow")
        else:
            mark = Text("✓", style="green") if ok else Text("✗", style="bold red")
        table.add_row(  # Text: an id "[/]" is no markup; terminal(): no ESC reaches the screen
            *(Text(terminal(c)) for c in cells), mark, *(Text(terminal(c)) for c in rest)
        )
    return [table]


def column_widths(head, rows, width: int | None, least: dict) -> list[int] | None | bool:
    """Widths for the table's columns within ``width`` (a terminal's columns): None where every
    cell fits as it is, False where even the narrowest layout does not (then a block per
    student). The mistakes column is never narrower than its longest id, the first wrong step
    than the longest word of a label, so no id is cut; the others give way first."""
    from rich.cells import cell_len

    if width is None:
        return None
    natural = [max(cell_len(terminal(r[k])) for r in [head, *rows]) for k in range(len(head))]
    room = width - (3 * len(head) + 1)  # a border and a space either side of every column
    if sum(natural) <= room:
        return None
    floor = [min(n, least.get(name, 6)) for n, name in zip(natural, head, strict=True)]
    if sum(floor) > room:
        return False
    widths = list(natural)
    for _ in range(sum(widths) - room):  # the widest slack gives a column at a time
        k = max(range(len(widths)), key=lambda j: widths[j] - floor[j])
        widths[k] -= 1
    return widths


def stacked(head: list[str], rows, width: int) -> str:
    """The class as a block per student, each line within ``width``: the mark and the id (folded
    where longer), then each further column on a line of its own (mistake ids are whole words:
    wrapped between them, never inside one)."""
    import textwrap

    marks = {None: "?", True: "✓", False: "✗"}
    out = []
    for cells, ok, rest in rows:
        first_line = f"{marks[ok]} {cells[0]}"
        out += textwrap.wrap(terminal(first_line), width) or [marks[ok]]  # a long id folds
        names = [h for h in head[1:] if h]  # the mark's column has no name: it is on line 1
        for name, value in zip(names, [*cells[1:], *rest], strict=True):
            if not value:
                continue
            out += textwrap.wrap(terminal(f"{name}: {value}"), max(width, 20),
                                 initial_indent="  ", subsequent_indent="    ",
                                 break_long_words=False, break_on_hyphens=False)
    return "\n".join(out) + "\n"


def report_object(report, id: str | None = None) -> dict:
    """One student's report as plain data (JSON, CSV)."""
    first = report.first_wrong
    obj = {} if id is None else {"id": id}
    obj.update(
        {
            "right": report.ok,
            "answers": [
                {
                    "key": v.given.key,
                    "light": v.given.light,
                    "given": list(v.given.value),
                    "right_value": None if v.right is None else list(v.right),
                    "ok": v.ok,
                    "tolerance": v.given.tolerance,
                }
                for v in report.verdicts
            ],
            "first_wrong_step": None if first is None else first.given.key,
            "mistakes": [{"name": m.name, "explanation": m.explanation} for m in report.mistakes],
            "partial_mistakes": [
                {"name": m.name, "explanation": m.explanation, "explains": list(m.explains),
                 "misses": list(m.misses)}
                for m in report.partial
            ],
        }
    )
    return obj


def batch_json(file: str, graded, errors, summary_: dict) -> str:
    """The class report as JSON: one line per student, encoded once per distinct report.

    ASCII throughout (non-ASCII as \\u escapes, the same JSON): a string of 10⁵ students'
    lines with one "N̂" in it would take 2–4 bytes for every character.
    """
    import json
    from json.encoder import encode_basestring_ascii as quote

    encode = json.JSONEncoder().encode
    memo: dict[int, str] = {}  # a report shared by many students is encoded once
    parts = [f'{{\n  "file": {quote(file)},\n  "results": [']
    sep = "\n    "
    for g in graded:
        body = memo.get(id(g.report))
        if body is None:
            body = memo[id(g.report)] = encode(report_object(g.report))[1:]
        parts.append(f'{sep}{{"id": {quote(g.row.id)}, "line": {g.row.line}, ')
        if g.variant is not None:
            parts.append(f'"variant": {quote(g.variant)}, ')
        parts.append(body)
        sep = ",\n    "
    parts.append(f'\n  ],\n  "summary": {json.dumps(summary_, indent=2)}\n}}\n')
    return "".join(parts)


REPORT_COLUMNS = ["id", "line", "right", "answer", "right_value", "first_wrong_step", "mistakes",
                  "variant", "verdict", "explanation", "first_wrong_answer",
                  "first_wrong_right_value", "tolerance"]  # the first seven as first written


def explanation_text(report) -> str:
    """What explains a wrong answer, in words: each matching mistake, else the mistakes giving
    most of the numbers, else the slip."""
    if report.ok:
        return ""
    if report.mistakes:
        return " | ".join(f"{m.name}: {m.explanation}" for m in report.mistakes)
    if report.partial:
        return " | ".join(partial_text(m) for m in report.partial)
    return ("None of the catalogued mistakes gives these numbers: a slip in the arithmetic of "
            "the first wrong step.")


def batch_csv(graded, errors) -> str:
    """A row per student: id, line, right, answer, right value, first wrong step, mistakes, the
    variant graded against, the verdict, its explanation, the first wrong step's answer and
    right value, and the tolerance; then a row per row not graded (right and verdict =
    "malformed"/"unreadable" or "duplicate", the message in mistakes and explanation)."""
    import io

    from phongcalc.printers.escape import csv_writer

    out = io.StringIO()
    writer = csv_writer(out, lineterminator="\n")  # "=1+1" as an id is no formula (OWASP)
    writer.writerow(REPORT_COLUMNS)
    memo: dict[int, list] = {}
    for g in graded:
        tail = memo.get(id(g.report))
        if tail is None:
            final = g.report.verdicts[-1]
            first = g.report.first_wrong
            tail = memo[id(g.report)] = [
                "yes" if g.report.ok else "no",
                final.given.text,
                numbers_text(final.right),
                "" if first is None else first.given.key,
                ";".join(m.name for m in g.report.mistakes),
                "right" if g.report.ok else "wrong",
                explanation_text(g.report),
                "" if first is None else first.given.text,
                "" if first is None else numbers_text(first.right),
                significant(final.given.tolerance, 3),
            ]
        writer.writerow([g.row.id, g.row.line, *tail[:5], g.variant or "", *tail[5:]])
    for u in errors:
        kind = "malformed" if u.kind == "unreadable" else u.kind
        verdict = "unreadable" if u.kind in ("unreadable", "header") else u.kind
        writer.writerow([u.id, u.line, kind, "", "", "", u.message, "", verdict, u.message,
                         "", "", ""])
    return out.getvalue()


# Question sheets and the answer key -------------------------------------------------------------
QUESTION = {
    "N_dot_L": "N̂·L̂, the cosine of the angle of incidence",
    "R_dot_V": "R̂·V̂, with R̂ = 2N̂(N̂·L̂) − L̂",
    "N_dot_H": "N̂·Ĥ, with Ĥ = normalize(L̂ + V̂)",
    "I_unclamped": "I before the clamp to [0, 1], per channel",
    "I": "I as displayed (clamped to [0, 1]), per channel",
    "darkest": "the colour of the darkest pixel of the rendered sphere",
    "brightest": "the colour of the brightest pixel of the rendered sphere",
}


def sheet_givens(problem) -> list[str]:
    """The data of the question, one line each, as the lecture writes it."""

    def vec(v):
        return "⟨" + ", ".join(terminating_text(x) for x in v) + "⟩"

    def col(c):
        return "[" + ", ".join(terminating_text(x) for x in c) + "]"

    out = [f"ambient light I_a = {col(problem.I_a)}"]
    out.append(f"material k_a = {col(problem.k_a)}, k_d = {col(problem.k_d)}, "
               f"k_s = {col(problem.k_s)}, n = {terminating_text(problem.n)}")
    for i, light in enumerate(problem.lights, start=1):
        where = (
            f"at position {vec(light.position)}" if light.position is not None
            else f"in direction L = {vec(light.L)} (from the surface toward the light)"
        )
        text = f"light {i}: I_L = {col(light.I_L)}, {where}"
        if light.attenuation is not None:
            text += f", attenuation {vec(light.attenuation)}"
        if light.spot_direction is not None:
            cutoff, e = terminating_text(light.spot_cutoff), terminating_text(light.spot_exponent)
            toward = vec(light.spot_direction)
            text += f", spotlight toward {toward}, cutoff {cutoff}°, exponent {e}"
        if light.in_shadow:
            text += ", in shadow"
        out.append(text)
    if problem.sphere is not None:
        s = problem.sphere
        out.append(f"a sphere of radius {terminating_text(s.radius)} at {vec(s.center)}, "
                   f"rendered at {s.size}×{s.size} pixels")
        for o in problem.occluders:
            out.append(f"an occluding sphere of radius {terminating_text(o.radius)} at "
                       f"{vec(o.center)}")
    elif problem.sweep is not None:
        s = problem.sweep
        out.append(f"the point moves from {vec(s.start)} to {vec(s.stop)} ({s.steps} samples); "
                   f"N = {vec(problem.N)}")
    else:
        out.append(f"surface normal N = {vec(problem.N)}")
        if problem.P is not None:
            out.append(f"surface point P = {vec(problem.P)}")
    if problem.eye is not None:
        out.append(f"eye at {vec(problem.eye)}")
    else:
        out.append(f"view direction V = {vec(problem.V)} (from the surface toward the eye)")
    model = "Blinn-Phong (N̂·Ĥ)" if problem.model == "blinn-phong" else "Phong (R̂·V̂)"
    gate = "on" if problem.gate_specular else "off (the bare formula)"
    out.append(f"model: {model}; specular gate {gate}")
    return out


def sheet_questions(problem, asked) -> list[str]:
    out = []
    for name in asked:
        base, _, light = name.partition("_light")
        text = QUESTION.get(base, base)
        if problem.sweep is not None:
            text = f"{text}, at the brightest point of the sweep"
        if base in ("N_dot_L", "R_dot_V", "N_dot_H") and len(problem.lights) > 1:
            text += f" (light {light or 1})"
        out.append(text)
    return out


def markdown_text(text: str) -> str:
    """Text for Markdown: no raw HTML, no markup from its own characters, on one line."""
    from phongcalc.printers.escape import markdown

    return " ".join(markdown(text).split())  # a newline in a title must not end the heading


def sheet_tex(text: str) -> str:
    """Text for the LaTeX sheet: every character printed as itself (a title's ``\\input`` is
    text, not a command), on one line."""
    from phongcalc.printers.escape import latex as latex_text  # every special, the backslash too

    return latex_text(" ".join(text.split()))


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
        """A question sheet: the data and what to compute; no answer."""
        problem = sheet.problem
        lines = [f"## {markdown_text(problem.title)}", "", "**Given.**", ""]
        lines += [f"- {markdown_text(g)}" for g in sheet_givens(problem)]
        lines += ["", f"**Compute**, rounding to {sheet.places} decimals at the end:", ""]
        questions = sheet_questions(problem, sheet.asked)
        lines += [f"{i}. {markdown_text(q)}" for i, q in enumerate(questions, 1)]
        if sheet.note:
            lines += ["", f"> {markdown_text(sheet.note)}"]
        return "\n".join(lines) + "\n"


class HomeworkLatex:
    """LaTeX of homework's records."""

    def _print_QuestionSheet(self, sheet) -> str:
        """The question sheet as a LaTeX document (compiles with pdflatex)."""
        latex_text = sheet_tex
        problem = sheet.problem
        body = [rf"\section*{{{latex_text(problem.title)}}}", r"\paragraph{Given.}",
                r"\begin{itemize}"]
        body += [rf"\item {latex_text(g)}" for g in sheet_givens(problem)]
        body += [r"\end{itemize}",
                 rf"\paragraph{{Compute}} (rounding to {sheet.places} decimals at the end):"]
        body += [r"\begin{enumerate}"]
        body += [rf"\item {latex_text(q)}" for q in sheet_questions(problem, sheet.asked)]
        body.append(r"\end{enumerate}")
        if sheet.note:
            body.append(r"\begin{quote}" + latex_text(sheet.note) + r"\end{quote}")
        return "\n".join(
            [
                r"\documentclass{article}",
                r"\usepackage[utf8]{inputenc}",
                r"\usepackage{amsmath}",
                r"\usepackage[margin=2cm]{geometry}",
                r"\begin{document}",
                *body,
                r"\end{document}",
                "",
            ]
        )
