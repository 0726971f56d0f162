"""The explorer's widgets: a field per input, and the answer, save and help screens."""

from __future__ import annotations

from functools import lru_cache

from rich.color import Color as RichColor
from rich.segment import Segment
from rich.style import Style
from rich.text import Text
from textual import events
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical, VerticalScroll
from textual.geometry import Region
from textual.screen import ModalScreen
from textual.strip import Strip
from textual.widget import Widget
from textual.widgets import Input, Label, Static

from .model import Field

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
    ("f1", "this help"),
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
    ]

    def __init__(self, owner, id: str | None = None) -> None:
        super().__init__(id=id)
        self.owner = owner  # the app: nudge_field(field, steps, big), type_field(field, text)
        self.fields: list[Field] = []
        self.texts: dict[str, str] = {}
        self.errors: dict[str, str] = {}
        self.cursor = 0
        self.buffer: str | None = None  # the text being typed into the field at the cursor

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
    def lines(self) -> list[tuple[Text, Field | None]]:
        out, group = [], None
        for k, field in enumerate(self.fields):
            if field.group != group:
                group = field.group
                heading = Text(("" if not out else "\n") + group, style="bold")
                out.append((heading, None))
            here = k == self.cursor
            typing = here and self.buffer is not None
            row = Text("▶ " if here else "  ", style="bold" if here else "")
            row.append(f"{field.label:<14}", style="" if here else "dim")
            shown = self.text_of(field) + ("▏" if typing else "")
            style = "reverse bold" if here and self.has_focus else "bold" if here else ""
            row.append(shown or " ", style=style)
            out.append((row, field))
            if field.id in self.errors:
                out.append((Text("    " + self.errors[field.id], style="red"), field))
        return out

    def render(self) -> Text:
        return Text("\n").join(line for line, _ in self.lines())

    def redraw(self) -> None:
        """Repaint; lay the screen out again only when the list's height changes."""
        height = sum(line.plain.count("\n") + 1 for line, _ in self.lines())
        self.refresh(layout=height != getattr(self, "_height", None))
        self._height = height

    def cursor_line(self) -> int:
        y = 0
        for line, field in self.lines():
            if field is self.field:
                return y
            y += line.plain.count("\n") + 1
        return y

    def scroll_to_cursor(self) -> None:
        parent = self.parent
        if parent is not None and hasattr(parent, "scroll_to_region"):
            y = self.cursor_line()
            parent.scroll_to_region(Region(0, max(0, y - 2), 1, 5), animate=False)

    def on_focus(self) -> None:
        self.refresh()

    def on_blur(self) -> None:
        self.refresh()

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
        self.refresh()
        self.scroll_to_cursor()

    def action_nudge(self, steps: int, big: bool) -> None:
        typed = self.buffer
        self.buffer = None
        self.owner.nudge_field(self.field, steps, big, typed)

    def action_enter(self) -> None:
        if self.buffer is None:
            self.buffer = self.texts[self.field.id]  # edit the value as it is
            self.refresh()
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


class HalfBlocks(Widget):
    """A true-colour picture in half blocks (▀: upper pixel as ink, lower as background).

    The same drawing as :func:`phongcalc.image.preview`, painted straight into the screen's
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


@lru_cache(maxsize=65536)
def half_block_style(top: tuple[int, int, int], bottom: tuple[int, int, int]) -> Style:
    """▀'s style: the upper pixel's colour on the lower's."""
    return Style(color=RichColor.from_rgb(*top), bgcolor=RichColor.from_rgb(*bottom))


class Controls(VerticalScroll):
    """The field list, scrolled to keep its cursor in view."""


class PromptScreen(ModalScreen[str | None]):
    """One line of input with a prompt and room for a one-line error; escape cancels."""

    DEFAULT_CSS = """
    PromptScreen { align: center middle; }
    PromptScreen > Vertical {
        width: 80; height: auto; border: thick $accent; background: $surface; padding: 1 2;
    }
    PromptScreen .error { color: $error; height: auto; }
    PromptScreen .hint { color: $text-muted; height: auto; }
    """
    BINDINGS = [Binding("escape", "cancel", "cancel")]

    def __init__(self, prompt: str, hint: str = "", value: str = "", id: str | None = None):
        super().__init__(id=id)
        self.prompt, self.hint, self.value = prompt, hint, value

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(self.prompt)
            yield Input(value=self.value, id="prompt-input")
            yield Static(self.hint, classes="hint", markup=False)
            yield Static("", classes="error", id="prompt-error", markup=False)

    def on_input_submitted(self, event: Input.Submitted) -> None:
        event.stop()
        self.submit(event.value)

    def submit(self, text: str) -> None:
        self.dismiss(text)

    def show_error(self, message: str) -> None:
        self.query_one("#prompt-error", Static).update(message)

    def action_cancel(self) -> None:
        self.dismiss(None)


class AnswerScreen(PromptScreen):
    """Type an answer for the current scene."""

    def __init__(self):
        super().__init__(
            "Your answer for the scene as it is now:",
            "r,g,b or one number for the colour I; or a step, as I_unclamped = 1.04,1.04,0 or "
            "N_dot_L = 0.7. Enter checks it, escape goes back.",
            id="answer",
        )


class SaveScreen(PromptScreen):
    """Ask for the file to save to; the app writes it and reports a refusal here."""

    def __init__(self, suggestion: str, save):
        super().__init__(
            "Save the scene as a problem file:",
            "It is read back by the loader before it is written; an existing file is never "
            "replaced. Escape goes back.",
            suggestion,
            id="save",
        )
        self.save = save

    def submit(self, text: str) -> None:
        error = self.save(text)
        if error:
            self.show_error(error)
        else:
            self.dismiss(text)


class HelpScreen(ModalScreen[None]):
    """The keys."""

    DEFAULT_CSS = """
    HelpScreen { align: center middle; }
    HelpScreen > Vertical {
        width: 90; height: auto; border: thick $accent; background: $surface; padding: 1 2;
    }
    """
    BINDINGS = [
        Binding("escape,f1,q", "close", "close"),
    ]

    def compose(self) -> ComposeResult:
        lines = "\n".join(f"{key:<16}{what}" for key, what in KEYS)
        with Vertical():
            yield Label("phongcalc explore: the keys", classes="heading")
            yield Static(lines, markup=False, id="help-keys")
            yield Static(
                "\nThe derivation is redrawn in float64 at once and exactly (sympy) when the "
                "scene rests. Escape closes this.",
                markup=False,
            )

    def action_close(self) -> None:
        self.dismiss(None)
