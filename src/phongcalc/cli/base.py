"""The command line's base: the app, its conventions and the helpers every command uses.

Each command lives in a module of its own beside this one, imports :data:`app` from here and
registers itself on it; ``phongcalc.cli`` imports them all.
"""

from __future__ import annotations

import sys
from collections.abc import MutableMapping
from pathlib import Path
from typing import Annotated

import typer
from typer import Abort, TyperException
from typer.core import TyperGroup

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
            from phongcalc.output import interrupted_line

            typer.echo(interrupted_line(), err=True)
            raise typer.Exit(130) from None

    def list_commands(self, ctx) -> list[str]:
        names = list(self.commands)  # typer's own reads .items(), which would build them all
        return [n for n in ORDER if n in names] + [n for n in names if n not in ORDER]

    def format_commands(self, ctx, formatter) -> None:
        """The command list, each with its one-line description whole (wrapped, never cut)."""
        rows = []
        commands = self.commands
        for name in self.list_commands(ctx):
            cmd = commands.peek(name) if isinstance(commands, LazyCommands) else commands.get(name)
            if cmd is not None and not cmd.hidden:
                rows.append((name, cmd.get_short_help_str(limit=10**6)))
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)

    def main(self, args=None, prog_name=None, **extra):
        from phongcalc.output import reset

        reset()  # a new command: nothing written yet
        if not isinstance(self.commands, LazyCommands):  # those are made readable as built
            readable_arguments(self.commands.values())
        try:
            rv = super().main(
                args=args, prog_name=prog_name or "phongcalc", standalone_mode=False, **extra
            )
        except TyperException as exc:  # a usage error: typer's ClickException and kin
            if type(exc).__name__ == "NoArgsIsHelpError":  # bare `phongcalc`: the help, as is
                typer.echo(exc.format_message())
                sys.exit(0)
            where = exc.ctx.command_path if getattr(exc, "ctx", None) else "phongcalc"
            from phongcalc.printers.escape import terminal

            message = terminal(" ".join(exc.format_message().split()).rstrip("."))
            joint = " " if message.endswith("?") else "; "  # "Did you mean 'solve'? see …"
            typer.echo(f"{where}: {message}{joint}see {where} --help.", err=True)
            sys.exit(exc.exit_code)
        except Abort:
            typer.echo("phongcalc: aborted.", err=True)
            sys.exit(1)
        sys.exit(rv if isinstance(rv, int) else 0)


def readable_arguments(commands) -> None:
    """An argument with a metavar shows it alone (``FILE...``), not ``{files}... <list[Path]>``."""
    for command in commands:
        for param in command.params:
            if param.param_type_name == "argument" and param.metavar:
                param.get_usage_pieces = lambda ctx, p=param: [p.metavar]
                param.get_help_record = lambda ctx, p=param, record=param.get_help_record: (
                    p.metavar,
                    record(ctx)[1],
                )


class LazyCommands(MutableMapping):
    """A group's commands by name, each built from its registration on first use.

    typer builds every command of an app before it parses a word (reading each function's
    signature and type hints: ≈ 3× ``python -c pass`` for phongcalc's eleven), though a run
    uses one and ``--help`` only their one-line descriptions. This mapping builds a command
    when it is looked up, with typer's own :func:`typer.main.get_command_from_info`, so the
    command is the one typer would have built; :meth:`peek` gives the description without
    building.
    """

    def __init__(self, infos: dict, build):
        self.infos = infos  # name → typer's CommandInfo, in registration order
        self.built: dict = {}
        self.build = build

    def __getitem__(self, name):
        if name not in self.built:
            self.built[name] = self.build(self.infos[name])  # KeyError: no such command
        return self.built[name]

    def __setitem__(self, name, command) -> None:
        self.infos.setdefault(name, None)
        self.built[name] = command

    def __delitem__(self, name) -> None:
        del self.infos[name]
        self.built.pop(name, None)

    def __iter__(self):
        return iter(self.infos)

    def __len__(self) -> int:
        return len(self.infos)

    def peek(self, name):
        """The command if built, else a stand-in with its help, short help, hidden, deprecated:
        all that a group's command list reads (``get_short_help_str``, ``hidden``)."""
        if name in self.built:
            return self.built[name]
        import inspect

        from typer.core import TyperCommand

        info = self.infos[name]
        text = inspect.getdoc(info.callback) if info.help is None else inspect.cleandoc(info.help)
        return TyperCommand(
            name=name,
            help=text,
            short_help=info.short_help,
            hidden=info.hidden,
            deprecated=info.deprecated,
        )


def lazy_group(typer_app: typer.Typer):
    """The click group typer makes of ``typer_app``, its commands built on first use.

    Everything but the commands (the callback's options, completion, the group's settings) is
    typer's own :func:`typer.main.get_command`, run with the command list set aside; the
    commands then come from a :class:`LazyCommands`. ``tests/test_cli_lazy.py`` holds the
    two groups to the same output for every command's help and for bad input.
    """
    import typer.main as typer_main

    registered = typer_app.registered_commands
    infos = {
        info.name or typer_main.get_command_name(info.callback.__name__): info
        for info in registered
    }
    typer_app.registered_commands = []
    try:
        group = typer_main.get_command(typer_app)
    finally:
        typer_app.registered_commands = registered

    def build(info):
        command = typer_main.get_command_from_info(
            info,
            pretty_exceptions_short=typer_app.pretty_exceptions_short,
            rich_markup_mode=typer_app.rich_markup_mode,
        )
        readable_arguments([command])
        return command

    group.commands = LazyCommands(infos, build)
    return group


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
        from phongcalc import __version__  # pyproject.toml reads its version from there too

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
    """A FILE argument's callback: a bare name that is no file names a bundled problem; a name
    that is neither is one line with the nearest bundled names."""
    from phongcalc.input.bundled import problem_file

    if isinstance(value, list | tuple):
        return [found(problem_file(v), v, "problems", ".toml", "problem") for v in value]
    return None if value is None else found(problem_file(value), value, "problems", ".toml",
                                            "problem")


def mesh_option(value: Path | None) -> Path | None:
    """``--mesh``'s callback: a bare name that is no file names a bundled mesh."""
    from phongcalc.input.bundled import mesh_file

    return None if value is None else found(mesh_file(value), value, "meshes", ".obj", "mesh")


def found(path: Path, given, folder: str, suffix: str, what: str) -> Path:
    """``path`` if it names something (or is ``-``), else the one line saying what is near."""
    from phongcalc.input.bundled import exists, missing

    if str(path) == "-" or exists(path) or len(str(given)) > 255:  # too long: said on reading
        return path
    raise fail(missing(given, folder, suffix, what, "check the path"))


# The one problem a command reads: a file, - for standard input, or a bundled problem's name.
ProblemFile = Annotated[
    Path,
    typer.Argument(
        help="A problem file (TOML), - for standard input, or a bundled problem's name.",
        metavar="FILE",
        show_default=False,
        callback=problem_argument,
    ),
]


def load(path: Path):
    """The problem at ``path``, or the command's one-line error."""
    from phongcalc.errors import PhongError
    from phongcalc.input.toml import load_problem

    try:
        return load_problem(path)
    except PhongError as exc:
        raise fail(exc) from None


def warn(message: str) -> None:
    """Print a one-line warning in yellow on stderr; the command goes on."""
    from rich.console import Console

    from phongcalc.printers.escape import message as one_line

    Console(stderr=True, highlight=False, soft_wrap=True).print(
        f"warning: {one_line(message)}", style="yellow", markup=False, emoji=False
    )


# The library's settings as the command line says them: an error that names a setting (the
# one at fault, or the one that fixes it) is worded with its flag (phongcalc.errors.Setting).
FLAGS = {"precision": "--precision", "force": "--force", "answer": "--answer"}


def said(error, words: dict[str, str] | None = None) -> str:
    """A library error in the command line's words: each setting it names said as its flag
    (``choose --precision mp:50 or float64``), and as ``words`` says where a command words
    more (``solve``'s own list of precisions).

    >>> from phongcalc.errors import PRECISION, PhongError
    >>> said(PhongError("exact: out of reach; choose ", PRECISION, " mp:50 or float64."))
    'exact: out of reach; choose --precision mp:50 or float64.'
    """
    return error.worded(FLAGS | (words or {}))


def fail(message, code: int = 2) -> typer.Exit:
    """Print a one-line error in red on stderr (a message, or a library error in the command
    line's words: :func:`said`); return the Exit to raise."""
    from rich.console import Console

    from phongcalc.errors import PhongError
    from phongcalc.printers.escape import message as one_line

    if isinstance(message, PhongError):
        message = said(message)
    console = Console(stderr=True, highlight=False, soft_wrap=True)
    console.print(one_line(message), style="red", markup=False, emoji=False)  # nor ESC, :codes:
    return typer.Exit(code)


def folder_named(value: str | None) -> Path | None:
    """A FOLDER option's callback (``--out``): the folder, or one line for a name that names
    none (``--out ''``: a Path of it would be the current folder, filled without a word)."""
    if value is None:
        return None
    if not value.strip():
        raise fail(f"--out '{value}' names no folder; give the folder to write into, such as "
                   "--out week3 (or --out . for this one).")
    return Path(value)


def whole_number(flag: str, low: int, high: int | None, what: str):
    """An integer option's callback: a value outside [low, high] is one line and exit 2, said
    while the flags are read (before a file is written or a server started).

    ``--port 99999: give a port from 0 to 65535.`` (as typed: typer has read it as an int).
    """

    def check(value: int | None) -> int | None:
        if value is not None and (value < low or (high is not None and value > high)):
            bound = f"from {low} to {high}" if high is not None else f"of {low} or more"
            raise fail(f"{flag} {value}: give {what} {bound}.")
        return value

    return check
