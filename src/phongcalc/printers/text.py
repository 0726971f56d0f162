"""Terminal text: rich renderables for a terminal, plain characters for a pipe or a file.

``TextPrinter(terminal=True).doprint(record)`` gives a rich renderable (the command line
prints it on a console that knows the terminal); ``TextPrinter().doprint(record)`` the same
characters as plain text, ``width`` columns wide (100 unless told: ``print()``, ``-o FILE``).
rich is imported only when a record is printed.
"""

from __future__ import annotations

from itertools import chain, count

from phongcalc.printers.base import Printer
from phongcalc.printers.escape import terminal
from phongcalc.printers.formulas import written
from phongcalc.printers.homework import HomeworkText
from phongcalc.printers.numbers import (
    approx,
    count_text,
    eight_bit,
    floats_text,
    g4,
    general,
    hex_colour,
    padded,
    step_number,
    swatch_rgb,
    triple_equals,
    triple_text,
)
from phongcalc.printers.pictures import PicturesText
from phongcalc.printers.pipeline import PipelineText
from phongcalc.printers.sheets import SheetsText
from phongcalc.printers.shown import relation
from phongcalc.printers.tables import TablesText

INDENT = 4  # a step's lines hang under its title
LONGEST = 3  # lines of the width a listed title or source may take
LISTING_HEAD = ("file", "title", "source", "expected I", "phongcalc I (float64)")


def lecture_pointer(listing) -> str | None:
    """The page that tells the lecture's questions, for a listing that holds them (a problem
    whose source is the lecture): a page of phongcalc's documentation, not a local path."""
    if any((row.source or "").startswith("lecture") for row in listing.rows):
        return ("The lecture's questions, how phongcalc reads them and the commands that solve "
                "them: docs/lecture.md in phongcalc's documentation.")
    return None


class Hanging:
    """Lines that wrap under their own first character, ``indent`` columns in."""

    def __init__(self, lines, indent: int = INDENT):
        self.lines, self.indent = lines, indent

    def __rich_console__(self, console, options):
        from rich.segment import Segment
        from rich.text import Text

        width = max(20, options.max_width - self.indent)
        for line in self.lines:
            for part in line.wrap(console, width):
                part.rstrip()
                out = Text(" " * self.indent)
                out.append_text(part)
                if out.cell_len <= options.max_width:
                    # A line that fits goes out as its segments, as the Text would, without
                    # being wrapped again (the explorer redraws this on every key).
                    yield from out.render(console)
                    yield Segment.line()
                else:  # too narrow even for 20 columns: the console folds it
                    yield out


def hanging(*lines, indent: int = INDENT) -> Hanging:
    return Hanging(lines, indent)


def listing_cells(row, width: int = 100) -> tuple[str, ...]:
    """file, title, source, expected I, phongcalc's I: the listing's columns as text; a title
    or source longer than :data:`LONGEST` lines of the ``width`` (80 at least) is cut
    (``solve`` shows it whole), so a listing stays a listing whatever a file holds."""
    if row.error is not None:
        return (row.file, "(error: below)", "", "", "")
    want = floats_text(row.expected, 6) if row.expected else "—"
    got = approx(row.I) if row.I is not None else f"{row.kind}: see phongcalc solve"
    cells = LONGEST * max(width, 80)
    return (row.file, shortened(row.title, cells), shortened(row.source, cells), want, got)


def shortened(text: str, width: int) -> str:
    """``text`` cut to ``width`` cells, an ellipsis marking the cut.

    >>> shortened("Colour of point P", 10)
    'Colour of…'
    """
    from rich.cells import cell_len, set_cell_size

    if len(text) <= width and cell_len(text) <= width:
        return text
    return set_cell_size(text[: width * 2], max(width - 1, 1)).rstrip() + "…"


class ListingView:
    """The listing for a terminal: a table where its five columns fit (the file column is never
    cut: its names are typed), else a block per problem, one line per column; nothing dropped.
    A rich renderable that picks its layout from the width it is given."""

    def __init__(self, listing):
        self.listing = listing

    def __rich_console__(self, console, options):
        from rich.table import Column, Table
        from rich.text import Text

        listing = self.listing
        if listing.bundled:
            head = (
                "The lecture's problems, shipped with phongcalc (solve one by name: phongcalc "
                "solve q08-point-p):"
            )
            yield Text(terminal(head), overflow="fold")
        name_width = max([len(r.file) for r in listing.rows] + [4])
        rows = []
        for row in listing.rows:
            cells = [  # as plain text, never as markup
                Text(terminal(c), overflow="fold") for c in listing_cells(row, options.max_width)
            ]
            if row.error is not None:
                cells[1].stylize("red")
            rows.append(cells)
        if options.max_width >= name_width + 4 * 12 + 16:  # room for every column
            table = Table(
                Column("file", no_wrap=True, min_width=name_width),
                *(Column(h, overflow="fold") for h in LISTING_HEAD[1:]),
            )
            for cells in rows:
                table.add_row(*cells)
            yield table
            yield from self.pointer()
            return
        for name, *rest in rows:  # narrow: the name on its own line, folded if need be, not cut
            name.stylize("bold")
            yield name
            for head, cell in zip(LISTING_HEAD[1:], rest, strict=True):
                if cell.plain:
                    yield Text(f"  {head}: ", overflow="fold") + cell
        yield from self.pointer()

    def pointer(self):
        from rich.text import Text

        pointer = lecture_pointer(self.listing)
        if pointer is not None:
            yield Text(pointer, overflow="fold")


def plain(renderable, width: int = 100) -> str:
    """What a console without colour prints of ``renderable``, ``width`` columns wide."""
    from io import StringIO

    from rich.console import Console

    buffer = StringIO()
    Console(
        file=buffer, width=width, color_system=None, highlight=False, force_jupyter=False
    ).print(renderable)
    return buffer.getvalue()


def check_lines(checks: dict, expected: dict) -> list:
    """A picture's [expected] checks, one line each."""
    from rich.text import Text

    out = []
    for key, ok in checks.items():
        mark, style = ("✓ matches", "green") if ok else ("✗ differs from", "bold red")
        out.append(Text(f"{mark} the expected {key} = {triple_text(expected[key])}", style=style))
    return out


def picture_head(p, precision: str) -> list:
    """Title, meta line and reading of a sweep's or a sphere's answer."""
    from rich.text import Text

    parts = [Text(terminal(p.title), style="bold underline")]
    meta = [p.path] + ([p.source] if p.source else [])
    meta += [f"model: {p.model}", f"precision: {precision} (the batch path)"]
    parts.append(Text(terminal("  ·  ".join(meta)), style="dim"))
    if p.reading:
        parts.append(Text(f"Reading: {terminal(p.reading)}", style="italic"))
    return parts


def pixel_text(model: str, px) -> str:
    """Where a sphere's pixel is and its dot products: ``pixel (row 31, col 173), N̂·L̂ = …``."""
    spec = "R̂·V̂" if model == "phong" else "N̂·Ĥ"

    def dots(values):
        return ", ".join("dropped" if v is None else g4(v) for v in values) or "no light"

    tied = getattr(px, "ties", 1)
    among = f" (the most central of {count_text(tied)} that tie)" if tied > 1 else ""
    return (
        f"pixel (row {px.row}, col {px.col}){among}, N̂·L̂ = {dots(px.N_dot_L)}, "
        f"{spec} = {dots(px.R_dot_V)}"
    )


# A derivation's text as parts, for rich (:func:`rich_part`) and for plain text without rich
# (:func:`phongcalc.printers.plainlayout.parts_plain`): a line is its pieces and their styles in
# one tuple ``(text, style, text, style, …)``, the first style the line's own and each later one
# a span (None: unstyled); a part ``(indent, lines)`` (its first item a number) is lines that
# hang. The words are written once, here, for both. Tuples, as few as a step needs: a
# derivation of 10,000 lights makes 70,000 steps' parts.
def rich_line(line):
    """A line's pieces as a :class:`rich.text.Text`."""
    from rich.text import Text

    text = Text(line[0], style=line[1] or "")
    for k in range(2, len(line), 2):
        text.append(line[k], style=line[k + 1])
    return text


def rich_part(part):
    """A part as a rich renderable: a Text, or a :class:`Hanging` of Texts."""
    if part[0].__class__ is int:
        indent, lines = part
        return Hanging(tuple(map(rich_line, lines)), indent)
    return rich_line(part)


def failure_line(failure) -> tuple:
    return (terminal(failure.error), "bold red")


def outcome_parts(each):
    """The parts of several outcomes, an empty line between two."""
    for k, parts in enumerate(each):
        if k:
            yield ("", None)
        yield from parts


def derivation_parts(out):
    """Title, meta line, reading, plan, warnings, notes, the steps and the answer, one part at
    a time (a derivation of 10,000 lights holds none of them for long): the steps' parts are
    chained (:func:`step_parts` of each in turn), the answer's made after them."""
    steps = chain.from_iterable(map(step_parts, count(1), out.steps))
    return chain(head_parts(out), steps, chain.from_iterable(map(answer_parts, (out,))))


def head_parts(out):
    """Title, meta line, reading, plan, warnings and notes."""
    yield (terminal(out.title), "bold underline")
    meta = [out.file, f"model: {out.model}", f"precision: {out.precision}"]
    if out.source:
        meta.insert(1, out.source)
    yield (terminal("  ·  ".join(meta)), "dim")
    if out.reading:
        yield (f"Reading: {terminal(out.reading)}", "italic")
    for sentence in out.plan:
        yield (sentence, "cyan")
    for message in out.warnings:
        yield (f"Warning: {terminal(message)}", "yellow")
    for note in out.notes:
        yield (f"Digits: {note}", "dim")


NUMBERED: list[str] = []  # step_number(k) + " " at k: the same at every derivation, made once
NUMBERED_KEPT = 100_000  # numbers kept (a longer derivation numbers its further steps anew)
NUMBERED_MORE = 4096  # numbers made at once, beyond the one asked for


def numbered(number: int) -> str:
    """:func:`step_number` and a space, kept for the numbers up to ``number`` (to
    :data:`NUMBERED_KEPT`)."""
    if len(NUMBERED) <= number < NUMBERED_KEPT:
        more = range(len(NUMBERED), min(number + NUMBERED_MORE, NUMBERED_KEPT))
        NUMBERED.extend([step_number(k) + " " for k in more])
    return step_number(number) + " "


def step_parts(number: int, step) -> tuple:
    """A step's title, then its formula, the numbers put in and its value, hanging."""
    try:
        head = NUMBERED[number] + step.title
    except IndexError:
        head = numbered(number) + step.title
    if step.skipped is not None:
        return ((0, ((head, "bold", f": skipped, since {step.skipped}.", "dim"),)),)
    formula_, filled = written(step)
    line = (formula_ + " = " + filled + " " if filled else formula_ + " ", None,
            relation(step.value), "bold green")
    if step.notes:
        return (head, "bold"), (INDENT, (line, *((f"→ {note}", "yellow") for note in step.notes)))
    return (head, "bold"), (INDENT, (line,))


def answer_parts(out) -> list:
    """The colour on screen (a swatch, its value, its hex code) and the checks."""
    final = out.value("I")
    r, g, b = swatch_rgb(final)
    swatch = ("Colour on screen: ", None, "      ", f"on rgb({r},{g},{b})",
              f"  I {relation(final)}  (#{hex_colour((r, g, b))})", "bold")
    lines = [("", None), swatch]
    for key, ok in out.checks.items():
        want = "[" + ", ".join(general(x) for x in out.expected[key]) + "]"
        mark, style = ("✓ matches", "green") if ok else ("✗ differs from", "bold red")
        lines.append((f"{mark} the expected {key} = {want}", style))
    return lines


class TextPrinter(Printer, HomeworkText, TablesText, SheetsText, PipelineText, PicturesText):
    """The text printer: one ``_print_<Record>`` method per record it prints.

    Settings: ``terminal=True`` for a rich renderable, else plain text ``width`` columns wide.
    """

    format = "text"

    def doprint(self, record):
        """The record as a rich renderable (``terminal=True``) or as plain text (a derivation
        laid out without rich where it can be: :func:`phongcalc.printers.plainlayout.parts_plain`,
        the same characters)."""
        if not self.settings.get("terminal") and self.parts(record) is not None:
            from phongcalc.printers.plainlayout import parts_plain

            text = parts_plain(lambda: self.parts(record), self.settings.get("width", 100))
            if text is not None:
                return text
        renderable = self.renderable(record)
        if isinstance(renderable, str | list):  # text already, or parts the command prints
            return renderable  # in order (homework and tables: :func:`phongcalc.cli.base.show`)
        if self.settings.get("terminal"):
            return renderable
        return plain(renderable, self.settings.get("width", 100))

    def parts(self, record):
        """The record's lines, as an iterator of parts (:func:`rich_part`), where its text is
        made of lines only (a derivation, a failure, outcomes of those); else ``None``."""
        name = next((cls.__name__ for cls in type(record).__mro__  # the method doprint calls
                     if getattr(self, f"_print_{cls.__name__}", None) is not None), None)
        if name == "Derivation":
            return derivation_parts(record)
        if name == "Failure":
            return iter([failure_line(record)])
        if name != "Outcomes" or any(self.parts(out) is None for out in record):
            return None
        return outcome_parts(self.parts(out) for out in record)

    def renderable(self, record):
        """The record as a rich renderable, whatever the settings."""
        return Printer.doprint(self, record)

    def _print_Outcomes(self, outcomes):
        from rich.console import Group
        from rich.text import Text

        parts = []
        for k, out in enumerate(outcomes):
            if k:
                parts.append(Text(""))
            parts.append(self.renderable(out))
        return Group(*parts)

    def _print_Failure(self, failure):
        return rich_part(failure_line(failure))

    def _print_Derivation(self, out):
        from rich.console import Group

        return Group(*map(rich_part, derivation_parts(out)))

    def step(self, number: int, step) -> list:
        """A step's title, then its formula, the numbers put in and its value, hanging."""
        return [rich_part(part) for part in step_parts(number, step)]

    def answer(self, out) -> list:
        """The colour on screen (a swatch, its value, its hex code) and the checks."""
        return [rich_part(part) for part in answer_parts(out)]

    def _print_SweepAnswer(self, answer):
        from rich.console import Group
        from rich.text import Text

        from phongcalc.pictures.plot import chart_sweep

        p, run = answer.problem, answer.run
        parts = picture_head(p, run.precision)
        sweep = p.sweep
        parts.append(
            Text(
                f"The point moves from {triple_text(sweep.start)} to {triple_text(sweep.stop)} "
                f"in {sweep.steps} steps; N = {triple_text(p.N)} stays fixed.",
                style="cyan",
            )
        )
        parts.append(chart_sweep(run))
        axis = run.axis or "s"
        for point in answer.points:
            line = Text(f"  {padded(point.name, 24)}", style="bold")
            if point.until is not None:
                line.append(f"{axis} = {g4(point.x)} … {g4(point.until)}")
            else:
                line.append(f"{axis} = {g4(point.x)}")
            if point.value is not None and not point.text.startswith(("R̂", "N̂", "largest")):
                line.append(f", {g4(point.value)}")
            if point.text:
                line.append(f"  ({point.text})", style="dim")
            parts.append(line)
        parts.extend(check_lines(answer.checks, answer.expected))
        return Group(*parts)

    def _print_SphereAnswer(self, answer):
        from rich.console import Group
        from rich.text import Text

        from phongcalc.printers.handout import view

        p = answer.problem
        parts = picture_head(p, answer.precision)
        parts.append(
            Text(f"Rendered {answer.size}×{answer.size}, {view(p)}; row 0 is the top.",
                 style="cyan")
        )
        for name, px, analytic in answer.rows():
            r, g, b = (eight_bit(x) for x in px.I)
            line = Text(f"{padded(name.capitalize(), 10)} ", style="bold")
            line.append("    ", style=f"on rgb({r},{g},{b})")
            line.append(f" I {triple_equals(px.I_unclamped)}", style="bold")
            if px.I_unclamped != px.I:
                line.append(f" → {triple_text(px.I)}", style="bold")
            line.append(f"  at {pixel_text(p.model, px)}")
            parts.append(line)
            what = "ambient only" if name == "darkest" else "every term at its maximum"
            style = "green" if analytic.reached else "yellow"
            note = Text(f"{padded('', 11)}analytic ({what}): {triple_text(analytic.I_unclamped)}")
            if analytic.I_unclamped != analytic.I:
                note.append(f" → {triple_text(analytic.I)}")
            note.append(f"; {analytic.verdict}: {analytic.why}.", style=style)
            parts.append(note)
        parts.extend(check_lines(answer.checks, answer.expected))
        return Group(*parts)

    def _print_Listing(self, listing):
        return ListingView(listing)
