"""Question sheets as a student fills them in, and what ``generate`` says it wrote.

A sheet (:class:`~phongcalc.homework.sheets.QuestionSheet`) is a name and student-id line, the
data of the question, and what to compute, each with the space for its answer: a line (Markdown)
or a box (LaTeX) per number, three for a colour. Its symbols are set as math in both formats
(``$I_a$``, ``$\\hat{N} \\cdot \\hat{L}$``: the LaTeX of the lecture, which Markdown viewers
with math, Jupyter and pandoc typeset as well); its words are text, escaped for the format
(:mod:`phongcalc.printers.escape`). Every number is :mod:`phongcalc.printers.numbers`'.

The givens and questions are built once, as parts (words, or :class:`Math`), and each format
writes the parts its way. :class:`SheetsText` prints ``generate``'s summary
(:class:`~phongcalc.homework.sheets.Written`).
"""

from __future__ import annotations

from phongcalc.printers.escape import latex as latex_text
from phongcalc.printers.escape import markdown, terminal
from phongcalc.printers.numbers import count_text, numbered, terminating_text


class Math(str):
    """A piece of math in LaTeX (``\\hat{N} \\cdot \\hat{L}``), set as ``$…$`` in both formats."""


N_DOT_L, R_DOT_V, N_DOT_H = (Math(r"\hat{N} \cdot \hat{L}"), Math(r"\hat{R} \cdot \hat{V}"),
                             Math(r"\hat{N} \cdot \hat{H}"))


def vec(v) -> Math:
    return Math(r"\langle " + ", ".join(terminating_text(x) for x in v) + r" \rangle")


def col(c) -> str:
    return "[" + ", ".join(terminating_text(x) for x in c) + "]"


def num(x) -> str:
    return terminating_text(x)


def given_lines(problem) -> list[list[str]]:
    """The data of the question, one line each as the lecture writes it, in parts."""
    out = [["ambient light ", Math(f"I_a = {col(problem.I_a)}")]]
    out.append(["material ", Math(f"k_a = {col(problem.k_a)}"), ", ",
                Math(f"k_d = {col(problem.k_d)}"), ", ", Math(f"k_s = {col(problem.k_s)}"), ", ",
                Math(f"n = {num(problem.n)}")])
    for i, light in enumerate(problem.lights, start=1):
        line = [f"light {i}: ", Math(f"I_L = {col(light.I_L)}"), ", "]
        if light.position is not None:
            line += ["at position ", vec(light.position)]
        else:
            line += ["in direction ", Math(f"L = {vec(light.L)}"),
                     " (from the surface toward the light)"]
        if light.attenuation is not None:
            a, b, c = (num(x) for x in light.attenuation)
            line += [", attenuation ", Math(r"f_{att} = 1/(a + b d + c d^2)"), " with ",
                     Math(f"a = {a}"), ", ", Math(f"b = {b}"), ", ", Math(f"c = {c}")]
        if light.spot_direction is not None:
            line += [", spotlight toward ", Math(f"D = {vec(light.spot_direction)}"),
                     ", cutoff ", Math(num(light.spot_cutoff) + r"^\circ"), ", exponent ",
                     Math(f"e = {num(light.spot_exponent)}")]
        if light.in_shadow:
            line.append(", in shadow")
        out.append(line)
    if problem.sphere is not None:
        s = problem.sphere
        out.append(["a sphere of radius ", Math(num(s.radius)), " at ", vec(s.center),
                    ", rendered at ", Math(f"{s.size} \\times {s.size}"), " pixels"])
        for o in problem.occluders:
            out.append(["an occluding sphere of radius ", Math(num(o.radius)), " at ",
                        vec(o.center)])
    elif problem.sweep is not None:
        s = problem.sweep
        out.append(["the point moves from ", vec(s.start), " to ", vec(s.stop),
                    f" ({s.steps} samples); ", Math(f"N = {vec(problem.N)}")])
    else:
        out.append(["surface normal ", Math(f"N = {vec(problem.N)}")])
        if problem.P is not None:
            out.append(["surface point ", Math(f"P = {vec(problem.P)}")])
    if problem.eye is not None:
        out.append(["eye at ", vec(problem.eye)])
    else:
        out.append(["view direction ", Math(f"V = {vec(problem.V)}"),
                    " (from the surface toward the eye)"])
    model = ["Phong (", R_DOT_V, ")"]
    if problem.model == "blinn-phong":
        model = ["Blinn-Phong (", N_DOT_H, ")"]
    gate = "on" if problem.gate_specular else "off (the bare formula)"
    out.append(["model: ", *model, f"; specular gate {gate}"])
    return out


# What each asked column asks, and the label of its answer; a colour has three answers.
QUESTION = {
    "N_dot_L": ([N_DOT_L, ", the cosine of the angle of incidence"], [N_DOT_L]),
    "R_dot_V": ([R_DOT_V, ", with ", Math(r"\hat{R} = 2\hat{N}(\hat{N} \cdot \hat{L}) - \hat{L}")],
                [R_DOT_V]),
    "N_dot_H": ([N_DOT_H, ", with ",
                 Math(r"\hat{H} = (\hat{L} + \hat{V}) / \lVert \hat{L} + \hat{V} \rVert")],
                [N_DOT_H]),
    "I_unclamped": ([Math("I"), " before the clamp to ", Math("[0, 1]"), ", per channel"],
                    ["before the clamp, ", Math("I")]),
    "I": ([Math("I"), " as displayed (clamped to ", Math("[0, 1]"), "), per channel"],
          ["displayed, ", Math("I")]),
    "darkest": (["the colour of the darkest pixel of the rendered sphere"],
                ["darkest pixel, ", Math("I")]),
    "brightest": (["the colour of the brightest pixel of the rendered sphere"],
                  ["brightest pixel, ", Math("I")]),
}
COLOURS = ("I_unclamped", "I", "darkest", "brightest")


def questions(problem, asked) -> list[tuple[list[str], list[str], bool]]:
    """Each asked column: what to compute, its answer's label, and whether it is a colour."""
    out = []
    for name in asked:
        base, _, light = name.partition("_light")
        text, label = QUESTION.get(base, ([base], [base]))
        text, label = list(text), list(label)
        if problem.sweep is not None:
            text.append(", at the brightest point of the sweep")
        if base in ("N_dot_L", "R_dot_V", "N_dot_H") and len(problem.lights) > 1:
            text.append(f" (light {light or 1})")
            label.append(f" (light {light or 1})")
        out.append((text, label, base in COLOURS))
    return out


# Markdown -----------------------------------------------------------------------------------------
BLANK = "_" * 16  # a line to write on: a run of underscores between spaces is text (CommonMark)


def markdown_parts(parts) -> str:
    """Words escaped (no markup from them, on one line), math as ``$…$``."""
    return "".join(f"${p}$" if isinstance(p, Math) else markdown(p) for p in parts)


def markdown_sheet(sheet) -> str:
    """A question sheet in Markdown: name and id lines, the data, what to compute with a line
    for each answer; no answer."""
    problem = sheet.problem
    title = " ".join(markdown(problem.title).split())  # a newline must not end the heading
    lines = [f"## {title}", "", f"Name: {BLANK * 2}", "", f"Student ID: {BLANK}", "",
             "**Given.**", ""]
    lines += [f"- {markdown_parts(g)}" for g in given_lines(problem)]
    lines += ["", f"**Compute**, rounding to {sheet.places} decimals at the end:", ""]
    for i, (text, label, colour) in enumerate(questions(problem, sheet.asked), 1):
        item = f"{i}. "
        blank = f"[ {BLANK} , {BLANK} , {BLANK} ]" if colour else BLANK
        lines += [item + markdown_parts(text), "",
                  " " * len(item) + markdown_parts(label) + " = " + blank, ""]
    if sheet.note:
        lines += [f"> {' '.join(markdown(sheet.note).split())}", ""]
    return "\n".join(lines[:-1]) + "\n"


# LaTeX --------------------------------------------------------------------------------------------
def latex_parts(parts) -> str:
    """Words as LaTeX text that prints them (on one line), math as ``$…$``."""
    return "".join(f"${p}$" if isinstance(p, Math) else latex_text(p) for p in parts)


def latex_sheet(sheet) -> str:
    """The question sheet as a LaTeX document (pdflatex): a name and id line, the data, what
    to compute with a box for each answer (three for a colour); no answer."""
    problem = sheet.problem
    body = [rf"\section*{{{latex_text(' '.join(problem.title.split()))}}}",
            r"\noindent Name: \rule{8cm}{0.4pt}\hfill Student ID: \rule{4cm}{0.4pt}",
            r"\paragraph{Given.}", r"\begin{itemize}"]
    body += [rf"\item {latex_parts(g)}" for g in given_lines(problem)]
    body += [r"\end{itemize}",
             rf"\paragraph{{Compute}} (rounding to {sheet.places} decimals at the end):",
             r"\begin{enumerate}"]
    for text, label, colour in questions(problem, sheet.asked):
        box = (r"$[\,$\answerbox$,\ $\answerbox$,\ $\answerbox$\,]$" if colour
               else r"\answerbox")
        body += [rf"\item {latex_parts(text)}\par",
                 rf"\smallskip {latex_parts(label)} $=$ {box}"]
    body.append(r"\end{enumerate}")
    if sheet.note:
        body.append(r"\begin{quote}" + latex_text(" ".join(sheet.note.split())) + r"\end{quote}")
    return "\n".join([
        r"\documentclass{article}",
        r"\usepackage[utf8]{inputenc}",
        r"\usepackage{amsmath}",
        r"\usepackage[margin=2cm]{geometry}",
        r"\newcommand{\answerbox}{\framebox[3.2cm]{\rule{0pt}{1.4em}}}",
        r"\begin{document}",
        *body,
        r"\end{document}",
        "",
    ])


# What generate wrote ------------------------------------------------------------------------------
FILE_ROLES = {
    ".toml": "the problem, its answer key under [expected]",
    "-question.md": "the question sheet to hand out (Markdown)",
    "-question.tex": "the question sheet to hand out (LaTeX)",
    "-question.pdf": "the question sheet to hand out (PDF)",
    ".md": "the worked solution, for after the deadline",
}


class SheetsText:
    """The text printer's method for generate's summary (a mixin of TextPrinter)."""

    def _print_Written(self, w) -> str:
        """How many variants of what, where, the files of each, the key; every name with
        ``w.verbose``."""
        folder = terminal(w.folder)
        lines = [
            f"Wrote {count_text(w.count)} variant{'s' if w.count != 1 else ''} of "
            f"{terminal(w.origin)}, seed {w.seed}, into {folder}: {count_text(len(w.paths))} "
            "files."
        ]
        if w.roster:
            lines.append(f"The key names the {count_text(w.roster)} students of the roster.")
        last = numbered(w.count)
        lines.append(f"Each variant K (01 to {last}) has:" if w.count > 1 else "The variant has:")
        stem = terminal(w.stem)
        for ext in w.per_variant:
            lines.append(f"  {stem}-vK{ext}: {FILE_ROLES.get(ext, ext)}")
        lines.append("The class's answer key: " + " and ".join(terminal(k) for k in w.key))
        if w.verbose:
            lines.append("Files:")
            lines += [f"  {terminal(p)}" for p in w.paths]
        return "\n".join(lines) + "\n"
