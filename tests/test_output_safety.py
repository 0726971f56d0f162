"""What phongcalc writes is safe (issue 14): hostile titles, readings, ids and names through every
command and format (where files may be written, and how: ``tests/test_output_files.py``).

Every case asserts what must not happen (a traceback, markup interpreted, a formula cell, a
file outside the folder given, an input overwritten) and reads every file written back with the
tool that would read it: TOML with tomllib and ``phongcalc solve``, JSON with json, CSV with
csv, PNG with Pillow, Markdown with markdown-it (CommonMark; rich depends on it), LaTeX with
pdflatex (skipped only when pdflatex is absent and PHONGCALC_REQUIRE_LATEX is unset).

The values checked are the lecture's: point P (question 8) is I = [1, 1, 0] (its key
I_unclamped = 0.62 + 3√2/10 ≈ 1.0443 in r and g).
"""

from __future__ import annotations

import csv
import io
import json
import os
import re
import shutil
import subprocess
import tomllib
from pathlib import Path

import pytest
import tomli_w
from typer.testing import CliRunner

from conftest import ROOT
from phongcalc.cli import app
from phongcalc.printers.escape import (
    csv_cell,
    is_control,
    json_text,
    latex,
    markdown,
    markdown_code,
    one_line,
    terminal,
    visible,
)
from test_bad_input import refused

runner = CliRunner()

POINT_P = ROOT / "problems" / "q08-point-p.toml"
SWEEP = ROOT / "problems" / "q09-grey-world-sweep.toml"
SPHERE = ROOT / "problems" / "s03-sphere-darkest.toml"
# The inputs, and the class each stands for.
HOSTILE = [
    "\\input secret.txt ",  # TeX primitive: would read a file into the handout
    "\\catcode`\\[=1 \\catcode`\\]=2 \\input[secret.txt]",  # catcodes redefined
    "ends in a backslash \\",  # "\}" would eat the closing brace
    "\\\\ \\par \\def\\x{y} \\write18{rm -rf x}",
    "<img src=x onerror=alert(1)>",  # raw HTML into Markdown
    "<script>alert(1)</script> &amp; &lt;",
    "\x1b]0;pwned\x07 window title",  # OSC sequence
    "\x1b[31mred\x1b[0m \x1b[2J",  # CSI colour, clear screen
    "\x9b31m C1 CSI \x85 next line",  # 8-bit controls
    "\u202eevil\u202c bidi override",  # "Trojan Source"
    "[/]",  # rich markup that crashed grading
    "x[/bold]",
    "[link=https://e.vil]y[/link]",  # would become a live link
    "[bold red]loud[/]",
    "=1+1",  # spreadsheet formulas
    "@SUM(A1:A9)",
    "-2+3",
    "+1",
    '=HYPERLINK("https://e.vil","click")',
    "line one\nline two",  # newline in a title
    "tab\there, cr\rthere, nul-free \x0b\x0c \x7f",
    "$x^2$ 50% #1 _a_ ~b {c} &d | e",  # the ten LaTeX specials
    "`code` *em* __strong__ [t](javascript:alert(1)) ## not a heading",
    "unicode θ 中文 😀 é",  # pdflatex has no glyph for some
    "__SCENE__ </script>",
]
IDS = ["[/]", "x[/bold]", "[link=https://e.vil]y[/link]", "=1+1", "@SUM(A1:A9)", "-2+3",
       '=HYPERLINK("https://e.vil","x")', "\x1b]0;pwned\x07", "\ttab", "s 1"]


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


def with_problem(tmp_path: Path, base: Path, name: str, **head) -> Path:
    """``base`` with its [problem] table replaced by ``head`` (written by tomli-w)."""
    text = base.read_text(encoding="utf-8")
    problem = tomllib.loads(text)["problem"] | head
    start = text.index("[problem]")
    end = text.index("\n\n", start)
    path = tmp_path / name
    path.write_text(
        text[:start] + tomli_w.dumps({"problem": problem}) + text[end:], encoding="utf-8"
    )
    return path


def no_traceback(result, code=0):
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    assert result.exit_code == code, (result.stdout, result.stderr)
    assert "Traceback" not in result.stdout + result.stderr


def no_control(text: str):
    """No character a terminal would act on (newlines and tabs are text)."""
    bad = sorted({hex(ord(c)) for c in text if is_control(c) and c not in "\n\t"})
    assert not bad, bad


def formula_cells(rows) -> list[str]:
    return [
        cell
        for row in rows
        for cell in row
        if cell[:1] in ("=", "+", "-", "@", "\t", "\r")
        and not re.fullmatch(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|[+-]?(inf|nan)", cell)
    ]


def snapshot(folder: Path) -> dict:
    return {p: p.read_bytes() for p in folder.rglob("*") if p.is_file() and not p.is_symlink()}


# Escaping, one function per format ------------------------------------------------------------
@pytest.mark.parametrize("text", HOSTILE)
def test_markdown_of_hostile_text_reads_back_as_the_text(text):
    """CommonMark reads the escaped text as exactly the text: no HTML, link, code or emphasis."""
    from markdown_it import MarkdownIt

    md = MarkdownIt("commonmark")
    tokens = md.parse(f"## {markdown(text)}\n\nbefore {markdown(text)} after\n")
    inline = [t for t in tokens if t.type == "inline"]
    for t in inline:
        kinds = {c.type for c in t.children}
        assert kinds <= {"text", "softbreak"}, kinds
    assert "".join(c.content for c in inline[0].children) == one_line(text).strip()
    assert "<img" not in md.render(markdown(text)) and "<script" not in md.render(markdown(text))


@pytest.mark.parametrize("text", ["a`b", "``x``", "`", "ok.toml"])
def test_markdown_code_span_holds_any_name(text):
    from markdown_it import MarkdownIt

    [para] = [t for t in MarkdownIt("commonmark").parse(markdown_code(text)) if t.type == "inline"]
    assert [c.type for c in para.children] == ["code_inline"]
    assert para.children[0].content == text


@pytest.mark.parametrize("text", HOSTILE)
def test_terminal_text_has_no_control_characters(text):
    shown = terminal(text)
    no_control(shown)
    # Each control character becomes its visible escape, in order; other text is unchanged.
    assert re.sub(r"\\x[0-9a-f]{2}|\\u[0-9a-f]{4}|\\[nrt]", "", shown) == "".join(
        c for c in text if not (is_control(c) and c not in "\n\t")
    )


@pytest.mark.parametrize(
    "cell, shown",
    [
        ("=1+1", "'=1+1"),
        ("@SUM(A1:A9)", "'@SUM(A1:A9)"),
        ("-2+3", "'-2+3"),
        ("+1+1", "'+1+1"),
        ('=HYPERLINK("https://e.vil","x")', "'=HYPERLINK(\"https://e.vil\",\"x\")"),
        ("\t=1", "'\\t=1"),
        ("\r=1", "'\\r=1"),
        ("-0.25", "-0.25"),  # a number stays a number
        ("1e-05", "1e-05"),
        ("-inf", "-inf"),
        ("s1", "s1"),
        ("", ""),
    ],
)
def test_csv_cells_are_never_formulas(cell, shown):
    """OWASP, CSV Injection: a leading = + - @ tab or CR gets a "'"; plain numbers are kept."""
    assert csv_cell(cell) == shown


def test_json_text_escapes_what_json_dumps_leaves():
    raw = json.dumps({"t": "a\x9bb\u202ec\x7f\x1b"}, ensure_ascii=False)
    safe = json_text(raw)
    no_control(safe)
    assert json.loads(safe) == {"t": "a\x9bb\u202ec\x7f\x1b"}


def test_latex_escapes_every_special_character():
    """The ten specials and < > | ` each print as themselves, and never open a group or a macro."""
    out = latex("\\{}$&#^_~%<>|`")
    assert out == (
        r"\textbackslash{}\{\}\$\&\#\textasciicircum{}\_\textasciitilde{}\%"
        r"\textless{}\textgreater{}\textbar{}\textasciigrave{}"
    )
    assert latex("a\x1bb\nc") == r"a\textbackslash{}x1bb c"
    assert latex("中") == "(U+4E2D)"


def test_latex_takes_plain_ascii_runs_as_the_characters_one_by_one_would_give():
    """latex() takes a run of printable ASCII whole; seeded strings over letters, digits, the
    specials, the keys with a combining mark (N̂: a letter the mark follows is no plain letter)
    and other characters give what the character-by-character rule gives."""
    import random

    from phongcalc.printers.escape import LATEX_UNICODE, latex_char

    def by_character(text: str) -> str:
        out, k = [], 0
        keys = sorted(LATEX_UNICODE, key=len, reverse=True)
        while k < len(text):
            root = re.match(r"√(\d+(?:\.\d+)?)", text[k:])
            key = next((key for key in keys if text.startswith(key, k)), None)
            if root:
                out.append(rf"$\sqrt{{{root.group(1)}}}$")
                k += len(root.group(0))
            elif key:
                out.append(LATEX_UNICODE[key])
                k += len(key)
            else:
                out.append(latex_char(text[k]))
                k += 1
        return "".join(out)

    rng = random.Random(5)
    alphabet = list("aDNLRVfz09 .,-+=()'\"") + list("\\{}$&#^_~%<>|`") + [
        "\u0302", "√", "√2", "·", "中", "\n", "\x1b", "é", "⟨", "N̂"]
    for _ in range(3000):
        text = "".join(rng.choice(alphabet) for _ in range(rng.randint(0, 12)))
        assert latex(text) == by_character(text), text


# solve: every format -----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def hostile_files(tmp_path_factory):
    """A point problem per hostile title (with the text also as reading and source), a sweep and
    a file with a hostile name."""
    folder = tmp_path_factory.mktemp("hostile")
    files = [
        with_problem(folder, POINT_P, f"h{k:02d}.toml", title=t, reading=t, source=t)
        for k, t in enumerate(HOSTILE)
    ]
    files.append(with_problem(folder, SWEEP, "sweep.toml", title=HOSTILE[0], reading=HOSTILE[4]))
    odd = folder / "we[ir]d $x `b` \x1b[31m.toml"
    shutil.copy(POINT_P, odd)
    files.append(odd)
    return files


def test_solve_text_shows_hostile_titles_as_text(hostile_files):
    result = run("solve", *hostile_files, "-p", "float64")  # the printers are the same
    no_traceback(result)
    no_control(result.stdout)
    for t in HOSTILE:
        if "\n" not in t and "\t" not in t and len(t) < 40:  # rich expands tabs
            assert terminal(t).strip() in result.stdout  # markup shown, not interpreted
    assert "[link=https://e.vil]y[/link]" in result.stdout
    assert "\\x1b]0;pwned\\x07" in result.stdout


def test_solve_json_keeps_the_titles_and_no_terminal_controls(hostile_files):
    result = run("solve", *hostile_files, "--format", "json", "-p", "float64")
    no_traceback(result)
    no_control(result.stdout)
    data = json.loads(result.stdout)
    assert [d["title"] for d in data[: len(HOSTILE)]] == HOSTILE  # the data is unchanged
    assert [d["I"] for d in data[: len(HOSTILE)]] == [[1.0, 1.0, 0.0]] * len(HOSTILE)  # Q8


def test_solve_markdown_has_no_html_from_user_text(hostile_files):
    from markdown_it import MarkdownIt

    result = run("solve", *hostile_files, "--format", "markdown", "-p", "float64")
    no_traceback(result)
    no_control(result.stdout)
    tokens = MarkdownIt("commonmark").parse(result.stdout)
    kinds = {t.type for t in tokens} | {c.type for t in tokens for c in t.children or []}
    assert not kinds & {"html_block", "html_inline", "link_open", "image"}, kinds
    headings = [
        "".join(c.content for c in tokens[i + 1].children)
        for i, t in enumerate(tokens)
        if t.type == "heading_open"
    ]
    assert headings[: len(HOSTILE)] == [one_line(t).strip() for t in HOSTILE]


def pdflatex() -> str:
    exe = shutil.which("pdflatex")
    if exe is None:
        reason = "pdflatex is not installed (apt-get install texlive-latex-base)"
        if os.environ.get("PHONGCALC_REQUIRE_LATEX"):
            pytest.fail(reason)
        pytest.skip(reason)
    return exe


def test_solve_latex_compiles_and_reads_no_file(hostile_files, tmp_path):
    """The handout of every hostile title compiles; \\input and catcodes stay text."""
    result = run("solve", *hostile_files, "--format", "latex")
    no_traceback(result)
    no_control(result.stdout)
    assert "\\section*{\\textbackslash{}input secret.txt }" in result.stdout
    exe = pdflatex()
    (tmp_path / "secret.txt").write_text("SECRET\n", encoding="utf-8")
    (tmp_path / "h.tex").write_text(result.stdout, encoding="utf-8")
    proc = subprocess.run(
        [exe, "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape", "h.tex"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    log = (tmp_path / "h.log").read_text(encoding="latin-1")
    assert proc.returncode == 0, log[-3000:]
    assert "secret.txt)" not in log and "(./secret.txt" not in log  # never \input
    assert (tmp_path / "h.pdf").read_bytes().startswith(b"%PDF")
    if shutil.which("pdftotext"):
        text = subprocess.run(
            ["pdftotext", "h.pdf", "-"], cwd=tmp_path, capture_output=True, text=True
        ).stdout
        assert "\\input secret.txt" in text and "SECRET" not in text
        assert "ends in a backslash \\" in text


def test_eval_title_and_compare_and_shader_and_list(tmp_path):
    """The other printers: eval --title, compare (text, json), shader (glsl, json), list."""
    for t in HOSTILE[::4]:  # the printers are solve's (above): a sample of the classes
        args = ["--I-a", "0.2", "--k-a", "0.6", "--k-d", "0.6", "--k-s", "0.5", "--n", "50"]
        args += ["--N", "-2,0,2", "--V", "0,0,10", "--light", "I_L=1 L=-10,0,0", "--title", t]
        args += ["-p", "float64"]
        result = run("eval", *args)
        no_traceback(result)
        no_control(result.stdout)
    path = with_problem(tmp_path, POINT_P, "p.toml", title="[/] \x1b]0;x\x07 a\\", reading="r")
    for command in (["compare"], ["compare", "-f", "json"], ["shader"], ["shader", "-f", "json"]):
        result = run(*command, path)
        no_traceback(result)
        no_control(result.stdout)
    glsl = run("shader", path).stdout
    # No line of GLSL code follows a comment that ends in a backslash (line continuation).
    assert not [line for line in glsl.splitlines() if line.startswith("//") and line.endswith("\\")]
    result = run("list", tmp_path)
    no_traceback(result)
    no_control(result.stdout)
    assert "[/]" in result.stdout


def test_error_messages_show_control_characters_visibly(tmp_path):
    bad = tmp_path / "bad\x1b]0;x\x07.toml"
    bad.write_text("[problem]\ntitle = 'x'\n", encoding="utf-8")
    result = run("solve", bad)
    refused(result, "missing section")
    no_control(result.stderr)
    assert "\\x1b]0;x\\x07" in result.stderr


# check: a class with hostile ids -----------------------------------------------------------------
@pytest.fixture
def class_csv(tmp_path):
    path = tmp_path / "class.csv"
    out = io.StringIO()
    writer = csv.writer(out)
    writer.writerow(["id", "answer"])
    for k, student in enumerate(IDS):
        writer.writerow([student, "1,1,0" if k % 2 else "1.04"])
    path.write_text(out.getvalue(), encoding="utf-8")
    return path


def test_check_grades_a_class_of_hostile_ids(class_csv, tmp_path):
    """No markup error, no formula cell; every id reads back; right = [1, 1, 0] (lecture Q8)."""
    report = tmp_path / "report.csv"
    args = ["check", POINT_P, "--answers", class_csv, "--out", report]
    result = runner.invoke(app, [str(a) for a in args], env={"COLUMNS": "200"})  # no "…"
    no_traceback(result, 1)  # half the class is wrong: exit 1 (docs/grading.md)
    no_control(result.stdout + result.stderr)
    assert "[/]" in result.stdout and "[link=https://e.vil]y[/link]" in result.stdout
    rows = list(csv.reader(report.read_text(encoding="utf-8").splitlines()))
    assert rows[0][0] == "id" and len(rows) == len(IDS) + 1
    assert formula_cells(rows) == []
    ids = [s.strip() for s in IDS]  # the reader strips the spaces and tabs around an id
    # An id holding a control character (ESC, BEL) is that row's error, reported after the
    # graded rows; every other id is graded and reads back.
    bad = [k for k, s in enumerate(ids) if any(is_control(c) for c in s)]
    graded = [(k, s) for k, s in enumerate(ids) if k not in bad]
    assert bad and [r[0] for r in rows[1:len(graded) + 1]] == [csv_cell(s) for _, s in graded]
    assert [r[0].lstrip("'") for r in rows[1:len(graded) + 1]] == [visible(s) for _, s in graded]
    # 1,1,0 is right; 1.04 is the unclamped sum, wrong (the no_clamp mistake)
    assert [r[2] for r in rows[1:len(graded) + 1]] == ["yes" if k % 2 else "no" for k, _ in graded]
    assert [r[2] for r in rows[len(graded) + 1:]] == ["malformed"] * len(bad)
    js = tmp_path / "report.json"
    no_traceback(run("check", POINT_P, "--answers", class_csv, "--out", js), 1)
    data = json.loads(js.read_text(encoding="utf-8"))
    assert IDS[0] in json.dumps(data, ensure_ascii=False)


def test_check_markup_crash_repro(tmp_path):
    """/work/shared/repro/markup_crash.csv: a student id "[/]" crashed the whole class."""
    answers = tmp_path / "markup_crash.csv"
    answers.write_text("id,answer\n[/],1.04\n", encoding="utf-8")
    out = tmp_path / "r.csv"
    result = run("check", POINT_P, "--answers", answers, "--out", out)
    no_traceback(result, 1)  # graded, and wrong: exit 1
    assert list(csv.reader(out.open(encoding="utf-8")))[1][:3] == ["[/]", "2", "no"]


def test_check_never_writes_over_its_answers(class_csv):
    before = class_csv.read_bytes()
    for force in ([], ["--force"]):
        result = run("check", POINT_P, "--answers", class_csv, "--out", class_csv, *force)
        refused(result, "is also an input")
    alias = class_csv.parent / "alias.csv"
    alias.symlink_to(class_csv.name)
    result = run("check", POINT_P, "--answers", class_csv, "--out", alias, "--force")
    refused(result, "is also an input")
    assert class_csv.read_bytes() == before


def test_check_refuses_to_replace_a_report_without_force(class_csv, tmp_path):
    out = tmp_path / "r.csv"
    out.write_text("hand-made\n", encoding="utf-8")
    result = run("check", POINT_P, "--answers", class_csv, "--out", out)
    refused(result, "--force")
    assert out.read_text(encoding="utf-8") == "hand-made\n"
    no_traceback(run("check", POINT_P, "--answers", class_csv, "--out", out, "--force"), 1)
    assert out.read_text(encoding="utf-8").startswith("id,line,right")


# solve --csv / --plot, handouts: files read back ----------------------------------------------
def test_solve_csv_and_plot_read_back(tmp_path):
    from PIL import Image

    sweep = with_problem(tmp_path, SWEEP, "s.toml", title="=1+1 $\\alpha$ [/] \x1b[31m")
    out_csv, out_png = tmp_path / "s.csv", tmp_path / "s.png"
    result = run("solve", sweep, "--csv", out_csv, "--plot", out_png)
    no_traceback(result)
    rows = list(csv.reader(out_csv.open(encoding="utf-8", newline="")))
    assert formula_cells(rows) == [] and len(rows) > 2
    values = [[float(x) for x in row] for row in rows[1:]]
    i = rows[0].index("I_r")
    assert max(v[i] for v in values) == 1.0  # lecture Q9: the mirror point clamps to 1
    with Image.open(out_png) as image:
        image.verify()
        assert image.format == "PNG" and image.size == (800, 450)
    # again: refused (the files exist), and nothing changes
    before = snapshot(tmp_path)
    result = run("solve", sweep, "--csv", out_csv)
    refused(result, "--force")
    assert snapshot(tmp_path) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.csv", "s.png", "s.toml"]  # no temp


def test_handout_named_like_html_links_its_figures_safely(tmp_path):
    """``solve --out`` with a hostile handout name: the figure's name ends no Markdown link and
    puts no HTML in the page; LaTeX includes the figure that is there (pdflatex compiles)."""
    from markdown_it import MarkdownIt

    md = tmp_path / "a) <img src=x onerror=alert(1)> $#%.md"
    no_traceback(run("solve", SWEEP, "-f", "markdown", "-p", "float64", "--out", md))
    tokens = MarkdownIt("commonmark").parse(md.read_text(encoding="utf-8"))
    children = [c for t in tokens for c in t.children or []]
    kinds = {t.type for t in tokens} | {c.type for c in children}
    assert not kinds & {"html_block", "html_inline"}
    [image] = [c for c in children if c.type == "image"]
    from urllib.parse import unquote

    assert (tmp_path / unquote(image.attrs["src"])).is_file()
    tex = tmp_path / "week 3 {x}.tex"
    no_traceback(run("solve", SWEEP, "-f", "latex", "-p", "float64", "--out", tex))
    figure = re.search(r"\\includegraphics\[[^]]*\]\{([^}]*)\}", tex.read_text(encoding="utf-8"))
    assert (tmp_path / figure.group(1)).is_file()
    exe = pdflatex()
    proc = subprocess.run(
        [exe, "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape", tex.name],
        cwd=tmp_path, capture_output=True, text=True, timeout=120,
    )
    assert proc.returncode == 0, proc.stdout[-3000:]


# generate: many files into a folder ---------------------------------------------------------------
def test_generate_hostile_titles_read_back(tmp_path):
    """Every TOML reads back by tomllib and by phongcalc solve, with the title unchanged."""
    # The classes a TOML string must carry (each generate solves exactly, so not every title):
    # backslashes, newline, C0, DEL, C1, bidi, quotes, markup, non-ASCII.
    chosen = [HOSTILE[k] for k in (0, 2, 4, 6, 8, 9, 10, 19, 20, 23)]
    chosen.append("""quotes ' " \'\'\' \"\"\" \\" """)
    names = []
    for k, t in enumerate(chosen):
        names.append(with_problem(tmp_path, POINT_P, f"g{k:02d}.toml", title=t, reading=t))
    out = tmp_path / "variants"
    for path in names:
        no_traceback(run("generate", path, "--out", out))
    tomls = sorted(out.glob("*.toml"))
    assert len(tomls) == len(chosen)
    titles = [tomllib.loads(p.read_text(encoding="utf-8"))["problem"]["title"] for p in tomls]
    assert titles == [f"{t} (variant 1)" for t in chosen]
    result = run("solve", *tomls, "--format", "json")
    no_traceback(result)
    assert all(d["matches_expected"] for d in json.loads(result.stdout))
    from markdown_it import MarkdownIt

    for md in out.glob("*.md"):
        tokens = MarkdownIt("commonmark").parse(md.read_text(encoding="utf-8"))
        kinds = {t.type for t in tokens} | {c.type for t in tokens for c in t.children or []}
        assert not kinds & {"html_block", "html_inline", "link_open", "image"}


def test_generate_newline_title_repro(tmp_path):
    """/work/shared/repro/nl.toml: a title with a newline gave a file generate could not read."""
    nl = Path("/work/shared/repro/nl.toml")
    source = nl if nl.is_file() else with_problem(tmp_path, POINT_P, "nl.toml", title="a\nb")
    out = tmp_path / "v"
    result = run("generate", source, "--count", "2", "--out", out)
    no_traceback(result)
    for p in out.glob("*.toml"):
        assert "\n" in tomllib.loads(p.read_text(encoding="utf-8"))["problem"]["title"]
    no_traceback(run("solve", *out.glob("*.toml")))


# demo and list ----------------------------------------------------------------------------------
def test_demo_page_escapes_a_hostile_title(tmp_path):
    path = with_problem(tmp_path, POINT_P, "p.toml", title="</script><img src=x onerror=alert(1)>")
    out = tmp_path / "d"
    no_traceback(run("demo", path, "--out", out))
    page = (out / "index.html").read_text(encoding="utf-8")
    assert "<img src=x" not in page and "</script><img" not in page


def test_list_json_escapes_terminal_controls_as_solve_json_does(tmp_path):
    """list's JSON goes through the JSON printer as solve's does: DEL, C1 and bidi controls in a
    title are \\u escapes (before the printer layer, list wrote them raw)."""
    title = "a\x9b31mb \u202eevil\x7f"
    with_problem(tmp_path, POINT_P, "p.toml", title=title, reading="r")
    result = run("list", tmp_path, "--format", "json")
    no_traceback(result)
    no_control(result.stdout)
    assert "\\u009b" in result.stdout and "\\u202e" in result.stdout
    assert json.loads(result.stdout)["problems"][0]["title"] == title
