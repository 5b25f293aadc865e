"""Open3D point clouds in, Open3D triangle meshes out and back, checked by Open3D itself."""

from __future__ import annotations

import math

import numpy as np
import pytest

import crustmesh
from crustmesh import Mesh, interop
from crustmesh.errors import InputError, InputTypeError

o3d = pytest.importorskip("open3d")


def test_reconstruct_an_open3d_point_cloud_keeps_colours_and_normals(sphere):
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(sphere.points))
    colors = np.random.default_rng(2).random((len(sphere.points), 3))
    cloud.colors = o3d.utility.Vector3dVector(colors)
    cloud.normals = o3d.utility.Vector3dVector(sphere.normals)
    mesh = crustmesh.reconstruct(cloud)
    assert mesh.diagnostics.is_watertight
    np.testing.assert_array_equal(mesh.vertices, sphere.points)
    np.testing.assert_array_equal(mesh.vertex_data["color"], np.rint(colors * 255))
    np.testing.assert_array_equal(mesh.vertex_data["normal"], sphere.normals)


def test_tensor_point_cloud_and_its_attributes(sphere):
    cloud = o3d.t.geometry.PointCloud(o3d.core.Tensor(sphere.points))
    intensity = np.arange(len(sphere.points), dtype=np.float32)[:, None]
    cloud.point.intensity = o3d.core.Tensor(intensity)
    got = interop.point_cloud(cloud)
    np.testing.assert_array_equal(got.points, sphere.points)
    np.testing.assert_array_equal(got.point_data["intensity"], np.arange(len(sphere.points)))


def test_to_open3d_is_a_closed_oriented_mesh_for_open3d(sphere_mesh):
    out = sphere_mesh.to_open3d()
    assert isinstance(out, o3d.geometry.TriangleMesh)
    np.testing.assert_array_equal(np.asarray(out.vertices), sphere_mesh.vertices)
    np.testing.assert_array_equal(np.asarray(out.triangles), sphere_mesh.faces)
    assert out.is_watertight() and out.is_orientable() and out.is_edge_manifold()
    # Outward faces: Open3D's signed volume is that of the unit ball, less the chords' share.
    assert out.get_volume() == pytest.approx(4 / 3 * math.pi, rel=0.01)
    colors = np.asarray(out.vertex_colors) * 255
    np.testing.assert_allclose(colors, sphere_mesh.vertex_data["color"])
    np.testing.assert_allclose(np.asarray(out.vertex_normals), sphere_mesh.vertex_data["normal"])


def test_from_open3d_round_trip(sphere_mesh):
    back = Mesh.from_open3d(sphere_mesh.to_open3d())
    np.testing.assert_array_equal(back.vertices, sphere_mesh.vertices)
    np.testing.assert_array_equal(back.faces, sphere_mesh.faces)
    np.testing.assert_array_equal(back.vertex_data["color"], sphere_mesh.vertex_data["color"])
    np.testing.assert_array_equal(back.vertex_data["normal"], sphere_mesh.vertex_data["normal"])


def test_from_open3d_of_its_own_sphere():
    mesh = Mesh.from_open3d(o3d.geometry.TriangleMesh.create_sphere(radius=2.0, resolution=10))
    np.testing.assert_allclose(np.linalg.norm(mesh.vertices, axis=1), 2.0)
    topo = crustmesh.quality.mesh_topology(mesh.faces, mesh.n_vertices)
    assert topo.is_watertight and topo.euler_characteristic == 2


def test_invalid_input(sphere, sphere_mesh):
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(sphere.points))
    with pytest.raises(InputTypeError, match=r"needs an Open3D TriangleMesh; got open3d Point"):
        Mesh.from_open3d(cloud)
    with pytest.raises(InputTypeError, match=r"open3d LineSet is not an Open3D PointCloud"):
        crustmesh.reconstruct(o3d.geometry.LineSet())
    bad = Mesh(sphere_mesh.vertices, sphere_mesh.faces,
               vertex_data={"color": np.zeros(sphere_mesh.n_vertices)})
    with pytest.raises(InputError, match=r"vertex_data\['color'\] must be a \(N, 3\) or \(N, 4\)"):
        bad.to_open3d()


def test_write_points_keeps_an_open3d_clouds_colours_and_normals(sphere, tmp_path):
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(sphere.points))
    cloud.normals = o3d.utility.Vector3dVector(sphere.normals)
    cloud.colors = o3d.utility.Vector3dVector(np.full((len(sphere.points), 3), 0.2))
    crustmesh.write_points(tmp_path / "c.ply", cloud)
    back = crustmesh.read_points(tmp_path / "c.ply")
    np.testing.assert_array_equal(back.points, sphere.points)
    np.testing.assert_array_equal(back.point_data["normal"], sphere.normals)
    np.testing.assert_array_equal(back.point_data["color"], np.full((len(sphere.points), 3), 51))


def test_from_a_tensor_triangle_mesh():
    legacy = o3d.geometry.TriangleMesh.create_torus()
    legacy.compute_vertex_normals()
    mesh = Mesh.from_open3d(o3d.t.geometry.TriangleMesh.from_legacy(legacy))
    np.testing.assert_allclose(mesh.vertices, np.asarray(legacy.vertices))
    np.testing.assert_array_equal(mesh.faces, np.asarray(legacy.triangles))
    np.testing.assert_allclose(mesh.vertex_data["normal"], np.asarray(legacy.vertex_normals),
                               rtol=1e-6)
    topo = crustmesh.quality.mesh_topology(mesh.faces, mesh.n_vertices)
    assert topo.is_watertight and topo.genus == 1
