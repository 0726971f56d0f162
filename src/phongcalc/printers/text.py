"""Terminal text: rich renderables for a terminal, plain characters for a pipe."""

from __future__ import annotations

from phongcalc.printers.base import Printer
from phongcalc.printers.homework import HomeworkText
from phongcalc.printers.tables import TablesText


class TextPrinter(Printer, HomeworkText, TablesText):
    """The text printer: one ``_print_<Record>`` method per record it prints."""

    format = "text"
