"""Where phongcalc writes (issue 14, :mod:`phongcalc.output`): never over an input, never through
a planted link, never out of the folder given, atomically (an interrupt leaves the old file and
says what was written), and the demo's server serves its folder only, on 127.0.0.1 (the page
run in headless Chromium, as tests/test_browser.py, when Chromium and three.js are there).

The user text that goes into those files (hostile titles, ids, names in every format) is
``tests/test_output_safety.py``, whose helpers this file shares. The values checked are the
lecture's: point P (question 8) is I = [1, 1, 0].
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import threading
import tomllib
import urllib.error
import urllib.request
from pathlib import Path

import pytest

from phongcalc import output
from phongcalc.output import OutputError, Outputs
from test_bad_input import refused
from test_output_safety import POINT_P, SPHERE, SWEEP, no_traceback, run, snapshot


# Single files: never over an input, never through a link ------------------------------------
def test_solve_refuses_to_write_over_the_problem_file(tmp_path):
    sweep = tmp_path / "sweep.toml"
    shutil.copy(SWEEP, sweep)
    before = sweep.read_bytes()
    for flag in ("--csv", "--plot"):
        target = sweep if flag == "--csv" else tmp_path / "sweep.png"
        if flag == "--plot":
            os.link(sweep, target)  # another name for the same file
        result = run("solve", sweep, flag, target, "--force")
        refused(result, "is also an input")
        assert sweep.read_bytes() == before


def test_render_does_not_write_through_a_link(tmp_path):
    from PIL import Image

    outside = tmp_path / "outside"
    outside.mkdir()
    victim = outside / "victim.png"
    victim.write_bytes(b"precious")
    work = tmp_path / "work"
    work.mkdir()
    link = work / "out.png"
    link.symlink_to(victim)
    result = run("render", SPHERE, "--out", link, "--size", "8")
    refused(result, "symbolic link")
    result = run("render", SPHERE, "--out", link, "--size", "8", "--force")
    no_traceback(result)
    assert victim.read_bytes() == b"precious"  # the link was replaced, not followed
    assert not link.is_symlink()
    with Image.open(link) as image:
        assert image.format == "PNG" and image.size == (8, 8)
    result = run("render", SPHERE, "--out", work / "m.png", "--size", "8", "--mesh", SPHERE)
    refused(result)  # not an OBJ, but above all: never written over


# Folders, and interrupted writes -------------------------------------------------------------
def test_generate_keeps_hand_edits_and_refuses_planted_links(tmp_path):
    out = tmp_path / "v"
    no_traceback(run("generate", POINT_P, "--count", "2", "--out", out))
    edited = out / "q08-point-p-v01.md"
    edited.write_text("my hand edits\n", encoding="utf-8")
    before = snapshot(out)
    result = run("generate", POINT_P, "--count", "3", "--out", out)
    refused(result, "--force")
    assert snapshot(out) == before and not (out / "q08-point-p-v03.toml").exists()  # none
    # A link planted at a variant's name, to a file outside: never followed.
    outside = tmp_path / "outside.txt"
    outside.write_text("outside\n", encoding="utf-8")
    (out / "q08-point-p-v03.toml").symlink_to(outside)
    refused(run("generate", POINT_P, "--count", "3", "--out", out))
    result = run("generate", POINT_P, "--count", "3", "--out", out, "--force")
    no_traceback(result)
    assert outside.read_text(encoding="utf-8") == "outside\n"
    assert not (out / "q08-point-p-v03.toml").is_symlink()
    assert edited.read_text(encoding="utf-8").startswith("## Colour of point P (variant 1)")
    assert sorted(p.name for p in out.iterdir() if p.name.startswith(".")) == []  # no temp


def test_a_link_out_of_the_folder_is_refused(tmp_path):
    """A sub-folder that is a link to elsewhere: the file would land outside the folder given."""
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    out = tmp_path / "out"
    out.mkdir()
    (out / "three").symlink_to(outside, target_is_directory=True)
    policy = Outputs()
    with pytest.raises(OutputError, match="leads out of"):
        policy.write_text(out / "three" / "x.js", "x", folder=out)
    assert list(outside.iterdir()) == []


def test_a_plan_refuses_one_file_under_two_names(tmp_path):
    """Two names of one file in a plan (through a link to the folder, or a folder not made yet
    and its ``..``) are refused before anything is written; distinct names pass, and each is
    then written under the policy."""
    out = tmp_path / "out"
    out.mkdir()
    (out / "alias").symlink_to(out, target_is_directory=True)
    with pytest.raises(OutputError, match="written twice"):
        Outputs().plan([out / "a.txt", out / "alias" / "a.txt"])
    later = tmp_path / "later"
    with pytest.raises(OutputError, match="written twice"):
        Outputs().plan([later / "a.txt", later / "x" / ".." / "a.txt"], folder=later)
    policy = Outputs()
    names = [later / "a.txt", later / "b.txt"]
    assert policy.plan(names, folder=later) == names
    policy.folder(later)
    for name in names:
        policy.write_text(name, name.name, folder=later)
    assert sorted(p.name for p in later.iterdir()) == ["a.txt", "b.txt"]
    assert (later / "b.txt").read_text(encoding="utf-8") == "b.txt"
    with pytest.raises(OutputError, match="exists"):
        policy.write_text(later / "a.txt", "again", folder=later)
    drawn = policy.write_with(later / "c.png", lambda tmp: tmp.write_bytes(b"png"), folder=later)
    for p in (drawn, later / "a.txt"):  # a drawing's file, and a text's: open()'s mode
        assert p.stat().st_mode & 0o777 == 0o666 & ~output.umask()
    assert drawn.read_bytes() == b"png" and not [p for p in later.iterdir() if p.name[0] == "."]


def test_ctrl_c_says_what_was_written_and_exits_130(tmp_path, monkeypatch):
    """An interrupt after two variants: one line, the files written, the files not; no partial."""
    import phongcalc.homework.generate as generate

    real = generate.problem_toml
    calls = []

    def interrupted(problem, source, *shading):
        calls.append(source)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(problem, source, *shading)

    monkeypatch.setattr(generate, "problem_toml", interrupted)
    out = tmp_path / "v"
    result = run("generate", POINT_P, "--count", "4", "--out", out)
    assert result.exit_code == 130
    *progress, line = result.stderr.splitlines()
    assert all(" % (" in p for p in progress)  # a line per 10 % once it takes long
    # Four files a variant (problem, question sheet in Markdown and LaTeX, solution), then the
    # class's key (CSV, JSON): 2 variants written, 2 and the key not.
    assert line.startswith("phongcalc: interrupted; wrote 8 files (")
    assert "not written: 10 planned files" in line and "q08-point-p-v03.toml" in line
    assert sorted(p.name for p in out.iterdir()) == sorted(
        f"q08-point-p-v0{k}{ext}"
        for k in (1, 2)
        for ext in (".toml", "-question.md", "-question.tex", ".md")
    )


def test_a_real_sigint_to_the_console_script(tmp_path):
    """SIGINT to ``phongcalc generate`` (the installed script) once some variants are written."""
    import signal
    import sys
    import time

    exe = shutil.which("phongcalc", path=str(Path(sys.executable).parent))
    if exe is None:
        pytest.skip("the phongcalc console script is not installed")
    out = tmp_path / "v"
    proc = subprocess.Popen(
        [exe, "generate", str(POINT_P), "--count", "40", "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    for _ in range(2400):  # until the first variant is written (a guard, not a timing assertion)
        if (out / "q08-point-p-v01.md").exists() or proc.poll() is not None:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    *progress, line = stderr.splitlines()
    assert all(" % (" in p for p in progress)  # generate's line per 10 % in a pipe
    written = sorted(p.name for p in out.iterdir())
    n = len(written)
    assert line.startswith(f"phongcalc: interrupted; wrote {n} file")
    missing = re.search(r"not written: (\d+) planned files", line)
    assert missing and int(missing.group(1)) + n == 4 * 40 + 2  # 4 files a variant, the key
    assert line.endswith("no partial file is left.")
    assert not [p for p in written if p.startswith(".")]  # no temporary file
    for p in out.glob("*.toml"):  # each file complete
        assert tomllib.loads(p.read_text(encoding="utf-8"))["expected"]["tolerance"] == 0.005
    assert "Traceback" not in stdout + stderr


def test_an_interrupted_write_leaves_the_old_file(tmp_path):
    """Atomic: the old file or the new one, never half, and no temporary file left behind."""
    target = tmp_path / "a.txt"
    target.write_text("old\n", encoding="utf-8")
    policy = Outputs(force=True)

    def half(tmp):
        tmp.write_text("half", encoding="utf-8")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        policy.write_with(target, half)
    assert target.read_text(encoding="utf-8") == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]
    assert policy.written == []
    policy.write_text(target, "new\n")
    assert target.read_text(encoding="utf-8") == "new\n" and policy.written == [target]
    mode = target.stat().st_mode & 0o777
    assert mode == 0o666 & ~output.umask()  # not mkstemp's 0600


# demo: the page, and a server of the output folder only ------------------------------------------
def test_demo_refuses_to_replace_its_page_and_hints_at_a_local_server(tmp_path):
    out = tmp_path / "demo"
    result = run("demo", POINT_P, "--out", out)
    no_traceback(result)
    assert f"python3 -m http.server --bind 127.0.0.1 --directory {out} 8000" in result.stdout
    page = (out / "index.html").read_text(encoding="utf-8")
    importmap = json.loads(re.search(r'type="importmap">(.*?)</script>', page).group(1))
    assert importmap["imports"]["three"].endswith("/build/three.module.js")  # pinned on its CDN
    before = snapshot(out)
    result = run("demo", POINT_P, "--out", out)
    refused(result, "--force")
    assert snapshot(out) == before
    no_traceback(run("demo", POINT_P, "--out", out, "--force"))


def test_demo_server_binds_127_0_0_1_and_serves_only_the_folder(tmp_path):
    from phongcalc.gpu.demo import demo_server

    out = tmp_path / "site"
    no_traceback(run("demo", POINT_P, "--out", out))
    (tmp_path / "secret.txt").write_text("SECRET", encoding="utf-8")
    (out / "leak.txt").symlink_to(tmp_path / "secret.txt")
    server = demo_server(out, 0)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        host, port = server.server_address[:2]
        assert host == "127.0.0.1"
        base = f"http://127.0.0.1:{port}"
        with urllib.request.urlopen(f"{base}/index.html", timeout=10) as r:
            assert r.read().decode("utf-8") == (out / "index.html").read_text(encoding="utf-8")
        for path in ("/leak.txt", "/../secret.txt", "/%2e%2e/secret.txt"):
            with pytest.raises(urllib.error.HTTPError) as err:
                urllib.request.urlopen(base + path, timeout=10)
            assert err.value.code == 404
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=10)
    assert not thread.is_alive()


def test_demo_serve_runs_the_local_server_until_ctrl_c(tmp_path, monkeypatch):
    """``demo --serve --port 0``: bound to 127.0.0.1 on a free port; Ctrl-C stops it (exit 0)."""
    import phongcalc.gpu.demo as shader

    made, real = [], shader.demo_server

    def server(folder, port):
        s = real(folder, port)
        made.append(s)

        def serve_forever():  # one real request, then the user's Ctrl-C
            port = s.server_address[1]
            thread = threading.Thread(target=s.handle_request, daemon=True)
            thread.start()
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/index.html", timeout=10) as r:
                assert b"importmap" in r.read()
            thread.join(timeout=10)
            raise KeyboardInterrupt

        s.serve_forever = serve_forever
        return s

    monkeypatch.setattr(shader, "demo_server", server)
    result = run("demo", POINT_P, "--out", tmp_path / "d", "--serve", "--port", "0")
    no_traceback(result)
    [s] = made
    assert s.server_address[0] == "127.0.0.1"
    assert f"http://127.0.0.1:{s.server_address[1]}/index.html" in result.stdout
    assert "stopped the server." in result.stdout
    assert s.socket.fileno() == -1  # closed


def test_demo_folder_runs_in_the_browser(tmp_path):
    """The written folder, served alone, draws in headless Chromium (HTML read back)."""
    from phongcalc.gpu.demo import demo_server
    from test_browser import dump_dom, require_browser

    require_browser()
    out = tmp_path / "site"
    three = Path(__file__).resolve().parents[1] / "demo" / "node_modules" / "three"
    no_traceback(run("demo", POINT_P, "--out", out, "--three", three))  # offline: a local copy
    server = demo_server(out, 0)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        dom = dump_dom(f"http://127.0.0.1:{server.server_address[1]}/index.html", tmp_path)
    finally:
        server.shutdown()
        server.server_close()
    assert '<output id="status">ok</output>' in dom, dom[-1500:]


def test_an_interrupt_as_a_file_is_put_in_place_still_counts_it(tmp_path, monkeypatch):
    """Ctrl-C between the rename and the count would leave a file the line does not name (seen
    once in the real SIGINT test above): the interrupt waits until the file is counted."""
    import signal

    policy = Outputs()
    put = Outputs.put

    def put_then_interrupt(self, tmp, target):
        put(self, tmp, target)
        os.kill(os.getpid(), signal.SIGINT)  # delivered before the count, were it not held

    monkeypatch.setattr(Outputs, "put", put_then_interrupt)
    target = tmp_path / "a.txt"
    with pytest.raises(KeyboardInterrupt):
        policy.write_text(target, "new\n")
    assert policy.written == [target] and target.read_text(encoding="utf-8") == "new\n"
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]  # no temporary file
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
