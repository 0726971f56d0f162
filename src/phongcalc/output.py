"""The output policy: the one way every phongcalc command writes a file.

phongcalc writes into folders that hold people's own work (a class's answers, hand-edited
variants), so every file a command writes goes through :class:`Outputs`, which

1. never writes over a file the same command reads (``solve s.toml --csv s.toml``,
   ``check --answers a.csv --out a.csv``), with or without ``--force``;
2. refuses to replace an existing file (or link) unless the command was given ``--force``;
3. writes atomically: the text goes into a temporary file in the same folder, which is then
   renamed over the target (:func:`os.replace`; without ``--force`` a hard link, which fails
   if the name was taken meanwhile), so an error or Ctrl-C leaves the old file or the new one,
   never half of one;
4. never follows a symbolic link out of the folder given: a link at the target's name is
   replaced (with ``--force``), not written through, and a name whose real folder lies outside
   the folder given is refused;
5. keeps a list of what it wrote, so an interrupted command can say in one line what was written
   and what was not (:func:`interrupted_line`).

Domain code receives an :class:`Outputs` (or calls :func:`current`); the CLI makes one per
command with :func:`begin`. The policy is described for users in ``docs/outputs.md``.
"""

from __future__ import annotations

import errno
import os
from collections.abc import Callable, Iterable
from contextlib import contextmanager, suppress
from pathlib import Path
from stat import S_ISDIR, S_ISLNK

from phongcalc.errors import FORCE, PhongError


class OutputError(PhongError):
    """A write the output policy refuses, or one the system refused; one line, path first."""


def umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def real(path: Path) -> str:
    return os.path.realpath(os.path.abspath(path))


class Outputs:
    """The files one command reads and writes, and the policy for writing them.

    Parameters
    ----------
    force : bool
        Replace existing files (``--force``); inputs are never replaced.
    reads : iterable of path
        The files the command reads: none of them is ever written.
    """

    def __init__(self, force: bool = False, reads: Iterable = ()):
        self.force = force
        self.reads: list[Path] = []
        self.written: list[Path] = []
        self.planned: list[Path] = []
        self.real_reads: dict[Path, tuple[str, tuple | None]] = {}  # an input's real path, file
        self.folders: dict[Path, str] = {}  # a folder known to exist, and its real path
        self.inside: set[tuple[Path, Path]] = set()  # (folder, folder given) checked inside
        self.pending: dict[Path, str] | None = None  # (in plan) folders to be made, resolved
        self.read(*reads)

    # What the command reads and means to write ----------------------------------------------
    def read(self, *paths) -> None:
        """Add files the command reads (``None`` is skipped)."""
        self.reads += [Path(p) for p in paths if p is not None]

    def plan(self, paths: Iterable, folder=None) -> list[Path]:
        """Check every file the command will write before it writes any; remember the list.

        A command that writes many files (``generate``) refuses at once, not half way through.
        """
        self.pending = {}  # folders not made yet, resolved once for all their files
        try:
            paths = [self.check(p, folder) for p in paths]
            seen = set()
            for p in paths:
                where = real(p) if os.path.islink(p) else self.real_name(p)
                if where in seen:
                    raise OutputError(f"{p}: would be written twice; give distinct names.")
                seen.add(where)
        finally:
            self.pending = None
        self.planned = paths
        return paths

    def folder(self, path) -> Path:
        """Make the folder ``path`` (and its parents) to write into."""
        path = Path(path)
        if os.path.lexists(path) and not path.is_dir():
            raise OutputError(f"{path}: exists and is not a folder; choose a folder to write into.")
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputError(
                f"{path}: cannot make the folder ({exc.strerror}); choose another folder."
            ) from None
        return path

    # The policy -------------------------------------------------------------------------------
    def check(self, path, folder=None) -> Path:
        """``path`` if the policy lets this command write it, else an :class:`OutputError`.

        ``folder`` is the folder the user gave (``--out DIR``); without it, the file's own folder.
        A name the file system refuses (too long, a folder that cannot be searched) is refused
        here, before anything is written.
        """
        try:
            return self.allowed(Path(path), folder)
        except OSError as exc:
            raise OutputError(f"{path}: {refusal(exc)}") from None

    def allowed(self, path: Path, folder=None) -> Path:
        """:meth:`check` without the file system's own errors.

        One ``lstat`` of the name a file (whether it exists, is a link or a folder); what its
        folder resolves to, and that it lies inside the folder given, once a run for each folder
        (a command that writes many files into one folder, ``generate``, checks it once)."""
        base = Path(folder) if folder is not None else path.parent
        if path.name in ("", ".", ".."):
            raise OutputError(f"{path}: is not a file name; give a file to write.")
        st = lstat(path)
        link = st is not None and S_ISLNK(st.st_mode)
        if self.reads:
            where = real(path) if link else self.real_name(path)
            ident = None if st is None else identity(path) if link else file_id(st)
            for source in self.reads:
                source_real, source_id = self.real_read(source)
                if where == source_real or (ident and ident == source_id):
                    raise OutputError(
                        f"{path}: is also an input of this command ({source}); write the output "
                        "to another file."
                    )
        if folder is not None and (path.parent, base) not in self.inside and os.path.isdir(base):
            inside = self.real_folder(path.parent)
            top = inside if path.parent == base else self.real_folder(base)
            if os.path.commonpath([inside, top]) != top:
                raise OutputError(
                    f"{path}: a link leads out of {base} (to {inside}); phongcalc writes only "
                    "inside the folder given; remove the link or choose another folder."
                )
            if path.parent in self.folders:  # it exists: a link made in its place is the user's
                self.inside.add((path.parent, base))
        if st is not None and S_ISDIR(st.st_mode):
            raise OutputError(f"{path}: is a folder; give a file name to write.")
        if st is not None and not self.force:
            what = "is a symbolic link" if link else "exists"
            raise OutputError(
                f"{path}: {what}; phongcalc does not replace files: give ", FORCE,
                " to replace it, or choose another name.",
            )
        return path

    def real_folder(self, path: Path) -> str:
        """The real path of the folder ``path``, resolved once it exists (and, while a plan is
        checked, once for the plan where it does not exist yet)."""
        where = self.folders.get(path)
        if where is None:
            if self.pending is not None and path in self.pending:
                return self.pending[path]
            where = real(path)
            if os.path.isdir(path):
                self.folders[path] = where
            elif self.pending is not None:
                self.pending[path] = where
        return where

    def real_name(self, path: Path) -> str:
        """:func:`real` of a name that is not a link: its folder's real path, then the name."""
        return os.path.join(self.real_folder(path.parent), path.name)

    def real_read(self, source: Path) -> tuple[str, tuple | None]:
        """An input's real path and its file's identity (None while there is no such file)."""
        known = self.real_reads.get(source)
        if known is None or known[1] is None:
            known = self.real_reads[source] = (real(source), identity(source))
        return known

    # Writing ----------------------------------------------------------------------------------
    def write_text(self, path, text: str, folder=None) -> Path:
        """Write ``text`` (UTF-8) to ``path`` under the policy."""
        return self.write_bytes(path, text.encode("utf-8"), folder)

    def write_bytes(self, path, data: bytes, folder=None) -> Path:
        """Write ``data`` to ``path`` under the policy."""
        return self.write_with(path, data, folder)

    def write_with(self, path, save: Callable[[Path], None] | bytes, folder=None) -> Path:
        """Let ``save(tmp)`` write a temporary file beside ``path`` (or write the bytes ``save``
        into it), then put it in its place.

        The temporary file keeps the target's suffix (matplotlib reads the format from it),
        starts with a dot and is made with ``O_EXCL`` and mode 0666, so the umask gives the
        file the mode open() gives any new file; it is removed on any error or interrupt.
        """
        target = self.check(path, folder)
        parent = target.parent
        if parent not in self.folders and not parent.is_dir():
            raise OutputError(f"{target}: its folder does not exist; make it or choose another.")
        try:
            fd, tmp = temporary(target)
        except OSError as exc:
            raise OutputError(f"{target}: {refusal(exc)}") from None
        try:
            try:
                given = isinstance(save, bytes | bytearray | memoryview)
                left = memoryview(save) if given else b""
                while left:  # (no file object: its fstat, isatty and seek are for nothing)
                    left = left[os.write(fd, left):]
                closing, fd = fd, None
                os.close(closing)
                if not given:
                    save(tmp)
            except PhongError as exc:  # say the target's name, not the temporary one
                raise exc.renamed(str(tmp), str(target)) from None
            with uninterrupted():  # in place and counted, or neither: the summary is true
                self.put(tmp, target)
                self.written.append(target)
        except OSError as exc:
            raise OutputError(
                f"{target}: cannot be written ({exc.strerror}); check the folder."
            ) from None
        finally:
            if fd is not None:
                os.close(fd)
            with suppress(FileNotFoundError):
                os.unlink(tmp)  # still there after a link, or after an error
        return target

    def put(self, tmp: Path, target: Path) -> None:
        """Rename ``tmp`` to ``target``: over an old file with --force, else only to a free name."""
        if self.force:
            os.replace(tmp, target)  # replaces a link itself, never the file it points to
            return
        try:
            os.link(tmp, target)  # fails if the name was taken since check(): no clobbering
        except FileExistsError:
            raise OutputError(
                f"{target}: appeared while phongcalc was writing; give ", FORCE,
                " to replace it, or choose another name.",
            ) from None
        except OSError:  # a file system without hard links: check, then rename
            if os.path.lexists(target):
                raise OutputError(
                    f"{target}: exists; give ", FORCE, " to replace it, or choose another name."
                ) from None
            os.replace(tmp, target)

    # Reporting --------------------------------------------------------------------------------
    def summary(self) -> str:
        """What was written and what was not, for the line of an interrupted command."""
        from phongcalc.printers.escape import terminal

        def names(paths: list[Path]) -> str:
            if len(paths) <= 3:
                return ", ".join(terminal(str(p)) for p in paths)
            return f"{terminal(str(paths[0]))} … {terminal(str(paths[-1]))}"

        def files(n: int) -> str:
            return "file" if n == 1 else "files"

        done = set(map(str, self.written))
        missing = [p for p in self.planned if str(p) not in done]
        n = len(self.written)
        said = f"wrote {n} {files(n)} ({names(self.written)})" if n else "wrote no file"
        if missing:
            m = len(missing)
            said += f"; not written: {m} planned {files(m)} ({names(missing)})"
        return said + "; no partial file is left"


def lstat(path: Path) -> os.stat_result | None:
    """``os.lstat(path)``, or None where there is no such file (a missing folder on the way
    too, or a loop of links, as pathlib's ``exists`` counts them): any other refusal of the
    name (too long, a folder that cannot be searched) is raised."""
    try:
        return os.lstat(path)
    except (FileNotFoundError, NotADirectoryError):
        return None
    except OSError as exc:
        if exc.errno in (errno.ELOOP, errno.EBADF):
            return None
        raise
    except ValueError:  # a NUL in the name: no such file can exist
        return None


def file_id(st: os.stat_result) -> tuple[int, int]:
    """The identity of the file a stat describes (``os.path.samefile`` compares these)."""
    return st.st_dev, st.st_ino


def identity(path) -> tuple[int, int] | None:
    """The identity of the file ``path`` names, through links; None where there is none."""
    try:
        return file_id(os.stat(path))
    except (OSError, ValueError):
        return None


NAME_MAX = 255  # the bytes of a file name on common file systems (ext4, XFS, tmpfs, APFS)


def temporary(target: Path) -> tuple[int, Path]:
    """A new hidden file beside ``target``, ``.STEM.XXXXXXXXXX.SUFFIX``, open for writing: made
    with ``O_EXCL`` (never an existing name or a link) and mode 0666 less the umask. STEM is
    cut where the temporary name would be longer than :data:`NAME_MAX` bytes, so any name the
    file system takes can be written."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0)
    flags |= getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0)
    suffix = target.suffix or ".tmp"
    room = NAME_MAX - 12 - len(os.fsencode(suffix))  # the dots and 10 random characters
    stem = os.fsencode(target.stem)[:max(0, room)].decode("utf-8", "ignore")  # whole chars
    for _ in range(100):
        tmp = target.with_name(f".{stem}.{os.urandom(5).hex()}{suffix}")
        try:
            return os.open(tmp, flags, 0o666), tmp
        except FileExistsError:
            continue
    raise FileExistsError(errno.EEXIST, "no free temporary name", str(target))


def refusal(exc: OSError) -> str:
    """The file system's refusal of a name, and the fix, for one line."""
    if exc.errno == errno.ENAMETOOLONG:
        return f"cannot be written ({exc.strerror}); choose a shorter name."
    return f"cannot be written ({exc.strerror}); check the folder and its permissions."


@contextmanager
def uninterrupted():
    """Ctrl-C held back until the block is done, then raised as usual (main thread only).

    Between putting a file in its place and counting it, an interrupt would leave a file on
    disk that the interrupted line does not name.
    """
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: caught.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if caught and callable(previous):
        previous(signal.SIGINT, None)  # Python's own handler raises KeyboardInterrupt
    elif caught and previous is not signal.SIG_IGN:
        raise KeyboardInterrupt


CURRENT: Outputs | None = None


def begin(force: bool = False, reads: Iterable = ()) -> Outputs:
    """The :class:`Outputs` of the command now running (the one an interrupt reports on)."""
    global CURRENT
    CURRENT = Outputs(force, reads)
    return CURRENT


def current() -> Outputs:
    """The running command's :class:`Outputs`, or a fresh one (library use: no --force)."""
    return CURRENT if CURRENT is not None else begin()


def reset() -> None:
    global CURRENT
    CURRENT = None


def interrupted_line() -> str:
    """The one line an interrupted command ends with."""
    summary = CURRENT.summary() if CURRENT is not None else "wrote no file"
    return f"phongcalc: interrupted; {summary}."
