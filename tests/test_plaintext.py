"""``list`` without rich (phongcalc.printers.plaintext) prints rich's own characters.

Source of truth: rich itself. ``listing_plain`` must give what ``Console().print`` of the
listing's rich renderable (text.ListingView) writes, character for character, for seeded
random listings (wide East Asian characters, combining marks, emoji, long words, runs of
spaces) at every width where rich chooses the block layout; and ``None`` (rich prints) where
rich would style the output or draw the table.
"""

from __future__ import annotations

import io
import os
import random
import subprocess
import sys
from pathlib import Path

import pytest
from rich.console import Console

from phongcalc.answers.listing import Listing, Row, list_problems
from phongcalc.printers import plaintext
from phongcalc.printers.text import ListingView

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
