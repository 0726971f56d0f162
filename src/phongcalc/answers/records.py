"""Compatibility names for modules not yet moved (delete when none imports it).

A sweep's answer is :mod:`phongcalc.answers.sweep`, a sphere's :mod:`phongcalc.answers.sphere`;
their printing is the printers'. These names serve cli/render.py and homework/generate.py
until their branches import the new modules.
"""

from __future__ import annotations

from phongcalc.answers.sphere import SphereAnswer, analytic_extremes, solve_sphere
from phongcalc.answers.sweep import SweepAnswer, solve_sweep
from phongcalc.api import solve_extension

__all__ = [
    "SphereAnswer", "SweepAnswer", "analytic_extremes", "solve_extension", "solve_sphere",
    "solve_sweep",
]
