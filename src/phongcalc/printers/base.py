"""The printer layer's base: a record in, its output in one format out, by dispatch on its type.

As sympy's :class:`~sympy.printing.printer.Printer`: ``printer.doprint(record)`` calls
``printer._print_<Class>(record)`` for the first class of the record's MRO that the printer has
a method for, so a new record gets every format by one method per printer, and no record
prints itself. A printer's methods for one family of records may live in a mixin beside the
family's other printers (``class TextPrinter(Printer, SweepText, HomeworkText)``).

Formats are chosen by name through :data:`PRINTERS` (``printer_for("json")``), never by an
if/elif chain; each format's module is imported on first use, so ``phongcalc --help`` loads
none of them.

>>> class Greeting:
...     pass
>>> class Shout(Printer):
...     format = "shout"
...     def _print_Greeting(self, record):
...         return "HELLO"
>>> Shout().doprint(Greeting())
'HELLO'
>>> Shout().doprint(3)
Traceback (most recent call last):
...
TypeError: the shout printer has no method for a int; add Shout._print_int
"""

from __future__ import annotations

from importlib import import_module

# format name → "module:class", imported on first use.
PRINTERS: dict[str, str] = {
    "text": "phongcalc.printers.text:TextPrinter",
    "markdown": "phongcalc.printers.markdown:MarkdownPrinter",
    "latex": "phongcalc.printers.latex:LatexPrinter",
    "json": "phongcalc.printers.json:JsonPrinter",
    "csv": "phongcalc.printers.csv:CsvPrinter",
}


class Printer:
    """Turn records into one format's output; subclasses add ``_print_<RecordClass>`` methods."""

    format = ""

    def __init__(self, **settings):
        self.settings = settings

    def doprint(self, record):
        """The output of ``record`` in this printer's format."""
        for cls in type(record).__mro__:
            method = getattr(self, f"_print_{cls.__name__}", None)
            if method is not None:
                return method(record)
        name = type(record).__name__
        raise TypeError(
            f"the {self.format} printer has no method for a {name}; "
            f"add {type(self).__name__}._print_{name}"
        )


def printer_for(format: str, **settings) -> Printer:
    """The printer registered for ``format`` (a name of :data:`PRINTERS`)."""
    module, _, cls = PRINTERS[format].partition(":")
    return getattr(import_module(module), cls)(**settings)


class Printable:
    """What every answer of :func:`phongcalc.solve` shares: it shows itself through the
    printers, never by a method of its own (Jupyter's Markdown and LaTeX, ``print()``'s
    text at 100 columns)."""

    def _repr_markdown_(self) -> str:
        return printer_for("markdown").doprint(self)

    def _repr_latex_(self) -> str:
        return printer_for("latex", fragment=True).doprint(self)

    def __str__(self) -> str:
        return printer_for("text").doprint(self)
