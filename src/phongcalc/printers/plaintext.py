"""rich's text layout without rich's console, where the two give the same characters.

``phongcalc list`` prints its listing through rich
(:class:`phongcalc.printers.text.ListingView`): a
table where the terminal is wide enough, else a block per problem with its lines folded to
the width. Importing ``rich.console`` and ``rich.table`` and laying the listing out costs
``list`` about a quarter of its run. Where rich would print no styles (the output is not a
terminal, and no ``FORCE_COLOR`` or ``TTY_COMPATIBLE`` asks for them) and would choose the
block layout, the output is plain text that rich's own word wrapping decides:
:func:`listing_plain` makes that text with the word folding of
:mod:`phongcalc.printers.plainlayout` (rich's rule for ``overflow="fold"``, ``rich.cells``: a
hundredth of the import). Anything else (a terminal, the table, a cell with a line break or a
tab, Windows, Jupyter) returns ``None``, and rich prints it.
``tests/test_plaintext.py`` holds the two to the same characters.
"""

from __future__ import annotations

from phongcalc.printers.plainlayout import break_offsets, console_width, folded  # noqa: F401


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
