"""Bad input never turns into a colour: one located line on stderr, exit status 2, no traceback.

The contract is :func:`refused`, in one place: exit 2; exactly one line on stderr, which starts
with where the fault is (a file, ``FILE:LINE``, ``<stdin>``, an option or the command) and holds
the words given; no traceback and no exception but the CLI's own exit; nothing on stdout. Every
command's bad input is checked here, in three parts:

1. values and sections of a problem file and their ``phongcalc eval`` twins, which get the same
   message after their own location (``FILE: [geometry] "N"`` and ``--N``);
2. ``TABLE`` in ``tests/test_bad_input_table.py``, one row per bad input of every other kind
   (options out of range, numbers quoted as typed, malformed answers and class CSVs, files that
   are no regular file or not UTF-8, values beyond what float32/float64 or memory can hold,
   typos, each command's own bad arguments);
3. a few cases with a follow-up (the other files still listed, the memory bound).

The base scene is the lecture's point P (question 8): I = [1, 1, 0], I_unclamped = 1.04 (the
notes round N̂·L̂ = 1/√2 to 0.7); the sweep is question 9's, the sphere s03 (question 3).
``tests/test_fuzz.py`` feeds generated bad input through the same CLI.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import pytest
from typer.testing import CliRunner

from conftest import ROOT
from phongcalc.cli import app

runner = CliRunner()
POINT_P = "problems/q08-point-p.toml"
SWEEP = "problems/q09-grey-world-sweep.toml"
SPHERE = "problems/s03-sphere-darkest.toml"
DATA = Path(__file__).parent / "data"
POINT_P_TEXT = (ROOT / POINT_P).read_text(encoding="utf-8")
NUL = "NUL bytes: UTF-16 without a byte-order mark?"
# The arithmetic's range errors start with a precision's name, not with a place (known fault).
UNLOCATED = (r"(float16|float32|float64|mp:\d+)\b",)


def refused(result, *pieces, line=None, quiet_stdout=True, warnings=False):
    """The bad-input contract; returns the one line (see the module's docstring).

    ``warnings``: lines of "warning: …" may come before it (the fuzz's scenes warn at random).
    """
    assert result.exit_code == 2, (result.exit_code, result.stdout, result.stderr)
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    lines = result.stderr.splitlines()
    if warnings:
        lines = [x for x in lines if not x.startswith("warning: ")]
    assert len(lines) == 1, lines
    [got] = lines
    if line is not None:
        assert got == line, (got, line)
    for piece in pieces:
        assert piece in got, (piece, got)
    assert "Traceback" not in result.stdout + result.stderr
    if quiet_stdout:
        assert result.stdout == "", result.stdout
    return got


def finished(proc):
    """A finished process as refused() reads a CliRunner result (its exit, stdout, stderr)."""
    return SimpleNamespace(exit_code=proc.returncode, exception=None, stdout=proc.stdout,
                           stderr=proc.stderr)


def located(line: str, paths) -> bool:
    """The line starts with a place: a path given, stdin, an option or the command."""
    places = [f"{p}:" for p in paths] + ["<stdin>:", "--", "phongcalc", "render:"]
    return any(line.startswith(place) for place in places)


# Neither a forced terminal nor a forced width from the environment the tests run in.
PLAIN = {"FORCE_COLOR": None, "TTY_COMPATIBLE": None, "NO_COLOR": None, "COLUMNS": None}


def run(*args, stdin=None):
    return runner.invoke(app, [str(a) for a in args], input=stdin, prog_name="phongcalc",
                         env=PLAIN)


# 1. A problem file's values and sections, and their eval twins ---------------------------------
FLAGS = {"--I-a": "0.2", "--k-a": "0.6,0.6,0", "--k-d": "0.6,0.6,0", "--k-s": "0.5,0.5,0",
         "--n": "50", "--N": "-2,0,2", "--V": "0,0,10", "--light": "I_L=1,1,1 L=-10,0,0"}
LINES = {  # the line of q08-point-p.toml each flag stands for, and its place in messages
    "--I-a": ("I_a = [0.2, 0.2, 0.2]", '[ambient] "I_a"'),
    "--k-d": ("k_d = [0.6, 0.6, 0]", '[material] "k_d"'),
    "--n": ("n = 50", '[material] "n"'),
    "--N": ("N = [-2, 0, 2]", '[geometry] "N"'),
    "--V": ("V = [0, 0, 10]", '[geometry] "V"'),
}
COEFFICIENT = "give a reflection coefficient as [r, g, b] or one number for grey."
SIZE = "give a number of a size phongcalc can work with."
NORMAL = "give surface normal as [x, y, z]."
# (flag, value as TOML, value as a flag, what follows the place in the message)
BOTH = [
    ("--N", "[0, 0, 0]", "0,0,0", "has zero length; give a nonzero surface normal."),
    ("--N", "[-0.0, 0.0, -0.0]", "-0.0,0,-0", "has zero length; give a nonzero surface normal."),
    ("--V", "[0, -0.0, 0]", "0,-0.0,0", "has zero length; give a nonzero view direction."),
    ("--N", "[nan, 0, 2]", "nan,0,2", "[0] is NaN; give a finite number."),
    ("--N", "[-2, inf, 2]", "-2,inf,2", "[1] is Infinity; give a finite number."),
    ("--N", "[-2, 0, -inf]", "-2,0,-inf", "[2] is -Infinity; give a finite number."),
    ("--N", "[-2, 0]", "-2,0", f"is a list of 2; {NORMAL}"),
    ("--N", "[-2, 0, 2, 1]", "-2,0,2,1", f"is a list of 4; {NORMAL}"),
    ("--N", '["a", 0, 2]', "a,0,2", '[0] is the string "a"; give a number.'),
    ("--n", "-1", "-1", "is negative; give a shininess exponent n ≥ 0."),
    ("--n", "-0.5", "-0.5", "is negative; give a shininess exponent n ≥ 0."),
    ("--n", "nan", "nan", "is NaN; give a finite number."),
    ("--n", "inf", "inf", "is Infinity; give a finite number."),
    ("--n", "-inf", "-inf", "is -Infinity; give a finite number."),
    ("--n", '"fifty"', "fifty", 'is the string "fifty"; give a shininess exponent n ≥ 0.'),
    ("--n", "1e1001", "1e1001", f"is of order 1E+1001, beyond 1E±400; {SIZE}"),
    ("--N", "[-2, 0, 1e-401]", "-2,0,1e-401", f"[2] is of order 1E-401, beyond 1E±400; {SIZE}"),
    ("--n", "0." + "1" * 101, "0." + "1" * 101, "has 101 significant digits; give at most 100."),
    ("--k-d", "[0.6, 0.6]", "0.6,0.6", f"is a list of 2; {COEFFICIENT}"),
    ("--k-d", "[0.6, 0.6, 0, 1]", "0.6,0.6,0,1", f"is a list of 4; {COEFFICIENT}"),
    ("--k-d", '"shiny"', "shiny", f'is the string "shiny"; {COEFFICIENT}'),
    ("--k-d", "[0.6, -0.6, 0]", "0.6,-0.6,0",
     "is negative; give a reflection coefficient of 0 or more in every channel."),
    ("--k-d", "[0.6, inf, 0]", "0.6,inf,0", "[1] is Infinity; give a finite number."),
    ("--k-d", "nan", "nan", "is NaN; give a finite number."),
    ("--I-a", "-0.2", "-0.2",
     "is negative; give an ambient intensity of 0 or more in every channel."),
    ("--I-a", "[0.2, 0.2, inf]", "0.2,0.2,inf", "[2] is Infinity; give a finite number."),
]


def solve_file(tmp_path, text, *extra):
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    return path, run("solve", path, "-p", "float64", *extra)


def eval_flags(**changes):
    args = ["eval", "-p", "float64"]
    for flag, value in {**FLAGS, **changes}.items():
        if value is not None:
            args += [flag, value]
    return run(*args)


@pytest.mark.parametrize(("flag", "toml", "text", "rest"), BOTH, ids=lambda x: str(x)[:24])
def test_a_bad_value_gets_the_same_message_in_a_file_and_as_a_flag(
    tmp_path, flag, toml, text, rest
):
    line, place = LINES[flag]
    key = line.split(" = ")[0]
    path, result = solve_file(tmp_path, POINT_P_TEXT.replace(line, f"{key} = {toml}", 1))
    sep = "" if rest.startswith("[") else " "
    refused(result, line=f"{path}: {place}{sep}{rest}")
    refused(eval_flags(**{flag: text}), line=f"{flag}{sep}{rest}")


LIGHT_BOTH = [
    ("L = [0, -0.0, 0]", "I_L=1,1,1 L=0,-0.0,0",
     '"L" has zero length; give a nonzero light direction.'),
    ("L = [nan, 0, 0]", "I_L=1,1,1 L=nan,0,0", '"L"[0] is NaN; give a finite number.'),
    ("L = [-10, 0, 0, 0]", "I_L=1,1,1 L=-10,0,0,0",
     '"L" is a list of 4; give light direction as [x, y, z].'),
    ("I_L = [1, -1, 1]", "I_L=1,-1,1 L=-10,0,0",
     '"I_L" is negative; give a light intensity of 0 or more in every channel.'),
    ("I_L = [1, 1, inf]", "I_L=1,1,inf L=-10,0,0", '"I_L"[2] is Infinity; give a finite number.'),
    ("I_L = [1, 1]", "I_L=1,1 L=-10,0,0",
     '"I_L" is a list of 2; give a light intensity as [r, g, b] or one number for grey.'),
    ('I_L = "white"', "I_L=white L=-10,0,0",
     '"I_L" is the string "white"; give a light intensity as [r, g, b] or one number for grey.'),
    ("I_L = [1, 1, 1]\nIl = 2", "I_L=1,1,1 L=-10,0,0 Il=2",
     'unknown key "Il"; expected one of "I_L", "L", "position", "attenuation", '
     '"spot_direction", "spot_cutoff", "spot_exponent", "in_shadow".'),
]


@pytest.mark.parametrize(("toml", "text", "rest"), LIGHT_BOTH, ids=lambda x: str(x)[:24])
def test_a_bad_light_gets_the_same_message_in_a_file_and_as_a_flag(tmp_path, toml, text, rest):
    line = "L = [-10, 0, 0]" if toml.startswith("L") else "I_L = [1, 1, 1]"
    path, result = solve_file(tmp_path, POINT_P_TEXT.replace(line, toml, 1))
    refused(result, line=f"{path}: [[lights]][0] {rest}")
    refused(eval_flags(**{"--light": text}), line=f"--light 1 {rest}")


def test_a_zero_view_direction_is_refused_even_without_lights(tmp_path):
    text = POINT_P_TEXT.split("[[lights]]")[0] + "[geometry]\nN = [0, 0, 1]\nV = [0, 0, 0]\n"
    path, result = solve_file(tmp_path, text)
    refused(result, line=f'{path}: [geometry] "V" has zero length; give a nonzero view direction.')
    result = run("eval", "--I-a", "0.2", "--k-a", "1", "--k-d", "1", "--k-s", "1", "--n", "1",
                 "--N", "0,0,1", "--V", "0,0,0")
    refused(result, line="--V has zero length; give a nonzero view direction.")


@pytest.mark.parametrize(
    ("old", "new", "rest"),
    [
        ('title = "Colour of point P"', 'title = "x"\nmodel = "lambert"',
         '[problem] "model" is the string "lambert"; choose one of "phong", "blinn-phong".'),
        ("n = 50", "n = 50\nshininess = 3",
         '[material] unknown key "shininess"; expected one of "k_a", "k_d", "k_s", "n".'),
        ("[ambient]", "[ambiant]\nI_a = 1\n[ambient]",
         'unknown section "[ambiant]"; expected one of "problem", "ambient", "material", '
         '"lights", "geometry", "expected", "sweep", "sphere", "occluders", "transform", '
         '"triangle".'),
        ("n = 50", "", '[material] is missing "n"; add it.'),
        ("I_L = [1, 1, 1]", "", '[[lights]][0] is missing "I_L"; add the light\'s colour.'),
        ("N = [-2, 0, 2]", "", '[geometry] is missing "N"; add the surface normal.'),
        ("N = [-2, 0, 2]", "N = []", f'[geometry] "N" is a list of 0; {NORMAL}'),
        ("k_d = [0.6, 0.6, 0]", "k_d = []", f'[material] "k_d" is a list of 0; {COEFFICIENT}'),
        ("n = 50", "n = = 50",
         "TOML syntax error: Invalid value (at line 16, column 5); fix the syntax there."),
        ("k_s = [0.5, 0.5, 0]", "k_s = [0.5, 0.5, 0",
         "TOML syntax error: Unclosed array (at line 16, column 1); fix the syntax there."),
        ("n = 50", "n = " + "1" * 5000,
         "a number is too long or too large to read; give numbers of a workable size."),
    ],
    ids=lambda x: str(x)[:20],
)
def test_a_bad_file_names_the_place_and_the_fix(tmp_path, old, new, rest):
    assert old in POINT_P_TEXT
    path, result = solve_file(tmp_path, POINT_P_TEXT.replace(old, new, 1))
    refused(result, line=f"{path}: {rest}")


def test_a_missing_file_a_folder_and_a_non_utf8_file(tmp_path):
    refused(run("solve", tmp_path / "nope.toml"),
            line=f"{tmp_path / 'nope.toml'}: no such file; check the path.")
    refused(run("solve", tmp_path), line=f"{tmp_path}: is a directory; give a .toml problem file.")
    latin1 = tmp_path / "latin1.toml"
    latin1.write_bytes('[problem]\ntitle = "Colour, Farbe, Gr\xfcn"\n'.encode("latin-1"))
    refused(run("solve", latin1),
            line=f"{latin1}: not UTF-8 (byte 36); save the file as UTF-8 text.")


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"--n": None}, "phongcalc eval: Missing option '--n'; see phongcalc eval --help."),
        ({"--model": "lambert"},
         '--model is the string "lambert"; choose one of "phong", "blinn-phong".'),
        ({"--light": "I_L=1,1,1"},
         '--light 1 needs exactly one of "L" and "position"; add "L" (toward the light) or '
         '"position".'),
        ({"--light": "I_L=1 I_L=2 L=0,0,1"}, '--light 1 "I_L" is given twice; give it once.'),
        ({"--light": "bright"},
         '--light 1 has "bright", not key=value; write e.g. "I_L=1,1,1 L=0,0,1".'),
        ({"--N": "1,,2"}, '--N has an empty component in "1,,2"; give x,y,z.'),
        ({"--n": "sNaN"}, "--n is NaN; give a finite number."),
    ],
    ids=lambda x: str(x)[:24],
)
def test_bad_flags_that_have_no_file_twin(changes, message):
    refused(eval_flags(**changes), line=message)


# 2. The table: every other kind of bad input ---------------------------------------------------
@dataclass(frozen=True)
class Edit:
    """A repository problem file with text replaced (every occurrence, in order), in tmp."""

    source: str
    changes: tuple[tuple[str, str], ...]
    name: str = "p.toml"

    def make(self, tmp: Path) -> Path:
        text = (ROOT / self.source).read_text(encoding="utf-8")
        for old, new in self.changes:
            assert old in text, old
            text = text.replace(old, new)
        (tmp / self.name).write_text(text, encoding="utf-8")
        return tmp / self.name


@dataclass(frozen=True)
class File:
    """A file of this content (text or bytes) in tmp."""

    name: str
    content: str | bytes

    def make(self, tmp: Path) -> Path:
        path = tmp / self.name
        if isinstance(self.content, bytes):
            path.write_bytes(self.content)
        else:
            path.write_text(self.content, encoding="utf-8")
        return path


@dataclass(frozen=True)
class Tmp:
    """A path in tmp, not made ("" is tmp itself); ``kind`` "fifo" or "folder" makes one."""

    name: str = ""
    kind: str = ""

    def make(self, tmp: Path) -> Path:
        path = tmp / self.name
        if self.kind == "fifo":
            os.mkfifo(path)
        elif self.kind == "folder":
            path.mkdir()
        return path


def edit(old, new, source=POINT_P, name="p.toml"):
    return Edit(source, ((old, new),), name)


# 3. Cases with a follow-up ---------------------------------------------------------------------
def test_list_errors_go_to_stderr_whole_and_the_good_files_are_listed(tmp_path):
    """Errors were wrapped into the table (and "[materials]" eaten as markup), on stdout."""
    for name, old, new in (("bad.toml", "[material]", "[materials]"), ("good.toml", "x", "x")):
        edit(old, new, name=name).make(tmp_path)
    result = run("list", tmp_path)
    line = refused(result, quiet_stdout=False)
    assert line.startswith(f'{tmp_path / "bad.toml"}: unknown section "[materials]"')
    assert "good.toml" in result.stdout


def test_list_goes_on_past_a_sweep_beyond_float64(tmp_path):
    """sw.toml: a sweep to 1e309 ended in OverflowError and aborted `phongcalc list`."""
    for name in ("sw.toml", "e12.toml"):
        (tmp_path / name).write_text((DATA / name).read_text())
    result = run("list", tmp_path)
    refused(result, '[sweep] "to" is out of range', quiet_stdout=False)
    assert "e12.toml" in result.stdout and "0.9945" in result.stdout


def test_generate_a_problem_that_cannot_be_varied_makes_no_folder(tmp_path, monkeypatch):
    """Was an empty output folder left behind by a problem that cannot be varied (a sphere
    then; spheres are varied now: no draw at all stands in for an unreachable one)."""
    import phongcalc.homework.generate

    monkeypatch.setattr(phongcalc.homework.generate, "ATTEMPTS", 0)
    out = tmp_path / "variants"
    refused(run("generate", POINT_P, "--out", out), "vary this problem by hand")
    assert not out.exists()


def test_an_image_past_the_memory_bound_is_refused_up_front():
    """sphere_size_8192.toml: 100 bytes that needed ~19 GB. Refused before any array, with the
    memory it would need: 8192² pixels at the measured bytes per pixel (the table's rows)."""
    from phongcalc.pictures.image import BYTES_PER_PIXEL, MEMORY_BOUND

    need = 8192**2 * BYTES_PER_PIXEL["solve"] / 2**30
    refused(run("solve", DATA / "sphere_size_8192.toml"), f"needs about {need:.1f} GiB")
    assert 8192**2 * BYTES_PER_PIXEL["solve"] > MEMORY_BOUND
