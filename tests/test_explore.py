"""``phongcalc explore``: the app driven headlessly, snapshots, the command (its model adapter
is ``tests/test_explore_model.py``).

Values come from the lecture (point P, question 8: N̂·L̂ = √2/2, R̂·V̂ = 1, I = [1, 1, 0],
exactly 0.62 + 3√2/10 before the clamp) and, for the scenes the keys make, from the shared
oracle (``tests/oracle.py``, through ``phong``); verdicts from ``check``'s own doctest (0.5443 is
V reversed).
"""

import asyncio
import contextvars
import html
import math
import re
import subprocess
import sys
from dataclasses import replace
from fractions import Fraction
from pathlib import Path

import pytest
from rich.cells import cell_len
from textual import events
from textual.keys import _character_to_key
from typer.testing import CliRunner

from conftest import ROOT, printed
from phongcalc.cli import app as cli
from phongcalc.explore import model
from phongcalc.explore.app import EXACT_LOCK, ExploreApp
from phongcalc.input.toml import load_problem
from test_bad_input import refused
from test_explore_model import POINT_P, POINT_P_I, SQRT2, phong, plain


def run(app, script, size=(130, 34)):
    """Run ``script(pilot)`` against ``app`` headlessly."""

    async def main():
        async with app.run_test(size=size) as pilot:
            await pilot.pause()
            await script(pilot)

    asyncio.run(main())


# The app, headless ------------------------------------------------------------------------------
async def press(pilot, *keys: str) -> None:
    """Press keys as a terminal sends them, queued together, and wait until they are handled.

    ``pilot.press`` sleeps twice per key to guess that the app is idle; here the keys are
    posted as the driver posts them, a callback queued behind them says the app has taken
    them, and one pause lets the widgets they went to handle them.
    """
    app = pilot.app
    for key in keys:
        name = key if len(key) > 1 or key.isalnum() else _character_to_key(key)
        app.post_message(events.Key(name, key if len(key) == 1 else None))
    taken = asyncio.Event()
    app.call_later(taken.set)
    await taken.wait()
    await pilot.pause()


def goto(app, *path):
    """Put the field list's cursor on the field at ``path`` (as ↓ presses would)."""
    app.fields.cursor = [f.path for f in app.fields.fields].index(path)
    app.fields.redraw()


class Explorer:
    """One explorer, shared by the tests of the app: its start-up is most of a test's time.

    :meth:`run` gives each test a fresh scene: the file opened anew (no history, nothing
    typed), no prompt or help open, the terminal at its size, the fields focused.
    """

    SIZE = (130, 34)

    def __init__(self):
        self.loop = asyncio.new_event_loop()
        self.app = ExploreApp(model.Scene.open(POINT_P), rest=None)
        self.context = self.app.run_test(size=self.SIZE)

        async def enter():
            self.pilot = await self.context.__aenter__()

        # Every task in one context: textual keeps its active app in context variables.
        self.variables = contextvars.copy_context()
        self.within(enter())

    def within(self, coroutine):
        return self.loop.run_until_complete(
            self.loop.create_task(coroutine, context=self.variables))

    def run(self, script, path: str = POINT_P, rest: float | None = None) -> None:
        async def main():
            app, pilot = self.app, self.pilot
            if tuple(app.size) != self.SIZE:
                await pilot.resize_terminal(*self.SIZE)
            if app.query_one("#prompt").kind is not None:
                app.query_one("#prompt").action_close()
            if app.query_one("#help").is_open:
                app.query_one("#help").action_close()
            app.rest = rest
            await app.open_file(Path(path))
            app.fields.focus()
            await pilot.pause()
            await app.settled()
            await script(pilot)

        self.within(main())

    def close(self) -> None:
        self.within(self.context.__aexit__(None, None, None))
        self.loop.close()


@pytest.fixture(scope="module")
def explorer():
    shared = Explorer()
    yield shared
    shared.close()


def test_raising_n_and_turning_the_light_redraw_every_step_and_undo_goes_back(
    explorer, monkeypatch
):
    app = explorer.app

    async def script(pilot):
        # ↓ walks the fields in order (model, gate, I_a r, …); ↑ from the top wraps to the end.
        await press(pilot, "down", "down")
        assert app.fields.field.path == ("ambient", "I_a", 0)
        await press(pilot, "up", "up", "up")
        assert app.fields.field.path == ("geometry", "V", 2)
        goto(app, "material", "n")
        await press(pilot, "right", "right", "right")  # n on the R10 log scale: 50 → 63 → 80
        assert app.fields.texts["f-material-n"] == "100" and app.scene.problem().n == 100
        assert "▶ n             100" in app.fields.render().plain
        d = app.derivation
        assert app.shown_precision == "float64"
        assert d.value("spec_factor", 0).decimal == 1.0  # R̂·V̂ = 1 at P: any n gives 1
        assert "max(0, R̂·V̂)^n = max(0, 1)^100" in plain(app.query_one("#derivation"))
        await press(pilot, "shift+right")  # a decade at once
        assert app.scene.problem().n == 1000
        # Turn the light: L = ⟨−10, 0, 1⟩, then shift: ⟨−10, 0, 11⟩ (10 steps of 1).
        goto(app, "lights", 0, "L", 2)
        await press(pilot, "right")
        d = app.derivation
        N_dot_L = 22 / (math.sqrt(8) * math.sqrt(101))
        assert d.value("N_dot_L", 0).decimal == pytest.approx(N_dot_L, rel=1e-14)
        want = phong((-2, 0, 2), (-10, 0, 1), (0, 0, 10), 0.2, 0.6, 0.6, 0.5, 1000)
        assert d.value("I_unclamped").decimal[0] == pytest.approx(want, rel=1e-13)
        assert d.value("I_unclamped").decimal[2] == 0.0
        assert f"{want:.12f}"[:12] in plain(app.query_one("#derivation"))
        await press(pilot, "shift+right")
        assert app.scene.problem().lights[0].L == (-10, 0, 11)
        await app.settled()  # the picture follows, from its worker thread
        assert app.picture_generation == app.generation
        # The sphere is the turned light's: its marked pixel is the derivation's colour.
        rgb = app.picture.rgb
        row, col = app.picture.marked
        final = app.derivation.value("I").decimal
        assert rgb[row, col] == pytest.approx(final, abs=0.03)
        # Undo: the light back at once (its two nudges), then n's four nudges at once.
        await press(pilot, "ctrl+z")
        assert app.fields.texts["f-lights-0-L-2"] == "0"
        await press(pilot, "ctrl+z")
        assert app.fields.texts["f-material-n"] == "50" and app.scene.problem().n == 50
        assert not app.scene.edited
        assert app.derivation.value("I_unclamped").decimal[0] == pytest.approx(POINT_P_I)
        # A held key: its repeats queued while the app draws all move the value, and one
        # redraw shows the scene as it is after them (none of the scenes on the way).
        drawn = []
        show = app.show_derivation

        def recorded(problem, precision, *args):
            drawn.append(problem.lights[0].L)
            show(problem, precision, *args)

        monkeypatch.setattr(app, "show_derivation", recorded)
        goto(app, "lights", 0, "L", 2)
        for _ in range(5):  # as a terminal sends a held key: all queued before the app runs
            app.post_message(events.Key("right", None))
        await pilot.pause()
        await app.settled()
        assert app.scene.problem().lights[0].L == (-10, 0, 5)
        assert drawn == [(-10, 0, 5)]
        N_dot_L = app.derivation.value("N_dot_L", 0).decimal
        assert N_dot_L == pytest.approx(30 / (math.sqrt(8) * math.sqrt(125)), rel=1e-14)

    explorer.run(script, rest=None)


def test_point_p_opens_exact_and_the_exact_worker_never_blocks_keys_nor_stale_results(
    explorer, monkeypatch
):
    app = explorer.app
    shown = []
    show = app.show_derivation

    def recorded(problem, precision, *args):
        shown.append((precision, problem.lights[0].L))
        show(problem, precision, *args)

    monkeypatch.setattr(app, "show_derivation", recorded)

    async def script(pilot):
        await app.settled()
        # Point P as it opens: its question, and the exact derivation once it rests.
        assert app.shown_precision == "exact"
        I_unclamped = app.derivation.value("I_unclamped")
        assert I_unclamped.exact == "[3√2/10 + 31/50, 3√2/10 + 31/50, 0]"
        assert I_unclamped.decimal[0] == pytest.approx(POINT_P_I, rel=1e-15)
        assert app.derivation.value("I").decimal == (1.0, 1.0, 0.0)
        question = plain(app.query_one("#question"))
        assert "Colour of point P" in question and "lecture, question 8" in question
        assert "Lecture question 6 of 8" in question and "Reading: The notes' normal" in question
        text = plain(app.query_one("#derivation"))
        assert "3√2/10 + 31/50" in text and "I = [1, 1, 0]" in text
        assert "+ marks the point" in plain(app.query_one("#caption"))
        assert "+" in app.query_one("#sphere").plain()  # the point, on the painted sphere
        # Keys while an exact computation runs.
        goto(app, "lights", 0, "L", 2)
        shown.clear()
        with EXACT_LOCK:  # an exact computation that takes as long as this block
            await press(pilot, "right")  # its exact job starts after 1 ms and waits
            await pilot.pause(0.05)
            await press(pilot, "right")  # the keys go on meanwhile, in float64
            assert app.fields.texts["f-lights-0-L-2"] == "2"
            assert app.shown_precision == "float64"
            assert app.derivation.value("N_dot_L", 0).decimal == pytest.approx(
                24 / (math.sqrt(8) * math.sqrt(104)), rel=1e-14)
        await app.settled()
        # The first scene's exact result never reached the screen; the last one's did.
        assert shown == [("float64", (-10, 0, 1)), ("float64", (-10, 0, 2)),
                         ("exact", (-10, 0, 2))]
        assert app.shown_precision == "exact"
        N_dot_L = app.derivation.value("N_dot_L", 0)
        assert N_dot_L.exact is not None and "√" in N_dot_L.exact  # 24/(√8·√104), exactly
        assert N_dot_L.decimal == pytest.approx(24 / (math.sqrt(8) * math.sqrt(104)), rel=1e-15)
        # A late result for an older scene is dropped too.
        before = app.derivation
        app.exact_done(app.generation - 1, app.scene.problem(), "stale", None)
        assert app.derivation is before

    explorer.run(script, rest=0)


def test_typed_values_show_the_loaders_message_inline_and_never_crash(explorer):
    app = explorer.app
    key = "f-material-k_d-0"

    async def script(pilot):
        goto(app, "material", "k_d", 0)
        await press(pilot, "a", "b", "c")  # typing replaces the value; checked at each key
        assert '[material] "k_d"[0] is "abc", not a number' in app.fields.errors[key]
        shown = " ".join(strip.text.strip() for strip in app.fields.strips)
        assert '"abc", not a number' in shown  # under the field, wrapped in its panel
        await press(pilot, "enter")
        assert "(not applied)" in app.fields.errors[key]
        assert app.scene.problem().k_d[0] == Fraction(3, 5)  # the scene keeps its last value
        await press(pilot, "-", "1")
        assert "is negative" in app.fields.errors[key]
        await press(pilot, "escape")
        assert key not in app.fields.errors and app.fields.text_of(app.fields.field) == "0.6"
        await press(pilot, "0", ".", "3", "enter")
        assert key not in app.fields.errors and app.fields.texts[key] == "0.3"
        diffuse = app.derivation.value("diffuse", 0).decimal
        assert diffuse[0] == pytest.approx(0.3 * SQRT2 / 2) and diffuse[1] == pytest.approx(
            0.6 * SQRT2 / 2)
        # A zero normal is the loader's refusal too, at the field that made it.
        goto(app, "geometry", "N", 0)
        await press(pilot, "0", "enter")
        goto(app, "geometry", "N", 2)
        app.scene = app.scene.with_text(app.fields.field, "0.1")  # N = ⟨0, 0, 0.1⟩
        await press(pilot, "left")
        assert '"N" has zero length' in app.fields.errors["f-geometry-N-2"]
        normal = app.scene.problem().N
        assert normal == (0, 0, Fraction(1, 10))

    explorer.run(script, rest=None)


def test_an_answer_gets_checks_verdict_and_a_saved_scene_reads_back(tmp_path, explorer):
    app = explorer.app
    target = tmp_path / "scene.toml"

    async def script(pilot):
        prompt = app.query_one("#prompt")
        field = app.query_one("#prompt-input")
        await press(pilot, "ctrl+t")
        assert prompt.kind == "answer" and field.has_focus
        await press(pilot, *"0.5443", "enter")  # V reversed (check's own doctest)
        await app.checked_event.wait()
        await pilot.pause()
        verdict = plain(app.query_one("#verdict"))
        assert "✗ Wrong: I = 0.5443" in verdict and "V_reversed" in verdict
        assert "First wrong step" in verdict and prompt.kind is None
        # Save: n raised once, then read back by the loader; an existing file is refused.
        goto(app, "material", "n")
        await press(pilot, "right", "ctrl+s")
        assert prompt.kind == "save" and field.value == "q08-point-p-explored.toml"
        field.value = str(target)
        await press(pilot, "enter")
        assert prompt.kind is None and app.saved == target
        loaded = load_problem(target)
        assert loaded.n == 63 and "edited from q08-point-p.toml" in loaded.source
        # The engine's answer key, to 4 decimals: R̂·V̂ = 1 at P, so n = 63 changes nothing.
        assert loaded.expected.I == (1, 1, 0)
        assert float(loaded.expected.I_unclamped[0]) == pytest.approx(POINT_P_I, abs=5e-5)
        await press(pilot, "ctrl+s")
        field.value = str(target)
        await press(pilot, "enter")
        assert "exists" in plain(app.query_one("#prompt-error")) and prompt.kind == "save"
        await press(pilot, "escape")
        assert prompt.kind is None and app.fields.has_focus
        # Help: the keys, closed again by f1.
        await press(pilot, "f1")
        keys = plain(app.query_one("#help-text"))
        for key in ("ctrl+t", "ctrl+s", "ctrl+z", "ctrl+n", "shift+← →", "PgUp PgDn",
                    "Home End", "f2"):
            assert key in keys
        assert app.query_one("#help").is_open
        await press(pilot, "f1")
        assert not app.query_one("#help").is_open and app.fields.has_focus

    explorer.run(script, rest=None)


def test_the_lecture_tour_steps_through_the_questions_in_order(explorer):
    app = explorer.app
    tour = [p.name for p in model.lecture_problems()]

    async def script(pilot):
        seen = []
        for _ in range(2):  # from q09-grey-world-point: the sweep, then round to q03
            await press(pilot, "ctrl+n")
            await app.settled()
            seen.append(app.scene.origin.split("/")[-1])
            if seen[-1] == "q09-grey-world-sweep.toml":  # a sweep: the chart, no sphere
                assert "sweep" in plain(app.query_one("#caption"))
                assert "mirror point" in plain(app.query_one("#picture"))
                assert app.query_one("#sphere").plain() == ""
                assert app.derivation.value("N_hat").decimal == (0.0, 1.0, 0.0)  # its point's
                assert "sweep" in app.fields.render().plain  # its fields: from, to, steps
        assert seen == [tour[7], tour[0]]
        assert "Lecture question 1 of 8" in plain(app.query_one("#question"))
        assert app.fields.texts["f-material-n"] == "50"  # q03's fields, built anew
        assert app.query_one("#sphere").plain() != ""

    explorer.run(script, "problems/q09-grey-world-point.toml")


def test_the_steps_on_screen_are_the_printers_word_for_word_at_every_width(explorer):
    """What the screen shows of the derivation is ``solve``'s text at the view's width."""
    app = explorer.app

    def on_screen(view) -> list[str]:
        region = view.content_region  # the view on the screen, less its scroll bar
        strips = app.screen._compositor.render_strips()
        width = view.text_width
        return [strips[y].crop(region.x, region.x + width).text.rstrip()
                for y in range(region.y, region.y + region.height)]

    async def script(pilot):
        view = app.query_one("#derivation")
        widths = []
        for size in (None, (170, 34), (220, 34)):
            if size is not None:
                before = view.text_width
                await pilot.resize_terminal(*size)
                for _ in range(300):  # the new layout, however long a loaded machine takes
                    if view.text_width != before:
                        break
                    await pilot.pause(0.01)
                await app.settled()
            width = view.text_width
            widths.append(width)
            text = printed("text", replace(app.derivation, reading=None), width=width)
            lines = [line.rstrip() for line in text.splitlines()]
            shown = on_screen(view)
            top = view.scroll_offset.y
            assert shown == (lines + [""] * len(shown))[top:top + len(shown)], width
            assert view.plain().split() == text.split()  # token for token, all of it
            assert max(cell_len(line) for line in lines) <= width
        assert len(set(widths)) == 3 and "√8 =" in view.plain()
        # The screenshot (SVG) draws each text as wide as its cells: the hat of N̂ (a
        # combining mark) no longer pushes "√8 " over the "=" after it.
        svg = app.export_screenshot()
        runs = re.findall(r'<text [^>]*x="([0-9.]+)"[^>]*textLength="([0-9.]+)"[^>]*'
                          r'clip-path="url\(#[^)]*-line-(\d+)\)">([^<]*)</text>', svg)
        ends: dict = {}
        for x, length, line, text in runs:
            if "N̂" in html.unescape(text):
                assert float(length) == pytest.approx(12.2 * cell_len(html.unescape(text)))
            assert float(x) >= ends.get(line, 0) - 1e-6  # no run starts inside the last one
            ends[line] = float(x) + float(length)

    explorer.run(script, rest=None)


# The layout at a terminal's sizes -----------------------------------------------------------------
def screen_lines(app) -> list[str]:
    """The screen as a terminal shows it, a line per row."""
    return [strip.text for strip in app.screen._compositor.render_strips()]


def cell_columns(line: str, char: str = "│") -> list[int]:
    """The cells (not the characters) at which ``char`` stands in ``line``."""
    return [cell_len(line[:k]) for k, c in enumerate(line) if c == char]


def test_at_80_by_24_the_derivation_and_the_colour_are_on_screen_and_f2_shows_the_sphere(
    explorer,
):
    app = explorer.app

    async def script(pilot):
        await pilot.resize_terminal(80, 24)
        await app.settled()
        await pilot.pause()
        lines = screen_lines(app)
        text = "\n".join(lines)
        view = app.query_one("#derivation")
        assert view.region.width >= 45 and view.region.height >= 12  # a pane, not a sliver
        # Point P's first steps, as solve prints them at the view's width, and the colour.
        assert " 1. Normalize the surface normal" in text
        assert "N̂ = N / ‖N‖ = ⟨-2, 0, 2⟩ / √8" in text
        assert "Colour on screen:" in text and "I = [1, 1, 0]  (#ffff00)" in text
        assert "▶ model" in text  # the fields beside it
        assert lines[-1].startswith("f1 help · f2 picture") and "ctrl+q quit" in lines[-1]
        assert "▀" not in text  # the sphere waits behind f2
        await press(pilot, "f2")
        text = "\n".join(screen_lines(app))
        assert "+ marks the point" in text and "▀" in text and "Normalize" not in text
        await press(pilot, "pagedown")  # a scrolling key shows the derivation again
        text = "\n".join(screen_lines(app))
        assert "▀" not in text and "Colour on screen:" in text and view.scroll_offset.y > 0

    explorer.run(script, rest=None)


def test_at_120_by_40_the_colour_is_on_screen_and_the_page_keys_scroll_the_derivation(explorer):
    app = explorer.app

    async def script(pilot):
        await pilot.resize_terminal(120, 40)
        await app.settled()
        await pilot.pause()
        text = "\n".join(screen_lines(app))
        assert "Colour on screen:" in text and "I = [1, 1, 0]  (#ffff00)" in text
        assert "✓ matches the expected I = [1, 1, 0]" in text
        assert "▀" in text and "sphere preview" in text  # the sphere, beside
        view = app.query_one("#derivation")
        page = view.scrollable_content_region.height
        assert view.scroll_offset.y == 0 and view.max_scroll_y > page  # more than one page
        await press(pilot, "pagedown")
        assert view.scroll_offset.y == page
        await press(pilot, "pageup")
        assert view.scroll_offset.y == 0
        await press(pilot, "end")
        assert view.scroll_offset.y == view.max_scroll_y
        assert "12. Clamp to [0, 1] for display" in "\n".join(screen_lines(app))
        await press(pilot, "home")
        assert view.scroll_offset.y == 0
        assert app.fields.has_focus and app.fields.field.path == ("problem", "model")

    explorer.run(script, rest=None)


def test_a_sweeps_chart_fits_its_pane_beside_the_derivation_and_behind_f2(explorer):
    app = explorer.app

    async def script(pilot):
        for size in ((120, 40), (80, 24)):
            await pilot.resize_terminal(*size)
            await pilot.pause()
            await app.settled()
            if size == (80, 24):
                await press(pilot, "f2")
            pane = app.query_one("#picture").content_region
            shown = [line.rstrip() for line in plain(app.query_one("#picture")).splitlines()]
            assert any("mirror point" in line for line in shown)  # the legend (it may wrap)
            chart = [line for line in shown if any(c in line for c in "┤│└") or "(x)" in line]
            assert len(chart) >= 14  # the plot's 12 rows and its axis: each whole on its line
            assert pane.width >= 30 and max(cell_len(line) for line in chart) <= pane.width
            assert "(x)" in "\n".join(screen_lines(app))  # the axis's label, not cut off
        await press(pilot, "f2")

    explorer.run(script, "problems/q09-grey-world-sweep.toml")


@pytest.mark.parametrize("size", [(80, 24), (120, 40)])
def test_lines_with_hats_keep_the_border_columns(explorer, size):
    """The hat of N̂, R̂, L̂, V̂ is a combining mark: no cell. Every line of the screen, with
    hats or without, has its panel borders in the same cells."""
    app = explorer.app

    async def script(pilot):
        await pilot.resize_terminal(*size)
        await app.settled()
        await pilot.pause()
        lines = screen_lines(app)[:-1]  # the key line has no border
        plain_lines = [line for line in lines if "\u0302" not in line]
        hatted = [line for line in lines if "\u0302" in line]
        assert len(hatted) >= 3
        borders = cell_columns(plain_lines[0])
        assert len(borders) == (1 if size[0] < 110 else 2)
        for line in lines:
            assert cell_len(line) == size[0]
            assert cell_columns(line)[:len(borders)] == borders, line

    explorer.run(script, rest=None)


def test_in_tmux_lines_with_hats_keep_the_border_columns(tmp_path):
    """The same, as tmux draws what the app sends it (skipped where tmux is not installed)."""
    import shutil
    import time

    if shutil.which("tmux") is None:
        pytest.skip("tmux is not installed")
    socket = str(tmp_path / "tmux")
    tmux = ["tmux", "-S", socket]
    command = f"{sys.executable} -m phongcalc explore q08-point-p"
    subprocess.run([*tmux, "-f", "/dev/null", "new-session", "-d", "-x", "80", "-y", "24",
                    "-c", str(ROOT), command], check=True, env={"PATH": "/usr/bin:/bin",
                                                                "TERM": "xterm-256color",
                                                                "LANG": "C.UTF-8"})
    try:
        lines: list[str] = []
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            shown = subprocess.run([*tmux, "capture-pane", "-p"], capture_output=True,
                                   text=True, encoding="utf-8")
            lines = shown.stdout.splitlines()
            if "shown in exact" in shown.stdout and "Colour on screen" in shown.stdout:
                break
            time.sleep(0.1)
        hatted = [line for line in lines if "\u0302" in line]
        assert hatted, "\n".join(lines)
        borders = cell_columns(next(line for line in lines if "│" in line))
        for line in lines[:-1]:
            assert cell_columns(line) == borders, line
    finally:
        subprocess.run([*tmux, "kill-server"], capture_output=True)


# Snapshots: one of each kind of lecture problem (a point and its sphere; a sweep's chart) ------
@pytest.mark.parametrize("name", ["q08-point-p", "q09-grey-world-sweep"])
def test_snapshot_of_a_lecture_problem(snap_compare, name):
    app = ExploreApp(model.Scene.open(f"problems/{name}.toml"), rest=None)

    async def settled(pilot):
        await pilot.app.settled()

    assert snap_compare(app, terminal_size=(140, 44), run_before=settled)


def test_snapshot_at_80_by_24(snap_compare):
    """Point P on a terminal of 80×24: the fields and the derivation, the colour under it."""
    app = ExploreApp(model.Scene.open("problems/q08-point-p.toml"), rest=None)

    async def settled(pilot):
        await pilot.app.settled()

    assert snap_compare(app, terminal_size=(80, 24), run_before=settled)


# The command ------------------------------------------------------------------------------------
runner = CliRunner()


def test_explore_without_textual_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "textual", None)  # import textual raises ImportError
    refused(runner.invoke(cli, ["explore", "q08"]), "pip install 'phongcalc[explore]'")


def test_help_does_not_load_textual():
    code = (
        "import sys\nsys.argv = ['phongcalc', '--help']\nfrom phongcalc.cli import main\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print('textual' in sys.modules, file=sys.stderr)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert "explore" in done.stdout
    assert done.stderr.strip().splitlines()[-1] == "False"
