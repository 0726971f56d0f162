"""The problems and meshes that ship with phongcalc, by name: a bundled problem is named
``q08-point-p (bundled)`` in everything printed (never by the folder it is installed in), a
unique start of a name is that name, and a name that matches nothing is told the nearest ones.
"""

import json
import os

import pytest
from typer.testing import CliRunner

from phongcalc.cli import app
from phongcalc.input.bundled import (
    bundled_problems,
    missing,
    nearest,
    package_folder,
    problem_file,
)

runner = CliRunner()


@pytest.fixture
def elsewhere(tmp_path, monkeypatch):
    """An empty folder, as a student who installed the wheel has."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def run(*args):
    return runner.invoke(app, list(args))


@pytest.mark.parametrize("fmt", ["text", "markdown", "latex", "json"])
def test_a_bundled_problem_is_named_by_its_name_in_every_format(elsewhere, fmt):
    result = run("solve", "q08-point-p", "-f", fmt)
    assert result.exit_code == 0, result.output
    assert "q08-point-p (bundled)" in result.output
    assert str(package_folder("problems")) not in result.output
    assert "site-packages" not in result.output and os.sep + "src" + os.sep not in result.output
    if fmt == "json":
        [record] = json.loads(result.output)
        assert record["file"] == "q08-point-p (bundled)"


def test_a_handout_and_a_check_table_name_the_bundled_problem(elsewhere):
    assert run("solve", "q08-point-p", "-f", "markdown", "-o", "p.md").exit_code == 0
    assert "q08-point-p (bundled)" in (elsewhere / "p.md").read_text(encoding="utf-8")
    result = run("check", "q08-point-p", "--answer", "1,1,1")
    assert "q08-point-p (bundled)" in result.output
    assert str(package_folder("problems")) not in result.output


def test_a_file_given_by_its_path_keeps_its_path(tmp_path):
    mine = tmp_path / "mine.toml"
    mine.write_bytes((package_folder("problems") / "q08-point-p.toml").read_bytes())
    result = run("solve", str(mine), "-f", "json")
    [record] = json.loads(result.output)
    assert record["file"] == str(mine)


@pytest.mark.parametrize("short, name", [
    ("q08", "q08-point-p.toml"), ("q08-point", "q08-point-p.toml"),
    ("s03", "s03-sphere-darkest.toml"), ("problems/q03", "q03-darkest.toml"),
])
def test_the_start_of_one_bundled_name_is_that_problem(elsewhere, short, name):
    assert problem_file(short).name == name


@pytest.mark.parametrize("args, near", [
    (["solve", "q08-piont-p"], "q08-point-p"),
    (["solve", "q09"], "q09-grey-world-point or q09-grey-world-sweep"),
    (["render", "s3-sphere-darkst"], "s03-sphere-darkest"),
    (["check", "hw-two-light", "--answer", "1"], None),  # a unique start: found, not refused
    (["render", "s03", "--mesh", "teapt", "--out", "t.png"], "teapot"),
])
def test_a_name_that_is_no_file_gets_the_nearest_bundled_names(elsewhere, args, near):
    result = run(*args)
    if near is None:
        assert "no such file" not in result.output
        return
    assert result.exit_code == 2
    [line] = result.output.splitlines()
    assert f"did you mean {near}" in line


def test_nothing_near_is_the_plain_error(elsewhere):
    result = run("solve", "zzzz-nothing-like-it.toml")
    assert result.exit_code == 2
    assert result.output.strip() == "zzzz-nothing-like-it.toml: no such file; check the path."


def test_the_nearest_names_are_bundled_names():
    names = {p.stem for p in bundled_problems()}
    for typo in ("q04-brightst", "s07-backlit", "hw-2-lights"):
        assert set(nearest(typo, "problems", ".toml")) <= names
    assert missing("/abs/q08", "problems", ".toml", "problem", "check the path") == (
        "/abs/q08: no such file; check the path."
    )
