"""Renderers: the same derivation steps as terminal text, Markdown, LaTeX or JSON.

A renderer only presents :class:`~phongcalc.explain.steps.Derivation` records; it computes nothing.
Each takes a list of outcomes (derivations, or :class:`Failure` for a file that could not be
solved) and returns a string, or a rich renderable for the terminal.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from phongcalc.printers.escape import json_text, latex, markdown, markdown_code, terminal
from phongcalc.printers.numbers import DIGITS, join, latex_number, rounds, short

if TYPE_CHECKING:  # the records are only read here: no import of the model at run time
    from phongcalc.explain.steps import Derivation, Step, Value


@dataclass(frozen=True)
class Failure:
    """A file that could not be solved, with its one-line message."""

    file: str
    error: str


Outcome = "Derivation | Failure"  # a derivation, a sweep's or sphere's answer, or a failure


def decimal_text(value: Value, digits: int = DIGITS) -> str:
    """The value's decimal to ``digits`` significant digits (no ≈)."""
    xs = [value.decimal] if value.kind == "scalar" else value.decimal
    return join([short(x, digits) for x in xs], value.kind)


def approx_text(value: Value, digits: int = DIGITS) -> str:
    """The decimal, with ≈ before it when the digits shown round the value.

    An exact value carries its own (:attr:`Value.beside`), decided on the exact number."""
    if value.beside is not None and digits == DIGITS:
        return value.beside
    xs = [value.decimal] if value.kind == "scalar" else value.decimal
    text = decimal_text(value, digits)
    return f"≈ {text}" if rounds(xs, digits) else f"= {text}"


def shown(value: Value) -> str:
    """``exact ≈ decimal`` when the two read differently, ``≈ decimal`` for a rounded value."""
    if value.exact is None:
        err = f"   (error {value.error:.2g})" if value.error else ""
        return ("≈ " if value.rounded else "") + value.text + err
    if value.rounded:  # the exact form is too long to show: text is its rounded decimal
        return f"≈ {value.text}"
    approx = approx_text(value)
    return value.text if approx == f"= {value.text}" else f"{value.text} {approx}"


def relation(value: Value) -> str:
    """``= value`` or ``≈ value``: what follows a formula."""
    text = shown(value)
    return text if text.startswith("≈ ") else "= " + text


def swatch_rgb(value: Value) -> tuple[int, int, int]:
    return tuple(round(255 * min(1.0, max(0.0, x))) for x in value.decimal)


# Terminal text ------------------------------------------------------------------------------
INDENT = 4  # a step's lines hang under its title


def render_text(outcomes: list[Outcome]):
    from rich.console import Group
    from rich.text import Text

    parts = []
    for k, out in enumerate(outcomes):
        if k:
            parts.append(Text(""))
        if isinstance(out, Failure):
            parts.append(Text(terminal(out.error), style="bold red"))
            continue
        if hasattr(out, "rich_text"):  # a sweep or a sphere answer renders itself (scene.py)
            parts.append(out.rich_text())
            continue
        parts.extend(derivation_text(out))
    return Group(*parts)


def derivation_text(out: Derivation) -> list:
    from rich.text import Text

    parts = [Text(terminal(out.title), style="bold underline")]
    meta = [out.file, f"model: {out.model}", f"precision: {out.precision}"]
    if out.source:
        meta.insert(1, out.source)
    parts.append(Text(terminal("  ·  ".join(meta)), style="dim"))
    if out.reading:
        parts.append(Text(f"Reading: {terminal(out.reading)}", style="italic"))
    for sentence in out.plan:
        parts.append(Text(sentence, style="cyan"))
    for message in out.warnings:
        parts.append(Text(f"Warning: {terminal(message)}", style="yellow"))
    for number, step in enumerate(out.steps, start=1):
        parts.extend(step_text(number, step))
    parts.extend(answer_text(out))
    return parts


class Hanging:
    """Lines that wrap under their own first character, ``indent`` columns in."""

    def __init__(self, lines, indent: int = INDENT):
        self.lines, self.indent = lines, indent

    def __rich_console__(self, console, options):
        from rich.segment import Segment
        from rich.text import Text

        width = max(20, options.max_width - self.indent)
        for line in self.lines:
            for part in line.wrap(console, width):
                part.rstrip()
                out = Text(" " * self.indent)
                out.append_text(part)
                if out.cell_len <= options.max_width:
                    # A line that fits goes out as its segments, as the Text would, without
                    # being wrapped again (the explorer redraws this on every key).
                    yield from out.render(console)
                    yield Segment.line()
                else:  # too narrow even for 20 columns: the console folds it
                    yield out


def hanging(*lines, indent: int = INDENT) -> Hanging:
    return Hanging(lines, indent)


def step_text(number: int, step: Step):
    from rich.text import Text

    head = Text(f"{number:>2}. {step.title}", style="bold")
    if step.skipped is not None:
        head.append(f": skipped, since {step.skipped}.", style="dim")
        return [hanging(head, indent=0)]
    line = Text(step.formula)
    if step.inputs:
        line.append(" = " + step.inputs)
    line.append(" ")
    line.append(relation(step.value), style="bold green")
    lines = [line] + [Text(f"→ {note}", style="yellow") for note in step.notes]
    return [head, hanging(*lines)]


def answer_text(out: Derivation):
    from rich.text import Text

    final = out.value("I")
    r, g, b = swatch_rgb(final)
    line = Text("Colour on screen: ")
    line.append("      ", style=f"on rgb({r},{g},{b})")
    line.append(f"  I {relation(final)}  (#{r:02x}{g:02x}{b:02x})", style="bold")
    lines = [Text(""), line]
    for key, ok in out.checks.items():
        want = "[" + ", ".join(f"{x:g}" for x in out.expected[key]) + "]"
        mark, style = ("✓ matches", "green") if ok else ("✗ differs from", "bold red")
        lines.append(Text(f"{mark} the expected {key} = {want}", style=style))
    return lines


def plain_text(outcomes: list[Outcome], width: int = 100) -> str:
    """The terminal text without colour, for print() and files."""
    from io import StringIO

    from rich.console import Console

    buffer = StringIO()
    Console(
        file=buffer, width=width, color_system=None, highlight=False, force_jupyter=False
    ).print(
        render_text(outcomes)
    )
    return buffer.getvalue()


# Markdown -------------------------------------------------------------------------------------
def decimal_latex(value: Value, digits: int = DIGITS) -> str:
    """The value's decimal in LaTeX: 8.083e-12 as 8.083 \\times 10^{-12}."""
    xs = [value.decimal] if value.kind == "scalar" else value.decimal
    return join([latex_number(short(x, digits)) for x in xs], value.kind, latex=True)


def value_latex(value: Value) -> str:
    """``= exact \\approx decimal``, ``= value`` or ``\\approx decimal``, as LaTeX."""
    if value.exact_latex is not None and not value.rounded:
        if value.beside_latex is not None:
            if value.beside == f"= {value.text}":
                return f"= {value.exact_latex}"
            return f"= {value.exact_latex} {value.beside_latex}"
        xs = [value.decimal] if value.kind == "scalar" else value.decimal
        if decimal_text(value) == value.text:
            return f"= {value.exact_latex}"
        rel = r"\approx" if rounds(xs) else "="
        return f"= {value.exact_latex} {rel} {decimal_latex(value)}"
    return (r"\approx " if value.rounded else "= ") + value.latex


def math_of(step: Step, inputs: bool = True) -> str:
    """The step as one formula: its symbols, the numbers put in, and its value."""
    numbers = f" = {step.inputs_latex}" if inputs and step.inputs_latex else ""
    return f"{step.formula_latex}{numbers} {value_latex(step.value)}"


def markdown_text(text: str) -> str:
    """User text in Markdown: no raw HTML, no markup of its own (:func:`escape.markdown`)."""
    return markdown(text)


def derivation_markdown(out: Derivation, heading: bool = True) -> str:
    """One derivation as Markdown; without ``heading`` only its plan, steps and answer."""
    lines = []
    if heading:
        lines += [f"## {markdown_text(out.title)}", ""]
        meta = [markdown_code(out.file)]
        meta += [markdown_text(out.source)] if out.source else []
        meta += [f"model: {out.model}", f"precision: {out.precision}"]
        lines += [" · ".join(meta), ""]
        if out.reading:
            lines += [f"> **Reading.** {markdown_text(out.reading)}", ""]
    else:
        lines += [f"At {out_point(out)} · precision: {out.precision}", ""]
    lines += ["**Plan.** " + " ".join(out.plan), ""]
    for message in out.warnings:
        lines += [f"> **Warning.** {markdown_text(message)}", ""]
    for number, step in enumerate(out.steps, start=1):
        if step.skipped is not None:
            lines.append(f"{number}. **{step.title}:** skipped, since {step.skipped}.")
            continue
        lines.append(f"{number}. **{step.title}.** ${math_of(step)}$")
        pad = " " * len(f"{number}. ")  # a nested list under the item, not a lazy line
        lines += [f"{pad}- *{note}*" for note in step.notes]
    final = out.value("I")
    lines += ["", f"**Answer.** I {relation(final)}, shown as `#{hexcode(final)}`.", ""]
    return "\n".join(lines)


def out_point(out: Derivation) -> str:
    """The point a derivation is at, from its title (a sweep's sample, a sphere's pixel)."""
    return out.title.rsplit(", at ", 1)[-1] if ", at " in out.title else "the file's point"


def render_markdown(outcomes: list[Outcome], figures: dict | None = None) -> str:
    lines = []
    for out in outcomes:
        if isinstance(out, Failure):
            lines += [f"> **Error:** {markdown_text(out.error)}", ""]
            continue
        if hasattr(out, "markdown"):  # a sweep or a sphere answer (scene.py)
            lines += [out.markdown((figures or {}).get(id(out)))]
            continue
        lines += [derivation_markdown(out)]
    return "\n".join(lines).rstrip() + "\n"


def hexcode(value: Value) -> str:
    return "".join(f"{c:02x}" for c in swatch_rgb(value))


# LaTeX ----------------------------------------------------------------------------------------
def latex_text(text: str) -> str:
    """Text (user text included) as LaTeX that prints it:
    :func:`phongcalc.printers.escape.latex`."""
    return latex(text)


def latex_path(path: str) -> str:
    """A figure's file name for \\includegraphics (no specials: the handout names it)."""
    return "".join(ch for ch in path if ch.isalnum() or ch in "-_./")


LINE = 64  # characters of visible math that fit a line of the handout


def visible(tex: str) -> int:
    """Roughly how many characters ``tex`` prints: commands and braces print nothing."""
    tex = re.sub(r"\\frac\{([^{}]*)\}\{([^{}]*)\}", lambda m: max(m.groups(), key=len), tex)
    return len(re.sub(r"\\[a-zA-Z]+|[{}]", "", tex).replace("  ", " "))


def operands(tex: str) -> list[str]:
    """``tex`` cut before each top-level operator (+, −, ⊙, ·, ≈, =), kept with what follows."""
    parts, depth, start, i = [], 0, 0, 0
    ops = (" + ", " - ", r" \odot ", r" \cdot ", r" \approx ", " = ")
    while i < len(tex):
        if tex.startswith((r"\left", r"\langle"), i):
            depth += 1
        elif tex.startswith((r"\right", r"\rangle"), i):
            depth -= 1
        elif tex[i] in "{(":
            depth += 1
        elif tex[i] in "})":
            depth -= 1
        elif depth == 0 and i > start and any(tex.startswith(op, i) for op in ops):
            parts.append(tex[start:i])
            start = i + 1
        i += 1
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


def derivation_latex(out: Derivation, heading: bool = True) -> str:
    """One derivation as LaTeX body text; without ``heading`` only its plan, steps and answer."""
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
        numbers = f"&= {broken(step.inputs_latex)} \\\\\n" if step.inputs_latex else ""
        body.append(f"{step.formula_latex} {numbers}&{broken(value_latex(step.value))}")
        body.append(r"\end{align*}")
        for note in step.notes:
            body.append(r"\textit{" + latex_text(note) + "}")
    body.append(r"\end{enumerate}")
    final = out.value("I")
    body.append(r"\noindent\textbf{Answer.} $I " + value_latex(final) + "$.")
    return "\n".join(body)


def render_latex(outcomes: list[Outcome], figures: dict | None = None) -> str:
    body = []
    for out in outcomes:
        if isinstance(out, Failure):
            body.append(rf"\paragraph{{Error.}} {latex_text(out.error)}")
            continue
        if hasattr(out, "latex"):  # a sweep or a sphere answer (scene.py)
            body.append(out.latex((figures or {}).get(id(out))))
            continue
        body.append(derivation_latex(out))
    return "\n".join(
        [
            r"\documentclass{article}",
            r"\usepackage[utf8]{inputenc}",
            r"\usepackage{amsmath}",
            r"\usepackage{graphicx}",
            r"\usepackage[margin=2cm]{geometry}",
            r"\begin{document}",
            *body,
            r"\end{document}",
            "",
        ]
    )


def latex_fragment(out: Derivation) -> str:
    """The steps as one display-math block (Jupyter's ``_repr_latex_``, MathJax)."""
    rows = [
        rf"&\text{{{i}. }} {math_of(step, inputs=False)}"
        for i, step in enumerate(out.steps, start=1)
        if step.skipped is None
    ]
    return "$$\\begin{aligned}\n" + " \\\\\n".join(rows) + "\n\\end{aligned}$$"


# The listing of a folder (phongcalc list) -------------------------------------------------------
def listing_cells(row) -> tuple[str, ...]:
    """file, title, source, expected I, phongcalc's I: the listing's columns as text."""
    from phongcalc.printers.numbers import approx, floats_text

    if row.error is not None:
        return (row.file, "(error: below)", "", "", "")
    want = floats_text(row.expected, 6) if row.expected else "—"
    got = approx(row.I) if row.I is not None else f"{row.kind}: see phongcalc solve"
    return (row.file, row.title, row.source, want, got)


LISTING_HEAD = ("file", "title", "source", "expected I", "phongcalc I (float64)")


def listing_text(listing):
    """The listing for a terminal: a table where its five columns fit (the file column is never
    cut: its names are typed), else a block per problem, one line per column; nothing dropped."""
    return ListingView(listing)


class ListingView:
    """A rich renderable that picks its layout from the width it is given."""

    def __init__(self, listing):
        self.listing = listing

    def __rich_console__(self, console, options):
        from rich.table import Column, Table
        from rich.text import Text

        listing = self.listing
        if listing.bundled:
            head = f"The lecture's problems, shipped with phongcalc ({listing.folder}):"
            yield Text(terminal(head), overflow="fold")
        name_width = max([len(r.file) for r in listing.rows] + [4])
        rows = []
        for row in listing.rows:
            cells = [Text(terminal(c), overflow="fold") for c in listing_cells(row)]  # no markup
            if row.error is not None:
                cells[1].stylize("red")
            rows.append(cells)
        if options.max_width >= name_width + 4 * 12 + 16:  # room for every column
            table = Table(
                Column("file", no_wrap=True, min_width=name_width),
                *(Column(h, overflow="fold") for h in LISTING_HEAD[1:]),
            )
            for cells in rows:
                table.add_row(*cells)
            yield table
            return
        for name, *rest in rows:  # narrow: the name on its own line, folded if need be, not cut
            name.stylize("bold")
            yield name
            for head, cell in zip(LISTING_HEAD[1:], rest, strict=True):
                if cell.plain:
                    yield Text(f"  {head}: ", overflow="fold") + cell


def listing_markdown(listing) -> str:
    def cell(text: str) -> str:
        return markdown(text).replace("|", "\\|")

    lines = [f"## Problems in {markdown_code(listing.folder)}", ""]
    lines += ["| " + " | ".join(LISTING_HEAD) + " |", "|" + "---|" * len(LISTING_HEAD)]
    for row in listing.rows:
        file, *rest = listing_cells(row)
        lines.append("| " + " | ".join([markdown_code(file), *map(cell, rest)]) + " |")
    for message in listing.errors:
        lines += ["", f"> **Error:** {markdown(message)}"]
    return "\n".join(lines) + "\n"


def listing_json(listing) -> str:
    obj = {
        "folder": listing.folder,
        "bundled": listing.bundled,
        "problems": [
            {
                "file": r.file,
                "title": r.title,
                "source": r.source,
                "kind": r.kind,
                "expected_I": list(r.expected) if r.expected else None,
                "I": list(r.I) if r.I is not None else None,
            }
            | ({"error": r.error} if r.error is not None else {})
            for r in listing.rows
        ],
    }
    return json.dumps(obj, indent=2, ensure_ascii=False) + "\n"


LISTING_PRINTERS = {"text": listing_text, "markdown": listing_markdown, "json": listing_json}


# JSON -----------------------------------------------------------------------------------------
LIGHT_KEYS = (
    "L_hat",
    "N_dot_L",
    "attenuation",
    "spot",
    "R_hat",
    "H_hat",
    "R_dot_V",
    "N_dot_H",
    "spec_factor",
    "diffuse",
    "specular",
)


def json_object(out: Outcome) -> dict:
    """The JSON contract of the core issue, extended with the plan, steps and errors."""
    if isinstance(out, Failure):
        return {"file": out.file, "error": out.error}
    if hasattr(out, "json_object"):  # a sweep or a sphere: the point's keys and its own
        return out.json_object()
    obj: dict = {
        "file": out.file,
        "title": out.title,
        "model": out.model,
        "precision": out.precision,
    }
    exact: dict = {}

    def put(target: dict, exact_target: dict, key: str, value: Value | None):
        target[key] = None if value is None else value.decimal
        if value is not None and value.exact_code is not None:
            exact_target[key] = (
                value.exact_code if isinstance(value.exact_code, str) else list(value.exact_code)
            )

    put(obj, exact, "N_hat", out.value("N_hat"))
    put(obj, exact, "V_hat", out.value("V_hat"))
    lights = []
    light_indices = sorted({s.light for s in out.steps if s.light is not None})
    skipped_lights: dict = {}  # light → why it was dropped (its first "light" step), in one pass
    for s in out.steps:
        if s.key == "light" and s.light is not None:
            skipped_lights.setdefault(s.light, s.skipped)
    for i in light_indices:
        entry, entry_exact = {"index": i}, {}
        dropped = skipped_lights.get(i)
        if dropped:
            entry["skipped"] = dropped
        for key in LIGHT_KEYS:
            if key in ("R_hat", "R_dot_V") and out.model != "phong":
                continue
            if key in ("H_hat", "N_dot_H") and out.model == "phong":
                continue
            value = out.value(key, i)
            if value is None and key in ("attenuation", "spot"):
                continue
            put(entry, entry_exact, key, value)
        if entry["diffuse"] is None and not dropped:
            entry["diffuse"] = [0.0, 0.0, 0.0]
        if entry["specular"] is None and not dropped:
            entry["specular"] = [0.0, 0.0, 0.0]
        if entry_exact:
            entry["exact"] = entry_exact
        lights.append(entry)
    obj["lights"] = lights
    for key in ("ambient",):
        put(obj, exact, key, out.value(key))
        if obj[key] is None:
            obj[key] = [0.0, 0.0, 0.0]
    for key in ("diffuse", "specular"):
        parts = [s.value.decimal for s in out.steps if s.key == key and s.value is not None]
        obj[key] = [sum(p[c] for p in parts) for c in range(3)]
    put(obj, exact, "I_unclamped", out.value("I_unclamped"))
    put(obj, exact, "I", out.value("I"))
    if exact:
        obj["exact"] = exact
    obj["effects"] = list(out.effects)
    obj["skipped"] = dict(out.skipped)
    obj["plan"] = list(out.plan)
    if out.checks:
        obj["expected"] = {k: list(v) for k, v in out.expected.items()}
        obj["matches_expected"] = all(out.checks.values())
    errors = {
        s.key if s.light is None else f"lights[{s.light}].{s.key}": s.value.error
        for s in out.steps
        if s.value is not None and s.value.error is not None
    }
    if errors:
        obj["errors"] = errors
    obj["warnings"] = list(out.warnings)
    obj["steps"] = [step_object(s) for s in out.steps]
    return obj


def step_object(step: Step) -> dict:
    obj = {"key": step.key, "light": step.light, "title": step.title, "formula": step.formula}
    if step.skipped is not None:
        obj["skipped"] = step.skipped
        return obj
    obj["inputs"] = step.inputs
    obj["args"] = {
        a.name: {"symbol": a.symbol, "value": a.value.decimal, "text": a.value.text}
        | ({"exact": a.value.exact_code} if a.value.exact_code is not None else {})
        for a in step.args
    }
    obj["value"] = step.value.decimal
    obj["text"] = step.value.text
    if step.value.exact is not None:
        obj["exact"] = step.value.exact
    if step.value.error is not None:
        obj["error"] = step.value.error
    obj["rounded"] = step.value.rounded
    obj["notes"] = list(step.notes)
    return obj


def render_json(outcomes: list[Outcome]) -> str:
    text = json.dumps([json_object(o) for o in outcomes], indent=2, ensure_ascii=False)
    return json_text(text) + "\n"


RENDERERS: dict[str, Callable[[list[Outcome]], object]] = {
    "text": render_text,
    "markdown": render_markdown,
    "latex": render_latex,
    "json": render_json,
}
