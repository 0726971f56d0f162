"""JSON: the contract outside tools rely on (docs/json.md); values, never prose."""

from __future__ import annotations

from phongcalc.printers.base import Printer
from phongcalc.printers.homework import HomeworkJson
from phongcalc.printers.tables import TablesJson


class JsonPrinter(Printer, HomeworkJson, TablesJson):
    """The json printer: one ``_print_<Record>`` method per record it prints."""

    format = "json"
