"""STL: ASCII and binary, indexed on reading."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from crustmesh import Mesh
from crustmesh.errors import ReadError
from crustmesh.io import read_mesh, read_points, write_mesh


def same_triangles(a: Mesh, b: Mesh) -> bool:
    return np.array_equal(a.vertices[a.faces], b.vertices[b.faces])


def test_ascii_round_trip_is_exact_and_indexed(tmp_path, tetra):
    path = tmp_path / "t.stl"
    write_mesh(path, tetra, binary=False)
    assert path.read_bytes().startswith(b"solid")
    back = read_mesh(path)
    # The tetrahedron's vertices appear in face order 0, 2, 1, 3: STL keeps first appearance.
    assert back.n_vertices == 4 and back.n_faces == 4
    assert same_triangles(back, tetra)


def test_binary_round_trip_is_exact_in_float32(tmp_path, tetra):
    path = tmp_path / "t.stl"
    write_mesh(path, tetra)
    assert path.stat().st_size == 84 + 50 * 4  # binary STL: 80 + 4 header bytes, 50 per facet
    back = read_mesh(path)
    as_f32 = Mesh(tetra.vertices.astype(np.float32).astype(np.float64), tetra.faces)
    assert same_triangles(back, as_f32)
    assert back.n_vertices == 4


def test_first_appearance_order_and_face_order(tmp_path, rng):
    # A mesh whose vertices are all used, in first-appearance order, comes back identical.
    vertices = rng.normal(size=(30, 3))
    faces = np.arange(30).reshape(10, 3)
    faces = np.concatenate([faces, rng.integers(0, 30, (20, 3))])
    mesh = Mesh(vertices, faces)
    for binary in (False, True):
        write_mesh(tmp_path / "o.stl", mesh, binary=binary)
        back = read_mesh(tmp_path / "o.stl")
        expected = vertices if not binary else vertices.astype(np.float32).astype(np.float64)
        np.testing.assert_array_equal(back.vertices, expected)
        np.testing.assert_array_equal(back.faces, faces)


def test_normals_written_are_unit(tmp_path, tetra):
    write_mesh(tmp_path / "n.stl", tetra)
    data = (tmp_path / "n.stl").read_bytes()
    record = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attr", "<u2")])
    normals = np.frombuffer(data, record, 4, 84)["normal"]
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, rtol=1e-6)


def test_binary_header_starting_with_solid(tmp_path):
    header = b"solid but actually binary".ljust(80, b" ")
    tri = struct.pack("<12fH", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0)
    path = tmp_path / "s.stl"
    path.write_bytes(header + struct.pack("<I", 1) + tri)
    mesh = read_mesh(path)
    np.testing.assert_array_equal(mesh.vertices, [[0, 0, 0], [1, 0, 0], [0, 1, 0]])
    assert read_points(path).points.shape == (3, 3)


def test_ascii_with_multiple_solids_and_odd_spacing(tmp_path):
    text = (
        "solid a\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n"
        "      vertex\t1 0 0\n      vertex 0 1 0\n    endloop\n  endfacet\nendsolid a\n"
        "solid b\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\n"
        "endloop\nendfacet\nendsolid b\n"
    )
    path = tmp_path / "two.stl"
    path.write_text(text)
    mesh = read_mesh(path)
    assert mesh.n_vertices == 4
    np.testing.assert_array_equal(mesh.faces, [[0, 1, 2], [1, 3, 2]])


def test_truncated_binary(tmp_path):
    path = tmp_path / "cut.stl"
    path.write_bytes(b"\x00" * 80 + struct.pack("<I", 10) + b"\x00" * 120)
    with pytest.raises(ReadError, match=r"truncated binary STL: the header declares 10 facets"):
        read_mesh(path)
    path.write_bytes(b"\x00" * 40)
    with pytest.raises(ReadError, match="shorter than the 84-byte header"):
        read_mesh(path)


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n",
         r"line 2: facet 0 has 2 vertices"),
        ("facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 q 0\nvertex 0 1 0\nendloop\n"
         "endfacet\n", r"line 5, facet 0, column 2: 'q' is not a number"),
        ("facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 nan\nendloop\n"
         "endfacet\n", r"line 6, facet 0, column 3: non-finite value 'nan'"),
        ("facet normal 0 0 1\nouter loop\nvertex 0 0 0\n", r"file ends inside facet 0"),
        ("", "no facets"),
    ],
)
def test_ascii_malformed(tmp_path, body, message):
    path = tmp_path / "bad.stl"
    path.write_text("solid x\n" + body)
    with pytest.raises(ReadError, match=message):
        read_mesh(path)


def test_empty_file(tmp_path):
    (tmp_path / "e.stl").write_bytes(b"")
    with pytest.raises(ReadError, match="empty file"):
        read_mesh(tmp_path / "e.stl")
