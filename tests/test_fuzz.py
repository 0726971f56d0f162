"""Fuzz: generated problem files and flag strings give a result or one clean error, never a
traceback, and never a NaN or an infinity in the output.

The generator starts from the shape of a valid problem (the lecture's point P) and spoils it
at random: extreme numbers (5e-324, 1.8e308, 1e400, -0.0), NaN and infinities, strings, lists
of the wrong length, booleans, unknown and missing keys, a broken line of TOML. Every outcome
must be exit status 0 with finite JSON, or the bad-input contract of ``tests/test_bad_input.py``
(exit status 2, one located line on stderr).
"""

from __future__ import annotations

import json
import math
import os
import re

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from phongcalc.cli import app
from test_bad_input import UNLOCATED, located, refused

runner = CliRunner()
# Examples per property: 30 in the suite (under its two minutes; new ones every run);
# PHONGCALC_FUZZ_EXAMPLES=2000 for a long hunt.
EXAMPLES = int(os.environ.get("PHONGCALC_FUZZ_EXAMPLES", "30"))

# Valid numbers, extreme ones among them, and the spoilers; a field is spoiled one time in 20.
GOOD = [
    "0",
    "-0.0",
    "1",
    "0.6",
    "0.2",
    "2",
    "50",
    "1e18",
    "1e-6",
    "5e-324",
    "1.8e308",
    "1e300",
    "-1e-300",
    "65504",
    "70000",
    "1e400",
    "3",
]
BAD = ["-1", "nan", "inf", "-inf", "1e1001"]
JUNK = ['"text"', "true", "[]", "[1, 2]", "[1, 2, 3, 4]", "{ a = 1 }", '["1", 2, 3]', "[[1]]"]
NUMBERS = GOOD + BAD


def spoiled(good):
    """Mostly ``good``, one time in 20 a spoiler."""
    bad = st.one_of(st.sampled_from(BAD), st.sampled_from(JUNK))
    return st.integers(0, 19).flatmap(lambda k: bad if k == 19 else good)


def toml_list(xs):
    return "[" + ", ".join(xs) + "]"


MODERATE = ["0.6", "1", "0.2", "0", "-0.0", "2", "50", "3", "1e-6", "5e-324"]
EXTREME = ["65504", "70000", "1e18", "1e300", "1.8e308", "1e400"]  # beyond float16 ... float64
colour_number = st.sampled_from(MODERATE * 4 + EXTREME)
colour = spoiled(
    st.one_of(colour_number, st.lists(colour_number, min_size=3, max_size=3).map(toml_list))
)
vector = spoiled(st.lists(st.sampled_from(GOOD), min_size=3, max_size=3).map(toml_list))
exponent = spoiled(colour_number)
PRECISION = st.sampled_from(["float64", "float32", "float16", "mp:20", "exact"])


def finite_json(obj) -> bool:
    if isinstance(obj, float):
        return math.isfinite(obj)
    if isinstance(obj, dict):
        return all(finite_json(v) for v in obj.values())
    if isinstance(obj, list):
        return all(finite_json(v) for v in obj)
    return True


def assert_clean(result, *paths):
    """Exit 0 with finite JSON, or the bad-input contract (the line at a path or a flag)."""
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise AssertionError(f"uncaught {result.exception!r}") from result.exception
    assert "Traceback" not in result.output
    assert result.exit_code in (0, 2), result.output
    if result.exit_code == 2:
        line = refused(result, quiet_stdout=False, warnings=True)
        assert located(line, paths) or any(re.match(u, line) for u in UNLOCATED), line
    else:
        lines = [line for line in result.stderr.splitlines() if not line.startswith("warning: ")]
        assert lines == [], result.stderr
    if result.stdout.strip():
        assert finite_json(json.loads(result.stdout)), result.stdout


@st.composite
def problem_files(draw):
    """TOML text: point P's shape, with values drawn from the spoiled pool."""
    model = draw(st.sampled_from(['"phong"', '"blinn-phong"'] * 9 + ['"lambert"']))
    lines = [
        "[problem]",
        'title = "fuzz"',
        f"model = {model}",
        f"gate_specular = {draw(st.sampled_from(['true', 'false'] * 9 + ['0']))}",
        "[ambient]",
        f"I_a = {draw(colour)}",
        "[material]",
    ]
    for key in ("k_a", "k_d", "k_s"):
        lines.append(f"{key} = {draw(colour)}")
    lines.append(f"n = {draw(exponent)}")
    for _ in range(draw(st.integers(0, 3))):
        lines += ["[[lights]]", f"I_L = {draw(colour)}", f"L = {draw(vector)}"]
        if draw(st.integers(0, 9)) == 9:
            lines.append(
                draw(
                    st.sampled_from(
                        ["Il = 1", "in_shadow = true", "position = [0, 0, 1]", "spot_cutoff = 30"]
                    )
                )
            )
    lines += ["[geometry]", f"N = {draw(vector)}", f"V = {draw(vector)}"]
    if draw(st.integers(0, 14)) == 14:  # drop a line, or break one
        del lines[draw(st.integers(0, len(lines) - 1))]
    if draw(st.integers(0, 14)) == 14:
        lines.insert(
            draw(st.integers(0, len(lines))), draw(st.sampled_from(["x = = 1", "[", "N ="]))
        )
    return "\n".join(lines) + "\n"


@settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(problem_files(), PRECISION)
def test_generated_problem_files_give_a_result_or_a_clean_error(tmp_path, text, precision):
    path = tmp_path / "fuzz.toml"
    path.write_text(text, encoding="utf-8")
    assert_clean(runner.invoke(app, ["solve", str(path), "-f", "json", "-p", precision]), path)


def flag(good):
    """A flag's text: mostly good, now and then junk or an arbitrary short string."""
    junk = st.one_of(
        st.sampled_from(BAD), st.text(alphabet="0123456789.,-e+nainf xyz_", max_size=9)
    )
    return st.integers(0, 19).flatmap(lambda k: junk if k == 19 else good)


flag_colour = flag(
    st.one_of(colour_number, st.lists(colour_number, min_size=3, max_size=3).map(",".join))
)
flag_vector = flag(st.lists(st.sampled_from(GOOD), min_size=3, max_size=3).map(",".join))
FLAG_KINDS = {
    "--I-a": flag_colour,
    "--k-a": flag_colour,
    "--k-d": flag_colour,
    "--k-s": flag_colour,
    "--n": flag(colour_number),
    "--N": flag_vector,
    "--V": flag_vector,
}


@st.composite
def flag_lists(draw):
    args = ["eval"]
    for name, kind in FLAG_KINDS.items():
        if draw(st.integers(0, 39)):  # now and then a flag is left out
            args += [name, draw(kind)]
    for _ in range(draw(st.integers(0, 2))):
        light = f"I_L={draw(flag_colour)} L={draw(flag_vector)}"
        if draw(st.integers(0, 5)) == 0:
            light += " " + draw(
                st.sampled_from(["Il=1", "in_shadow=true", "position=1,0,0", "L=1"])
            )
        args += ["--light", light]
    if draw(st.booleans()):
        args += ["--model", draw(st.sampled_from(["phong", "blinn-phong", "lambert"]))]
    return args


@settings(max_examples=EXAMPLES, deadline=None)
@given(flag_lists(), PRECISION)
def test_generated_flags_give_a_result_or_a_clean_error(args, precision):
    assert_clean(runner.invoke(app, [*args, "-f", "json", "-p", precision], prog_name="phongcalc"))
