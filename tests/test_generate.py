"""Variants: reproducible, pleasant, solvable, and the same question as the original.

Invariants checked on seeded variants of every one-point problem in ``problems/``: the same
exact facts (light in front or behind, highlight visible, mirror direction), the same absorbed
channels, unclamped where the original is (a clamped original's variants clamp in some
channels: tests/test_ta.py), and an answer key that replays.
"""

from fractions import Fraction

import pytest
from typer.testing import CliRunner

from conftest import PROBLEMS
from phongcalc.cli import app
from phongcalc.explain.steps import derive
from phongcalc.homework.generate import clamped, fixed_answer, signature, variant
from phongcalc.input.toml import load_problem
from phongcalc.model.engine import shade

runner = CliRunner()
POINT_P = "problems/q08-point-p.toml"
ONE_POINT = [p for p in PROBLEMS if load_problem(p).is_point]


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


def test_same_seed_same_files_and_other_seed_other_files(tmp_path):
    a, b, c = tmp_path / "a", tmp_path / "b", tmp_path / "c"
    for out, seed in ((a, 5), (b, 5), (c, 6)):
        result = runner.invoke(
            app, ["generate", POINT_P, "--count", "3", "--seed", str(seed), "--out", str(out)]
        )
        assert result.exit_code == 0, result.output
    names = sorted(p.name for p in a.iterdir())
    per_variant = ("-question.md", "-question.tex", ".md", ".toml")
    assert names == sorted(
        ["q08-point-p-key.csv", "q08-point-p-key.json"]
        + [f"q08-point-p-v0{k}{ext}" for k in (1, 2, 3) for ext in per_variant]
    )
    for name in names:
        assert (a / name).read_text() == (b / name).read_text().replace(str(b), str(a))
    toml = "q08-point-p-v01.toml"
    assert (a / toml).read_text() != (c / toml).read_text()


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
