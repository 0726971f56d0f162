"""The printers of a graded class (``check --answers``) and of one student's report as data.

Functions the format printers' methods call (:mod:`phongcalc.printers.homework`): the class's
table for the terminal (fitted to its width, a block per student where no table fits), the
summary in words, the JSON and CSV reports. Every number comes from
:mod:`phongcalc.printers.numbers`.
"""

from __future__ import annotations

from phongcalc.printers.escape import terminal
from phongcalc.printers.numbers import numbers_text, significant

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
    unchecked = [m["line"] for m in s.get("not_checked", [])]
    out = [f"{s['right']} of {s['students']} right"
           + (f" ({len(unchecked)} not checked)." if unchecked else ".")]
    if s["mistakes"]:
        out.append("Mistakes: " + ", ".join(f"{n} ×{c}" for n, c in s["mistakes"].items()) + ".")
    if s["unexplained"]:
        n = s["unexplained"]
        out.append(f"{n} wrong answer{'s match' if n != 1 else ' matches'} no catalogued "
                   "mistake.")
    if unchecked:
        n = len(unchecked)
        their = "their" if n != 1 else "its"
        out.append(f"{n} row{'s' if n != 1 else ''} not checked (none of {their} values can be "
                   f"checked for this answer; each row says why): "
                   f"line{'s' if n != 1 else ''} {lines_text(unchecked)}.")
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


def partial_text(m) -> str:
    """A mistake that gives some of the student's numbers, and where the slip then is."""
    n, total = len(m.explains), len(m.explains) + len(m.misses)
    return (
        f"{m.name} gives your {', '.join(m.explains)} ({n} of your {total} numbers), not your "
        f"{', '.join(m.misses)}: {m.explanation} After it, look for a slip in "
        f"{m.misses[0]}."
    )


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
                final = e.report.answer  # the last step checked
                first = e.report.first_wrong
                ids = [m.name for m in e.report.mistakes]
                longest = max([longest, *map(len, ids)])
                if first is not None:
                    word = max([word, *map(len, first.given.label.split())])
                names = ", ".join(ids)
                if not e.report.ok and not names and e.report.partial:  # then a slip
                    partial = e.report.partial
                    longest = max([longest, *(len(m.name) for m in partial)])
                    names = ", ".join(
                        f"{m.name} ({len(m.explains)} of {len(m.explains) + len(m.misses)})"
                        for m in partial
                    )
                elif not e.report.checked:  # neither right nor wrong: say why, in the row
                    names = f"not checked: {e.report.not_checked}"
                elif not e.report.ok and not names:
                    names = "none matched"
                shown = memo[id(e.report)] = (
                    [final.given.text, numbers_text(final.right)],
                    e.report.ok if e.report.checked else None,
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
            "right": report.ok if report.checked else None,  # None: nothing could be checked
            **({"not_checked": report.not_checked} if not report.checked else {}),
            "answers": [
                {
                    "key": v.given.key,
                    "light": v.given.light,
                    "given": list(v.given.value),
                    "right_value": None if v.right is None else list(v.right),
                    "ok": v.ok if v.right is not None else None,
                    "tolerance": v.given.tolerance,
                    **({"not_checked": v.why_missing} if v.right is None else {}),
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
        if g.vertex is not None:
            parts.append(f'"vertex": {g.vertex}, ')
        parts.append(body)
        sep = ",\n    "
    parts.append(f'\n  ],\n  "summary": {json.dumps(summary_, indent=2)}\n}}\n')
    return "".join(parts)


REPORT_COLUMNS = ["id", "line", "right", "answer", "right_value", "first_wrong_step", "mistakes",
                  "variant", "verdict", "explanation", "first_wrong_answer",
                  "first_wrong_right_value", "tolerance", "vertex"]  # the first seven as first
# written; vertex: a Gouraud triangle's the row's steps were checked at


def explanation_text(report) -> str:
    """What explains a wrong answer, in words: each matching mistake, else the mistakes giving
    most of the numbers, else the slip."""
    if report.ok:
        return ""
    if not report.checked:
        return f"Not checked: {report.not_checked}."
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
            final = g.report.answer
            first = g.report.first_wrong
            verdict = ("right" if g.report.ok else "wrong" if g.report.checked
                       else "not checked")
            tail = memo[id(g.report)] = [
                {"right": "yes", "wrong": "no"}.get(verdict, verdict),
                final.given.text,
                numbers_text(final.right),
                "" if first is None else first.given.key,
                ";".join(m.name for m in g.report.mistakes),
                verdict,
                explanation_text(g.report),
                "" if first is None else first.given.text,
                "" if first is None else numbers_text(first.right),
                significant(final.given.tolerance, 3),
            ]
        writer.writerow([g.row.id, g.row.line, *tail[:5], g.variant or "", *tail[5:],
                         "" if g.vertex is None else g.vertex])
    for u in errors:
        kind = "malformed" if u.kind == "unreadable" else u.kind
        verdict = "unreadable" if u.kind in ("unreadable", "header") else u.kind
        writer.writerow([u.id, u.line, kind, "", "", "", u.message, "", verdict, u.message,
                         "", "", "", ""])
    return out.getvalue()
