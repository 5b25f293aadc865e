import numpy as np
import pytest

from crustmesh.errors import CrustmeshError
from crustmesh.tiles import stitch_tiles
from crustmesh.tiles._worker import VERTEX_FIELDS


def _tile(rows, faces, n_tetrahedra=1):
    rows = np.asarray(rows)
    data = {"rows": rows, "faces": np.asarray(faces, dtype=np.int64).reshape(-1, 3),
            "n_duplicates": 0, "n_tetrahedra": n_tetrahedra}
    shapes = {"pole_vector": (3,), "polar_radius": (2,), "pole_positive": (3,),
              "pole_negative": (3,), "on_hull": ()}
    for name in VERTEX_FIELDS:
        data[name] = np.full((len(rows), *shapes[name]), float(rows[0]) if len(rows) else 0.0)
    return data


@pytest.mark.parametrize("n_faces", [None, 3])
def test_union_is_sorted_and_vertex_data_goes_to_its_rows(n_faces):
    a = _tile([0, 2], [[2, 3, 4], [0, 1, 4]], 3)
    b = _tile([1, 3, 4], [[1, 2, 3]], 4)
    stitched = stitch_tiles([a, b], 5, n_faces)
    assert stitched.faces.tolist() == [[0, 1, 4], [1, 2, 3], [2, 3, 4]]
    assert stitched.n_tetrahedra == 7
    assert stitched.vertex_data["pole_vector"][:, 0].tolist() == [0, 1, 0, 1, 1]


def test_broken_ownership_is_caught():
    with pytest.raises(CrustmeshError, match="1 triangles are owned by two tiles"):
        stitch_tiles([_tile([0, 1], [[0, 1, 2]]), _tile([2], [[0, 1, 2]])], 3)
    with pytest.raises(CrustmeshError, match="1 points are in two tiles' cores"):
        stitch_tiles([_tile([0, 1], []), _tile([1, 2], [])], 3)
    with pytest.raises(CrustmeshError, match="1 points are in no tile's core"):
        stitch_tiles([_tile([0, 1], [])], 3)


def test_a_face_count_unlike_the_tiles_is_caught():
    tiles = [_tile([0, 1], [[0, 1, 2]]), _tile([2], [])]
    with pytest.raises(CrustmeshError, match="hold 1 of the 2 triangles"):
        stitch_tiles(tiles, 3, 2)
    with pytest.raises(CrustmeshError, match="more than the 0 triangles"):
        stitch_tiles(tiles, 3, 0)
