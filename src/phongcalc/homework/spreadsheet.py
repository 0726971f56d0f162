"""A class's answers from a spreadsheet: one row per student, in whatever dialect it was saved.

The dialect is sniffed: comma, semicolon or tab between cells (Excel's ``sep=;`` first line
names it), decimal commas where the delimiter is not a comma ("s1;1,04"), UTF-8 with or
without a byte-order mark, or Excel's UTF-16 "Unicode text". A header row names what each
column holds (``answer``, ``r``/``g``/``b``, ``variant``, ``vertex``, a step key); else a row is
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
    dropped) or UTF-16 with its byte-order mark (Excel's "Unicode text" export).

    Nothing in one row refuses the file: a byte that is not UTF-8 is kept (as a lone surrogate,
    ``surrogateescape``) and a NUL as it is, and :func:`read_table` reports that row. Only a
    file that is UTF-16 throughout (:func:`utf16_order`) without its mark is refused as such.
    """
    from phongcalc.input.toml import read_regular_file, refuse_nul

    data = read_regular_file(path, "a CSV file")  # /dev/zero or a FIFO is one line
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        try:
            return data.decode("utf-16")
        except UnicodeDecodeError as exc:
            raise ProblemError(
                f"{path}: not UTF-8 (it starts with UTF-16's byte-order mark, but byte "
                f"{exc.start} on is not UTF-16); save the CSV as UTF-8 text."
            ) from None
    if utf16_order(data) is not None:
        refuse_nul(data, path, "the CSV")  # "UTF-16 without a byte-order mark?"
    return data.decode("utf-8-sig", errors="surrogateescape")


def utf16_order(data: bytes) -> str | None:
    """"utf-16-le" or "utf-16-be" where the bytes are plainly UTF-16 without a byte-order mark
    (text in the first 256 code points: a NUL at nearly every odd byte, or every even one, and
    almost none at the others), else None. One NUL in one student's id is that row's error.

    >>> utf16_order("id,answer\\n".encode("utf-16-le")), utf16_order(b"s1,1\\ns\\x002,1\\n")
    ('utf-16-le', None)
    """
    half = len(data) // 2
    if half < 2 or b"\x00" not in data:
        return None
    even, odd = data[0::2].count(0), data[1::2].count(0)
    if odd >= 0.6 * half and even <= 0.05 * half:
        return "utf-16-le"
    if even >= 0.6 * half and odd <= 0.05 * half:
        return "utf-16-be"
    return None


# Rows ----------------------------------------------------------------------------------------
@dataclass(slots=True)  # not frozen: 10⁵ of them are made, and frozen init is slow
class Row:
    """One student's row of an answers file."""

    line: int
    id: str
    givens: tuple[Given, ...]
    variant: str | None = None  # the variant named in the row (a "variant" column)
    vertex: str | None = None  # a Gouraud triangle's vertex its steps are for, as written



@dataclass(slots=True)  # not frozen: 10⁵ of them are made, and frozen init is slow
class Unread:
    """A row that could not be read or graded, with its line and the one-line reason."""

    line: int
    message: str
    id: str = ""
    kind: str = "unreadable"  # or "duplicate", "header"
    reason: str = ""  # the message without its file and line: the table's short cell
    counted: int | None = None  # a duplicate: the line graded for this id (None: none is)

    @property
    def short(self) -> str:
        return self.reason or self.message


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
ROW_COLUMNS = {"variant": "variant", "version": "variant", "vertex": "vertex"}  # not answers


def header_key(name: str, answer_key: str):
    """What a header cell names: (step key, light) or "variant" or a channel; None: unknown."""
    low = name.strip().lower()
    if low in ANSWER_COLUMNS:
        return (answer_key, None)
    if low in ROW_COLUMNS:
        return ROW_COLUMNS[low]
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
    duplicates: str = "last",
) -> tuple[list[Row], list[tuple[int, str]]]:
    """Rows of ``id, answer`` and the rows that could not be read, with their lines.

    The dialect is sniffed: comma, semicolon or tab between cells, and decimal commas where the
    delimiter is not a comma ("s1;1,04"). A first row is a header when its cells after the
    first are not numbers (``id,answer``, ``student,r,g,b``, ``id,N_dot_L,answer``); its
    columns name what they hold: ``answer`` (``I``, or ``I_unclamped`` with ``--unclamped``),
    ``r``/``g``/``b``, ``variant``, ``vertex``, a step key (``N_hat``, ``N_dot_L_light2``). An
    answer may be quoted ("1,1,0"), written "1 1 0", or spread over three cells, with or
    without a header. A repeated id is reported; its last row is graded (``duplicates``).

    >>> rows, errors = read_answers("a.csv", 'id,answer\\ns1,"1,1,0"\\ns2,1.04\\ns3,abc\\n')
    >>> [(r.id, r.givens[0].value) for r in rows]
    [('s1', (1.0, 1.0, 0.0)), ('s2', (1.04,))]
    >>> errors
    [(4, 'a.csv:4: "abc" is not an answer; give one number or three, as 1.04,1.04,0.')]
    """
    rows, unread = read_table(path, text, answer_key, tolerance, problem, duplicates)
    return rows, [(u.line, u.message) for u in unread]


DUPLICATES = ("last", "first", "error")  # what a repeated student id means; the first is the
# default: a resubmission counts


def read_table(
    path: str,
    text: str,
    answer_key: str = "I",
    tolerance: float | None = None,
    problem: Problem | None = None,
    duplicates: str = "last",
) -> tuple[list[Row], list[Unread]]:
    """:func:`read_answers`, with each unreadable row's id and kind (unreadable, duplicate).

    Each line of the file is one row, read on its own: a cell no spreadsheet meant (a NUL, a
    control character, a byte that is not UTF-8, a cell over 128 KiB, a quote that is not
    closed on its line) is that row's error, never the file's. ``duplicates`` says which row of
    a repeated id is graded: ``"last"`` (a resubmission replaces the earlier row), ``"first"``,
    or ``"error"`` (none of them).
    """
    if duplicates not in DUPLICATES:
        raise ProblemError(
            f'duplicates = "{duplicates}" is not a choice; choose one of {", ".join(DUPLICATES)}.'
        )
    lines = text.split("\n", 1)
    declared = re.fullmatch(r"sep=(.)", lines[0].strip()) if lines else None
    if declared:  # Excel's "sep=;" first line names the delimiter
        text = "\n" + (lines[1] if len(lines) > 1 else "")  # line 1 blank: the line numbers stay
    delimiter = declared.group(1) if declared else sniff_delimiter(text.splitlines()[:400])
    comma_decimals = delimiter != ","
    rows: list[Row] = []
    unread: list[Unread] = []
    columns = None  # [(key, light) | "variant" | ("channel", c) | None] after the id
    first = True
    parsed: dict = {}  # the cells after the id → (givens, variant): equal rows are read once
    for line, cells, bad in records(text, delimiter):
        place = f"{path}:{line}"
        if bad is not None:
            id_ = readable_id(cells)
            who = f' (id "{id_}")' if id_ else ""
            unread.append(Unread(line, f"{place}{who}: {bad}", id_, reason=bad))
            continue
        cells = [c.strip() for c in cells]
        if not any(cells) or cells[0].startswith("#"):
            continue
        id_ = cells[0]
        if not first and id_:
            hit = parsed.get(tuple(cells[1:]))
            if hit is not None:
                rows.append(Row(line, id_, hit[0], *hit[1]))
                continue
        answer_cells = tuple(cells[1:])
        if comma_decimals:
            cells = [decimal_points(c) for c in cells]
        if first:
            first = False
            header = header_columns(cells, answer_key, problem, path, line, unread)
            if header is not None:
                columns = header
                continue
        try:
            if not id_:
                raise ProblemError(f"{place}: the student id is empty; give an id first.")
            pairs, variant = row_pairs(cells[1:], columns, answer_key, place)
            if not pairs:
                raise ProblemError(f"{place}: no answer; give one after the id.")
            givens = tuple(cached_given(k, c, tolerance, light, place) for k, light, c in pairs)
        except ProblemError as exc:
            message = str(exc)
            unread.append(Unread(line, message, id_, reason=message.removeprefix(f"{place}: ")))
            continue
        parsed[answer_cells] = (givens, variant)
        rows.append(Row(line, id_, givens, *variant))
    rows, repeated = one_row_per_id(path, rows, duplicates)
    return rows, sorted(unread + repeated, key=lambda u: u.line)


def header_columns(cells, answer_key, problem, path, line, unread) -> list | None:
    """The columns a first row names, or None where it is a student's row (its cells after the
    first are numbers, or nothing in it names a column)."""
    place = f"{path}:{line}"
    rest = [c for c in cells[1:] if c]
    named = cells[0].lower() in ID_COLUMNS or any(
        header_key(c, answer_key) is not None for c in rest
    )
    if not ((rest and named and not any(is_answer(c) for c in rest)) or (
        len(cells) == 1 and cells[0].lower() in ID_COLUMNS
    )):
        return None
    columns = []
    for name in cells[1:]:
        key = header_key(name, answer_key)
        if key is None:
            unread.append(
                Unread(
                    line,
                    f'{place}: unknown column "{name}"; expected "answer", "variant", "vertex", '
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
    return columns


def one_row_per_id(path: str, rows: list[Row], duplicates: str):
    """The rows graded, one per student id, and a short report of each repeated id's other
    rows (kind "duplicate"): the last row counts, or the first, or (``"error"``) none."""
    from collections import Counter

    twice = {i for i, n in Counter(row.id for row in rows).items() if n > 1}
    if not twice:
        return rows, []
    repeated: dict[str, list[int]] = {}
    for row in rows:
        if row.id in twice:
            repeated.setdefault(row.id, []).append(row.line)
    counted = {
        i: None if duplicates == "error" else ls[-1] if duplicates == "last" else ls[0]
        for i, ls in repeated.items()
    }
    kept, out = [], []
    for row in rows:
        if row.id not in repeated or counted[row.id] == row.line:
            kept.append(row)
            continue
        keep, n = counted[row.id], len(repeated[row.id])
        a, b = repeated[row.id][0], repeated[row.id][-1]
        rows_of = f"on lines {a} and {b}" if n == 2 else f"on {n} rows (lines {a}, …, {b})"
        why = (
            f"{rows_of}: none is graded (duplicates = error)" if keep is None
            else f"{rows_of}: line {keep} counts (duplicates = {duplicates})"
        )
        reason = f'the id "{row.id}" is {why}.'
        out.append(Unread(row.line, f"{path}:{row.line}: {reason}", row.id, "duplicate", reason,
                          keep))
    return kept, out


QUOTE_RUNS_ON = "a quote opened on this line is not closed on it; close it, or remove it."
BAD_CHARACTER = re.compile("[\x00-\x08\x0b-\x0c\x0e-\x1f\x7f-\x9f\u061c\u200e\u200f"
                           "\u202a-\u202e\u2066-\u2069\u2028\u2029\ud800-\udfff]")
CELL_LIMIT = 128 * 1024  # the csv module's own field limit: 131,072 characters


def records(text: str, delimiter: str):
    """(line, cells, problem) for each line of ``text``, each read by :mod:`csv` on its own:
    ``problem`` is None, or why the row cannot be read (then ``cells`` is what could be read).

    A quoted cell never runs on to the next line (no answer holds a line break): the line that
    opens it is that row's error and the lines after it are read as rows of their own, except a
    line that closes that quote (its quotes are odd), which is the same cell's tail. A file
    with none of these is read in one pass; from the first, line by line (:func:`careful`).
    """
    import csv
    import io

    if text and not text.endswith("\n"):
        text += "\n"  # a quote left open on the last line runs into its line end: seen below
    marked = bad_lines(text)
    reader = csv.reader(io.StringIO(text), delimiter=delimiter)
    line = 0
    while True:
        try:
            cells = next(reader)
        except StopIteration:
            return
        except csv.Error:
            break
        if reader.line_num != line + 1 or (cells and "\n" in cells[-1]):
            break  # a quote ran on (or the file ended inside one)
        line += 1
        yield line, cells, cell_problem(cells) if marked and line in marked else None
    yield from careful(text.split("\n")[line:], line, delimiter)


def bad_lines(text: str) -> set[int]:
    """The lines (from 1) holding a character no spreadsheet meant (NUL, a control, a byte
    that is not UTF-8), found in one scan of the text."""
    out, at, line = set(), 0, 1
    for m in BAD_CHARACTER.finditer(text):
        line += text.count("\n", at, m.start())
        at = m.start()
        out.add(line)
    return out


def careful(lines: list[str], before: int, delimiter: str):
    """:func:`records` of ``lines`` (the file's from line ``before`` + 1), each line read
    alone: a quote that runs on is that line's error; the rest are read again."""
    import csv
    from collections import deque

    pending = deque((before + k, x + "\n") for k, x in enumerate(lines, start=1) if
                    k < len(lines) or x)
    taken: list = []
    tail: dict[int, int] = {}  # a line that may close a quote opened earlier → that line

    def source():
        while pending:
            item = pending.popleft()
            taken.append(item)
            yield item[1]

    reader = csv.reader(source(), delimiter=delimiter)
    while pending:
        taken.clear()
        try:
            cells, problem = next(reader), None
        except StopIteration:
            return
        except csv.Error as exc:
            cells, problem = None, csv_problem(str(exc))
        line, raw = taken[0]
        if cells is None:  # the id, for naming the row, where it is plain text before the cell
            start = raw[:256]
            cells = [start.split(delimiter, 1)[0]] if delimiter in start else []
        if len(taken) > 1:  # a quote ran on: this line alone is the bad row
            pending.extendleft(reversed(taken[1:]))
            tail[taken[-1][0]] = line
            reader = csv.reader(source(), delimiter=delimiter)
            cells = next(csv.reader([raw.rstrip("\r\n") + '"'], delimiter=delimiter), [])
            problem = problem or QUOTE_RUNS_ON
        elif any("\n" in c for c in cells):  # the file ended inside the quote
            cells, problem = [c.rstrip("\r\n") for c in cells], QUOTE_RUNS_ON
        elif line in tail and raw.count('"') % 2:
            problem = (f"continues the quoted cell opened on line {tail[line]}; keep each "
                       "student's row on one line.")
        if problem is None:
            problem = cell_problem(cells)
        yield line, cells, problem


def csv_problem(message: str) -> str:
    """The csv module's refusal of a line, in the words of the fix."""
    if "field larger" in message:
        return (f"a cell holds more than {CELL_LIMIT // 1024} KiB; an answer is one number or "
                "three.")
    if "new-line" in message:
        return ("a cell holds a carriage return (a line break inside a cell); keep each "
                "student's row on one line.")
    return f"cannot be read as CSV ({message}); retype the row."


def cell_problem(cells: list[str]) -> str | None:
    """Why a row's cells are not text a spreadsheet meant (a NUL, a control character, a byte
    that is not UTF-8), naming the cell; None where every cell is plain text."""
    from phongcalc.printers.escape import shown_as

    for k, c in enumerate(cells, start=1):
        m = BAD_CHARACTER.search(c)
        if m is None:
            continue
        ch = m.group(0)
        what = "the id" if k == 1 else f"cell {k}"
        if "\udc80" <= ch <= "\udcff":
            byte = shown_as(chr(ord(ch) - 0xDC00))
            return (f"{what} holds the byte {byte}, which is not UTF-8; save the CSV as UTF-8 "
                    "text (or retype the cell).")
        if ch == "\x00":
            return f"{what} holds a NUL byte (\\x00); retype the cell."
        return f"{what} holds the control character {shown_as(ch)}; retype the cell."
    return None


def readable_id(cells: list[str]) -> str:
    """The row's id where it is plain text (for naming the row), else ""."""
    if not cells:
        return ""
    id_ = cells[0].strip()
    return "" if BAD_CHARACTER.search(id_) or len(id_) > 200 else id_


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
    if column in ROW_COLUMNS.values():
        return f"the {column}"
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
    """[(key, light, text)] and the row's (variant, vertex), by the header's columns or
    without one."""
    if columns is None:
        if len(cells) in (1, 3):
            return [(answer_key, None, " ".join(cells))], (None, None)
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
    pairs, named, channels, at = [], {}, {}, 0
    for column, span in zip(columns, spans, strict=True):
        text = " ".join(cells[at:at + span])
        at += span
        if column is None or not text:
            continue
        if column in ROW_COLUMNS.values():
            named[column] = text
        elif column[0] == "channel":
            channels[column[1]] = text
        else:
            pairs.append((column[0], column[1], text))
    if channels:
        if len(channels) != 3:
            raise ProblemError(f"{place}: give all of r, g and b, or one answer column.")
        pairs.append((answer_key, None, " ".join(channels[c] for c in range(3))))
    return pairs, (named.get("variant"), named.get("vertex"))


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
