"""The Wavefront OBJ reader: a mesh's vertices, triangles and normals, and its limits.

The reader takes ``v``, ``vn`` and ``f`` (``v``, ``v/vt``, ``v//vn``, ``v/vt/vn``; negative
indices count back from the latest vertex; polygons are split into a fan of triangles) and skips
``vt``, ``vp``, ``o``, ``g``, ``s``, ``usemtl``, ``mtllib``, ``l`` and ``p``. Where a face gives no
normals, smooth ones are computed: each vertex gets the area-weighted mean of its triangles'
normals (counter-clockwise faces point outward, as OBJ has it). Any other statement, a bad
number or an index out of range is an error naming the file and line. A file is read in numpy
(:func:`parse_obj`); :class:`Reader`, the line-by-line reader, is its reference and its fallback,
and gives the message for the first line at fault. Files of more than :data:`MAX_OBJ_BYTES` are
refused. The rasterizer that draws a mesh is :mod:`phongcalc.pictures.mesh`.

References: Wavefront OBJ format (Wavefront Technologies, Advanced Visualizer manual, appendix B1).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from phongcalc.errors import PhongError
from phongcalc.printers.numbers import count_text

# An OBJ file may be larger than a problem file: 1M triangles with normals take about 77 MB.
MAX_OBJ_BYTES = 128 << 20

SKIPPED = ("vt", "vp", "o", "g", "s", "usemtl", "mtllib", "l", "p")


@dataclass(frozen=True)
class Mesh:
    """Triangles over shared vertices, with a normal at each corner.

    ``vertices`` (n, 3); ``triangles`` (m, 3) indices into vertices; ``normals`` (k, 3) and
    ``corner_normals`` (m, 3) indices into normals.
    """

    vertices: np.ndarray
    triangles: np.ndarray
    normals: np.ndarray
    corner_normals: np.ndarray


class ObjError(PhongError):
    """An OBJ file phongcalc cannot read; the message names the file and line."""


def resolve(token: str, count: int, where: str, what: str) -> int:
    """A 1-based (or negative, relative) OBJ index as a 0-based one, checked against count."""
    try:
        i = int(token)
    except ValueError:
        raise ObjError(
            f'{where}: {what} index "{token}" is not a whole number; fix the face.'
        ) from None
    if i == 0:
        raise ObjError(f"{where}: {what} index 0; OBJ indices start at 1 (or -1 for the last).")
    k = i - 1 if i > 0 else count + i
    if not 0 <= k < count:
        raise ObjError(
            f"{where}: {what} index {i} is out of range ({count} defined so far); fix the face."
        )
    return k


def texture_index(token: str, where: str) -> None:
    """A face's texture (vt) index: phongcalc draws no textures, but "1/x" is no face."""
    try:
        i = int(token)
    except ValueError:
        i = None
    if i is None or i == 0:
        raise ObjError(
            f'{where}: texture index "{token}" is not a whole number other than 0; fix the '
            "face (v, v/vt, v//vn or v/vt/vn)."
        )


def numbers(parts: list[str], where: str, what: str) -> list[float]:
    if len(parts) not in (3, 4):
        raise ObjError(f'{where}: "{what}" needs 3 numbers, got {len(parts)}; give x y z.')
    try:
        values = [float(p) for p in parts[:3]]
    except ValueError:
        raise ObjError(f'{where}: "{what}" has a value that is not a number; give x y z.') from None
    if not all(np.isfinite(values)):
        raise ObjError(f'{where}: "{what}" has a value that is not finite; give x y z.')
    return values


STATEMENT = {"v": 0, "vn": 1, "f": 2, **dict.fromkeys(SKIPPED, 3)}  # else −1: unknown


class Reader:
    """The line-by-line OBJ reader: every statement in order, with the counts defined so far.

    :func:`parse_obj` reads a whole file in numpy and calls :meth:`line` only for the first line
    it finds fault with (so the message is this reader's), or :func:`parse_obj_by_line` runs it
    over every line where the fast reader does not apply.
    """

    def __init__(self, origin: str, vertices: int = 0, normals: int = 0):
        self.origin = origin
        self.vertices: list[list[float]] = []
        self.normals: list[list[float]] = []
        self.triangles: list[tuple[int, int, int]] = []
        self.corners: list[tuple[int, int, int]] = []  # normal index per corner, −1 = compute
        self.vertex_count, self.normal_count = vertices, normals

    def line(self, number: int, line: str) -> None:
        line = line.split("#", 1)[0].strip()
        if not line:
            return
        head, *parts = line.split()
        where = f"{self.origin}:{number}"
        if head == "v":
            self.vertices.append(numbers(parts, where, "v"))
            self.vertex_count += 1
        elif head == "vn":
            self.normals.append(numbers(parts, where, "vn")[:3])
            self.normal_count += 1
        elif head == "f":
            if len(parts) < 3:
                raise ObjError(f'{where}: "f" needs at least 3 vertices, got {len(parts)}.')
            ids, ns = [], []
            for token in parts:
                fields = token.split("/")
                if len(fields) > 3 or fields[0] == "":
                    raise ObjError(
                        f'{where}: face vertex "{token}" is not v, v/vt, v//vn or v/vt/vn.'
                    )
                ids.append(resolve(fields[0], self.vertex_count, where, "vertex"))
                if len(fields) >= 2 and fields[1] != "":  # a texture index: unused, but whole
                    texture_index(fields[1], where)
                has_normal = len(fields) == 3 and fields[2] != ""
                ns.append(
                    resolve(fields[2], self.normal_count, where, "normal") if has_normal else -1
                )
            # A polygon becomes a fan of triangles around its first vertex.
            for k in range(1, len(ids) - 1):
                self.triangles.append((ids[0], ids[k], ids[k + 1]))
                self.corners.append((ns[0], ns[k], ns[k + 1]))
        elif head not in SKIPPED:
            raise ObjError(
                f'{where}: unknown statement "{head}"; phongcalc reads v, vn and f '
                f"(and skips {', '.join(SKIPPED)})."
            )


def parse_obj_by_line(text: str, origin: str = "<obj>") -> Mesh:
    """:func:`parse_obj` as a Python loop over the lines: the reference the fast reader is
    tested against (bit for bit), and its fallback."""
    reader = Reader(origin)
    for number, line in enumerate(text.splitlines(), start=1):
        reader.line(number, line)
    if not reader.triangles:
        raise ObjError(f"{origin}: no faces; an OBJ mesh needs f lines.")
    return finished(
        np.array(reader.vertices, dtype=np.float64).reshape(-1, 3),
        np.array(reader.triangles, dtype=np.int64),
        np.array(reader.corners, dtype=np.int64),
        np.array(reader.normals, dtype=np.float64).reshape(-1, 3),
        origin,
    )


def finished(V, T, C, Ns, origin: str) -> Mesh:
    """The mesh, with smooth normals where a face gives none; a zero normal is an error."""
    if np.any(C < 0):
        smooth = smooth_normals(V, T, origin)
        C = np.where(C < 0, len(Ns) + T, C)
        Ns = np.concatenate([Ns, smooth])
    if np.any(np.all(Ns[C] == 0, axis=-1)):
        raise ObjError(f"{origin}: a face uses a zero normal (vn 0 0 0); give nonzero normals.")
    return Mesh(V, T, Ns, C)


class FaultyLineError(Exception):
    """The fast reader found a line it does not take (``index`` into the file's lines)."""

    def __init__(self, index: int):
        self.index = index


# Characters that end a line for str.splitlines besides \n and \r; a text with any of them is
# read line by line (the fast reader counts lines by \n alone).
LINE_BREAKS = "\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029"


def spans(length: int, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """A mask of ``length`` that is True inside each [start, end)."""
    d = np.zeros(length + 1, dtype=np.int8)
    d[starts] = 1  # the spans are disjoint and not empty: no start is another's end
    d[ends] -= 1
    return np.cumsum(d[:-1], dtype=np.int8) > 0


NO_FAULT = 1 << 62


def first_at(mask: np.ndarray, line_of: np.ndarray) -> int:
    """The line of the first True of ``mask`` (NO_FAULT if none)."""
    k = np.flatnonzero(mask)
    return int(line_of[k[0]]) if k.size else NO_FAULT


def fault_at(index: int) -> None:
    if index != NO_FAULT:
        raise FaultyLineError(index)


def converted(data: bytes, convert, count: int, line_of: np.ndarray, dtype):
    """``convert`` (float or int) of each whitespace-separated word of ``data``, which holds
    ``count`` words of the lines ``line_of``; a word it does not take is a fault at its line."""
    words = data.split()
    if len(words) != count:  # a field went missing or split: let the reader look
        raise FaultyLineError(int(line_of[0]) if count else 0)
    try:
        return np.array(list(map(convert, words)), dtype=dtype)
    except (ValueError, OverflowError):
        for k, word in enumerate(words):  # which word: the error path only
            try:
                if abs(convert(word)) >= 2.0**62 and convert is int:
                    raise ValueError
            except ValueError:
                raise FaultyLineError(int(line_of[k])) from None
        raise


def whole_numbers(a: np.ndarray, S: np.ndarray, E: np.ndarray) -> np.ndarray | None:
    """The integers written in the bytes ``a[S:E]`` (an optional sign, then 1 to 17 decimal
    digits); None if any field is otherwise (then ``int`` reads them)."""
    if S.size == 0:
        return np.zeros(0, dtype=np.int64)
    negative = a[S] == 45
    S = S + (negative | (a[S] == 43))  # past the sign
    L = E - S
    if L.min() < 1 or L.max() > 17:
        return None
    # Horner's rule, one digit position of every field at a time.
    value = np.zeros(S.size, dtype=np.int64)
    for j in range(int(L.max())):
        live = j < L
        digit = a[np.where(live, S + j, 0)].astype(np.int64) - 48
        if np.any(live & ((digit < 0) | (digit > 9))):
            return None
        value = np.where(live, value * 10 + digit, value)
    return np.where(negative, -value, value)


def resolved(i: np.ndarray, count: np.ndarray, line_of: np.ndarray):
    """0-based indices of OBJ indices ``i`` (1-based, or negative: back from ``count``, the
    number defined before the corner's line), and the line of the first bad one (or None)."""
    k = np.where(i > 0, i - 1, count + i)
    return k, first_at((i == 0) | (k < 0) | (k >= count), line_of)


def parse_obj_bytes(text: str):
    """``(V, T, C, Ns)`` of OBJ text read in numpy, None where only the line-by-line reader
    applies; a FaultyLineError names the first line it does not take.

    Each check of :func:`obj_arrays` names the first line it faults; the lines before it are
    read again until none faults, so the line named is the file's first at fault.
    """
    if any(c in text for c in LINE_BREAKS):
        return None
    b = text.encode("utf-8", "surrogatepass").replace(b"\r\n", b"\n").replace(b"\r", b"\n")
    fault = None
    while True:
        try:
            arrays = obj_arrays(b)
        except FaultyLineError as earlier:
            fault = earlier
            newline = np.flatnonzero(np.frombuffer(b, dtype=np.uint8) == 10)
            b = b[: newline[fault.index - 1] + 1] if fault.index > 0 else b""
            continue
        if fault is not None:
            raise fault
        return arrays


def obj_arrays(b: bytes):
    """``(V, T, C, Ns)`` of OBJ bytes (\\n line breaks) read in numpy; a FaultyLineError at the
    first line that one of the checks faults.

    The bytes are classed once: token characters outside comments, each token's line and
    rank in its line, each line's statement from its first token. Then every coordinate of
    the file is one ``float`` over one buffer (the ``v`` tokens with the rest blanked), every
    index one ``int``, and the checks are array comparisons.
    """
    a = np.frombuffer(b, dtype=np.uint8)
    n = a.size
    newline = np.flatnonzero(a == 10)  # a byte's line: the newlines before it
    word = (a != 32) & (a != 9) & (a != 10) & (a != 0x1F)  # str.split's ASCII whitespace
    hashes = np.flatnonzero(a == 35)
    if hashes.size:  # a comment runs from the first # of a line to its end
        h_of = np.searchsorted(newline, hashes)
        first = hashes[np.r_[True, h_of[1:] != h_of[:-1]]]
        ends = np.r_[newline, n][np.searchsorted(newline, first)]
        word &= ~spans(n, first, ends)
    edge = np.diff(np.r_[0, word.view(np.int8), 0])
    # Each token's [S, E), as int32 (a file is at most MAX_OBJ_BYTES): half the memory.
    S = np.flatnonzero(edge == 1).astype(np.int32)
    E = np.flatnonzero(edge == -1).astype(np.int32)
    del edge
    slash = np.flatnonzero((a == 47) & word).astype(np.int32)
    high = np.flatnonzero((a >= 128) & word)
    del word
    if S.size == 0:
        return np.zeros((0, 3)), np.zeros((0, 3), np.int64), np.zeros((0, 3), np.int64), \
            np.zeros((0, 3))
    t_line = np.searchsorted(newline, S).astype(np.int32)
    heads = np.flatnonzero(np.r_[True, t_line[1:] != t_line[:-1]]).astype(np.int32)
    count = np.diff(np.r_[heads, S.size])  # tokens per (nonblank) line, the head included
    rank = np.arange(S.size, dtype=np.int32) - np.repeat(heads, count)
    h_line = t_line[heads]
    # The statement of each line, from its head's first 8 bytes (longer: unknown).
    length = E[heads] - S[heads]
    key = np.zeros(heads.size, dtype=np.uint64)
    for k in range(8):
        byte = a[np.minimum(S[heads] + k, n - 1)].astype(np.uint64)
        key |= np.where(length > k, byte, 0) << np.uint64(8 * k)
    key[length > 8] = 0
    kind = np.full(heads.size, 3, dtype=np.int8)
    common = {0: 0x76, 1: 0x6E76, 2: 0x66}  # v, vn, f (little-endian bytes)
    rest = np.ones(heads.size, dtype=bool)
    for k, code in common.items():
        this = key == code
        kind[this] = k
        rest &= ~this
    keys, which = np.unique(key[rest], return_inverse=True)  # the few other statements
    kinds = np.array(
        [STATEMENT.get(int(c).to_bytes(8, "little").rstrip(b"\0").decode("latin-1"), -1)
         for c in keys], dtype=np.int8)
    kind[rest] = kinds[which.ravel()]
    t_kind = np.repeat(kind, count)
    # A non-ASCII byte in a statement that is read: str.split may see whitespace there.
    odd = np.zeros(heads.size, dtype=bool)
    odd[np.searchsorted(heads, np.searchsorted(S, high, "right") - 1, "right") - 1] = True
    fault_at(first_at((kind < 0) | (odd & (kind <= 2)), h_line))
    where_v, where_vn, where_f = (h_line[kind == k] for k in (0, 1, 2))

    def xyz(k: int):  # the first three numbers of each v (k = 0) or vn (k = 1) line
        lines = h_line[kind == k]
        fault_at(first_at((count[kind == k] != 4) & (count[kind == k] != 5), lines))
        take = (t_kind == k) & (rank >= 1) & (rank <= 3)
        data = np.where(spans(n, S[take], E[take]), a, 32).tobytes()
        values = converted(data, float, 3 * lines.size, np.repeat(lines, 3), np.float64)
        values = values.reshape(-1, 3)
        fault_at(first_at(~np.all(np.isfinite(values), axis=1), lines))
        return values

    V, Ns = xyz(0), xyz(1)
    # Faces: each corner token is v, v/vt, v//vn or v/vt/vn.
    sides = count[kind == 2] - 1
    fault_at(first_at(sides < 3, where_f))
    corner = np.flatnonzero((t_kind == 2) & (rank >= 1))
    c_line = t_line[corner]
    cS, cE = S[corner], E[corner]
    owner = np.searchsorted(S, slash, "right") - 1  # the token of each slash
    in_face = t_kind[owner] == 2
    slash, owner = slash[in_face], owner[in_face]
    c_of = np.searchsorted(corner, owner)  # the corner of each slash
    slashes = np.bincount(c_of, minlength=corner.size)
    fault_at(first_at((slashes > 2) | (a[cS] == 47), c_line))
    firsts = np.flatnonzero(np.diff(c_of, prepend=-1))  # each corner's first slash
    first_slash = np.full(corner.size, -1)
    first_slash[c_of[firsts]] = slash[firsts]
    last_slash = np.full(corner.size, -1)
    two = firsts[slashes[c_of[firsts]] == 2]
    last_slash[c_of[two]] = slash[two + 1]
    vt_end = np.where(slashes == 2, last_slash, cE)
    has_vt = slashes >= 1
    has_vn = (slashes == 2) & (a[np.minimum(cE - 1, n - 1)] != 47)
    v_end = np.where(has_vt, first_slash, cE)
    # A texture index is read by no one, but must be a whole number: "1/x" is no face.
    tS, tE = first_slash[has_vt] + 1, vt_end[has_vt]
    given = tE > tS
    vt = whole_numbers(a, tS[given], tE[given])
    if vt is None or np.any(vt == 0):
        bad = np.ones(int(given.sum()), dtype=bool) if vt is None else vt == 0
        fault_at(first_at(bad, c_line[has_vt][given]))
    vn_start = last_slash[has_vn] + 1
    fS, fE = np.r_[cS, vn_start], np.r_[v_end, cE[has_vn]]  # the v fields, then the vn ones
    values = whole_numbers(a, fS, fE)
    if values is None:  # not plain decimal digits: Python's int reads each
        mask = spans(n, cS, cE) & ~spans(n, first_slash[has_vt], vt_end[has_vt])
        data = np.where(mask & (a != 47), a, 32).tobytes()
        words = 1 + has_vn
        at = np.cumsum(words) - words
        read = converted(data, int, int(words.sum()), np.repeat(c_line, words), np.int64)
        values = np.r_[read[at], read[at[has_vn] + 1]]
    vertex, bad_v = resolved(values[: corner.size], np.searchsorted(where_v, c_line), c_line)
    normal = np.full(corner.size, -1, dtype=np.int64)
    normal[has_vn], bad_n = resolved(
        values[corner.size :], np.searchsorted(where_vn, c_line[has_vn]), c_line[has_vn]
    )
    fault_at(min(bad_v, bad_n))
    # Fans: a face of s sides gives triangles (0, k, k + 1), k = 1 … s − 2, of its corners.
    start = np.cumsum(sides) - sides
    fans = sides - 2
    face_of = np.repeat(np.arange(sides.size), fans)
    k = np.arange(face_of.size) - np.repeat(np.cumsum(fans) - fans, fans) + 1
    tri = np.stack([start[face_of], start[face_of] + k, start[face_of] + k + 1], axis=1)
    return V, vertex[tri], normal[tri], Ns


def parse_obj(text: str, origin: str = "<obj>") -> Mesh:
    """A :class:`Mesh` from OBJ text.

    Read in numpy (:func:`parse_obj_bytes`): indices are resolved against the counts of ``v``
    and ``vn`` lines before their face, as a reader in order would. The first line at fault is
    read again by :class:`Reader`, whose message names it; a text the fast reader does not
    take (a line break other than \\n and \\r, or a line it faulted that the reader takes) is
    read line by line.

    >>> m = parse_obj("v 0 0 0\\nv 1 0 0\\nv 1 1 0\\nv 0 1 0\\nf 1 2 3 4\\n")
    >>> m.triangles.tolist(), m.normals[m.corner_normals[0, 0]].tolist()
    ([[0, 1, 2], [0, 2, 3]], [0.0, 0.0, 1.0])
    """
    try:
        arrays = parse_obj_bytes(text)
    except FaultyLineError as fault:
        lines = text.splitlines()
        before = lines[: fault.index]
        reader = Reader(origin, sum(statement(x) == "v" for x in before),
                        sum(statement(x) == "vn" for x in before))
        reader.line(fault.index + 1, lines[fault.index])
        arrays = None  # the reader took the line: read the whole text its way
    if arrays is None:
        return parse_obj_by_line(text, origin)
    V, T, C, Ns = arrays
    if T.shape[0] == 0:
        raise ObjError(f"{origin}: no faces; an OBJ mesh needs f lines.")
    return finished(V, T, C, Ns, origin)


def statement(line: str) -> str:
    """The first word of a line, comments removed ('' for none)."""
    words = line.split("#", 1)[0].split(maxsplit=1)
    return words[0] if words else ""


def power_of_two_exponent(V: np.ndarray) -> int:
    """e with the largest coordinate of ``V``·2^−e in [0.5, 1) (0 for an all-zero V)."""
    largest = float(np.max(np.abs(V))) if V.size else 0.0
    return int(np.frexp(largest)[1]) if largest > 0 else 0


def scale_by_power_of_two(V: np.ndarray, e: int) -> np.ndarray:
    """V·2^−e, exact: ldexp applies the exponent itself, so a subnormal 1e-320 (e = −1062,
    whose 2^1062 is no float64) scales without an inf or a NaN."""
    return np.ldexp(V, -e)


def smooth_normals(V: np.ndarray, T: np.ndarray, origin: str) -> np.ndarray:
    """Each vertex's normal: the sum of its triangles' (b − a) × (c − a), normalized."""
    V = scale_by_power_of_two(V, power_of_two_exponent(V))  # 1e308 or 1e-320 coordinates
    # neither overflow nor vanish
    a, b, c = V[T[:, 0]], V[T[:, 1]], V[T[:, 2]]
    face = np.cross(b - a, c - a)  # length = twice the area: area-weighted
    # The sum over each vertex's triangles in their order (corner 0 of every triangle, then
    # corner 1, then 2), as np.add.at would, bit for bit.
    corners = T.T.ravel()
    acc = np.stack(
        [np.bincount(corners, weights=np.tile(face[:, j], 3), minlength=len(V)) for j in range(3)],
        axis=1,
    )
    length = np.linalg.norm(acc, axis=-1, keepdims=True)
    used = np.zeros(len(V), dtype=bool)
    used[T.ravel()] = True
    if np.any(used & (length[:, 0] == 0)):
        raise ObjError(
            f"{origin}: a vertex has only faces of zero area, so no normal; "
            "give vn normals or remove the degenerate faces."
        )
    return acc / np.where(length > 0, length, 1)


def read_obj(path) -> Mesh:
    """Read an OBJ file; errors name the file (and line)."""
    from phongcalc.input.toml import read_regular_file
    from phongcalc.progress import working

    raw = read_regular_file(path, "a .obj file", ObjError, MAX_OBJ_BYTES)
    try:
        text = raw.decode("utf-8", errors="strict").removeprefix("\ufeff")
    except UnicodeDecodeError as exc:
        raise ObjError(
            f"{path}: not a text OBJ file (byte {exc.start}); give a .obj file."
        ) from None
    with working(f"reading {path} ({count_text(len(raw))} bytes)"):
        return parse_obj(text, str(path))
