"""trimesh point clouds and meshes in and out, checked by trimesh itself."""

from __future__ import annotations

import math

import numpy as np
import pytest

import crustmesh
from crustmesh import Mesh
from crustmesh.errors import InputTypeError

trimesh = pytest.importorskip("trimesh")


def test_reconstruct_a_trimesh_point_cloud_keeps_its_colours(sphere):
    colors = np.random.default_rng(3).integers(0, 256, (len(sphere.points), 4)).astype(np.uint8)
    mesh = crustmesh.reconstruct(trimesh.PointCloud(sphere.points, colors=colors))
    assert mesh.diagnostics.is_watertight
    np.testing.assert_array_equal(mesh.vertex_data["color"], colors)


def test_reconstruct_the_vertices_of_a_trimesh():
    source = trimesh.creation.icosphere(subdivisions=4)
    mesh = crustmesh.reconstruct(source)
    np.testing.assert_array_equal(mesh.vertices, source.vertices)
    assert mesh.diagnostics.is_watertight and mesh.diagnostics.genus == 0
    assert "normal" not in mesh.vertex_data  # trimesh would compute them: not the source's data


def test_to_trimesh_is_watertight_outward_and_keeps_vertex_data(sphere_mesh):
    out = sphere_mesh.to_trimesh()
    assert isinstance(out, trimesh.Trimesh)
    np.testing.assert_array_equal(out.vertices, sphere_mesh.vertices)
    np.testing.assert_array_equal(out.faces, sphere_mesh.faces)  # process=False: order kept
    assert out.is_watertight and out.is_winding_consistent and out.euler_number == 2
    assert out.volume == pytest.approx(4 / 3 * math.pi, rel=0.01)  # positive: outward
    np.testing.assert_array_equal(out.visual.vertex_colors[:, :3], sphere_mesh.vertex_data["color"])
    np.testing.assert_allclose(out.vertex_normals, sphere_mesh.vertex_data["normal"])
    np.testing.assert_array_equal(out.vertex_attributes["pole_vector"],
                                  sphere_mesh.vertex_data["pole_vector"])


def test_from_trimesh_round_trip(sphere_mesh):
    back = Mesh.from_trimesh(sphere_mesh.to_trimesh())
    np.testing.assert_array_equal(back.faces, sphere_mesh.faces)
    color = back.vertex_data["color"]
    np.testing.assert_array_equal(color[:, :3], sphere_mesh.vertex_data["color"])
    np.testing.assert_allclose(back.vertex_data["normal"], sphere_mesh.vertex_data["normal"])
    for key in ("pole_vector", "polar_radius", "on_hull"):
        np.testing.assert_array_equal(back.vertex_data[key], sphere_mesh.vertex_data[key])


def test_invalid_input(sphere):
    with pytest.raises(InputTypeError, match=r"needs a trimesh.Trimesh; got trimesh PointCloud"):
        Mesh.from_trimesh(trimesh.PointCloud(sphere.points))
