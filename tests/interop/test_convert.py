"""Recognising other libraries' point clouds; pandas and laspy; the missing-library error."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import crustmesh
from crustmesh import interop
from crustmesh.errors import BackendUnavailableError, InputError, InputTypeError


def test_import_crustmesh_loads_no_optional_library():
    code = ("import sys, crustmesh, crustmesh.interop; print(sorted(m for m in sys.modules "
            "if m.split('.')[0] in ('open3d', 'trimesh', 'pyvista', 'pandas', 'laspy', 'vtk')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_plain_arrays_and_lists_are_not_foreign():
    assert not interop.is_foreign(np.zeros((4, 3)))
    assert not interop.is_foreign([[0, 0, 0]])
    assert interop.point_data(np.zeros((4, 3))) == {}
    cloud = interop.point_cloud([[0, 0, 0], [1, 2, 3]])
    assert cloud.format == "numpy" and cloud.points.dtype == np.float64


def test_read_points_cloud_keeps_its_point_data(tmp_path, sphere):
    path = tmp_path / "c.ply"
    color = np.tile(np.array([[10, 20, 30]], np.uint8), (len(sphere.points), 1))
    crustmesh.write_points(path, sphere.points, point_data={"color": color})
    mesh = crustmesh.reconstruct(crustmesh.read_points(path))
    np.testing.assert_array_equal(mesh.vertex_data["color"], color)


def test_dataframe_columns_in_any_case(sphere):
    pd = pytest.importorskip("pandas")
    pts = sphere.points
    rng = np.random.default_rng(1)
    rgb = rng.integers(0, 256, (len(pts), 3))
    frame = pd.DataFrame({
        "X": pts[:, 0], "y": pts[:, 1], "Z": pts[:, 2],
        "intensity": np.arange(len(pts), dtype=np.uint16),
        "Red": rgb[:, 0], "green": rgb[:, 1], "BLUE": rgb[:, 2],
        "nx": sphere.normals[:, 0], "ny": sphere.normals[:, 1], "nz": sphere.normals[:, 2],
        "label": ["a"] * len(pts),  # not a number: left out
    })
    mesh = crustmesh.reconstruct(frame)
    assert mesh.diagnostics.is_watertight
    np.testing.assert_array_equal(mesh.vertices, pts)
    np.testing.assert_array_equal(mesh.vertex_data["intensity"], np.arange(len(pts)))
    np.testing.assert_array_equal(mesh.vertex_data["color"], rgb.astype(np.uint8))
    np.testing.assert_allclose(mesh.vertex_data["normal"], sphere.normals)
    assert "label" not in mesh.vertex_data


def test_invalid_input():
    pd = pytest.importorskip("pandas")
    frame = pd.DataFrame({"x": [0.0, 1, 0, 0], "y": [0.0, 0, 1, 0], "w": [0.0, 0, 0, 1]})
    with pytest.raises(InputError, match=r"DataFrame has no column 'z'.*'x', 'y', 'w'"):
        crustmesh.reconstruct(frame)
    frame["z"] = ["a", "b", "c", "d"]
    with pytest.raises(InputTypeError, match=r"column 'z' must hold numbers; got dtype"):
        crustmesh.reconstruct(frame)
    frame["Z"] = 1.0
    with pytest.raises(InputError, match=r"several columns named 'z'"):
        interop.coordinates(frame)
    with pytest.raises(InputTypeError, match=r"pandas Series is not a DataFrame"):
        crustmesh.reconstruct(frame["x"])
    with pytest.raises(InputTypeError, match=r"got dict"):
        interop.coordinates({"x": 1})


def test_non_finite_foreign_points_are_refused_by_row():
    pd = pytest.importorskip("pandas")
    frame = pd.DataFrame({"x": [0.0, 1, 0, np.nan], "y": [0.0, 0, 1, 0], "z": [0.0, 0, 0, 1]})
    with pytest.raises(InputError, match=r"row 3 is \[nan, 0.0, 1.0\]"):
        crustmesh.reconstruct(frame)


def test_las_data_scaled_coordinates_and_dimensions(sphere):
    laspy = pytest.importorskip("laspy")
    header = laspy.LasHeader(point_format=3, version="1.2")
    header.offsets = [1000.0, 2000.0, 50.0]
    header.scales = [1e-6, 1e-6, 1e-6]
    las = laspy.LasData(header)
    xyz = sphere.points * 10 + header.offsets
    las.x, las.y, las.z = xyz.T
    las.intensity = np.arange(len(xyz), dtype=np.uint16)
    red = np.full(len(xyz), 0xABCD, np.uint16)  # 16-bit colour: its high byte is kept
    las.red, las.green, las.blue = red, red, red
    cloud = interop.point_cloud(las)
    assert cloud.format == "laspy" and cloud.source == "laspy LasData"
    np.testing.assert_allclose(cloud.points, xyz, atol=1e-6)
    assert "X" not in cloud.point_data and "red" not in cloud.point_data
    np.testing.assert_array_equal(cloud.point_data["color"], np.full((len(xyz), 3), 0xAB))
    mesh = crustmesh.reconstruct(las)
    assert mesh.diagnostics.is_watertight
    np.testing.assert_array_equal(mesh.vertex_data["intensity"], np.arange(len(xyz)))


def test_a_missing_library_names_the_extra(monkeypatch, sphere_mesh):
    for module, convert in (("trimesh", sphere_mesh.to_trimesh),
                            ("open3d", sphere_mesh.to_open3d),
                            ("pyvista", sphere_mesh.to_pyvista)):
        monkeypatch.setitem(sys.modules, module, None)  # makes `import module` fail
        with pytest.raises(BackendUnavailableError, match=r"pip install 'crustmesh\[interop\]'"):
            convert()
        assert issubclass(BackendUnavailableError, ImportError)


def test_colours_convert_between_fractions_bytes_and_16_bits():
    from crustmesh.interop._convert import color_to_float, color_to_uint8

    np.testing.assert_array_equal(color_to_uint8(np.array([[0.0, 0.5, 1.0]])), [[0, 128, 255]])
    np.testing.assert_array_equal(color_to_uint8(np.array([[0, 255, 3]])), [[0, 255, 3]])
    np.testing.assert_array_equal(color_to_uint8(np.array([[0, 65535, 256]], np.uint16)),
                                  [[0, 255, 1]])
    np.testing.assert_array_equal(color_to_uint8(np.array([[0.0, 128.0, 255.0]])), [[0, 128, 255]])
    np.testing.assert_allclose(color_to_float(np.array([[0, 51, 255]], np.uint8)), [[0, 0.2, 1]])
