"""``phongcalc explore``'s model adapter: bundled names, fields and nudges, typed values, the
preview, checking and saving (the app itself, headless, is ``tests/test_explore.py``).

Values come from the lecture (point P, question 8: N̂·L̂ = √2/2, R̂·V̂ = 1, I = [1, 1, 0],
exactly 0.62 + 3√2/10 before the clamp) and, for the scenes the keys make, from the shared
oracle (``tests/oracle.py``).
"""

import io
import math
import tomllib
from decimal import Decimal
from fractions import Fraction
from pathlib import Path

import pytest
from rich.console import Console
from typer.testing import CliRunner

import oracle
from conftest import ROOT
from phongcalc.cli import app as cli
from phongcalc.errors import ProblemError
from phongcalc.explain.steps import derive
from phongcalc.explore import model, views
from phongcalc.input.toml import load_problem
from phongcalc.model.engine import shade
from test_bad_input import refused

POINT_P = "problems/q08-point-p.toml"
SQRT2 = math.sqrt(2)
POINT_P_I = 0.62 + 3 * SQRT2 / 10  # lecture Q8, exactly (the notes' rounded 1.04)


def phong(N, L, V, I_a, k_a, k_d, k_s, n, I_L=1.0):
    """One channel of the model from the shared oracle (tests/oracle.py, 60 digits): the
    lecture's question 1, one light along L, every number as written (grey)."""
    # Every number as the decimal it is written as (0.2 is 1/5, not the float nearest it).
    spec = {"I_a": str(I_a), "k_a": str(k_a), "k_d": str(k_d), "k_s": str(k_s), "n": str(n),
            "N": [str(x) for x in N], "V": [str(x) for x in V],
            "lights": [{"I_L": str(I_L), "L": [str(x) for x in L]}]}
    return float(oracle.shade(spec).I_unclamped[0])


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


# The model adapter ------------------------------------------------------------------------------
def test_bundled_names_resolve_and_ambiguous_or_unknown_ones_are_one_line_errors():
    assert model.resolve("q08").name == "q08-point-p.toml"
    assert model.resolve("q08-point-p.toml").name == "q08-point-p.toml"
    assert model.resolve(POINT_P).name == "q08-point-p.toml"
    with pytest.raises(ProblemError, match="q09-grey-world-point.toml, q09-grey-world-sweep"):
        model.resolve("q09")
    with pytest.raises(ProblemError, match="no such file") as info:
        model.resolve("nothing-like-it")
    assert "\n" not in str(info.value)
    tour = [p.name for p in model.lecture_problems()]
    assert tour == sorted(p.name for p in (ROOT / "problems").glob("q*.toml"))
    assert tour[0].startswith("q03") and len(tour) == 8


def test_a_name_is_found_as_every_command_finds_it_whatever_folder_is_current(tmp_path,
                                                                            monkeypatch):
    """explore looked in ./problems first: a folder there shadowed the bundled q08."""
    from phongcalc.input.bundled import problem_file

    (tmp_path / "problems").mkdir()
    (tmp_path / "problems" / "q08-mine.toml").write_text("[problem]\n", encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    assert model.resolve("q08") == problem_file("q08")
    assert model.resolve("q08").name == "q08-point-p.toml"
    assert model.resolve("problems/q08-mine.toml") == Path("problems/q08-mine.toml")


def test_an_absolute_path_that_is_no_file_is_one_line_not_a_traceback(tmp_path):
    """It was pathlib's NotImplementedError ("Non-relative patterns are unsupported")."""
    missing = tmp_path / "nothing.toml"
    with pytest.raises(ProblemError, match="no such file"):
        model.resolve(str(missing))
    result = CliRunner().invoke(cli, ["explore", str(missing)])
    refused(result, line=(
        f"{missing}: no such file; give a .toml file or a name from problems/, as q08."
    ))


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


def test_a_step_that_cannot_be_checked_is_shown_so_not_blamed(tmp_path):
    """A Gouraud triangle's N̂·L̂ typed without a vertex is not checked (never a first wrong
    step: the report named none, and the view looked it up)."""
    text = (ROOT / "problems/t01-gouraud-misses-highlight.toml").read_text(encoding="utf-8")
    path = tmp_path / "gouraud.toml"
    path.write_text(text.replace('shading = "all"', 'shading = "gouraud"'), encoding="utf-8")
    report = views.check_answer(load_problem(path), "N_dot_L = 0.3")
    assert not report.checked and report.first_wrong is None
    shown = views.report_text(report).plain
    assert "not checked" in shown and "give the vertex" in shown
    assert "First wrong step" not in shown and "✗" not in shown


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
