"""LaTeX: handouts that compile with pdflatex, and Jupyter's math."""

from __future__ import annotations

from phongcalc.printers.base import Printer


class LatexPrinter(Printer):
    """The latex printer: one ``_print_<Record>`` method per record it prints."""

    format = "latex"
