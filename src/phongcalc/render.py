"""Renderers: the same derivation steps as terminal text, Markdown, LaTeX or JSON.

A renderer only presents :class:`~phongcalc.steps.Derivation` records; it computes nothing.
Each takes a list of outcomes (derivations, or :class:`Failure` for a file that could not be
solved) and returns a string, or a rich renderable for the terminal.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass

from .escape import json_text, latex, markdown, markdown_code, terminal
from .steps import Derivation, Step, Value


@dataclass(frozen=True)
class Failure:
    """A file that could not be solved, with its one-line message."""

    file: str
    error: str


Outcome = Derivation | Failure


def decimal_text(value: Value, digits: int = 4) -> str:
    def one(x: float) -> str:
        return f"{x:.{digits}g}" if x != 0 else "0"

    if value.kind == "scalar":
        return one(value.decimal)
    inner = ", ".join(one(x) for x in value.decimal)
    return f"⟨{inner}⟩" if value.kind == "vector" else f"[{inner}]"


def shown(value: Value) -> str:
    """``exact ≈ decimal`` when the two read differently, else the value once."""
    if value.exact is None:
        err = f"   (error {value.error:.2g})" if value.error else ""
        return value.text + err
    if value.text != value.exact:  # the exact form is too long to show: text is its decimal
        return value.text
    approx = decimal_text(value)
    return value.text if approx == value.text else f"{value.text} ≈ {approx}"


def swatch_rgb(value: Value) -> tuple[int, int, int]:
    return tuple(round(255 * min(1.0, max(0.0, x))) for x in value.decimal)


# Terminal text ------------------------------------------------------------------------------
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
        parts.append(Text(terminal(out.title), style="bold underline"))
        meta = [out.file, f"model: {out.model}", f"precision: {out.precision}"]
        if out.source:
            meta.insert(1, out.source)
        parts.append(Text(terminal("  ·  ".join(meta)), style="dim"))
        if out.reading:
            parts.append(Text(f"Reading: {terminal(out.reading)}", style="italic"))
        for sentence in out.plan:
            parts.append(Text(sentence, style="cyan"))
        for number, step in enumerate(out.steps, start=1):
            parts.extend(step_text(number, step))
        parts.extend(answer_text(out))
    return Group(*parts)


def step_text(number: int, step: Step):
    from rich.text import Text

    head = Text(f"{number:>2}. {step.title}", style="bold")
    if step.skipped is not None:
        head.append(f": skipped, since {step.skipped}.", style="dim")
        return [head]
    line = Text("    " + step.formula)
    if step.inputs:
        line.append(" = " + step.inputs)
    line.append(" = ")
    line.append(shown(step.value), style="bold green")
    out = [head, line]
    out += [Text(f"    → {note}", style="yellow") for note in step.notes]
    return out


def answer_text(out: Derivation):
    from rich.text import Text

    final = out.value("I")
    r, g, b = swatch_rgb(final)
    line = Text("Colour on screen: ")
    line.append("      ", style=f"on rgb({r},{g},{b})")
    line.append(f"  I = {shown(final)}  (#{r:02x}{g:02x}{b:02x})", style="bold")
    lines = [Text(""), line]
    for key, ok in out.checks.items():
        want = "[" + ", ".join(f"{x:g}" for x in out.expected[key]) + "]"
        mark, style = ("✓ matches", "green") if ok else ("✗ differs from", "bold red")
        lines.append(Text(f"{mark} the expected {key} = {want}", style=style))
    return lines


# Markdown -------------------------------------------------------------------------------------
def math_of(step: Step) -> str:
    v = step.value
    exact_shown = v.exact_latex is not None and v.text == v.exact
    value = v.exact_latex if exact_shown else v.latex
    rhs = f"{step.formula_latex} = {value}"
    if exact_shown and decimal_text(v) != v.text:
        approx = decimal_text(v).replace("⟨", "\\langle ").replace("⟩", " \\rangle")
        rhs += r" \approx " + approx
    return rhs


def render_markdown(outcomes: list[Outcome]) -> str:
    lines = []
    for out in outcomes:
        if isinstance(out, Failure):
            lines += [f"> **Error:** {markdown(out.error)}", ""]
            continue
        if hasattr(out, "markdown"):  # a sweep or a sphere answer (scene.py)
            lines += [out.markdown()]
            continue
        lines += [f"## {markdown(out.title)}", ""]
        meta = [markdown_code(out.file)] + ([markdown(out.source)] if out.source else [])
        meta += [f"model: {out.model}", f"precision: {out.precision}"]
        lines += [" · ".join(meta), ""]
        if out.reading:
            lines += [f"> **Reading.** {markdown(out.reading)}", ""]
        lines += ["**Plan.** " + " ".join(out.plan), ""]
        for number, step in enumerate(out.steps, start=1):
            if step.skipped is not None:
                lines.append(f"{number}. **{step.title}:** skipped, since {step.skipped}.")
                continue
            lines.append(f"{number}. **{step.title}.** ${math_of(step)}$")
            pad = " " * len(f"{number}. ")  # a nested list under the item, not a lazy line
            if step.inputs:
                lines.append(f"{pad}- Numbers in: {step.inputs}.")
            lines += [f"{pad}- *{note}*" for note in step.notes]
        final = out.value("I")
        lines += ["", f"**Answer.** I = {shown(final)}, shown as `#{hexcode(final)}`.", ""]
    return "\n".join(lines).rstrip() + "\n"


def hexcode(value: Value) -> str:
    return "".join(f"{c:02x}" for c in swatch_rgb(value))


# LaTeX ----------------------------------------------------------------------------------------
def latex_text(text: str) -> str:
    """Text (user text included) as LaTeX that prints it: :func:`phongcalc.escape.latex`."""
    return latex(text)


def render_latex(outcomes: list[Outcome]) -> str:
    body = []
    for out in outcomes:
        if isinstance(out, Failure):
            body.append(rf"\paragraph{{Error.}} {latex_text(out.error)}")
            continue
        if hasattr(out, "latex"):  # a sweep or a sphere answer (scene.py)
            body.append(out.latex())
            continue
        body.append(rf"\section*{{{latex_text(out.title)}}}")
        meta = [out.file] + ([out.source] if out.source else []) + [f"model: {out.model}"]
        body.append(r"\noindent " + latex_text(" · ".join(meta)) + r"\par")
        if out.reading:
            body.append(
                r"\begin{quote}\textit{Reading.} " + latex_text(out.reading) + r"\end{quote}"
            )
        body.append(r"\noindent\textbf{Plan.} " + latex_text(" ".join(out.plan)))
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
            body.append(r"\[ " + math_of(step) + r" \]")
            if step.inputs:
                numbers = f"${step.inputs_latex}$" if step.inputs_latex else latex_text(step.inputs)
                body.append(r"{\small Numbers in: " + numbers + r".}\par")
            for note in step.notes:
                body.append(r"\textit{" + latex_text(note) + "}")
        body.append(r"\end{enumerate}")
        final = out.value("I")
        body.append(r"\noindent\textbf{Answer.} $I = " + (final.exact_latex or final.latex) + "$.")
    return "\n".join(
        [
            r"\documentclass{article}",
            r"\usepackage[utf8]{inputenc}",
            r"\usepackage{amsmath}",
            r"\usepackage[margin=2cm]{geometry}",
            r"\begin{document}",
            *body,
            r"\end{document}",
            "",
        ]
    )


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
    for i in light_indices:
        entry, entry_exact = {"index": i}, {}
        dropped = next((s.skipped for s in out.steps if s.light == i and s.key == "light"), None)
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
    obj["value"] = step.value.decimal
    obj["text"] = step.value.text
    if step.value.exact is not None:
        obj["exact"] = step.value.exact
    if step.value.error is not None:
        obj["error"] = step.value.error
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
