"""Every number phongcalc shows is formatted in one module: src/phongcalc/printers/numbers.py.

The scan reads each module with :mod:`ast` and fails on a format specification for a number
outside numbers.py: an f-string spec (``f"{x:.4g}"``, ``f"{c:02x}"``, ``f"{name:<24}"``), a
``format(x, ".2e")`` or ``round(x, places)`` call (``round(x)``, the nearest integer, is
arithmetic), ``"%.3f" % x``, ``"{:.3f}".format(x)``, and tables
laid out with ``.ljust``/``.rjust``/``.center``. And numbers.py shows a fraction of any size:
10^5000-digit terms print without Python's 4,300-digit ``ValueError``.
"""

from __future__ import annotations

import ast
import random
import re
from decimal import Decimal, localcontext
from fractions import Fraction
from pathlib import Path

import pytest

from phongcalc.printers import numbers

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "phongcalc"
HOME = "printers/numbers.py"

# Modules still being converted: none. Nothing may be added to this set.
BEING_CONVERTED: set[str] = set()


def being_converted(module: str) -> bool:
    return any(module == m or (m.endswith("/") and module.startswith(m)) for m in BEING_CONVERTED)


PERCENT_SPEC = re.compile(r"%[-+ #0]*\d*(?:\.\d+)?[diouxXeEfFgG]")
BRACE_SPEC = re.compile(r"\{[^{}]*:[^{}]+\}")


def format_specs(source: str) -> list[tuple[int, str]]:
    """(line, what) of every format specification for a number in ``source``."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.FormattedValue) and node.format_spec is not None:
            found.append((node.lineno, "f-string spec :" + ast.unparse(node.format_spec)[2:-1]))
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            # round(x, places) rounds for display; round(x), the nearest integer, is arithmetic
            # (the model rounds fractions and mpf values to decide, not to show).
            if len(node.args) == 2 and node.func.id in ("round", "format"):
                found.append((node.lineno, f"{node.func.id}("))
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            attr, owner = node.func.attr, node.func.value
            if attr in ("ljust", "rjust", "center"):
                found.append((node.lineno, f".{attr}("))
            elif (attr == "format" and isinstance(owner, ast.Constant)
                  and isinstance(owner.value, str) and BRACE_SPEC.search(owner.value)):
                found.append((node.lineno, "str.format spec"))
        elif (isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mod)
              and isinstance(node.left, ast.Constant) and isinstance(node.left.value, str)
              and PERCENT_SPEC.search(node.left.value)):
            found.append((node.lineno, "% formatting"))
    return found


def modules() -> list[str]:
    return sorted(p.relative_to(PACKAGE).as_posix() for p in PACKAGE.rglob("*.py"))


@pytest.mark.parametrize(
    "module", [m for m in modules() if m != HOME and not being_converted(m)]
)
def test_no_number_is_formatted_outside_numbers_py(module):
    specs = format_specs((PACKAGE / module).read_text(encoding="utf-8"))
    assert not specs, (
        f"src/phongcalc/{module} formats numbers itself: "
        + "; ".join(f"line {line}: {what}" for line, what in specs)
        + f"; call a function of {HOME} instead."
    )


@pytest.mark.parametrize(
    "code",
    [
        'f"{x:.4g}"', 'f"{c:02x}"', 'f"{name:<24}"', '"%.3f" % x', 'format(x, ".2e")',
        "round(x, 2)", 'name.ljust(10)', '"{:.3f}".format(x)', 'f"{x:{width}}"',
    ],
)
def test_the_scan_finds_each_kind_of_spec(code):
    assert format_specs(code), code


@pytest.mark.parametrize("code", ['f"{x}"', '"{N} / {norm_N}".format(**t)', '"100%" + s'])
def test_the_scan_lets_plain_text_through(code):
    assert format_specs(code) == []


# Numbers of any size -------------------------------------------------------------------------
HUGE = 10**5000 + 7  # 5,001 digits: str() of it raises ValueError (the 4,300-digit limit)


@pytest.mark.parametrize(
    "q", [Fraction(HUGE, 3), Fraction(1, HUGE), Fraction(HUGE, HUGE - 1), Fraction(HUGE),
          Fraction(-HUGE, 7)],
    ids=["huge/3", "1/huge", "near 1", "huge", "-huge/7"],
)
def test_fractions_of_5000_digits_print(q):
    with pytest.raises(ValueError):
        str(q)
    text = numbers.fraction_text(q)
    assert len(text) < 40 and ("e" in text or text.startswith("1"))
    assert numbers.shows_exactly(q) is False
    assert numbers.significant_text(q) == numbers.beside_exact(q, None)[0]
    assert numbers.triple_text((q, q, q)).count(",") == 2
    assert numbers.exact_decimal(q, 40) is None
    num, _, den = numbers.ratio_text(q).partition("/")  # every digit, for JSON's exact forms
    assert Fraction(Decimal(num)) / Fraction(Decimal(den or "1")) == q


def test_the_decimal_beside_a_huge_fraction_is_right():
    """significant_text rounds the exact value: 10^5000/3 → 3.333e+4999."""
    assert numbers.significant_text(Fraction(10**5000, 3)) == "3.333e+4999"
    assert numbers.significant_text(Fraction(1, 3 * 10**5000)) == "3.333e-5001"
    assert numbers.significant_text(Fraction(10**5000 + 1, 10**5000)) == "1"


def test_digit_counts_and_integers_of_any_size():
    for n in (0, 9, 10, 10**15 - 1, 10**15, 10**4299, 10**5000 - 1, 10**5000, 7**9000):
        d = numbers.decimal_digits(n)
        assert 10 ** (d - 1) <= max(n, 1) < 10**d
    assert numbers.int_text(-(10**5000)) == "-1" + "0" * 5000
    assert numbers.cell(10**5000).startswith("1000")


# The decimal beside an exact value: rounded once, right in every digit ------------------------
def decimal_reference(q: Fraction, digits: int) -> Decimal:
    """q to ``digits`` significant digits, ties to even, by :mod:`decimal` at 100 digits (an
    independent computation; no value below is within 10^-90 of a tie unless it is one)."""
    from decimal import ROUND_HALF_EVEN, localcontext

    with localcontext() as ctx:
        ctx.prec, ctx.Emax, ctx.Emin = 100, 10**6, -(10**6)
        x = Decimal(q.numerator) / Decimal(q.denominator)
        if not x:
            return x
        return x.quantize(Decimal(1).scaleb(x.adjusted() - digits + 1), ROUND_HALF_EVEN)


def seeded_fractions(count: int = 3000):
    """Seeded fractions of every kind: ratios of small integers, long decimals, ties at the
    rounding digit (and a hair beside them), huge and tiny ones, negative ones, integers."""
    import random

    rng = random.Random(2026)
    for _ in range(count):
        sign = rng.choice((1, -1))
        kind = rng.randrange(7)
        if kind == 0:
            yield sign * Fraction(rng.randint(1, 10**6), rng.randint(1, 10**6))
        elif kind == 1:
            yield sign * Fraction(rng.randint(1, 10**40), 10 ** rng.randint(0, 45))
        elif kind == 2:  # a tie: 5 right after the kept digits
            yield sign * Fraction(rng.randint(1000, 9999) * 10 + 5, 10 ** rng.randint(0, 12))
        elif kind == 3:  # a hair beside a tie
            tie = Fraction(rng.randint(1000, 9999) * 10 + 5, 10 ** rng.randint(0, 12))
            yield sign * (tie + rng.choice((1, -1)) * tie / 10 ** rng.randint(10, 60))
        elif kind == 4:  # beyond float64's range, both ways
            big = Fraction(rng.randint(1, 10**30), rng.randint(1, 10**30)) * 10 ** rng.randint(
                300, 900)
            yield sign * (big if rng.random() < 0.5 else 1 / big)
        elif kind == 5:
            yield Fraction(sign * rng.randint(0, 10**25))
        else:  # 9.9995…: rounds up to the next power of ten
            yield sign * Fraction(10**rng.randint(4, 30) - rng.randint(1, 5), 10 ** rng.randint(
                0, 40))


@pytest.mark.parametrize("digits", [1, 4, 6, 15])
def test_significant_decimals_are_the_exact_value_rounded_once(digits):
    for q in seeded_fractions():
        want = decimal_reference(q, digits)
        assert numbers.round_significant(q, digits) == Fraction(want), (q, digits)
        text = numbers.significant_text(q, digits)
        assert Decimal(text) == want, (q, digits, text)
        assert numbers.decimal_of_fraction(q, digits) == text
        assert numbers.beside_exact(q, None, digits) == (
            text, numbers.latex_number(text), Fraction(want) == q)


def given_fractions(count=6000, seed=11):
    """Given numbers of every kind fraction_text meets: decimals of up to 30 places, dyadic
    fractions, float64 values of every size, near 1e-6 and 1e21, repeating decimals."""
    rng = random.Random(seed)
    for _ in range(count):
        kind, sign = rng.randrange(7), rng.choice((1, -1))
        if kind == 0:
            yield sign * Fraction(rng.randint(0, 10**18), 10 ** rng.randint(0, 30))
        elif kind == 1:
            yield sign * Fraction(rng.random() * 10.0 ** rng.randint(-320, 300))
        elif kind == 2:
            yield sign * Fraction(rng.randint(1, 99), 2 ** rng.randint(0, 80) * 5 ** rng.randint(
                0, 40))
        elif kind == 3:  # about 1e-6 and 1e21, the ends of a whole decimal
            edge = rng.choice((Fraction(1e-6), Fraction(10**21)))
            yield sign * (edge + Fraction(rng.randint(-9, 9), 10 ** rng.randint(6, 30)))
        elif kind == 4:  # terminating, over 17 digits and over 391
            yield sign * Fraction(rng.randint(1, 10 ** rng.choice((20, 400))), 2 ** rng.randint(
                1, 1400))
        elif kind == 5:
            yield sign * Fraction(rng.randint(1, 10**12), rng.randint(1, 10**6))
        else:
            yield Fraction(sign * rng.randint(0, 10**25))


def test_a_given_number_shows_whole_exactly_when_it_says_so():
    """fraction_text writes a number whole (it reads back as itself, with no exponent) where it
    terminates within 17 digits and lies in [1e-6, 1e21) (or is an integer below 10^21), and
    shows_exactly says so; elsewhere a float64 value's shortest decimal or 6 digits."""
    for q in given_fractions():
        text, exact = numbers.fraction_text(q), numbers.shows_exactly(q)
        whole = "e" not in text and Fraction(text) == q
        if q.denominator > 1:  # an integer's text is whole where it is below 10^21
            assert exact == whole, (q, text)
        with localcontext() as ctx:  # q's significant digits, where it terminates
            ctx.prec = 2000
            digits = len((Decimal(q.numerator) / q.denominator).normalize().as_tuple().digits)
        fits = (numbers.terminating(q) and q and Fraction(1e-6) <= abs(q) < 10**21
                and digits <= 17)
        assert whole == (fits or (q.denominator == 1 and abs(q) < 10**21)), (q, text)
        if not whole:  # a float64 value's shortest decimal, or q to 6 significant digits
            short = 1e-300 < abs(q) < 1e300 and Fraction(float(q)) == q
            want = repr(float(q)).removesuffix(".0") if short else numbers.significant_text(q, 6)
            assert text == want, (q, text)


def test_a_decimal_beyond_floats_or_beside_a_tie_is_rounded_once():
    """A value just below a tie rounds down, whatever its size (no rounding through a float
    or a 9-digit Decimal first, which read 1.23349999…e400 as the tie and showed 1.234e+400)."""
    assert numbers.decimal_of_fraction(Fraction(12335 * 10**396 - 1), 4) == "1.233e+400"
    assert numbers.fraction_text(Fraction(1234565 * 10**23 + 1, 10**30)) == "0.123457"
    assert numbers.significant_text(Fraction(-99996 * 10**400), 4) == "-1e+405"


def test_the_decimal_beside_a_surd_is_certified_in_every_digit():
    """beside_exact of a·√s + b (from Surd.rounded) against mpmath at 100 digits; k ± δ where
    float64 would read the integer k."""
    import random

    import mpmath

    from phongcalc.model.surds import Surd

    rng = random.Random(7)
    ctx = mpmath.MPContext()
    ctx.dps = 100
    for _ in range(1500):
        a = Fraction(rng.randint(-10**9, 10**9) or 1, rng.randint(1, 10**9)) * Fraction(10) ** (
            rng.randint(-30, 30))
        s = rng.choice((2, 3, 5, 6, 7, 10, 11, 13, 57, 1001))
        b = Fraction(rng.randint(-10**6, 10**6), rng.randint(1, 10**6))
        x = Surd({s: a, 1: b}) if b else Surd({s: a})

        def approx(bits, x=x):
            v = x.rounded(bits)
            return v, abs(v) / 2 ** (bits - 1)

        text = numbers.beside_exact(None, approx)[0]
        value = ctx.mpf(a.numerator) / a.denominator * ctx.sqrt(s) + ctx.mpf(b.numerator) / (
            b.denominator)
        v = Fraction(Decimal(ctx.nstr(value, 100, strip_zeros=False)))
        if " " in text:  # k ± δ: v within float64's rounding of the integer k, and not k
            k, op, delta = text.split(" ")
            gap = v - int(k)
            assert abs(gap) <= abs(int(k)) / Fraction(2**52) and op == ("+" if gap > 0 else "−")
            assert Decimal(delta) == decimal_reference(abs(gap), 4), (a, s, b, text)
        else:
            assert Decimal(text) == decimal_reference(v, 4), (a, s, b, text)
    near = Surd({2: Fraction(1, 10**20)}) + Surd.rational(Fraction(3))  # 3 + 1.4142e-20
    assert numbers.beside_exact(None, lambda bits: (near.rounded(bits), Fraction(1, 2**bits)))[
        0] == "3 + 1.414e-20"


def test_a_plain_decimal_is_the_decimal_modules_whole_decimal():
    """plain_decimal (integers, powers of 5 looked up), and exact_decimal at 40 digits, against
    decimal's own division at 2,000 digits, on seeded fractions of every kind of denominator
    (2^a·5^b, with other factors, integers) and magnitude around its limits (10⁻⁶, 10²¹, 391
    digits)."""
    from phongcalc.printers.digits import plain_decimal

    rng = random.Random(20261222)
    for _ in range(4000):
        den = rng.choice((1, 2**rng.randint(0, 1400), 5**rng.randint(0, 420),
                          2**rng.randint(0, 60) * 5**rng.randint(0, 60), 10**rng.randint(0, 30),
                          3 * 10**rng.randint(0, 9), rng.randint(1, 10**6)))
        q = Fraction(rng.choice((-1, 1)) * rng.randint(0, 10 ** rng.randint(0, 420)), den)
        n, d = q.numerator, q.denominator
        with localcontext() as ctx:
            ctx.prec = 2000
            exact = Decimal(n) / d
            text = format(exact, "f")
            digits = len(text.replace("-", "").replace(".", "").lstrip("0"))  # written
            whole = (numbers.terminating(q) and q and Fraction(1, 10**6) <= abs(q) < 10**21
                     and digits <= 391 and Fraction(exact) == q)
            want = (text, digits) if whole else None
        assert plain_decimal(n, d) == want, q
        assert numbers.exact_decimal(q, 40) == (text if whole and digits <= 40 else None), q


def test_a_root_certain_at_once_is_the_40_digit_decimals():
    """root_decimal's quick float64 (digits.float64_root, kept only far from a rounding edge)
    against the rule, √ of the 40-digit quotient in decimal, on seeded fractions: squared
    lengths of six-decimal vectors, any size, and squares of float64 midpoints and their
    neighbours (which the quick path must leave to the rule)."""
    import math

    from phongcalc.printers.digits import float64_root

    def rule(q):
        with localcontext() as ctx:
            ctx.prec = 40
            x = float((Decimal(q.numerator) / Decimal(q.denominator)).sqrt())
        return x if math.isfinite(x) else None

    rng = random.Random(1222)
    cases = [Fraction(sum(rng.randint(-10**6, 10**6) ** 2 for _ in range(3)), 10**12)
             for _ in range(2000)]
    cases += [Fraction(rng.randint(1, 10**30), rng.randint(1, 10**30)) * Fraction(10) ** rng
              .randint(-700, 700) for _ in range(2000)]
    for _ in range(1000):  # (2M ± 1)/2^54 · 2^e: a midpoint of two float64s, squared, ± a hair
        mid = Fraction(2 * rng.randint(2**52, 2**53 - 1) + 1, 2**54) * Fraction(2) ** rng.randint(
            -300, 300)
        cases += [mid * mid, mid * mid * (1 + Fraction(rng.choice((-1, 1)), 10**rng.randint(
            28, 45)))]
    cases += [Fraction(0), Fraction(1, 4), Fraction(4), Fraction(10**700), Fraction(1, 10**700)]
    quick = []
    for q in cases:
        assert numbers.root_decimal(q) == rule(q), q
        quick.append(float64_root(q.numerator, q.denominator) is not None)
    assert sum(quick[:2000]) > 1990  # a squared length's root: at once
