"""The command line: parse, call the library, print. Only this package prints or exits.

Each command lives in its own module beside this one and registers itself on :data:`app`.
Heavy modules (sympy, matplotlib) are imported inside the commands that need them.
"""

from __future__ import annotations

import sys

import typer
from typer import Abort
from typer.core import TyperGroup

try:  # typer ≥ 0.24 carries its own copy of click
    from typer._click.exceptions import ClickException
except ImportError:  # pragma: no cover - older typer on top of click
    from click.exceptions import ClickException


class OneLineErrors(TyperGroup):
    """A typo in a flag or command gets one line on stderr, not a usage box."""

    def invoke(self, ctx):
        """Ctrl-C: one line saying what was written and what was not, exit 130."""
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt:
            from ..output import interrupted_line

            typer.echo(interrupted_line(), err=True)
            raise typer.Exit(130) from None

    def main(self, args=None, prog_name=None, **extra):
        from ..output import reset

        reset()  # a new command: nothing written yet
        try:
            rv = super().main(
                args=args, prog_name=prog_name or "phongcalc", standalone_mode=False, **extra
            )
        except ClickException as exc:
            if type(exc).__name__ == "NoArgsIsHelpError":  # bare `phongcalc`: the help, as is
                typer.echo(exc.format_message())
                sys.exit(0)
            where = exc.ctx.command_path if getattr(exc, "ctx", None) else "phongcalc"
            from ..escape import terminal

            message = terminal(" ".join(exc.format_message().split()).rstrip("."))
            joint = " " if message.endswith("?") else "; "  # "Did you mean 'solve'? see …"
            typer.echo(f"{where}: {message}{joint}see {where} --help.", err=True)
            sys.exit(exc.exit_code)
        except Abort:
            typer.echo("phongcalc: aborted.", err=True)
            sys.exit(1)
        sys.exit(rv if isinstance(rv, int) else 0)


app = typer.Typer(
    cls=OneLineErrors,
    help="phongcalc: the Phong lighting model, solved step by step.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


def fail(message: str, code: int = 2) -> typer.Exit:
    """Print a one-line error in red on stderr; return the Exit to raise."""
    from rich.console import Console

    from ..escape import terminal

    console = Console(stderr=True, highlight=False, soft_wrap=True)
    console.print(terminal(message), style="red", markup=False, emoji=False)  # nor ESC, :codes:
    return typer.Exit(code)


def main() -> None:
    """The ``phongcalc`` console script."""
    app()


# The commands register themselves on app when their modules are imported.
from . import bench, check, render, shader, solve  # noqa: E402,F401
