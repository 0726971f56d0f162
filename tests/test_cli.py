"""The CLI end to end: through typer's CliRunner and through the installed console script."""

import json
import shutil
import subprocess
import sys

import pytest
from typer.testing import CliRunner

from conftest import PROBLEMS, ROOT
from phongcalc.cli import app
from test_bad_input import finished, refused

runner = CliRunner()

POINT_P = "problems/q08-point-p.toml"
POINT_P_FLAGS = [
    "eval", "--I-a", "0.2", "--k-a", "0.6,0.6,0", "--k-d", "0.6,0.6,0", "--k-s", "0.5,0.5,0",
    "--n", "50", "--N", "-2,0,2", "--V", "0,0,10", "--light", "I_L=1,1,1 L=-10,0,0",
]


def run(*args):
    return runner.invoke(app, list(args))


def test_solve_text_shows_the_derivation_and_the_colour():
    result = run("solve", POINT_P)
    assert result.exit_code == 0, result.output
    out = result.output
    for piece in ("Normalize the surface normal", "√2/2 ≈ 0.7071", "R̂ = 2N̂(N̂·L̂) − L̂",
                  "3√2/10 + 31/50", "I = [1, 1, 0]", "#ffff00", "✓ matches"):
        assert piece in out
    assert "Traceback" not in out


def test_solve_json_follows_the_contract():
    result = run("solve", POINT_P, "--format", "json")
    assert result.exit_code == 0
    [obj] = json.loads(result.output)
    for key in ("file", "title", "model", "N_hat", "V_hat", "lights", "ambient", "diffuse",
                "specular", "I_unclamped", "I", "exact", "effects", "skipped"):
        assert key in obj
    light = obj["lights"][0]
    for key in ("L_hat", "R_hat", "N_dot_L", "R_dot_V", "diffuse", "specular"):
        assert key in light
    assert obj["I"] == [1.0, 1.0, 0.0]
    assert abs(obj["I_unclamped"][0] - 1.0442640687119285) < 1e-15
    assert obj["exact"]["I_unclamped"][0] == "3*sqrt(2)/10 + 31/50"
    assert light["exact"]["N_dot_L"] == "sqrt(2)/2"


def test_solve_json_of_every_problem_is_one_array_in_order():
    result = run("solve", *map(str, PROBLEMS), "-f", "json")
    assert result.exit_code == 0
    objs = json.loads(result.output)
    assert [o["file"] for o in objs] == [str(p) for p in PROBLEMS]


def test_blinn_phong_json_names_H():
    result = run(*POINT_P_FLAGS, "--model", "blinn-phong", "-f", "json")
    assert result.exit_code == 0, result.output
    light = json.loads(result.output)[0]["lights"][0]
    assert "H_hat" in light and "N_dot_H" in light and "R_hat" not in light


def test_eval_flags_give_the_same_answer_as_the_file():
    from_file = json.loads(run("solve", POINT_P, "-f", "json").output)[0]
    from_flags = json.loads(run(*POINT_P_FLAGS, "-f", "json").output)[0]
    for key in ("N_hat", "V_hat", "ambient", "I_unclamped", "I", "lights"):
        assert from_flags[key] == from_file[key]


def test_markdown_and_latex_present_the_same_steps():
    md = run("solve", POINT_P, "-f", "markdown").output
    assert md.startswith("## Colour of point P")
    assert r"\frac{3 \sqrt{2}}{10} + \frac{31}{50}" in md
    tex = run("solve", POINT_P, "-f", "latex").output
    assert tex.startswith(r"\documentclass") and tex.rstrip().endswith(r"\end{document}")
    assert tex.count(r"\item") == 12


def test_list_shows_every_problem():
    result = run("list")
    assert result.exit_code == 0
    for path in PROBLEMS:
        assert path.name[:10] in result.output


def test_a_bad_file_among_good_ones_is_reported_and_the_others_solved(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text((ROOT / POINT_P).read_text().replace("N = [-2, 0, 2]", "N = [0, 0, 0]"))
    result = run("solve", str(bad), POINT_P, "-f", "json")
    refused(result, '[geometry] "N" has zero length', quiet_stdout=False)
    objs = json.loads(result.stdout)
    assert objs[0] == {"file": str(bad), "error": objs[0]["error"]}
    assert '[geometry] "N" has zero length' in objs[0]["error"]
    assert objs[1]["I"] == [1.0, 1.0, 0.0]


def console_script():
    exe = shutil.which("phongcalc", path=str(ROOT / ".venv" / "bin")) or shutil.which("phongcalc")
    if exe is None:
        pytest.skip("the phongcalc console script is not installed")
    return exe


def test_installed_console_script_solves_point_p():
    proc = subprocess.run([console_script(), "solve", POINT_P, "-f", "json"],
                          capture_output=True, text=True, cwd=ROOT, check=False)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)[0]["I"] == [1.0, 1.0, 0.0]


def test_installed_console_script_refuses_a_typo_in_one_line():
    proc = subprocess.run([console_script(), "solve", POINT_P, "--formt", "json"],
                          capture_output=True, text=True, cwd=ROOT, check=False)
    line = refused(finished(proc))
    assert line.startswith("phongcalc solve: No such option: --formt (Possible options: ")
    assert "--format" in line.split("(", 1)[1]  # beside --force, which solve also has
    assert line.endswith("; see phongcalc solve --help.")


def test_python_dash_m_runs_the_same_cli():
    proc = subprocess.run([sys.executable, "-m", "phongcalc", "solve", POINT_P, "-f", "json"],
                          capture_output=True, text=True, cwd=ROOT, check=False)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)[0]["I"] == [1.0, 1.0, 0.0]
