"""The real files in ../shared/data (see SOURCES.md there): counts, bounding boxes, topology."""

from __future__ import annotations

import numpy as np
import pytest

from crustmesh.io import read_mesh, read_points, write_mesh

# Bounding boxes as SOURCES.md states them; each value is checked to the decimals written there.
BBOXES = {
    "knot.pts": (("-9.34", "-8.89", "-6.74"), ("9.32", "8.94", "6.78")),
    "hotdogs.pts": (("-4.78", "-3.39", "-1.56"), ("7.14", "6.95", "2.13")),
    "knot.mat": (("0.1048", "0.1", "0.1"), ("0.8952", "0.9", "0.4835")),
    "block.mat": (("-8.2", "-10", "-19"), ("11.8", "10", "19")),
    "hippo.mat": (("-25.72", "-13.47", "-7.56"), ("25.72", "13.47", "7.56")),
    "bunny.ply": (("-0.0947", "0.0330", "-0.0619"), ("0.0610", "0.1873", "0.0588")),
    "bun000.ply": (("-0.0948", "0.0357", "-0.0587"), ("0.0610", "0.1879", "0.0587")),
    "armadillo.obj": (("-0.435", "-0.573", "-0.379"), ("0.403", "0.427", "0.383")),
    "fandisk.off": (("0", "12.61", "-2.68"), ("4.83", "17.85", "0")),
    "fertility.off": (("-75.66", "-76.53", "-36.82"), ("123.54", "67.78", "36.45")),
    "spot.obj": (("-0.472", "-0.737", "-0.669"), ("0.472", "0.954", "1.049")),
    "table_scene_mug_stereo_textured.pcd": (("-0.456", "-0.511", "0.690"),
                                            ("0.715", "0.179", "2.593")),
}

# Point counts as SOURCES.md's summary table states them (the PCD: its finite cells).
POINT_COUNTS = {
    "knot.pts": 1281, "hotdogs.pts": 1748, "knot.mat": 10000, "block.mat": 2132,
    "hippo.mat": 23105, "bunny.ply": 35947, "bun000.ply": 40256, "armadillo.obj": 43243,
    "fandisk.off": 7229, "fertility.off": 4494, "spot.obj": 2930,
    "table_scene_mug_stereo_textured.pcd": 209280,
}

# As SOURCES.md states: vertices, faces, Euler characteristic over the vertices faces use,
# boundary edges.
MESHES = {
    "bunny.ply": (35947, 69451, -3, 223),
    "armadillo.obj": (43243, 86482, 2, 0),
    "fandisk.off": (7229, 14454, 2, 0),
    "fertility.off": (4494, 9000, -6, 0),
    "spot.obj": (2930, 5856, 2, 0),
}


def decimals(text: str) -> int:
    return len(text.split(".")[1]) if "." in text else 0


def assert_matches_stated(actual: np.ndarray, stated: tuple[str, ...], what: str) -> None:
    for value, text in zip(actual, stated, strict=True):
        tolerance = 0.5 * 10.0 ** -decimals(text) + 1e-9
        assert abs(value - float(text)) <= tolerance, f"{what}: {value} is not {text}"


@pytest.mark.parametrize("name", sorted(POINT_COUNTS))
def test_point_counts_and_bounding_boxes(shared_file, name):
    cloud = read_points(shared_file(name))
    assert cloud.points.shape == (POINT_COUNTS[name], 3)
    assert cloud.points.dtype == np.float64 and cloud.points.flags.c_contiguous
    assert np.isfinite(cloud.points).all()
    low, high = BBOXES[name]
    assert_matches_stated(cloud.points.min(axis=0), low, f"{name} bbox min")
    assert_matches_stated(cloud.points.max(axis=0), high, f"{name} bbox max")


def test_knot_pts_first_row_is_the_origin(shared_file):
    cloud = read_points(shared_file("knot.pts"))
    np.testing.assert_array_equal(cloud.points[0], [0.0, 0.0, 0.0])
    assert (cloud.n_rows, cloud.n_dropped, cloud.format) == (1281, 0, "pts")  # SOURCES.md


def test_mat_files_have_variable_p(shared_file):
    for name in ("knot.mat", "block.mat", "hippo.mat"):
        path = shared_file(name)
        np.testing.assert_array_equal(read_points(path, variable="p").points,
                                      read_points(path).points)


def test_pcd_drops_the_nan_cells(shared_file):
    cloud = read_points(shared_file("table_scene_mug_stereo_textured.pcd"))
    # SOURCES.md: an organized 640 x 480 scan, 307,200 cells of which 209,280 are finite.
    assert cloud.n_dropped == 307200 - 209280
    assert cloud.n_rows == 640 * 480
    assert cloud.format == "pcd"


def edge_counts(faces: np.ndarray) -> np.ndarray:
    edges = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    keys = edges[:, 0] * (int(faces.max()) + 1) + edges[:, 1]
    _, counts = np.unique(keys, return_counts=True)
    return counts


@pytest.mark.parametrize("name", sorted(MESHES))
def test_mesh_counts_and_topology(shared_file, name):
    n_vertices, n_faces, euler, n_boundary = MESHES[name]
    mesh = read_mesh(shared_file(name))
    assert (mesh.n_vertices, mesh.n_faces) == (n_vertices, n_faces)
    counts = edge_counts(mesh.faces)
    used = len(np.unique(mesh.faces))
    assert used - len(counts) + n_faces == euler
    assert int((counts == 1).sum()) == n_boundary
    assert counts.max() == 2  # no non-manifold edges
    np.testing.assert_array_equal(mesh.vertices, read_points(shared_file(name)).points)


def test_bunny_vertex_data_and_unused_vertices(shared_file):
    mesh = read_mesh(shared_file("bunny.ply"))
    assert set(mesh.vertex_data) == {"confidence", "intensity"}
    # SOURCES.md: 35,947 vertices, of which 1,113 are used by no face.
    assert mesh.vertex_data["confidence"].shape == (35947,)
    assert mesh.n_vertices - len(np.unique(mesh.faces)) == 1113


def test_spot_is_not_split_at_uv_seams(shared_file):
    mesh = read_mesh(shared_file("spot.obj"))
    assert mesh.n_vertices == 2930  # a UV-splitting loader gives 3,225 and 576 boundary edges
    assert (edge_counts(mesh.faces) == 2).all()


def test_bun000_range_grid_is_not_read_as_faces(shared_file):
    mesh = read_mesh(shared_file("bun000.ply"))
    assert mesh.n_vertices == 40256 and mesh.n_faces == 0  # SOURCES.md: 40,256 points, a grid


@pytest.mark.parametrize("name", ["bunny.ply", "spot.obj"])
@pytest.mark.parametrize(("suffix", "binary"), [(".ply", True), (".ply", False), (".obj", True),
                                                (".off", True), (".stl", True), (".stl", False)])
def test_real_meshes_survive_every_writer(shared_file, tmp_path, name, suffix, binary):
    mesh = read_mesh(shared_file(name))
    path = tmp_path / f"copy{suffix}"
    write_mesh(path, mesh, binary=binary)
    back = read_mesh(path)
    if suffix == ".stl":  # a triangle soup: compare corner coordinates; binary is float32
        expected = mesh.vertices.astype(np.float32) if binary else mesh.vertices
        np.testing.assert_array_equal(back.vertices[back.faces], expected[mesh.faces])
        assert back.n_vertices == len(np.unique(mesh.faces))
    else:
        np.testing.assert_array_equal(back.vertices, mesh.vertices)
        np.testing.assert_array_equal(back.faces, mesh.faces)
    if suffix == ".ply":
        for key, values in mesh.vertex_data.items():
            np.testing.assert_array_equal(back.vertex_data[key], values)
