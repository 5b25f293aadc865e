"""Wavefront OBJ meshes."""

from __future__ import annotations

import numpy as np
import pytest

from crustmesh import Mesh
from crustmesh.errors import ReadError
from crustmesh.io import read_mesh, read_points, write_mesh


def write(tmp_path, text, name="m.obj"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_round_trip_is_exact(tmp_path, tetra):
    path = tmp_path / "t.obj"
    write_mesh(path, tetra)
    back = read_mesh(path)
    np.testing.assert_array_equal(back.vertices, tetra.vertices)
    np.testing.assert_array_equal(back.faces, tetra.faces)


def test_round_trip_with_normals(tmp_path, random_mesh):
    path = tmp_path / "n.obj"
    write_mesh(path, random_mesh)
    text = path.read_text()
    assert text.count("\nvn ") == random_mesh.n_vertices and "//" in text
    back = read_mesh(path)
    np.testing.assert_array_equal(back.vertices, random_mesh.vertices)
    np.testing.assert_array_equal(back.faces, random_mesh.faces)


def test_texture_and_normal_indices_use_the_position(tmp_path):
    text = (
        "# cube corner\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 1.0\n"
        "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\ng side\nusemtl red\ns off\n"
        "f 1/1/1 2/2/1 3/3/1\nf 1//1 3//1 4//1\nf 4/3 3/2 2/1\nl 1 2\n"
    )
    mesh = read_mesh(write(tmp_path, text))
    np.testing.assert_array_equal(mesh.faces, [[0, 1, 2], [0, 2, 3], [3, 2, 1]])
    assert mesh.n_vertices == 4


def test_quads_and_mixed_polygons(tmp_path):
    quads = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nf 1 2 3 4\nf 4 3 2 1\n"
    np.testing.assert_array_equal(
        read_mesh(write(tmp_path, quads)).faces, [[0, 1, 2], [0, 2, 3], [3, 2, 1], [3, 1, 0]]
    )
    mixed = quads + "f 1 2 5\nf 1 2 3 4 5\n"
    faces = read_mesh(write(tmp_path, mixed, "mixed.obj")).faces
    np.testing.assert_array_equal(
        faces,
        [[0, 1, 2], [0, 2, 3], [3, 2, 1], [3, 1, 0], [0, 1, 4], [0, 1, 2], [0, 2, 3], [0, 3, 4]],
    )


def test_negative_indices_are_relative_to_the_vertices_so_far(tmp_path):
    text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 0 0 1\nf -4/1 -1/2 -3/3\n"
    np.testing.assert_array_equal(read_mesh(write(tmp_path, text)).faces, [[0, 1, 2], [0, 3, 1]])


def test_forward_references_are_allowed(tmp_path):
    text = "v 0 0 0\nf 1 2 3\nf -1 2 3 4\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
    np.testing.assert_array_equal(
        read_mesh(write(tmp_path, text)).faces, [[0, 1, 2], [0, 1, 2], [0, 2, 3]]
    )


def test_read_points_ignores_faces(tmp_path):
    text = "v 1 2 3\nvn 0 0 1\nv 4 5 6\nf 1 2 7\n"
    cloud = read_points(write(tmp_path, text))
    np.testing.assert_array_equal(cloud.points, [[1, 2, 3], [4, 5, 6]])
    assert cloud.format == "obj"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "empty file"),
        ("# only\nvn 0 0 1\n", "no 'v' lines"),
        ("v 0 0 0\nv 1 0\n", r"line 2: expected at least 3 numbers .* found 2"),
        ("v 0 0 0\nv 1 x 0\n", r"line 2, column 2: 'x' is not a number"),
        ("v 0 0 0\nv 1 nan 0\n", r"line 2, column 2: non-finite value 'nan'"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", r"line 4: vertex index 4 is out of range for 3"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", r"line 4: vertex index 0 is invalid"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n", r"line 4: vertex index -4 is out of range"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", r"line 4: a face needs at least 3 vertices"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 b 3\n", r"line 4: 'b' is not an integer index"),
    ],
)
def test_malformed(tmp_path, text, message):
    with pytest.raises(ReadError, match=message):
        read_mesh(write(tmp_path, text, "bad.obj"))


def test_loose_edges_are_written_as_l_lines(tmp_path, tetra):
    curve = Mesh(tetra.vertices, tetra.faces[:1], edges=[[1, 3], [3, 2]])
    path = tmp_path / "curve.obj"
    write_mesh(path, curve)
    lines = path.read_text().splitlines()
    assert [line for line in lines if line.startswith("l ")] == ["l 2 4", "l 4 3"]
    assert read_mesh(path).n_faces == 1  # readers take faces; the l lines do not break them
