"""``list`` and ``solve`` without rich (phongcalc.printers.plaintext) print rich's own characters.

Source of truth: rich itself. ``listing_plain`` must give what ``Console().print`` of the
listing's rich renderable (text.ListingView) writes, character for character, for seeded
random listings (wide East Asian characters, combining marks, emoji, long words, runs of
spaces) at every width where rich chooses the block layout; and ``None`` (rich prints) where
rich would style the output or draw the table. The text derivation laid out without rich
(``TextPrinter(width=W).doprint``, ``solve`` into a pipe or a file) must give what a console
of that width without colour prints of its rich renderable: for every bundled problem in three
precisions at seven widths, for hostile titles, and for a problem of 50 lights; its counting
rule must give rich's cell-by-cell lines (``folded``) for seeded random texts.
"""

from __future__ import annotations

import functools
import io
import os
import random
import subprocess
import sys
from pathlib import Path

import pytest
from rich.console import Console

from phongcalc.answers.listing import Listing, Row, list_problems
from phongcalc.answers.outcomes import Failure, Outcomes
from phongcalc.api import solve_problem
from phongcalc.input.toml import load_problem
from phongcalc.printers import plainlayout, plaintext
from phongcalc.printers.text import ListingView, TextPrinter, plain

ROOT = Path(__file__).resolve().parents[1]
PIECES = ["a", "bc", "word", "Phong", "N̂·L̂", "√2/2", "≈", "—", "漢字", "ｶﾀｶﾅ", "🙂", "e\u0301",
          "x" * 45, "\u00a0", "\u3000", " ", "  ", "   ", "(", ")", ",", "[1, 0.5, 0]", "-",
          "averyveryverylongwordthatmustbefoldedacrosslines"]


def random_text(rng: random.Random, words: int) -> str:
    return "".join(rng.choice(PIECES) + rng.choice(("", " ", " ", "  ")) for _ in range(words))


def random_listing(rng: random.Random) -> Listing:
    rows = []
    for i in range(rng.randint(1, 4)):
        name = rng.choice(("q08-point-p.toml", f"p{i}.toml", "a-very-long-problem-file-name.toml"))
        if rng.random() < 0.15:
            rows.append(Row(name, error="bad file"))
            continue
        rows.append(Row(
            name,
            random_text(rng, rng.randint(0, 12)),
            random_text(rng, rng.randint(0, 20)),
            rng.choice(("point", "sweep", "sphere")),
            rng.choice((None, (1.0, 0.5, 0.0), (0.123456789, 1e-9, 2.0))),
            rng.choice((None, (1.0, 1.0, 0.0), (0.30000000000000004, 0.25, 1.0))),
        ))
    return Listing("problems", rng.random() < 0.3, tuple(rows))


def rich_text(listing: Listing, width: int) -> str:
    out = io.StringIO()
    Console(file=out, width=width).print(ListingView(listing))
    return out.getvalue()


@pytest.mark.parametrize("seed", range(3))
def test_listing_plain_is_richs_block_layout(seed, monkeypatch):
    rng = random.Random(seed)
    tested = 0
    for _ in range(35):  # 105 random listings in all, each at six widths
        listing = random_listing(rng)
        name_width = max(len(r.file) for r in listing.rows)
        for width in {1, 2, 5, rng.randint(3, 40), rng.randint(20, name_width + 63),
                      name_width + 63}:
            monkeypatch.setattr(plaintext, "console_width", lambda w=width: w)
            got = plaintext.listing_plain(listing)
            assert got is not None
            assert got == rich_text(listing, width), width
            tested += 1
        monkeypatch.setattr(plaintext, "console_width", lambda w=name_width + 64: w)
        assert plaintext.listing_plain(listing) is None  # the table: rich draws it
    assert tested > 120  # at least four widths a listing


def test_a_line_break_or_tab_is_left_to_rich(monkeypatch):
    monkeypatch.setattr(plaintext, "console_width", lambda: 60)
    for title in ("two\nlines", "a\ttab"):
        listing = Listing("problems", False, (Row("p.toml", title),))
        assert plaintext.listing_plain(listing) is None


@pytest.mark.parametrize("env", [{}, {"COLUMNS": "57"}, {"COLUMNS": "x"}, {"COLUMNS": "200"}])
def test_console_width_is_richs(env, monkeypatch):
    for key in ("COLUMNS", "FORCE_COLOR", "TTY_COMPATIBLE"):
        monkeypatch.delenv(key, raising=False)
    for key, value in env.items():
        monkeypatch.setenv(key, value)
    monkeypatch.setattr(sys, "stdout", io.StringIO())  # not a terminal, as under a pipe
    for name in ("IPython", "idlelib"):  # imported by other tests: plaintext then defers to rich
        monkeypatch.delitem(sys.modules, name, raising=False)
    console = Console()
    assert console.color_system is None
    assert plaintext.console_width() == console.width


@pytest.mark.parametrize("key,value", [("FORCE_COLOR", "1"), ("FORCE_COLOR", ""),
                                       ("TTY_COMPATIBLE", "1"), ("TTY_COMPATIBLE", "0")])
def test_asked_for_colours_rich_decides(key, value, monkeypatch):
    monkeypatch.setenv(key, value)
    assert plaintext.console_width() is None


@pytest.mark.parametrize("env", [{}, {"COLUMNS": "50"}, {"COLUMNS": "300"}])
def test_list_command_prints_richs_text(env):
    """The console script, stdout a pipe: the bytes rich prints for the same listing."""
    run_env = {k: v for k, v in os.environ.items()
               if k not in ("COLUMNS", "FORCE_COLOR", "TTY_COMPATIBLE")} | env
    run = subprocess.run(
        [sys.executable, "-m", "phongcalc", "list"], cwd=ROOT, env=run_env,
        capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL,
    )
    assert run.returncode == 0, run.stderr
    width = int(env.get("COLUMNS", 80))
    assert run.stdout == rich_text(list_problems(ROOT / "problems"), width)


# The text derivation ----------------------------------------------------------------------------
WIDTHS = (20, 24, 40, 57, 80, 100, 137)
PRECISIONS = ("float64", "float32", "exact")


@functools.cache
def solved(name: str, precision: str):
    return solve_problem(load_problem(ROOT / "problems" / name), precision)


def richs(record, width: int) -> str:
    """What a console ``width`` columns wide without colour prints of the record's renderable."""
    return plain(TextPrinter(terminal=True).doprint(record), width)


def laid_out(record, width: int) -> str | None:
    """The plain layout alone (no fallback to rich)."""
    printer = TextPrinter(width=width)
    assert printer.parts(record) is not None
    return plainlayout.parts_plain(lambda: printer.parts(record), width)


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("name", sorted(p.name for p in (ROOT / "problems").glob("*.toml")))
def test_derivation_plain_is_richs(name, precision):
    """Every bundled problem: a derivation is laid out without rich, rich's characters at every
    width; a sweep's, a sphere's or a triangle's answer is rich's to lay out (``None``)."""
    record = solved(name, precision)
    printer = TextPrinter(width=80)
    if type(record).__name__ != "Derivation":
        assert printer.parts(record) is None
        assert printer.doprint(record) == richs(record, 80)
        return
    for width in WIDTHS:
        assert laid_out(record, width) == richs(record, width), width
    assert TextPrinter().doprint(record) == richs(record, 100)  # -o FILE, print(): 100 columns


def test_outcomes_and_failures_plain_are_richs():
    """Several files, one of them failed (as ``-f text -o FILE`` writes them)."""
    failure = Failure("bad.toml", "bad.toml: no [problem] table; start the file with [problem].")
    record = Outcomes((solved("q08-point-p.toml", "exact"), failure,
                       solved("hw-two-lights.toml", "float32")))
    for width in (20, 57, 100):
        assert laid_out(record, width) == richs(record, width)


HOSTILE = [
    "漢字のタイトル、とても長いタイトルです" * 4, "N̂·L̂ with é and e\u0301 and N\u0302",
    "🙂 emoji 🙂🙂 and ZWJ 👩\u200d👩\u200d👧 and ❤\ufe0f", "x" * 300, "a" + " " * 150 + "b",
    "trailing spaces    ", "   leading spaces", "\u0302 starts with a mark",
    "a \u0302 mark after a space",
    "ｶﾀｶﾅ\u3000ideographic space\u00a0no-break space", "[bold]not markup[/bold] \x1b[31m",
    "averyveryverylongwordthatmustbefoldedacrosslines" * 3 + " then words",
]


@pytest.mark.parametrize("title", HOSTILE)
def test_hostile_titles_plain_are_richs(title):
    """Wide, zero-width and emoji characters, long words and runs of spaces in the user's text:
    laid out cell by cell, rich's characters at every width."""
    from dataclasses import replace

    record = replace(solved("q08-point-p.toml", "float64"), title=title, reading=title * 2,
                     source=title)
    for width in WIDTHS:
        assert laid_out(record, width) == richs(record, width), width


@pytest.mark.parametrize("title", ["two\nlines", "a\ttab"])
def test_line_break_or_tab_in_a_derivation_is_left_to_rich(title):
    from dataclasses import replace

    record = replace(solved("q08-point-p.toml", "exact"), title=title)
    assert laid_out(record, 80) is None
    assert TextPrinter(width=80).doprint(record) == richs(record, 80)


@pytest.mark.parametrize("text", ["bell\x07", "carriage\rreturn", "delete\x7f", "nul\x00"])
def test_a_control_character_is_left_to_rich(text):
    """rich drops some control characters from a Text: a line holding one is rich's."""
    assert plainlayout.parts_plain(lambda: iter([(text, None)]), 80) is None
    assert plainlayout.parts_plain(lambda: iter([(text.upper(), None)]), 80) is None


def many_lights(count: int) -> str:
    """A point lit by ``count`` seeded directional lights (one-decimal directions)."""
    rng = random.Random(count)
    lines = ["[problem]", f'title = "One point, {count} lights"', "[ambient]", "I_a = 0.1",
             "[material]", "k_a = 0.5", "k_d = 0.6", "k_s = 0.4", "n = 8",
             "[geometry]", "N = [0, 0, 1]", "V = [0.3, -0.2, 1]"]
    for _ in range(count):
        x, y, z = rng.randint(-9, 9), rng.randint(-9, 9), rng.randint(1, 10)
        lines += ["[[lights]]", f"I_L = 0.00{rng.randint(1, 9)}",
                  f"L = [{x / 10}, {y / 10}, {z / 10}]"]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("precision", ["float64", "exact"])
def test_many_lights_plain_are_richs(precision, tmp_path):
    """50 lights: a sum line of 50 terms folded over many lines, rich's characters."""
    path = tmp_path / "lights.toml"
    path.write_text(many_lights(50), encoding="utf-8")
    record = solve_problem(load_problem(path), precision)
    for width in (24, 80, 100):
        assert laid_out(record, width) == richs(record, width), width


PLAIN_PIECES = ["a", "bc", "word", "0.42426406871192845,", "N\u0302", "N\u0302\u00b7L\u0302",
                "⟨-1,", "0⟩", "√2/2", "≈", "=", "→", "x" * 30, " ", "  ", "   ", "(error",
                "1.5e-17)", "R\u0302\u00b7V\u0302)^n"]


def test_counting_rule_is_richs_cell_rule():
    """Seeded random texts of characters one cell wide (and circumflexes, none): the counted
    lines are rich's (``folded``, its rule cell by cell), where the rule takes the text."""
    rng = random.Random(7)
    taken = 0
    for _ in range(3000):
        text = "".join(rng.choice(PLAIN_PIECES) + rng.choice(("", " ", " ", "  "))
                       for _ in range(rng.randint(1, 40)))
        width = rng.randint(1, 100)
        assert plainlayout.counted(text)
        want = plainlayout.folded(text, width)
        lines = plainlayout.counted_lines(text, width)
        if lines is not None:
            assert [plainlayout.cut(line, width) for line in lines] == want, (text, width)
            taken += 1
        hanging = plainlayout.hanging_lines(text, width)
        if hanging is not None:
            assert hanging == [line.rstrip() for line in want], (text, width)
            taken += 1
    assert taken > 2500  # the rules take most texts (a word wider than the line: cell by cell)


@pytest.mark.parametrize("env", [{"COLUMNS": "57"}, {}])
def test_solve_command_prints_richs_text(env, monkeypatch):
    """The console script, stdout a pipe: the characters rich prints for the same outcomes."""
    monkeypatch.chdir(ROOT)
    run_env = {k: v for k, v in os.environ.items()
               if k not in ("COLUMNS", "FORCE_COLOR", "TTY_COMPATIBLE")} | env
    run = subprocess.run(
        [sys.executable, "-m", "phongcalc", "solve", "problems/q08-point-p.toml",
         "problems/hw-two-lights.toml", "-p", "float64"], cwd=ROOT, env=run_env,
        capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL,
    )
    assert run.returncode == 0, run.stderr
    width = int(env.get("COLUMNS", 80))
    record = Outcomes(tuple(solve_problem(load_problem(Path(f"problems/{name}.toml")), "float64")
                            for name in ("q08-point-p", "hw-two-lights")))
    out = io.StringIO()
    renderable = TextPrinter(terminal=True).doprint(record)
    Console(file=out, width=width, highlight=False).print(renderable)
    assert run.stdout == out.getvalue()


def random_parts(rng: random.Random) -> list:
    """Seeded parts as the text printer makes them: lines ``(text, style, …)`` and hanging
    parts ``(indent, lines)``, their texts of one-cell characters and circumflexes (counted: a
    formula's first line, long words, runs of spaces), now and then a wide or zero-width one."""
    def text() -> str:
        pieces = PLAIN_PIECES if rng.random() < 0.8 else PIECES
        return "".join(rng.choice(pieces) + rng.choice(("", " ", " ", "  "))
                       for _ in range(rng.randint(1, 30)))

    parts = []
    for _ in range(rng.randint(1, 6)):
        line = (text(), rng.choice((None, "bold")))
        if rng.random() < 0.4:
            line += (text(), "bold green")
        if rng.random() < 0.4:
            parts.append(line)
        else:
            notes = ((text(), "yellow"),) * rng.randint(0, 1)
            parts.append((rng.choice((0, 4, 4, 9)), (line, *notes)))
    return parts


def test_random_parts_plain_are_richs():
    """The plain layout of seeded parts at widths 20 to 137 (one line, folded lines, lines that
    hang; counted, or cell by cell where a character is wide or a word wider than the line),
    rich's characters; none is left to rich (no line break, tab or control character)."""
    from rich.console import Group

    from phongcalc.printers.text import rich_part

    rng = random.Random(11)
    for _ in range(400):
        parts = random_parts(rng)
        width = rng.randint(20, 137)
        got = plainlayout.parts_plain(lambda p=parts: iter(p), width)
        assert got == plain(Group(*map(rich_part, parts)), width), (parts, width)
