"""LaTeX: handouts that compile with pdflatex, and Jupyter's math."""

from __future__ import annotations

from phongcalc.printers.base import Printer
from phongcalc.printers.homework import HomeworkLatex


class LatexPrinter(Printer, HomeworkLatex):
    """The latex printer: one ``_print_<Record>`` method per record it prints."""

    format = "latex"
