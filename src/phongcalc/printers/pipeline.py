"""The shader pipeline's records in every format: a triangle's modes, a derivation's eye space.

Mixins of the format printers (``class TextPrinter(Printer, …, PipelineText)``), one per
format: each prints a :class:`~phongcalc.explain.triangle.TriangleAnswer` as its derivations in
order (each by the printer's own derivation method) and the sentences that compare them.
:func:`transform_object` and :func:`shading_object` are the JSON values ``transform`` and
``shading`` (docs/json.md).
"""

from __future__ import annotations

from phongcalc.printers.escape import latex as latex_text
from phongcalc.printers.escape import markdown as markdown_text
from phongcalc.printers.escape import terminal


def step_values(out, key: str) -> list:
    return [s for s in out.steps if s.key == key and s.value is not None]


def transform_object(out) -> dict | None:
    """``transform: {model_view, normal_matrix, eye_space: {P, N, V, lights: [{L}]}}`` of a
    derivation with eye-space steps (None without them); exact forms under ``exact``."""
    first = {key: (step_values(out, key) or [None])[0] for key in
             ("model_view", "normal_matrix", "P_eye", "N_eye", "V_eye", "N_by_M", "I_by_M")}
    if first["model_view"] is None:
        return None
    lights = []
    for s in step_values(out, "L_eye"):
        entry = {"position" if "position" in s.form else "L": s.value.decimal}
        L = out.value("L", s.light)  # a point light's L = position − P, in eye space
        entry["L"] = L.decimal if L is not None else s.value.decimal
        lights.append(entry)
    obj = {
        "model_view": first["model_view"].value.decimal,
        "normal_matrix": first["normal_matrix"].value.decimal,
        "eye_space": {"P": first["P_eye"].value.decimal, "N": first["N_eye"].value.decimal,
                      "V": first["V_eye"].value.decimal, "lights": lights},
        "exact": {key: first[key].value.exact_code for key in ("model_view", "normal_matrix")},
    }
    if first["N_by_M"] is not None:  # a non-uniform scale: the normal M itself gives
        obj["N_by_model_view"] = first["N_by_M"].value.decimal
        obj["I_by_model_view"] = first["I_by_M"].value.decimal
    return obj


def shading_object(answer) -> dict:
    """``shading: {flat: {I, I_unclamped}, gouraud: {…, vertex_colours}, phong: {…, N_hat}}``,
    only the modes asked."""
    obj = {}
    for mode in answer.modes:
        d = answer.mode(mode)
        entry = {"I": d.value("I").decimal}
        entry["I_unclamped"] = d.value("gouraud" if mode == "gouraud" else "I_unclamped").decimal
        if mode == "gouraud":
            entry["vertex_colours"] = [v.value("I_unclamped").decimal for v in answer.vertices]
        if mode == "phong":
            entry["N_hat"] = d.value("N_hat").decimal
        obj[mode] = entry
    return obj


class PipelineText:
    def _print_TriangleAnswer(self, answer):
        from rich.console import Group
        from rich.text import Text

        p = answer.problem
        meta = [p.path] + ([p.source] if p.source else [])
        meta += [f"model: {p.model}", f"precision: {answer.precision}"]
        parts = [Text(terminal(p.title), style="bold underline"),
                 Text(terminal("  ·  ".join(meta)), style="dim")]
        if p.reading:
            parts.append(Text(f"Reading: {terminal(p.reading)}", style="italic"))
        for message in answer.warnings:
            parts.append(Text(f"Warning: {terminal(message)}", style="yellow"))
        for label, d in answer.derivations():
            parts += [Text(""), Text(f"— {label} —", style="bold magenta")]
            parts.append(self.renderable(d))
        parts.append(Text(""))
        for sentence in answer.comparison:
            parts.append(Text(sentence, style="cyan"))
        return Group(*parts)  # the [expected] checks: under the mode's own derivation


class PipelineMarkdown:
    def _print_TriangleAnswer(self, answer) -> str:
        p = answer.problem
        lines = [f"# {markdown_text(p.title)}", ""]
        if p.reading:
            lines += [f"> **Reading.** {markdown_text(p.reading)}", ""]
        for message in answer.warnings:
            lines += [f"> **Warning.** {markdown_text(message)}", ""]
        for _, d in answer.derivations():
            lines.append(self.derivation(d))
        lines += ["## The modes compared", ""]
        lines += [f"- {markdown_text(s)}" for s in answer.comparison]
        return "\n".join(lines).rstrip() + "\n"


class PipelineLatex:
    def _print_TriangleAnswer(self, answer) -> str:
        p = answer.problem
        body = [rf"\section*{{{latex_text(p.title)}}}"]
        if p.reading:
            body.append(r"\begin{quote}\textit{Reading.} " + latex_text(p.reading) + r"\end{quote}")
        for message in answer.warnings:
            body.append(r"\par\noindent\textbf{Warning.} " + latex_text(message))
        for _, d in answer.derivations():
            body.append(self.derivation(d).replace(r"\section*", r"\subsection*", 1))
        body.append(r"\subsection*{The modes compared}")
        body += [r"\noindent " + latex_text(s) + r"\par" for s in answer.comparison]
        return "\n".join(body)


class PipelineJson:
    def _print_TriangleAnswer(self, answer) -> dict:
        checked_mode = answer.mode(
            "phong" if answer.problem.triangle.shading == "all" else answer.problem.triangle.shading
        )
        obj = self.object(checked_mode)
        obj["title"] = answer.problem.title
        obj["kind"] = "triangle"
        tri = answer.problem.triangle
        obj["triangle"] = {
            "positions": [[float(x) for x in p] for p in tri.positions],
            "normals": [[float(x) for x in n] for n in tri.normals],
            "at": [float(w) for w in tri.at],
            "shading": tri.shading,
        }
        obj["shading"] = shading_object(answer)
        obj["comparison"] = list(answer.comparison)
        obj["derivations"] = [{"at": label, **self.object(d)} for label, d in answer.derivations()]
        obj.pop("expected", None)
        obj.pop("matches_expected", None)
        if answer.checks:
            obj["expected"] = {k: list(v) for k, v in answer.expected.items()}
            obj["matches_expected"] = all(answer.checks.values())
        obj["warnings"] = list(answer.warnings) + obj.get("warnings", [])
        return obj
