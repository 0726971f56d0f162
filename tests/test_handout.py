"""Worked solutions to hand out: Markdown that renders as a reader expects, LaTeX that compiles.

The Markdown is checked for its structure (CommonMark): one heading per problem, inline math
balanced on every line, numbered steps in order, each step's numbers and notes a nested list
indented to the item's width (so item 10 and later keep them), and the answer. The LaTeX is
checked for its structure and, where ``pdflatex`` is installed, compiled.
"""

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from typer.testing import CliRunner

from conftest import PROBLEMS
from phongcalc.cli import app

runner = CliRunner()
ONE_POINT = [p for p in PROBLEMS if p.stem[0] in "qh" and "sweep" not in p.stem]


def solve(path, fmt, precision="exact"):
    result = runner.invoke(app, ["solve", str(path), "--format", fmt, "--precision", precision])
    assert result.exit_code == 0, result.output
    return result.output


def unescaped_dollars(line: str) -> int:
    return len(re.findall(r"(?<!\\)\$", line))


@pytest.mark.parametrize("path", ONE_POINT, ids=lambda p: p.stem)
def test_markdown_structure(path):
    md = solve(path, "markdown")
    lines = md.splitlines()
    assert lines[0].startswith("## ") and sum(line.startswith("#") for line in lines) == 1
    assert all(unescaped_dollars(line) % 2 == 0 for line in lines), "unbalanced $ … $"
    assert "$$" not in md
    numbers, width = [], 0
    for line in lines:
        m = re.match(r"(\d+)\. ", line)
        if m:
            numbers.append(int(m.group(1)))
            width = len(m.group(0))
            continue
        if numbers and line and not line.startswith("**Answer."):
            # Inside the list: a nested item at the item's content width, never a lazy line.
            assert line.startswith(" " * width + "- "), repr(line)
            assert not line.startswith(" " * (width + 1))
    assert numbers == list(range(1, len(numbers) + 1)) and len(numbers) >= 3
    assert re.search(r"^\*\*Answer\.\*\* I [=≈] .+, shown as `#[0-9a-f]{6}`\.$", md, re.M)
    # Each computed step shows its numbers inside its math: formula = numbers = value.
    assert re.search(r"^\d+\. \*\*Normalize the surface normal\.\*\* \$.+ = .+ / .+ = ", md, re.M)


def test_markdown_keeps_notes_under_items_from_10_on():
    md = solve("problems/hw-two-lights.toml", "markdown")
    assert "\n10. **Specular term (light 1).** $" in md
    assert r"\left[ 2, 2, 2 \right] \odot \left[ 0.5, 0.5, 0.5 \right]" in md
    assert "\n    - *" in md  # a note nested under an item numbered 10 or more


@pytest.mark.parametrize("path", ONE_POINT, ids=lambda p: p.stem)
def test_latex_structure(path):
    tex = solve(path, "latex")
    assert tex.isascii(), "a character inputenc may not know"
    assert tex.count(r"\begin{enumerate}") == tex.count(r"\end{enumerate}") == 1
    assert tex.count("{") - tex.count(r"\{") == tex.count("}") - tex.count(r"\}")
    for line in tex.splitlines():
        assert unescaped_dollars(line) % 2 == 0, line
    assert r"\begin{align*}" in tex and r"\textbf{Answer.}" in tex
    assert r"$\sqrt{}$" not in tex  # an empty root sign before its number


def test_latex_prints_angle_brackets_as_themselves():
    """OT1 text fonts print a bare < as ¡: the reading of point P has <-2, 0, -2>."""
    tex = solve("problems/q08-point-p.toml", "latex")
    assert r"\textless{}-2, 0, -2\textgreater{}" in tex


def pdflatex() -> str | None:
    """pdflatex, or None (a skip) unless PHONGCALC_REQUIRE_LATEX says it must be there (CI)."""
    found = shutil.which("pdflatex")
    if found is None and os.environ.get("PHONGCALC_REQUIRE_LATEX"):
        pytest.fail("PHONGCALC_REQUIRE_LATEX is set but pdflatex is not installed")
    return found


def compile_latex(tex: Path) -> str:
    proc = subprocess.run(
        [pdflatex(), "-interaction=nonstopmode", "-halt-on-error", tex.name],
        cwd=tex.parent, capture_output=True, text=True, timeout=120, check=False,
    )
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert tex.with_suffix(".pdf").stat().st_size > 0
    return proc.stdout


def test_every_problem_compiles_as_one_handout(tmp_path):
    """Every problem file, points, sweeps and spheres with their figures, in one document."""
    if pdflatex() is None:
        pytest.skip("no pdflatex installed")
    tex = tmp_path / "all.tex"
    result = runner.invoke(app, ["solve", *map(str, PROBLEMS), "-f", "latex", "--out", str(tex)])
    assert result.exit_code == 0, result.output
    log = compile_latex(tex)
    assert "Overfull" not in log
    figures = sorted(tmp_path.glob("all-*.png"))
    pictures = [p for p in PROBLEMS if p.stem.startswith("s") or "sweep" in p.stem]
    assert len(figures) == len(pictures)
    for figure in figures:  # PNGs that a reader reads back
        assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"includegraphics[width=0.8\\linewidth]{{{figure.name}}}" in tex.read_text()


@pytest.mark.parametrize(
    "name", ["q09-grey-world-sweep", "s03-sphere-darkest", "s08-sphere-shadow"]
)
def test_sweep_and_sphere_handouts_are_complete(tmp_path, name):
    """Reading, scene, plan, figure and the full derivation at each key point."""
    out = tmp_path / f"{name}.md"
    args = ["solve", f"problems/{name}.toml", "-f", "markdown", "-o", str(out)]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    md = out.read_text(encoding="utf-8")
    for part in ("> **Reading.**", "**Scene.**", "**Plan.**", "![", f"]({name}-1.png)"):
        assert part in md, part
    assert (tmp_path / f"{name}-1.png").exists()
    sections = re.findall(r"^### At (.+)$", md, re.M)
    if "sweep" in name:
        assert [s.split(" (")[0] for s in sections] == ["the diffuse peak", "the mirror point"]
    else:
        assert [s.split(" (")[0] for s in sections] == ["the darkest pixel", "the brightest pixel"]
    # Each key point's derivation ends in its answer, with the steps numbered from 1.
    assert md.count("**Answer.** I ") == len(sections)
    assert md.count("1. **Normalize the surface normal.**") == len(sections)


def test_sweep_handout_derives_the_lecture_mirror_point_exactly():
    """Q9 at the mirror point x = 0: I = 0.8 + 0.35√2 (the file's reading), exact in the handout."""
    md = solve("problems/q09-grey-world-sweep.toml", "markdown")
    mirror = md.split("### At the mirror point")[1]
    assert r"\frac{7 \sqrt{2}}{20} + \frac{4}{5}" in mirror
    assert r"\approx \left[ 1.295, 1.295, 1.295 \right]" in mirror


def test_sphere_handouts_show_pixels_to_four_digits():
    """A sphere's pixel is float64 data, derived in float64: its handout shows 4 digits, as a
    sweep's does beside its exact forms (issue 22: it showed ‖N‖ ≈ 1 + 2.89218782889329e-17
    and ``= ≈`` before each rounded input). Asked for float64, every digit is shown."""
    md = solve("problems/s03-sphere-darkest.toml", "markdown")
    pixel = md.split("### At the darkest pixel")[1]
    assert r"\approx \langle 0.5572, -0.5473, 0.6245 \rangle / 1 \approx" in pixel
    assert "2.89218782889329" not in md and r"= \approx" not in md
    tex = solve("problems/s03-sphere-darkest.toml", "latex")
    assert r"&\approx \langle 0.5572, -0.5473, 0.6245 \rangle / 1" in tex
    assert r"= \approx" not in tex
    full = solve("problems/s03-sphere-darkest.toml", "markdown", "float64")
    assert "0.5572139303482587" in full  # the darkest pixel now the most central tie


def per_character_operands(tex: str) -> list[str]:
    """The rule printers/latex.operands follows, one character at a time: a level opens at
    \\left, \\langle, { and ( and closes at \\right, \\rangle, } and ); a top-level operator
    (+, -, \\odot, \\cdot, \\approx, =, spaced) starts a new operand."""
    parts, depth, start, i = [], 0, 0, 0
    ops = (" + ", " - ", r" \odot ", r" \cdot ", r" \approx ", " = ")
    while i < len(tex):
        if tex.startswith((r"\left", r"\langle"), i):
            depth += 1
        elif tex.startswith((r"\right", r"\rangle"), i):
            depth -= 1
        elif tex[i] in "{(":
            depth += 1
        elif tex[i] in "})":
            depth -= 1
        elif depth == 0 and i > start and any(tex.startswith(op, i) for op in ops):
            parts.append(tex[start:i])
            start = i + 1
        i += 1
    parts.append(tex[start:])
    return parts


def test_latex_operands_follow_the_per_character_rule():
    """Seeded random math: the operands found by one regular expression are the rule's."""
    import random

    from phongcalc.printers.escape import latex
    from phongcalc.printers.latex import latex_text, operands

    pieces = [" + ", " - ", r" \odot ", r" \cdot ", r" \approx ", " = ", r"\left(", r"\right)",
              r"\langle ", r"\rangle", "{", "}", "(", ")", "x", "0.5", r"\frac{1}{2}", " ", "+",
              r"\leftarrow", r"\sqrt{2}", " = = ", "  +  "]
    rng = random.Random(3)
    for _ in range(3000):
        tex = "".join(rng.choice(pieces) for _ in range(rng.randint(0, 30)))
        assert operands(tex) == per_character_operands(tex), tex
    for _ in range(2000):  # latex_text keeps what escape.latex would keep, and escapes the rest
        chars = "aZ09 .,;:()[]'\"!?/+-=@*#$%&_{}~^\\<>|`\t\nü√"
        text = "".join(rng.choice(chars) for _ in range(12))
        assert latex_text(text) == latex(text), text
