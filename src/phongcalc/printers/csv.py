"""CSV: tables of numbers (sweeps, class reports), one header row."""

from __future__ import annotations

from phongcalc.printers.base import Printer
from phongcalc.printers.homework import HomeworkCsv


class CsvPrinter(Printer, HomeworkCsv):
    """The csv printer: one ``_print_<Record>`` method per record it prints."""

    format = "csv"
