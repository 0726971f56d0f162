"""The edge of the program: a closed standard input, a full standard output, an encoding that
cannot hold the model's symbols. Each gives one located line and an exit status, never a
traceback (the console script itself, in a fresh process, as a user runs it)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXE = shutil.which("phongcalc", path=str(Path(sys.executable).parent))
POINT_P = "problems/q08-point-p.toml"

pytestmark = pytest.mark.skipif(EXE is None, reason="the console script is not installed")


def run(args, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, **env):
    return subprocess.run(
        [EXE, *args], cwd=ROOT, stdin=stdin, stdout=stdout, stderr=subprocess.PIPE,
        env={**os.environ, **env}, timeout=60,
    )


def test_a_closed_standard_input_is_one_line():
    proc = subprocess.run(
        f"exec {EXE} solve - <&-", shell=True, cwd=ROOT, capture_output=True, text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "<stdin>: standard input is closed; give a problem file or pipe one in."
    ]


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="no /dev/full here")
@pytest.mark.parametrize("args", [
    ["solve", POINT_P], ["solve", POINT_P, "-f", "json"], ["list"], ["shader", POINT_P],
    ["compare", POINT_P], ["--help"],
])
def test_a_full_standard_output_is_one_line_and_exit_1(args):
    with open("/dev/full", "w") as full:
        proc = run(args, stdout=full)
    stderr = proc.stderr.decode()
    assert proc.returncode == 1 and "Traceback" not in stderr
    assert stderr.splitlines() == [
        "phongcalc: standard output cannot be written (No space left on device); "
        "write to a file with room, or check the pipe."
    ]


def test_a_closed_standard_output_is_one_line_and_exit_1():
    proc = subprocess.run(
        f"exec {EXE} solve {POINT_P} >&-", shell=True, cwd=ROOT, capture_output=True, text=True,
        timeout=60,
    )
    assert proc.returncode == 1 and proc.stderr.splitlines() == [
        "phongcalc: standard output cannot be written (it is closed); write to a file with "
        "room, or check the pipe."
    ]


@pytest.mark.parametrize("columns", ["0", "-3", "x"])
def test_any_columns_keeps_the_error_message(columns):
    proc = run(["solve", "no-such.toml"], COLUMNS=columns)
    assert proc.returncode == 2
    assert proc.stderr.decode().splitlines() == ["no-such.toml: no such file; check the path."]


def test_the_c_locale_gets_ascii_spellings():
    proc = run(["solve", POINT_P], LC_ALL="C", LANG="C", PYTHONUTF8="0", PYTHONIOENCODING="")
    assert proc.returncode == 0, proc.stderr
    text = proc.stdout.decode("ascii")  # nothing but ASCII
    assert "N^ = N / ||N|| = <-2, 0, 2> / sqrt(8) = <-sqrt(2)/2, 0, sqrt(2)/2>" in text
    assert "?" not in text


@pytest.mark.parametrize("encoding", ["ascii", "latin-1"])
@pytest.mark.parametrize(
    "args", [["solve", POINT_P], ["list"], ["solve", "-f", "markdown", POINT_P]]
)
def test_an_encoding_without_the_symbols_spells_them(encoding, args):
    proc = run(args, PYTHONIOENCODING=encoding)
    assert proc.returncode == 0 and b"Traceback" not in proc.stderr, proc.stderr
    text = proc.stdout.decode(encoding)
    assert "Colour of point P" in text or "q08-point-p.toml" in text
    if args[0] == "solve":  # the values themselves are ASCII: the answer survives
        assert "[1, 1, 0]" in text


# Every command under every hostile environment -----------------------------------------------
# The console script's own entry point, run in this process with its standard streams, its
# COLUMNS and its input replaced (a subprocess each would cost the suite half a minute); the
# tests above run the real console script for each kind of stream.
import errno  # noqa: E402
import gc  # noqa: E402
import io  # noqa: E402

COMMANDS = {
    "solve": ["solve", POINT_P],
    "solve-json": ["solve", POINT_P, "-f", "json"],
    "solve-markdown": ["solve", POINT_P, "-f", "markdown"],
    "solve-latex": ["solve", POINT_P, "-f", "latex"],
    "solve-sweep": ["solve", "problems/q09-grey-world-sweep.toml"],
    "solve-sphere": ["solve", "problems/s03-sphere-darkest.toml"],
    "solve-bad": ["solve", "no-such-problem.toml"],
    "eval": ["eval", "--I-a", "0.2", "--k-a", "1", "--k-d", "0.6", "--k-s", "0.4", "--n", "10",
             "--N", "0,0,1", "--V", "0,0,1", "--light", "I_L=1 L=0,1,1"],
    "list": ["list"],
    "check": ["check", POINT_P, "--answer", "1,1,1"],
    "generate": ["generate", POINT_P, "--count", "2", "--out", "{tmp}/variants"],
    "render": ["render", "problems/s03-sphere-darkest.toml", "--size", "8", "--out",
               "{tmp}/s03.png"],
    "demo": ["demo", POINT_P, "--out", "{tmp}/page"],
    "shader": ["shader", POINT_P],
    "compare": ["compare", POINT_P],
    "explore": ["explore", POINT_P],
    "bench-help": ["bench", "--help"],
    "help": ["--help"],
    "typo": ["solve", POINT_P, "--precison", "exact"],
}


class FullDevice(io.RawIOBase):
    """A standard output on a full disk: every write fails as /dev/full's does."""

    def writable(self):
        return True

    def write(self, data):
        raise OSError(errno.ENOSPC, "No space left on device")


def run_main(args, tmp, monkeypatch, encoding="utf-8", stdout="pipe", env=()):
    """``phongcalc ARGS`` through :func:`phongcalc.cli.main`: (exit status, stdout, stderr)."""
    from phongcalc.cli import main

    folder = tmp / f"run{len(list(tmp.iterdir()))}"
    folder.mkdir()
    raw = {"pipe": io.BytesIO(), "full": FullDevice()}.get(stdout)
    out = None if raw is None else io.TextIOWrapper(raw, encoding=encoding, write_through=True)
    err_raw = io.BytesIO()
    err = io.TextIOWrapper(err_raw, encoding=encoding, write_through=True)
    monkeypatch.chdir(ROOT)
    args = [a.replace("{tmp}", str(folder)) for a in args]
    monkeypatch.setattr(sys, "argv", ["phongcalc", *args])
    monkeypatch.setattr(sys, "stdout", out)
    monkeypatch.setattr(sys, "stderr", err)
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(), encoding=encoding))
    for name, value in env:
        monkeypatch.setenv(name, value)
    collector = gc.get_threshold()  # main() tunes the collector for its process: put back
    try:
        main()
        code = 0
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    finally:
        gc.unfreeze()
        gc.set_threshold(*collector)
        text = raw.getvalue().decode(encoding) if isinstance(raw, io.BytesIO) else ""
        monkeypatch.undo()
    err = err_raw.getvalue().decode(encoding)
    return code, text.replace(str(folder), "{tmp}"), err.replace(str(folder), "{tmp}")


@pytest.fixture(scope="module")
def baseline(tmp_path_factory):
    """Each command in a UTF-8 pipe: the exit status and output the others are held to."""
    tmp = tmp_path_factory.mktemp("baseline")
    mp = pytest.MonkeyPatch()
    try:
        return {name: run_main(args, tmp, mp) for name, args in COMMANDS.items()}
    finally:
        mp.undo()


ENVIRONMENTS = {
    "ascii": {"encoding": "ascii"},
    "latin-1": {"encoding": "latin-1"},
    "full-stdout": {"stdout": "full"},
    "closed-stdout": {"stdout": "closed"},
    "COLUMNS=0": {"env": (("COLUMNS", "0"),)},
    "COLUMNS=abc": {"env": (("COLUMNS", "abc"), ("LINES", "-7"))},
    "COLUMNS=3": {"env": (("COLUMNS", "3"),)},
    "COLUMNS=huge": {"env": (("COLUMNS", "99999999999999999999"),)},
}


@pytest.mark.parametrize("where", ENVIRONMENTS)
@pytest.mark.parametrize("name", COMMANDS)
def test_every_command_keeps_its_word_in_a_hostile_environment(name, where, baseline, tmp_path,
                                                                monkeypatch):
    """Under each environment a command ends as it would in a UTF-8 pipe (same exit status,
    same lines of error) or, where its output cannot be written, with the one line that says
    so and exit 1; never a traceback, never an empty error."""
    setting = ENVIRONMENTS[where]
    code, out, err = run_main(COMMANDS[name], tmp_path, monkeypatch, **setting)
    want_code, want_out, want_err = baseline[name]
    assert "Traceback" not in err and "Error:" not in err, err
    if setting.get("stdout") in ("full", "closed"):
        if want_out:  # something to say on stdout: said to be unwritable, in one line
            reason = "No space left on device" if setting["stdout"] == "full" else "it is closed"
            assert code == 1 and err.splitlines()[-1] == (
                f"phongcalc: standard output cannot be written ({reason}); write to a file "
                "with room, or check the pipe."
            ), err
        else:
            assert code == want_code
        return
    assert code == want_code, (code, err)
    assert bool(err.strip()) == bool(want_err.strip()), err  # an error is never swallowed
    assert len(err.splitlines()) == len(want_err.splitlines()), err
    if "encoding" in setting:
        from phongcalc.printers.ascii import spell

        assert out.count("?") == want_out.count("?"), "a symbol became ?"
        assert err == spell(want_err, setting["encoding"])


LONG = "n" * 300  # longer than any file system's name (255 bytes)


@pytest.mark.parametrize("args", [
    ["solve", POINT_P, "-o", f"{LONG}.md"],
    ["solve", "problems/q09-grey-world-sweep.toml", "--csv", f"{LONG}.csv"],
    ["solve", "problems/q09-grey-world-sweep.toml", "--plot", f"{LONG}.png"],
    ["render", "problems/s03-sphere-darkest.toml", "--size", "8", "--out", f"{LONG}/s.png"],
    ["generate", POINT_P, "--count", "2", "--out", LONG],
    ["solve", f"{LONG}.toml"],
    ["check", POINT_P, "--answers", f"{LONG}.csv"],
])
def test_a_name_too_long_for_the_file_system_is_one_line(args, tmp_path, monkeypatch):
    code, out, err = run_main(args, tmp_path, monkeypatch)
    lines = err.splitlines()
    assert code in (1, 2) and len(lines) == 1, err
    assert LONG in lines[0] and "File name too long" in lines[0], err
    assert "shorter name" in lines[0] or "check the path" in lines[0], err


@pytest.mark.parametrize("name", ["a" * 252 + ".md", "é" * 126 + ".md", "b" * 200 + "." + "x" * 54])
def test_a_name_the_file_system_takes_is_written_however_long(name, tmp_path, monkeypatch):
    """A name of 255 bytes, the file system's most (ASCII, two-byte characters, a long
    suffix): written whole, and its hidden temporary file, a shortened name, gone."""
    code, out, err = run_main(["solve", POINT_P, "-o", f"{{tmp}}/{name}"], tmp_path, monkeypatch)
    folder = next(tmp_path.iterdir())
    assert code == 0 and len(name.encode()) == 255, err
    assert [p.name for p in folder.iterdir()] == [name]
    assert "Colour on screen" in (folder / name).read_text(encoding="utf-8")


@pytest.mark.parametrize("args", [
    ["solve", "new\nline.toml"],
    ["solve", POINT_P, "-o", "{tmp}/a\nb/c.md"],
    ["check", POINT_P, "--answers", "two\nlines.csv"],
])
def test_a_line_break_in_a_file_name_keeps_the_error_on_one_line(args, tmp_path, monkeypatch):
    code, out, err = run_main(args, tmp_path, monkeypatch)
    assert code == 2 and len(err.splitlines()) == 1, err
    assert "\\n" in err


def test_numpy_warnings_stay_out_of_a_refusal(tmp_path, monkeypatch):
    """An attenuation whose reciprocal overflows float32: phongcalc's one line, not numpy's
    RuntimeWarning before it."""
    text = (ROOT / POINT_P).read_text(encoding="utf-8")
    text = text.replace("L = [-10, 0, 0]", "position = [-10, 0, 0]\nattenuation = [1e-300, 0, 0]")
    text = text.replace("[geometry]\n", "[geometry]\nP = [0, 0, 0]\n")
    problem = tmp_path / "faint.toml"
    problem.write_text(text, encoding="utf-8")
    code, out, err = run_main(["solve", str(problem), "--precision", "float32"], tmp_path,
                              monkeypatch)
    assert code == 2 and err.splitlines() == [
        f"{problem}: float32 overflowed computing the attenuation; choose a wider precision."
    ]


def test_the_console_scripts_collector_still_frees_cycles():
    """main() makes the cycle collector run seldom (a young collection every 100,000 new
    objects, the imports frozen out), never off: a cycle made after it is freed."""
    import weakref

    from phongcalc.cli import collect_seldom

    class Node:
        pass

    saved = gc.get_threshold()
    try:
        collect_seldom()
        assert gc.isenabled() and gc.get_threshold()[0] == 100_000
        node = Node()
        node.self = node
        gone = weakref.ref(node)
        del node
        assert gone() is not None  # not yet: 5 objects since the last collection
        kept = [[] for _ in range(120_000)]  # live new objects: one young collection
        assert gone() is None and len(kept) > 100_000
    finally:
        gc.unfreeze()
        gc.set_threshold(*saved)
