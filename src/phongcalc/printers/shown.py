"""How a derivation's value is shown: ``exact ≈ decimal``, ``= value`` or ``≈ decimal``.

A :class:`~phongcalc.explain.values.Value` carries its text in its precision, its exact form and
the decimal beside it; these functions put them together for the printers, in text and LaTeX.
Every digit comes from :mod:`phongcalc.printers.numbers` (no number is formatted here).
"""

from __future__ import annotations

from phongcalc.printers.numbers import (
    DIGITS,
    hex_colour,
    join,
    latex_number,
    rounds,
    short,
    significant,
    swatch_rgb,
)


def value_decimals(value) -> list:
    """The float64 components of a :class:`~phongcalc.explain.steps.Value`."""
    return [value.decimal] if value.kind == "scalar" else list(value.decimal)


def decimal_text(value, digits: int = DIGITS) -> str:
    """The value's decimal to ``digits`` significant digits (no ≈)."""
    return join([short(x, digits) for x in value_decimals(value)], value.kind)


def approx_text(value, digits: int = DIGITS) -> str:
    """The decimal, with ≈ before it when the digits shown round the value.

    An exact value carries its own (:attr:`Value.beside`), decided on the exact number."""
    if value.beside is not None and digits == DIGITS:
        return value.beside
    text = decimal_text(value, digits)
    return f"≈ {text}" if rounds(value_decimals(value), digits) else f"= {text}"


def shown(value, error: bool = True) -> str:
    """``exact ≈ decimal`` when the two read differently, ``≈ decimal`` for a rounded value
    (and ``(error …)`` after an approximate one, unless ``error`` is False)."""
    if value.exact is None:
        err = f"   (error {significant(value.error, 2)})" if value.error and error else ""
        return ("≈ " if value.rounded else "") + value.text + err
    if value.rounded:  # the exact form is too long to show: text is its rounded decimal
        return f"≈ {value.text}"
    approx_ = approx_text(value)
    return value.text if approx_ == f"= {value.text}" else f"{value.text} {approx_}"


def relation(value) -> str:
    """``= value`` or ``≈ value``: what follows a formula."""
    text = shown(value)
    return text if text.startswith("≈ ") else "= " + text


def decimal_latex(value, digits: int = DIGITS) -> str:
    """The value's decimal in LaTeX: 8.083e-12 as 8.083 \\times 10^{-12}."""
    parts = [latex_number(short(x, digits)) for x in value_decimals(value)]
    return join(parts, value.kind, latex=True)


def value_latex(value) -> str:
    """``= exact \\approx decimal``, ``= value`` or ``\\approx decimal``, as LaTeX."""
    if value.exact_latex is not None and not value.rounded:
        if value.beside_latex is not None:
            if value.beside == f"= {value.text}":
                return f"= {value.exact_latex}"
            return f"= {value.exact_latex} {value.beside_latex}"
        if decimal_text(value) == value.text:
            return f"= {value.exact_latex}"
        rel = r"\approx" if rounds(value_decimals(value)) else "="
        return f"= {value.exact_latex} {rel} {decimal_latex(value)}"
    return (r"\approx " if value.rounded else "= ") + value.latex


def to_digits(value, digits: int = DIGITS):
    """The value shown as its decimal to ``digits`` significant digits, marked rounded where
    that rounds it (a handout's float64 pixel: 0.7264, not 0.7263681592039801); a value with a
    component beyond float64's range stays as it is."""
    xs = value_decimals(value)
    if any(x is None for x in xs):
        return value
    return value._replace(
        text=decimal_text(value, digits), latex=decimal_latex(value, digits), exact=None,
        exact_latex=None, beside=None, beside_latex=None, rounded=rounds(xs, digits),
    )


def hexcode(value) -> str:
    """A colour value's hex code without ``#``, as its swatch shows it."""
    return hex_colour(swatch_rgb(value))
