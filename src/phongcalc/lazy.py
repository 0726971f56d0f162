"""A module imported on first use, so that importing phongcalc's modules stays cheap.

``np = lazy_module("numpy", globals(), "np")`` at the top of a module lets its functions write
``np.array(...)`` as usual; numpy is imported the first time one of them runs, and from then on
the name ``np`` in that module is numpy itself (no indirection in hot loops). The exact path
(sympy) and the float64 point (:mod:`phongcalc.model.arith.float`) never touch numpy, so they
never
pay its import (about the cost of ``import typer, rich``).
"""

from __future__ import annotations

import importlib


class LazyModule:
    """A stand-in for module ``name`` bound to ``namespace[alias]``, replaced on first use."""

    __slots__ = ("_name", "_namespace", "_alias")

    def __init__(self, name: str, namespace: dict, alias: str):
        self._name, self._namespace, self._alias = name, namespace, alias

    def __getattr__(self, attr: str):
        module = importlib.import_module(self._name)
        self._namespace[self._alias] = module
        return getattr(module, attr)

    def __repr__(self) -> str:
        return f"<lazy module {self._name!r}>"


def lazy_module(name: str, namespace: dict, alias: str) -> LazyModule:
    """Bind ``namespace[alias]`` to a stand-in that imports ``name`` when first used.

    >>> ns = {}
    >>> ns["m"] = lazy_module("colorsys", ns, "m")
    >>> ns["m"].rgb_to_hsv(1, 0, 0)[0], type(ns["m"]).__name__
    (0.0, 'module')
    """
    return LazyModule(name, namespace, alias)
