"""A face's texture index is read by no one, but must be a whole number: "1/x" is no face.

Found by the review of the hostile inputs: both OBJ readers took ``f 1/x 2 3``. Each reader
(numpy's and the line-by-line reference) names the line, and takes what OBJ allows.
"""

import pytest

from phongcalc.input.obj import ObjError, parse_obj, parse_obj_by_line

HEAD = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\n"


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
