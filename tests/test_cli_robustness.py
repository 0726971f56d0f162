"""A hostile new user's inputs: each gets one located line on stderr and exit 2, never a
traceback, NaN or a colour that contradicts the problem's answer.

Each test is a bug found in the robustness review (the input that broke it is in the test).
The expected values are the lecture's: point P (question 8) is I = [1, 1, 0], the grey world's
mirror point (question 9) I = 1.
"""

import json

import pytest
from typer.testing import CliRunner

from conftest import ROOT
from phongcalc.cli import app

runner = CliRunner()

POINT_P = "problems/q08-point-p.toml"
SWEEP = "problems/q09-grey-world-sweep.toml"
SPHERE = "problems/s03-sphere-darkest.toml"


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def one_line_error(result, *pieces, code=2):
    """Exit ``code``, exactly one line on stderr holding every piece, no traceback."""
    assert result.exit_code == code, (result.stdout, result.stderr)
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    lines = result.stderr.splitlines()
    assert len(lines) == 1, lines
    for piece in pieces:
        assert piece in lines[0]
    assert "Traceback" not in result.stdout + result.stderr


def point_p_with(tmp_path, old, new, name="p.toml"):
    text = (ROOT / POINT_P).read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / name
    path.write_text(text.replace(old, new), encoding="utf-8")
    return path


# compare -----------------------------------------------------------------------------------
def test_compare_with_n_1e308_says_4n_is_too_large(tmp_path):
    """Was OverflowError from float(4n) in the Blinn-Phong row's label."""
    path = point_p_with(tmp_path, "n = 50", "n = 1e308")
    one_line_error(run("compare", path), '"n" is too large', "give n ≤ 4e307")


def test_compare_prints_huge_terms_briefly(tmp_path):
    """k_d = 1e308 printed 300-digit columns; the terms are now in e-notation."""
    path = point_p_with(tmp_path, "k_d = [0.6, 0.6, 0]", "k_d = [1e308, 1e308, 1e308]")
    result = run("compare", path)
    assert result.exit_code == 0
    assert "7.071e+307" in result.stdout
    assert max(len(line) for line in result.stdout.splitlines()) < 400


# shader and demo ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "old, new, what",
    [
        ("n = 50", "n = 1e400", '"n"'),  # was OverflowError in float(n)
        ("n = 50", "n = 1e308", '"n"'),  # was a uniform that is inf on the GPU
        ("k_d = [0.6, 0.6, 0]", "k_d = [1e39, 1, 1]", '"k_d"'),
    ],
)
@pytest.mark.parametrize("command", ["shader", "demo"])
def test_shader_values_beyond_float32_are_refused(tmp_path, old, new, what, command):
    path = point_p_with(tmp_path, old, new)
    extra = ["--out", tmp_path / "demo"] if command == "demo" else []
    one_line_error(run(command, path, *extra), what, "32-bit float")


def test_demo_with_a_normal_of_1e400_is_drawn_without_nan(tmp_path):
    """Was OverflowError: the demo turned N into floats before normalizing it."""
    path = point_p_with(tmp_path, "N = [-2, 0, 2]", "N = [-2e400, 0, 2e400]")
    result = run("demo", path, "--out", tmp_path / "demo")
    assert result.exit_code == 0, result.stderr
    page = (tmp_path / "demo" / "index.html").read_text(encoding="utf-8")
    assert "NaN" not in page and "Infinity" not in page


# check -------------------------------------------------------------------------------------
@pytest.mark.parametrize("answer", ["1e400", "0e400"])
def test_check_a_huge_answer_is_no_traceback(answer):
    """Was OverflowError: 10.0 ** 400 in the stated rounding."""
    result = run("check", POINT_P, "--answer", answer)
    assert result.exit_code in (1, 2)
    assert result.exception is None or isinstance(result.exception, SystemExit)
    if answer == "1e400":
        one_line_error(result, '--answer: "1e400" is too large')


def test_check_a_huge_answer_in_a_csv_row_is_that_rows_error(tmp_path):
    answers = tmp_path / "class.csv"
    answers.write_text("id,answer\nalice,1.04\ndan,1e400\n", encoding="utf-8")
    result = run("check", POINT_P, "--answers", answers, "--unclamped")
    assert result.exit_code == 1
    assert result.stderr.splitlines() == [f'{answers}:3: "1e400" is too large; give the value you '
                                          "computed."]
    assert "alice" in result.stdout


def test_check_a_binary_csv_is_not_utf8(tmp_path):
    """Was UnicodeDecodeError: only OSError was caught."""
    answers = tmp_path / "class.csv"
    answers.write_bytes(b"\xff\xfe\x00id")
    one_line_error(run("check", POINT_P, "--answers", answers), "class.csv: not UTF-8")


@pytest.mark.parametrize("text", ["", "id,answer\n", "# nothing yet\n"])
def test_check_a_csv_without_answers_is_an_error(tmp_path, text):
    """Was "0 of 0 right." and exit 0."""
    answers = tmp_path / "class.csv"
    answers.write_text(text, encoding="utf-8")
    one_line_error(run("check", POINT_P, "--answers", answers), "holds no answers")


@pytest.mark.parametrize("tolerance", ["nan", "inf"])
def test_check_tolerance_must_be_finite(tolerance):
    """nan marked the right answer 1,1,0 wrong; inf marked everything right."""
    one_line_error(
        run("check", POINT_P, "--answer", "1,1,0", "--tolerance", tolerance),
        f"--tolerance {tolerance} is not a finite number",
    )


def test_check_out_without_answers_is_an_error(tmp_path):
    """Was silently ignored: no report written, exit 0."""
    out = tmp_path / "r.json"
    one_line_error(run("check", POINT_P, "--answer", "1,1,0", "--out", out), "--answers")
    assert not out.exists()


@pytest.mark.parametrize("path, section", [(SWEEP, "sweep"), (SPHERE, "sphere")])
def test_check_refuses_sweeps_and_spheres(path, section):
    """The sweep's answer is its mirror point's I = 1 (lecture Q9), but check compared the
    student's 1 with the first sample's 0.595 and said "wrong"."""
    one_line_error(run("check", path, "--answer", "1"), f"[{section}] problems cannot be checked")


# list --------------------------------------------------------------------------------------
def test_list_a_title_with_brackets_is_text_not_markup(tmp_path):
    """Was rich.errors.MarkupError for a title holding "[/b]"."""
    point_p_with(tmp_path, 'title = "Colour of point P"', 'title = "a [/b] c [bold]x"')
    result = run("list", tmp_path)
    assert result.exit_code == 0, result.stderr
    assert "[/b]" in result.stdout


def test_list_errors_go_to_stderr_whole(tmp_path):
    """Errors were wrapped into the table (and "[materials]" eaten as markup), on stdout."""
    point_p_with(tmp_path, "[material]", "[materials]", name="bad.toml")
    point_p_with(tmp_path, "x", "x", name="good.toml")
    result = run("list", tmp_path)
    assert result.exit_code == 2
    [line] = result.stderr.splitlines()
    assert line.startswith(f'{tmp_path / "bad.toml"}: unknown section "[materials]"')
    assert "good.toml" in result.stdout


def test_list_does_not_show_a_sweeps_first_point_as_its_answer():
    """q09's sweep expects I = [1, 1, 1] (the mirror point); list showed [0.595, …] beside it."""
    result = runner.invoke(app, ["list"], env={"COLUMNS": "200"})
    assert result.exit_code == 0
    [row] = [line for line in result.stdout.splitlines() if "q09-grey-world-sweep" in line]
    assert "0.595" not in row and "sweep: see phongcalc solve" in row


@pytest.mark.parametrize("make, message", [
    (lambda p: p.mkdir(), "holds no .toml problem files"),  # was an empty table and exit 0
    (lambda p: p.write_text("x"), "is not a folder"),  # was "no such folder"
])
def test_list_of_an_empty_folder_or_a_file(tmp_path, make, message):
    target = tmp_path / "x"
    make(target)
    one_line_error(run("list", target), message)


# render, solve --plot, bench ---------------------------------------------------------------
def test_render_out_must_be_png(tmp_path):
    """Was a PNG written under a .jpg or .txt name."""
    out = tmp_path / "s03.jpg"
    one_line_error(run("render", SPHERE, "--out", out, "--size", "8"), "ending in .png")
    assert not out.exists()


def test_solve_plot_must_be_png(tmp_path):
    """Was matplotlib's ValueError "Format 'txt' is not supported"."""
    one_line_error(run("solve", SWEEP, "--plot", tmp_path / "q9.txt"), "ending in .png")


@pytest.mark.parametrize("args, message", [
    (["--problems", "no-such-folder"], "no such folder"),  # was the built-in suite, silently
    (["--plot", "trade-off.svg"], "ending in .png"),  # was a ValueError after the whole run
    (["--plot", "/no/such/folder/t.png"], "its folder does not exist"),
])
def test_bench_bad_paths_fail_before_the_run(args, message):
    one_line_error(run("bench", *args), message)


def test_render_a_mesh_with_coordinates_near_1e308(tmp_path):
    """Was a numpy overflow warning and inf in the normals; the mesh is scaled into the sphere,
    so it must look exactly like the same triangle at unit size."""
    tri = "v 0 0 {s}\nv {s} 0 0\nv 0 {s} 0\nf 1 2 3\n"
    images = []
    for scale in ("1e308", "1", "1e-300"):
        obj, out = tmp_path / f"t{scale}.obj", tmp_path / f"t{scale}.png"
        obj.write_text(tri.format(s=scale), encoding="utf-8")
        result = run("render", SPHERE, "--mesh", obj, "--size", "16", "--out", out)
        assert result.exit_code == 0 and "Warning" not in result.stderr, result.stderr
        images.append(out.read_bytes())
    assert images[0] == images[1] == images[2]


# generate ----------------------------------------------------------------------------------
def test_generate_a_problem_that_cannot_be_varied_makes_no_folder(tmp_path, monkeypatch):
    """Was an empty output folder left behind by a problem that cannot be varied (a sphere
    then; spheres are varied now, issue 16: no draw at all stands in for an unreachable one)."""
    import phongcalc.homework.generate

    monkeypatch.setattr(phongcalc.homework.generate, "ATTEMPTS", 0)
    out = tmp_path / "variants"
    one_line_error(run("generate", POINT_P, "--out", out), "vary this problem by hand")
    assert not out.exists()


def test_generate_count_has_a_ceiling(tmp_path):
    """--count 100000 ran for minutes writing files (each variant is solved exactly)."""
    one_line_error(
        run("generate", POINT_P, "--count", "100000", "--out", tmp_path), "at most 1000"
    )


# what was right already: a few of the many inputs tried, kept so they stay right ----------
@pytest.mark.parametrize("old, new, piece", [
    ("n = 50", "n = nan", '"n" is NaN'),
    ("n = 50", 'n = "1e400"', 'the string "1e400"'),
    ("N = [-2, 0, 2]", "N = [-0.0, 0.0, -0.0]", '"N" has zero length'),
    ("[material]", "[material]\nfoo = 1", 'unknown key "foo"'),
])
def test_bad_values_in_a_file(tmp_path, old, new, piece):
    one_line_error(run("solve", point_p_with(tmp_path, old, new)), piece)


@pytest.mark.parametrize("precision", ["mp:0", "mp:abc", "mp:", "float128"])
def test_bad_precisions(precision):
    one_line_error(run("solve", POINT_P, "-p", precision), f'--precision "{precision}"')


def test_a_point_light_at_p_and_an_eye_at_p():
    flags = ["eval", "--I-a", "0.2", "--k-a", "0.6", "--k-d", "0.6", "--k-s", "0.5", "--n", "50",
             "--N", "0,0,1", "--P", "0,0,-10"]
    one_line_error(run(*flags, "--eye", "0,0,0", "--light", "I_L=1 position=0,0,-10"),
                   '"position" is at P')
    one_line_error(run(*flags, "--eye", "0,0,-10", "--light", "I_L=1 L=0,0,1"), "--eye is at P")


def test_the_fixed_commands_still_give_the_lectures_answer():
    result = run("solve", POINT_P, "-f", "json", "-p", "float64")
    assert json.loads(result.stdout)[0]["I"] == [1, 1, 0]
    assert run("check", POINT_P, "--answer", "1,1,0").exit_code == 0
    assert run("compare", POINT_P).exit_code == 0
    assert run("shader", POINT_P).exit_code == 0


def test_a_sweep_to_1e308_prints_no_overflow_warning(tmp_path):
    """numpy's norm overflowed (RuntimeWarning on stderr) for the distances along the line and
    to the point light; hypot does not."""
    text = (ROOT / SWEEP).read_text(encoding="utf-8").replace("to = [4, 0, 0]",
                                                               "to = [1e308, 0, 1e308]")
    text = text[: text.index("[expected]")]  # another line: the peak is not q9's (exit 1)
    path = tmp_path / "far.toml"
    path.write_text(text, encoding="utf-8")
    result = run("solve", path, "-p", "float64", "-f", "json")
    assert result.exit_code == 0
    assert result.stderr == ""
    assert "NaN" not in result.stdout and "Infinity" not in result.stdout


# spheres at extreme scales -----------------------------------------------------------------
def sphere_with(tmp_path, old, new, name="s.toml"):
    text = (ROOT / SPHERE).read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / name
    path.write_text(text.replace(old, new), encoding="utf-8")
    return path


@pytest.mark.parametrize("old, new, piece", [
    ("radius = 1", "radius = 1e308", '"radius" is out of range'),  # solve printed N̂·L̂ = nan
    ("radius = 1", "radius = 1e-300", '"radius" is out of range'),  # render: IndexError
    ("center = [0, 0, 0]", "center = [1e308, 0, 0]", '"center" is out of range'),
    ("V = [0, 0, 1]", "eye = [0, 0, 1e308]", '"eye" is out of range'),  # overflow warnings
    ("V = [0, 0, 1]", "eye = [0, 0, 1e7]", "more than a million radii"),  # render: IndexError
])
@pytest.mark.parametrize("command", ["solve", "render"])
def test_a_sphere_beyond_what_floats_can_draw(tmp_path, old, new, piece, command):
    path = sphere_with(tmp_path, old, new)
    extra = ["--size", "8", "--out", tmp_path / "s.png"] if command == "render" else []
    one_line_error(run(command, path, *extra), piece)


def test_a_sphere_scaled_by_1e_29_renders_exactly_as_s03(tmp_path):
    """Orthographic: the picture does not depend on the sphere's size."""
    out = []
    for scale in ("1", "1e-29", "1e29"):
        path = sphere_with(tmp_path, "radius = 1", f"radius = {scale}", name=f"{scale}.toml")
        png = tmp_path / f"{scale}.png"
        result = run("render", path, "--size", "16", "--out", png)
        assert result.exit_code == 0 and "Warning" not in result.stderr, result.stderr
        out.append(png.read_bytes())
    assert out[0] == out[1] == out[2]


def test_float16_render_with_a_far_eye_is_not_a_wrong_colour(tmp_path):
    """V = eye − P ≈ 9e5 overflowed float16 (largest 65504) to inf: pixels off by 90/255.
    Directions are now shortened by a power of two before the cast."""
    path = sphere_with(tmp_path, "V = [0, 0, 1]", "eye = [0, 0, 9e5]")
    images = {}
    for precision in ("float16", "float32"):
        png = tmp_path / f"{precision}.png"
        result = run("render", path, "--size", "16", "--out", png, "-p", precision)
        assert result.exit_code == 0 and "Warning" not in result.stderr, result.stderr
        images[precision] = png.read_bytes()
    assert images["float16"] == images["float32"]


# the command line itself -------------------------------------------------------------------
def test_bare_phongcalc_prints_its_help_not_a_one_line_error():
    """Was the whole help squeezed onto one stderr line, exit 2."""
    result = runner.invoke(app, [], prog_name="phongcalc")
    assert result.exit_code == 0
    assert result.stdout.startswith("Usage: phongcalc") and "solve" in result.stdout
    assert result.stderr == ""


def test_a_typo_in_a_command_is_suggested_without_stray_punctuation():
    """Was "Did you mean 'solve'?; see phongcalc --help."."""
    result = runner.invoke(app, ["sovle", POINT_P], prog_name="phongcalc")
    one_line_error(result, "Did you mean 'solve'? see phongcalc --help.")


# reported by the robustness review, fixed in arith.py, load.py and steps.py -------------------
@pytest.mark.parametrize("precision", ["mp:1", "mp:4", "mp:99999"])
def test_mp_digits_outside_the_range_name_the_range(precision):
    one_line_error(run("solve", POINT_P, "-p", precision), "from 5 to 10000", "mp:50")


@pytest.mark.parametrize(
    ("old", "new", "said"),
    [
        ("n = 50", "n = 1979-05-27", '"n" is the date or time 1979-05-27'),
        ("n = 50", "n = 1.5e401", "\"n\" is of order 1E+401"),
    ],
)
def test_values_are_described_as_written(tmp_path, old, new, said):
    result = run("solve", point_p_with(tmp_path, old, new))
    one_line_error(result, said)
    assert "Decimal(" not in result.stderr and "datetime" not in result.stderr


def test_an_exact_value_beyond_4300_digits_is_answered_certified(tmp_path, monkeypatch):
    # 200 lights at L = (i, 1, 1): the exact sum's denominator passes Python's str limit and
    # sympy's time; exact mode answers with the certified value and says so (issue 13).
    import phongcalc.model.engine

    monkeypatch.setattr(phongcalc.model.engine, "EXACT_BUDGET", 1.0)  # the test need not wait 8 s
    lights = "".join(f"\n[[lights]]\nI_L = 1\nL = [{i}, 1, 1]\n" for i in range(200))
    text = (ROOT / POINT_P).read_text(encoding="utf-8")
    text = text[: text.index("[[lights]]")] + lights + text[text.index("[geometry]"):]
    text = text[: text.index("[expected]")]  # 200 lights: not point P's I_unclamped (exit 1)
    path = tmp_path / "many.toml"
    path.write_text(text.replace("N = [-2, 0, 2]", "N = [0, 0, 1]"), encoding="utf-8")
    result = run("solve", path, "-f", "json")
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)[0]
    assert out["I"] == [1, 1, 0]  # the exact I_unclamped is 31/50 + Σ > 1 in r and g
    assert any("shown instead: mpmath" in w for w in out["warnings"])
    assert "Traceback" not in result.output
