"""Compatibility names for modules not yet on the printer layer (delete when none imports it).

The printers are :mod:`phongcalc.printers.text`, ``markdown``, ``latex``, ``json`` and ``csv``,
chosen by :func:`phongcalc.printers.base.printer_for`; the numbers are
:mod:`phongcalc.printers.numbers`. These wrappers keep the old per-format functions for the
modules other branches are converting (homework/check.py, homework/generate.py,
explore/model.py) and their tests; new code calls the printers.
"""

from __future__ import annotations

from phongcalc.answers.outcomes import Failure, Outcomes
from phongcalc.printers.base import printer_for
from phongcalc.printers.latex import latex_text
from phongcalc.printers.shown import relation, shown
from phongcalc.printers.text import ListingView

__all__ = [
    "RENDERERS", "Failure", "ListingView", "json_object", "latex_text", "plain_text",
    "relation", "render_json", "render_latex", "render_markdown", "render_text", "shown",
]


def render_text(outcomes):
    return printer_for("text", terminal=True).doprint(Outcomes(tuple(outcomes)))


def plain_text(outcomes, width: int = 100) -> str:
    return printer_for("text", width=width).doprint(Outcomes(tuple(outcomes)))


def render_markdown(outcomes, figures: dict | None = None) -> str:
    return printer_for("markdown", figures=figures).doprint(Outcomes(tuple(outcomes)))


def render_latex(outcomes, figures: dict | None = None) -> str:
    return printer_for("latex", figures=figures).doprint(Outcomes(tuple(outcomes)))


def render_json(outcomes) -> str:
    return printer_for("json").doprint(Outcomes(tuple(outcomes)))


def json_object(outcome) -> dict:
    return printer_for("json").object(outcome)


RENDERERS = {
    "text": render_text,
    "markdown": render_markdown,
    "latex": render_latex,
    "json": render_json,
}
