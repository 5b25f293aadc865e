"""OFF meshes and their variants."""

from __future__ import annotations

import numpy as np
import pytest

from crustmesh.errors import ReadError
from crustmesh.io import read_mesh, read_points, write_mesh


def write(tmp_path, text, name="m.off"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_round_trip_is_exact(tmp_path, tetra, random_mesh):
    for mesh in (tetra, random_mesh):
        path = tmp_path / "r.off"
        write_mesh(path, mesh)
        back = read_mesh(path)
        np.testing.assert_array_equal(back.vertices, mesh.vertices)
        np.testing.assert_array_equal(back.faces, mesh.faces)
        np.testing.assert_array_equal(read_points(path).points, mesh.vertices)


def test_counts_on_the_keyword_line_and_comments(tmp_path):
    text = "# made by hand\nOFF 4 2 0\n0 0 0\n1 0 0 # inline\n\n1 1 0\n0 1 0\n4 0 1 2 3\n3 0 2 1\n"
    mesh = read_mesh(write(tmp_path, text))
    np.testing.assert_array_equal(mesh.faces, [[0, 1, 2], [0, 2, 3], [0, 2, 1]])


@pytest.mark.parametrize(
    ("keyword", "vertex_extra", "face_extra"),
    [("COFF", " 255 0 0 255", " 0.5 0.5 0.5"), ("NOFF", " 0 0 1", ""),
     ("CNOFF", " 0 0 1 1 1 1", " 1 0 0"), ("STOFF", " 0.5 0.25", "")],
)
def test_variants_ignore_extra_columns(tmp_path, keyword, vertex_extra, face_extra):
    rows = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    text = f"{keyword}\n4 4 6\n" + "".join(f"{x} {y} {z}{vertex_extra}\n" for x, y, z in rows)
    text += "".join(f"3 {a} {b} {c}{face_extra}\n" for a, b, c in [[0, 2, 1], [0, 1, 3],
                                                                  [0, 3, 2], [1, 2, 3]])
    mesh = read_mesh(write(tmp_path, text))
    np.testing.assert_array_equal(mesh.vertices, rows)
    np.testing.assert_array_equal(mesh.faces, [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])


def test_keyword_is_optional(tmp_path):
    mesh = read_mesh(write(tmp_path, "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"))
    assert mesh.n_faces == 1


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "empty file"),
        ("PLY\n", r"line 1: not an OFF file: expected 'OFF'.*got 'PLY'"),
        ("OFF\n", "no 'n_vertices n_faces n_edges' line"),
        ("OFF\n3 x 0\n", r"line 2: expected 'n_vertices n_faces n_edges', got '3 x 0'"),
        ("4OFF\n1 0 0\n0 0 0 1\n", r"'4OFF' \(4D or nD OFF\) is not supported"),
        ("OFF BINARY\n", "binary OFF is not supported"),
        ("OFF\n0 0 0\n", "declares 0 vertices"),
        ("OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", r"line 4: expected at least 3 numbers"),
        ("OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", r"line 4, column 2: 'zero'"),
        ("OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", r"line 4, column 2: non-finite value"),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", r"line 6: face 0 has vertex index 3, out"),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", r"line 6: face 0 declares 3 vertices but"),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", r"line 6: face 0 has 2 vertices"),
        ("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "declares 2 faces but the file holds 1"),
        ("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n", "declares 4 vertices but the file holds 3"),
    ],
)
def test_malformed(tmp_path, text, message):
    with pytest.raises(ReadError, match=message):
        read_mesh(write(tmp_path, text, "bad.off"))
