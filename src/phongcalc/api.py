"""The library's front door: one call from a problem to its record (docs/library.md).

:func:`solve` takes what ``phongcalc solve`` takes (a file, a bundled name, ``-``), a string of
TOML, a mapping with the file's sections, or a Problem. A bundled name works from any folder,
so a notebook in ``docs/`` (where Jupyter starts its kernel) solves the lecture's problems:

>>> from phongcalc import solve
>>> r = solve("q08-point-p")
>>> r.I, r.I_unclamped
((1.0, 1.0, 0.0), (1.0442640687119285, 1.0442640687119285, 0.0))
>>> r.value("I_unclamped").exact
'[3√2/10 + 31/50, 3√2/10 + 31/50, 0]'

Every record :func:`solve` returns (a point's Derivation, a sweep's SweepAnswer, a sphere's
SphereAnswer) shares one protocol: ``.I`` is the displayed colour (floats: the point's, the
brightest sample's, the brightest pixel's), ``.warnings`` what the reader should know, and the
printers show it: Jupyter's ``_repr_markdown_`` and ``_repr_latex_``, ``print()``'s text.

>>> for name in ("q08-point-p", "q09-grey-world-sweep", "s03-sphere-darkest"):
...     r = solve(name)
...     md, tex, text = r._repr_markdown_(), r._repr_latex_(), str(r)
...     print(type(r).__name__, r.I, r.warnings, md[:2], tex[:2], text.splitlines()[0][:11])
Derivation (1.0, 1.0, 0.0) () ## $$ Colour of p
SweepAnswer (1.0, 1.0, 1.0) () ## $$ Grey world:
SphereAnswer (1.0, 1.0, 0.0) () ## $$ Darkest pix
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from phongcalc.problem import Problem


def load(source: str | Path | Mapping | Problem) -> Problem:
    """A Problem from what :func:`solve` takes.

    A string with a line break is the text of a problem file (errors name ``<string>``); any
    other string or path is a file, ``-`` (standard input) or a bundled name, as the command
    line reads it: ``q08-point-p``, ``q08-point-p.toml`` and ``problems/q08-point-p.toml`` name
    the lecture's question 8 wherever no such file exists.

    >>> load("[problem]\\ntitle = 'Point P'")
    Traceback (most recent call last):
    ...
    phongcalc.errors.ProblemError: <string>: missing section [ambient]; add it.
    """
    if isinstance(source, Problem):
        return source
    from phongcalc.input.toml import Where, load_problem, parse_toml, problem_from_mapping

    if isinstance(source, Mapping):
        return problem_from_mapping(source, Where("<mapping>"))
    if isinstance(source, str) and "\n" in source:
        return problem_from_mapping(parse_toml(source, TEXT), Where(TEXT))
    from phongcalc.input.bundled import problem_file

    return load_problem(problem_file(source))


TEXT = "<string>"  # how errors name a problem given as a string of TOML


def solve_problem(problem: Problem, precision: str = "exact"):
    """The answer ``phongcalc solve`` prints: a Derivation, or a sweep's or a sphere's answer.

    Approximate precisions carry each value's error against a 50-digit reference.
    """
    if problem.triangle is not None:  # [triangle]: a derivation per shading mode
        from phongcalc.explain.triangle import solve_triangle

        return solve_triangle(problem, precision)
    if not problem.is_point:  # a sweep or a sphere: answered by phongcalc.model.scene
        return solve_extension(problem, precision)
    if precision == "float64":  # Python floats, a decimal reference: no numpy, no mpmath
        return float64_derivation(problem)
    from phongcalc.explain.steps import derive
    from phongcalc.model.engine import shade

    if precision == "exact":  # out of reach in time: certified mp, said in the derivation
        from phongcalc.model.engine import shade_exact

        derivation, notes = shade_exact(problem, then=derive)
        return with_warnings(derivation, notes)
    from phongcalc.model.engine import reference_shading

    shading = shade(problem, precision)
    reference, why = reference_shading(problem)  # a value known right, not a fixed mp:50
    return with_warnings(derive(shading, reference), (why,) if why else ())


def solve_extension(problem: Problem, precision: str):
    """The answer ``solve`` gives for a sweep or a sphere problem."""
    if problem.sweep is not None:
        from phongcalc.answers.sweep import solve_sweep

        return solve_sweep(problem, precision)
    from phongcalc.answers.sphere import solve_sphere

    return solve_sphere(problem, precision)


def float64_derivation(problem: Problem):
    """The float64 derivation, each value's error against a reference known right: the
    decimal one (:func:`phongcalc.model.reference.decimal_reference`, no numpy or mpmath)
    where it covers the point, else the engine's mpmath one, with the reason where none could
    be had.

    >>> from phongcalc.input.toml import load_problem
    >>> d = float64_derivation(load_problem("problems/q08-point-p.toml"))
    >>> d.precision, d.value("N_dot_L", light=0).text
    ('float64', '0.7071067811865475')
    """
    from phongcalc.explain.steps import derive
    from phongcalc.model.engine import shade
    from phongcalc.model.reference import decimal_reference

    shading = shade(problem, "float64")
    reference = decimal_reference(problem, shading)  # the float64 shading settles it
    if reference is not None:
        return derive(shading, reference)
    from phongcalc.model.engine import reference_shading

    reference, why = reference_shading(problem)
    return with_warnings(derive(shading, reference), (why,) if why else ())


def with_warnings(derivation, notes):
    """The derivation with more warnings (kept in JSON, shown by every printer)."""
    from dataclasses import replace

    return replace(derivation, warnings=derivation.warnings + tuple(notes)) if notes else derivation


def solve(source: str | Path | Mapping | Problem, precision: str = "exact"):
    """Solve a problem step by step: the record ``phongcalc solve`` prints (:func:`load` says
    what ``source`` may be; ``precision`` is the command's ``--precision``)."""
    return solve_problem(load(source), precision)
