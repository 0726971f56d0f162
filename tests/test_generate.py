"""Variants: reproducible, pleasant, solvable, and the same question as the original.

Invariants checked on seeded variants of every one-point problem in ``problems/``: the same
exact facts (light in front or behind, highlight visible, mirror direction), the same absorbed
channels, unclamped where the original is (a clamped original's variants clamp in some
channels: tests/test_ta.py), and an answer key that replays.
"""

import json
import re
import shutil
from fractions import Fraction
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import PROBLEMS, VARIED
from phongcalc.cli import app
from phongcalc.explain.steps import derive
from phongcalc.homework.generate import clamped, fixed_answer, signature, variant, variants
from phongcalc.input.toml import load_problem
from phongcalc.model.engine import shade

runner = CliRunner()
POINT_P = "problems/q08-point-p.toml"
ONE_POINT = [p for p in VARIED if load_problem(p).is_point]


def pleasant(q: Fraction, places: int) -> bool:
    return (q * 10**places).denominator == 1


@pytest.mark.parametrize("path", ONE_POINT, ids=lambda p: p.stem)
def test_variants_keep_the_question_and_have_pleasant_numbers(path):
    original = load_problem(path)
    for k in (1, 2):
        v = variant(original, seed=3, k=k)
        assert signature(v) == signature(original)
        if not any(clamped(original)):
            assert not any(clamped(v))
        vectors = [v.N, v.V] + [v.light_vector(light) for light in v.lights]
        assert all(x.denominator == 1 and abs(x) <= 9 for vec in vectors for x in vec[:3])
        for c in (v.I_a, v.k_a, v.k_d, v.k_s):
            assert all(pleasant(x, 2) for x in c)
        assert v.n.denominator == 1


def tree(folder):
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*"))}


def test_same_seed_gives_the_same_bytes_wherever_written_and_names_no_path(tmp_path,
                                                                          monkeypatch):
    """Twice, into an absolute folder and into a relative one from elsewhere: the same files,
    byte for byte (sheets, keys, solutions, TOML, CSV, JSON); no file names a folder, the
    temporary file it was written through, or where phongcalc is installed. hw-two-lights: its
    light behind the surface is the question (every variant keeps it); seed 7 once gave a back
    face whose warning named /tmp/…/.hw-two-lights-v01.XXXXXXXX.toml."""
    from phongcalc.input.bundled import package_folder

    a = tmp_path / "a"
    elsewhere = tmp_path / "deep" / "cwd"
    elsewhere.mkdir(parents=True)
    args = ["generate", "hw-two-lights", "--count", "5", "--seed", "7"]
    assert runner.invoke(app, [*args, "--out", str(a)]).exit_code == 0
    monkeypatch.chdir(elsewhere)
    assert runner.invoke(app, [*args, "--out", "b"]).exit_code == 0
    first, second = tree(a), tree(elsewhere / "b")
    assert len(first) == 5 * 4 + 2 and first == second
    places = [str(tmp_path), "/tmp", str(package_folder("problems")), str(Path.home())]
    for name, data in first.items():
        text = data.decode("utf-8")
        assert not [p for p in places if p in text], name
        assert not re.search(r"\.hw-two-lights-v\d+\.\w+\.toml", text), name  # a temporary
    other = runner.invoke(app, [*args[:-1], "8", "--out", str(tmp_path / "c")])
    assert other.exit_code == 0
    assert tree(tmp_path / "c")["hw-two-lights-v01.toml"] != first["hw-two-lights-v01.toml"]


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex is not installed")
def test_the_sheets_pdfs_are_the_same_bytes_in_two_folders(tmp_path):
    for name in ("a", "b"):
        result = runner.invoke(app, ["generate", POINT_P, "--count", "1", "--seed", "3", "--pdf",
                                     "--out", str(tmp_path / name)])
        assert result.exit_code == 0, result.output
    pdf = "q08-point-p-v01-question.pdf"
    assert (tmp_path / "a" / pdf).read_bytes() == (tmp_path / "b" / pdf).read_bytes()
    assert (tmp_path / "a" / pdf).read_bytes().startswith(b"%PDF")


def test_a_variant_keeps_the_eyes_side_of_the_surface(tmp_path):
    """A front face stays a front face (N·V > 0 in every variant of every lecture point); a
    question about a back face (point P seen from behind) keeps its back face."""
    from phongcalc.problem import dot

    for path in ONE_POINT:
        original = load_problem(path)
        assert dot(original.N, original.V) > 0
        for k in (1, 2, 3):
            assert dot(variant(original, 7, k).N, variant(original, 7, k).V) > 0, path
    back = tmp_path / "back.toml"
    text = Path(POINT_P).read_text(encoding="utf-8").replace("V = [0, 0, 10]", "V = [0, 0, -10]")
    back.write_text(text.replace("I = [1, 1, 0]\nI_unclamped = [1.04, 1.04, 0]\n", ""),
                    encoding="utf-8")
    behind = load_problem(back)
    assert dot(behind.N, behind.V) < 0
    for v in variants(behind, 7, 3):
        assert dot(v.N, v.V) < 0 and signature(v) == signature(behind)


def test_the_candidates_answers_are_the_derivations(tmp_path):
    """generate scores a candidate by its asked steps read from its float64 shading; they are
    the values, and the columns, that the derivation of the same shading gives."""
    from phongcalc.homework.generate import point_answers, shading_answers

    for path in ONE_POINT:
        original = load_problem(path)
        for p in (original, *variants(original, 5, 4)):
            s = shade(p, "float64")
            quick, full = shading_answers(s), point_answers(derive(s))
            assert quick.asked == full.asked, path
            assert quick.steps == {c: full.steps[c] for c in full.asked}, path


def test_out_of_no_folder_is_refused_and_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for empty in ("", "  "):
        result = runner.invoke(app, ["generate", "q08-point-p", "--out", empty])
        assert result.exit_code == 2 and result.stdout == ""
        [line] = result.stderr.splitlines()
        assert line.startswith(f"--out '{empty}' names no folder") and "--out week3" in line
    assert list(tmp_path.iterdir()) == []


def test_generate_prints_a_summary_and_every_name_only_when_verbose(tmp_path):
    out = tmp_path / "week3"
    args = ["generate", "q08-point-p", "--count", "3", "--seed", "5", "--out", str(out)]
    summary = runner.invoke(app, args)
    assert summary.exit_code == 0, summary.output
    written = sorted(p.name for p in out.iterdir())
    assert len(written) == 3 * 4 + 2
    text = summary.stdout
    assert text.startswith(f"Wrote 3 variants of q08-point-p (bundled), seed 5, into {out}: "
                           "14 files.\n")
    assert "q08-point-p-vK-question.tex: the question sheet" in text
    assert f"The class's answer key: {out / 'q08-point-p-key.csv'} and " in text
    assert f"phongcalc check {out / 'q08-point-p-key.csv'} --answers class.csv" in text
    assert not [name for name in written if name in text.replace("-key.", "")]  # no name listed
    assert len(text.splitlines()) == 8
    verbose = runner.invoke(app, [*args, "--force", "--verbose"])
    assert verbose.exit_code == 0, verbose.output
    assert verbose.stdout.startswith(text.splitlines()[0])
    listed = [line.strip() for line in verbose.stdout.splitlines() if line.startswith("  /")]
    assert sorted(Path(line).name for line in listed) == written


def test_question_sheets_have_a_name_line_answer_space_and_math(tmp_path):
    """Markdown: name and id lines, a line per number asked (three for a colour), symbols as
    $…$ math; it parses as CommonMark with no emphasis, link or HTML from the blanks. LaTeX: the
    same with boxes; it compiles where pdflatex is installed."""
    from markdown_it import MarkdownIt

    out = tmp_path / "v"
    result = runner.invoke(app, ["generate", "problems/hw-two-lights.toml", "--count", "1",
                                 "--out", str(out)])
    assert result.exit_code == 0, result.output
    md = (out / "hw-two-lights-v01-question.md").read_text(encoding="utf-8")
    tex = (out / "hw-two-lights-v01-question.tex").read_text(encoding="utf-8")
    key = json.loads((out / "hw-two-lights-key.json").read_text(encoding="utf-8"))
    asked = key["variants"][0]["asked"]
    assert asked == ["N_dot_L", "R_dot_V", "N_dot_L_light2", "I_unclamped", "I"]
    numbers = 3 + 3 * 2  # three scalars, two colours
    lines = md.splitlines()
    assert lines[2].startswith("Name: ____") and lines[4].startswith("Student ID: ____")
    compute = md.split("**Compute**")[1]
    assert len(re.findall(r"(?<= )_{16}(?= |$)", compute, re.M)) == numbers
    for math in (r"$I_a = [", r"$k_d = [", r"$I_L = [", r"$N = \langle ",
                 r"$\hat{N} \cdot \hat{L}$", r"$\hat{R} \cdot \hat{V}$"):
        assert math in md and math in tex, math
    assert "I\\_a" not in md and "I\\_a" not in tex and "k\\_d" not in tex  # not as text
    assert all(len(re.findall(r"(?<!\\)\$", line)) % 2 == 0 for line in lines)
    tokens = MarkdownIt("commonmark").parse(md)
    kinds = {t.type for t in tokens} | {c.type for t in tokens for c in t.children or []}
    assert not kinds & {"em_open", "html_block", "html_inline", "link_open", "image", "hr"}
    assert [t.tag for t in tokens if t.type == "heading_open"] == ["h2"]
    assert r"\noindent Name: \rule" in tex and "Student ID:" in tex
    assert tex.count(r"\answerbox") == numbers + 1  # and its definition
    if shutil.which("pdflatex"):
        from phongcalc.homework.sheets import compile_pdf

        assert compile_pdf(out / "hw-two-lights-v01-question.tex").read_bytes()[:4] == b"%PDF"


def test_generated_files_load_solve_and_replay_their_answer_key(tmp_path):
    result = runner.invoke(
        app, ["generate", "problems/hw-two-lights.toml", "--count", "2", "--out", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    for path in sorted(tmp_path.glob("*.toml")):
        p = load_problem(path)
        d = derive(shade(p, "exact"))
        assert d.checks == {"I": True, "I_unclamped": True}
        md = path.with_suffix(".md").read_text(encoding="utf-8")
        assert md.startswith(f"## {p.title}") and "**Answer.**" in md
        # A student's check of the key's own answer is right.
        key = ",".join(str(float(x)) for x in p.expected.I_unclamped)
        check = runner.invoke(app, ["check", str(path), "--answer", key, "--unclamped"])
        assert check.exit_code == 0, check.output


def test_variant_k_does_not_depend_on_count():
    p = load_problem(POINT_P)
    assert variant(p, 9, 2) == variant(p, 9, 2)
    assert variant(p, 9, 1) != variant(p, 9, 2)


def test_sphere_variants_keep_the_geometry_and_vary_the_colours():
    spheres = [p for p in PROBLEMS if load_problem(p).sphere is not None]
    if not spheres:
        pytest.skip("no sphere problem in problems/")
    for path in spheres:
        original = load_problem(path)
        v = variant(original, 1, 1)
        assert (v.sweep, v.sphere, v.occluders) == (
            original.sweep, original.sphere, original.occluders
        )
        assert v.V == original.V
        assert [light.L for light in v.lights] == [light.L for light in original.lights]
        assert signature(v) == signature(original)
        if not fixed_answer(original):
            assert (v.I_a, v.k_a, v.k_d, v.k_s) != (
                original.I_a, original.k_a, original.k_d, original.k_s)


def test_sheets_and_key_are_records_the_printers_write(tmp_path):
    """A variant's question sheets and the class's key, as generate writes them, are the
    printers' output for a QuestionSheet and an AnswerKey record."""
    import csv
    import json
    from dataclasses import replace

    from phongcalc.homework.generate import answers, places, variants
    from phongcalc.homework.sheets import AnswerKey, KeyRow, QuestionSheet
    from phongcalc.printers.base import printer_for

    out = tmp_path / "week3"
    result = runner.invoke(app, ["generate", POINT_P, "--count", "1", "--seed", "5",
                                 "--out", str(out)])
    assert result.exit_code == 0, result.output
    original = load_problem(POINT_P)
    [v] = variants(original, 5, 1)
    v = replace(v, title=f"{original.title} (variant 1)")
    key = answers(v)
    sheet = QuestionSheet(v, key.asked, places(original), None)
    md = (out / "q08-point-p-v01-question.md").read_text(encoding="utf-8")
    tex = (out / "q08-point-p-v01-question.tex").read_text(encoding="utf-8")
    assert md == printer_for("markdown").doprint(sheet)
    assert tex == printer_for("latex").doprint(sheet)
    data = json.loads((out / "q08-point-p-key.json").read_text(encoding="utf-8"))
    row = data["variants"][0]
    record = AnswerKey("q08-point-p.toml", 5, data["places"], data["tolerance"], None, (
        KeyRow(row["id"], row["variant"], row["file"], row["question"],
               {n: tuple(x) if isinstance(x, list) else x for n, x in row["steps"].items()},
               tuple(row["asked"])),
    ))
    assert json.loads(printer_for("json").doprint(record)) == data
    cells = list(csv.reader(printer_for("csv").doprint(record).splitlines()))
    assert cells == list(csv.reader(
        (out / "q08-point-p-key.csv").read_text(encoding="utf-8").splitlines()
    ))
    assert cells[0][:4] == ["id", "variant", "file", "question"] and cells[0][-1] == "I"


def test_candidate_draws_are_the_streams_of_randint_and_choice():
    """pleasant draws its numbers from getrandbits as ``randint`` and ``choice`` draw them:
    the same numbers from the same seed, and the generator left in the same state (so the
    variants of a seed are the files they were)."""
    import random

    from phongcalc.homework.pleasant import below, int_vector, pick

    for seed in range(50):
        mine, theirs = random.Random(seed), random.Random(seed)
        for _ in range(200):
            for bound in (3, 4, 9):
                got = int_vector(mine, bound)
                while True:
                    want = tuple(theirs.randint(-bound, bound) for _ in range(3))
                    if any(want):
                        break
                assert got == want
            choices = tuple(range(mine.randrange(1, 20) + 1))
            assert theirs.randrange(1, 20) + 1 == len(choices)
            assert pick(mine, choices) == theirs.choice(choices)
            assert below(mine, 1000) == theirs.randrange(1000)
        assert mine.random() == theirs.random()


def test_a_candidates_records_are_those_replace_makes():
    """``changed`` (a candidate's Problem and Light, copied with new fields) makes what
    ``dataclasses.replace`` makes: the records keep nothing beside their fields (no cached
    value that a copy would carry over) and have no ``__post_init__`` that replace would run;
    a name that is no field is refused, as replace refuses it."""
    from dataclasses import fields, replace

    from phongcalc.homework.pleasant import changed
    from phongcalc.problem import Light, Problem

    p = load_problem(POINT_P)
    v = variant(p, 7, 1)
    for record in (p, v, p.lights[0], v.lights[0]):
        assert set(vars(record)) == {f.name for f in fields(record)}
        assert not hasattr(type(record), "__post_init__")
    new = {"N": v.N, "V": v.V, "lights": v.lights, "k_d": v.k_d, "title": "t"}
    assert changed(p, **new) == replace(p, **new) and type(changed(p, **new)) is Problem
    light = changed(p.lights[0], I_L=v.lights[0].I_L)
    assert light == replace(p.lights[0], I_L=v.lights[0].I_L) and type(light) is Light
    assert changed(p, N=v.N).N is v.N and p.N != v.N  # the original unchanged
    with pytest.raises(TypeError):
        changed(p, colour=1)


def test_a_candidate_that_never_clamps_does_not_clamp_in_float64():
    """``never_clamps`` (I_a·k_a + Σ I_L·(k_d + k_s) below 1 in every computed channel) turns a
    candidate down unshaded where a clamped answer is wanted: the float64 shading of every such
    candidate of every one-point problem (and of point P with its light doubled, whose sums
    straddle 1) shades without error and clamps in no channel; one with attenuation, whose
    factor can exceed 1, makes no promise."""
    import random
    from dataclasses import replace

    from phongcalc.homework.pleasant import Draws, eye_side, light_signs, never_clamps
    from phongcalc.model.plan import plan_scene

    p = load_problem(POINT_P)
    bright = replace(p, lights=(replace(p.lights[0], I_L=(2, 2, 2)),))
    promised = 0
    for problem in [load_problem(path) for path in ONE_POINT] + [bright]:
        want = signature(problem)
        mirror = [bool(lp[-1] and lp[-1].mirror) for lp in want[3]]
        draws = Draws(problem, mirror, light_signs(problem), eye_side(problem), 9)
        rng = random.Random(f"never clamps {problem.title}")
        for _ in range(3000):
            c = draws.candidate(rng)
            if c is None or not never_clamps(c, plan_scene(c)):
                continue
            promised += 1
            s = shade(c, "float64")
            assert not any(float(x) > 1 for x, on in zip(s.I_unclamped, s.plan.channels,
                                                         strict=True) if on), c
    assert promised > 500  # the promise was put to the test
    lit = replace(p.lights[0], position=(0, 0, 1), L=None, attenuation=(Fraction(1, 10), 0, 0))
    near = replace(p, P=(0, 0, 0), lights=(lit,), k_a=(0, 0, 0), k_s=(0, 0, 0),
                   k_d=(Fraction(1, 2), 0, 0))
    assert float(shade(near, "float64").I_unclamped[0]) > 1 and not never_clamps(
        near, plan_scene(near))
