"""LaTeX: handouts that compile with pdflatex, and Jupyter's ``_repr_latex_``.

One ``_print_<Record>`` method per record; several outcomes are one document. With
``fragment=True`` a record is one display-math block instead (MathJax in Jupyter). A sweep's or
a sphere's handout includes its figure when the printer is given ``figures``.
"""

from __future__ import annotations

import re

from phongcalc.answers.outcomes import Failure, Outcomes
from phongcalc.printers.base import Printable, Printer
from phongcalc.printers.escape import latex
from phongcalc.printers.formulas import formula, inputs
from phongcalc.printers.handout import handout_digits, in_digits, out_point, scene_lines
from phongcalc.printers.homework import HomeworkLatex
from phongcalc.printers.numbers import g4, triple_text
from phongcalc.printers.pipeline import PipelineLatex
from phongcalc.printers.shown import to_digits, value_latex

PREAMBLE = (
    r"\documentclass{article}",
    r"\usepackage[utf8]{inputenc}",
    r"\usepackage{amsmath}",
    r"\usepackage{graphicx}",
    r"\usepackage[margin=2cm]{geometry}",
    r"\begin{document}",
)
LINE = 64  # characters of visible math that fit a line of the handout


# Printable ASCII that LaTeX prints as it is (no special, no line break): escape.latex keeps it.
PLAIN_LATEX = re.compile(r"[ !\"'()*+,\-./0-9:;=?@A-Z\[\]a-z]*")


def latex_text(text: str) -> str:
    """Text (user text included) as LaTeX that prints it:
    :func:`phongcalc.printers.escape.latex` (a text it would keep as it is, as it is: a step's
    title, once a step)."""
    if type(text) is str and PLAIN_LATEX.fullmatch(text):
        return text
    return latex(text)


def latex_path(path: str) -> str:
    """A figure's file name for \\includegraphics (no specials: the handout names it)."""
    return "".join(ch for ch in path if ch.isalnum() or ch in "-_./")


def visible(tex: str) -> int:
    """Roughly how many characters ``tex`` prints: commands and braces print nothing."""
    tex = re.sub(r"\\frac\{([^{}]*)\}\{([^{}]*)\}", lambda m: max(m.groups(), key=len), tex)
    return len(re.sub(r"\\[a-zA-Z]+|[{}]", "", tex).replace("  ", " "))


# Where operands() looks: a bracket that opens or closes, or the start of an operator.
OPERAND_MARKS = re.compile(
    r"(\\left|\\langle|[{(])|\\right|\\rangle|[})]|(?= (?:\+|-|\\odot|\\cdot|\\approx|=) )"
)


def operands(tex: str) -> list[str]:
    """``tex`` cut before each top-level operator (+, −, ⊙, ·, ≈, =), kept with what follows
    (each ``\\left``, ``\\langle``, ``{``, ``(`` opens a level, each ``\\right``, ``\\rangle``,
    ``}``, ``)`` closes one)."""
    parts, depth, start = [], 0, 0
    for found in OPERAND_MARKS.finditer(tex):
        i = found.start()
        if found.group(1) is not None:
            depth += 1
        elif found.end() > i:
            depth -= 1
        elif depth == 0 and i > start:  # an operator at the top level
            parts.append(tex[start:i])
            start = i + 1
    parts.append(tex[start:])
    return parts


def broken(tex: str, limit: int = LINE) -> str:
    """Long math cut into lines of at most ``limit`` visible characters, at its operators."""
    if visible(tex) <= limit:
        return tex
    lines, line = [], ""
    for part in operands(tex):
        if line and visible(line) + visible(part) > limit:
            lines.append(line)
            line = part
        else:
            line = f"{line} {part}" if line else part
    lines.append(line)
    return " \\\\\n&\\quad ".join(lines)


def latex_figure(figure: str) -> str:
    return "\n".join(
        [
            r"\begin{center}",
            rf"\includegraphics[width=0.8\linewidth]{{{latex_path(figure)}}}",
            r"\end{center}",
        ]
    )


def fragment_rows(out) -> list[str]:
    """The computed steps of a derivation as rows of one ``aligned`` block."""
    return [
        rf"&\text{{{i}. }} {formula(step, latex=True)} {value_latex(step.value)}"
        for i, step in enumerate(out.steps, start=1)
        if step.skipped is None
    ]


def display(rows: list[str]) -> str:
    return "$$\\begin{aligned}\n" + " \\\\\n".join(rows) + "\n\\end{aligned}$$"


class LatexPrinter(Printer, HomeworkLatex, PipelineLatex):
    """The latex printer: one ``_print_<Record>`` method per record it prints.

    Settings: ``fragment=True`` for one display-math block (Jupyter), ``figures`` for the
    file names of a handout's figures.
    """

    format = "latex"

    def doprint(self, record) -> str:
        """A document of the record (of each outcome), or its display-math block."""
        if self.settings.get("fragment"):
            return self.fragment(record)
        if isinstance(record, Printable | Failure):  # one answer: a document of its own
            record = Outcomes((record,))
        return Printer.doprint(self, record)  # a question sheet, a key: their own documents

    def _print_Outcomes(self, outcomes) -> str:
        body = [self.body(out) for out in outcomes]
        return "\n".join([*PREAMBLE, *body, r"\end{document}", ""])

    def body(self, record) -> str:
        """The record as LaTeX body text (no preamble)."""
        return Printer.doprint(self, record)

    def fragment(self, record) -> str:
        """Jupyter's ``_repr_latex_``: the steps of a derivation as one display-math block; a
        sweep's or a sphere's, those at each key point."""
        if hasattr(record, "steps"):
            return display(fragment_rows(record))
        rows = []
        for label, d in record.derivations():
            rows.append(rf"&\text{{At {latex_text(label)}:}}")
            rows += fragment_rows(d)
        return display(rows)

    def _print_Failure(self, failure) -> str:
        return rf"\paragraph{{Error.}} {latex_text(failure.error)}"

    def _print_Derivation(self, out) -> str:
        return self.derivation(out)

    def derivation(self, out, heading: bool = True, digits: int | None = None) -> str:
        """One derivation as body text; without ``heading`` only its plan, steps and answer;
        with ``digits`` its numbers to that many digits (:func:`handout.in_digits`)."""
        body = []
        if heading:
            body.append(rf"\section*{{{latex_text(out.title)}}}")
            meta = [out.file] + ([out.source] if out.source else []) + [f"model: {out.model}"]
            body.append(r"\noindent " + latex_text(" · ".join(meta)) + r"\par")
            if out.reading:
                body.append(
                    r"\begin{quote}\textit{Reading.} " + latex_text(out.reading) + r"\end{quote}"
                )
        else:
            body.append(r"\noindent " + latex_text(f"At {out_point(out)}, precision "
                                                   f"{out.precision}.") + r"\par")
        body.append(r"\noindent\textbf{Plan.} " + latex_text(" ".join(out.plan)))
        for message in out.warnings:
            body.append(r"\par\noindent\textbf{Warning.} " + latex_text(message))
        for note in out.notes:
            body.append(r"\par\noindent\textit{Digits.} " + latex_text(note))
        body.append(r"\begin{enumerate}")
        for step in out.steps:
            if step.skipped is not None:
                body.append(
                    rf"\item \textbf{{{latex_text(step.title)}}}: skipped, since "
                    + latex_text(step.skipped)
                    + "."
                )
                continue
            body.append(rf"\item \textbf{{{latex_text(step.title)}.}}")
            body.append(r"\begin{align*}")
            rounded = False
            if digits:
                step, rounded = in_digits(step, digits)
            filled = inputs(step, latex=True)
            rel = r"\approx" if rounded else "="
            numbers = f"&{rel} {broken(filled)} \\\\\n" if filled else ""
            body.append(f"{formula(step, latex=True)} {numbers}&{broken(value_latex(step.value))}")
            body.append(r"\end{align*}")
            for note in step.notes:
                body.append(r"\textit{" + latex_text(note) + "}")
        body.append(r"\end{enumerate}")
        final = out.value("I") if not digits else to_digits(out.value("I"), digits)
        body.append(r"\noindent\textbf{Answer.} $I " + value_latex(final) + "$.")
        return "\n".join(body)

    def handout(self, answer, table: list[str]) -> str:
        """A sweep's or a sphere's handout: its words, its figure, ``table``, derivations."""
        p = answer.problem
        figure = (self.settings.get("figures") or {}).get(id(answer))
        body = [rf"\section*{{{latex_text(p.title)}}}"]
        meta = [p.path] + ([p.source] if p.source else [])
        meta += [f"model: {p.model}", f"precision: {answer.picture_precision}"]
        body.append(r"\noindent " + latex_text(" · ".join(meta)) + r"\par")
        if p.reading:
            body.append(r"\begin{quote}\textit{Reading.} " + latex_text(p.reading) + r"\end{quote}")
        scene = latex_text(" ".join(scene_lines(answer)))
        body.append(r"\noindent\textbf{Scene.} " + scene + r"\par")
        plan = latex_text(" ".join(answer.plan))
        body.append(r"\noindent\textbf{Plan.} " + plan + r"\par")
        if figure:
            body.append(latex_figure(figure))
        body += table
        for label, d in answer.derivations():
            body.append(rf"\subsection*{{At {latex_text(label)}}}")
            body.append(self.derivation(d, heading=False, digits=handout_digits(answer)))
        body += [
            r"\noindent "
            + latex_text(f"{'matches' if ok else 'differs from'} the expected {key} = "
                         f"{triple_text(answer.expected[key])}")
            + r"\par"
            for key, ok in answer.checks.items()
        ]
        return "\n".join(body)

    def _print_SweepAnswer(self, answer) -> str:
        axis = answer.run.axis or "s"
        rows = [
            rf"{latex_text(kp.name)} & {g4(kp.x)}"
            + (f" -- {g4(kp.until)}" if kp.until is not None else "")
            + (rf" & {g4(kp.value)} \\" if kp.value is not None else r" & \\")
            for kp in answer.points
        ]
        table = [
            r"\begin{tabular}{lll}",
            rf"key point & ${axis}$ & value \\ \hline",
            *rows,
            r"\end{tabular}",
        ]
        return self.handout(answer, table)

    def _print_SphereAnswer(self, answer) -> str:
        from phongcalc.printers.text import pixel_text

        body = [r"\begin{itemize}"]
        for name, px, a in answer.rows():
            where = pixel_text(answer.problem.model, px)
            body.append(
                rf"\item {name}: "
                + latex_text(f"I = {triple_text(px.I_unclamped)} at {where}")
                + "; analytic "
                + latex_text(f"{triple_text(a.I_unclamped)}, {a.why}.")
            )
        body.append(r"\end{itemize}")
        return self.handout(answer, body)

    def _print_Listing(self, listing) -> str:
        """The problems of a folder as a table (a longtable would need a package: tabular)."""
        from phongcalc.printers.text import LISTING_HEAD, listing_cells

        rows = [" & ".join(latex_text(c) for c in listing_cells(row)) + r" \\"
                for row in listing.rows]
        return "\n".join([
            rf"\section*{{Problems in {latex_text(listing.folder)}}}",
            r"\begin{tabular}{lllll}",
            " & ".join(latex_text(h) for h in LISTING_HEAD) + r" \\ \hline",
            *rows,
            r"\end{tabular}",
            *(r"\par\noindent\textbf{Error.} " + latex_text(m) for m in listing.errors),
        ])
