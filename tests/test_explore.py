"""``phongcalc explore``: the model adapter, the app driven headlessly, snapshots, the command.

Values come from the lecture (point P, question 8: N̂·L̂ = √2/2, R̂·V̂ = 1, I = [1, 1, 0],
exactly 0.62 + 3√2/10 before the clamp) and from the model recomputed here with numpy for the
scenes the keys make; verdicts from ``check``'s own doctest (0.5443 is V reversed).
"""

import asyncio
import contextvars
import html
import io
import math
import re
import subprocess
import sys
import tomllib
from dataclasses import replace
from decimal import Decimal
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from rich.cells import cell_len
from rich.console import Console
from textual import events
from textual.keys import _character_to_key
from typer.testing import CliRunner

from conftest import ROOT, printed
from phongcalc.cli import app as cli
from phongcalc.errors import ProblemError
from phongcalc.explain.steps import derive
from phongcalc.explore import model, views
from phongcalc.explore.app import EXACT_LOCK, ExploreApp
from phongcalc.input.toml import load_problem
from phongcalc.model.engine import shade

POINT_P = "problems/q08-point-p.toml"
SQRT2 = math.sqrt(2)
POINT_P_I = 0.62 + 3 * SQRT2 / 10  # lecture Q8, exactly (the notes' rounded 1.04)


def phong(N, L, V, I_a, k_a, k_d, k_s, n, I_L=1.0):
    """One channel of the model, recomputed independently: the lecture's question 1."""
    N, L, V = (np.asarray(v, float) / np.linalg.norm(v) for v in (N, L, V))
    N_dot_L = float(N @ L)
    R = 2 * N * N_dot_L - L
    spec = max(0.0, float(R @ V)) ** n if N_dot_L > 0 else 0.0
    return I_a * k_a + I_L * k_d * max(0.0, N_dot_L) + I_L * k_s * spec


def field(scene, *path):
    return next(f for f in scene.fields if f.path == path)


def plain(widget) -> str:
    """The text a Static shows; a log's lines joined with spaces (its wrapping undone)."""
    if hasattr(widget, "lines"):
        return " ".join(" ".join(strip.text.split()) for strip in widget.lines)
    content = widget.content
    if isinstance(content, str) or hasattr(content, "plain"):
        return getattr(content, "plain", content)
    console = Console(file=io.StringIO(), width=200, color_system=None)
    console.print(content)
    return console.file.getvalue()


def run(app, script, size=(130, 34)):
    """Run ``script(pilot)`` against ``app`` headlessly."""

    async def main():
        async with app.run_test(size=size) as pilot:
            await pilot.pause()
            await script(pilot)

    asyncio.run(main())


# The model adapter ------------------------------------------------------------------------------
def test_bundled_names_resolve_and_ambiguous_or_unknown_ones_are_one_line_errors():
    assert model.resolve("q08").name == "q08-point-p.toml"
    assert model.resolve("q08-point-p.toml").name == "q08-point-p.toml"
    assert model.resolve(POINT_P).name == "q08-point-p.toml"
    with pytest.raises(ProblemError, match="q09-grey-world-point.toml, q09-grey-world-sweep"):
        model.resolve("q09")
    with pytest.raises(ProblemError, match="no such file or bundled problem") as info:
        model.resolve("nothing-like-it")
    assert "\n" not in str(info.value)
    tour = [p.name for p in model.lecture_problems()]
    assert tour == sorted(p.name for p in (ROOT / "problems").glob("q*.toml"))
    assert tour[0].startswith("q03") and len(tour) == 8


def test_an_absolute_path_that_is_no_file_is_one_line_not_a_traceback(tmp_path):
    """It was pathlib's NotImplementedError ("Non-relative patterns are unsupported")."""
    missing = tmp_path / "nothing.toml"
    with pytest.raises(ProblemError, match="no such file or bundled problem"):
        model.resolve(str(missing))
    result = CliRunner().invoke(cli, ["explore", str(missing)])
    assert result.exit_code == 2
    assert result.output == (
        f"{missing}: no such file or bundled problem; give a .toml file or a name from "
        "problems/, as q08.\n"
    )


def test_every_input_of_point_p_is_a_field():
    scene = model.Scene.open(POINT_P)
    labels = {(f.group, f.label) for f in scene.fields}
    for key in ("k_a", "k_d", "k_s"):
        assert {("material", f"{key} {c}") for c in "rgb"} <= labels
    assert {("ambient", f"I_a {c}") for c in "rgb"} <= labels
    assert {("light 1", f"I_L {c}") for c in "rgb"} | {("light 1", f"L {c}") for c in "xyz"} <= (
        labels
    )
    assert {("geometry", f"{v} {c}") for v in "NV" for c in "xyz"} <= labels
    assert {("material", "n"), ("model", "model"), ("model", "gate_specular")} <= labels
    assert len(scene.fields) == 27


def test_nudges_follow_their_scales():
    scene = model.Scene.open(POINT_P)
    n, k_d_r = field(scene, "material", "n"), field(scene, "material", "k_d", 0)
    k_d_b, L_x = field(scene, "material", "k_d", 2), field(scene, "lights", 0, "L", 0)
    # n on the R10 log scale: 50 → 63 → 80 → 100; a decade with shift; below 1 to 0 and back.
    texts, s = [], scene
    for _ in range(3):
        s = s.nudged(n, 1)
        texts.append(s.text(n))
    assert texts == ["63", "80", "100"]
    assert scene.nudged(n, 1, big=True).text(n) == "500"
    assert scene.nudged(n, -1).text(n) == "40"
    huge = scene.with_text(n, "1e300")  # beyond float64's log: the series in decimals
    assert huge.nudged(n, 1).text(n) == "1.25E+300" and huge.nudged(n, -1).text(n) == "8E+299"
    one = scene.with_text(n, "1")
    assert one.nudged(n, -1).text(n) == "0" and one.nudged(n, -1).nudged(n, 1).text(n) == "1"
    # Colours by 0.05 (0.25 with shift), never below 0; a vector by a tenth of its decade.
    assert scene.nudged(k_d_r, 1).text(k_d_r) == "0.65"
    assert scene.nudged(k_d_r, -1, big=True).text(k_d_r) == "0.35"
    assert scene.nudged(k_d_b, -1).text(k_d_b) == "0"
    assert scene.nudged(L_x, 1).text(L_x) == "-9" and scene.nudged(L_x, -1, True).text(L_x) == "-20"
    with pytest.raises(ProblemError, match="zero length"):  # ⟨0, 0, 0⟩ is refused, not shown
        scene.nudged(L_x, 1, big=True)
    N_x = field(scene, "geometry", "N", 0)
    assert scene.nudged(N_x, 1).text(N_x) == "-1.9"
    # Model and switches flip.
    model_field = field(scene, "problem", "model")
    assert scene.nudged(model_field, 1).problem().model == "blinn-phong"
    gate = field(scene, "problem", "gate_specular")
    assert scene.nudged(gate, 1).problem().gate_specular is False


@pytest.mark.parametrize(
    "text, message",
    [
        ("abc", '[material] "k_d"[0] is "abc", not a number; give a number'),
        ("-1", '[material] "k_d" is negative; give a reflection coefficient of 0 or more'),
        ("nan", '[material] "k_d"[0] is NaN; give a finite number.'),
        ("1e999", '[material] "k_d"[0] is of order 1E+999'),
        ("9" * 500, '[material] "k_d"[0] has 500 digits'),
    ],
    ids=["text", "negative", "nan", "huge", "long"],
)
def test_typed_values_are_refused_in_the_loaders_one_line_words(text, message):
    scene = model.Scene.open(POINT_P)
    with pytest.raises(ProblemError) as info:
        scene.with_text(field(scene, "material", "k_d", 0), text)
    assert message in str(info.value) and "\n" not in str(info.value)
    assert str(info.value).startswith(POINT_P)


def test_a_zero_normal_is_refused_with_the_loaders_message():
    scene = model.Scene.open(POINT_P).with_text(field(model.Scene.open(POINT_P), "geometry",
                                                      "N", 0), "0")
    with pytest.raises(ProblemError, match=r'\[geometry\] "N" has zero length'):
        scene.with_text(field(scene, "geometry", "N", 2), "0")


def test_the_derivation_is_the_engines_and_the_file_answer_applies_only_unedited():
    scene = model.Scene.open(POINT_P)
    d = views.derivation(scene.problem(), "exact")
    assert d.value("I_unclamped").exact == "[3√2/10 + 31/50, 3√2/10 + 31/50, 0]"
    assert d.value("I").decimal == (1.0, 1.0, 0.0) and d.checks == {"I": True, "I_unclamped": True}
    edited = scene.nudged(field(scene, "material", "n"), 1)
    assert edited.edited and views.derivation(edited.problem(), "float64").checks == {}


def test_the_preview_marks_the_point_where_the_sphere_has_its_colour():
    # Point P with k_s = 0 and I_L = 0.5: no clamp, I = 0.12 + 0.5·0.6·√2/2 (lecture Q8's data).
    scene = model.Scene.open(POINT_P)
    for c in range(3):
        scene = scene.with_text(field(scene, "material", "k_s", c), "0")
        scene = scene.with_text(field(scene, "lights", 0, "I_L", c), "0.5")
    problem = scene.problem()
    want = phong((-2, 0, 2), (-10, 0, 0), (0, 0, 10), 0.2, 0.6, 0.6, 0, 50, I_L=0.5)
    assert want == pytest.approx(0.12 + 0.3 * SQRT2 / 2)
    rgb, (row, col), visible = views.sphere_image(views.point_sphere(problem, 64), problem, 64)
    assert visible and row == 32 and col == 9  # N̂ = ⟨−1, 0, 1⟩/√2: left of centre, mid-height
    assert rgb[row, col, 0] == pytest.approx(want, abs=0.005)
    assert rgb[row, 64 - 1 - col, 0] == pytest.approx(0.12, abs=1e-9)  # the mirror: unlit
    pic = views.picture(problem, 32)
    assert pic.marked == (16, 4) and "+ marks the point" in pic.caption
    assert "+" in pic.text.plain


def test_a_point_facing_away_from_the_eye_is_said_not_marked():
    scene = model.Scene.open(POINT_P)
    scene = scene.with_text(field(scene, "geometry", "V", 2), "-10")  # the eye behind
    pic = views.picture(scene.problem(), 16)
    assert pic.marked is None and "faces away" in pic.caption


def test_a_sweep_is_charted_and_a_sphere_previewed_from_the_batch_path():
    sweep = model.Scene.open("problems/q09-grey-world-sweep.toml").problem()
    pic = views.picture(sweep, 32)
    assert "sweep" in pic.caption and "mirror point" in pic.text.plain
    sphere = model.Scene.open("problems/s04-sphere-brightest.toml").problem()
    pic = views.picture(sphere, 15)
    assert pic.marked == (7, 7)  # the front point, facing the eye: the centre pixel


def test_check_answers_through_check():
    problem = model.Scene.open(POINT_P).problem()
    assert views.check_answer(problem, "1,1,0").ok
    assert views.check_answer(problem, "I_unclamped = 1.04, 1.04, 0").ok  # the notes' 1.04
    wrong = views.check_answer(problem, "0.5443")
    assert not wrong.ok and "V_reversed" in [m.name for m in wrong.mistakes]
    text = views.report_text(wrong).plain
    assert "✗ Wrong" in text and "V_reversed" in text and "First wrong step" in text
    with pytest.raises(ProblemError, match='unknown step "colour"'):
        views.check_answer(problem, "colour = 1,1,0")
    with pytest.raises(ProblemError, match="not an answer"):
        views.check_answer(problem, "yellow")


def test_a_saved_scene_is_read_back_by_the_loader_and_replays_its_key(tmp_path):
    scene = model.Scene.open(POINT_P)
    scene = scene.nudged(field(scene, "lights", 0, "L", 2), 1)  # L = ⟨−10, 0, 1⟩
    path = model.save_scene(scene, tmp_path / "turned.toml")
    loaded = load_problem(path)
    assert loaded.lights[0].L == (-10, 0, 1) and loaded.n == 50
    solved = derive(shade(loaded, "exact"))
    assert solved.checks == {"I": True, "I_unclamped": True}  # the written answer key replays
    want = phong((-2, 0, 2), (-10, 0, 1), (0, 0, 10), 0.2, 0.6, 0.6, 0.5, 50)
    assert solved.value("I_unclamped").decimal[0] == pytest.approx(want, rel=1e-12)
    assert "edited from q08-point-p.toml" in loaded.source and loaded.reading is None
    with pytest.raises(ProblemError, match="exists"):
        model.save_scene(scene, path)
    with pytest.raises(ProblemError, match="ends in .toml"):
        model.save_scene(scene, tmp_path / "turned.txt")
    with pytest.raises(ProblemError, match="no such folder"):
        model.save_scene(scene, tmp_path / "missing" / "x.toml")
    (tmp_path / "elsewhere.toml").symlink_to(tmp_path / "nowhere.toml")  # a dangling link
    with pytest.raises(ProblemError, match="exists"):
        model.save_scene(scene, tmp_path / "elsewhere.toml")
    (tmp_path / "elsewhere.toml").unlink()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["turned.toml"]  # no temporary left


def test_a_title_with_a_newline_and_quotes_is_saved_as_toml_that_reads_back(tmp_path):
    scene = model.Scene.open(POINT_P)
    data = dict(scene.data, problem=dict(scene.data["problem"], title='a "b"\nc\\d\x7f'))
    odd = model.Scene(data, scene.origin)
    path = model.save_scene(odd, tmp_path / "odd.toml")
    assert load_problem(path).title == 'a "b"\nc\\d\x7f'


def test_an_unedited_sweep_is_saved_with_its_sections_and_key(tmp_path):
    scene = model.Scene.open("problems/q09-grey-world-sweep.toml")
    path = model.save_scene(scene, tmp_path / "sweep.toml")
    assert tomllib.loads(path.read_text())["sweep"] == {"from": [-4, 0, 0], "to": [4, 0, 0],
                                                      "steps": 201}
    from phongcalc.answers.sweep import solve_sweep

    answer = solve_sweep(load_problem(path), "float64")
    assert answer.checks == {"I": True, "I_unclamped": True}


def test_toml_values_are_exact():
    """The saved numbers read back as the same exact decimals (tomli-w, as generate writes)."""
    text = model.toml_text({"m": {"a": Decimal("0.65"), "b": Decimal("1E+20"),
                                  "c": model.toml_types(Fraction(3, 8)),
                                  "d": Decimal("-0.000001"), "v": [Decimal("0.1"), 2]}})
    back = tomllib.loads(text, parse_float=Decimal)["m"]
    assert back == {"a": Decimal("0.65"), "b": Decimal("1E+20"), "c": Decimal("0.375"),
                    "d": Decimal("-0.000001"), "v": [Decimal("0.1"), 2]}
    assert "v = [0.1, 2]" in text  # a vector on one line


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
        keys = plain(app.query_one("#help"))
        for key in ("ctrl+t", "ctrl+s", "ctrl+z", "ctrl+n", "shift+← →"):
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
                await pilot.resize_terminal(*size)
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


# Snapshots: one of each kind of lecture problem (a point and its sphere; a sweep's chart) ------
@pytest.mark.parametrize("name", ["q08-point-p", "q09-grey-world-sweep"])
def test_snapshot_of_a_lecture_problem(snap_compare, name):
    app = ExploreApp(model.Scene.open(f"problems/{name}.toml"), rest=None)

    async def settled(pilot):
        await pilot.app.settled()

    assert snap_compare(app, terminal_size=(140, 44), run_before=settled)


# The command ------------------------------------------------------------------------------------
runner = CliRunner()


def test_explore_without_textual_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "textual", None)  # import textual raises ImportError
    result = runner.invoke(cli, ["explore", "q08"])
    assert result.exit_code == 2
    assert "pip install 'phongcalc[explore]'" in result.output
    assert len(result.output.strip().splitlines()) == 1 and "Traceback" not in result.output


def test_explore_refuses_a_bad_file_and_a_non_terminal_in_one_line(tmp_path):
    result = runner.invoke(cli, ["explore", "nothing-like-it"])
    assert result.exit_code == 2 and "no such file or bundled problem" in result.output
    bad = tmp_path / "bad.toml"
    bad.write_text('[problem]\ntitle = "x"\n')
    result = runner.invoke(cli, ["explore", str(bad)])
    assert result.exit_code == 2 and "missing section [ambient]" in result.output
    result = runner.invoke(cli, ["explore", "q08"])
    assert result.exit_code == 2 and "needs a terminal" in result.output


def test_help_does_not_load_textual():
    code = (
        "import sys\nsys.argv = ['phongcalc', '--help']\nfrom phongcalc.cli import main\n"
        "try:\n    main()\nexcept SystemExit:\n    pass\n"
        "print('textual' in sys.modules, file=sys.stderr)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert "explore" in done.stdout
    assert done.stderr.strip().splitlines()[-1] == "False"
