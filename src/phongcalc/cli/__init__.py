"""The command line: parse, call the library, print. Only this package prints or exits.

Each command lives in its own module beside this one and registers itself on :data:`app`
(made in :mod:`phongcalc.cli.base`). Heavy modules (sympy, matplotlib) are imported inside
the commands that need them.
"""

from __future__ import annotations

import errno
import sys

# The commands register themselves on app when their modules are imported.
from phongcalc.cli import (  # noqa: F401
    bench,
    check,
    compare,
    demo,
    evaluate,
    explore,
    generate,
    listing,
    render,
    shader,
    solve,
)
from phongcalc.cli.base import ORDER, app, fail, lazy_group, mesh_option, problem_argument

# Errors of writing a standard stream: full, closed, a broken device.
STREAM_ERRORS = {errno.ENOSPC, errno.EPIPE, errno.EIO, errno.EDQUOT, errno.EFBIG, errno.EBADF}
# The widths phongcalc lays text out in: COLUMNS outside them is taken as the nearest one (a
# derivation folded to 5 columns is no derivation; rich prints nothing at all at 0 columns).
WIDTHS = (40, 10_000)

__all__ = ["ORDER", "app", "fail", "main", "mesh_option", "problem_argument"]


def main() -> None:
    """The ``phongcalc`` console script: ``app``, each command built only when it is used.

    At the edge of the program: a terminal or pipe whose encoding cannot hold phongcalc's
    symbols (``PYTHONIOENCODING=ascii``, ``LC_ALL=C``) gets them replaced, not a traceback; a
    full or closed standard output (``> /dev/full``, a pipe closed early) gets one line on
    stderr and exit 1. (Every file a command writes goes through :mod:`phongcalc.output`,
    which words its own errors: an OSError of writing that reaches here is a standard stream's.)
    ``COLUMNS`` and ``LINES`` of any value are read as a width phongcalc can lay text out in.
    Any other error of the system that names a file (a name too long for the file system, a
    folder that cannot be read) is one line naming that file, exit 1.
    """
    collect_seldom()
    sane_size()
    quiet_floating_point()
    closed_streams()
    for stream in (sys.stdout, sys.stderr):
        if stream is not None and not unicode_capable(stream):
            from phongcalc.printers.ascii import respell

            respell(stream)
    try:
        lazy_group(app)()
        sys.stdout.flush()
    except SystemExit:
        try:
            sys.stdout.flush()
        except OSError as exc:
            stream_failed(exc)
        raise
    except OSError as exc:
        if exc.errno in STREAM_ERRORS and exc.filename is None:
            stream_failed(exc)
        if exc.filename is None:
            raise
        system_refused(exc)


def closed_streams() -> None:
    """A standard stream the command was started without (``>&-``: Python sets it to None)
    stands in as one that refuses to be written: standard output then ends the command as a
    full one does (one line, exit 1) when it is first written; a closed stderr takes nothing."""
    import io

    class Closed(io.TextIOBase):
        encoding = "utf-8"

        def __init__(self, refuse: bool):
            self.refuse = refuse

        def write(self, text: str) -> int:
            if self.refuse and text:
                raise OSError(errno.EBADF, "it is closed")
            return len(text)

    if sys.stdout is None:
        sys.stdout = Closed(refuse=True)
    if sys.stderr is None:
        sys.stderr = Closed(refuse=False)


def collect_seldom() -> None:
    """Python's cycle collector runs a young collection every 700 new objects, and each one
    walks what survived the last: a derivation of 10,000 lights (2 million objects, none of them
    in a cycle that outlives a step) spent 0.7 s of 5 s in 1,380 collections. One young
    collection every 100,000 objects (8 collections, 0.15 s) frees the same cycles, later; the
    modules imported so far are frozen out of every collection (they live as long as the
    command). docs/performance.md, "Scale"."""
    import gc

    gc.freeze()
    gc.set_threshold(100_000, 10, 10)


def quiet_floating_point() -> None:
    """numpy's own warnings of floating point (``divide by zero encountered in …``) stay out
    of the output: the engine checks every result it shows for overflow, NaN and lost digits
    and words its own error or warning (``float32 overflowed computing the attenuation``)."""
    import warnings

    warnings.filterwarnings("ignore", message=".* encountered in ", category=RuntimeWarning)


def sane_size() -> None:
    """``COLUMNS``/``LINES`` that are no number, or 0 or less, are dropped (the terminal's own
    size, or 80, is used); numbers outside :data:`WIDTHS` are taken as the nearest bound."""
    import os

    for name, (low, high) in (("COLUMNS", WIDTHS), ("LINES", (10, 10_000))):
        value = os.environ.get(name)
        if value is None:
            continue
        try:
            number = int(value.strip())
        except ValueError:
            number = 0
        if number <= 0:
            del os.environ[name]
        else:
            os.environ[name] = str(min(max(number, low), high))


def system_refused(exc: OSError) -> None:
    """An error of the system about a file that no command words itself: one line, exit 1."""
    from phongcalc.cli.base import fail

    name = exc.filename if isinstance(exc.filename, str) else str(exc.filename)
    fix = (
        "choose a shorter name" if exc.errno == errno.ENAMETOOLONG
        else "check the name and its permissions"
    )
    fail(f"{name}: {exc.strerror or exc}; {fix}.")
    raise SystemExit(1) from None


def unicode_capable(stream) -> bool:
    """Whether the stream's encoding writes every character (UTF-8 and its kin)."""
    import codecs

    try:
        return codecs.lookup(stream.encoding or "ascii").name.startswith("utf")
    except LookupError:
        return False


def stream_failed(exc: OSError) -> None:
    """Standard output cannot be written (full, closed): one line on stderr, exit 1, and the
    stream pointed at /dev/null so that Python's own flush at exit stays quiet."""
    import contextlib
    import os

    with contextlib.suppress(OSError, ValueError):  # no file descriptor to point elsewhere
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    if exc.errno != errno.EPIPE:  # a reader that stopped reading wants no word
        print(f"phongcalc: standard output cannot be written ({exc.strerror}); "
              "write to a file with room, or check the pipe.", file=sys.stderr)
    raise SystemExit(1) from None
