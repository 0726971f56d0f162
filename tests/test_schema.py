"""The JSON of ``solve`` follows docs/schema/solve.schema.json, for every problem file."""

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import PROBLEMS
from phongcalc.cli import app
from test_bad_input import refused

jsonschema = pytest.importorskip("jsonschema")
SCHEMA = json.loads(Path("docs/schema/solve.schema.json").read_text(encoding="utf-8"))


def test_the_schema_is_a_valid_schema():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


@pytest.mark.parametrize("precision", ["exact", "float64"])
def test_every_problem_file_follows_the_schema(precision):
    result = CliRunner().invoke(
        app, ["solve", *map(str, PROBLEMS), "--format", "json", "--precision", precision]
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    jsonschema.validate(data, SCHEMA)
    assert len(data) == len(PROBLEMS)


def test_a_failure_follows_the_schema(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[problem]\ntitle = 'x'\n", encoding="utf-8")
    result = CliRunner().invoke(app, ["solve", str(bad), "--format", "json"])
    refused(result, "missing section [ambient]", quiet_stdout=False)
    data = json.loads(result.stdout)
    jsonschema.validate(data, SCHEMA)
    assert "error" in data[0]


def test_the_schema_rejects_a_renamed_key():
    """The schema can fail: an answer without its I is not one."""
    result = CliRunner().invoke(app, ["solve", "problems/q08-point-p.toml", "--format", "json"])
    data = json.loads(result.stdout)
    data[0]["colour"] = data[0].pop("I")
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(data, SCHEMA)


def test_the_keys_of_distances_digit_notes_and_digit_counts_follow_the_schema(tmp_path):
    """A light's distance (a point light with attenuation), the digits note of mp:80 and the
    digit count of an exact form too long to write are in the schema, with their types."""
    import phongcalc.explain.values as values
    from phongcalc.answers.outcomes import Outcomes
    from phongcalc.api import solve
    from phongcalc.printers.base import printer_for

    scene = {
        "problem": {"title": "attenuated"},
        "ambient": {"I_a": 0.2},
        "material": {"k_a": 0.5, "k_d": 0.6, "k_s": 0.5, "n": 3},
        "lights": [{"I_L": 1, "position": [1, 0, 2], "attenuation": [1, 0.1, 0.25]}],
        "geometry": {"N": [0, 0, 1], "P": [0, 0, 0], "eye": [0, 0, 5]},
    }
    mp80 = solve("problems/q08-point-p.toml", "mp:80")
    exact = solve(scene)
    cap = values.EXACT_WRITTEN_DIGITS
    values.EXACT_WRITTEN_DIGITS = 1  # every exact form counted: the keys in place of exact
    try:
        counted = solve(scene)
    finally:
        values.EXACT_WRITTEN_DIGITS = cap
    data = json.loads(printer_for("json").doprint(Outcomes((mp80, exact, counted))))
    jsonschema.validate(data, SCHEMA)
    assert data[0]["notes"] and data[1]["lights"][0]["distance"] == pytest.approx(5**0.5)
    assert data[2]["exact_digits"]["I"] >= 1 and "exact" not in data[2]["steps"][-1]
    data[2]["exact_digits"]["I"] = "many"  # the schema holds the type: a count is an integer
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(data, SCHEMA)


def test_the_json_printer_writes_what_json_dumps_writes():
    """printers/json.dumped joins strings where json.dumps indents in pure Python: the same
    characters, for every problem file's record and for values JSON writes unusually."""
    from phongcalc.api import solve_problem
    from phongcalc.input.toml import load_problem
    from phongcalc.printers.json import JsonPrinter, dumped

    printer = JsonPrinter()
    odd = {"nan": float("nan"), "inf": [float("inf"), -float("inf"), 1e308, 5e-324, -0.0],
           "keys": {1: 0, 2.5: 1, None: 2, False: 3}, "empty": [[], {}, ()], "nested": [[[1]]],
           "text": "\u2028 \x1b \" \\ 漢 😀", "bools": [True, False, None, 0, 10**30]}
    for obj in (odd, [], {}, "a", 1.5, [1.0, 2, True], (0.5, 0.25)):
        assert dumped(obj) == json.dumps(obj, indent=2, ensure_ascii=False)
    exact = [p for p in PROBLEMS
             if p.stem in ("q08-point-p", "hw-two-lights", "t01-gouraud-misses-highlight")]
    for path, precision in [(p, "float32") for p in PROBLEMS] + [(p, "exact") for p in exact]:
        obj = printer.object(solve_problem(load_problem(path), precision))
        assert dumped(obj) == json.dumps(obj, indent=2, ensure_ascii=False), path
