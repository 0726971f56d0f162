"""The explorer: the scene's inputs on the left, the live derivation, the picture and the checks.

A change (a nudge, a typed value, undo) gives a new :class:`~.model.Scene`; the float64
derivation and the picture are redrawn at once, and when the scene has rested for ``rest``
seconds the exact derivation is computed in a worker thread and shown, unless the scene has
changed meanwhile (each change bumps :attr:`ExploreApp.generation`; older results are dropped).
Everything the app shows comes from :mod:`.model`.
"""

from __future__ import annotations

import asyncio
import threading
from pathlib import Path

from rich.text import Text
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Vertical, VerticalScroll
from textual.widgets import Footer, RichLog, Static

from ..errors import PhongError
from . import model
from .widgets import AnswerScreen, Controls, FieldList, HalfBlocks, HelpScreen, SaveScreen

EXACT_LOCK = threading.Lock()  # one sympy computation at a time (sympy's caches are shared)


def trouble(exc: BaseException) -> str:
    """A computation's refusal as one line: the library's message, or the bug's type."""
    if isinstance(exc, PhongError):
        return str(exc)
    return f"internal error ({type(exc).__name__}: {exc}); please report this bug."


def update(static: Static, content) -> None:
    """Update a Static only when its content changes (an update lays the screen out again)."""
    if getattr(static, "_shown", None) != content:
        static.update(content)
        static._shown = content


class ExploreApp(App):
    """``phongcalc explore``: turn the knobs, watch the derivation, the colour and the sphere."""

    TITLE = "phongcalc explore"
    ENABLE_COMMAND_PALETTE = False
    CSS = """
    Screen { layout: horizontal; }
    #controls { width: 34; border-right: solid $primary-darken-2; padding: 0 1; }
    #main { width: 1fr; padding: 0 1; }
    #top { height: auto; max-height: 40%; }
    #question { height: auto; color: $text; margin-bottom: 1; }
    #derivation { height: 1fr; background: $background; }
    #status { height: auto; color: $text-muted; }
    #side { width: 48; border-left: solid $primary-darken-2; padding: 0 1; }
    #picture { height: auto; }
    #caption { height: auto; color: $text-muted; margin-bottom: 1; }
    #verdict { height: auto; }
    """
    BINDINGS = [
        Binding("ctrl+t", "answer", "answer"),
        Binding("ctrl+s", "save", "save"),
        Binding("ctrl+z", "undo", "undo"),
        Binding("ctrl+n", "next_question", "next question"),
        Binding("ctrl+r", "reopen", "reopen", show=False),
        Binding("f1", "help", "help"),
        Binding("ctrl+q", "quit", "quit"),
    ]

    def __init__(self, scene: model.Scene, rest: float | None = 0.25, preview_size: int = 32):
        super().__init__()
        self.scene = scene
        self.rest = rest  # seconds of rest before the exact derivation; None: float64 only
        self.preview_size = preview_size
        self.history: list[model.Scene] = []
        self.last_edit: str | None = None  # the field edited last: its edits undo as one
        self.generation = 0
        self.shown_precision: str | None = None
        self.derivation = None  # the derivation on screen
        self.settled_event = asyncio.Event()
        self.checked_event = asyncio.Event()  # set when a check's verdict is on screen
        self.last_report = None
        self.saved: Path | None = None
        self._rest_timer = None

    # Layout ---------------------------------------------------------------------------------
    def compose(self) -> ComposeResult:
        with Controls(id="controls"):
            yield FieldList(self, id="fields")
        with Vertical(id="main"):
            with VerticalScroll(id="top"):
                yield Static(id="question")
            yield Static(id="status")
            yield RichLog(id="derivation", wrap=True, markup=False, highlight=False, min_width=40)
        with Vertical(id="side"):
            yield HalfBlocks(id="sphere")
            yield Static(id="picture")
            yield Static(id="caption")
            yield Static(id="verdict")
        yield Footer()

    async def on_mount(self) -> None:
        await self.build_controls()
        self.redraw()

    async def build_controls(self) -> None:
        fields = self.query_one(FieldList)
        fields.show_scene(self.scene, keep_cursor=False)
        fields.focus()
        self.query_one("#question", Static).update(self.question_text())

    def question_text(self) -> Text:
        """The question: title, source and reading; for a lecture question, its place."""
        problem = self.scene.problem()
        text = Text(problem.title, style="bold")
        if problem.source:
            text.append(f"  ({problem.source})", style="dim")
        tour = [p.resolve() for p in model.lecture_problems()]
        here = Path(self.scene.origin).resolve()
        if here in tour:
            text.append(
                f"\nLecture question {tour.index(here) + 1} of {len(tour)} in problems/; "
                "ctrl+n for the next.",
                style="cyan",
            )
        if problem.reading:
            text.append(f"\nReading: {problem.reading}", style="italic")
        return text

    # The scene changes ----------------------------------------------------------------------
    @property
    def fields(self) -> FieldList:
        return self.query_one(FieldList)

    def commit(self, scene: model.Scene, field: model.Field | None) -> None:
        """Make ``scene`` current; edits of one field in a row are undone together."""
        if scene.data == self.scene.data:
            return
        key = field.id if field is not None else None
        if key is None or key != self.last_edit:
            self.history.append(self.scene)
        self.last_edit = key
        self.scene = scene
        self.redraw()

    def nudge_field(self, field: model.Field, steps: int, big: bool, typed: str | None) -> None:
        """Move the field (from the typed text, if it is a number); refusals show inline."""
        try:
            scene = self.scene.nudged(field, steps, big, typed)
        except PhongError as exc:
            self.fields.show_error(field, f"{exc} (not applied)")
            return
        self.fields.show_value(field, scene.text(field))
        self.commit(scene, field)

    def check_typing(self, field: model.Field, text: str) -> None:
        """While a value is typed: the loader's message at once, applied with enter."""
        try:
            self.scene.with_text(field, text)
        except PhongError as exc:
            self.fields.show_error(field, str(exc))
        else:
            self.fields.show_error(field, None)

    def type_field(self, field: model.Field, text: str) -> bool:
        """Apply a typed value; False (and the message inline) when the loader refuses it."""
        try:
            scene = self.scene.with_text(field, text)
        except PhongError as exc:
            self.fields.show_error(field, f"{exc} (not applied)")
            self.fields.show_value(field, self.scene.text(field))
            self.fields.show_error(field, f"{exc} (not applied)")
            return False
        self.fields.show_value(field, scene.text(field))
        self.commit(scene, field)
        return True

    def set_fields(self) -> None:
        """Every field shows the scene's value (after undo), with no message."""
        self.fields.show_scene(self.scene)

    # Redrawing ------------------------------------------------------------------------------
    def redraw(self) -> None:
        """float64 derivation and picture now; the exact derivation when the scene rests."""
        self.generation += 1
        self.settled_event.clear()
        problem = self.scene.problem()
        self.show_derivation(problem, "float64")
        self.show_picture(problem)
        if self._rest_timer is not None:
            self._rest_timer.stop()
            self._rest_timer = None
        if self.rest is None:
            self.settled_event.set()
        else:
            # (a timer of 0 s divides by zero in textual: the shortest rest is 1 ms)
            self._rest_timer = self.set_timer(max(self.rest, 1e-3), self.start_exact)

    def show_derivation(self, problem, precision: str, derivation=None, error=None) -> None:
        if derivation is None and error is None:
            try:
                derivation = model.derivation(problem, precision)
            except Exception as exc:  # noqa: BLE001 - shown in one line, the app goes on
                error = trouble(exc)
        status = Text()
        if error is not None:
            status.append(f"{precision}: {error}", style="bold red")
            if self.derivation is None:
                self.query_one("#derivation", RichLog).clear()
        else:
            self.derivation = derivation
            self.shown_precision = precision
            log = self.query_one("#derivation", RichLog)
            top = log.scroll_y  # keep the reader's place in the steps
            log.clear()
            log.write(model.derivation_text(derivation), scroll_end=False)
            log.scroll_to(y=top, animate=False)
            label = "exact (sympy)" if precision == "exact" else "float64"
            status.append(f"shown in {label}", style="bold")
            if precision != "exact" and self.rest is not None:
                status.append("; the exact derivation follows when the scene rests")
        if self.scene.edited:
            status.append("  ·  edited (the file's expected answers do not apply)", style="yellow")
        for warning in problem.warnings:
            status.append(f"\nwarning: {warning}", style="yellow")
        update(self.query_one("#status", Static), status)

    def show_picture(self, problem) -> None:
        sphere = self.query_one("#sphere", HalfBlocks)
        try:
            pic = model.picture(problem, self.preview_size, width=38, text=False)
            body, caption = pic.text, pic.caption
        except Exception as exc:  # noqa: BLE001
            pic, body, caption = None, "", f"no picture: {trouble(exc)}"
        if pic is not None and pic.rgb is not None:  # a sphere: painted by its widget
            sphere.show(pic.rgb, pic.marked)
            body = ""
        else:
            sphere.clear()
        update(self.query_one("#picture", Static), body)
        update(self.query_one("#caption", Static), Text(caption))

    def start_exact(self) -> None:
        self._rest_timer = None
        generation, problem = self.generation, self.scene.problem()
        self.run_worker(
            lambda: self.exact_job(generation, problem), thread=True, group="exact"
        )

    def exact_job(self, generation: int, problem) -> None:
        with EXACT_LOCK:
            if generation != self.generation:  # the scene moved on while this one waited
                return
            try:
                result, error = model.derivation(problem, "exact"), None
            except Exception as exc:  # noqa: BLE001
                result, error = None, trouble(exc)
        self.call_from_thread(self.exact_done, generation, problem, result, error)

    def exact_done(self, generation: int, problem, result, error) -> None:
        if generation != self.generation:  # stale: the scene changed while it was computed
            return
        self.show_derivation(problem, "exact", result, error)
        self.settled_event.set()

    async def settled(self) -> None:
        """Wait until the current scene's last derivation is on screen (for tests)."""
        while True:
            generation = self.generation
            await self.settled_event.wait()
            if generation == self.generation:
                return

    # Keys -----------------------------------------------------------------------------------
    def action_undo(self) -> None:
        if not self.history:
            self.notify("Nothing to undo.")
            return
        self.scene = self.history.pop()
        self.last_edit = None
        self.set_fields()
        self.redraw()

    def action_help(self) -> None:
        self.push_screen(HelpScreen())

    def action_answer(self) -> None:
        self.push_screen(AnswerScreen(), self.check_typed)

    def check_typed(self, text: str | None) -> None:
        if text is None or not text.strip():
            return
        verdict = self.query_one("#verdict", Static)
        verdict.update(Text("checking …", style="dim"))
        problem = self.scene.problem()
        generation = self.generation
        self.checked_event = asyncio.Event()
        self.run_worker(lambda: self.check_job(problem, text, generation), thread=True,
                        group="check")

    def check_job(self, problem, text: str, generation: int) -> None:
        with EXACT_LOCK:
            try:
                report = model.check_answer(problem, text)
                body = model.report_text(report)
            except Exception as exc:  # noqa: BLE001
                report, body = None, Text(trouble(exc), style="bold red")
        self.call_from_thread(self.check_done, report, body, generation)

    def check_done(self, report, body, generation: int) -> None:
        self.last_report = report
        if generation != self.generation:
            body = Text.assemble(body, Text("(for the scene before your last change)", "dim"))
        self.query_one("#verdict", Static).update(body)
        self.checked_event.set()

    def action_save(self) -> None:
        stem = Path(self.scene.origin).stem
        self.push_screen(SaveScreen(f"{stem}-explored.toml", self.save_to))

    def save_to(self, text: str) -> str | None:
        """Save the scene; the refusal's message, or None when written."""
        try:
            path = model.save_scene(self.scene, text.strip())
        except Exception as exc:  # noqa: BLE001
            return trouble(exc)
        self.saved = path
        self.notify(f"Saved {path}.")
        return None

    async def action_next_question(self) -> None:
        tour = model.lecture_problems()
        if not tour:
            self.notify("No problems/q*.toml here to step through.", severity="warning")
            return
        here = Path(self.scene.origin).resolve()
        resolved = [p.resolve() for p in tour]
        k = resolved.index(here) + 1 if here in resolved else 0
        await self.open_file(tour[k % len(tour)])

    async def action_reopen(self) -> None:
        await self.open_file(Path(self.scene.origin))

    async def open_file(self, path: Path) -> None:
        try:
            scene = model.Scene.open(path)
        except PhongError as exc:
            self.notify(str(exc), severity="error")
            return
        self.scene = scene
        self.history.clear()
        self.last_edit = None
        self.derivation = None
        await self.build_controls()
        self.query_one("#verdict", Static).update("")
        self.redraw()
