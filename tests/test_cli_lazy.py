"""The console script's group builds each command on first use (``cli.base.lazy_group``).

typer's own group (what ``CliRunner().invoke(app, …)`` and the other CLI tests use) builds all
eleven commands before parsing; ``phongcalc`` builds only the one it runs. The two must be the
same program: every help screen, every usage error and a few real runs give the same output
and exit code through both, and a run builds only its own command.
"""

from __future__ import annotations

import pytest
import typer.main
from typer.testing import CliRunner

import conftest
from phongcalc.cli import ORDER, app
from phongcalc.cli.base import LazyCommands, lazy_group

POINT_P = "problems/q08-point-p.toml"

ARGVS = [
    [], ["--help"], ["-h"], ["--version"], ["-V"], ["slove"], ["nosuch", "x"], ["--bogus"],
    ["--show-completion", "bash"],
    *([name, "--help"] for name in ORDER),
    *([name, "--no-such-flag"] for name in ORDER),
    ["solve"], ["solve", "no-such-file.toml"], ["solve", POINT_P, "--format", "html"],
    ["solve", POINT_P, "--format", "json", "--precision", "float64"],
    ["list"], ["list", "--format", "json"], ["list", "no-such-folder"],
    ["check", POINT_P, "--answer", "1,1,x"],
    ["eval", "--n", "fifty"],
]


def invoke(argv, make_group, monkeypatch):
    monkeypatch.setattr(conftest, "command_of", make_group)
    result = CliRunner().invoke(app, argv)
    return result.exit_code, result.stdout, result.stderr


@pytest.mark.parametrize("argv", ARGVS, ids=" ".join)
def test_lazy_group_is_typers_group(argv, monkeypatch):
    eager = invoke(argv, typer.main.get_command, monkeypatch)
    lazy = invoke(argv, lazy_group, monkeypatch)
    assert lazy == eager
    assert "Traceback" not in lazy[1] + lazy[2]


def test_a_run_builds_only_its_command(monkeypatch):
    group = lazy_group(app)
    monkeypatch.setattr(conftest, "command_of", lambda _: group)
    assert isinstance(group.commands, LazyCommands)
    assert list(group.commands) == [
        typer.main.get_command_name(i.callback.__name__) if i.name is None else i.name
        for i in app.registered_commands
    ]
    runner = CliRunner()
    assert runner.invoke(app, ["--help"]).exit_code == 0
    assert group.commands.built == {}  # the command list reads descriptions, builds nothing
    result = runner.invoke(app, ["list", "--format", "json"])
    assert result.exit_code == 0, result.output
    assert set(group.commands.built) == {"list"}
