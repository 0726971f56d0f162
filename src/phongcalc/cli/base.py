"""The command line's base: the app, its conventions and the helpers every command uses.

Each command lives in a module of its own beside this one, imports :data:`app` from here and
registers itself on it; ``phongcalc.cli`` imports them all.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer
from typer import Abort
from typer.core import TyperGroup

try:  # typer ≥ 0.24 carries its own copy of click
    from typer._click.exceptions import ClickException
except ImportError:  # pragma: no cover - older typer on top of click
    from click.exceptions import ClickException


# The commands in the order a student meets them; any other command follows, as registered.
ORDER = (
    *("solve", "eval", "list", "check", "explore", "generate"),
    *("render", "demo", "shader", "compare", "bench"),
)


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

    def list_commands(self, ctx) -> list[str]:
        names = super().list_commands(ctx)
        return [n for n in ORDER if n in names] + [n for n in names if n not in ORDER]

    def format_commands(self, ctx, formatter) -> None:
        """The command list, each with its one-line description whole (wrapped, never cut)."""
        rows = []
        for name in self.list_commands(ctx):
            cmd = self.get_command(ctx, name)
            if cmd is not None and not cmd.hidden:
                rows.append((name, cmd.get_short_help_str(limit=10**6)))
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)

    def main(self, args=None, prog_name=None, **extra):
        from ..output import reset

        reset()  # a new command: nothing written yet
        readable_arguments(self)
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


def readable_arguments(group) -> None:
    """An argument with a metavar shows it alone (``FILE...``), not ``{files}... <list[Path]>``."""
    for command in group.commands.values():
        for param in command.params:
            if param.param_type_name == "argument" and param.metavar:
                param.get_usage_pieces = lambda ctx, p=param: [p.metavar]
                param.get_help_record = lambda ctx, p=param, record=param.get_help_record: (
                    p.metavar,
                    record(ctx)[1],
                )


app = typer.Typer(
    cls=OneLineErrors,
    name="phongcalc",
    help="phongcalc: the Phong lighting model, solved step by step.\n\n"
    "A FILE is a problem file (TOML), - for standard input, or the name of one of the "
    "lecture's problems that ship with phongcalc (see phongcalc list).",
    epilog="Examples:\n\n\b\n"
    "  phongcalc list\n"
    "  phongcalc solve q08-point-p\n"
    "  phongcalc solve my-problem.toml --format markdown\n"
    "  phongcalc solve q08-point-p --help",
    no_args_is_help=True,
    add_completion=True,  # --install-completion, --show-completion (bash, zsh, fish, PowerShell)
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100},
)


def show_version(value: bool) -> None:
    if value:
        from .. import __version__  # pyproject.toml reads its version from there too

        typer.echo(f"phongcalc {__version__}")
        raise typer.Exit()


@app.callback()
def root(
    version: Annotated[
        bool,
        typer.Option(
            "--version",
            "-V",
            callback=show_version,
            is_eager=True,
            help="Show phongcalc's version and exit.",
        ),
    ] = False,
) -> None:
    """phongcalc: the Phong lighting model, solved step by step."""


def problem_argument(value):
    """A FILE argument's callback: a bare name that is no file names a bundled problem."""
    from ..bundled import problem_file

    if isinstance(value, list | tuple):
        return [problem_file(v) for v in value]
    return None if value is None else problem_file(value)


def mesh_option(value: Path | None) -> Path | None:
    """``--mesh``'s callback: a bare name that is no file names a bundled mesh."""
    from ..bundled import mesh_file

    return None if value is None else mesh_file(value)


def warn(message: str) -> None:
    """Print a one-line warning in yellow on stderr; the command goes on."""
    from rich.console import Console

    from ..escape import terminal

    Console(stderr=True, highlight=False, soft_wrap=True).print(
        f"warning: {terminal(message)}", style="yellow", markup=False, emoji=False
    )


def fail(message: str, code: int = 2) -> typer.Exit:
    """Print a one-line error in red on stderr; return the Exit to raise."""
    from rich.console import Console

    from ..escape import terminal

    console = Console(stderr=True, highlight=False, soft_wrap=True)
    console.print(terminal(message), style="red", markup=False, emoji=False)  # nor ESC, :codes:
    return typer.Exit(code)
