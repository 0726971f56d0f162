from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = sorted((ROOT / "problems").glob("*.toml"))


@pytest.fixture(autouse=True)
def at_root(monkeypatch):
    """Tests and doctests name problem files relative to the repository root."""
    monkeypatch.chdir(ROOT)


def _one_command_per_app():
    """typer's CliRunner builds the click command from the app's signatures on every invoke
    (≈ 70 ms, hundreds of times in the suite); the console script builds it once per process.
    Build it once per app here too: the same command, as the script runs it."""
    import functools

    import typer.testing

    if hasattr(typer.testing, "_get_command"):  # typer 0.28 (pinned below 0.29)
        typer.testing._get_command = functools.cache(typer.testing._get_command)


_one_command_per_app()

