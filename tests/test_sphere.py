"""Spheres: the lecture's darkest, brightest, blue- and red-light pictures, pixel by pixel."""

import json
from dataclasses import replace
from fractions import Fraction

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import ROOT
from phongcalc import load_problem, shade
from phongcalc.answers.sphere import solve_sphere
from phongcalc.cli import app
from phongcalc.errors import ProblemError
from phongcalc.input.toml import Where, problem_from_mapping
from phongcalc.model.samples import shadow_masks
from phongcalc.pictures.image import camera_for, render_sphere, shade_sphere, sphere_geometry
from phongcalc.problem import POINT
from test_bad_input import finished, refused

SPHERES = sorted((ROOT / "problems").glob("s*.toml"))
S03, S04 = "problems/s03-sphere-darkest.toml", "problems/s04-sphere-brightest.toml"


def sphere_scene(sphere=None, geometry=None, lights=None, **sections):
    data = {
        "problem": {"title": "t"},
        "ambient": {"I_a": 0.2},
        "material": {"k_a": [0.6, 0.6, 0], "k_d": [0.6, 0.6, 0], "k_s": [0.5, 0.5, 0], "n": 50},
        "lights": lights if lights is not None else [{"I_L": 1, "L": [-1, 1, 1]}],
        "geometry": geometry if geometry is not None else {"V": [0, 0, 1]},
        "sphere": sphere if sphere is not None else {"center": [0, 0, 0], "radius": 1},
        **sections,
    }
    return problem_from_mapping(data, Where("t.toml"))


# Canonical: the lecture's answers -------------------------------------------------------------
@pytest.mark.parametrize("path", SPHERES, ids=lambda p: p.name)
def test_every_sphere_problem_replays_its_expected_pixels(path):
    answer = solve_sphere(load_problem(path), "float64")
    assert answer.checks and all(answer.checks.values()), answer.checks


def test_darkest_is_the_lectures_ambient_only_colour():
    # Lecture Q3: where N̂·L̂ ≤ 0 only I_a·k_a = [0.12, 0.12, 0] is left.
    answer = solve_sphere(load_problem(S03), "float64")
    assert answer.darkest.I_unclamped == pytest.approx((0.12, 0.12, 0), abs=1e-15)
    assert answer.darkest.N_dot_L[0] <= 0
    assert answer.analytic_darkest.reached


def test_brightest_needs_the_light_behind_the_eye():
    # Lecture Q4: 0.12 + 0.6 + 0.5 = 1.22, clamped to 1, needs N̂ = L̂ = V̂ (L = V).
    s04 = solve_sphere(load_problem(S04), "float64")
    assert s04.brightest.I_unclamped == pytest.approx((1.22, 1.22, 0), abs=1e-12)
    assert (s04.brightest.row, s04.brightest.col) == (100, 100)
    assert s04.analytic_brightest.reachable and s04.analytic_brightest.reached
    s03 = solve_sphere(load_problem(S03), "float64")
    assert not s03.analytic_brightest.reachable
    assert "cannot be reached" in s03.analytic_brightest.verdict
    # At s03's highlight N̂ bisects L̂ and V̂: I = 0.12 + 0.6·cos(θ/2) + 0.5, cos θ = 1/√3.
    half = np.sqrt((1 + 1 / np.sqrt(3)) / 2)
    assert s03.brightest.I_unclamped[0] == pytest.approx(0.62 + 0.6 * half, abs=2e-3)
    bisector = np.array([-1, 1, 1]) / np.sqrt(3) + np.array([0, 0, 1])
    bisector /= np.linalg.norm(bisector)
    assert np.dot(s03.brightest.N_hat, bisector) > np.cos(2 * 2 / 201)  # within 2 pixels


def test_blue_light_is_black_and_red_light_is_shades_of_red():
    # Lecture Q5 and Q6: the yellow sphere absorbs blue; under red only red is reflected.
    blue = render_sphere(load_problem("problems/s05-sphere-blue-light.toml"), 33, "float64")
    assert not blue.any()
    red = render_sphere(load_problem("problems/s06-sphere-red-light.toml"), 33, "float64")
    assert red[..., 0].max() == 1 and not red[..., 1:].any()


# One engine: a pixel equals the single-point engine at the same point ---------------------
def test_centre_pixel_equals_solve_at_the_point_the_file_stands_for():
    problem = load_problem(S03)
    rgb = render_sphere(problem, 201, "float64")
    want = shade(problem, "exact")
    assert np.allclose(rgb[100, 100], want.arith.to_float(want.I), rtol=0, atol=1e-13)


@pytest.mark.parametrize(
    "eye", [None, (Fraction(1), Fraction(2), Fraction(6))], ids=["orthographic", "perspective"]
)
def test_any_pixel_equals_shade_at_its_point(eye):
    problem = load_problem(S03)
    if eye is not None:
        problem = replace(problem, eye=eye)
    mask, P, N, V, Ls, _ = sphere_geometry(problem, 41)
    _, _, shading = shade_sphere(problem, 41, "float64")
    rng = np.random.default_rng(6)
    for k in rng.choice(len(P), 6, replace=False):
        exact = [tuple(Fraction(float(c)) for c in a[k]) for a in (P, N, V)]
        point = replace(problem, P=exact[0], N=exact[1], V=exact[2], eye=None, **POINT)
        want = shade(point, "exact")
        got = np.asarray(shading.I_unclamped)[k]
        assert np.allclose(got, want.arith.to_float(want.I_unclamped), rtol=0, atol=1e-13)


# What the pictures must show ------------------------------------------------------------------
def backlit(gate: bool):
    return sphere_scene(
        lights=[{"I_L": 1, "L": [1, 0, -2]}],
        problem={"title": "t", "gate_specular": gate},
        material={"k_a": [0.6, 0.6, 0], "k_d": [0.6, 0.6, 0], "k_s": [0.5, 0.5, 0], "n": 10},
    )


def test_terminator_leaves_only_ambient_and_the_gate_removes_the_unlit_highlight():
    # A light behind and to the right: on the unlit side the bare formula still gives
    # R̂·V̂ > 0 (at the terminator R̂ = −L̂, R̂·V̂ = −L̂·V̂ = 2/√5, 0.5·0.894^10 ≈ 0.16); the gate
    # removes it.
    for gate in (True, False):
        _, _, s = shade_sphere(backlit(gate), 65, "float64")
        rec = s.lights[0]
        unlit = np.asarray(rec.N_dot_L_raw) <= 0
        assert unlit.any() and (~unlit).any()
        diffuse = np.asarray(rec.diffuse)[unlit]
        specular = np.asarray(rec.specular)[unlit]
        assert not diffuse.any()
        if gate:
            assert not specular.any()
            assert np.allclose(np.asarray(s.I_unclamped)[unlit], [0.12, 0.12, 0], atol=1e-15)
        else:
            assert specular.max() > 0.1


def test_perspective_view_fits_the_sphere_and_sees_its_near_side():
    problem = sphere_scene(geometry={"eye": [0, 0, 5]})
    camera = camera_for(problem)
    assert camera.perspective and camera.tan_half == pytest.approx(1 / np.sqrt(24))
    mask, P, N, V, Ls, _ = sphere_geometry(problem, 101)
    assert mask[50, 0] and mask[50, 100] and mask[0, 50] and not mask[0, 0]
    centre = int(np.flatnonzero(mask.ravel()).tolist().index(50 * 101 + 50))
    assert np.allclose(P[centre], [0, 0, 1]) and np.allclose(V[centre], [0, 0, 4])
    assert np.all(np.einsum("ij,ij->i", N, V) > 0)  # every seen point faces the eye
    # Top of the image is +y, left is −x, as in view coordinates.
    top = int(np.flatnonzero(mask.ravel()).tolist().index(2 * 101 + 50))
    assert P[top][1] > 0.8


def test_the_sphere_point_the_file_stands_for():
    problem = sphere_scene(geometry={"eye": [0, 0, 5]})
    assert problem.P == (0, 0, 1) and problem.N == (0, 0, 5) and problem.V == (0, 0, 4)


# The command line -----------------------------------------------------------------------------
def test_solve_json_has_darkest_and_brightest_beside_the_point_contract():
    result = CliRunner().invoke(app, ["solve", S03, S04, "--format", "json"])
    assert result.exit_code == 0, result.output
    s03, s04 = json.loads(result.output)
    for obj in (s03, s04):
        assert obj["kind"] == "sphere" and obj["matches_expected"] is True
        for key in ("N_hat", "V_hat", "lights", "I", "I_unclamped", "effects", "skipped"):
            assert key in obj
        for name in ("darkest", "brightest"):
            assert {"I", "pixel", "N_dot_L", "R_dot_V"} <= set(obj[name])
    assert s03["darkest"]["I"] == pytest.approx([0.12, 0.12, 0])
    assert s04["brightest"]["pixel"] == [100, 100]
    assert s04["brightest"]["I_unclamped"] == pytest.approx([1.22, 1.22, 0])
    assert s03["analytic"]["brightest"]["reachable"] is False


def test_solve_text_says_when_the_analytic_brightest_cannot_be_reached():
    result = CliRunner().invoke(app, ["solve", S03])
    assert result.exit_code == 0, result.output
    assert "cannot be reached with this light and eye" in result.output
    assert "Traceback" not in result.output


def test_render_writes_a_png_of_the_requested_size(tmp_path):
    from matplotlib.image import imread

    out = tmp_path / "s03.png"
    result = CliRunner().invoke(app, ["render", S03, "--out", str(out), "--size", "40",
                                      "--no-marks"])  # the marks: the test of marks below
    assert result.exit_code == 0, result.output
    image = imread(out)
    assert image.shape[:2] == (40, 40)
    rgb = render_sphere(load_problem(S03), 40)
    assert np.allclose(image[..., :3], np.round(rgb * 255) / 255, atol=1 / 255 + 1e-6)


def test_render_without_out_draws_half_blocks():
    # FORCE_COLOR: a terminal, as rich decides it (elsewhere render asks for --out).
    env = {"FORCE_COLOR": "1", "NO_COLOR": None, "TTY_COMPATIBLE": None}
    result = CliRunner().invoke(app, ["render", S04, "--size", "8"], env=env)
    assert result.exit_code == 0, result.output
    assert result.output.count("▀") == 32


# Known-bad input: strict [sphere] -------------------------------------------------------------
@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"sphere": {"center": [0, 0, 0], "radius": 0}}, '[sphere] "radius" must be above 0'),
        ({"sphere": {"center": [0, 0, 0], "radius": 1, "r": 1}}, '[sphere] unknown key "r"'),
        ({"sphere": {"radius": 1}}, '[sphere] is missing "center"'),
        ({"sphere": {"center": [0, 0, 0], "radius": 1, "size": 0}}, '[sphere] "size" is 0'),
        ({"geometry": {"V": [0, 0, 1], "N": [0, 0, 1]}}, '[geometry] "N" is not used by a sphere'),
        ({"geometry": {}}, '[geometry] is missing "eye" or "V"'),
        ({"geometry": {"eye": [0, 0, 0.5]}}, '[geometry] "eye" is inside the sphere'),
        (
            {"expected": {"darkest": 1}, "sweep": {"from": [0, 0, 0], "to": [1, 0, 0]}},
            "[sweep] and [sphere] together",
        ),
    ],
)
def test_bad_spheres_get_located_one_line_errors(kwargs, message):
    with pytest.raises(ProblemError) as err:
        sphere_scene(**kwargs)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_expected_darkest_needs_a_sphere():
    data = {
        "problem": {"title": "t"},
        "ambient": {"I_a": 0.2},
        "material": {"k_a": 0.6, "k_d": 0.6, "k_s": 0.5, "n": 50},
        "geometry": {"N": [0, 0, 1], "V": [0, 0, 1]},
        "expected": {"darkest": [0.12, 0.12, 0]},
    }
    with pytest.raises(ProblemError, match=r'\[expected\] "darkest" needs a \[sphere\]'):
        problem_from_mapping(data, Where("t.toml"))


# Occluders: shadows through lit_masks --------------------------------------------------------
S08 = "problems/s08-sphere-shadow.toml"


def test_a_shadowed_pixel_is_shade_with_the_light_in_shadow():
    # Ray Tracer Challenge convention, as for a point: in shadow only the ambient term is left.
    problem = load_problem(S08)
    mask, P, N, V, Ls, _ = sphere_geometry(problem, 101)
    lit = shadow_masks(problem, P, Ls)[0]
    _, _, shading = shade_sphere(problem, 101, "float64")
    facing = np.einsum("ij,j->i", N, [-1, 1, 1]) > 0
    shadowed = facing & ~lit
    assert shadowed.sum() > 50  # the occluder's shadow falls on the lit side
    I = np.asarray(shading.I_unclamped)
    assert np.allclose(I[shadowed], [0.12, 0.12, 0], rtol=0, atol=1e-15)
    k = int(np.flatnonzero(shadowed)[0])
    point = replace(
        problem,
        P=tuple(Fraction(float(c)) for c in P[k]),
        N=tuple(Fraction(float(c)) for c in N[k]),
        lights=(replace(problem.lights[0], in_shadow=True),),
        **POINT,
    )
    assert np.allclose(I[k], [float(x) for x in shade(point, "exact").I_unclamped], atol=1e-15)


def test_a_pixel_on_an_occluder_reports_the_occluders_normal():
    # A pixel on the small sphere of s08: its N̂ is (P − that centre)/0.3, the normal the engine
    # shaded with, so the N̂·L̂ printed beside it is N̂·L̂ of that N̂.
    from phongcalc.answers.sphere import sphere_pixel

    mask, P, shading = shade_sphere(load_problem(S08), 101, "float64")
    centre = np.array([-0.866, 0.866, 0.866])
    on_it = np.flatnonzero(np.abs(np.linalg.norm(P - centre, axis=-1) - 0.3) < 1e-9)
    assert on_it.size > 50  # framed to hold the occluder, which shows
    px = sphere_pixel(int(on_it[on_it.size // 2]), mask, P, shading)
    assert np.allclose(px.N_hat, (np.array(px.P) - centre) / 0.3, atol=1e-12)
    L_hat = np.array([-1, 1, 1]) / np.sqrt(3)
    assert np.dot(px.N_hat, L_hat) == pytest.approx(px.N_dot_L[0], abs=1e-12)


def test_the_darkest_pixel_stands_for_its_ties_on_the_main_sphere():
    """The darkest colour of s03 and s08 (ambient only) is shared by thousands of pixels; the
    answer counts them and picks the deepest inside them, on the main sphere: lower right, as
    the reading says, not a pixel on the rim or on the occluder."""
    for path in (S03, S08):
        problem = load_problem(path)
        answer = solve_sphere(problem, "float64")
        mask, P, shading = shade_sphere(problem, problem.sphere.size, "float64")
        total = np.asarray(shading.I_unclamped).sum(axis=-1)
        assert answer.darkest.ties == int(np.sum(total == total.min())) > 1000
        px = answer.darkest
        size = problem.sphere.size
        assert px.row > size / 2 and px.col > size / 2  # lower right
        assert np.linalg.norm(px.P) == pytest.approx(1, abs=1e-12)  # on the unit sphere
        assert px.N_hat[2] > 0.5  # not at the rim: facing the eye
        assert px.N_dot_L[0] < -0.1  # well past the terminator
        assert answer.brightest.ties <= 2  # the highlight's peak: one pixel, or two by symmetry


@pytest.mark.parametrize("size, precision", [(201, "float64"), (64, "float64"),
                                             (33, "float64"), (201, "float32")])
def test_mirror_image_pixels_of_a_symmetric_sphere_all_tie(size, precision):
    """s04 (orthographic, the light along the view, a unit sphere at the origin) is symmetric
    under x ↔ −x, y ↔ −y and x ↔ y, and its brightness falls with the pixel centre's distance
    from the axis: exactly, the darkest pixels are those of largest a² + b² (a = 2·col + 1 −
    size, b = 2·row + 1 − size, inside when a² + b² < size²) and the brightest those of the
    smallest. Each is a set of mirror images, and every one of them ties (float noise at the
    rim reaches 200·ε, past a fixed threshold of 4·ε: only 2 of them tied)."""
    problem = replace(load_problem(S04), sphere=replace(load_problem(S04).sphere, size=size))
    answer = solve_sphere(problem, precision)
    rows, cols = np.mgrid[0:size, 0:size]
    r2 = (2 * cols + 1 - size) ** 2 + (2 * rows + 1 - size) ** 2
    inside = r2 < size * size
    mask, _, _ = shade_sphere(problem, size, "float64")
    assert np.array_equal(mask, inside)
    for px, extreme in ((answer.darkest, r2[inside].max()), (answer.brightest, r2.min())):
        assert r2[px.row, px.col] == extreme
    assert answer.darkest.ties == int(np.sum(inside & (r2 == r2[inside].max())))
    assert answer.brightest.ties == (1 if size % 2 else 4)


def test_without_occluders_nothing_is_shadowed_and_the_picture_is_s03s():
    problem = load_problem(S08)
    plain = replace(problem, occluders=())
    with_shadow = render_sphere(problem, 64, "float64")
    without = render_sphere(plain, 64, "float64")
    assert np.array_equal(without, render_sphere(load_problem(S03), 64, "float64"))
    assert (with_shadow != without).any()


def test_a_shadow_with_the_gate_off_has_no_highlight():
    problem = replace(load_problem(S08), gate_specular=False)
    mask, P, N, V, Ls, _ = sphere_geometry(problem, 101)
    lit = shadow_masks(problem, P, Ls)[0]
    _, _, shading = shade_sphere(problem, 101, "float64")
    assert not np.asarray(shading.lights[0].specular)[~lit].any()


@pytest.mark.parametrize(
    "occluders, message",
    [
        ([{"center": [0, 0, 2], "radius": 0}], '[[occluders]][0] "radius" must be above 0'),
        ([{"center": [0, 0, 2], "radius": 1, "r": 1}], '[[occluders]][0] unknown key "r"'),
        ([{"radius": 1}], '[[occluders]][0] is missing "center"'),
        ({"center": [0, 0, 2], "radius": 1}, "[occluders] must be an array of tables"),
    ],
)
def test_bad_occluders_get_located_one_line_errors(occluders, message):
    with pytest.raises(ProblemError) as err:
        sphere_scene(occluders=occluders)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_occluders_need_a_picture():
    data = {
        "problem": {"title": "t"},
        "ambient": {"I_a": 0.2},
        "material": {"k_a": 0.6, "k_d": 0.6, "k_s": 0.5, "n": 50},
        "geometry": {"N": [0, 0, 1], "V": [0, 0, 1]},
        "occluders": [{"center": [0, 0, 2], "radius": 1}],
    }
    with pytest.raises(ProblemError, match=r"\[\[occluders\]\] needs a \[sphere\] or a \[sweep\]"):
        problem_from_mapping(data, Where("t.toml"))


def test_installed_console_script_renders_and_fails_in_one_line(tmp_path):
    import shutil
    import subprocess

    exe = shutil.which("phongcalc", path=str(ROOT / ".venv" / "bin")) or shutil.which("phongcalc")
    if exe is None:
        pytest.skip("the phongcalc console script is not installed")
    out = tmp_path / "s04.png"
    proc = subprocess.run(
        [exe, "render", S04, "--out", str(out), "--size", "16"], capture_output=True, text=True
    )
    assert proc.returncode == 0 and out.read_bytes()[:4] == b"\x89PNG", proc.stderr
    proc = subprocess.run([exe, "render", S04, "--background", "2"], capture_output=True, text=True)
    refused(finished(proc), line="--background is above 1; give r,g,b (or one grey) from 0 to 1.")


# The figure marks the darkest and the brightest pixel -------------------------------------------
@pytest.mark.parametrize("path", [S03, S08])
def test_the_png_marks_the_darkest_and_brightest_pixel_where_it_says(path, tmp_path):
    """Read back: a hollow square of the mark's colour around each pixel named on stderr, the
    pixel itself as the picture has it; the darkest is ambient only and in the lower right."""
    import re

    from matplotlib.image import imread

    from phongcalc.pictures.figure import MARK_COLOURS, mark_size
    from phongcalc.pictures.image import render_sphere

    size, out = 96, tmp_path / "marked.png"
    result = CliRunner().invoke(app, ["render", path, "--size", str(size), "--out", str(out),
                                      "-p", "float64"])
    assert result.exit_code == 0, result.output
    said = dict((name, (int(r), int(c))) for name, r, c in
                re.findall(r"(darkest|brightest) pixel: row (\d+), col (\d+)", result.stderr))
    assert set(said) == {"darkest", "brightest"}
    assert re.search(r"darkest pixel: row \d+, col \d+, the most central of [\d,]+ that tie",
                     result.stderr)
    png = np.floor(imread(str(out))[..., :3] * 255 + 0.5)  # the bytes written
    assert png.shape[:2] == (size, size)  # the picture's own size, the marks drawn in
    rgb = render_sphere(load_problem(path), size, "float64")
    m = mark_size(size)
    for name, (row, col) in said.items():
        ring = np.rint(np.array(MARK_COLOURS[name]) * 255)
        for r, c in ((row - m, col), (row + m, col), (row, col - m), (row, col + m),
                     (row - m, col - m), (row + m, col + m)):
            assert np.array_equal(png[r, c], ring), (name, r, c)
        assert np.array_equal(png[row, col], np.rint(rgb[row, col] * 255))  # as drawn, rounded
    row, col = said["darkest"]
    assert row > size / 2 and col > size / 2  # lower right, as the reading says
    assert np.allclose(rgb[row, col], [0.12, 0.12, 0], atol=1e-12)  # ambient only
    captioned = tmp_path / "captioned.png"
    result = CliRunner().invoke(app, ["render", path, "--size", str(size), "--out",
                                      str(captioned), "-p", "float64", "--caption"])
    figure = np.floor(imread(str(captioned))[..., :3] * 255 + 0.5)
    assert figure.shape[0] > size + 30  # two lines of caption below the picture
    assert np.array_equal(figure[:size, :size], png)  # the same marked picture above them
    bare = tmp_path / "bare.png"
    result = CliRunner().invoke(app, ["render", path, "--size", str(size), "--out", str(bare),
                                      "-p", "float64", "--no-marks"])
    assert np.array_equal(np.floor(imread(str(bare))[..., :3] * 255 + 0.5),
                          np.rint(np.clip(rgb, 0, 1) * 255))  # the picture alone


def test_explain_derives_a_sphere_pixel_at_its_point_and_normal():
    """render --explain ROW,COL on the sphere itself: the point the pixel sees and the sphere's
    normal there, derived as a point; its colour is the rendered pixel's."""
    import re

    from phongcalc.pictures.image import render_sphere, sphere_geometry

    result = CliRunner().invoke(app, ["render", S03, "--size", "32", "--explain", "9,11",
                                      "-p", "float64"], env={"COLUMNS": "300"})
    assert result.exit_code == 0, result.output
    text = result.stdout
    assert "Pixel (row 9, col 11) of the sphere, in its 32×32 picture" in text
    mask, P, N, *_ = sphere_geometry(load_problem(S03), 32)
    k = int(np.count_nonzero(mask.ravel()[: 9 * 32 + 11]))
    shown_P = re.search(r"P = ⟨([^⟩]+)⟩", text).group(1)
    assert [float(x) for x in shown_P.split(",")] == P[k].tolist()
    shown = re.search(r"Colour on screen:\s+I = \[([^\]]+)\]", text).group(1)
    rgb = render_sphere(load_problem(S03), 32, "float64")
    assert np.allclose([float(x) for x in shown.split(",")], rgb[9, 11], rtol=0, atol=1e-12)


def test_explain_without_a_size_counts_pixels_as_solve_names_them():
    """solve names s04's darkest pixel at the file's [sphere] size (201); render --explain with
    that ROW,COL and no --size derives the same pixel (it was counted at the preview's 48),
    and the heading says the picture's size."""
    import re

    problem = load_problem(S04)
    darkest = solve_sphere(problem, "float64").darkest
    row, col = darkest.row, darkest.col
    result = CliRunner().invoke(app, ["render", S04, "--explain", f"{row},{col}", "-p",
                                      "float64"], env={"COLUMNS": "300"})
    assert result.exit_code == 0, result.output
    text = result.stdout
    size = problem.sphere.size
    assert f"Pixel (row {row}, col {col}) of the sphere, in its {size}×{size} picture" in text
    shown_P = re.search(r"P = ⟨([^⟩]+)⟩", text).group(1)
    assert [float(x) for x in shown_P.split(",")] == list(darkest.P)
    sized = CliRunner().invoke(app, ["render", S04, "--size", "48", "--explain", "20,24"],
                               env={"COLUMNS": "300"})
    assert "of the sphere, in its 48×48 picture" in sized.stdout
