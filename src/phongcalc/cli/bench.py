"""``phongcalc bench`` and ``--precision all``: what accuracy costs in time."""

from __future__ import annotations

import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from phongcalc.cli.base import app, fail, whole_number
from phongcalc.errors import PhongError

# Each repeat and each random point is solved in every precision, exact included: beyond these
# a run takes hours (or all the memory), which is no benchmark anyone asked for.
MAX_REPEATS = 1000
MAX_RANDOM = 1000


class BenchFormat(StrEnum):
    text = "text"
    markdown = "markdown"
    json = "json"


def colour_text(c) -> str:
    return "—" if c is None else "[" + ", ".join(f"{x:.9g}" for x in c) + "]"


def show_all_precisions(problems, fmt: str) -> None:
    """One table per problem: mode, colour, worst error against exact, time of one evaluation."""
    import json

    from rich.console import Console
    from rich.table import Table
    from rich.text import Text

    from phongcalc.answers.bench import compare_modes, error_text, seconds_text
    from phongcalc.cli.base import warn
    from phongcalc.printers.escape import json_text, terminal

    for p in problems:  # the problem's own warnings (a back face, k above 1), as solve says them
        for message in p.warnings:
            warn(message)
    from phongcalc.progress import working  # a line on a terminal only

    with working("every precision, each timed"):
        results = [(p, compare_modes(p)) for p in problems]
    if fmt == "json":
        out = [
            {"file": p.path, "title": p.title, "modes": [vars(r) for r in rows],
             "warnings": list(p.warnings)}
            for p, rows in results
        ]
        sys.stdout.write(json_text(json.dumps(out, indent=2, ensure_ascii=False)) + "\n")
        return
    console = Console(highlight=False)
    for p, rows in results:
        table = Table(
            "mode",
            "I_unclamped",
            "I",
            "worst error vs exact",
            "time of one evaluation",
            title=Text(terminal(f"{p.title} ({p.path}): every precision")),  # not markup
            caption="error: worst channel of |I_unclamped − exact|; time: median of repeated "
            "shade() calls, sympy's cache cleared for exact",
        )
        for r in rows:
            if r.failure:
                table.add_row(r.mode, Text(terminal(r.failure), style="red"), "", "", "")
            else:
                table.add_row(
                    r.mode,
                    colour_text(r.I_unclamped),
                    colour_text(r.I),
                    error_text(r.error),
                    seconds_text(r.seconds),
                )
        console.print(table)
        for message in p.warnings:  # in the output too, as solve's text has them
            console.print(Text(f"Warning: {terminal(message)}", style="yellow"))


def parse_sizes(text: str) -> tuple[int, ...]:
    from phongcalc.input.sections import MAX_SIZE  # the largest image render and solve draw

    try:
        sizes = tuple(int(s) for s in text.split(","))  # "256,,1024": an empty one is no size
    except ValueError:
        sizes = (-1,)
    if any(s < 1 or s > MAX_SIZE for s in sizes):
        raise fail(f'--sizes "{text}" is not a list of image sizes; write e.g. 256,1024,2048.')
    from phongcalc.errors import PhongError
    from phongcalc.pictures.image import check_memory

    for s in sizes:  # refused up front, with the memory it would need (issue 13)
        try:
            check_memory(None, s, "solve", f"--sizes {s}")
        except PhongError as exc:
            raise fail(str(exc)) from None
    return sizes


@app.command()
def bench(
    format: Annotated[BenchFormat, typer.Option("--format", "-f", help="Output format.")] = (
        BenchFormat.text
    ),
    plot: Annotated[
        Path | None,
        typer.Option("--plot", metavar="FILE.png", help="Also draw error against time (PNG)."),
    ] = None,
    repeats: Annotated[
        int,
        typer.Option(
            "--repeats",
            metavar="COUNT",
            help=f"Timed repeats, 1 to {MAX_REPEATS}.",
            callback=whole_number("--repeats", 1, MAX_REPEATS, "a number of repeats"),
        ),
    ] = 21,
    sizes: Annotated[
        str,
        typer.Option(
            "--sizes", metavar="N,N,…", help="Image sizes for the batch throughput; 0 for none."
        ),
    ] = "256,1024,2048",
    problems: Annotated[
        Path,
        typer.Option(
            "--problems",
            metavar="FOLDER",
            help="Folder of the lecture's problem files; without ./problems, the bundled ones.",
        ),
    ] = Path("problems"),
    random_points: Annotated[
        int,
        typer.Option(
            "--random",
            metavar="COUNT",
            help=f"Seeded random points in the suite, 0 to {MAX_RANDOM}.",
            callback=whole_number("--random", 0, MAX_RANDOM, "a number of points"),
        ),
    ] = 8,
    seed: Annotated[
        int, typer.Option("--seed", metavar="SEED", help="Seed of the random points.")
    ] = 4,
    force: Annotated[
        bool, typer.Option("--force", help="Replace an existing --plot file.")
    ] = False,
) -> None:
    """Every precision on a fixed, seeded suite: error against exact, time, batch Mpx/s.

    Examples:

    \b
      phongcalc bench --sizes 0 --repeats 5        # a quick run: no image throughput
      phongcalc bench --format markdown --plot bench.png
    """
    from phongcalc.answers.bench import as_json, run_bench

    if problems == Path("problems") and not problems.exists():  # outside a checkout
        from phongcalc.input.bundled import package_folder

        problems = package_folder("problems")
    size_list = () if sizes.strip() == "0" else parse_sizes(sizes)
    if not problems.is_dir():
        raise fail(f"--problems {problems}: no such folder; give the folder of the q*.toml files.")
    if plot is not None and plot.suffix.lower() != ".png":  # said before the long run, not after
        raise fail(f'--plot "{plot}": the plot is a PNG; choose a file ending in .png.')
    if plot is not None and not plot.absolute().parent.is_dir():
        raise fail(f"{plot}: its folder does not exist; choose another path.")
    from phongcalc.output import begin

    outputs = begin(force, reads=sorted(problems.glob("*.toml")))
    try:
        if plot is not None:
            outputs.plan([plot])  # refused before the long run, not after
    except PhongError as exc:
        raise fail(str(exc)) from None
    from phongcalc.progress import working  # a line on a terminal only

    with working(f"bench: every precision on {problems}, sizes {sizes}"):
        report = run_bench(problems, repeats, size_list, random_points, seed)
    if plot is not None:
        from phongcalc.answers.bench import plot as draw

        try:
            outputs.write_with(plot, lambda tmp: draw(report, tmp))
        except PhongError as exc:
            raise fail(str(exc)) from None
    if format is BenchFormat.json:
        import json

        from phongcalc.printers.escape import json_text

        text = json.dumps(as_json(report), indent=2, ensure_ascii=False)
        sys.stdout.write(json_text(text) + "\n")
        return
    if format is BenchFormat.markdown:
        sys.stdout.write(markdown_report(report))
        return
    print_report(report)


def markdown_report(report) -> str:
    """The same tables as Markdown, for the README."""
    from phongcalc.answers.bench import error_text, seconds_text

    lines = [
        machine_text(report.machine),
        "",
        "| mode | worst error | median error | median time of one evaluation | points |",
        "|---|---|---|---|---|",
    ]
    for s in report.modes:
        note = f" ({len(s.failures)} cannot)" if s.failures else ""
        lines.append(
            f"| {s.mode} | {error_text(s.worst_error)} | {error_text(s.median_error)} | "
            f"{seconds_text(s.median_seconds)} | {s.cases}{note} |"
        )
    if report.throughput:
        lines += [
            "",
            "| batch path | image | best | median | Mpx/s (best) | × obvious | cores |",
            "|---|---|---|---|---|---|---|",
        ]
        for t in report.throughput:
            lines.append(
                f"| {t.path} | {t.size}² | {seconds_text(t.seconds)} | "
                f"{seconds_text(t.median)} | {t.mpx_per_s:.1f} | {t.times_obvious:.1f} | "
                f"{t.cores:.2f} |"
            )
    lines += [
        "",
        "| hard case (one point) | robust float64 error | obvious float64 error | robust time "
        "| obvious time |",
        "|---|---|---|---|---|",
    ]
    for s in report.stability:
        obvious = "NaN" if s.obvious_error is None else error_text(s.obvious_error)
        lines.append(
            f"| {s.case} | {error_text(s.robust_error)} | {obvious} | "
            f"{seconds_text(s.robust_seconds)} | {seconds_text(s.obvious_seconds)} |"
        )
    for s in report.modes:
        lines += [f"\n{s.mode}: {f}" for f in s.failures]
    return "\n".join(lines) + "\n"


def machine_text(m: dict) -> str:
    load = m["load_average_1min"]
    shared = f" (load {load:.2f} at start)" if load is not None else ""
    return (
        f"Machine: {m['cpu']}, {m['cpus']} CPUs{shared}, Python {m['python']}, "
        f"numpy {m['numpy']}; {m['threads']}."
    )


def print_report(report) -> None:
    from rich.console import Console
    from rich.table import Table

    from phongcalc.answers.bench import error_text, seconds_text

    console = Console(highlight=False)
    console.print(machine_text(report.machine))
    groups = {}
    for s in report.suite:
        g = s.split(":")[0]
        groups[g] = groups.get(g, 0) + 1
    console.print("suite: " + ", ".join(f"{n} {g}" for g, n in groups.items()) + " points.")
    table = Table(
        "mode",
        "worst error",
        "median error",
        "median time / evaluation",
        "points",
        title="Accuracy and time, per precision",
        caption="error: |I_unclamped − exact| (worst channel), 50-digit mpmath",
    )
    for s in report.modes:
        note = f" ({len(s.failures)} cannot)" if s.failures else ""
        table.add_row(
            s.mode,
            error_text(s.worst_error),
            error_text(s.median_error),
            seconds_text(s.median_seconds),
            f"{s.cases}{note}",
        )
    console.print(table)
    if report.throughput:
        table = Table(
            "path",
            "size",
            "best",
            "median",
            "Mpx/s (best)",
            "× obvious",
            "cores",
            title="Batch throughput: a whole sphere image",
            caption="every pixel of size² counts; 78.5 % lie on the sphere. × obvious: the "
            "faster obvious float64 layout's best time over this one's. cores: CPU time / wall.",
        )
        for t in report.throughput:
            table.add_row(
                t.path,
                f"{t.size}²",
                seconds_text(t.seconds),
                seconds_text(t.median),
                f"{t.mpx_per_s:.1f}",
                f"{t.times_obvious:.1f}",
                f"{t.cores:.2f}",
            )
        console.print(table)
    table = Table(
        "hard case",
        "robust float64 error",
        "obvious float64 error",
        "robust time",
        "obvious time",
        title="What stability costs (one point)",
    )
    for s in report.stability:
        obvious = "NaN/∞" if s.obvious_error is None else error_text(s.obvious_error)
        table.add_row(
            s.case,
            error_text(s.robust_error),
            obvious,
            seconds_text(s.robust_seconds),
            seconds_text(s.obvious_seconds),
        )
    console.print(table)
    for s in report.modes:
        for f in s.failures:
            console.print(f"{s.mode}: {f}", style="dim")
