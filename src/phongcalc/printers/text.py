"""Terminal text: rich renderables for a terminal, plain characters for a pipe."""

from __future__ import annotations

from phongcalc.printers.base import Printer
from phongcalc.printers.homework import HomeworkText


class TextPrinter(Printer, HomeworkText):
    """The text printer: one ``_print_<Record>`` method per record it prints."""

    format = "text"
