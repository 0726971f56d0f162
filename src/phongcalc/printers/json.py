"""JSON: the contract outside tools rely on (docs/json.md); values, never prose."""

from __future__ import annotations

from phongcalc.printers.base import Printer
from phongcalc.printers.homework import HomeworkJson


class JsonPrinter(Printer, HomeworkJson):
    """The json printer: one ``_print_<Record>`` method per record it prints."""

    format = "json"
