"""ASCII spellings of phongcalc's symbols, for a terminal or pipe that cannot show them.

A stream whose encoding lacks a character (``PYTHONIOENCODING=ascii``, ``LC_ALL=C``,
latin-1) gets the character spelt in what it can show: ``N̂`` as ``N^``, ``⟨-1, 0, 0⟩`` as
``<-1, 0, 0>``, ``√2/2`` as ``sqrt(2)/2``, ``‖N‖`` as ``||N||``. Only what the encoding lacks is
spelt: latin-1 keeps its own ``·`` and ``²``. The console script installs :func:`spelt` as the
streams' error handler (:func:`phongcalc.cli.main`); files are always written in UTF-8.

>>> "N̂·L̂ = √2/2 ≈ 0.7071, ⟨-1, 0, 0⟩".encode("ascii", "phongcalc-ascii").decode()
'N^*L^ = sqrt(2)/2 ~ 0.7071, <-1, 0, 0>'
"""

from __future__ import annotations

import codecs
import unicodedata

HANDLER = "phongcalc-ascii"

# Spellings of the symbols the model's text uses; longer keys are tried first.
SPELLINGS = {
    "\u0302": "^",  # combining circumflex: N̂, L̂, R̂, V̂
    "⁻¹": "^-1", "ᵀ": "^T",
    "⟨": "<", "⟩": ">", "‖": "||", "√": "sqrt", "∛": "cbrt",
    "·": "*", "⊙": "*", "×": "x", "÷": "/", "−": "-", "±": "+/-",
    "≈": "~", "≤": "<=", "≥": ">=", "≠": "!=", "≡": "==", "∞": "inf",
    "→": "->", "←": "<-", "⇒": "=>", "↔": "<->", "∈": " in ", "∉": " not in ",
    "Σ": "sum", "∑": "sum", "∏": "prod", "π": "pi", "θ": "theta", "φ": "phi",
    "α": "alpha", "β": "beta", "γ": "gamma", "δ": "delta", "ε": "eps", "λ": "lambda",
    "μ": "u", "µ": "u",
    "°": " deg", "²": "^2", "³": "^3", "ⁿ": "^n", "′": "'", "″": "''",
    "…": "...", "⋯": "...", "–": "-", "—": "--", "‘": "'", "’": "'", "“": '"', "”": '"',
    "✓": "ok", "✔": "ok", "✗": "x", "✘": "x", "⚠": "!", "•": "*", "▸": ">", "►": ">",
    "§": "sec.", "¶": "par.", "©": "(c)", "®": "(R)", "™": "(TM)",
    "\u00a0": " ", "\u2009": " ", "\u202f": " ", "\u200b": "",
}
SUPERSCRIPTS = dict(zip("⁰¹²³⁴⁵⁶⁷⁸⁹⁺⁻", "0123456789+-", strict=True))
SUBSCRIPTS = dict(zip("₀₁₂₃₄₅₆₇₈₉₊₋ₐₑₓ", "0123456789+-aex", strict=True))
LONGEST = max(map(len, SPELLINGS))


def spell(text: str, encoding: str = "ascii", before: str = "") -> str:
    """``text`` with every character that ``encoding`` lacks spelt in characters it has.

    A root takes its radicand in parentheses and a factor before it a ``*`` (``3√2/10`` →
    ``3*sqrt(2)/10``); a run of superscripts is one power (``x⁻¹²`` → ``x^-12``), of subscripts
    one index (``L₁₀`` → ``L_10``); a letter with an accent loses it (``é`` → ``e``); anything
    else the table does not know becomes ``?``. ``before`` is the character before ``text``.

    >>> spell("I = Σ f_att·(…)  L₁₂  x⁻¹  ✓ matches")
    'I = sum f_att*(...)  L_12  x^-1  ok matches'
    >>> spell("0.62 + 3√2/10, ‖N‖ = √(a+b)")
    '0.62 + 3*sqrt(2)/10, ||N|| = sqrt(a+b)'
    """
    out: list[str] = []
    i = 0
    while i < len(text):
        ch = text[i]
        if fits(ch, encoding):
            out.append(ch)
            i += 1
            continue
        if ch == "√":
            j = radicand_end(text, i + 1)
            previous = out[-1][-1:] if out else before[-1:]
            times = "*" if previous.isalnum() or previous == ")" else ""
            out.append(times + "sqrt" + (f"({text[i + 1 : j]})" if j > i + 1 else ""))
            i = j
            continue
        for size in range(min(LONGEST, len(text) - i), 0, -1):
            word = SPELLINGS.get(text[i : i + size])
            if word is not None and size > 1:
                out.append(word)
                i += size
                break
        else:
            if ch in SUPERSCRIPTS or ch in SUBSCRIPTS:
                table, mark = (SUPERSCRIPTS, "^") if ch in SUPERSCRIPTS else (SUBSCRIPTS, "_")
                j = i
                while j < len(text) and text[j] in table:
                    j += 1
                out.append(mark + "".join(table[c] for c in text[i:j]))
                i = j
                continue
            out.append(SPELLINGS.get(ch) or plain(ch))
            i += 1
    return "".join(out)


def radicand_end(text: str, start: int) -> int:
    """Where the number or name after a ``√`` ends (``start`` when a parenthesis follows)."""
    end = start
    while end < len(text) and (text[end].isalnum() or text[end] in "._") and text[end].isascii():
        end += 1
    return end


def fits(ch: str, encoding: str) -> bool:
    try:
        ch.encode(encoding)
    except UnicodeEncodeError:
        return False
    return True


def plain(ch: str) -> str:
    """A character the table lacks: a line of a box or a plot as ``-``, ``|`` or ``+``, a block
    as ``#``, a letter without its accent, else ``?``.

    >>> "".join(map(plain, "┤─│└█éĤ"))
    '|-|+#eH^'
    """
    if "\u2500" <= ch <= "\u257f":  # box drawing
        name = unicodedata.name(ch, "")
        if "HORIZONTAL" in name and "VERTICAL" not in name:
            return "-"
        if "VERTICAL" in name and "HORIZONTAL" not in name:
            return "|"
        return "+"
    if "\u2580" <= ch <= "\u259f":  # block elements: shades and bars
        return "#"
    parts = unicodedata.normalize("NFKD", ch)
    if parts != ch:  # Ĥ is H and a circumflex: H^; é is e and an accent the table lacks: e
        return spell(parts)
    if unicodedata.combining(ch):
        return ""
    return "?"


def spelt(error: UnicodeError) -> tuple[str, int]:
    """The codec error handler: the unencodable run spelt, in ASCII (always encodable)."""
    if not isinstance(error, UnicodeEncodeError):
        raise error
    text, start = error.object, error.start
    end = radicand_end(text, error.end) if text[error.end - 1] == "√" else error.end
    return spell(text[start:end], before=text[start - 1 : start]), end


def register() -> str:
    """Install the error handler (once); its name, for ``stream.reconfigure(errors=...)``."""
    try:
        codecs.lookup_error(HANDLER)
    except LookupError:
        codecs.register_error(HANDLER, spelt)
        codecs.register(search)
    return HANDLER


def search(name: str) -> codecs.CodecInfo | None:
    """ASCII under another name, :data:`CODEC`: click takes a stream whose encoding is
    ``ascii`` for a misconfigured one and writes UTF-8 past it (its help would be bytes an
    ASCII terminal cannot show); under this name it writes through the stream, spelt."""
    if name != CODEC.replace("-", "_"):
        return None
    ascii_codec = codecs.lookup("ascii")
    return codecs.CodecInfo(
        ascii_codec.encode, ascii_codec.decode, name=CODEC,
        incrementalencoder=ascii_codec.incrementalencoder,
        incrementaldecoder=ascii_codec.incrementaldecoder,
        streamreader=ascii_codec.streamreader, streamwriter=ascii_codec.streamwriter,
    )


def respell(stream) -> None:
    """Make ``stream`` (a text stream that lacks phongcalc's symbols) spell them."""
    handler = register()
    if codecs.lookup(stream.encoding or "ascii").name == "ascii":
        stream.reconfigure(encoding=CODEC, errors=handler)
    else:
        stream.reconfigure(errors=handler)


CODEC = "ascii-spelt"
register()
