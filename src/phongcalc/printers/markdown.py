"""Markdown: handouts and Jupyter's rich display."""

from __future__ import annotations

from phongcalc.printers.base import Printer
from phongcalc.printers.homework import HomeworkMarkdown
from phongcalc.printers.tables import TablesMarkdown


class MarkdownPrinter(Printer, HomeworkMarkdown, TablesMarkdown):
    """The markdown printer: one ``_print_<Record>`` method per record it prints."""

    format = "markdown"
