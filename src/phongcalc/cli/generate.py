"""``phongcalc generate``: variants of a problem for a class, their sheets and the answer key."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from phongcalc.cli.base import app, fail, folder_named
from phongcalc.cli.check import FILE_ARGUMENT, opt
from phongcalc.errors import PhongError
from phongcalc.printers.escape import terminal

MAX_VARIANTS = 1000


@app.command()
def generate(
    file: Annotated[
        Path,
        typer.Argument(help="The problem file to vary, or a bundled one's name.", **FILE_ARGUMENT),
    ],
    count: Annotated[int | None, opt("--count", "How many variants (default 1, or one per "
                                     "student of --roster).")] = None,
    seed: Annotated[int, opt("--seed", "Random seed: the same seed gives the same files.")] = 0,
    out: Annotated[
        str, typer.Option("--out", metavar="FOLDER", help="Folder to write the variants into.")
    ] = "variants",
    roster: Annotated[
        Path | None,
        opt("--roster", "Student ids, one a line: student i gets variant (i mod count) + 1, "
            "and the answer key names them."),
    ] = None,
    pdf: Annotated[
        bool, opt("--pdf", "Also compile each question sheet to PDF (needs pdflatex).")
    ] = False,
    force: Annotated[bool, opt("--force", "Replace existing variant files of the same names.")] = (
        False
    ),
    verbose: Annotated[
        bool, opt("--verbose", "List every file written, after the summary.")
    ] = False,
) -> None:
    """Write variants of a problem for a class: problems, question sheets, solutions, one key.

    Per variant a problem file with its answer key ([expected]), a question sheet without the
    answer (Markdown and LaTeX) and the worked solution (Markdown); for the class STEM-key.csv
    and STEM-key.json, which `check STEM-key.csv --answers class.csv` grades against. The same
    seed gives the same files, byte for byte. Prints a summary (every file with --verbose); in
    a pipe, a line per 10 % on stderr once it takes half a second.

    Examples:

    \b
      phongcalc generate q08-point-p --count 30 --seed 2026 --out week3
      phongcalc generate q08-point-p --roster students.txt --out week3 --pdf
      phongcalc check week3/q08-point-p-key.csv --answers class.csv
    """
    from phongcalc.homework.generate import PER_VARIANT, file_stem, origin, write_variants
    from phongcalc.homework.spreadsheet import read_roster
    from phongcalc.input.toml import load_problem

    try:
        ids = read_roster(roster) if roster is not None else None
    except OSError as exc:
        raise fail(f"{roster}: cannot read it ({exc.strerror}); give a file of ids.") from None
    except UnicodeDecodeError:
        raise fail(f"{roster}: not UTF-8 text; save the roster as UTF-8.") from None
    except PhongError as exc:
        raise fail(exc) from None
    if count is None:
        count = len(ids) if ids else 1
    if count < 1:
        raise fail(f"--count {count} must be 1 or more; give how many variants to write.")
    if count > MAX_VARIANTS:  # each is solved exactly: 10⁵ would run for hours
        raise fail(f"--count {count} is too many; give at most {MAX_VARIANTS} variants.")
    folder_named(out)  # Path("") is the current folder: refused rather than filled
    from phongcalc.output import begin

    outputs = begin(force, reads=[file, roster])
    if pdf:
        import shutil

        if shutil.which("pdflatex") is None:
            raise fail("--pdf needs pdflatex, which is not on PATH; install it or drop --pdf.")
    try:
        problem = load_problem(file)
        written = write_variants(problem, count, seed, out, ids, outputs)
        if pdf:
            from phongcalc.homework.sheets import compile_pdf

            written += [compile_pdf(p) for p in written if p.name.endswith("-question.tex")]
    except PhongError as exc:
        raise fail(exc) from None
    except OSError as exc:
        raise fail(f"{out}: cannot write there ({exc.strerror}); choose another folder.") from None
    from phongcalc.homework.sheets import Written
    from phongcalc.printers.base import printer_for

    keys = tuple(str(p) for p in written if p.name.endswith(("-key.csv", "-key.json")))
    summary = Written(
        origin(problem), count, seed, out, file_stem(problem),
        PER_VARIANT + (("-question.pdf",) if pdf else ()), keys,
        tuple(str(p) for p in written), len(ids or ()), verbose,
    )
    sys.stdout.write(printer_for("text").doprint(summary))
    sys.stdout.write(f"Grade the class with: phongcalc check {terminal(keys[0])} --answers "
                     "class.csv\n")
