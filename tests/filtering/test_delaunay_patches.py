"""delaunay_patches: holes cut into a closed crust come back closed with Delaunay faces."""

from __future__ import annotations

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets
from crustmesh.delaunay import delaunay_tetrahedra
from crustmesh.filtering import _delaunay_patches
from crustmesh.filtering._delaunay_patches import delaunay_patches
from crustmesh.quality import mesh_topology

from ._checks import assert_output_rules

pytestmark = pytest.mark.usefixtures("native")


def _face_set(faces):
    return {tuple(sorted(f)) for f in np.asarray(faces).tolist()}


@pytest.mark.parametrize("whole_below", [10**9, 0], ids=["whole", "near-loops"])
@pytest.mark.parametrize(("make", "genus"), [(datasets.sphere, 0), (datasets.torus, 1),
                                             (datasets.knot, 1)])
def test_a_cut_out_disk_is_closed_with_delaunay_faces(make, genus, whole_below, monkeypatch):
    monkeypatch.setattr(_delaunay_patches, "_WHOLE_BELOW", whole_below)
    points = make(5000, rng=1).points
    raw = crustmesh.reconstruct(points, "crust", filter=None)
    mesh = crustmesh.reconstruct(points, "crust")
    vertices, faces = mesh.vertices, mesh.faces
    assert mesh_topology(faces, len(vertices)).is_watertight
    rng = np.random.default_rng(0)
    for _ in range(3):
        centre = vertices[rng.integers(len(vertices))]
        distance = np.linalg.norm(vertices - centre, axis=1)
        cut = (distance[faces] < np.sort(distance)[30]).all(axis=1)
        holed = faces[~cut]
        before = mesh_topology(holed, len(vertices))
        assert before.n_boundary_loops == 1
        result = delaunay_patches(vertices, holed, raw.faces, max_edges=200)
        assert result.n_loops == 1 and result.n_attempts == 1
        closed = np.concatenate([holed[result.keep], result.faces])
        topo = assert_output_rules(vertices, closed)
        assert topo.is_watertight and topo.genus == genus and topo.n_components == 1
        assert topo.n_vertices_used == len(vertices)
        # Every patch face is a face of the samples' Delaunay triangulation.
        tets = delaunay_tetrahedra(vertices).tetrahedra
        facets = _face_set(np.concatenate([tets[:, [1, 2, 3]], tets[:, [0, 2, 3]],
                                           tets[:, [0, 1, 3]], tets[:, [0, 1, 2]]]))
        assert _face_set(result.faces) <= facets
        # Measured: the cut-out faces themselves come back on the sphere (3 of 3 disks).
        if make is datasets.sphere:
            assert _face_set(closed) == _face_set(faces)


def test_a_closed_mesh_is_left_alone():
    sample = datasets.sphere(2000, rng=0)
    mesh = crustmesh.reconstruct(sample.points, "crust")
    result = delaunay_patches(mesh.vertices, mesh.faces, mesh.faces, max_edges=200)
    assert result.n_loops == 0 and result.n_attempts == 0 and result.keep.all()
    assert len(result.faces) == 0
