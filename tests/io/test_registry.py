"""The extension registry and the dispatching entry points."""

from __future__ import annotations

import numpy as np
import pytest

from crustmesh import Mesh
from crustmesh.errors import ReadError, WriteError
from crustmesh.io import (
    PointCloud,
    _registry,
    read_mesh,
    read_points,
    register_reader,
    register_writer,
    supported_extensions,
    write_mesh,
    write_points,
)


def test_supported_extensions_cover_the_documented_formats():
    assert set(supported_extensions("read_points")) >= {
        ".pts", ".xyz", ".txt", ".csv", ".ply", ".off", ".obj", ".pcd", ".mat", ".npy",
        ".las", ".laz",
    }
    assert set(supported_extensions("read_mesh")) == {".ply", ".obj", ".off", ".stl"}
    assert set(supported_extensions("write_mesh")) == {".ply", ".obj", ".off", ".stl"}
    assert set(supported_extensions("write_points")) == {".ply", ".xyz", ".pts", ".npy"}


def test_supported_extensions_rejects_unknown_kind():
    with pytest.raises(ValueError, match="kind must be one of .*got 'read'"):
        supported_extensions("read")


def test_unknown_extension_read_lists_supported(tmp_path):
    path = tmp_path / "cloud.foo"
    path.write_text("1 2 3\n")
    with pytest.raises(ReadError, match=r"cloud\.foo.*'\.foo'.*supported: .*\.pcd.*\.pts"):
        read_points(path)
    with pytest.raises(ReadError, match=r"read_mesh does not support '\.foo'.*\.stl"):
        read_mesh(path)


def test_no_extension(tmp_path):
    path = tmp_path / "cloud"
    path.write_text("1 2 3\n")
    with pytest.raises(ReadError, match="no extension"):
        read_points(path)


def test_known_extension_wrong_operation_has_a_hint(tmp_path):
    path = tmp_path / "cloud.pts"
    path.write_text("1 2 3\n")
    with pytest.raises(ReadError, match=r"\.pts files are supported by read_points"):
        read_mesh(path)


def test_unknown_extension_write(tmp_path, tetra):
    with pytest.raises(WriteError, match=r"out\.foo.*write_mesh does not support '\.foo'"):
        write_mesh(tmp_path / "out.foo", tetra)
    with pytest.raises(WriteError, match=r"write_points does not support '\.off'"):
        write_points(tmp_path / "out.off", tetra.vertices)
    assert list(tmp_path.iterdir()) == []


def test_extension_is_case_insensitive(tmp_path):
    path = tmp_path / "CLOUD.PTS"
    path.write_text("1 2 3\n4 5 6\n")
    assert read_points(path).points.shape == (2, 3)


def test_missing_file_names_the_path(tmp_path):
    path = tmp_path / "absent.ply"
    with pytest.raises(FileNotFoundError, match="absent.ply"):
        read_points(path)
    with pytest.raises(FileNotFoundError, match="absent.ply"):
        read_mesh(path)


def test_directory_is_a_read_error(tmp_path):
    folder = tmp_path / "folder.pts"
    folder.mkdir()
    with pytest.raises(ReadError, match="is a directory"):
        read_points(folder)


def test_variable_only_for_mat(tmp_path):
    path = tmp_path / "cloud.pts"
    path.write_text("1 2 3\n")
    with pytest.raises(ValueError, match=r"variable= applies only to \.mat.*\.pts"):
        read_points(path, variable="p")


def test_path_type_is_checked():
    with pytest.raises(TypeError, match="path must be a str or os.PathLike; got int"):
        read_points(3)


def test_register_custom_format(tmp_path, monkeypatch):
    monkeypatch.setattr(_registry, "_FORMATS", dict(_registry._FORMATS))

    def read_semicolons(path):
        rows = [line.split(";") for line in path.read_text().splitlines() if line]
        pts = np.array(rows, dtype=float)
        return PointCloud(pts, source=str(path), format="semi")

    def write_semicolons(fh, points, *, binary):
        for row in points:
            fh.write(";".join(repr(float(v)) for v in row).encode() + b"\n")

    register_reader("semi", points=read_semicolons)
    register_writer(".SEMI", points=write_semicolons)
    path = tmp_path / "cloud.semi"
    points = np.array([[0.1, 0.2, 0.3], [1, 2, 3]])
    write_points(path, points)
    cloud = read_points(path)
    assert cloud.format == "semi"
    np.testing.assert_array_equal(cloud.points, points)
    assert ".semi" in supported_extensions("read_points")


def test_pointcloud_behaves_like_an_array():
    cloud = PointCloud(np.arange(12.0).reshape(4, 3), source="x.pts", format="pts")
    assert cloud.n_rows == 4 and cloud.n_dropped == 0 and len(cloud) == 4
    np.testing.assert_array_equal(np.asarray(cloud), cloud.points)
    assert np.asarray(cloud, dtype=np.float32).dtype == np.float32
    assert "n_points=4" in repr(cloud) and "format='pts'" in repr(cloud)
    with pytest.raises(AttributeError):
        cloud.format = "ply"  # frozen


def test_pointcloud_accepted_by_mesh(tmp_path):
    path = tmp_path / "c.xyz"
    path.write_text("0 0 0\n1 0 0\n0 1 0\n")
    mesh = Mesh(read_points(path), np.array([[0, 1, 2]]))
    assert mesh.n_vertices == 3
