"""User text made safe for each format phongcalc prints: LaTeX, Markdown, the terminal, CSV, JSON.

A title, reading, source, file name or student id is text a user typed; in every output it
must read as that text and never act as markup. Each printer passes user text through the one
function of its format here, at the place the text enters the output:

- :func:`latex`: the ten special characters ``\\ { } $ & # ^ _ ~ %`` (and ``< > |``, which
  OT1 fonts misprint) become the commands that print them; control characters become a visible
  ``\\x1b``; every other character is one pdflatex (``inputenc`` utf8) prints, or ``(U+XXXX)``.
- :func:`markdown`: ``< > &`` become entities (no raw HTML), the ASCII punctuation Markdown
  reads as markup gets a backslash (CommonMark §2.4), newlines become spaces.
- :func:`markdown_code`: a code span that no backtick in the text can end.
- :func:`terminal`: control characters (ESC, OSC, C1, bidi overrides) shown as ``\\x1b``; rich
  markup is never read from user text (the printers build :class:`rich.text.Text`, or print with
  ``markup=False``).
- :func:`csv_cell`: a cell that a spreadsheet would read as a formula (a leading ``=``, ``+``,
  ``-``, ``@``, tab or CR; OWASP, "CSV Injection") gets a leading ``'``, unless it is a plain
  number.
- :func:`json_text`: JSON text with the characters a terminal acts on escaped as ``\\uXXXX``
  (the data is unchanged: ``json.loads`` reads the same strings).

References: OWASP, CSV Injection (https://owasp.org/www-community/attacks/CSV_Injection);
CommonMark 0.31, §2.4 backslash escapes and §6.6 raw HTML; ECMA-48 (C0, C1 and OSC controls);
Unicode TR 9 (bidi controls, the "Trojan Source" attack).
"""

from __future__ import annotations

import re
import unicodedata

# Bidi embeddings, overrides and isolates, and the marks: they reorder what the reader sees.
BIDI = "\u061c\u200e\u200f\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069"
ESCAPES = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}  # as Python writes them
LINE_BREAKS = "\n\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029"


def is_control(ch: str) -> bool:
    """True for a character a terminal or a document acts on instead of printing it."""
    return unicodedata.category(ch) in ("Cc", "Zl", "Zp") or ch in BIDI


def shown_as(ch: str) -> str:
    """A control character as visible text: ``\\x1b``, ``\\u202e``."""
    from phongcalc.printers.numbers import hex_digits  # here: every command imports escape

    if ch in ESCAPES:
        return ESCAPES[ch]
    code = ord(ch)
    return f"\\x{hex_digits(code, 2)}" if code < 0x100 else f"\\u{hex_digits(code, 4)}"


def visible(text: str, keep: str = "") -> str:
    r"""``text`` with every control character (but those in ``keep``) shown as ``\x1b``.

    >>> visible("a\x1b]0;pwn\x07b")
    'a\\x1b]0;pwn\\x07b'
    >>> visible("two\nlines", keep="\n")
    'two\nlines'
    """
    text = str(text)
    if text.isascii() and text.isprintable():  # the common case, at C speed: nothing to show
        return text
    return "".join(shown_as(ch) if is_control(ch) and ch not in keep else ch for ch in text)


def message(text: str) -> str:
    r"""A message for one line of the terminal: every control character visible, line breaks
    and tabs too (a file named ``a\nb.toml`` must not split an error in two).

    >>> message("new\nline.toml: no such file")
    'new\\nline.toml: no such file'
    """
    return visible(text)


def one_line(text: str) -> str:
    """Line breaks and tabs as spaces, other control characters visible: text for one line."""
    text = "".join(" " if ch in LINE_BREAKS or ch == "\t" else ch for ch in str(text))
    return visible(text)


# Terminal ---------------------------------------------------------------------------------------
def terminal(text: str) -> str:
    r"""User text for the terminal: control characters visible (newlines and tabs kept).

    The result is still plain text: print it as a :class:`rich.text.Text` or with
    ``markup=False``, never as rich markup.

    >>> terminal("\x1b[31mred\x1b[0m [/bold]")
    '\\x1b[31mred\\x1b[0m [/bold]'
    """
    return visible(text, keep="\n\t")


# LaTeX ------------------------------------------------------------------------------------------
LATEX_SPECIALS = {
    "\\": r"\textbackslash{}",
    "{": r"\{",
    "}": r"\}",
    "$": r"\$",
    "&": r"\&",
    "#": r"\#",
    "^": r"\textasciicircum{}",
    "_": r"\_",
    "~": r"\textasciitilde{}",
    "%": r"\%",
    "<": r"\textless{}",  # OT1 text fonts print a bare < and > as ¡ and ¿
    ">": r"\textgreater{}",
    "|": r"\textbar{}",  # and | as —
    "`": r"\textasciigrave{}",  # and ` as ‘
}
# Characters of the lecture's notation, as pdflatex prints them.
LATEX_UNICODE = {
    "√": r"$\sqrt{}$",
    "·": r"$\cdot$",
    "⊙": r"$\odot$",
    "≤": r"$\le$",
    "≥": r"$\ge$",
    "≈": r"$\approx$",
    "≠": r"$\ne$",
    "−": "-",
    "–": "--",
    "—": "---",
    "‖": r"$\|$",
    "⟨": r"$\langle$",
    "⟩": r"$\rangle$",
    "→": r"$\to$",
    "…": r"\dots{}",
    "×": r"$\times$",
    "N̂": r"$\hat N$",
    "L̂": r"$\hat L$",
    "V̂": r"$\hat V$",
    "R̂": r"$\hat R$",
    "Ĥ": r"$\hat H$",
    "D̂": r"$\hat D$",
    "²": r"$^2$",
    "³": r"$^3$",
    "°": r"$^\circ$",
    "Σ": r"$\Sigma$",
    "±": r"$\pm$",
    "∞": r"$\infty$",
    "∠": r"$\angle$",
    "∥": r"$\parallel$",
    "⟂": r"$\perp$",
    "⌈": r"$\lceil$",
    "⌉": r"$\rceil$",
    "α": r"$\alpha$",
    "β": r"$\beta$",
    "γ": r"$\gamma$",
    "δ": r"$\delta$",
    "ε": r"$\varepsilon$",
    "θ": r"$\theta$",
    "λ": r"$\lambda$",
    "μ": r"$\mu$",
    "π": r"$\pi$",
    "σ": r"$\sigma$",
    "φ": r"$\varphi$",
    "ω": r"$\omega$",
    "‘": "`",
    "’": "'",
    "“": "``",
    "”": "''",
    "\u00a0": "~",
    # The eye-space pipeline's notation: M₃ₓ₃, (M₃ₓ₃⁻¹)ᵀ, N′, ŝ, û, f̂, wᵢnᵢ.
    "₀": r"$_0$", "₁": r"$_1$", "₂": r"$_2$", "₃": r"$_3$", "ₓ": r"$_\times$", "ᵢ": r"$_i$",
    "⁻": r"$^-$", "¹": r"$^1$", "ᵀ": r"$^T$", "′": "'",
    "ŝ": r"$\hat s$", "û": r"$\hat u$", "f̂": r"$\hat f$",
}
LATEX_TOKEN = re.compile(
    r"√(\d+(?:\.\d+)?)|"
    + "|".join(re.escape(k) for k in sorted(LATEX_UNICODE, key=len, reverse=True))
    # A run of printable ASCII that LaTeX prints as it is, taken whole (not a letter that a
    # combining mark follows: N̂ is a key above), then any other character alone.
    + "|([" + re.escape("".join(c for c in map(chr, range(0x20, 0x7F)) if c not in LATEX_SPECIALS))
    + r"]+(?![\u0300-\u036f]))|.",
    re.S,
)
# Latin-1 letters and signs that inputenc's utf8 prints with the default OT1 fonts.
LATEX_LATIN1 = set("ÀÁÂÃÄÅÇÈÉÊËÌÍÎÏÑÒÓÔÕÖÙÚÛÜÝàáâãäåçèéêëìíîïñòóôõöùúûüýÿßæÆøØœŒ§¶©£¿¡")


def latex_char(ch: str) -> str:
    if ch in LATEX_SPECIALS:
        return LATEX_SPECIALS[ch]
    if ch in LINE_BREAKS or ch == "\t":
        return " "  # a blank line would end the paragraph inside \section{…}
    if is_control(ch):
        return r"\textbackslash{}" + shown_as(ch)[1:]
    if ord(ch) < 0x80 or ch in LATEX_LATIN1:
        return ch
    # pdflatex has no glyph for it: name it rather than fail
    from phongcalc.printers.numbers import hex_digits

    return f"(U+{hex_digits(ord(ch), 4, upper=True)})"


def latex(text: str) -> str:
    r"""User (or phongcalc's own) text as LaTeX text that prints it, whatever it holds.

    >>> latex(r"\input secret.txt \\")
    '\\textbackslash{}input secret.txt \\textbackslash{}\\textbackslash{}'
    >>> latex("50% of $5 & √2")
    '50\\% of \\$5 \\& $\\sqrt{2}$'
    """

    def one(m: re.Match) -> str:
        if m.group(2) is not None:
            return m.group(2)
        if m.group(1) is not None:
            return rf"$\sqrt{{{m.group(1)}}}$"  # √2 → $\sqrt{2}$, not an empty root
        token = m.group(0)
        return LATEX_UNICODE.get(token) or latex_char(token)

    return LATEX_TOKEN.sub(one, str(text))


# Markdown ---------------------------------------------------------------------------------------
HTML_ENTITIES = {"&": "&amp;", "<": "&lt;", ">": "&gt;"}
MARKDOWN_PUNCTUATION = set("\\`*_[]{}#|~$^")  # "(" and "!" are inert without "["


def markdown(text: str) -> str:
    r"""User text as Markdown inline text: no HTML, no emphasis, links, code or math from it.

    >>> markdown("<img src=x onerror=alert(1)> *a* [b](c) $x$")
    '&lt;img src=x onerror=alert(1)&gt; \\*a\\* \\[b\\](c) \\$x\\$'
    """
    out = []
    for ch in one_line(text):
        if ch in HTML_ENTITIES:
            out.append(HTML_ENTITIES[ch])
        elif ch in MARKDOWN_PUNCTUATION:
            out.append("\\" + ch)
        else:
            out.append(ch)
    return "".join(out)


def markdown_code(text: str) -> str:
    """User text (a file name) as a Markdown code span that no backtick inside can end.

    >>> markdown_code("a`b.toml")
    '``a`b.toml``'
    """
    text = one_line(text)
    longest = max((len(run) for run in re.findall(r"`+", text)), default=0)
    fence = "`" * (longest + 1)
    pad = " " if text.startswith("`") or text.endswith("`") else ""
    return f"{fence}{pad}{text}{pad}{fence}"


def markdown_url(path: str) -> str:
    """A relative file name as a Markdown link destination: percent-encoded, so no space,
    parenthesis or ``<`` in it can end the link.

    >>> markdown_url("a) <b>.png")
    'a%29%20%3Cb%3E.png'
    """
    from urllib.parse import quote

    return quote(one_line(path))


# CSV --------------------------------------------------------------------------------------------
FORMULA_START = ("=", "+", "-", "@", "\t", "\r")
PLAIN_NUMBER = re.compile(r"[+-]?((\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|inf|nan)")
# Numbers separated by single spaces (a vector "x y z" of an answer key): numbers, no formula.
PLAIN_NUMBERS = re.compile(rf"{PLAIN_NUMBER.pattern}( {PLAIN_NUMBER.pattern})*")


def csv_cell(value) -> str:
    """A CSV cell a spreadsheet shows as text: a formula-like cell gets a leading ``'``.

    Control characters are shown as ``\\x1b`` too (a tab or CR first makes it formula-like).

    >>> [csv_cell(x) for x in ("=1+1", "@SUM(A1:A9)", "-2+3", "-0.25", "s1", 3)]
    ["'=1+1", "'@SUM(A1:A9)", "'-2+3", '-0.25', 's1', '3']
    >>> csv_cell("-0.557086 0.742781 0.371391"), csv_cell("-1 =2")  # numbers stay numbers
    ('-0.557086 0.742781 0.371391', "'-1 =2")
    """
    text = str(value)
    formula = text.startswith(FORMULA_START) and not PLAIN_NUMBERS.fullmatch(text)
    text = visible(text)  # an ESC in a cell would act on the terminal that shows the file
    return "'" + text if formula else text


def csv_row(cells) -> list[str]:
    """Every cell of a row through :func:`csv_cell`."""
    return [csv_cell(c) for c in cells]


class csv_writer:  # noqa: N801 - used as csv.writer is
    """:func:`csv.writer` whose ``writerow`` passes every cell through :func:`csv_cell`."""

    def __init__(self, handle, **options):
        import csv

        self.writer = csv.writer(handle, **options)

    def writerow(self, row):
        return self.writer.writerow(csv_row(row))

    def writerows(self, rows):
        for row in rows:
            self.writerow(row)


# JSON -------------------------------------------------------------------------------------------
JSON_CONTROLS = re.compile("[\x7f-\x9f" + BIDI + "\u2028\u2029]")


def json_text(text: str) -> str:
    r"""JSON text (from ``json.dumps``) with DEL, C1 and bidi controls as ``\uXXXX`` escapes.

    ``json.dumps(..., ensure_ascii=False)`` escapes only C0; the characters left are valid JSON
    but a terminal acts on them. Outside strings JSON is ASCII, so the replacement is safe.

    >>> json_text('"a\x9b31mb"')
    '"a\\u009b31mb"'
    """
    from phongcalc.printers.numbers import hex_digits

    return JSON_CONTROLS.sub(lambda m: f"\\u{hex_digits(ord(m.group(0)), 4)}", text)


# matplotlib -------------------------------------------------------------------------------------
def matplotlib_text(text: str) -> str:
    r"""User text for a matplotlib label: one line, and ``$`` never starts mathtext.

    >>> matplotlib_text("cost $5 $\\alpha$")
    'cost \\$5 \\$\\alpha\\$'
    """
    return one_line(text).replace("$", r"\$")
