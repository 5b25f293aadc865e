"""remove_small_handles: the tunnels the umbrellas leave at sharp edges, cut out and closed."""

from __future__ import annotations

import numpy as np
import pytest

import crustmesh
from crustmesh.filtering import filter_crust
from crustmesh.filtering._handles import remove_small_handles
from crustmesh.quality import mesh_topology, point_mesh_distance, sample_surface

from ._checks import assert_output_rules, signed_volume

pytestmark = pytest.mark.usefixtures("native")


def _box_mesh(size):
    """The 12 outward triangles of the box [0, size] (the true surface; the triangle layout of
    `benchmarks/bench_sharp_shapes.py`, so that equal seeds give equal samples)."""
    sx, sy, sz = size
    v = np.array([[0, 0, 0], [sx, 0, 0], [sx, sy, 0], [0, sy, 0],
                  [0, 0, sz], [sx, 0, sz], [sx, sy, sz], [0, sy, sz]], dtype=float)
    f = np.array([[0, 2, 1], [4, 5, 6], [0, 3, 2], [4, 6, 7], [0, 1, 5], [0, 5, 4],
                  [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7]])
    return v, f


def _box_distance(points, size):
    """Exact distance from `points` (M, 3) to the surface of the box [0, size]."""
    half = np.asarray(size, dtype=float) / 2
    q = np.abs(points - half) - half
    outside = np.linalg.norm(np.maximum(q, 0), axis=1)
    return np.abs(outside + np.minimum(q.max(axis=1), 0))


def test_the_box_mesh_is_a_closed_outward_cube():
    v, f = _box_mesh((1, 2, 3))
    topo = mesh_topology(f, len(v))
    assert topo.is_watertight and topo.genus == 0
    assert signed_volume(v, f) == pytest.approx(6.0)
    assert np.allclose(_box_distance(v, (1, 2, 3)), 0)
    assert _box_distance(np.array([[0.5, 1.0, 1.5]]), (1, 2, 3))[0] == pytest.approx(0.5)


_OPEN = pytest.mark.xfail(strict=True, raises=AssertionError,
    reason="measured: an 8-edge loop at an edge of the thin box stays open (and a handle next to "
    "it stays, genus 1): the minimum-area patch is refused and no Delaunay cut passes the check")


@pytest.mark.slow
@pytest.mark.parametrize(("size", "seed"), [
    ((1, 1, 1), 0), ((1, 1, 1), 1), ((1, 1, 1), 2),
    ((1, 1, 0.05), 0), pytest.param((1, 1, 0.05), 1, marks=_OPEN), ((1, 1, 0.05), 2),
], ids=["cube-0", "cube-1", "cube-2", "thin-box-0", "thin-box-1", "thin-box-2"])
def test_boxes_come_back_closed_of_genus_0_near_the_surface(size, seed):
    """20k uniform samples of a cube and of a thin box (1 x 1 x 0.05), three seeds each, by the
    default path: watertight, one component, genus 0, outward, nothing crossing, within 1% of
    the diagonal of the true surface both ways (before the handle step, the cube's seed 1 and
    the thin box's seed 0 came back of genus 1; `bench_sharp_shapes.py` runs more shapes)."""
    truth_v, truth_f = _box_mesh(size)
    points, _ = sample_surface(truth_v, truth_f, 20_000, rng=np.random.default_rng(seed))
    mesh = crustmesh.reconstruct(points)
    topo = assert_output_rules(mesh.vertices, mesh.faces)
    assert topo.is_watertight, topo.n_boundary_edges
    assert topo.n_components == 1 and topo.genus == 0
    assert signed_volume(mesh.vertices, mesh.faces) > 0
    diag = float(np.linalg.norm(size))
    ours, _ = sample_surface(mesh.vertices, mesh.faces, 20_000, rng=0)
    assert _box_distance(ours, size).max() <= 0.01 * diag
    theirs, _ = sample_surface(truth_v, truth_f, 20_000, rng=1)
    assert point_mesh_distance(theirs, mesh.vertices, mesh.faces)[0].max() <= 0.01 * diag


def test_a_handle_at_a_cube_edge_is_cut_out_and_closed_with_a_disk():
    """Without the Delaunay patches the filter leaves, on these samples, a handle one or two
    spacings wide along an edge of the cube; the handle step removes exactly it."""
    truth_v, truth_f = _box_mesh((1, 1, 1))
    points, _ = sample_surface(truth_v, truth_f, 20_000, rng=np.random.default_rng(1))
    crust = crustmesh.reconstruct(points, "crust", filter=None)
    result = filter_crust(crust.vertices, crust.faces, crust.vertex_data["pole_vector"],
                          max_delaunay_edges=0)
    before = mesh_topology(result.faces, len(points))
    if before.genus != 1 or not before.is_watertight:
        pytest.skip(f"these samples gave genus {before.genus} here, not the measured handle")
    repair = remove_small_handles(crust.vertices, result.faces, crust.faces, max_edges=200)
    assert repair.n_handles == 1 and repair.n_bad_vertices > 0
    faces = np.concatenate([result.faces[repair.keep], repair.faces])
    topo = assert_output_rules(crust.vertices, faces)
    assert topo.is_watertight and topo.genus == 0 and topo.n_components == 1
    assert np.count_nonzero(~repair.keep) < 200  # a local repair, not a rebuild
    assert signed_volume(crust.vertices, faces) > 0
    ours, _ = sample_surface(crust.vertices, faces, 20_000, rng=0)
    assert _box_distance(ours, (1, 1, 1)).max() <= 0.01 * np.sqrt(3)


@pytest.mark.parametrize("make", [crustmesh.datasets.torus, crustmesh.datasets.knot])
def test_true_handles_are_kept(make):
    """A torus and a knot (genus 1, handles far wider than the spacing) are left unchanged."""
    points = make(5000, rng=2).points
    mesh = crustmesh.reconstruct(points, "crust")
    assert mesh_topology(mesh.faces, len(points)).genus == 1
    raw = crustmesh.reconstruct(points, "crust", filter=None)
    repair = remove_small_handles(mesh.vertices, mesh.faces, raw.faces, max_edges=200)
    assert repair.n_handles == 0 and repair.keep.all() and len(repair.faces) == 0
    assert mesh.diagnostics.n_handles_removed == 0


def _folds_reference(points, faces):
    """The handle search's seeds in NumPy: vertices of faces turned over 90 degrees from the
    area-weighted normal at one of their corners."""
    corners = points[faces]
    normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    n = len(points)
    vertex_normal = np.stack([sum(np.bincount(faces[:, k], normal[:, j], minlength=n)
                                  for k in range(3)) for j in range(3)], axis=1)
    away = np.zeros(len(faces), dtype=bool)
    for k in range(3):
        away |= np.einsum("ij,ij->i", normal, vertex_normal[faces[:, k]]) < 0
    return np.unique(faces[away])


def test_folded_faces_seed_the_handle_search(native):
    """The native seeds are the NumPy reference's, bit for bit, on a sphere with faces turned
    over (their vertices, and only theirs) and on a cube's crust with its edge handle."""
    mesh = crustmesh.reconstruct(crustmesh.datasets.sphere(3000, rng=2).points, "cocone")
    points, faces = mesh.vertices, mesh.faces.copy()
    assert len(native.fold_vertices(points, faces)) == 0
    turned = np.random.default_rng(0).choice(len(faces), 40, replace=False)
    faces[turned] = faces[turned][:, ::-1]
    seeds = np.asarray(native.fold_vertices(points, faces))
    assert np.array_equal(seeds, _folds_reference(points, faces))
    assert set(seeds) == set(faces[turned].ravel())
    truth_v, truth_f = _box_mesh((1, 1, 1))
    cube, _ = sample_surface(truth_v, truth_f, 20_000, rng=np.random.default_rng(1))
    crust = crustmesh.reconstruct(cube, "crust", filter=None)
    result = filter_crust(crust.vertices, crust.faces, crust.vertex_data["pole_vector"],
                          max_delaunay_edges=0)
    seeds = np.asarray(native.fold_vertices(crust.vertices, result.faces))
    assert len(seeds) and np.array_equal(seeds, _folds_reference(crust.vertices, result.faces))
    with pytest.raises(ValueError, match="faces row 0 has index 99999"):
        native.fold_vertices(points, np.array([[0, 1, 99999]]))
