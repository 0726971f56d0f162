"""The explorer: the scene's inputs on the left, the live derivation, the picture and the checks.

A change (a nudge, a typed value, undo) gives a new :class:`~.model.Scene` and bumps
:attr:`ExploreApp.generation`. The field shows its value at once; the float64 derivation is
redrawn once for all the changes queued meanwhile (a held key's repeats are coalesced into one
redraw, the scene as it is then); the sphere preview is computed in a worker thread (at most
one at a time; a newer result replaces an older one on screen, never the other way round);
and when the scene has rested for ``rest`` seconds the exact derivation is computed in a
worker thread and shown, unless the scene has changed meanwhile (stale results are dropped).
Everything the app shows comes from :mod:`.model` and :mod:`.views`.
"""

from __future__ import annotations

import asyncio
import contextlib
import html
import re
import threading
from concurrent.futures import CancelledError
from pathlib import Path

from rich.text import Text
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Vertical, VerticalScroll
from textual.widgets import Static

from phongcalc.errors import PhongError
from phongcalc.explore import model, views
from phongcalc.explore.widgets import (
    ANSWER_HINT,
    SAVE_HINT,
    Controls,
    DerivationView,
    FieldList,
    HalfBlocks,
    HelpPanel,
    Prompt,
    half_block_rows,
)
from phongcalc.printers.numbers import svg_length

EXACT_LOCK = threading.Lock()  # one sympy computation at a time (sympy's caches are shared)


def trouble(exc: BaseException) -> str:
    """A computation's refusal as one line: the library's message, or the bug's type."""
    if isinstance(exc, PhongError):
        return str(exc)
    return f"internal error ({type(exc).__name__}: {exc}); please report this bug."


def update(static: Static, content) -> None:
    """Update a Static only when its content changes; lay the screen out again only when its
    number of lines does (a status or a chart that keeps its height is only repainted)."""
    shown = getattr(static, "_shown", None)
    if shown != content:
        def lines(c):
            return None if c is None else str(getattr(c, "plain", c)).count("\n")

        static.update(content, layout=shown is None or lines(shown) != lines(content))
        static._shown = content


SVG_TEXT = re.compile(r'(<text [^>]*?textLength=")([0-9.]+)("[^>]*>)([^<]*)(</text>)')


def svg_in_cells(svg: str) -> str:
    """A screenshot whose texts are as wide as the cells they fill.

    rich's SVG export sizes each run of text by its characters (``textLength`` = width ×
    ``len``) but places the next run by cells, so a run with a combining mark (the hat of N̂,
    L̂, R̂, V̂: one cell, two characters) is drawn a cell too wide, over the space after it:
    "√8 = ⟨" read "√8= ⟨" in the snapshots. Here each run is sized by its cells.
    """
    from rich.cells import cell_len

    def fix(m: re.Match) -> str:
        text = html.unescape(m[4])
        chars, cells = len(text), cell_len(text)
        if not chars or chars == cells:
            return m[0]
        length = svg_length(float(m[2]) * cells / chars)
        return f"{m[1]}{length}{m[3]}{m[4]}{m[5]}"

    return SVG_TEXT.sub(fix, svg)


# The keys in one line, as wide as the layout allows (the help, f1, lists them all).
KEY_LINE = ("ctrl+t answer · ctrl+s save · ctrl+z undo · ctrl+n next question · PgUp PgDn "
            "scroll · f1 help · ctrl+q quit")
KEY_LINE_NARROW = "f1 help · f2 picture · ctrl+t answer · ctrl+z undo · PgUp PgDn · ctrl+q quit"
NARROW = 110  # columns: below, the derivation and the picture take turns (f2)
SIDE = 33  # the picture's columns beside the derivation (#side's width, less its frame)
FIELDS_NARROW = 28  # below NARROW: the columns of the fields (#controls' width, with its frame)


class ExploreApp(App):
    """``phongcalc explore``: turn the knobs, watch the derivation, the colour and the sphere.

    From :data:`NARROW` columns on: the fields, the question and derivation with the colour
    pinned under it, the picture. Narrower (80×24, say) the fields and the derivation, and f2
    shows the picture in the derivation's place.
    """

    TITLE = "phongcalc explore"
    ENABLE_COMMAND_PALETTE = False
    CSS = """
    Screen { layout: horizontal; }
    #controls { width: 32; border-right: solid $primary-darken-2; padding: 0 1; }
    #main { width: 1fr; padding: 0 1; }
    #top { height: auto; max-height: 30%; }
    #question { height: auto; color: $text; margin-bottom: 1; }
    #derivation { height: 1fr; background: $background; }
    #status { height: auto; color: $text-muted; }
    #colour { height: auto; border-top: solid $primary-darken-2; }
    #verdict { height: auto; max-height: 50%; display: none; }
    #side { width: 36; border-left: solid $primary-darken-2; padding: 0 1; }
    #picture { height: auto; }
    #caption { height: auto; color: $text-muted; margin-bottom: 1; }
    #keys { dock: bottom; height: 1; width: 100%; background: $panel; color: $text-muted; }
    .-narrow #controls { width: 28; }
    .-narrow #top { max-height: 3; }
    .-narrow #colour { border-top: none; }
    .-narrow #question { margin-bottom: 0; }
    .-narrow #side { display: none; width: 1fr; border-left: none; }
    .-narrow.-picture #side { display: block; }
    .-narrow.-picture #main { display: none; }
    """
    BINDINGS = [
        Binding("ctrl+t", "answer", "answer"),
        Binding("ctrl+s", "save", "save"),
        Binding("ctrl+z", "undo", "undo"),
        Binding("ctrl+n", "next_question", "next question"),
        Binding("ctrl+r", "reopen", "reopen", show=False),
        Binding("pageup", "scroll_derivation('page_up')", "scroll up", show=False),
        Binding("pagedown", "scroll_derivation('page_down')", "scroll down", show=False),
        Binding("f2", "picture", "picture", show=False),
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
        self.generation = 0  # bumped by every change of the scene
        self.shown_generation = 0  # the scene's generation whose derivation is on screen
        self.picture_generation = 0  # and whose picture is
        self.shown_precision: str | None = None
        self.derivation = None  # the derivation on screen
        self.picture: views.Picture | None = None  # and the picture
        self._redraw_pending = False
        self._picture_busy = False
        self.progress = asyncio.Event()  # set whenever a derivation or a picture lands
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
            yield HelpPanel(id="help")
            yield DerivationView(id="derivation")
            yield Static(id="colour")
            yield Static(id="verdict")
            yield Prompt(id="prompt")
        with Vertical(id="side"):
            yield HalfBlocks(id="sphere")
            yield Static(id="picture")
            yield Static(id="caption")
        # The keys in one line: textual's Footer recomposes itself at every change of focus
        # (a prompt opening, the help), which costs the explorer a frame of a second.
        yield Static(KEY_LINE, id="keys", markup=False)

    @property
    def narrow(self) -> bool:
        """True below :data:`NARROW` columns: the derivation and the picture take turns."""
        return self.has_class("-narrow")

    def on_resize(self, event) -> None:
        narrow = event.size.width < NARROW
        if narrow != self.narrow:
            self.set_class(narrow, "-narrow")
            self.part("#keys").update(KEY_LINE_NARROW if narrow else KEY_LINE)
            self.show_colour()
            if self.picture_generation:  # a sweep's chart is as wide as its pane: drawn anew
                self.picture_generation = -1
                self.start_picture()

    def show_colour(self) -> None:
        """The colour on screen under the derivation (and the file's checks, where there is
        room: they are at the derivation's end too)."""
        if self.derivation is not None:
            update(self.part("#colour"), views.colour_part(self.derivation, not self.narrow))

    def action_picture(self) -> None:
        """f2: the picture in the derivation's place, and back (on a narrow terminal)."""
        if not self.narrow:
            self.notify("The picture is on the right; f2 swaps it in below 110 columns.")
            return
        self.toggle_class("-picture")

    def action_scroll_derivation(self, how: str) -> None:
        """PageUp, PageDown, Home, End: scroll the derivation (shown first if the picture was)."""
        view = self.part("#derivation")
        scroll = {"page_up": view.scroll_page_up, "page_down": view.scroll_page_down,
                  "home": view.scroll_home, "end": view.scroll_end}[how]
        if self.has_class("-picture"):  # the view has no size until it is laid out again
            self.remove_class("-picture")
            self.call_after_refresh(scroll, animate=False)
        else:
            scroll(animate=False)

    @property
    def open(self) -> bool:
        """False once the app is closing (a worker's late result is then dropped)."""
        return self._running and bool(self.screen_stack)

    def from_thread(self, callback, *args) -> None:
        """Hand a worker thread's result to the app; dropped if the app closed meanwhile."""
        with contextlib.suppress(RuntimeError, CancelledError):
            self.call_from_thread(callback, *args)

    def part(self, selector: str):
        """A widget of the main screen, even while a dialog is on top of it."""
        return self.screen_stack[0].query_one(selector)

    async def on_mount(self) -> None:
        await self.build_controls()
        self.redraw()
        self.redraw_now()

    async def build_controls(self) -> None:
        fields = self.part("#fields")
        fields.show_scene(self.scene, keep_cursor=False)
        fields.focus()
        self.part("#question").update(self.question_text())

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
                "ctrl+n for the next; every question, read and solved: docs/lecture.md.",
                style="cyan",
            )
        if problem.reading:
            text.append(f"\nReading: {problem.reading}", style="italic")
        return text

    # The scene changes ----------------------------------------------------------------------
    @property
    def fields(self) -> FieldList:
        return self.part("#fields")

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
        """The scene changed: redraw its float64 derivation and picture once the changes
        queued now are in, and the exact derivation when it rests."""
        self.generation += 1
        self.settled_event.clear()
        if self._rest_timer is not None:
            self._rest_timer.stop()
            self._rest_timer = None
        if not self._redraw_pending:
            self._redraw_pending = True
            self.call_later(self.redraw_now)  # after the keys already queued: one redraw

    def redraw_now(self) -> None:
        if not self._redraw_pending:
            return
        self._redraw_pending = False
        problem = self.scene.problem()
        self.show_derivation(problem, "float64")
        self.shown_generation = self.generation
        # The picture after the derivation is painted: its thread would slow that frame.
        self.call_after_refresh(self.start_picture)
        if self.rest is None:
            self.settled_event.set()
        else:
            # (a timer of 0 s divides by zero in textual: the shortest rest is 1 ms)
            self._rest_timer = self.set_timer(max(self.rest, 1e-3), self.start_exact)
        self.progress.set()

    def show_derivation(self, problem, precision: str, derivation=None, error=None) -> None:
        if derivation is None and error is None:
            try:
                derivation = views.derivation(problem, precision)
            except Exception as exc:  # noqa: BLE001 - shown in one line, the app goes on
                error = trouble(exc)
        status = Text()
        view = self.part("#derivation")
        if error is not None:
            status.append(f"{precision}: {error}", style="bold red")
            if self.derivation is None:
                view.clear()
        else:
            self.derivation = derivation
            self.shown_precision = precision
            view.show(views.derivation_parts(derivation))
            self.show_colour()
            label = "exact (sympy)" if precision == "exact" else "float64"
            status.append(f"shown in {label}", style="bold")
            if precision != "exact" and self.rest is not None:
                status.append("; the exact derivation follows when the scene rests")
        if self.scene.edited:
            status.append("  ·  edited (the file's expected answers do not apply)", style="yellow")
        for warning in problem.warnings:
            status.append(f"\nwarning: {warning}", style="yellow")
        update(self.part("#status"), status)

    def start_picture(self) -> None:
        """The current scene's picture, computed in a worker thread, one at a time."""
        if self._picture_busy or self.picture_generation == self.generation:
            return
        self._picture_busy = True
        generation, problem, width = self.generation, self.scene.problem(), self.chart_width()
        self.run_worker(lambda: self.picture_job(generation, problem, width), thread=True,
                        group="picture")

    def chart_width(self) -> int:
        """A sweep's chart's columns: its pane's, less 14 for its axis and labels."""
        pane = self.size.width - FIELDS_NARROW - 2 if self.narrow else SIDE
        return max(16, pane - 14)

    def picture_job(self, generation: int, problem, width: int) -> None:
        try:
            pic = views.picture(problem, self.preview_size, width=width, text=False)
            rows = half_block_rows(pic.rgb, pic.marked) if pic.rgb is not None else None
            error = None
        except Exception as exc:  # noqa: BLE001
            pic, rows, error = None, None, f"no picture: {trouble(exc)}"
        self.from_thread(self.picture_done, generation, pic, rows, error, width)

    def picture_done(self, generation: int, pic, rows, error, width: int) -> None:
        self._picture_busy = False
        if not self.open:
            return
        if generation > self.picture_generation:  # newer than the one shown: show it
            self.picture = pic
            self.show_picture(pic, rows, error)
            self.picture_generation = generation
            self.progress.set()
        if width != self.chart_width():  # the layout changed meanwhile: drawn again for it
            self.picture_generation = -1
        if self.picture_generation != self.generation:  # the scene (or pane) moved on
            self.start_picture()

    def show_picture(self, pic, rows, error) -> None:
        sphere = self.part("#sphere")
        if error is not None:
            body, caption = "", error
        else:
            body, caption = pic.text, pic.caption
        if rows is not None:  # a sphere: painted by its widget
            sphere.show_rows(rows)
            body = ""
        elif sphere.rows:
            sphere.clear()
        update(self.part("#picture"), body)
        update(self.part("#caption"), Text(caption))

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
                result, error = views.derivation(problem, "exact"), None
            except Exception as exc:  # noqa: BLE001
                result, error = None, trouble(exc)
        self.from_thread(self.exact_done, generation, problem, result, error)

    def exact_done(self, generation: int, problem, result, error) -> None:
        if generation != self.generation or not self.open:  # stale: the scene changed meanwhile
            return
        self.show_derivation(problem, "exact", result, error)
        self.settled_event.set()
        self.progress.set()

    async def settled(self) -> None:
        """Wait until the current scene's last derivation and its picture are on screen."""
        while True:
            self.progress.clear()
            generation = self.generation
            if (self.settled_event.is_set() and self.shown_generation == generation
                    and self.picture_generation == generation):
                return
            await self.progress.wait()

    def export_screenshot(self, *, title: str | None = None, simplify: bool = False) -> str:
        """The screen as SVG (textual's), with each text as wide as its cells."""
        return svg_in_cells(super().export_screenshot(title=title, simplify=simplify))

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
        panel = self.part("#help")
        if panel.is_open:
            panel.action_close()
        else:
            panel.open()

    def action_answer(self) -> None:
        self.part("#prompt").ask("answer", "Your answer for the scene as it is now:",
                                 ANSWER_HINT, "", self.check_typed)

    def check_typed(self, text: str | None) -> None:
        if text is None or not text.strip():
            return None
        verdict = self.part("#verdict")
        verdict.update(Text("checking …", style="dim"))
        verdict.display = True
        problem = self.scene.problem()
        generation = self.generation
        self.checked_event = asyncio.Event()
        self.run_worker(lambda: self.check_job(problem, text, generation), thread=True,
                        group="check")

    def check_job(self, problem, text: str, generation: int) -> None:
        with EXACT_LOCK:
            try:
                report = views.check_answer(problem, text)
                body = views.report_text(report)
            except Exception as exc:  # noqa: BLE001
                report, body = None, Text(trouble(exc), style="bold red")
        self.from_thread(self.check_done, report, body, generation)

    def check_done(self, report, body, generation: int) -> None:
        if not self.open:
            return
        self.last_report = report
        if generation != self.generation:
            body = Text.assemble(body, Text("(for the scene before your last change)", "dim"))
        self.part("#verdict").update(body)
        self.checked_event.set()

    def action_save(self) -> None:
        stem = Path(self.scene.origin).stem
        self.part("#prompt").ask("save", "Save the scene as a problem file:", SAVE_HINT,
                                 f"{stem}-explored.toml", self.save_to)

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
        self.remove_class("-picture")
        self.part("#derivation").scroll_home(animate=False)  # a new question from its top
        await self.build_controls()
        self.part("#verdict").update("")
        self.part("#verdict").display = False
        self.redraw()
