"""The README's front page stays true: what it shows `solve` printing is what `solve` prints."""

import re
from pathlib import Path

from typer.testing import CliRunner

from phongcalc.cli import app

README = Path(__file__).resolve().parents[1] / "README.md"


def test_the_readme_shows_what_solve_prints_for_point_p():
    text = README.read_text(encoding="utf-8")
    command, shown = re.search(r"`(phongcalc solve [^`]+)` \(.*?\):\n\n```text\n(.*?)```", text,
                               re.S).groups()
    result = CliRunner().invoke(app, command.split()[1:], env={"COLUMNS": "100"})
    assert result.exit_code == 0, result.output
    printed = "".join(line.rstrip() + "\n" for line in result.stdout.splitlines())
    assert printed == shown


def test_the_readme_is_short():
    assert len(README.read_bytes()) < 15_000
