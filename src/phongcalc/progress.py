"""Progress of long work, on a terminal only: a transient line on stderr while it runs.

A long loop (an image's chunks, a mesh's triangle batches, the exact arithmetic's time budget,
a command's whole solve) runs inside :func:`working`, and calls ``advance`` as it goes::

    with working("shading 4,194,304 pixels", total=count) as tick:
        for part in parts:
            ...
            tick.advance(len(part))

Nothing is shown, and nothing is imported beyond this module, unless standard error is a
terminal (and ``PHONGCALC_PROGRESS`` is not ``0``): pipes, files, JSON on stdout and the tests'
captured output never see a line. On a terminal the line appears once the work has taken
``AFTER`` = 0.5 s (work that ends sooner shows nothing) and is erased when it ends; standard
output is not touched, so what a command prints is the same byte for byte with and without it.
Nested work (a bar inside a command's status) shares one display, a line each. The budgets of
each kind of long work are in docs/numerics.md.

Work that may run for minutes with no terminal to watch it (``generate`` of 1,000 variants in
a job's log) asks for ``lines=True``: where standard error is not a terminal, it gets a line
per 10 % of ``total`` (``generate q08-point-p, 1,000 variants: 40 % (3.1 s)``), again only once
the work has taken ``AFTER`` and never with ``PHONGCALC_PROGRESS=0``; on a terminal, the bar.
"""

from __future__ import annotations

import os
import sys
import time
from contextlib import contextmanager

AFTER = 0.5  # seconds of work before its line appears


def terminal_console():
    """A rich Console on standard error if that is a terminal (and PHONGCALC_PROGRESS is not
    0); else None, and no progress is shown."""
    if switched_off():
        return None
    try:
        if not sys.stderr.isatty():
            return None
    except (AttributeError, ValueError):  # a closed or replaced stream
        return None
    from rich.console import Console

    return Console(stderr=True)


def switched_off() -> bool:
    return os.environ.get("PHONGCALC_PROGRESS", "") == "0"


def log_lines(what: str, total: int):
    """The update of a ticker that writes a line to standard error per 10 % of ``total`` once
    the work has taken :data:`AFTER` (None where lines are off or the stream cannot take them)."""
    if switched_off() or not total or total < 1:
        return None
    from phongcalc.printers.escape import terminal
    from phongcalc.printers.numbers import seconds_text

    start, last = time.monotonic(), [0]
    name = terminal(what)

    def update(done: int) -> None:
        tenths = min(done, total) * 10 // total
        elapsed = time.monotonic() - start
        if tenths <= last[0] or elapsed < AFTER:
            return
        last[0] = tenths
        percent = min(done, total) * 100 // total
        try:
            sys.stderr.write(f"{name}: {percent} % ({seconds_text(elapsed)})\n")
            sys.stderr.flush()
        except (AttributeError, OSError, ValueError):  # a closed or full stream: no lines
            last[0] = 10

    return update


class Ticker:
    """The handle a loop advances: ``done`` counts the work done so far."""

    def __init__(self):
        self.done = 0
        self.update = None  # set while a line shows it

    def advance(self, amount: int = 1) -> None:
        self.done += amount
        if self.update is not None:
            self.update(self.done)


class Display:
    """The one rich Progress of the nested work now running (None until a line is due)."""

    lock = None
    progress = None
    depth = 0


@contextmanager
def working(what: str, total: int | None = None, lines: bool = False):
    """Run the block as one piece of long work; yield its :class:`Ticker`.

    ``what`` says what is being done (plain text, not markup); ``total`` the amount the ticker
    counts to (None: an elapsed-time line without a bar); ``lines``: with no terminal, a line
    on standard error per 10 % of ``total``.
    """
    ticker = Ticker()
    console = terminal_console()
    if console is None:
        if lines and total:
            ticker.update = log_lines(what, total)
        try:
            yield ticker
        finally:
            ticker.update = None
        return
    import threading

    if Display.lock is None:
        Display.lock = threading.RLock()
    task, ended = [], []

    def show() -> None:  # in the timer's thread, once AFTER has passed
        with Display.lock:
            if ended or task:
                return
            if Display.progress is None:
                from rich.progress import (
                    BarColumn,
                    Progress,
                    SpinnerColumn,
                    TaskProgressColumn,
                    TextColumn,
                    TimeElapsedColumn,
                )

                Display.progress = Progress(
                    SpinnerColumn(),
                    TextColumn("{task.description}", markup=False),
                    BarColumn(),
                    TaskProgressColumn(),
                    TimeElapsedColumn(),
                    console=console,
                    transient=True,
                    redirect_stdout=False,
                    redirect_stderr=False,
                )
                Display.progress.start()
            progress = Display.progress
            from phongcalc.printers.escape import (
                terminal,  # a file name's control characters are not sent
            )

            task.append(progress.add_task(terminal(what), total=total, completed=ticker.done))
            ticker.update = lambda done: progress.update(task[0], completed=done)

    with Display.lock:
        Display.depth += 1
    timer = threading.Timer(AFTER, show)
    timer.daemon = True
    if AFTER > 0:
        timer.start()
    else:  # at once (the tests)
        show()
    try:
        yield ticker
    finally:
        timer.cancel()
        with Display.lock:
            ended.append(True)
            ticker.update = None
            Display.depth -= 1
            if task and Display.progress is not None:
                Display.progress.remove_task(task[0])
            if Display.depth == 0 and Display.progress is not None:
                Display.progress.stop()
                Display.progress = None
