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
