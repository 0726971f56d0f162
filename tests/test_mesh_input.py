"""OBJ meshes as input: what a face line may hold, and coordinates at float64's ends.

Both OBJ readers (numpy's and the line-by-line reference) name the line of a bad face and take
what OBJ allows; a texture index is read by no one, but must be a whole number: "1/x" is no face
(both readers once took ``f 1/x 2 3``). A mesh is scaled into
the sphere it stands for, so a triangle looks the same at 1e-300, 1 and 1e308, and a subnormal
coordinate renders. The scene is s03 (lecture question 3's sphere, L = ⟨-1, 1, 1⟩).
"""

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from phongcalc.cli import app
from phongcalc.input.obj import ObjError, parse_obj, parse_obj_by_line, read_obj
from phongcalc.input.toml import load_problem
from phongcalc.pictures.mesh import render_mesh

DATA = Path(__file__).parent / "data"
SPHERE = "problems/s03-sphere-darkest.toml"
HEAD = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\n"
runner = CliRunner()


@pytest.mark.parametrize("reader", [parse_obj, parse_obj_by_line])
@pytest.mark.parametrize("face", ["f 1/x 2 3", "f 1 2/0 3", "f 1 2 3/1e0/1", "f 1/- 2 3"])
def test_a_texture_index_that_is_not_a_whole_number_is_refused(reader, face):
    with pytest.raises(ObjError, match=r'^m\.obj:6: texture index "[^"]+" is not a whole'):
        reader(HEAD + "v 1 1 0\n" + face + "\n", "m.obj")


@pytest.mark.parametrize("reader", [parse_obj, parse_obj_by_line])
@pytest.mark.parametrize("face", ["f 1/2 2/3 3/1", "f 1//1 2//1 3//1", "f 1/-1/1 2/+5/1 3"])
def test_whole_texture_indices_are_taken_and_ignored(reader, face):
    mesh = reader(HEAD + face + "\n", "m.obj")
    assert mesh.triangles.tolist() == [[0, 1, 2]]


def test_a_subnormal_obj_coordinate_renders():
    """tiny_coord.obj (v 1e-320 0 0 …): 2^1062 overflowed to inf, then NaN, then a crash."""
    rgb = render_mesh(load_problem(SPHERE), read_obj(DATA / "tiny_coord.obj"), 32, "float64",
                      (0, 0, 0))
    assert np.isfinite(rgb).all() and rgb.any()


def test_render_a_mesh_with_coordinates_near_1e308(tmp_path):
    """Was a numpy overflow warning and inf in the normals; the mesh is scaled into the sphere,
    so it must look exactly like the same triangle at unit size."""
    tri = "v 0 0 {s}\nv {s} 0 0\nv 0 {s} 0\nf 1 2 3\n"
    images = []
    for scale in ("1e308", "1", "1e-300"):
        obj, out = tmp_path / f"t{scale}.obj", tmp_path / f"t{scale}.png"
        obj.write_text(tri.format(s=scale), encoding="utf-8")
        args = ["render", SPHERE, "--mesh", str(obj), "--size", "16", "--out", str(out)]
        result = runner.invoke(app, args)
        assert result.exit_code == 0 and "Warning" not in result.stderr, result.stderr
        images.append(out.read_bytes())
    assert images[0] == images[1] == images[2]
