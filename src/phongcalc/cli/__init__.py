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
STREAM_ERRORS = {errno.ENOSPC, errno.EPIPE, errno.EIO, errno.EDQUOT, errno.EFBIG}

__all__ = ["ORDER", "app", "fail", "main", "mesh_option", "problem_argument"]


def main() -> None:
    """The ``phongcalc`` console script: ``app``, each command built only when it is used.

    At the edge of the program: a terminal or pipe whose encoding cannot hold phongcalc's
    symbols (``PYTHONIOENCODING=ascii``, ``LC_ALL=C``) gets them replaced, not a traceback; a
    full or closed standard output (``> /dev/full``, a pipe closed early) gets one line on
    stderr and exit 1. (Every file a command writes goes through :mod:`phongcalc.output`,
    which words its own errors: an OSError of writing that reaches here is a standard stream's.)
    """
    for stream in (sys.stdout, sys.stderr):
        if stream is not None and not unicode_capable(stream):
            stream.reconfigure(errors="replace")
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
        if exc.errno not in STREAM_ERRORS:
            raise
        stream_failed(exc)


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
