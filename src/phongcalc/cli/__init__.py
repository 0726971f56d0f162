"""The command line: parse, call the library, print. Only this package prints or exits.

Each command lives in its own module beside this one and registers itself on :data:`app`
(made in :mod:`phongcalc.cli.base`). Heavy modules (sympy, matplotlib) are imported inside
the commands that need them.
"""

from __future__ import annotations

# The commands register themselves on app when their modules are imported.
from phongcalc.cli import (  # noqa: F401
    bench,
    check,
    compare,
    demo,
    evaluate,
    explore,
    generate,
    listing,
    render,
    shader,
    solve,
)
from phongcalc.cli.base import ORDER, app, fail, lazy_group, mesh_option, problem_argument

__all__ = ["ORDER", "app", "fail", "main", "mesh_option", "problem_argument"]


def main() -> None:
    """The ``phongcalc`` console script: ``app``, each command built only when it is used."""
    lazy_group(app)()
