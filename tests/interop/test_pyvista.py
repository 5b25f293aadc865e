"""PyVista PolyData in and out, checked by PyVista itself."""

from __future__ import annotations

import math

import numpy as np
import pytest

import crustmesh
from crustmesh import Mesh
from crustmesh.errors import InputError, InputTypeError

pv = pytest.importorskip("pyvista")


def test_reconstruct_polydata_points_keeps_point_arrays(sphere):
    cloud = pv.PolyData(sphere.points)
    cloud.point_data["Normals"] = sphere.normals
    cloud.point_data["height"] = sphere.points[:, 2]
    mesh = crustmesh.reconstruct(cloud)
    assert mesh.diagnostics.is_watertight
    np.testing.assert_array_equal(mesh.vertex_data["normal"], sphere.normals)
    np.testing.assert_array_equal(mesh.vertex_data["height"], sphere.points[:, 2])


def test_to_pyvista_is_closed_and_carries_point_arrays(sphere_mesh):
    out = sphere_mesh.to_pyvista()
    assert isinstance(out, pv.PolyData) and out.is_all_triangles
    assert out.n_open_edges == 0
    assert out.volume == pytest.approx(4 / 3 * math.pi, rel=0.01)
    np.testing.assert_array_equal(out.point_data["RGB"], sphere_mesh.vertex_data["color"])
    np.testing.assert_array_equal(out.point_data["Normals"], sphere_mesh.vertex_data["normal"])
    np.testing.assert_array_equal(out.point_data["polar_radius"],
                                  sphere_mesh.vertex_data["polar_radius"])
    # Outward: VTK's own normals (from the face order, no reorientation) agree with the truth.
    computed = out.compute_normals(auto_orient_normals=False, consistent_normals=False,
                                   split_vertices=False)
    assert (np.einsum("ij,ij->i", computed.point_data["Normals"],
                      sphere_mesh.vertex_data["normal"]) > 0).all()


def test_from_pyvista_round_trip_with_edges(sphere_mesh):
    mesh = Mesh(sphere_mesh.vertices, sphere_mesh.faces, vertex_data=sphere_mesh.vertex_data,
                edges=[[0, 1], [1, 2]])
    back = Mesh.from_pyvista(mesh.to_pyvista())
    np.testing.assert_array_equal(back.faces, mesh.faces)
    np.testing.assert_array_equal(back.edges, [[0, 1], [1, 2]])
    for key, values in mesh.vertex_data.items():
        np.testing.assert_array_equal(back.vertex_data[key], values)


def test_from_pyvista_triangulates_polygons_and_splits_polylines():
    square = pv.PolyData(np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0.0]]),
                         faces=[4, 0, 1, 2, 3], lines=[3, 0, 1, 2])
    mesh = Mesh.from_pyvista(square)
    assert mesh.n_faces == 2
    a, b, c = (mesh.vertices[mesh.faces[:, k]] for k in range(3))
    assert 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum() == pytest.approx(1.0)
    np.testing.assert_array_equal(mesh.edges, [[0, 1], [1, 2]])


def test_invalid_input(sphere_mesh):
    grid = pv.ImageData(dimensions=(3, 3, 3))
    with pytest.raises(InputTypeError, match=r"needs a pyvista.PolyData; got pyvista ImageData"):
        Mesh.from_pyvista(grid)
    bad = Mesh(sphere_mesh.vertices, sphere_mesh.faces,
               vertex_data={"tensor": np.zeros((sphere_mesh.n_vertices, 3, 3))})
    with pytest.raises(InputError, match=r"vertex_data\['tensor'\] must be an \(N,\) or \(N, k\)"):
        bad.to_pyvista()
