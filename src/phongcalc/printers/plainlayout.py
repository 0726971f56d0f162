"""rich's word wrapping without rich's console, where the two give the same characters.

rich folds a ``Text`` (``overflow="fold"``) by :func:`break_offsets` (its rule, written here:
no private API of rich), ``rich.cells`` and the steps of ``rich.text.Text.wrap``
(:func:`folded`); :func:`console_width` is the width ``Console()`` gives standard output where
it would print no styles. ``list`` (:func:`phongcalc.printers.plaintext.listing_plain`) and the
text derivation (:func:`parts_plain`) are laid out with them where the output is plain.

``solve``'s text derivation into a pipe or a file (and ``-o FILE``, ``print()``) comes from the
parts that :mod:`phongcalc.printers.text` makes for rich too, and is laid out fast: a text of
characters one cell wide folds by counting them (:func:`hanging_lines`, :func:`counted_lines`),
any other by rich's rule cell by cell (:func:`folded`); a line break, a tab or a control
character is left to rich (``None``). ``tests/test_plaintext.py`` holds it to rich's
characters.
"""

from __future__ import annotations

import os
import re
import sys

WHITESPACE_END = re.compile(r"\s+$")  # rich.text's _re_whitespace
WORD = re.compile(r"\s*\S+\s*")  # a word with the whitespace around it, as rich cuts words
CONTROL = re.compile("[\x00-\x1f\x7f-\x9f]")


def break_offsets(text: str, width: int) -> list[int]:
    """Where a line of ``text`` breaks to fit ``width`` cells, words longer than a line folded
    across lines: a word goes on the current line if it fits there without its trailing
    spaces, else it starts the next; a word wider than a line is chopped into lines of
    ``width`` cells (:func:`rich.cells.chop_cells`).

    >>> break_offsets("12345 abcdefghij 12", 8)
    [6, 14]
    """
    from rich.cells import cell_len, chop_cells

    breaks: list[int] = []
    offset = 0  # cells used on the current line
    for match in WORD.finditer(text):
        start, word = match.start(), match.group(0)
        length = cell_len(word.rstrip())
        if width - offset >= length:  # the word fits on this line
            offset += cell_len(word)
        elif length > width:  # wider than any line: folded, its pieces each a line
            pieces = chop_cells(word, width)
            for k, piece in enumerate(pieces):
                if start:
                    breaks.append(start)
                if k == len(pieces) - 1:
                    offset = cell_len(piece)
                else:
                    start += len(piece)
        elif offset and start:  # fits on the next line
            breaks.append(start)
            offset = cell_len(word)
    return breaks


def console_width() -> int | None:
    """The width ``rich.console.Console()`` would give standard output, where it would print
    no styles there; ``None`` where it might print styles or its width is rich's to decide."""
    environ = os.environ
    if sys.platform == "win32" or "IPython" in sys.modules or "idlelib" in sys.modules:
        return None  # rich's legacy Windows console, Jupyter and IDLE rules
    if "FORCE_COLOR" in environ or "TTY_COMPATIBLE" in environ:
        return None
    isatty = getattr(sys.stdout, "isatty", None)
    try:
        if isatty is None or isatty():
            return None
    except ValueError:  # a closed stream: rich's to report
        return None
    columns = environ.get("COLUMNS")
    if columns is not None and columns.isdigit():
        width = int(columns)
    else:  # Console.size: the first standard stream that is a terminal, else 80
        width = None
        for fd in (0, 1, 2):
            try:
                width = os.get_terminal_size(fd)[0]
            except (AttributeError, ValueError, OSError):
                continue
            break
        width = width or 80
    return width if width >= 1 else None


def folded(text: str, width: int) -> list[str] | None:
    """The lines of ``rich.text.Text(text, overflow="fold")`` printed ``width`` cells wide
    (``Text.wrap``: :func:`break_offsets`, then ``rstrip_end`` and ``truncate`` of each line);
    ``None`` for a text with a line break, a tab or another control character (rich splits,
    expands or drops those)."""
    if CONTROL.search(text) is not None:
        return None
    from rich.cells import cell_len, set_cell_size

    offsets = break_offsets(text, width)
    bounds = [0, *offsets, len(text)]
    lines = []
    for start, end in zip(bounds, bounds[1:], strict=False):
        line = text[start:end]
        if len(line) > width:  # rstrip_end: whitespace beyond the width goes
            match = WHITESPACE_END.search(line)
            if match is not None:
                line = line[: len(line) - min(len(match.group(0)), len(line) - width)]
        if cell_len(line) > width:  # truncate(overflow="fold")
            line = set_cell_size(line, width)
        lines.append(line)
    return lines


# A derivation's text without rich ------------------------------------------------------------
# ``solve`` prints a derivation of 10,000 lights as 270,000 lines (16 MB); rich's wrapping (a
# cell_len per word, Text.divide, Segments) took 2.6 ms a light, 30 s in all. Its text is of
# characters one cell wide, where rich's rule is a count of characters: a line takes the words
# whose last character falls within the width (:func:`counted_lines`: a regular expression over
# the line, not a loop over words). Any other text takes the rule cell by cell (:func:`folded`).
MARK = "\u0302"  # the combining circumflex of N̂, L̂, R̂, V̂: no cell of its own
SPACE_MARK = " " + MARK  # one that follows a space: rich counts it apart
SYMBOLS = "·⟨⟩‖∥√∛⊙−→↦≈≤≥≠±×÷…—–°§µΣθπλγδ′ⁿ²³⁶⁷⁻¹ᵀᵢ₀₁₂₃ₓ✓✗⌊⌋‘’“”•ĤŝûéèàüöäçñØ"
_counted: set[str] = set()  # characters found one cell wide, not whitespace (beside ASCII)
_known: list = []  # the pattern of a run of characters known to be counted


def one_cell(char: str) -> bool:
    """Whether rich gives ``char`` one cell on its own and no other rule (no whitespace, no
    joiner or variation selector)."""
    from rich.cells import get_character_cell_size

    return (get_character_cell_size(char) == 1 and not char.isspace()
            and char not in "\u200d\ufe0f")


def learn(chars: str) -> None:
    """Count ``chars`` that are one cell wide: the pattern of the known ones made again."""
    _counted.update(c for c in chars if c > "~" and one_cell(c))
    known = "".join(re.escape(c) for c in sorted(_counted))
    _known[:] = [re.compile(f"[ -~\n{MARK}{known}]*")]


def counted(text: str) -> bool:
    """Whether the lines of ``text`` fold by counting their characters: each one cell wide in
    rich's table (a combining circumflex none: :func:`hanging_lines`), the space the only
    whitespace; line breaks part lines."""
    if not _known:
        learn(SYMBOLS)
    start = 0
    while (end := _known[0].match(text, start).end()) < len(text):
        if len(_counted) > 600 or not one_cell(text[end]):
            return False  # a wide or zero-width character (or too many kinds): cell by cell
        learn(text[end])
        start = end
    return True


def counted_line(text: str) -> bool:
    """:func:`counted`, for one line."""
    return "\n" not in text and counted(text)


def wrapped(text: str, width: int, keep: bool = False) -> list[str] | None:
    """The lines of a counted text (:func:`counted`) ``width`` cells wide by rich's rule: a
    line takes the words whose last character falls within the width, so it ends at the last
    space there (``str.rfind``, not a loop over words), and the next starts at the word after
    it (the text's leading spaces are its first word's). Each line is stripped at its end, as a
    Hanging prints it, or with ``keep`` has the spaces after its words (the last line the
    text's own: Text.rstrip_end and truncate not yet done, :func:`cut`). ``None`` where a word
    is wider than the line or a circumflex stands apart."""
    last = text.rfind(MARK)
    window = width  # the first line's characters
    if last >= 0:
        if text[0] == MARK or SPACE_MARK in text:
            return None  # a circumflex that starts the text or follows a space: rich's rule
        marks = text.count(MARK)  # all of them within the first line: that many more
        window = width + marks if last < width + marks else marked_window(text, 0, width)
    size = len(text) if text[-1:] != " " else len(text.rstrip(" "))  # the words' end
    if size <= window:
        return [text if keep else text[:size]]
    begin = 0 if text[0] != " " else len(text) - len(text.lstrip(" "))  # where a break may be
    lines: list[str] = []
    line = 0  # where the line starts
    while True:
        space = text.rfind(" ", begin, line + window + 1)
        if space < 0:
            return None  # a word wider than the line: folded cell by cell
        begin = space + 1
        if text[begin] == " ":  # a run of spaces: the next line starts at the next word
            begin = size - len(text[begin:size].lstrip(" "))
        lines.append(text[line:begin] if keep else text[line:space].rstrip(" "))
        line = begin
        window = width if begin > last else marked_window(text, begin, width)
        if size - begin <= window:
            lines.append(text[begin:] if keep else text[begin:size])
            return lines


def marked_window(text: str, start: int, width: int) -> int:
    """How many characters from ``start`` make ``width`` cells, where circumflexes (no cell)
    are among them; a character's circumflexes stay with it."""
    end = start + width
    while True:
        after = start + width + text.count(MARK, start, end)
        while after < len(text) and text[after] == MARK:
            after += 1
        if after == end:
            return end - start
        end = after


def hanging_lines(text: str, width: int) -> list[str] | None:
    """The lines of a counted text as a Hanging prints them (each stripped at its end);
    ``None`` where :func:`wrapped` leaves it to rich's rule cell by cell."""
    return wrapped(text, width)


def counted_lines(text: str, width: int) -> list[str] | None:
    """rich's lines of a counted text ``width`` cells wide, each with the spaces after its
    words (:func:`wrapped` with ``keep``); ``None`` where it leaves the text to rich's rule cell
    by cell (:func:`folded`)."""
    if len(text) <= width or text.isspace():  # one line (no word: one line too)
        return [text]
    return wrapped(text, width, keep=True)


def cut(line: str, width: int) -> str:
    """Text.rstrip_end then truncate of a line: spaces beyond ``width`` characters go, then
    what is beyond ``width`` cells (a circumflex has none)."""
    if len(line) <= width:
        return line
    line = line[: max(len(line.rstrip(" ")), width)]
    marks = line.count(MARK)
    return line if len(line) - marks <= width else line[: width + marks]


def parts_plain(make_parts, width: int) -> str | None:
    """What ``Console(width=width, color_system=None).print(Group(*map(rich_part, parts)))``
    writes for the parts that ``make_parts()`` yields
    (:func:`phongcalc.printers.text.rich_part`): a line folded at the width, each line of a
    hanging part ``(indent, lines)`` folded at ``max(20, width - indent)``, stripped at its
    end and indented (where that is still wider than the width, folded again, as the console
    folds it). ``None`` where rich must lay a text out (a line break, a tab, a control
    character).

    First every text is taken as counted and the whole checked once (:func:`laid_out`); where
    that fails, each text is checked on its own, and one that is not counted (or has a word
    wider than its line) is folded cell by cell."""
    text = laid_out(make_parts(), width, None)
    if text is not None:
        return text
    return laid_out(make_parts(), width, counted_line)


def laid_out(parts, width: int, check) -> str | None:
    """The lines of :func:`parts_plain`, each text counted where ``check(text)`` says so.
    Without ``check``, every text is taken as counted, and the output is checked at the end:
    every character counted, no line break but those between lines; ``None`` if not."""
    out: list[str] = []
    append = out.append
    count = True
    breaks = 0  # line breaks within the items of ``out`` (a hanging line folded), to check
    indent = inner = pad = newline = fits = None  # a hanging part's: made again as it changes
    for part in parts:
        first = part[0]
        if first.__class__ is not int:  # a line: (text, style, …)
            text = first if len(part) == 2 else "".join(part[::2])
            if check is not None:
                count = check(text)
            if count and len(text) <= width:
                append(text)
                continue
            found = counted_lines(text, width) if count else None
            found = [cut(line, width) for line in found] if found else folded(text, width)
            if found is None:
                return None
            out += found
            continue
        if first != indent:  # the lines' width, the indent, its line break, whether it fits
            indent = first
            inner = max(20, width - indent)
            pad, newline, fits = " " * indent, "\n" + " " * indent, inner + indent <= width
        for line in part[1]:
            text = (line[0] + line[2] if len(line) == 4 else line[0] if len(line) == 2
                    else "".join(line[::2]))
            if check is not None:
                count = check(text)
            if count and fits:
                if len(text) <= inner:
                    append(pad + text.rstrip())
                    continue
                found = wrapped(text, inner)
                if found is not None:
                    append(pad + newline.join(found))
                    breaks += len(found) - 1
                    continue
            found = (counted_lines(text, inner) if count else None) or folded(text, inner)
            if found is None:
                return None
            found = [line.rstrip() for line in found]
            if not fits:  # too narrow even for 20 columns: the console folds the line
                found = narrowed([pad + line for line in found], width)
                if found is None:
                    return None
                out += found
            else:
                append(pad + newline.join(found))
                breaks += len(found) - 1
    lines = len(out) + breaks
    append("")
    whole = "\n".join(out)
    if check is None and (whole.count("\n") != lines or not counted(whole)):
        return None
    return whole


def narrowed(lines: list[str], width: int) -> list[str] | None:
    """Hanging lines wider than ``width``, folded as the console folds a Text it is given."""
    from rich.cells import cell_len

    out = []
    for line in lines:
        again = [line] if cell_len(line) <= width else folded(line, width)
        if again is None:
            return None
        out += again
    return out
