"""The explorer's widgets: a field per input, and the answer, save and help screens."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.message import Message
from textual.screen import ModalScreen
from textual.widgets import Input, Label, Static

from .model import Field

# The keys, for the footer and the help screen: (key, what it does).
KEYS = (
    ("↑ ↓", "nudge the focused number (n moves on a log scale; model and switches flip)"),
    ("shift+↑ ↓", "nudge ten times as far (a colour by 0.25, n by a decade)"),
    ("type, enter", "a value of your own, checked as a problem file's is"),
    ("tab, shift+tab", "the next or previous field"),
    ("ctrl+t", "type an answer: check says right or wrong, and why"),
    ("ctrl+s", "save the scene as a problem file"),
    ("ctrl+z", "undo the last change"),
    ("ctrl+n", "the lecture's next question (problems/q*.toml in order)"),
    ("ctrl+r", "reopen the file as it was"),
    ("f1", "this help"),
    ("ctrl+q", "quit"),
)


class FieldInput(Input):
    """An input of the scene; ↑/↓ ask for a nudge (the app does it, through the model)."""

    BINDINGS = [
        Binding("up", "nudge(1, False)", "nudge up", show=False),
        Binding("down", "nudge(-1, False)", "nudge down", show=False),
        Binding("shift+up", "nudge(1, True)", "nudge up ×10", show=False),
        Binding("shift+down", "nudge(-1, True)", "nudge down ×10", show=False),
    ]

    class Nudge(Message):
        """The user asked to move the field ``steps`` steps (``big``: ten times as far)."""

        def __init__(self, field_input: FieldInput, steps: int, big: bool) -> None:
            super().__init__()
            self.field_input = field_input
            self.steps = steps
            self.big = big

    def __init__(self, field: Field, text: str) -> None:
        super().__init__(value=text, id=field.id, compact=True, select_on_focus=False)
        self.field = field

    def action_nudge(self, steps: int, big: bool) -> None:
        self.post_message(self.Nudge(self, steps, big))


class FieldRow(Vertical):
    """A label, the input and the loader's message when the typed value is refused."""

    DEFAULT_CSS = """
    FieldRow { height: auto; }
    FieldRow Horizontal { height: 1; }
    FieldRow Label { width: 16; color: $text-muted; }
    FieldRow FieldInput { width: 1fr; }
    FieldRow .error { color: $error; display: none; height: auto; }
    FieldRow.-invalid .error { display: block; }
    """

    def __init__(self, field: Field, text: str) -> None:
        super().__init__(id=f"row-{field.id}")
        self.field = field
        self.text = text

    def compose(self) -> ComposeResult:
        with Horizontal():
            yield Label(self.field.label)
            yield FieldInput(self.field, self.text)
        yield Static("", classes="error", markup=False)

    def show_error(self, message: str | None) -> None:
        self.query_one(".error", Static).update(message or "")
        self.set_class(bool(message), "-invalid")


class Controls(VerticalScroll):
    """Every input of the scene, under its section's heading."""

    DEFAULT_CSS = """
    Controls .heading { text-style: bold; color: $accent; margin-top: 1; }
    """


def group_heading(name: str) -> Static:
    return Static(name, classes="heading", markup=False)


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
