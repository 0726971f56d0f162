"""Markdown: handouts and Jupyter's rich display.

One ``_print_<Record>`` method per record; several outcomes (``solve`` of several files) are
one document. A sweep's or a sphere's handout names its figure when the printer is given
``figures`` (id(answer) → file name, :func:`phongcalc.printers.handout.write_figures`).
"""

from __future__ import annotations

from phongcalc.printers.base import Printer
from phongcalc.printers.escape import markdown, markdown_code, markdown_url
from phongcalc.printers.formulas import formula, inputs
from phongcalc.printers.handout import handout_digits, in_digits, out_point, scene_lines
from phongcalc.printers.homework import HomeworkMarkdown
from phongcalc.printers.numbers import g4, triple_text
from phongcalc.printers.pipeline import PipelineMarkdown
from phongcalc.printers.shown import hexcode, relation, to_digits, value_latex
from phongcalc.printers.tables import TablesMarkdown


def markdown_text(text: str) -> str:
    """User text in Markdown: no raw HTML, no markup of its own (:func:`escape.markdown`)."""
    return markdown(text)


def math_of(step, with_inputs: bool = True, rounded: bool = False) -> str:
    """The step as one formula: its symbols, the numbers put in (``≈`` them where
    ``rounded``), and its value (LaTeX)."""
    filled = inputs(step, latex=True) if with_inputs else ""
    rel = r"\approx" if rounded else "="
    numbers = f" {rel} {filled}" if filled else ""
    return f"{formula(step, latex=True)}{numbers} {value_latex(step.value)}"


def picture_meta(p, precision: str) -> str:
    meta = [markdown_code(p.path)]
    meta += [markdown_text(p.source)] if p.source else []
    return " · ".join(meta + [f"model: {p.model}", f"precision: {precision}"])


class MarkdownPrinter(Printer, HomeworkMarkdown, TablesMarkdown, PipelineMarkdown):
    """The markdown printer: one ``_print_<Record>`` method per record it prints."""

    format = "markdown"

    def _print_Outcomes(self, outcomes) -> str:
        return "\n".join(self.doprint(out) for out in outcomes).rstrip() + "\n"

    def _print_Failure(self, failure) -> str:
        return f"> **Error:** {markdown_text(failure.error)}\n"

    def _print_Derivation(self, out) -> str:
        return self.derivation(out)

    def derivation(self, out, heading: bool = True, digits: int | None = None) -> str:
        """One derivation as Markdown; without ``heading`` only its plan, steps and answer;
        with ``digits`` its numbers to that many digits (:func:`handout.in_digits`)."""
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
        for note in out.notes:
            lines += [f"*Digits.* {markdown_text(note)}", ""]
        for number, step in enumerate(out.steps, start=1):
            if step.skipped is not None:
                lines.append(f"{number}. **{step.title}:** skipped, since {step.skipped}.")
                continue
            rounded = False
            if digits:
                step, rounded = in_digits(step, digits)
            lines.append(f"{number}. **{step.title}.** ${math_of(step, rounded=rounded)}$")
            pad = " " * len(f"{number}. ")  # a nested list under the item, not a lazy line
            lines += [f"{pad}- *{note}*" for note in step.notes]
        final = out.value("I") if not digits else to_digits(out.value("I"), digits)
        lines += ["", f"**Answer.** I {relation(final)}, shown as `#{hexcode(final)}`.", ""]
        return "\n".join(lines)

    def handout(self, answer, table: list[str]) -> str:
        """Title, meta, reading, scene, plan, figure, ``table``, each key point's derivation."""
        p = answer.problem
        figure = (self.settings.get("figures") or {}).get(id(answer))
        lines = [f"## {markdown_text(p.title)}", ""]
        lines += [picture_meta(p, f"{answer.picture_precision} (the batch path)"), ""]
        if p.reading:
            lines += [f"> **Reading.** {markdown_text(p.reading)}", ""]
        lines += ["**Scene.** " + markdown_text(" ".join(scene_lines(answer))), ""]
        lines += ["**Plan.** " + markdown_text(" ".join(answer.plan)), ""]
        if figure:
            lines += [f"![{markdown_text(p.title)}]({markdown_url(figure)})", ""]
        lines += [*table, ""]
        for label, d in answer.derivations():
            lines += [f"### At {markdown_text(label)}", ""]
            lines += [self.derivation(d, heading=False, digits=handout_digits(answer))]
        checks = [""] if answer.checks else []
        for key, ok in answer.checks.items():
            mark = "✓ matches" if ok else "✗ differs from"
            checks.append(f"- {mark} the expected {key} = {triple_text(answer.expected[key])}")
        lines += checks
        return "\n".join(lines).rstrip() + "\n"

    def _print_SweepAnswer(self, answer) -> str:
        axis = answer.run.axis or "s"
        lines = [f"| key point | {axis} | value | note |", "|---|---|---|---|"]
        for kp in answer.points:
            where = g4(kp.x) + (f" … {g4(kp.until)}" if kp.until is not None else "")
            value = "" if kp.value is None else g4(kp.value)
            lines.append(f"| {kp.name} | {where} | {value} | {markdown_text(kp.text)} |")
        return self.handout(answer, lines)

    def _print_SphereAnswer(self, answer) -> str:
        from phongcalc.printers.text import pixel_text

        lines = ["| pixel | I | where | analytic |", "|---|---|---|---|"]
        for name, px, a in answer.rows():
            lines.append(
                f"| {name} | {triple_text(px.I_unclamped)} | "
                f"{pixel_text(answer.problem.model, px)} | "
                f"{triple_text(a.I_unclamped)} ({a.verdict}: {a.why}) |"
            )
        return self.handout(answer, lines)

    def _print_Listing(self, listing) -> str:
        from phongcalc.printers.text import LISTING_HEAD, lecture_pointer, listing_cells

        def cell(text: str) -> str:
            return markdown(text).replace("|", "\\|")

        lines = [f"## Problems in {markdown_code(listing.folder)}", ""]
        lines += ["| " + " | ".join(LISTING_HEAD) + " |", "|" + "---|" * len(LISTING_HEAD)]
        for row in listing.rows:
            file, *rest = listing_cells(row)
            lines.append("| " + " | ".join([markdown_code(file), *map(cell, rest)]) + " |")
        for message in listing.errors:
            lines += ["", f"> **Error:** {markdown(message)}"]
        pointer = lecture_pointer(listing)
        if pointer is not None:
            lines += ["", markdown(pointer)]
        return "\n".join(lines) + "\n"
