"""LAS / LAZ through the optional laspy."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from crustmesh.errors import BackendUnavailableError, ReadError
from crustmesh.io import LasBackendError, read_points


def test_missing_laspy_gives_the_install_hint(tmp_path, monkeypatch):
    path = tmp_path / "scan.las"
    path.write_bytes(b"LASF")
    monkeypatch.setitem(sys.modules, "laspy", None)  # makes `import laspy` fail
    with pytest.raises(LasBackendError, match=r"pip install crustmesh\[las\]") as info:
        read_points(path)
    assert isinstance(info.value, ReadError) and isinstance(info.value, BackendUnavailableError)


def test_las_round_trip(tmp_path, rng):
    laspy = pytest.importorskip("laspy")
    xyz = np.round(rng.uniform(-100, 100, (300, 3)), 3)
    header = laspy.LasHeader(point_format=3, version="1.2")
    header.offsets = [0.0, 0.0, 0.0]
    header.scales = [0.001, 0.001, 0.001]
    las = laspy.LasData(header)
    las.x, las.y, las.z = xyz[:, 0], xyz[:, 1], xyz[:, 2]
    color16 = rng.integers(0, 2**16, (300, 3)).astype(np.uint16)
    las.red, las.green, las.blue = color16.T
    intensity = rng.integers(0, 2**16, 300).astype(np.uint16)
    las.intensity = intensity
    las.classification = np.full(300, 2, np.uint8)  # ground
    path = tmp_path / "scan.las"
    las.write(str(path))
    cloud = read_points(path)
    np.testing.assert_allclose(cloud.points, xyz, atol=1e-9)
    assert cloud.format == "las" and cloud.n_rows == 300
    np.testing.assert_array_equal(cloud.point_data["color"], (color16 >> 8).astype(np.uint8))
    assert cloud.point_data["color"].dtype == np.uint8
    np.testing.assert_array_equal(cloud.point_data["intensity"], intensity)
    np.testing.assert_array_equal(cloud.point_data["classification"], 2)
    assert not {"X", "Y", "Z", "red"} & set(cloud.point_data)


def test_not_a_las_file(tmp_path):
    pytest.importorskip("laspy")
    path = tmp_path / "junk.las"
    path.write_bytes(b"not a las file" * 20)
    with pytest.raises(ReadError, match=r"junk\.las: not a readable LAS/LAZ file"):
        read_points(path)
