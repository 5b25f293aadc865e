"""PLY: ASCII and binary (both byte orders), meshes and point clouds."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from crustmesh import Mesh
from crustmesh.errors import CrustmeshWarning, ReadError
from crustmesh.io import read_mesh, read_points, write_mesh, write_points


def ply_header(fmt, *elements, comments=()):
    lines = ["ply", f"format {fmt} 1.0", *[f"comment {c}" for c in comments]]
    for name, count, props in elements:
        lines.append(f"element {name} {count}")
        lines += [f"property {p}" for p in props]
    lines.append("end_header")
    return ("\n".join(lines) + "\n").encode()


XYZ = ["float x", "float y", "float z"]


@pytest.mark.parametrize("binary", [True, False])
def test_mesh_round_trip_is_exact(tmp_path, tetra, binary):
    path = tmp_path / "t.ply"
    write_mesh(path, tetra, binary=binary)
    back = read_mesh(path)
    np.testing.assert_array_equal(back.vertices, tetra.vertices)
    np.testing.assert_array_equal(back.faces, tetra.faces)
    assert path.read_bytes().startswith(
        b"ply\nformat binary_little_endian" if binary else b"ply\nformat ascii"
    )


@pytest.mark.parametrize("binary", [True, False])
def test_loose_edges_round_trip_as_an_edge_element(tmp_path, tetra, binary):
    curve = Mesh(tetra.vertices, np.zeros((0, 3), int), edges=[[0, 1], [1, 2], [2, 3], [3, 0]])
    path = tmp_path / "curve.ply"
    write_mesh(path, curve, binary=binary)
    back = read_mesh(path)
    np.testing.assert_array_equal(back.vertices, tetra.vertices)
    np.testing.assert_array_equal(back.edges, curve.edges)
    assert back.n_faces == 0
    assert read_mesh(tmp_path / "curve.ply").edges.dtype == np.int64
    write_mesh(tmp_path / "plain.ply", tetra)
    assert read_mesh(tmp_path / "plain.ply").edges.shape == (0, 2)


def test_bad_edge_elements_are_named(tmp_path):
    vertices = "0 0 0\n1 0 0\n0 1 0\n"
    path = tmp_path / "e.ply"
    path.write_bytes(ply_header("ascii", ("vertex", 3, XYZ), ("edge", 1, ["int vertex1",
                                "int vertex2"])) + (vertices + "0 7\n").encode())
    with pytest.raises(ReadError, match=r"PLY edge 0 has vertex indices \[0, 7\], out of range"):
        read_mesh(path)
    path.write_bytes(ply_header("ascii", ("vertex", 3, XYZ), ("edge", 1, ["int a", "int b"]))
                     + (vertices + "0 1\n").encode())
    with pytest.raises(ReadError, match="'edge' needs scalar properties 'vertex1' and 'vertex2'"):
        read_mesh(path)
    with pytest.raises(ValueError, match=r"edges index 9 is out of range for 3 vertices"):
        Mesh(np.eye(3), np.zeros((0, 3), int), edges=[[0, 9]])


@pytest.mark.parametrize("binary", [True, False])
def test_vertex_and_face_data_round_trip(tmp_path, random_mesh, binary):
    path = tmp_path / "r.ply"
    write_mesh(path, random_mesh, binary=binary)
    header = path.read_bytes().split(b"end_header")[0].decode()
    assert "property double nx" in header and "property float weight" in header
    assert "property double polar_radius_1" in header and "property int label" in header
    back = read_mesh(path)
    np.testing.assert_array_equal(back.vertices, random_mesh.vertices)
    np.testing.assert_array_equal(back.faces, random_mesh.faces)
    assert set(back.vertex_data) == set(random_mesh.vertex_data)
    for key, values in random_mesh.vertex_data.items():
        np.testing.assert_array_equal(back.vertex_data[key], values)
        assert back.vertex_data[key].dtype == values.dtype
    np.testing.assert_array_equal(back.face_data["quality"], random_mesh.face_data["quality"])


def test_unwritable_vertex_data_warns_and_is_skipped(tmp_path, tetra):
    mesh = Mesh(tetra.vertices, tetra.faces,
                vertex_data={"names": np.array(list("abcd")), "ok": np.arange(4.0)})
    with pytest.warns(CrustmeshWarning, match=r"vertex_data\['names'\] not written"):
        write_mesh(tmp_path / "w.ply", mesh)
    assert set(read_mesh(tmp_path / "w.ply").vertex_data) == {"ok"}


def test_colors_round_trip_as_uchar(tmp_path, tetra):
    colors = np.array([[255, 0, 0], [0, 255, 0], [0, 0, 255], [9, 9, 9]], dtype=np.uint8)
    mesh = Mesh(tetra.vertices, tetra.faces, vertex_data={"color": colors})
    write_mesh(tmp_path / "c.ply", mesh, binary=False)
    assert b"property uchar red" in (tmp_path / "c.ply").read_bytes()
    np.testing.assert_array_equal(read_mesh(tmp_path / "c.ply").vertex_data["color"], colors)


@pytest.mark.parametrize("binary", [True, False])
def test_points_round_trip(tmp_path, rng, binary):
    points = rng.normal(size=(1000, 3)) * 1e3
    path = tmp_path / "poles.ply"
    write_points(path, points, binary=binary)
    cloud = read_points(path)
    np.testing.assert_array_equal(cloud.points, points)
    assert cloud.format == "ply" and cloud.n_rows == 1000
    assert read_mesh(path).n_faces == 0


def test_big_endian_with_mixed_polygons_and_extra_properties(tmp_path):
    vertices = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1]], ">f4")
    header = ply_header(
        "binary_big_endian",
        ("vertex", 5, ["float x", "float y", "float z", "uchar red", "ushort id"]),
        ("face", 2, ["list uint int vertex_indices", "float area"]),
    )
    body = b"".join(struct.pack(">fffBH", *v, 7, i) for i, v in enumerate(vertices))
    body += struct.pack(">I4if", 4, 0, 1, 2, 3, 1.0)  # a quad
    body += struct.pack(">I3if", 3, 0, 1, 4, 0.5)
    path = tmp_path / "be.ply"
    path.write_bytes(header + body)
    mesh = read_mesh(path)
    np.testing.assert_array_equal(mesh.vertices, vertices.astype(np.float64))
    np.testing.assert_array_equal(mesh.faces, [[0, 1, 2], [0, 2, 3], [0, 1, 4]])
    np.testing.assert_array_equal(mesh.vertex_data["id"], np.arange(5))
    np.testing.assert_array_equal(mesh.face_data["area"], [1.0, 1.0, 0.5])  # repeated per fan


def test_ascii_polygons_are_fan_triangulated(tmp_path):
    header = ply_header("ascii", ("vertex", 5, XYZ), ("face", 2, ["list uchar int vertex_index"]))
    body = b"0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 2 2\n5 0 1 2 3 4\n3 4 3 2\n"
    path = tmp_path / "poly.ply"
    path.write_bytes(header + body)
    mesh = read_mesh(path)
    np.testing.assert_array_equal(mesh.faces, [[0, 1, 2], [0, 2, 3], [0, 3, 4], [4, 3, 2]])


@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian"])
def test_range_grid_like_extra_elements(tmp_path, fmt):
    # Like bun000.ply: a list element with 0 or 1 entries after the vertices, and here also a
    # scalar element before them.
    header = ply_header(
        fmt,
        ("camera", 1, ["float view_px", "float view_py"]),
        ("vertex", 3, XYZ),
        ("range_grid", 4, ["list uchar int vertex_indices"]),
        comments=["range scan"],
    )
    points = np.array([[1.5, 2, 3], [4, 5, 6], [7, 8, 9.25]], "<f4")
    if fmt == "ascii":
        body = b"0.5 0.5\n1.5 2 3\n4 5 6\n7 8 9.25\n1 0\n0\n1 1\n1 2\n"
    else:
        body = struct.pack("<ff", 0.5, 0.5) + points.tobytes()
        body += b"\x01" + struct.pack("<i", 0) + b"\x00" + b"\x01" + struct.pack("<i", 1)
        body += b"\x01" + struct.pack("<i", 2)
    path = tmp_path / "scan.ply"
    path.write_bytes(header + body)
    np.testing.assert_array_equal(read_points(path).points, points)
    mesh = read_mesh(path)
    assert mesh.n_vertices == 3 and mesh.n_faces == 0


def test_crlf_ascii_ply(tmp_path):
    text = "ply\r\nformat ascii 1.0\r\nelement vertex 2\r\nproperty float x\r\nproperty float y\r\n"
    text += "property float z\r\nend_header\r\n1 2 3\r\n4 5 6\r\n"
    path = tmp_path / "crlf.ply"
    path.write_bytes(text.encode())
    np.testing.assert_array_equal(read_points(path).points, [[1, 2, 3], [4, 5, 6]])


def test_truncated_binary_vertices(tmp_path):
    header = ply_header("binary_little_endian", ("vertex", 100, XYZ))
    path = tmp_path / "cut.ply"
    path.write_bytes(header + np.zeros((60, 3), "<f4").tobytes())
    with pytest.raises(
        ReadError,
        match=r"cut\.ply: truncated binary PLY: element 'vertex' declares 100 records of 12 "
        r"bytes \(1200 bytes\) but only 720 bytes remain",
    ):
        read_points(path)


@pytest.mark.parametrize("mixed", [False, True])
def test_truncated_binary_faces(tmp_path, mixed):
    header = ply_header(
        "binary_little_endian", ("vertex", 4, XYZ), ("face", 10, ["list uchar int vertex_indices"])
    )
    body = np.zeros((4, 3), "<f4").tobytes()
    body += (b"\x04" + struct.pack("<4i", 0, 1, 2, 3)) if mixed else b""
    body += (b"\x03" + struct.pack("<3i", 0, 1, 2)) * 3
    path = tmp_path / "cutf.ply"
    path.write_bytes(header + body)
    with pytest.raises(ReadError, match=r"truncated binary PLY: element .face. declares 10 rec"):
        read_mesh(path)
    assert read_points(path).n_points == 4  # the vertex block itself is complete


def test_unsupported_property_type(tmp_path):
    header = ply_header("ascii", ("vertex", 1, ["float x", "float y", "float z", "int128 w"]))
    path = tmp_path / "t.ply"
    path.write_bytes(header + b"1 2 3 4\n")
    with pytest.raises(
        ReadError, match=r"header line 7: field type 'int128'.*\(got 'property int128 w'\)"
    ):
        read_points(path)


def test_float_list_count_type(tmp_path):
    header = ply_header("ascii", ("vertex", 1, XYZ), ("face", 0, ["list float int vertex_indices"]))
    path = tmp_path / "t.ply"
    path.write_bytes(header + b"1 2 3\n")
    with pytest.raises(ReadError, match="list count type 'float'.*must be an integer type"):
        read_points(path)


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (b"", "empty file"),
        (b"plx\nformat ascii 1.0\nend_header\n", "not a PLY file"),
        (b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "no 'end_header'"),
        (b"ply\nformat utf8 1.0\nend_header\n", "header line 2: don't understand format 'utf8'"),
        (b"ply\nelement vertex 1\nproperty float x\nend_header\n",
         r"header line 2: expected one of \{format.*got 'element vertex 1'"),
        (b"ply\nformat ascii 1.0\nelement face 0\nend_header\n", "no 'vertex' element"),
        (b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float z\n"
         b"end_header\n1 2\n", "no property 'y'"),
        (b"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
         b"property float z\nend_header\n", "0 records, no points"),
        (b"ply\nformat ascii 1.0\nelement vertex many\nend_header\n", "header line 3"),
    ],
)
def test_malformed_headers(tmp_path, data, message):
    path = tmp_path / "bad.ply"
    path.write_bytes(data)
    with pytest.raises(ReadError, match=message):
        read_points(path)


def test_ascii_non_numeric_names_line_and_property(tmp_path):
    header = ply_header("ascii", ("vertex", 3, XYZ))  # 7 header lines
    path = tmp_path / "nn.ply"
    path.write_bytes(header + b"1 2 3\n4 five 6\n7 8 9\n")
    with pytest.raises(
        ReadError, match=r"line 9: element 'vertex' record 1 property 'y': 'five' is not a number"
    ):
        read_points(path)


def test_ascii_nan_vertex_is_rejected_with_its_line(tmp_path):
    header = ply_header("ascii", ("vertex", 3, XYZ))
    path = tmp_path / "nan.ply"
    path.write_bytes(header + b"1 2 3\n4 5 6\n7 nan 9\n")
    with pytest.raises(ReadError, match=r"vertex 2 \(line 10\): non-finite coordinate"):
        read_points(path)


def test_binary_inf_vertex_is_rejected(tmp_path):
    header = ply_header("binary_little_endian", ("vertex", 2, XYZ))
    path = tmp_path / "inf.ply"
    path.write_bytes(header + np.array([[1, 2, 3], [np.inf, 0, 0]], "<f4").tobytes())
    with pytest.raises(ReadError, match=r"vertex 1: non-finite coordinate \[inf, 0.0, 0.0\]"):
        read_points(path)


def test_ascii_truncated(tmp_path):
    header = ply_header("ascii", ("vertex", 4, XYZ))
    path = tmp_path / "short.ply"
    path.write_bytes(header + b"1 2 3\n4 5 6\n")
    with pytest.raises(ReadError, match=r"truncated ASCII PLY: element 'vertex' declares 4 rec"):
        read_points(path)


def test_face_errors(tmp_path):
    header = ply_header("ascii", ("vertex", 3, XYZ), ("face", 2, ["list uchar int vertex_indices"]))
    path = tmp_path / "f.ply"
    path.write_bytes(header + b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 5\n")
    with pytest.raises(ReadError, match=r"PLY face 1 has vertex indices \[0, 1, 5\], out of range"):
        read_mesh(path)
    path.write_bytes(header + b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n")
    with pytest.raises(ReadError, match=r"PLY face 1 has 2 vertices"):
        read_mesh(path)


@pytest.mark.parametrize("gap", ["\n", " \t\n", "\r\n"])
def test_ascii_blank_line_inside_the_body_is_named(tmp_path, gap):
    header = ply_header("ascii", ("vertex", 3, XYZ))  # 7 header lines
    path = tmp_path / "gap.ply"
    path.write_bytes(header + f" 1 2 3\n 4 5 6\n{gap}7 8 9\n".encode())
    with pytest.raises(ReadError, match=r"gap\.ply: line 10: element 'vertex' record 2"):
        read_points(path)
    path.write_bytes(header + b" 1 2 3\n\t4 5 6\n 7 8 9\n\n")  # indented records, trailing gap
    np.testing.assert_array_equal(read_points(path).points, [[1, 2, 3], [4, 5, 6], [7, 8, 9]])


def test_binary_point_cloud_with_an_empty_face_element(tmp_path, rng):
    points = rng.normal(size=(100, 3)).astype("<f4")
    header = ply_header("binary_little_endian", ("vertex", 100, XYZ),
                        ("face", 0, ["list uchar int vertex_indices"]))
    path = tmp_path / "cloud.ply"
    path.write_bytes(header + points.tobytes())
    mesh = read_mesh(path)
    np.testing.assert_array_equal(mesh.vertices, points)
    assert mesh.n_faces == 0
