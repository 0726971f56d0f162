"""rich's text layout without rich's console, where the two give the same characters.

``phongcalc list`` prints its listing through rich
(:class:`phongcalc.printers.text.ListingView`): a
table where the terminal is wide enough, else a block per problem with its lines folded to
the width. Importing ``rich.console`` and ``rich.table`` and laying the listing out costs
``list`` about a quarter of its run. Where rich would print no styles (the output is not a
terminal, and no ``FORCE_COLOR`` or ``TTY_COMPATIBLE`` asks for them) and would choose the
block layout, the output is plain text that rich's own word wrapping decides:
:func:`listing_plain` makes that text with the word folding of :func:`break_offsets` (rich's
rule for ``overflow="fold"``, written here: no private API of rich), ``rich.cells`` (a
hundredth of the import) and the steps of ``rich.text.Text.wrap``. Anything else (a
terminal, the table, a cell with a line break or a tab, Windows, Jupyter) returns ``None``,
and rich prints it. ``tests/test_plaintext.py`` holds the two to the same characters.
"""

from __future__ import annotations

import os
import re
import sys

WHITESPACE_END = re.compile(r"\s+$")  # rich.text's _re_whitespace
WORD = re.compile(r"\s*\S+\s*")  # a word with the whitespace around it, as rich cuts words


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
    ``None`` for a text with a line break or a tab (rich splits and expands those)."""
    if "\n" in text or "\t" in text:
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


def listing_plain(listing) -> str | None:
    """What ``Console().print(ListingView(listing))`` writes to standard output, where that is
    plain text in the block layout (see the module's note); ``None`` where rich must print."""
    from phongcalc.printers.escape import terminal
    from phongcalc.printers.text import LISTING_HEAD, lecture_pointer, listing_cells

    width = console_width()
    if width is None:
        return None
    name_width = max([len(r.file) for r in listing.rows] + [4])
    if width >= name_width + 4 * 12 + 16:  # ListingView's test: the table, rich's to draw
        return None
    texts = []
    if listing.bundled:
        texts.append(terminal(
            "The lecture's problems, shipped with phongcalc (solve one by name: phongcalc solve "
            "q08-point-p):"
        ))
    for row in listing.rows:
        name, *rest = (terminal(c) for c in listing_cells(row, width))
        texts.append(name)
        texts += [f"  {head}: {cell}" for head, cell in zip(LISTING_HEAD[1:], rest, strict=True)
                  if cell]
    pointer = lecture_pointer(listing)
    if pointer is not None:
        texts.append(pointer)
    out = []
    for text in texts:
        lines = folded(text, width)
        if lines is None:
            return None
        out += lines
    return "".join(line + "\n" for line in out)
