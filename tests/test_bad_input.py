"""Bad input never turns into a colour: one line naming the place and the fix, exit status 2.

Each bad input is given twice where it can be, in a problem file and as ``phongcalc eval``
flags, and both get the same message after their own location (``FILE: [geometry] "N"`` and
``--N``). The base scene is the lecture's point P (question 8).
"""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from conftest import ROOT
from phongcalc.cli import app

runner = CliRunner()
POINT_P = (ROOT / "problems" / "q08-point-p.toml").read_text()
FLAGS = {
    "--I-a": "0.2",
    "--k-a": "0.6,0.6,0",
    "--k-d": "0.6,0.6,0",
    "--k-s": "0.5,0.5,0",
    "--n": "50",
    "--N": "-2,0,2",
    "--V": "0,0,10",
    "--light": "I_L=1,1,1 L=-10,0,0",
}
LINES = {  # the line of q08-point-p.toml each flag stands for
    "--I-a": "I_a = [0.2, 0.2, 0.2]",
    "--k-d": "k_d = [0.6, 0.6, 0]",
    "--n": "n = 50",
    "--N": "N = [-2, 0, 2]",
    "--V": "V = [0, 0, 10]",
}
PLACES = {
    "--I-a": '[ambient] "I_a"',
    "--k-d": '[material] "k_d"',
    "--n": '[material] "n"',
    "--N": '[geometry] "N"',
    "--V": '[geometry] "V"',
}

# (flag, value as TOML, value as a flag, what follows the place in the message)
BOTH = [
    ("--N", "[0, 0, 0]", "0,0,0", "has zero length; give a nonzero surface normal."),
    ("--N", "[-0.0, 0.0, -0.0]", "-0.0,0,-0", "has zero length; give a nonzero surface normal."),
    ("--V", "[0, -0.0, 0]", "0,-0.0,0", "has zero length; give a nonzero view direction."),
    ("--N", "[nan, 0, 2]", "nan,0,2", "[0] is NaN; give a finite number."),
    ("--N", "[-2, inf, 2]", "-2,inf,2", "[1] is Infinity; give a finite number."),
    ("--N", "[-2, 0, -inf]", "-2,0,-inf", "[2] is -Infinity; give a finite number."),
    ("--N", "[-2, 0]", "-2,0", "is a list of 2; give surface normal as [x, y, z]."),
    ("--N", "[-2, 0, 2, 1]", "-2,0,2,1", "is a list of 4; give surface normal as [x, y, z]."),
    ("--N", '["a", 0, 2]', "a,0,2", '[0] is the string "a"; give a number.'),
    ("--n", "-1", "-1", "is negative; give a shininess exponent n ≥ 0."),
    ("--n", "-0.5", "-0.5", "is negative; give a shininess exponent n ≥ 0."),
    ("--n", "nan", "nan", "is NaN; give a finite number."),
    ("--n", "inf", "inf", "is Infinity; give a finite number."),
    ("--n", "-inf", "-inf", "is -Infinity; give a finite number."),
    ("--n", '"fifty"', "fifty", 'is the string "fifty"; give a shininess exponent n ≥ 0.'),
    (
        "--n",
        "1e1001",
        "1e1001",
        "is of order 1E+1001, beyond 1E±400; give a number of a size phongcalc can work with.",
    ),
    (
        "--N",
        "[-2, 0, 1e-401]",
        "-2,0,1e-401",
        "[2] is of order 1E-401, beyond 1E±400; give a number of a size phongcalc can work with.",
    ),
    ("--n", "0." + "1" * 101, "0." + "1" * 101, "has 101 significant digits; give at most 100."),
    (
        "--k-d",
        "[0.6, 0.6]",
        "0.6,0.6",
        "is a list of 2; give a reflection coefficient as [r, g, b] or one number for grey.",
    ),
    (
        "--k-d",
        "[0.6, 0.6, 0, 1]",
        "0.6,0.6,0,1",
        "is a list of 4; give a reflection coefficient as [r, g, b] or one number for grey.",
    ),
    (
        "--k-d",
        '"shiny"',
        "shiny",
        'is the string "shiny"; give a reflection coefficient as [r, g, b] or one number for grey.',
    ),
    (
        "--k-d",
        "[0.6, -0.6, 0]",
        "0.6,-0.6,0",
        "is negative; give a reflection coefficient of 0 or more in every channel.",
    ),
    ("--k-d", "[0.6, inf, 0]", "0.6,inf,0", "[1] is Infinity; give a finite number."),
    ("--k-d", "nan", "nan", "is NaN; give a finite number."),
    (
        "--I-a",
        "-0.2",
        "-0.2",
        "is negative; give an ambient intensity of 0 or more in every channel.",
    ),
    ("--I-a", "[0.2, 0.2, inf]", "0.2,0.2,inf", "[2] is Infinity; give a finite number."),
]


def solve_file(tmp_path, text, *extra):
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    return path, runner.invoke(app, ["solve", str(path), "-p", "float64", *extra])


def eval_flags(**changes):
    args = ["eval", "-p", "float64"]
    for flag, value in {**FLAGS, **changes}.items():
        if value is not None:
            args += [flag, value]
    return runner.invoke(app, args, prog_name="phongcalc")


def assert_refused(result, message):
    assert result.exit_code == 2, result.output
    assert result.stderr.splitlines() == [message]
    assert result.stdout == ""
    assert "Traceback" not in result.output


@pytest.mark.parametrize(("flag", "toml", "text", "rest"), BOTH, ids=lambda x: str(x)[:24])
def test_a_bad_value_gets_the_same_message_in_a_file_and_as_a_flag(
    tmp_path, flag, toml, text, rest
):
    line = LINES[flag]
    key = line.split(" = ")[0]
    path, result = solve_file(tmp_path, POINT_P.replace(line, f"{key} = {toml}", 1))
    sep = "" if rest.startswith("[") else " "
    assert_refused(result, f"{path}: {PLACES[flag]}{sep}{rest}")
    assert_refused(eval_flags(**{flag: text}), f"{flag}{sep}{rest}")


LIGHT_BOTH = [
    (
        "L = [0, -0.0, 0]",
        "I_L=1,1,1 L=0,-0.0,0",
        '"L" has zero length; give a nonzero light direction.',
    ),
    ("L = [nan, 0, 0]", "I_L=1,1,1 L=nan,0,0", '"L"[0] is NaN; give a finite number.'),
    (
        "L = [-10, 0, 0, 0]",
        "I_L=1,1,1 L=-10,0,0,0",
        '"L" is a list of 4; give light direction as [x, y, z].',
    ),
    (
        "I_L = [1, -1, 1]",
        "I_L=1,-1,1 L=-10,0,0",
        '"I_L" is negative; give a light intensity of 0 or more in every channel.',
    ),
    ("I_L = [1, 1, inf]", "I_L=1,1,inf L=-10,0,0", '"I_L"[2] is Infinity; give a finite number.'),
    (
        "I_L = [1, 1]",
        "I_L=1,1 L=-10,0,0",
        '"I_L" is a list of 2; give a light intensity as [r, g, b] or one number for grey.',
    ),
    (
        'I_L = "white"',
        "I_L=white L=-10,0,0",
        '"I_L" is the string "white"; give a light intensity as [r, g, b] or one number for grey.',
    ),
    (
        "I_L = [1, 1, 1]\nIl = 2",
        "I_L=1,1,1 L=-10,0,0 Il=2",
        'unknown key "Il"; expected one of '
        '"I_L", "L", "position", "attenuation", "spot_direction", "spot_cutoff", "spot_exponent", '
        '"in_shadow".',
    ),
]


@pytest.mark.parametrize(("toml", "text", "rest"), LIGHT_BOTH, ids=lambda x: str(x)[:24])
def test_a_bad_light_gets_the_same_message_in_a_file_and_as_a_flag(tmp_path, toml, text, rest):
    line = "L = [-10, 0, 0]" if toml.startswith("L") else "I_L = [1, 1, 1]"
    path, result = solve_file(tmp_path, POINT_P.replace(line, toml, 1))
    assert_refused(result, f"{path}: [[lights]][0] {rest}")
    assert_refused(eval_flags(**{"--light": text}), f"--light 1 {rest}")


def test_a_zero_view_direction_is_refused_even_without_lights(tmp_path):
    text = POINT_P.split("[[lights]]")[0] + "[geometry]\nN = [0, 0, 1]\nV = [0, 0, 0]\n"
    path, result = solve_file(tmp_path, text)
    assert_refused(
        result, f'{path}: [geometry] "V" has zero length; give a nonzero view direction.'
    )
    result = runner.invoke(
        app,
        [
            "eval",
            "--I-a",
            "0.2",
            "--k-a",
            "1",
            "--k-d",
            "1",
            "--k-s",
            "1",
            "--n",
            "1",
            "--N",
            "0,0,1",
            "--V",
            "0,0,0",
        ],
    )
    assert_refused(result, "--V has zero length; give a nonzero view direction.")


@pytest.mark.parametrize(
    ("old", "new", "rest"),
    [
        (
            'title = "Colour of point P"',
            'title = "x"\nmodel = "lambert"',
            '[problem] "model" is the string "lambert"; choose one of "phong", "blinn-phong".',
        ),
        (
            "n = 50",
            "n = 50\nshininess = 3",
            '[material] unknown key "shininess"; expected one of "k_a", "k_d", "k_s", "n".',
        ),
        (
            "[ambient]",
            "[ambiant]\nI_a = 1\n[ambient]",
            'unknown section "[ambiant]"; expected one of "problem", "ambient", "material", '
            '"lights", "geometry", "expected", "sweep", "sphere", "occluders".',
        ),
        ("n = 50", "", '[material] is missing "n"; add it.'),
        ("I_L = [1, 1, 1]", "", '[[lights]][0] is missing "I_L"; add the light\'s colour.'),
        ("N = [-2, 0, 2]", "", '[geometry] is missing "N"; add the surface normal.'),
        (
            "N = [-2, 0, 2]",
            "N = []",
            '[geometry] "N" is a list of 0; give surface normal as [x, y, z].',
        ),
        (
            "k_d = [0.6, 0.6, 0]",
            "k_d = []",
            '[material] "k_d" is a list of 0; give a reflection '
            "coefficient as [r, g, b] or one number for grey.",
        ),
        (
            "n = 50",
            "n = = 50",
            "TOML syntax error: Invalid value (at line 16, column 5); fix the syntax there.",
        ),
        (
            "k_s = [0.5, 0.5, 0]",
            "k_s = [0.5, 0.5, 0",
            "TOML syntax error: Unclosed array (at line 16, column 1); fix the syntax there.",
        ),
        (
            "n = 50",
            "n = " + "1" * 5000,
            "a number is too long or too large to read; give numbers of a workable size.",
        ),
    ],
    ids=lambda x: str(x)[:20],
)
def test_a_bad_file_names_the_place_and_the_fix(tmp_path, old, new, rest):
    assert old in POINT_P
    path, result = solve_file(tmp_path, POINT_P.replace(old, new, 1))
    assert_refused(result, f"{path}: {rest}")


def test_a_missing_file_a_folder_and_a_non_utf8_file(tmp_path):
    assert_refused(
        runner.invoke(app, ["solve", str(tmp_path / "nope.toml")]),
        f"{tmp_path / 'nope.toml'}: no such file; check the path.",
    )
    assert_refused(
        runner.invoke(app, ["solve", str(tmp_path)]),
        f"{tmp_path}: is a directory; give a .toml problem file.",
    )
    latin1 = tmp_path / "latin1.toml"
    latin1.write_bytes('[problem]\ntitle = "Colour, Farbe, Gr\xfcn"\n'.encode("latin-1"))
    assert_refused(
        runner.invoke(app, ["solve", str(latin1)]),
        f"{latin1}: not UTF-8 (byte 36); save the file as UTF-8 text.",
    )


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"--n": None}, "phongcalc eval: Missing option '--n'; see phongcalc eval --help."),
        (
            {"--model": "lambert"},
            '--model is the string "lambert"; choose one of "phong", "blinn-phong".',
        ),
        (
            {"--light": "I_L=1,1,1"},
            '--light 1 needs exactly one of "L" and "position"; add "L" '
            '(toward the light) or "position".',
        ),
        ({"--light": "I_L=1 I_L=2 L=0,0,1"}, '--light 1 "I_L" is given twice; give it once.'),
        (
            {"--light": "bright"},
            '--light 1 has "bright", not key=value; write e.g. "I_L=1,1,1 L=0,0,1".',
        ),
        ({"--N": "1,,2"}, '--N has an empty component in "1,,2"; give x,y,z.'),
        ({"--n": "sNaN"}, "--n is NaN; give a finite number."),
    ],
    ids=lambda x: str(x)[:24],
)
def test_bad_flags_that_have_no_file_twin(changes, message):
    assert_refused(eval_flags(**changes), message)


@pytest.mark.parametrize("how", ["file", "flags"])
def test_a_coefficient_above_one_is_allowed_with_a_one_line_warning(tmp_path, how):
    if how == "file":
        text = POINT_P.replace("k_d = [0.6, 0.6, 0]", "k_d = [0.6, 1.5, 0]")
        text = text[: text.index("[expected]")]  # its answer is no longer point P's (exit 1)
        path, result = solve_file(tmp_path, text, "-f", "json")
        place = f'{path}: [material] "k_d"'
    else:
        result = eval_flags(**{"--k-d": "0.6,1.5,0", "-f": "json"})
        place = "--k-d"
    assert result.exit_code == 0, result.output
    assert result.stderr.splitlines() == [
        f"warning: {place} is above 1 in a channel: the surface gives out more light than it "
        "receives."
    ]
    assert result.stdout.lstrip().startswith("[")  # the JSON on stdout stays clean
