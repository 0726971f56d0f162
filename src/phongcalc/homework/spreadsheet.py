"""A class's answers from a spreadsheet: one row per student, in whatever dialect it was saved.

The dialect is sniffed: comma, semicolon or tab between cells (Excel's ``sep=;`` first line
names it), decimal commas where the delimiter is not a comma ("s1;1,04"), UTF-8 with or
without a byte-order mark, or Excel's UTF-16 "Unicode text". A header row names what each
column holds (``answer``, ``r``/``g``/``b``, ``variant`` or any step key); without one a row is
``id, answer``. Every row that cannot be read is kept with its line and a one-line reason.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from phongcalc.errors import ProblemError
from phongcalc.homework.answers import (
    KINDS,
    LIGHT_KEYS,
    NUMBER,
    SYMBOLS,
    Given,
    given,
    model_step_error,
    parse_numbers,
)
from phongcalc.problem import Problem


def read_answers_file(path) -> str:
    """The text of a class's CSV: a regular file of at most the loader's size, UTF-8 (a BOM is
    dropped) or UTF-16 with its byte-order mark (Excel's "Unicode text" export)."""
    from phongcalc.input.toml import read_regular_file, refuse_nul

    data = read_regular_file(path, "a CSV file")  # /dev/zero or a FIFO is one line
    utf16 = data.startswith((b"\xff\xfe", b"\xfe\xff"))
    if not utf16:
        refuse_nul(data, path, "the CSV")
    try:
        return data.decode("utf-16" if utf16 else "utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ProblemError(
            f"{path}: not UTF-8 (byte {exc.start}); save the CSV as UTF-8 text."
        ) from None


# Rows ----------------------------------------------------------------------------------------
@dataclass(slots=True)  # not frozen: 10⁵ of them are made, and frozen init is slow
class Row:
    """One student's row of an answers file."""

    line: int
    id: str
    givens: tuple[Given, ...]
    variant: str | None = None  # the variant named in the row (a "variant" column)



@dataclass(slots=True)  # not frozen: 10⁵ of them are made, and frozen init is slow
class Unread:
    """A row that could not be read or graded, with its line and the one-line reason."""

    line: int
    message: str
    id: str = ""
    kind: str = "unreadable"  # or "duplicate"


DELIMITERS = ("\t", ";", ",")


def unquoted(line: str) -> str:
    """The line without its quoted parts (a delimiter inside quotes does not count)."""
    return re.sub(r'"[^"]*"', "", line)


def sniff_delimiter(lines: list[str]) -> str:
    """Comma, semicolon or tab: what the first line uses alone, else what most lines use.

    >>> sniff_delimiter(["id;answer", "s1;1,04"]), sniff_delimiter(["s1;1,04", "s2;0,9"])
    (';', ';')
    >>> sniff_delimiter(["id,answer", "hal,0.5;0.5;0"]), sniff_delimiter(["a\\t1,0"])
    (',', '\\t')
    """
    data = [unquoted(x) for x in lines[:400] if x.strip() and not x.lstrip().startswith("#")]
    data = data[:200]
    if not data:
        return ","
    first = [d for d in DELIMITERS if d in data[0]]
    if len(first) == 1:
        return first[0]
    for d in DELIMITERS[:2]:
        if sum(d in x for x in data) * 2 >= len(data):
            return d
    return ","


DECIMAL_COMMA = re.compile(r"[+-]?\d*,\d+([eE][+-]?\d+)?")


def decimal_points(cell: str) -> str:
    """A cell written with decimal commas ("1,04", "0,7 0 0,7") with decimal points; a cell
    whose commas separate numbers ("1,1,0") is left as it is."""
    tokens = cell.split()
    if tokens and all(DECIMAL_COMMA.fullmatch(t) or NUMBER.fullmatch(t) for t in tokens):
        return " ".join(t.replace(",", ".") for t in tokens)
    return cell


def is_answer(cell: str) -> bool:
    """The cell holds one number or three (so a row with it is not a header)."""
    try:
        parse_numbers(cell, "")
    except ProblemError:
        return False
    return True


ID_COLUMNS = ("id", "student", "student_id", "name", "student id", "login", "matrikel")
COLOUR_COLUMNS = {"r": 0, "red": 0, "g": 1, "green": 1, "b": 2, "blue": 2}
ANSWER_COLUMNS = ("answer", "final", "result", "colour", "color", "i")
VARIANT_COLUMNS = ("variant", "version")


def header_key(name: str, answer_key: str):
    """What a header cell names: (step key, light) or "variant" or a channel; None: unknown."""
    low = name.strip().lower()
    if low in ANSWER_COLUMNS:
        return (answer_key, None)
    if low in VARIANT_COLUMNS:
        return "variant"
    if low in COLOUR_COLUMNS:
        return ("channel", COLOUR_COLUMNS[low])
    m = re.fullmatch(r"(\w+?)_light(\d+)", name.strip())
    base, light = (m.group(1), int(m.group(2)) - 1) if m else (name.strip(), None)
    for key in KINDS:
        if key.lower() == base.lower():
            return (key, light)
    return None


def read_answers(
    path: str,
    text: str,
    answer_key: str = "I",
    tolerance: float | None = None,
    problem: Problem | None = None,
) -> tuple[list[Row], list[tuple[int, str]]]:
    """Rows of ``id, answer`` and the rows that could not be read, with their lines.

    The dialect is sniffed: comma, semicolon or tab between cells, and decimal commas where the
    delimiter is not a comma ("s1;1,04"). A first row is a header when its cells after the
    first are not numbers (``id,answer``, ``student,r,g,b``, ``id,N_dot_L,answer``); its
    columns name what they hold: ``answer`` (``I``, or ``I_unclamped`` with ``--unclamped``),
    ``r``/``g``/``b``, ``variant``, or any step key (``N_hat``, ``N_dot_L_light2``, ...). An
    answer may be quoted ("1,1,0"), written "1 1 0", or spread over three cells, with or
    without a header. Duplicate ids are reported (the first row is graded).

    >>> rows, errors = read_answers("a.csv", 'id,answer\\ns1,"1,1,0"\\ns2,1.04\\ns3,abc\\n')
    >>> [(r.id, r.givens[0].value) for r in rows]
    [('s1', (1.0, 1.0, 0.0)), ('s2', (1.04,))]
    >>> errors
    [(4, 'a.csv:4: "abc" is not an answer; give one number or three, as 1.04,1.04,0.')]
    """
    rows, unread = read_table(path, text, answer_key, tolerance, problem)
    return rows, [(u.line, u.message) for u in unread]


def read_table(
    path: str,
    text: str,
    answer_key: str = "I",
    tolerance: float | None = None,
    problem: Problem | None = None,
) -> tuple[list[Row], list[Unread]]:
    """:func:`read_answers`, with each unreadable row's id and kind (unreadable, duplicate)."""
    import csv
    import io

    lines = text.splitlines()
    declared = re.fullmatch(r"sep=(.)", lines[0].strip()) if lines else None
    if declared:  # Excel's "sep=;" first line names the delimiter
        text = "\n" + "\n".join(lines[1:])  # line 1 blank: the line numbers stay
        lines = ["", *lines[1:]]
    delimiter = declared.group(1) if declared else sniff_delimiter(lines)
    comma_decimals = delimiter != ","
    rows: list[Row] = []
    unread: list[Unread] = []
    columns = None  # [(key, light) | "variant" | ("channel", c) | None] after the id
    seen: dict[str, int] = {}
    reader = csv.reader(io.StringIO(text), delimiter=delimiter)
    first = True
    parsed: dict = {}  # the cells after the id → (givens, variant): equal rows are read once
    for cells in reader:
        line = reader.line_num
        cells = [c.strip() for c in cells]
        if not any(cells) or cells[0].startswith("#"):
            continue
        id_ = cells[0]
        if not first and id_ and id_ not in seen:
            hit = parsed.get(tuple(cells[1:]))
            if hit is not None:
                seen[id_] = line
                rows.append(Row(line, id_, hit[0], hit[1]))
                continue
        answer_cells = tuple(cells[1:])
        if comma_decimals:
            cells = [decimal_points(c) for c in cells]
        place = f"{path}:{line}"
        if first:
            first = False
            rest = [c for c in cells[1:] if c]
            named = cells[0].lower() in ID_COLUMNS or any(
                header_key(c, answer_key) is not None for c in rest
            )
            if (rest and named and not any(is_answer(c) for c in rest)) or (
                len(cells) == 1 and cells[0].lower() in ID_COLUMNS
            ):
                columns = []
                for name in cells[1:]:
                    key = header_key(name, answer_key)
                    if key is None:
                        unread.append(
                            Unread(
                                line,
                                f'{place}: unknown column "{name}"; expected "answer", "variant", '
                                f"r, g, b or one of {', '.join(KINDS)}.",
                                kind="header",
                            )
                        )
                    elif problem is not None and isinstance(key, tuple) and key[0] in KINDS:
                        err = model_step_error(problem, key[0], f'{place}: column "{name}"')
                        if err:
                            unread.append(Unread(line, err, kind="header"))
                            key = None
                    columns.append(key)
                duplicate_columns(place, cells[1:], columns, answer_key)
                continue
        try:
            if not id_:
                raise ProblemError(f"{place}: the student id is empty; give an id first.")
            pairs, variant = row_pairs(cells[1:], columns, answer_key, place)
            if not pairs:
                raise ProblemError(f"{place}: no answer; give one after the id.")
            givens = tuple(cached_given(k, c, tolerance, light, place) for k, light, c in pairs)
        except ProblemError as exc:
            unread.append(Unread(line, str(exc), id_))
            continue
        if id_ in seen:
            unread.append(
                Unread(
                    line,
                    f'{place}: the id "{id_}" appears again (first on line {seen[id_]}); '
                    "graded once, from that line: give each student one row.",
                    id_,
                    "duplicate",
                )
            )
            continue
        seen[id_] = line
        parsed[answer_cells] = (givens, variant)
        rows.append(Row(line, id_, givens, variant))
    return rows, unread


def duplicate_columns(place: str, names: list[str], columns: list, answer_key: str) -> None:
    """Two header cells naming one value (``N_dot_L`` twice, ``answer`` and ``I``, ``N_dot_L``
    and ``N_dot_L_light1``, ``r`` and ``red``): which one is the student's? An error on the
    header line, before any row is graded."""
    seen: dict = {}
    for j, (name, column) in enumerate(zip(names, columns, strict=True), start=2):
        if column is None:
            continue
        what = column
        if isinstance(column, tuple) and column[0] in LIGHT_KEYS:
            what = (column[0], column[1] or 0)  # "N_dot_L" is light 1's
        elif isinstance(column, tuple) and column[0] in KINDS and column[1] is None:
            what = (column[0], None)
        if what in seen:
            k, first = seen[what]
            raise ProblemError(
                f'{place}: column {j} "{name}" repeats column {k} "{first}" (both '
                f"{column_what(column)}); keep one of them."
            )
        seen[what] = (j, name)
    named = list(enumerate(zip(names, columns, strict=True), start=2))
    channels = [(j, n) for j, (n, c) in named if isinstance(c, tuple) and c[0] == "channel"]
    answers = [(j, n) for j, (n, c) in named if c == (answer_key, None)]
    if channels and answers:  # r, g, b and an answer column: two final answers
        (j, a), (k, c) = answers[0], channels[0]
        raise ProblemError(
            f'{place}: column {j} "{a}" and column {k} "{c}" both hold the final answer; keep '
            "one of them: an answer column, or r, g and b."
        )


def column_what(column) -> str:
    if column == "variant":
        return "the variant"
    if column[0] == "channel":
        return f"the {'rgb'[column[1]]} channel of the answer"
    light = f" of light {column[1] + 1}" if column[1] is not None else ""
    return f"{SYMBOLS[column[0]]}{light}"


GIVEN_CACHE: dict = {}


def cached_given(key, text, tolerance, light, place) -> Given:
    """:func:`given`, read once per distinct cell (a class writes the same answers often); an
    unreadable cell is read again for its message with its own place."""
    k = (key, text, tolerance, light)
    g = GIVEN_CACHE.get(k)
    if g is None:
        g = given(key, text, tolerance, light, place=place)
        if len(GIVEN_CACHE) > 200_000:
            GIVEN_CACHE.clear()
        GIVEN_CACHE[k] = g
    return g


def row_pairs(cells: list[str], columns, answer_key: str, place: str):
    """[(key, light, text)] and the row's variant, by the header's columns or without one."""
    if columns is None:
        if len(cells) in (1, 3):
            return [(answer_key, None, " ".join(cells))], None
        raise ProblemError(
            f"{place}: {len(cells) + 1} fields; give id,answer or id,r,g,b."
        )
    wide = [
        j for j, c in enumerate(columns)
        if isinstance(c, tuple) and c[0] in KINDS and KINDS[c[0]] != "scalar"
    ]
    extra = len(cells) - len(columns)
    if extra == 0:
        spans = [1] * len(columns)
    elif extra > 0 and extra % 2 == 0 and extra // 2 <= len(wide):
        # unquoted "r,g,b" answers spread over three cells: the last such columns take three
        spans = [1] * len(columns)
        for j in wide[len(wide) - extra // 2:]:
            spans[j] = 3
    else:
        raise ProblemError(
            f"{place}: {len(cells)} values for {len(columns)} column(s); quote an answer that "
            'holds commas, as "1,1,0", or give one value per column.'
        )
    pairs, variant, channels, at = [], None, {}, 0
    for column, span in zip(columns, spans, strict=True):
        text = " ".join(cells[at:at + span])
        at += span
        if column is None or not text:
            continue
        if column == "variant":
            variant = text
        elif column[0] == "channel":
            channels[column[1]] = text
        else:
            pairs.append((column[0], column[1], text))
    if channels:
        if len(channels) != 3:
            raise ProblemError(f"{place}: give all of r, g and b, or one answer column.")
        pairs.append((answer_key, None, " ".join(channels[c] for c in range(3))))
    return pairs, variant


def read_roster(path) -> list[str]:
    """Student ids, one a line (or the first cell of a CSV row); blank lines and # skipped."""
    from phongcalc.input.toml import read_regular_file, refuse_nul

    ids = []
    raw = read_regular_file(path, "a roster (one student id a line)")  # no FIFO, no 10 GB
    text = refuse_nul(raw, path, "the roster").decode("utf-8-sig")
    for line in text.splitlines():
        cell = line.split(",")[0].split(";")[0].split("\t")[0].strip()
        if cell and not cell.startswith("#"):
            ids.append(cell)
    dup = sorted({x for x in ids if ids.count(x) > 1})
    if dup:
        raise ProblemError(f'{path}: the id "{dup[0]}" appears twice; give each student once.')
    if not ids:
        raise ProblemError(f"{path}: holds no student ids; give one id a line.")
    return ids
