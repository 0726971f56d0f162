"""Checking one student's answers: the record ``phongcalc check`` prints.

The work is done by the modules beside this one, a module per part of it:
:mod:`~phongcalc.homework.answers` reads a student's numbers and their rounding,
:mod:`~phongcalc.homework.diagnose` finds the first wrong step and the mistakes that explain
it, :mod:`~phongcalc.homework.spreadsheet` reads a class's CSV and
:mod:`~phongcalc.homework.grade` grades it. Here they meet: :func:`check_answers` turns the
answers a student typed into a :class:`CheckVerdict`, which the printers show.

The names below the imports were this module's before it was split; they are kept, so that
``from phongcalc.homework.check import check, given`` reads as it did.
"""

from __future__ import annotations

from dataclasses import dataclass

from phongcalc.errors import ANSWER, ProblemError
from phongcalc.homework.answers import (  # noqa: F401 (the module's names before the split)
    KINDS,
    SYMBOLS,
    Given,
    default_tolerance,
    given,
    model_step_error,
    parse_numbers,
    stated_rounding,
)
from phongcalc.homework.diagnose import (  # noqa: F401
    Grader,
    Match,
    Report,
    Verdict,
    check,
    reference_derivation,
)
from phongcalc.homework.grade import grade, grade_by_key, read_key, summary  # noqa: F401
from phongcalc.homework.lookup import vertex_error
from phongcalc.homework.spreadsheet import read_answers, read_table  # noqa: F401
from phongcalc.printers.homework import report_object  # noqa: F401
from phongcalc.problem import Problem


@dataclass(frozen=True)
class CheckVerdict:
    """One student's checked answers: the report and the file it was checked against."""

    file: str
    report: Report
    tolerance_from: str = "stated"  # "given" (asked for), "expected" (the problem's
    # [expected] tolerance) or "stated" (half a unit in the last digit of each answer)

    @property
    def title(self) -> str:
        return self.report.reference.title

    @property
    def exit_status(self) -> int:
        """0 when every answer is right, 1 otherwise."""
        return 0 if self.report.ok else 1


def check_answers(
    problem: Problem,
    file: str,
    steps: dict[str, str | None],
    places: dict[str, str],
    answer: str | None = None,
    answer_key: str = "I",
    tolerance: float | None = None,
    light: int = 0,
    vertex: int | None = None,
) -> CheckVerdict:
    """Check the answers a student gave: ``steps`` maps a step key to its text (or None: not
    given), ``places`` a step key (and ``"answer"``, ``"vertex"``) to where it was given, in the
    caller's terms (the CLI's flags: ``--N-dot-L``; else the key), ``answer`` is the final
    colour (``answer_key``: ``I`` or ``I_unclamped``) and ``light`` counts from 0. ``vertex``
    (0, 1 or 2) names the vertex of a Gouraud triangle the steps are for: its N̂, L̂, … and its
    colour ``vertex_I``; without it, only the answer of a Gouraud triangle is checked.

    >>> from phongcalc.input.toml import load_problem
    >>> p = load_problem("problems/q08-point-p.toml")
    >>> v = check_answers(p, "q08", {"N_dot_L": "0.71"}, {"N_dot_L": "--N-dot-L"}, "0.5443",
    ...                   answer_key="I_unclamped")
    >>> v.exit_status, v.report.first_wrong.given.label, [m.name for m in v.report.mistakes]
    (1, 'I (unclamped)', ['V_reversed', 'R_negated', 'exponent_on_k_s'])
    """
    for key, text in steps.items():
        error = text is not None and model_step_error(problem, key, places[key])
        if error:
            raise ProblemError(error)
    vertex_place = places.get("vertex", "vertex")
    if vertex is not None:
        vertex_error(problem, vertex, vertex_place)
    tol = default_tolerance(problem, tolerance)
    givens = [
        given(key, text, tol, light, places[key]) for key, text in steps.items() if text is not None
    ]
    if answer is not None:
        givens.append(given(answer_key, answer, tol, place=places.get("answer", "answer")))
    if not givens:
        raise ProblemError(
            "check: nothing to check; give ", ANSWER, " r,g,b (or an intermediate value)."
        )
    source = "given" if tolerance is not None else "stated" if tol is None else "expected"
    report = check(problem, givens, vertex=vertex, vertex_place=vertex_place)
    if not any(v.right is not None for v in report.verdicts):  # nothing to be right or wrong
        why = "; ".join(dict.fromkeys(f"{v.given.label}: {v.why_missing}"
                                      for v in report.verdicts))
        raise ProblemError("check: none of the values given can be checked here (", why,
                           "); give ", ANSWER, " r,g,b, or the steps that can be.")
    return CheckVerdict(file, report, source)
