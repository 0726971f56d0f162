"""Issue 13's reproductions: every number shown is right to its last digit, or phongcalc says why.

Truths are computed here, independently of the engine: the lecture's formula in mpmath at 600
digits, straight from the files' exact decimals (no careful forms: at that precision the plain
ones are exact enough), Blinn-Phong with Ĥ = normalize(L̂ + V̂), and OpenGL 2.1 §2.14.1 for the
spotlight rule. The files in tests/data are copies of ../shared/repro (its README quotes the same
truths from 1500- and 3000-digit evaluations).
"""

import json
import tomllib
from decimal import Decimal
from fractions import Fraction
from pathlib import Path

import mpmath
import pytest
from typer.testing import CliRunner

from phongcalc.cli import app
from phongcalc.explain.steps import derive
from phongcalc.input.toml import load_problem
from phongcalc.model.engine import reference_shading, shade, shade_exact

DATA = Path(__file__).parent / "data"
runner = CliRunner()
mp = mpmath.MPContext()
mp.dps = 600


def mpf(x) -> mpmath.mpf:
    q = Fraction(Decimal(str(x))) if not isinstance(x, Fraction) else x
    return mp.mpf(q.numerator) / q.denominator


def unit(v):
    v = [mpf(x) if not isinstance(x, mpmath.mpf) else x for x in v]
    length = mp.sqrt(sum(x * x for x in v))
    return [x / length for x in v]


def dot(u, v):
    return sum(a * b for a, b in zip(u, v, strict=True))


def truth_of(path: Path) -> mpmath.mpf:
    """The grey I_unclamped of a one-light point file with L given, by the lecture's formula."""
    data = tomllib.loads(path.read_text(), parse_float=Decimal)
    m, light, g = data["material"], data["lights"][0], data["geometry"]
    grey = lambda x: mpf(x[0] if isinstance(x, list) else x)  # noqa: E731
    N, L, V = unit(g["N"]), unit(light["L"]), unit(g["V"])
    I_L, n = grey(light["I_L"]), mpf(m["n"])
    NL = dot(N, L)
    if data["problem"].get("model", "phong") == "phong":
        R = [2 * a * NL - b for a, b in zip(N, L, strict=True)]
        spec = dot(R, V)
    else:
        spec = dot(N, unit([a + b for a, b in zip(L, V, strict=True)]))
    I = grey(data["ambient"]["I_a"]) * grey(m["k_a"]) + I_L * grey(m["k_d"]) * max(NL, 0)
    if NL > 0:
        I += I_L * grey(m["k_s"]) * mp.power(max(spec, 0), n)
    return I


def solve_json(path, *args):
    result = runner.invoke(app, ["solve", str(path), "-f", "json", *args])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    return out[0] if isinstance(out, list) else out


NEAR_MIRROR = ["e12", "big30", "big60", "bo20", "blinn_exact_wrong"]


def test_the_independent_truths_are_the_readmes():
    """The oracle above against the repro README's 1500/3000-digit values (20 digits each)."""
    quoted = {"e12": "0.99451121518927986044", "big30": "0.57672463979555816155",
              "bo20": "0.52868316909113559963"}
    for name, text in quoted.items():
        assert mp.nstr(truth_of(DATA / f"{name}.toml"), 20) == text


@pytest.mark.parametrize("name", NEAR_MIRROR)
def test_exact_decimals_are_right_in_every_shown_digit(name):
    """e12/big30/big60: exact printed 0.99451121768857, then max(0, 1)^n = 1; bo20: 7 digits
    off; blinn_exact_wrong: TypeError. Now the decimal and the shown text are the truth's."""
    path = DATA / f"{name}.toml"
    truth = truth_of(path)
    d = derive(shade(load_problem(path)))  # what JSON and every format print from
    assert d.value("I").decimal[0] == pytest.approx(float(truth), rel=1e-15, abs=0)
    # The text of the answer shows the truth rounded to its shown digits, no more, no less.
    shown = d.value("I").text.strip("[]").split(", ")[0]
    assert shown == mp.nstr(truth, len(shown.replace(".", "").lstrip("0")))


def test_a_value_next_to_one_is_not_shown_as_one():
    """big30's R̂·V̂ is 1 − 5.9e-63: the text says so instead of '1'."""
    path = DATA / "big30.toml"
    d = derive(shade(load_problem(path)))
    text = d.value("R_dot_V", light=0).text
    data = tomllib.loads(path.read_text(), parse_float=Decimal)
    N, L, V = (unit(v) for v in (data["geometry"]["N"], data["lights"][0]["L"],
                                 data["geometry"]["V"]))
    R = [2 * a * dot(N, L) - b for a, b in zip(N, L, strict=True)]
    gap = 1 - dot(R, V)
    assert text == f"1 − {mp.nstr(gap, 6)}"


@pytest.mark.parametrize("name", ["big60", "bo20"])
@pytest.mark.parametrize("precision", ["float64", "mp:50"])
def test_stated_errors_are_the_true_errors(name, precision):
    """big60: mp:50 and float64 print 0 (truth 0.5767) and said their error was 0."""
    path = DATA / f"{name}.toml"
    truth = float(truth_of(path))
    out = solve_json(path, "-p", precision)
    got = out["I"][0]
    # The error stated is the shown decimal's distance from the truth, rounded up to 2 digits
    # (docs/accuracy.md): at least the true error, at most 10 % above it.
    true_error = abs(got - truth)
    slack = 1e-15 * abs(truth) + 1e-300  # the shown decimal vs the JSON float
    assert true_error - slack <= out["errors"]["I"] <= 1.1 * true_error + slack


def test_the_reference_agrees_with_the_truth_where_mp50_did_not():
    ref, why = reference_shading(load_problem(DATA / "big60.toml"))
    assert why is None
    truth = truth_of(DATA / "big60.toml")
    assert abs(ref.I[0] - truth) < mp.mpf(10) ** -40


def test_a_tiny_exponent_far_from_the_mirror():
    """N = L = z, V = [1, 0, 2⁻⁶⁰], n = 1e-6: R̂·V̂ ≈ 2⁻⁶⁰, the factor 0.99996 (float64 and
    float32 gave 0, taking R̂·V̂ as 1 − (1 − R̂·V̂))."""
    V = [mpf(1), mpf(0), mp.mpf(2) ** -60]
    truth = mp.power(dot([0, 0, 1], unit(V)), mpf("1e-6"))
    text = f"""
[problem]
title = "tiny n"
[ambient]
I_a = 0
[material]
k_a = 0
k_d = 0
k_s = 1
n = 1e-6
[[lights]]
I_L = 1
L = [0, 0, 1]
[geometry]
N = [0, 0, 1]
V = [1, 0, {mp.nstr(V[2], 60)}]
"""
    from phongcalc.input.toml import Where, problem_from_mapping

    problem = problem_from_mapping(tomllib.loads(text, parse_float=Decimal), Where("tiny.toml"))
    for precision, tol in (("float64", 1e-15), ("float32", 1e-6)):
        got = float(shade(problem, precision).I[0])
        assert got == pytest.approx(float(truth), rel=tol)


def spot_file(tmp_path, cutoff):
    path = tmp_path / "spot.toml"
    path.write_text(f"""
[problem]
title = "spot"
[ambient]
I_a = 0.2
[material]
k_a = 0.5
k_d = 0.6
k_s = 0.7
n = 10
[[lights]]
I_L = 1
position = [3, 0, 4]
spot_direction = [0, 0, 1]
spot_cutoff = {cutoff}
spot_exponent = 2
[geometry]
P = [0, 0, 0]
N = [0, 0, 1]
eye = [0, 1, 3]
""")
    return path


def test_spot_cutoff_180_is_no_spotlight(tmp_path):
    """OpenGL 2.1 §2.14.1: spot = 1 when the cutoff is 180, whatever exponent and direction.
    The truth: the lecture's formula with no spot factor (phongcalc gave 0.1)."""
    N, L, V = unit([0, 0, 1]), unit([3, 0, 4]), unit([0, 1, 3])
    R = [2 * a * dot(N, L) - b for a, b in zip(N, L, strict=True)]
    truth = mpf("0.1") + mpf("0.6") * dot(N, L) + mpf("0.7") * mp.power(dot(R, V), 10)
    path = spot_file(tmp_path, 180)
    for precision in ("exact", "float64", "mp:30"):
        assert solve_json(path, "-p", precision)["I"][0] == pytest.approx(float(truth), rel=1e-15)
    # The compare table's lecture row and the GLSL both follow the rule.
    from phongcalc.answers.compare import compare
    from phongcalc.gpu.glsl import shader_program

    rows = compare(load_problem(path))
    assert rows[0].I_unclamped[0] == pytest.approx(float(truth), rel=1e-15)
    code = shader_program(load_problem(path)).fragment
    assert "spot_cos_cutoff1 == -1.0 ? 1.0" in code
    # A real cone (90°, the widest): the point, at −L̂·D̂ = −4/5, is outside it: ambient only.
    assert solve_json(spot_file(tmp_path, 90))["I"][0] == pytest.approx(0.1, rel=1e-15)


def test_the_eye_behind_the_surface_is_warned_in_every_format(tmp_path):
    path = tmp_path / "back.toml"
    path.write_text("""
[problem]
title = "back face"
[ambient]
I_a = 0.2
[material]
k_a = 0.5
k_d = 0.6
k_s = 0.7
n = 10
[[lights]]
I_L = 1
L = [0, 0, 1]
[geometry]
N = [0, 0, 1]
V = [0, 1, -1]
""")
    out = solve_json(path)
    assert any("behind the surface" in w for w in out["warnings"])
    for fmt in ("text", "markdown", "latex", "json"):
        result = runner.invoke(app, ["solve", str(path), "-f", fmt])
        assert result.exit_code == 0
        assert "behind the surface (N̂·V̂ < 0)" in result.stderr
    # An eye in front says nothing of the kind.
    path.write_text(path.read_text().replace("V = [0, 1, -1]", "V = [0, 1, 1]"))
    assert not solve_json(path)["warnings"]


def test_exact_falls_back_to_a_certified_value_and_says_so(tmp_path):
    """N = [1e150, 1, 1]: exact refused ("the square root of a 602-digit number"); now the
    certified value, with a warning in the derivation and in JSON."""
    path = tmp_path / "wide.toml"
    path.write_text("""
[problem]
title = "mixed magnitudes"
[ambient]
I_a = 0.1
[material]
k_a = 0.5
k_d = 0.5
k_s = 0.5
n = 3
[[lights]]
I_L = 1
L = [1, 1e-150, 2]
[geometry]
N = [1e150, 1, 1]
V = [3, 1e-140, 1]
""")
    out = solve_json(path)
    assert any("shown instead: mpmath" in w for w in out["warnings"])
    N, L, V = unit([mpf("1e150"), 1, 1]), unit([1, mpf("1e-150"), 2]), unit([3, mpf("1e-140"), 1])
    R = [2 * a * dot(N, L) - b for a, b in zip(N, L, strict=True)]
    truth = mpf("0.05") + mpf("0.5") * dot(N, L) + mpf("0.5") * mp.power(max(dot(R, V), 0), 3)
    assert out["I"][0] == pytest.approx(float(truth), rel=1e-15)


def test_exact_past_its_time_budget_falls_back():
    problem = load_problem(DATA / "bo20.toml")
    shading, notes = shade_exact(problem, budget=1e-3)
    assert notes and "budget of 0.001 s" in notes[0]
    assert abs(shading.I[0] - truth_of(DATA / "bo20.toml")) < mp.mpf(10) ** -25


# Valid input refused, crashes ----------------------------------------------------------------
def test_a_sphere_seen_along_1e309_is_the_sphere_seen_along_x(tmp_path):
    """sv.toml: V = [1e309, 0, 0] ended in OverflowError; a direction scales exactly."""
    text = (DATA / "sv.toml").read_text()
    text = text[: text.index("[expected]")]  # s03's pixels, seen along another V (exit 1)
    (tmp_path / "far.toml").write_text(text)
    far = solve_json(tmp_path / "far.toml")
    text = text.replace("V = [1e309, 0, 0]", "V = [1, 0, 0]")
    (tmp_path / "unit.toml").write_text(text)
    near = solve_json(tmp_path / "unit.toml")
    assert far["darkest"] == near["darkest"] and far["brightest"] == near["brightest"]


def test_points_beyond_float64_are_one_line_errors_and_list_goes_on(tmp_path):
    """sw.toml: a sweep to 1e309 ended in OverflowError and aborted `phongcalc list`."""
    result = runner.invoke(app, ["solve", str(DATA / "sw.toml")])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert '[sweep] "to" is out of range' in result.stderr
    for name in ("sw.toml", "e12.toml"):
        (tmp_path / name).write_text((DATA / name).read_text())
    result = runner.invoke(app, ["list", str(tmp_path)])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert "e12.toml" in result.stdout and "0.9945" in result.stdout


def test_a_subnormal_obj_coordinate_renders(tmp_path):
    """tiny_coord.obj (v 1e-320 0 0 …): 2^1062 overflowed to inf, then NaN, then a crash."""
    from phongcalc.input.obj import read_obj
    from phongcalc.pictures.mesh import render_mesh

    rgb = render_mesh(load_problem("problems/s03-sphere-darkest.toml"),
                      read_obj(DATA / "tiny_coord.obj"), 32, "float64", (0, 0, 0))
    import numpy as np

    assert np.isfinite(rgb).all() and rgb.any()


def test_a_bom_a_deep_nesting_a_device_and_a_fifo(tmp_path):
    import os

    bom = tmp_path / "bom.toml"
    bom.write_bytes(b"\xef\xbb\xbf" + Path("problems/q08-point-p.toml").read_bytes())
    assert solve_json(bom)["I"] == [1, 1, 0]  # lecture Q8
    deep = tmp_path / "deep.toml"
    deep.write_text('[problem]\ntitle = "x"\n[ambient]\nI_a = ' + "[" * 3000 + "]" * 3000)
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    for path, words in ((deep, "nested too deeply"), ("/dev/zero", "not a regular file"),
                        (fifo, "not a regular file")):
        result = runner.invoke(app, ["solve", str(path)])
        assert result.exit_code == 2 and "Traceback" not in result.output
        assert words in result.stderr and len(result.stderr.strip().splitlines()) == 1


def test_mp_digits_past_pythons_int_str_limit():
    """mp:N for N from ~4320 to 10000 crashed on Python's 4300-digit int-to-str limit."""
    out = solve_json("problems/q08-point-p.toml", "-p", "mp:6000")
    assert out["I"] == [1, 1, 0]  # lecture Q8
    # I_unclamped r = 3√2/10 + 31/50 (the lecture's exact form, steps.derive's doctest).
    assert out["I_unclamped"][0] == pytest.approx(float(3 * mp.sqrt(2) / 10 + mpf("0.62")),
                                                  rel=1e-15)


def test_check_with_n_1e18_is_quick_and_small():
    """hugeint_n_1e18.toml: the mistake (k_s·R̂·V̂)^n raised the Fraction 1/2 to 10^18
    (MemoryError at 2–3 GB); in the arithmetic it is 0. The right answer: R̂·V̂ = 1 exactly
    (lecture Q8's geometry), so the highlight is k_s = 0.5 whatever n."""
    result = runner.invoke(app, ["check", str(DATA / "hugeint_n_1e18.toml"), "--answer", "0.5"])
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert "Traceback" not in result.output
    from phongcalc.model.engine import Variation

    problem = load_problem(DATA / "hugeint_n_1e18.toml")
    base = float(mpf("0.12") + mpf("0.6") / mp.sqrt(2))  # I_a·k_a + I_L·k_d·N̂·L̂
    s = shade(problem, "float64")
    assert float(s.I_unclamped[0]) == pytest.approx(base + 0.5, rel=1e-15)  # + k_s·1^n
    for precision in ("float64", "mp:30"):
        wrong = shade(problem, precision, Variation(exponent="k_s"))  # + (k_s)^n·1^n = 0
        assert float(wrong.I_unclamped[0]) == pytest.approx(base, rel=1e-15)


def test_an_image_past_the_memory_bound_is_refused_up_front():
    """sphere_size_8192.toml: 100 bytes that needed ~19 GB. Refused before any array, with the
    memory it would need: 8192² pixels at the measured bytes per pixel."""
    from phongcalc.pictures.image import BYTES_PER_PIXEL, MEMORY_BOUND

    result = runner.invoke(app, ["solve", str(DATA / "sphere_size_8192.toml")])
    assert result.exit_code == 2 and "Traceback" not in result.output
    need = 8192**2 * BYTES_PER_PIXEL["solve"] / 2**30
    assert f"needs about {need:.1f} GiB" in result.stderr
    assert 8192**2 * BYTES_PER_PIXEL["solve"] > MEMORY_BOUND
    for args in (["render", "problems/s03-sphere-darkest.toml", "--size", "8192"],
                 ["bench", "--sizes", "8192"]):
        result = runner.invoke(app, args)
        assert result.exit_code == 2 and "GiB" in result.stderr, result.output


@pytest.mark.parametrize("name", ["sphere_1e8", "sphere_far_tiny"])
def test_a_far_tiny_sphere_is_the_unit_sphere_scaled(name, tmp_path):
    """A sphere at [1e8, 0, 0] of radius 1e-8 rendered its brightest pixel at 0.636 instead of
    1.153 (P − C was rounding alone). The truth: shading depends on N̂ only (V and L fixed
    directions), so every pixel is the unit sphere's at the origin, computed in the same way;
    and the brightest is near the lecture's 0.12 + 0.6·cos(27.4°) + 0.5 ≈ 1.153 (s03's reading)."""
    far = solve_json(DATA / f"{name}.toml")["brightest"]
    text = (DATA / f"{name}.toml").read_text()
    data = tomllib.loads(text)
    centre = "center = [" + ",".join(str(c) for c in data["sphere"]["center"]) + "]"
    for old in (centre, "center = [1e8,0,0]", "center = [1e30,1e30,0]"):
        text = text.replace(old, "center = [0, 0, 0]")
    text = text.replace(f"radius = {data['sphere']['radius']}", "radius = 1")
    text = text.replace("radius = 1e-8", "radius = 1").replace("radius = 1e-30", "radius = 1")
    (tmp_path / "unit.toml").write_text(text)
    unit_sphere = solve_json(tmp_path / "unit.toml")["brightest"]
    assert far["pixel"] == unit_sphere["pixel"]
    assert far["I_unclamped"][0] == pytest.approx(unit_sphere["I_unclamped"][0], rel=1e-12)
    assert far["I_unclamped"][0] == pytest.approx(1.153, abs=5e-4)
