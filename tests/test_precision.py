"""Every precision agrees with exact within its error model; --precision all; start-up imports.

The error model: a mode with unit roundoff u (2^-53 float64, 2^-24 float32, 2^-11 float16,
10^(1−d) for mp:d) computes I_unclamped to within a small multiple of u times the size of the
terms, plus n·u times the specular term (x^n amplifies a relative error of x n-fold).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from phongcalc.answers.bench import compare_modes, hard_cases, point_p
from phongcalc.cli import app
from phongcalc.errors import PhongError
from phongcalc.input.toml import load_problem
from phongcalc.model.engine import shade

ROOT = Path(__file__).resolve().parents[1]
UNIT_ROUNDOFF = {"float64": 2.0**-53, "float32": 2.0**-24, "float16": 2.0**-11}
MODES = ("mp:50", "mp:20", "float64", "float32", "float16")


def unit_roundoff(mode: str) -> float:
    return UNIT_ROUNDOFF[mode] if mode in UNIT_ROUNDOFF else 10.0 ** (1 - int(mode[3:]))


def lecture_problems():
    problems = []
    for path in sorted((ROOT / "problems").glob("q*.toml")):
        try:
            problems.append(load_problem(path))
        except PhongError:
            continue  # a sweep or sphere file, not one point
    return problems


def bound(problem, mode: str) -> float:
    exact = shade(problem, "exact")
    size = max(1.0, *(abs(float(x)) for x in exact.arith.to_float(exact.I_unclamped)))
    spec = max(abs(float(x)) for x in exact.arith.to_float(exact.specular))
    return 16 * unit_roundoff(mode) * (size + float(problem.n) * spec)


@pytest.mark.parametrize("problem", lecture_problems(), ids=lambda p: Path(p.path).stem)
def test_every_mode_agrees_with_exact_within_its_error_model(problem):
    exact = shade(problem, "exact")
    for row in compare_modes(problem, MODES, repeats=1, exact_shading=exact):
        assert row.failure is None, row
        assert row.error <= bound(problem, row.mode), (row.mode, row.error)


def test_point_p_float16_costs_accuracy_and_exact_costs_nothing_in_error():
    # Lecture Q8: I_unclamped = 0.62 + 3√2/10 ≈ 1.04426 per red and green channel.
    rows = {r.mode: r for r in compare_modes(point_p(), repeats=1)}
    assert rows["exact"].error == 0
    assert rows["exact"].I_unclamped[0] == pytest.approx(0.62 + 0.3 * 2**0.5, abs=1e-15)
    assert rows["float16"].error > rows["float32"].error > rows["float64"].error
    assert rows["float16"].error > 1e-5  # float16 visibly off: 2^-11 ≈ 5e-4 per step
    assert rows["float64"].error < 1e-15


def test_hard_cases_in_float64_are_as_accurate_as_easy_ones():
    # The stability issue's inputs (×1e200, ×1e-200, grazing, n = 1e18 at the mirror).
    for case in hard_cases():
        exact = shade(case.problem, "exact")
        (row,) = compare_modes(case.problem, ("float64",), repeats=1, exact_shading=exact)
        assert row.error < 1e-15, case.name


def test_float16_says_it_cannot_hold_n_1e18():
    mirror = hard_cases()[-1].problem
    (row,) = compare_modes(mirror, ("float16",), repeats=1)
    assert row.failure and "float16 cannot represent the exponent" in row.failure


runner = CliRunner()


def test_solve_precision_all_prints_one_row_per_mode():
    result = runner.invoke(app, ["solve", str(ROOT / "problems/q08-point-p.toml"), "-p", "all"])
    assert result.exit_code == 0, result.output
    for mode in ("exact", "mp:50", "float64", "float32", "float16"):
        assert mode in result.output
    assert "Traceback" not in result.output and "nan" not in result.output.lower()


def test_solve_precision_all_as_json():
    path = str(ROOT / "problems/q08-point-p.toml")
    result = runner.invoke(app, ["solve", path, "-p", "all", "-f", "json"])
    assert result.exit_code == 0, result.output
    (doc,) = json.loads(result.output)
    modes = {m["mode"]: m for m in doc["modes"]}
    assert modes["exact"]["error"] == 0 and modes["float16"]["error"] > 0
    assert all(m["seconds"] > 0 for m in modes.values())


def test_eval_precision_all():
    flags = "--I-a 0.2 --k-a 0.6,0.6,0 --k-d 0.6,0.6,0 --k-s 0.5,0.5,0 --n 50 --N -2,0,2 --V 0,0,10"
    result = runner.invoke(app, ["eval", *flags.split(), "--light", "I_L=1 L=-10,0,0", "-p", "all"])
    assert result.exit_code == 0, result.output
    assert "float16" in result.output


# mp:D of any D: every digit shown is right, at most 20 of them, and the derivation says so ----
def decimal_of_mpf(x, digits: int) -> str:
    """An mpf's decimal to ``digits`` significant digits, by the standard library's decimal
    from its exact mantissa and exponent (not mpmath's printer)."""
    from decimal import Context, Decimal

    sign, man, exp, _ = x._mpf_
    ctx = Context(prec=digits + 30, Emin=-(10**9), Emax=10**9)
    exact = ctx.multiply(Decimal(man), ctx.power(Decimal(2), exp))
    text = format(Context(prec=digits).plus(exact), "e")  # 8.73903…e-4402
    mantissa, e = text.split("e")
    return ("-" if sign else "") + mantissa.rstrip("0").rstrip(".") + "e" + e


@pytest.mark.parametrize("fmt", ["text", "markdown", "latex", "json"])
def test_mp_digits_past_pythons_limit_print_every_value_in_every_format(fmt):
    """Point P at mp:4400: R̂'s x component is a rounding residue near 2^-14619; mpmath's
    own nstr of such a 14,620-bit number writes a 4,400-digit integer (Python refuses it).
    Every format prints, R̂ to the 20 digits its mantissa gives, I_unclamped to 20 digits of
    the lecture's 31/50 + 3√2/10 (tests/oracle.py)."""
    import oracle

    result = runner.invoke(app, ["solve", str(ROOT / "problems/q08-point-p.toml"),
                                 "-p", "mp:4400", "-f", fmt])
    assert result.exit_code == 0, result.output
    assert "Traceback" not in result.output
    residue = shade(load_problem(ROOT / "problems/q08-point-p.toml"), "mp:4400").lights[0].R_hat[0]
    assert residue != 0 and -14700 < residue.context.mag(residue) < -14000  # 10^-4402
    digits = decimal_of_mpf(residue, 20)
    with oracle.mp.workdps(40):
        I = oracle.mp.nstr(oracle.mp.mpf("0.62") + 3 * oracle.mp.sqrt(2) / 10, 20)
    out = " ".join(result.stdout.split())
    if fmt == "json":
        (doc,) = json.loads(result.stdout)
        R = next(s for s in doc["steps"] if s["key"] == "R_hat")
        assert R["text"].startswith(f"⟨{digits}, 0, 1⟩"[:-6]) and R["rounded"]
        assert doc["notes"] == [
            "mp:4400 computes with 4400 significant digits; each value is shown to 20 of them "
            "(≈ where that rounds it), and an error stated is that of the digits shown."]
        assert next(s for s in doc["steps"] if s["key"] == "I")["args"]["I_unclamped"][
            "text"].startswith(f"[{I}, ")
    elif fmt in ("latex", "markdown"):  # numbers in math: 8.739… \times 10^{-4402}
        mantissa, e = digits.split("e")
        assert rf"{mantissa} \times 10^{{{int(e)}}}" in out
        assert out.count("computes with 4400 significant digits") == 1
    else:
        assert digits in out and f"[{I}, {I}, 0]" in out
        assert out.count("computes with 4400 significant digits") == 1


def test_mp_digits_up_to_twenty_need_no_note():
    """mp:20 shows every digit it computes with: no note; mp:80 says once that it shows 20."""
    from phongcalc.api import solve

    assert solve(ROOT / "problems/q08-point-p.toml", "mp:20").notes == ()
    d = solve(ROOT / "problems/q08-point-p.toml", "mp:80")
    assert len(d.notes) == 1 and d.notes[0].startswith("mp:80 computes with 80 significant")
    N_hat = d.value("N_hat")  # ⟨−1/√2, 0, 1/√2⟩, shown to 20 digits (the error beside it)
    assert N_hat.rounded and N_hat.text == "⟨-0.7071067811865475244, 0, 0.7071067811865475244⟩"
    V_hat = d.value("V_hat")  # ⟨0, 0, 1⟩ is the mp:80 value itself: no ≈
    assert V_hat.text == "⟨0, 0, 1⟩" and not V_hat.rounded


def imported_by(*args: str) -> list[str]:
    """Which heavy modules a whole ``phongcalc ARGS`` process imports."""
    code = (
        "import sys, atexit\n"
        "atexit.register(lambda: print(' '.join(m for m in ('sympy', 'matplotlib') "
        "if m in sys.modules), file=sys.stderr))\n"
        f"sys.argv = ['phongcalc', *{list(args)!r}]\n"
        "from phongcalc.cli import main\n"
        "main()\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    return done.stderr.strip().splitlines()[-1].split() if done.stderr.strip() else []


def test_help_and_a_float64_answer_import_neither_sympy_nor_matplotlib():
    assert imported_by("--help") == []
    float64 = imported_by("solve", "problems/q08-point-p.toml", "-f", "json", "-p", "float64")
    assert float64 == []
    assert imported_by("solve", "problems/q08-point-p.toml") == []  # exact: phongcalc.model.surds


def test_bench_as_json_and_plot(tmp_path):
    # A small run: no random points, one tiny image, one repeat (timings are not checked).
    png = tmp_path / "trade-off.png"
    args = ["bench", "--random", "0", "--sizes", "16", "--repeats", "1", "--plot", str(png)]
    result = runner.invoke(app, [*args, "--format", "json", "--problems", str(ROOT / "problems")])
    assert result.exit_code == 0, result.output
    doc = json.loads(result.output)
    modes = {m["mode"]: m for m in doc["modes"]}
    assert set(modes) == {"exact", "mp:50", "mp:20", "float64", "float32", "float16"}
    assert modes["exact"]["worst_error"] == 0
    assert modes["float64"]["worst_error"] < 1e-15 < modes["float16"]["worst_error"]
    assert modes["float16"]["failures"]  # n = 1e18 does not fit in float16, and it says so
    assert {t["path"] for t in doc["throughput"]} >= {"shade_image float32"}
    assert doc["machine"]["numpy"] and doc["machine"]["cpu"]
    robust = {s["case"]: s for s in doc["stability"]}
    assert all(s["robust_error"] < 1e-15 for s in robust.values())
    assert robust["P, vectors ×1e-200"]["obvious_error"] is None  # NaN in the obvious code
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
