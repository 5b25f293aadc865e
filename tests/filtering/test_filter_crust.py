"""filter_crust: the crust of good samples becomes a watertight, outward, manifold surface; the
output rules hold on hard inputs too."""

from __future__ import annotations

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets
from crustmesh.filtering import FilterResult, filter_crust
from crustmesh.quality import point_mesh_distance, sample_surface

from ._checks import assert_output_rules, hausdorff_to_mesh, signed_volume

pytestmark = pytest.mark.usefixtures("native")


def run(points):
    """Raw crust then filter; returns (points actually used, FilterResult)."""
    points = np.asarray(points, dtype=float)
    mesh = crustmesh.reconstruct(points, "crust", filter=None)
    return mesh.vertices, filter_crust(mesh.vertices, mesh.faces, mesh.vertex_data["pole_vector"])


# ---- built-in shapes -------------------------------------------------------------------------

SHAPES = {"sphere": (datasets.sphere, 0), "torus": (datasets.torus, 1), "knot": (datasets.knot, 1)}


@pytest.fixture(scope="module", params=sorted(SHAPES))
def shape_result(request):
    make, genus = SHAPES[request.param]
    sample = make(20000, rng=7)
    points, result = run(sample.points)
    return request.param, genus, sample, points, result


def test_shape_watertight_genus_outward(shape_result):
    name, genus, sample, points, result = shape_result
    assert isinstance(result, FilterResult)
    topo = assert_output_rules(points, result.faces, result.source)
    assert topo.is_watertight, (name, topo.n_boundary_edges)
    assert topo.genus == genus
    assert topo.n_components == 1
    # Every sample is a vertex (measured: all 20,000 on each shape).
    assert topo.n_vertices_used == len(points)
    assert signed_volume(points, result.faces) > 0
    assert not result.no_umbrella.any() or result.no_umbrella.mean() < 1e-3


def test_shape_hausdorff(shape_result):
    """Symmetric Hausdorff distance <= 1% of the bbox diagonal.

    mesh -> shape: exact `shape.distance` of 20,000 area samples of the mesh (the vertices are
    samples, distance 0). shape -> mesh: exact point-to-mesh distance of a fresh, dense 20,000-point
    sample of the true surface (the samples themselves are vertices).
    """
    name, _, sample, points, result = shape_result
    diag = sample.shape.bbox_diagonal()
    ours, _ = sample_surface(points, result.faces, 20000, rng=1)
    forward = sample.shape.distance(ours).max()
    dense = sample.shape.sample(20000, rng=11).points
    backward = point_mesh_distance(dense, points, result.faces)[0].max()
    # Measured (seed 7): about 0.1% of the diagonal both ways on all three shapes.
    assert forward <= 0.01 * diag, (name, forward / diag)
    assert backward <= 0.01 * diag, (name, backward / diag)


def test_result_fields(shape_result):
    # Every rule has a count, even at zero; the bookkeeping itself is checked in
    # test_filter_options.py::test_every_candidate_is_kept_or_removed_once.
    _, _, _, points, result = shape_result
    assert set(result.removed) == {"degenerate", "opening", "duplicate", "normal", "sharp_edge",
                                   "outer_sheet", "umbrella", "edge", "vertex", "orientation",
                                   "peeled", "handle", "stray", "split"}
    assert f"holes filled {result.n_holes_filled} ({result.n_faces_filled} faces)" in repr(result)
    assert {"geometry", "umbrella", "cleanup", "total"} <= set(result.timings)


# ---- real meshes: their vertices in, the mesh as the truth ------------------------------------

MESHES = {
    # file: (genus, measured note)
    "spot.obj": 0,
    "fertility.off": 4,
    "armadillo.obj": 0,
    "fandisk.off": 0,
}


def _real_mesh_case(shared_file, name):
    from crustmesh.io import read_mesh

    truth = read_mesh(shared_file(name))
    points, result = run(truth.vertices)
    return truth, points, result


@pytest.mark.parametrize(
    "name",
    [
        "spot.obj",
        # Measured 0.34-0.50% result->truth over repeated runs: the raw crust of these
        # (cospherical-rich) mesh vertices varies with CGAL's parallel insertion order.
        "fertility.off",
        pytest.param("armadillo.obj", marks=pytest.mark.slow),
        pytest.param(
            "fandisk.off",
            marks=pytest.mark.xfail(strict=True, raises=AssertionError,
                reason="measured: watertight, genus 0, but 1.35% (result to truth) and 0.66% "
                "(truth to result) of the diagonal from the true surface, against 0.5%: along the "
                "sharp "
                "creases the pole vectors miss the faces' normals, the umbrellas leave six holes "
                "(205 edges) and their minimum-area patches cut the corners",
            ),
        ),
    ],
)
def test_real_mesh_watertight_and_close(shared_file, name):
    truth, points, result = _real_mesh_case(shared_file, name)
    topo = assert_output_rules(points, result.faces, result.source)
    assert topo.is_watertight, topo.n_boundary_edges
    assert topo.genus == MESHES[name]
    assert topo.n_components == 1
    assert signed_volume(points, result.faces) > 0
    diag = float(np.linalg.norm(truth.vertices.max(0) - truth.vertices.min(0)))
    forward, backward = hausdorff_to_mesh(points, result.faces, truth.vertices, truth.faces)
    assert forward <= 0.005 * diag and backward <= 0.005 * diag, (forward / diag, backward / diag)


@pytest.mark.parametrize(
    "name",
    [
        "knot.mat",
        pytest.param(
            "hippo.mat",
            marks=[pytest.mark.slow, pytest.mark.xfail(strict=True, raises=AssertionError,
                reason="measured: 6 boundary loops (129, 121, 98, 72, 52, 52 edges), 2 "
                "components, genus 2: thin parts (ears, legs) are sampled below the crust's "
                "density needs; neither minimum-area nor Delaunay patches close them",
            )],
        ),
        # Measured before the facing-loop step: two closed shells back to back at z = -10 (the
        # bottom column's open end and the slab's opening each capped by its own patch).
        "block.mat",
    ],
)
def test_mycrust_samples_watertight(shared_file, name):
    from crustmesh.io import read_points

    cloud = read_points(shared_file(name)).points
    points, result = run(cloud)
    topo = assert_output_rules(points, result.faces, result.source)
    assert topo.is_watertight, topo.n_boundary_edges
    assert topo.n_components == 1
    assert topo.genus == {"knot.mat": 1, "hippo.mat": 0, "block.mat": 3}[name]
    assert signed_volume(points, result.faces) > 0


def test_block_crease_loop_closed_with_delaunay_faces(shared_file):
    """block.mat's 88-edge loop along its sharp edges, which no minimum-area patch closes without
    crossing the mesh, is closed by a Delaunay patch: watertight, genus 3, nothing crossing."""
    from crustmesh.io import read_points

    points, result = run(read_points(shared_file("block.mat")).points)
    topo = assert_output_rules(points, result.faces, result.source)
    assert result.n_holes_delaunay >= 1
    assert topo.is_watertight and topo.genus == 3, topo.boundary_loops
    assert signed_volume(points, result.faces) > 0


@pytest.mark.slow
@pytest.mark.xfail(strict=True, raises=AssertionError,
    reason="measured: the result is watertight (0 boundary loops): the crust's Delaunay triangles "
    "span the bunny's 5 base holes (80, 42, 40, 39, 22 edges) and their cost does not separate "
    "them from true faces (circumradius/spacing median 2.9 vs 99th percentile 1.6 elsewhere, "
    "overlapping)",
)
def test_bunny_boundary_where_the_holes_are(shared_file):
    """The bunny's vertices give a manifold whose boundary lies at the true mesh's holes: every
    boundary vertex of the result is within 3 median spacings of a true boundary vertex, and the
    result has at most as many boundary loops as the truth (5)."""
    from scipy.spatial import cKDTree

    from crustmesh.io import read_mesh
    from crustmesh.quality import mesh_topology

    truth = read_mesh(shared_file("bunny.ply"))
    points, result = run(truth.vertices)
    topo = assert_output_rules(points, result.faces, result.source)
    true_topo = mesh_topology(truth.faces, len(truth.vertices))
    assert true_topo.n_boundary_loops == 5
    assert 1 <= topo.n_boundary_loops <= 5
    ours = np.unique(np.concatenate(topo.boundary_loops))
    theirs = np.unique(np.concatenate(true_topo.boundary_loops))
    spacing = np.median(cKDTree(points).query(points, k=2)[0][:, 1])
    distance = cKDTree(points[theirs]).query(points[ours])[0]
    assert distance.max() <= 3 * spacing, distance.max() / spacing


# ---- the output rules on hard inputs -----------------------------------------------------------


def _grid_cube(n=12):
    g = np.linspace(0, 1, n)
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    p = np.stack([x.ravel(), y.ravel(), z.ravel()], 1)
    on_surface = (np.isclose(p, 0) | np.isclose(p, 1)).any(axis=1)
    return p[on_surface]


def _two_touching_spheres(n=4000):
    rng = np.random.default_rng(3)
    a = datasets.sphere(n, rng=rng).points
    b = datasets.sphere(n, rng=rng).points + [2.0, 0, 0]
    return np.concatenate([a, b])


def _thin_plate(n=3000):
    rng = np.random.default_rng(4)
    # A 1 x 1 x 0.001 box: far thinner than the spacing (~0.02), both faces sampled.
    p = rng.random((n, 3))
    p[:, 2] = np.where(rng.random(n) < 0.5, 0.0, 0.001)
    return p


def _noisy(shape):
    return getattr(datasets, shape)(5000, noise=0.005, rng=5).points


HARD = {
    "noisy_sphere": lambda: _noisy("sphere"),
    "noisy_torus": lambda: _noisy("torus"),
    "noisy_knot": lambda: _noisy("knot"),
    "two_touching_spheres": _two_touching_spheres,
    "thin_plate": _thin_plate,
    "grid_cube": _grid_cube,
}


@pytest.mark.parametrize("case", sorted(HARD))
def test_output_rules_on_hard_inputs(case):
    points, result = run(HARD[case]())
    assert_output_rules(points, result.faces, result.source)
    assert len(result.faces) > 0


def test_output_rules_on_sparse_knot_pts(shared_file):
    from crustmesh.io import read_points

    points, result = run(read_points(shared_file("knot.pts")).points)
    topo = assert_output_rules(points, result.faces, result.source)
    # Measured: watertight, genus 1 (the knot tube), one component.
    assert topo.is_watertight and topo.genus == 1


def test_output_rules_on_garbage_faces():
    """Random triangles over random points: nothing like a surface, the rules still hold."""
    rng = np.random.default_rng(0)
    points = rng.random((300, 3))
    faces = rng.integers(0, 300, size=(3000, 3))
    faces = faces[(faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2])
                  & (faces[:, 0] != faces[:, 2])]
    normals = rng.normal(size=(300, 3))
    result = filter_crust(points, np.concatenate([faces, faces[:50]]), normals)
    assert_output_rules(points, result.faces, result.source, input_faces_cross=True)
    assert result.removed["duplicate"] >= 50


def test_empty_and_nan_normals():
    points = np.random.default_rng(1).random((10, 3))
    result = filter_crust(points, np.empty((0, 3), np.int64), np.full((10, 3), np.nan))
    assert result.faces.shape == (0, 3)
    assert result.no_umbrella.all()


def test_invalid_input():
    points = np.random.default_rng(2).random((10, 3))
    normals = np.ones((10, 3))
    with pytest.raises(ValueError, match="out of range"):
        filter_crust(points, [[0, 1, 10]], normals)
    with pytest.raises(ValueError, match="pole_vectors must have shape"):
        filter_crust(points, [[0, 1, 2]], normals[:5])
    with pytest.raises(ValueError, match="max_angle_deg"):
        filter_crust(points, [[0, 1, 2]], normals, max_angle_deg=0)
    with pytest.raises(ValueError, match="sharp_angle_deg"):
        filter_crust(points, [[0, 1, 2]], normals, sharp_angle_deg=200)
    with pytest.raises(ValueError, match="shape"):
        filter_crust(points, [[0, 1]], normals)
