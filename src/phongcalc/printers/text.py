"""Terminal text: rich renderables for a terminal, plain characters for a pipe."""

from __future__ import annotations

from phongcalc.printers.base import Printer


class TextPrinter(Printer):
    """The text printer: one ``_print_<Record>`` method per record it prints."""

    format = "text"
