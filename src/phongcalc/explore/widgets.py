"""The explorer's widgets: a field per input, and the answer, save and help screens."""

from __future__ import annotations

from functools import lru_cache

from rich.cells import cell_len
from rich.color import Color as RichColor
from rich.console import Console
from rich.segment import Segment
from rich.style import Style
from rich.text import Text
from textual import events
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical, VerticalScroll
from textual.geometry import Region, Size
from textual.scroll_view import ScrollView
from textual.strip import Strip
from textual.widget import Widget
from textual.widgets import Input, Label, Static

from phongcalc.explore.model import Field

# The keys, for the footer and the help screen: (key, what it does).
KEYS = (
    ("↑ ↓, tab", "the previous or next field"),
    ("← →", "nudge the field's number (n moves on a log scale; model and switches flip)"),
    ("shift+← →", "nudge ten times as far (a colour by 0.25, n by a decade)"),
    ("type, enter", "a value of your own, checked as a problem file's is (escape drops it)"),
    ("ctrl+t", "type an answer: check says right or wrong, and why"),
    ("ctrl+s", "save the scene as a problem file"),
    ("ctrl+z", "undo the last change"),
    ("ctrl+n", "the lecture's next question (problems/q*.toml in order)"),
    ("ctrl+r", "reopen the file as it was"),
    ("PgUp PgDn", "scroll the derivation a page up or down"),
    ("Home End", "the derivation's first step, or its end"),
    ("f2", "below 110 columns: the picture (and back to the derivation)"),
    ("f1", "this help (↑ ↓ PgUp PgDn scroll it)"),
    ("ctrl+q", "quit"),
)


class FieldList(Widget, can_focus=True):
    """Every input of the scene as one list: a cursor, values, and the loader's messages inline.

    One widget, not one per field, so a scene of 30 inputs lays out and redraws at once. ↑/↓
    (tab) move the cursor, ←/→ nudge, typing edits the value under the cursor (enter applies,
    escape drops it). The app does the nudging and validating (through the model) and tells
    the list what to show.
    """

    DEFAULT_CSS = """
    FieldList { height: auto; width: 1fr; }
    """
    BINDINGS = [
        Binding("up,shift+tab", "move(-1)", "previous field", show=False),
        Binding("down,tab", "move(1)", "next field", show=False),
        Binding("right", "nudge(1, False)", "nudge up", show=False),
        Binding("left", "nudge(-1, False)", "nudge down", show=False),
        Binding("shift+right,shift+up", "nudge(1, True)", "nudge up ×10", show=False),
        Binding("shift+left,shift+down", "nudge(-1, True)", "nudge down ×10", show=False),
        Binding("enter", "enter", "apply", show=False),
        Binding("escape", "cancel", "cancel typing", show=False),
        Binding("backspace", "backspace", "delete", show=False),
        # The derivation's scrolling: bound here too, so that the field list's own scrolling
        # container (which binds these keys) never takes them first.
        Binding("pageup", "app.scroll_derivation('page_up')", "scroll up", show=False),
        Binding("pagedown", "app.scroll_derivation('page_down')", "scroll down", show=False),
        Binding("home", "app.scroll_derivation('home')", "first step", show=False),
        Binding("end", "app.scroll_derivation('end')", "the end", show=False),
    ]

    def __init__(self, owner, id: str | None = None) -> None:
        super().__init__(id=id)
        self.owner = owner  # the app: nudge_field(field, steps, big), type_field(field, text)
        self.fields: list[Field] = []
        self.texts: dict[str, str] = {}
        self.errors: dict[str, str] = {}
        self.cursor = 0
        self.buffer: str | None = None  # the text being typed into the field at the cursor
        self.strips: list[Strip] = []  # the rows as drawn, wrapped at the widget's width
        self.owners: list[Field | None] = []  # the field each drawn line belongs to
        self._cache = StripCache()
        self._width = 0

    # What the app tells it ---------------------------------------------------------------------
    def show_scene(self, scene, keep_cursor: bool = True) -> None:
        """The scene's fields and values; messages and typing are dropped."""
        current = self.field.path if self.fields and keep_cursor else None
        self.fields = list(scene.fields)
        self.texts = {f.id: scene.text(f) for f in self.fields}
        self.errors, self.buffer = {}, None
        paths = [f.path for f in self.fields]
        self.cursor = paths.index(current) if current in paths else 0
        self.redraw()

    def show_value(self, field: Field, text: str) -> None:
        self.texts[field.id] = text
        self.errors.pop(field.id, None)
        self.redraw()

    def show_error(self, field: Field, message: str | None) -> None:
        if message:
            self.errors[field.id] = message
        else:
            self.errors.pop(field.id, None)
        self.redraw()

    @property
    def field(self) -> Field:
        return self.fields[self.cursor]

    def text_of(self, field: Field) -> str:
        """What the field shows: the typed text while typing, else the scene's value."""
        if self.buffer is not None and field is self.field:
            return self.buffer
        return self.texts[field.id]

    # Drawing -----------------------------------------------------------------------------------
    def rows(self) -> list[tuple[Text, Field | None]]:
        """The list's rows, one Text each (a field's message wraps under it)."""
        out, group = [], None
        for k, field in enumerate(self.fields):
            if field.group != group:
                if out:
                    out.append((Text(""), None))
                group = field.group
                out.append((Text(group, style="bold"), None))
            here = k == self.cursor
            typing = here and self.buffer is not None
            row = Text("▶ " if here else "  ", style="bold" if here else "")
            row.append(in_cells(field.label, 14), style="" if here else "dim")
            shown = self.text_of(field) + ("▏" if typing else "")
            style = "reverse bold" if here and self.has_focus else "bold" if here else ""
            row.append(shown or " ", style=style)
            out.append((row, field))
            if field.id in self.errors:
                out.append((Text("    " + self.errors[field.id], style="red"), field))
        return out

    def render(self) -> Text:
        """The whole list as one Text (what is drawn, before wrapping)."""
        return Text("\n").join(row for row, _ in self.rows())

    def layout_rows(self, width: int) -> None:
        """Wrap the rows at ``width`` into :attr:`strips` (each row wrapped once, then kept)."""
        strips, owners = [], []
        for row, field in self.rows():
            for strip in self._cache.lines(self.app.console, row, width):
                strips.append(strip)
                owners.append(field)
        self._cache.keep_only(strips)
        self.strips, self.owners, self._width = strips, owners, width

    def redraw(self) -> None:
        """Repaint the lines that changed; lay the screen out again only when the height does.

        A nudge repaints the cursor's row, not the list.
        """
        width = self.size.width
        if not width or not self.is_mounted:
            self.refresh(layout=True)
            return
        old = self.strips
        self.layout_rows(width)
        if len(old) != len(self.strips):
            self.refresh(layout=True)
            return
        for y, (a, b) in enumerate(zip(old, self.strips, strict=True)):
            if a is not b:
                self.refresh(Region(0, y, width, 1))

    def get_content_height(self, container, viewport, width: int) -> int:
        self.layout_rows(width)
        return len(self.strips)

    def render_line(self, y: int) -> Strip:
        width = self.size.width
        if width != self._width:
            self.layout_rows(width)
        if 0 <= y < len(self.strips):
            style = self.rich_style
            return self.strips[y].crop_extend(0, width, style).apply_style(style)
        return Strip.blank(width, self.rich_style)

    def cursor_line(self) -> int:
        for y, owner in enumerate(self.owners):
            if owner is self.field:
                return y
        return 0

    def scroll_to_cursor(self) -> None:
        parent = self.parent
        if parent is not None and hasattr(parent, "scroll_to_region"):
            y = self.cursor_line()
            parent.scroll_to_region(Region(0, max(0, y - 2), 1, 5), animate=False)

    def on_focus(self) -> None:
        self.redraw()

    def on_blur(self) -> None:
        self.redraw()

    # Keys --------------------------------------------------------------------------------------
    def finish_typing(self) -> bool:
        """Apply the typed text, if any; False when the app refused it (the message shows)."""
        if self.buffer is None:
            return True
        text, self.buffer = self.buffer, None
        return self.owner.type_field(self.field, text)

    def action_move(self, step: int) -> None:
        self.finish_typing()
        self.buffer = None
        self.cursor = (self.cursor + step) % len(self.fields)
        self.redraw()
        self.scroll_to_cursor()

    def action_nudge(self, steps: int, big: bool) -> None:
        typed = self.buffer
        self.buffer = None
        self.owner.nudge_field(self.field, steps, big, typed)

    def action_enter(self) -> None:
        if self.buffer is None:
            self.buffer = self.texts[self.field.id]  # edit the value as it is
            self.redraw()
        else:
            self.finish_typing()

    def action_cancel(self) -> None:
        self.buffer = None
        self.errors.pop(self.field.id, None)
        self.redraw()

    def action_backspace(self) -> None:
        start = self.texts[self.field.id] if self.buffer is None else self.buffer
        self.type_text(start[:-1])

    def type_text(self, text: str) -> None:
        self.buffer = text
        self.owner.check_typing(self.field, text)
        self.redraw()

    def on_key(self, event: events.Key) -> None:
        char = event.character
        if char and event.is_printable and (char.isalnum() or char in ".-+_,"):
            event.stop()
            event.prevent_default()
            self.type_text(("" if self.buffer is None else self.buffer) + char)


class StripCache:
    """Renderables wrapped at a width into strips, kept while they are shown.

    A renderable is known by its text and styles (:func:`renderable_key`): the steps of a
    derivation that a nudge leaves unchanged are not wrapped again, and their strips are the
    same objects, so a widget repaints only the lines that differ.
    """

    def __init__(self) -> None:
        self.kept: dict = {}

    def lines(self, console: Console, renderable, width: int) -> list[Strip]:
        key = (renderable_key(renderable), width)
        found = self.kept.get(key)
        if found is None:
            options = console.options.update_width(width)
            segments = console.render(renderable, options)
            found = Strip.from_lines(list(Segment.split_lines(segments)))
            self.kept[key] = found
        return found

    def keep_only(self, strips: list[Strip]) -> None:
        """Forget what is no longer shown (the cache never outgrows the screen)."""
        shown = {id(s) for s in strips}
        self.kept = {k: v for k, v in self.kept.items() if v and id(v[0]) in shown}


def renderable_key(renderable):
    """What a renderable draws: a Text's characters and spans, a Hanging's lines."""
    if isinstance(renderable, Text):
        return ("text", renderable.plain, str(renderable.style), renderable.end,
                renderable.justify, renderable.overflow, renderable.no_wrap,
                tuple((s.start, s.end, str(s.style)) for s in renderable.spans))
    lines = getattr(renderable, "lines", None)
    if lines is not None:  # render.Hanging
        return ("hanging", renderable.indent, tuple(renderable_key(t) for t in lines))
    return ("object", id(renderable))


class DerivationView(ScrollView, can_focus=False):
    """The derivation, as the text printer prints it, in a scrolled view.

    :meth:`show` takes the printer's parts (``render_text(...).renderables``); each is wrapped
    at the view's width exactly as ``solve`` wraps it for a terminal of that width, once, and
    kept while it is shown: a nudge re-wraps only the steps whose text changed and repaints
    only the lines that differ (a RichLog wrapped and repainted everything, and laid the
    screen out again).
    """

    DEFAULT_CSS = """
    DerivationView { height: 1fr; overflow-x: hidden; overflow-y: scroll; }
    """

    def __init__(self, id: str | None = None) -> None:
        super().__init__(id=id)
        self.parts: list = []
        self.lines: list[Strip] = []
        self._cache = StripCache()
        self._drawn: dict = {}  # the lines as painted (cropped, styled), by line and style
        self._width = 0

    @property
    def text_width(self) -> int:
        """The width the printer wraps at: the view's, less the scroll bar's gutter."""
        return self.scrollable_content_region.width

    def show(self, parts: list) -> None:
        self.parts = list(parts)
        self.wrap()

    def clear(self) -> None:
        self.show([])

    def wrap(self) -> None:
        width = self.text_width
        if width <= 0:
            return
        lines = []
        for part in self.parts:
            lines.extend(self._cache.lines(self.app.console, part, width))
        self._cache.keep_only(lines)
        old, self.lines, self._width = self.lines, lines, width
        if self.virtual_size.width != width:
            old = []
        if len(old) != len(lines):
            # The scroll bar is always there, so the new length changes no layout: set it
            # without the reactive's layout of the whole screen, and update the bar.
            size = Size(width, len(lines))
            self.set_reactive(DerivationView.virtual_size, size)
            self._scroll_update(size)
        top, height = self.scroll_offset.y, self.size.height
        run = None  # the lines of the steps that changed are repainted, in runs
        for y in range(top, top + height + 1):
            a = old[y] if y < len(old) else None
            b = lines[y] if y < len(lines) else None
            if a is not b and y < top + height:
                run = y if run is None else run
            elif run is not None:
                self.refresh_lines(run, y - run)
                run = None

    def on_resize(self) -> None:
        if self.text_width != self._width:
            self.wrap()

    def render_lines(self, crop: Region) -> list[Strip]:
        self._style = self.rich_style  # once a frame, not once a line (it walks the DOM)
        return super().render_lines(crop)

    def render_line(self, y: int) -> Strip:
        width = self.text_width
        if width != self._width:
            self.wrap()
        i = self.scroll_offset.y + y
        style = getattr(self, "_style", None) or self.rich_style
        if 0 <= i < len(self.lines):
            line = self.lines[i]
            key = (id(line), width, style)
            done = self._drawn.get(key)
            if done is None or done[0] is not line:
                done = (line, line.crop_extend(0, width, style).apply_style(style))
                if len(self._drawn) > 4 * max(1, self.size.height):
                    self._drawn.clear()
                self._drawn[key] = done
            return done[1]
        return Strip.blank(width, style)

    def plain(self) -> str:
        """The text shown, a line per line (for tests)."""
        return "\n".join(line.text.rstrip() for line in self.lines)


class HalfBlocks(Widget):
    """A true-colour picture in half blocks (▀: upper pixel as ink, lower as background).

    The same drawing as :func:`phongcalc.pictures.image.preview`, painted straight into the screen's
    strips: a rich Text of one styled span per cell costs the redraw ~10× more.
    """

    DEFAULT_CSS = """
    HalfBlocks { height: auto; width: auto; }
    """

    def __init__(self, id: str | None = None) -> None:
        super().__init__(id=id)
        self.rows: list[Strip] = []

    def show(self, rgb, marked: tuple[int, int] | None) -> None:
        """``rgb`` (h, w, 3) floats in [0, 1]; ``marked`` (row, col) gets a +."""
        self.show_rows(half_block_rows(rgb, marked))

    def show_rows(self, rows: list[Strip]) -> None:
        """Rows made by :func:`half_block_rows` (in a worker thread, say)."""
        resized = len(rows) != len(self.rows) or (
            rows and self.rows and rows[0].cell_length != self.rows[0].cell_length)
        self.rows = rows
        self.refresh(layout=resized)

    def clear(self) -> None:
        self.rows = []
        self.refresh(layout=True)

    def get_content_width(self, container, viewport) -> int:
        return self.rows[0].cell_length if self.rows else 0

    def get_content_height(self, container, viewport, width: int) -> int:
        return len(self.rows)

    def render_line(self, y: int) -> Strip:
        return self.rows[y] if 0 <= y < len(self.rows) else Strip.blank(self.size.width)

    def plain(self) -> str:
        return "\n".join(strip.text for strip in self.rows)


def half_block_rows(rgb, marked: tuple[int, int] | None) -> list[Strip]:
    """The picture as strips of ▀ (the upper pixel as ink, the lower as background), + marked.

    The same drawing as :func:`phongcalc.pictures.image.preview`; pure computation, so it may run
    in a
    worker thread.
    """
    import numpy as np

    ints = np.rint(np.clip(rgb, 0, 1) * 255).astype(int)
    if len(ints) % 2:
        ints = np.concatenate([ints, np.zeros_like(ints[:1])])
    rows = []
    for r in range(0, len(ints), 2):
        segments = []
        for c, (top, bottom) in enumerate(zip(ints[r].tolist(), ints[r + 1].tolist(),
                                              strict=True)):
            if marked is not None and marked[0] // 2 == r // 2 and marked[1] == c:
                pixel = tuple(ints[marked[0], c].tolist())
                light = 0.299 * pixel[0] + 0.587 * pixel[1] + 0.114 * pixel[2] > 128
                style = Style(color="black" if light else "white",
                              bgcolor=RichColor.from_rgb(*pixel), bold=True)
                segments.append(Segment("+", style))
                continue
            segments.append(Segment("▀", half_block_style(tuple(top), tuple(bottom))))
        rows.append(Strip(segments, len(segments)))
    return rows


@lru_cache(maxsize=65536)
def half_block_style(top: tuple[int, int, int], bottom: tuple[int, int, int]) -> Style:
    """▀'s style: the upper pixel's colour on the lower's."""
    return Style(color=RichColor.from_rgb(*top), bgcolor=RichColor.from_rgb(*bottom))


class Controls(VerticalScroll):
    """The field list, scrolled to keep its cursor in view."""


class Prompt(Vertical):
    """One line of input under the derivation, with a hint and room for a one-line error.

    Not a modal screen: a screen over the explorer repaints the whole explorer, tinted, on
    every frame (a second or so to open one). :meth:`ask` shows it with a callback that gets
    the text and returns an error to show, or None to close; escape closes it.
    """

    DEFAULT_CSS = """
    Prompt { dock: bottom; height: auto; display: none; border-top: solid $accent;
             background: $surface; padding: 0 1; }
    Prompt.-open { display: block; }
    Prompt .hint { color: $text-muted; height: auto; }
    Prompt .error { color: $error; height: auto; }
    """
    BINDINGS = [Binding("escape", "close", "close", show=False)]

    def __init__(self, id: str | None = None) -> None:
        super().__init__(id=id)
        self.kind: str | None = None  # "answer" or "save" while open
        self.on_submit = None

    def compose(self) -> ComposeResult:
        yield Label("", id="prompt-label")
        yield Input(id="prompt-input")
        yield Static("", classes="hint", id="prompt-hint", markup=False)
        yield Static("", classes="error", id="prompt-error", markup=False)

    def ask(self, kind: str, prompt: str, hint: str, value: str, on_submit) -> None:
        self.kind, self.on_submit = kind, on_submit
        self.query_one("#prompt-label", Label).update(prompt)
        self.query_one("#prompt-hint", Static).update(hint)
        self.show_error("")
        field = self.query_one("#prompt-input", Input)
        field.value = value
        self.add_class("-open")
        field.focus()

    def on_input_submitted(self, event: Input.Submitted) -> None:
        event.stop()
        error = self.on_submit(event.value) if self.on_submit is not None else None
        if error:
            self.show_error(error)
        else:
            self.action_close()

    def show_error(self, message: str) -> None:
        self.query_one("#prompt-error", Static).update(message)

    def action_close(self) -> None:
        self.kind, self.on_submit = None, None
        self.remove_class("-open")
        self.app.query_one(FieldList).focus()


ANSWER_HINT = ("r,g,b or one number for the colour I; or a step, as I_unclamped = 1.04,1.04,0 "
               "or N_dot_L = 0.7. Enter checks it, escape goes back.")
SAVE_HINT = ("It is read back by the loader before it is written; an existing file is never "
             "replaced. Escape goes back.")


def in_cells(text: str, width: int) -> str:
    """``text`` and spaces to fill ``width`` terminal cells, measured as the terminal draws it
    (:func:`rich.cells.cell_len`: the hat of N̂ is no cell, a wide character two)."""
    return text + " " * max(0, width - cell_len(text))


def help_text():
    """The keys, as the help panel lists them: a grid whose descriptions wrap in their column."""
    from rich.console import Group
    from rich.table import Table

    grid = Table.grid(padding=(0, 2))
    grid.add_column(no_wrap=True, style="bold")
    grid.add_column()
    for key, what in KEYS:
        grid.add_row(key, what)
    return Group(Text("phongcalc explore: the keys\n", style="bold"), grid,
                 Text("\nThe derivation is redrawn in float64 at once and exactly (sympy) when "
                      "the scene rests. f1 or escape closes this."))


class HelpPanel(VerticalScroll, can_focus=True):
    """The keys, over the derivation until f1 or escape (a panel, not a modal screen); it
    scrolls where the terminal is too short for it."""

    DEFAULT_CSS = """
    HelpPanel { dock: top; height: auto; max-height: 100%; display: none; border: solid $accent;
                background: $surface; padding: 0 1; }
    HelpPanel.-open { display: block; }
    HelpPanel > Static { height: auto; }
    """
    BINDINGS = [Binding("escape,f1,q", "close", "close", show=False)]

    def compose(self) -> ComposeResult:
        yield Static(help_text(), id="help-text")

    def open(self) -> None:
        self.add_class("-open")
        self.scroll_home(animate=False)
        self.focus()

    @property
    def is_open(self) -> bool:
        return self.has_class("-open")

    def action_close(self) -> None:
        self.remove_class("-open")
        self.app.query_one(FieldList).focus()
