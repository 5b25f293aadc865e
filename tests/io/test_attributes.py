"""Per-point attributes (colours, intensity, normals) from PLY, PCD and LAS, and back to PLY."""

from __future__ import annotations

import numpy as np
import pytest

from crustmesh import datasets
from crustmesh.cli import main
from crustmesh.errors import CrustmeshWarning, WriteError
from crustmesh.io import read_mesh, read_points, write_points


def attributes(rng, n):
    return {
        "color": rng.integers(0, 256, (n, 3)).astype(np.uint8),
        "intensity": rng.random(n).astype(np.float32),
        "normal": rng.normal(size=(n, 3)),
        "label": rng.integers(-5, 5, n).astype(np.int16),
    }


@pytest.mark.parametrize("binary", [True, False])
def test_ply_points_round_trip_with_attributes(tmp_path, rng, binary):
    points = rng.normal(size=(500, 3))
    data = attributes(rng, 500)
    path = tmp_path / "scan.ply"
    write_points(path, points, binary=binary, point_data=data)
    header = path.read_bytes().split(b"end_header")[0]
    assert b"property uchar red" in header and b"property float intensity" in header
    cloud = read_points(path)
    np.testing.assert_array_equal(cloud.points, points)
    assert set(cloud.point_data) == set(data)
    for key, values in data.items():
        np.testing.assert_array_equal(cloud.point_data[key], values)
        assert cloud.point_data[key].dtype == values.dtype
    # A PointCloud brings its attributes along.
    write_points(tmp_path / "again.ply", cloud)
    np.testing.assert_array_equal(read_points(tmp_path / "again.ply").point_data["color"],
                                  data["color"])


def test_rgba_colours(tmp_path, rng):
    rgba = rng.integers(0, 256, (50, 4)).astype(np.uint8)
    write_points(tmp_path / "a.ply", rng.normal(size=(50, 3)), point_data={"color": rgba})
    assert b"property uchar alpha" in (tmp_path / "a.ply").read_bytes()
    np.testing.assert_array_equal(read_points(tmp_path / "a.ply").point_data["color"], rgba)


def test_formats_without_attributes_warn_and_write_the_points(tmp_path, rng):
    points = rng.normal(size=(10, 3))
    with pytest.warns(CrustmeshWarning, match=r"point_data \['color'\] not written"):
        write_points(tmp_path / "p.xyz", points, point_data={"color": np.zeros((10, 3), "u1")})
    np.testing.assert_array_equal(read_points(tmp_path / "p.xyz").points, points)
    with pytest.raises(WriteError, match=r"point_data\['color'\] must have 10 rows; got 3"):
        write_points(tmp_path / "q.ply", points, point_data={"color": np.zeros((3, 3), "u1")})
    assert not (tmp_path / "q.ply").exists()


def pcd_header(fields, sizes, types, n, data):
    return (f"VERSION 0.7\nFIELDS {' '.join(fields)}\nSIZE {' '.join(map(str, sizes))}\n"
            f"TYPE {' '.join(types)}\nCOUNT {' '.join('1' * len(fields))}\nWIDTH {n}\n"
            f"HEIGHT 1\nPOINTS {n}\nDATA {data}\n").encode()


@pytest.mark.parametrize("data", ["binary", "binary_compressed", "ascii"])
def test_pcd_packed_rgb_and_intensity_follow_the_kept_points(tmp_path, rng, lzf, data):
    n = 40
    dtype = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rgb", "<f4"),
                      ("intensity", "<f4")])
    rec = np.zeros(n, dtype)
    for axis in "xyz":
        rec[axis] = rng.normal(size=n)
    rgb = rng.integers(0, 256, (n, 3)).astype(np.uint32)
    packed = (rgb[:, 0] << 16) | (rgb[:, 1] << 8) | rgb[:, 2]  # PCL's packing, as float32 bits
    rec["rgb"] = packed.view(np.float32)
    rec["intensity"] = rng.random(n)
    rec["y"][[3, 17]] = np.nan  # organised-scan holes: dropped with their attributes
    header = pcd_header(dtype.names, [4] * 5, ["F"] * 5, n, data)
    if data == "binary":
        body = rec.tobytes()
    elif data == "binary_compressed":
        plain = b"".join(np.ascontiguousarray(rec[name]).tobytes() for name in dtype.names)
        packed_body = lzf(plain)
        body = np.array([len(packed_body), len(plain)], "<u4").tobytes() + packed_body
    else:
        body = "".join(" ".join(map(repr, row)) + "\n" for row in rec.tolist()).encode()
    path = tmp_path / "scan.pcd"
    path.write_bytes(header + body)
    cloud = read_points(path)
    keep = np.setdiff1d(np.arange(n), [3, 17])
    assert cloud.n_dropped == 2 and cloud.n_points == n - 2
    np.testing.assert_array_equal(cloud.point_data["color"], rgb[keep].astype(np.uint8))
    np.testing.assert_allclose(cloud.point_data["intensity"], rec["intensity"][keep], rtol=1e-6)
    assert set(cloud.point_data) == {"color", "intensity"}


def test_crust_output_keeps_the_input_colours(tmp_path):
    sample = datasets.sphere(1500, rng=3)
    colors = (np.abs(sample.points) * 255).astype(np.uint8)  # a colour that depends on position
    source = tmp_path / "sphere.ply"
    write_points(source, sample.points, point_data={"color": colors})
    out = tmp_path / "mesh.ply"
    assert main(["-q", "reconstruct", str(source), "-o", str(out)]) == 0
    mesh = read_mesh(out)
    np.testing.assert_array_equal(mesh.vertices, sample.points)
    np.testing.assert_array_equal(mesh.vertex_data["color"], colors)
    assert b"property uchar red" in out.read_bytes()[:2000]


def _coloured_ply(path, points, colors, intensity):
    """A binary PLY point cloud written by plyfile (not by crustmesh): x y z, colour, intensity."""
    plyfile = pytest.importorskip("plyfile")
    vertex = np.empty(len(points), [("x", "f8"), ("y", "f8"), ("z", "f8"), ("red", "u1"),
                                    ("green", "u1"), ("blue", "u1"), ("intensity", "f4")])
    for i, axis in enumerate("xyz"):
        vertex[axis] = points[:, i]
    for i, channel in enumerate(("red", "green", "blue")):
        vertex[channel] = colors[:, i]
    vertex["intensity"] = intensity
    plyfile.PlyData([plyfile.PlyElement.describe(vertex, "vertex")]).write(str(path))


def _colour_by_position(points, colors):
    return {tuple(p): tuple(c) for p, c in zip(points.tolist(), colors.tolist(), strict=True)}


@pytest.mark.parametrize("method", ["crust", "cocone"])
def test_reconstruct_carries_point_data_through_to_the_written_ply(tmp_path, rng, method):
    plyfile = pytest.importorskip("plyfile")
    import crustmesh
    from crustmesh.io import write_mesh

    sample = datasets.sphere(1500, rng=5).points
    points = np.concatenate([sample, sample[:20]])  # 20 exact duplicates, merged by the method
    colors = rng.integers(0, 256, (len(points), 3)).astype(np.uint8)
    colors[-20:] = colors[:20]
    intensity = rng.random(len(points)).astype(np.float32)
    source = tmp_path / "in.ply"
    _coloured_ply(source, points, colors, intensity)
    cloud = read_points(source)
    mesh = crustmesh.reconstruct(cloud, method)
    assert mesh.diagnostics.n_duplicates == 20
    np.testing.assert_array_equal(mesh.vertex_data["color"], colors)
    np.testing.assert_array_equal(mesh.vertex_data["intensity"], intensity)
    out = tmp_path / "out.ply"
    write_mesh(out, mesh)
    vertex = plyfile.PlyData.read(str(out))["vertex"]
    written = np.column_stack([vertex[a] for a in "xyz"])
    used = np.unique(mesh.faces)
    assert len(used) >= 0.99 * len(sample)
    by_position = _colour_by_position(points, colors)
    got = np.column_stack([vertex[c] for c in ("red", "green", "blue")])
    assert got.dtype == np.uint8
    for row in used:  # every vertex a face uses has the colour its input point had
        assert tuple(got[row]) == by_position[tuple(written[row])]
    np.testing.assert_array_equal(vertex["intensity"], intensity)


def test_cli_reconstruct_keeps_colours_of_a_plyfile_cloud(tmp_path, rng):
    plyfile = pytest.importorskip("plyfile")
    points = datasets.torus(2000, rng=2).points
    colors = rng.integers(0, 256, (len(points), 3)).astype(np.uint8)
    source, out = tmp_path / "in.ply", tmp_path / "out.ply"
    _coloured_ply(source, points, colors, np.zeros(len(points), np.float32))
    assert main(["-q", "reconstruct", str(source), "-o", str(out), "--method", "cocone"]) == 0
    ply = plyfile.PlyData.read(str(out))
    vertex, faces = ply["vertex"], np.vstack(ply["face"]["vertex_indices"])
    written = np.column_stack([vertex[a] for a in "xyz"])
    got = np.column_stack([vertex[c] for c in ("red", "green", "blue")])
    by_position = _colour_by_position(points, colors)
    for row in np.unique(faces):
        assert tuple(got[row]) == by_position[tuple(written[row])]


def test_power_crust_drops_point_data(tmp_path, rng):
    import crustmesh
    from crustmesh.io import PointCloud

    points = datasets.sphere(1000, rng=1).points
    cloud = PointCloud(points, source="memory", format="npy",
                       point_data={"color": np.zeros((1000, 3), np.uint8)})
    mesh = crustmesh.reconstruct(cloud, "powercrust")
    assert "color" not in mesh.vertex_data and mesh.n_faces > 0
    assert "color" in crustmesh.reconstruct(cloud, "crust").vertex_data


def test_point_data_of_the_wrong_length_is_refused():
    import crustmesh
    from crustmesh.errors import InputError
    from crustmesh.io import PointCloud

    cloud = PointCloud(datasets.sphere(500, rng=4).points, source="sphere", format="npy")
    cloud.point_data["color"] = np.zeros((3, 3), np.uint8)  # changed after it was checked
    with pytest.raises(InputError, match=r"'color' data has 3 rows for 500 points"):
        crustmesh.reconstruct(cloud)
