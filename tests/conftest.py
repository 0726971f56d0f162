import functools
import shlex
import sys
from pathlib import Path

import pytest
import typer
import typer.main
import typer.testing

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = sorted((ROOT / "problems").glob("*.toml"))
# The problems generate makes variants of: all but [transform] and [triangle] ones, which it
# refuses in one line (the bad-input table holds that).
VARIED = [p for p in PROBLEMS
          if not {"[transform]", "[triangle]"} & set(p.read_text(encoding="utf-8").split())]


@pytest.fixture(autouse=True)
def at_root(monkeypatch):
    """Tests and doctests name problem files relative to the repository root."""
    monkeypatch.chdir(ROOT)


@pytest.fixture(autouse=True)
def global_mpmath_precision_kept():
    """No test leaves mpmath's global context at another precision for the tests after it in
    the worker (use tests/oracle.py's own context, or ``mp.workdps``). mpmath is not imported
    here: a test that never loads it has nothing to check."""
    yield
    mpmath = sys.modules.get("mpmath")
    if mpmath is not None:
        assert mpmath.mp.prec == 53, f"mpmath.mp left at {mpmath.mp.dps} digits"


@functools.cache
def command_of(app):
    """The click command ``CliRunner().invoke(app, …)`` runs: built once per app, as the console
    script builds it once per process. Tests may monkeypatch it (tests/test_cli_lazy.py)."""
    return typer.main.get_command(app)


def _one_command_per_app():
    """typer's CliRunner builds the click command from the app's signatures on every invoke
    (≈ 70 ms, hundreds of times in the suite: 20 s in tests/test_bad_input.py alone). Here it
    runs :func:`command_of` instead. The body is typer 0.28's ``CliRunner.invoke`` (typer is
    pinned below 0.29) through public names only: ``CliRunner.isolation``,
    ``get_default_prog_name`` and ``typer.testing.Result``; another typer keeps its own."""
    if typer.__version__.split(".")[:2] != ["0", "28"]:
        return

    def invoke(self, app, args=None, input=None, env=None, catch_exceptions=True, color=False,
               **extra):
        cli = globals()["command_of"](app)  # looked up at each call: a test may replace it
        exc_info = None
        with self.isolation(input=input, env=env, color=color) as outstreams:
            return_value = None
            exception = None
            exit_code = 0
            if isinstance(args, str):
                args = shlex.split(args)
            try:
                prog_name = extra.pop("prog_name")
            except KeyError:
                prog_name = self.get_default_prog_name(cli)
            try:
                return_value = cli.main(args=args or (), prog_name=prog_name, **extra)
            except SystemExit as e:
                exc_info = sys.exc_info()
                e_code = e.code
                if e_code is None:
                    e_code = 0
                if e_code != 0:
                    exception = e
                if not isinstance(e_code, int):
                    sys.stdout.write(str(e_code))
                    sys.stdout.write("\n")
                    e_code = 1
                exit_code = e_code
            except Exception as e:
                if not catch_exceptions:
                    raise
                exception = e
                exit_code = 1
                exc_info = sys.exc_info()
            finally:
                sys.stdout.flush()
                sys.stderr.flush()
                stdout = outstreams[0].getvalue()
                stderr = outstreams[1].getvalue()
                output = outstreams[2].getvalue()
        return typer.testing.Result(
            runner=self, stdout_bytes=stdout, stderr_bytes=stderr, output_bytes=output,
            return_value=return_value, exit_code=exit_code, exception=exception,
            exc_info=exc_info,
        )

    typer.testing.CliRunner.invoke = invoke


_one_command_per_app()


def printed(fmt: str, *outcomes, **settings):
    """What ``solve --format fmt`` prints for these outcomes (derivations, sweeps, spheres,
    failures): the printer layer's one call, as the command makes it."""
    from phongcalc.answers.outcomes import Outcomes
    from phongcalc.printers.base import printer_for

    return printer_for(fmt, **settings).doprint(Outcomes(outcomes))


@pytest.fixture
def patient_exact_budget(monkeypatch):
    """The exact budget is wall time (8 s): on a loaded machine a slower random file of the
    reference tests (≤ 3 s idle) could cross it and come back certified, which they would read as
    a wrong precision. They get 120 s (``pytestmark = usefixtures(...)``); elsewhere (fuzz: any
    input) the budget stays 8 s."""
    from phongcalc.model import engine

    monkeypatch.setattr(engine, "EXACT_BUDGET", 120.0)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """The seeded random and known-hard problem files of tests/random_scenes.py, written once
    per module."""
    from random_scenes import write_files

    return write_files(tmp_path_factory.mktemp("reference"))
