"""The power crust: closed, outward, the true genus, close to the surface; the power shape."""

import importlib

import numpy as np
import pytest
from scipy.spatial import cKDTree

from crustmesh import BackendUnavailableError, DegenerateInputError, datasets
from crustmesh.methods._power_crust import STAGES, PowerCrustResult, power_crust
from crustmesh.quality import mesh_topology

N = 20000
SHAPES = ("sphere", "torus", "knot")


@pytest.fixture(scope="module")
def crusts(native):
    """The power crust of 20k uniform samples of each built-in shape, computed once."""
    out = {}
    for name in SHAPES:
        sample = getattr(datasets, name)(N, rng=0)
        out[name] = (sample, power_crust(sample.points))
    return out


def edge_face_counts(faces):
    """Number of faces on each undirected edge."""
    edges = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return counts


def signed_volume(vertices, faces):
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def area_samples(vertices, faces, k, rng):
    """`k` points uniformly distributed by area on the triangles."""
    a, b, c = (vertices[faces[:, j]] for j in range(3))
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    pick = rng.choice(len(faces), size=k, p=area / area.sum())
    u, v = rng.random(k), rng.random(k)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    return a[pick] + u[:, None] * (b[pick] - a[pick]) + v[:, None] * (c[pick] - a[pick])


def true_volume(shape):
    if shape.name == "sphere":
        return 4 / 3 * np.pi * shape.radius**3
    if shape.name == "torus":
        return 2 * np.pi**2 * shape.major_radius * shape.minor_radius**2
    # A tube of radius a around a curve of length L without self-overlap has volume pi a^2 L.
    t = np.linspace(0, 2 * np.pi, 400001)
    length = np.trapezoid(np.linalg.norm(shape._tangent(t), axis=1), t)
    return np.pi * shape.tube_radius**2 * length


@pytest.mark.parametrize("name", SHAPES)
def test_surface_is_closed_outward_with_the_true_genus(crusts, name):
    sample, result = crusts[name]
    surface = result.surface
    assert surface.n_faces > 0
    counts = edge_face_counts(surface.faces)
    assert counts.min() == counts.max() == 2  # watertight: every edge in exactly two faces
    topology = mesh_topology(surface.faces, surface.n_vertices)
    assert topology.is_manifold and topology.is_oriented and topology.n_components == 1
    assert topology.genus == sample.shape.genus
    volume = signed_volume(surface.vertices, surface.faces)
    assert volume > 0  # oriented outward
    assert volume == pytest.approx(true_volume(sample.shape), rel=0.01)
    d = surface.diagnostics
    assert d.method == "powercrust" and d.backend == "cgal" and d.n_points == N
    assert d.is_watertight and d.is_manifold and d.is_oriented and d.genus == sample.shape.genus
    assert d.n_boundary_edges == 0 and d.warnings == ()


@pytest.mark.parametrize("name", SHAPES)
def test_hausdorff_distance_within_one_percent_both_ways(crusts, name):
    # Surface -> shape: the exact distance of the vertices and of 200k points spread by area
    # over the triangles. Samples -> surface: the distance to the nearest of those points and
    # vertices, an upper bound on the true point-to-mesh distance (it exceeds it by at most the
    # gap between the dense points, a fraction of the bound tested).
    sample, result = crusts[name]
    surface, shape = result.surface, sample.shape
    diagonal = shape.bbox_diagonal()
    dense = area_samples(surface.vertices, surface.faces, 200_000, np.random.default_rng(0))
    assert shape.distance(surface.vertices).max() <= 0.01 * diagonal
    assert shape.distance(dense).max() <= 0.01 * diagonal
    back, _ = cKDTree(np.concatenate([dense, surface.vertices])).query(sample.points)
    assert back.max() <= 0.01 * diagonal
    assert back.mean() <= 0.002 * diagonal


@pytest.mark.parametrize("name", SHAPES)
def test_labels_and_face_orientation_follow_the_poles(crusts, name):
    _, result = crusts[name]
    poles = result.sample_poles
    both = (poles >= 0).all(axis=1)
    assert both.mean() > 0.99
    # The two poles of a sample lie on opposite sides of the surface.
    assert np.all(result.pole_inner[poles[both, 0]] != result.pole_inner[poles[both, 1]])
    surface = result.surface
    inner, outer = surface.face_data["inner_pole"], surface.face_data["outer_pole"]
    assert result.pole_inner[inner].all() and not result.pole_inner[outer].any()
    v, f = surface.vertices, surface.faces
    normal = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    area = np.linalg.norm(normal, axis=1)
    solid = area > 1e-9 * np.median(area)
    toward = np.einsum("ij,ij->i", normal, result.poles[outer] - result.poles[inner])
    assert np.mean(toward[solid] > 0) > 0.999  # normals point from the inner to the outer pole
    assert result.n_inner + result.n_outer == len(result.poles)
    assert set(np.unique(result.pole_stage)) <= set(range(len(STAGES)))


def test_power_shape_of_a_sphere_is_its_centre(crusts):
    sample, result = crusts["sphere"]
    axis = result.medial_axis
    assert axis.n_vertices >= 1
    radius = sample.shape.radius
    assert np.linalg.norm(axis.vertices, axis=1).max() <= 1e-3 * radius
    assert np.allclose(axis.vertex_data["radius"], radius, rtol=1e-3)


def test_power_shape_of_a_sphere_without_merging_is_still_its_centre(native):
    sample = datasets.sphere(N, rng=0)
    result = power_crust(sample.points, merge_tolerance=0.0)
    assert result.surface.diagnostics.is_watertight and result.surface.diagnostics.genus == 0
    # Thousands of inner poles, every one at the centre: the power shape collapses to a point.
    assert result.n_inner > 1000
    assert np.linalg.norm(result.medial_axis.vertices, axis=1).max() <= 1e-3


def test_power_shape_of_a_torus_is_its_core_circle(crusts):
    sample, result = crusts["torus"]
    axis, edges = result.medial_axis, result.medial_edges
    v = axis.vertices
    core = np.hypot(np.hypot(v[:, 0], v[:, 1]) - sample.shape.major_radius, v[:, 2])
    assert core.max() <= 0.005  # every inner pole, 10x tighter than 0.05
    assert np.allclose(axis.vertex_data["radius"], sample.shape.minor_radius, rtol=0.01)
    # The power shape is one closed polygon around the whole core circle.
    assert axis.n_faces == 0 and len(edges) == axis.n_vertices
    assert np.all(np.bincount(edges.ravel(), minlength=axis.n_vertices) == 2)
    angle = np.sort(np.arctan2(v[:, 1], v[:, 0]))
    gaps = np.diff(np.concatenate([angle, angle[:1] + 2 * np.pi]))
    assert gaps.max() < 0.3


def test_power_shape_of_a_knot_is_its_core_curve(crusts):
    sample, result = crusts["knot"]
    axis = result.medial_axis
    assert axis.n_vertices > 50
    assert sample.shape.distance_to_curve(axis.vertices).max() <= 0.005
    assert np.allclose(axis.vertex_data["radius"], sample.shape.tube_radius, rtol=0.01)
    degree = np.bincount(result.medial_edges.ravel(), minlength=axis.n_vertices)
    assert np.all(degree >= 1)
    np.testing.assert_array_equal(axis.edges, result.medial_edges)


def test_medial_curve_of_a_tube_is_written_with_its_edges(crusts, tmp_path):
    from crustmesh import read_mesh, write_mesh

    _, result = crusts["knot"]
    write_mesh(tmp_path / "axis.ply", result.medial_axis)
    back = read_mesh(tmp_path / "axis.ply")
    np.testing.assert_array_equal(back.edges, result.medial_axis.edges)
    np.testing.assert_allclose(back.vertex_data["radius"], result.medial_axis.vertex_data["radius"])


def test_merging_keeps_the_topology_and_cuts_the_size(native):
    # Without merging, the inner poles crowd the core circle and the power diagram grows
    # faster than linearly (circle-and-axis configuration); merging shrinks it many times.
    sample = datasets.torus(2000, rng=0)
    classic = power_crust(sample.points, merge_tolerance=0.0)
    merged = power_crust(sample.points)
    for result in (classic, merged):
        d = result.surface.diagnostics
        assert d.is_watertight and d.is_manifold and d.genus == 1
    assert len(classic.poles) > 2 * len(merged.poles)
    assert classic.surface.n_faces > 5 * merged.surface.n_faces
    diagonal = sample.shape.bbox_diagonal()
    assert sample.shape.distance(merged.surface.vertices).max() <= 0.01 * diagonal


def test_excluded_poles_are_left_out(native):
    sample = datasets.torus(5000, rng=2)
    rng = np.random.default_rng(0)
    flags = rng.random(5000) < 0.05
    by_row = power_crust(sample.points, exclude_poles=flags)
    both = power_crust(sample.points, exclude_poles=np.stack([np.zeros(5000, bool), flags], 1))
    assert np.array_equal(by_row.surface.faces, both.surface.faces)
    d = by_row.surface.diagnostics
    assert d.n_bad_poles == flags.sum()
    assert d.is_watertight and d.genus == 1
    # A flagged sample keeps no second pole of its own (a pole it shares with others may stay).
    full = power_crust(sample.points)
    assert len(by_row.poles) <= len(full.poles)
    assert (by_row.sample_poles[flags, 1] == -1).mean() > 0.5


def test_without_opposite_poles_nothing_is_inner_and_it_says_so(native):
    sample = datasets.sphere(2000, rng=0)
    result = power_crust(sample.points, exclude_poles=np.ones(2000, bool))
    d = result.surface.diagnostics
    assert result.n_inner == 0 and result.surface.n_faces == 0
    assert not d.is_watertight and d.warnings


def test_second_pass_labels_what_the_queue_cannot_reach(native):
    # Without deep-intersection propagation (deep_cos=1) and with most first poles left out, the
    # queue reaches only poles linked to a seed through opposite poles; the second pass labels
    # the rest from their labelled neighbours, and the crust keeps the knot's topology.
    sample = datasets.knot(N, rng=0)
    exclude = np.zeros((N, 2), bool)
    exclude[:, 0] = np.random.default_rng(0).random(N) < 0.9
    result = power_crust(sample.points, exclude_poles=exclude, deep_cos=1.0)
    stages = np.bincount(result.pole_stage, minlength=len(STAGES))
    assert stages[STAGES.index("second_pass")] > 0 and stages[STAGES.index("default")] == 0
    d = result.surface.diagnostics
    assert d.is_watertight and d.genus == 1 and d.n_components == 1


def test_noisy_samples_still_give_a_closed_surface(native):
    sample = datasets.torus(N, noise=0.001, rng=0)
    d = power_crust(sample.points).surface.diagnostics
    assert d.is_watertight and d.is_manifold and d.is_oriented


def test_duplicates_are_merged_and_share_their_poles(native):
    pts = datasets.knot(3000, rng=5).points
    doubled = np.concatenate([pts, pts[:100], pts[:50]])
    plain, dup = power_crust(pts), power_crust(doubled)
    assert dup.surface.diagnostics.n_duplicates == 150
    assert dup.surface.diagnostics.n_points == 3150
    assert np.array_equal(plain.surface.faces, dup.surface.faces)
    assert np.array_equal(dup.sample_poles[3000:3100], dup.sample_poles[:100])
    assert np.array_equal(dup.sample_poles[:3000], plain.sample_poles)


def test_parallel_and_sequential_insertion_give_the_same_arrays(native_parallel):
    # Both triangulations are unique and the output is ordered by pole ids, so the thread
    # schedule and CGAL's memory layout do not show.
    pts = datasets.knot(5000, rng=7).points
    ok = np.zeros((5000, 2), bool)
    a = native_parallel.power_crust(pts, ok, None, 1.0, False, 0.0, -0.5, 0.25, False)
    b = native_parallel.power_crust(pts, ok, None, 1.0, False, 0.0, -0.5, 0.25, True)
    for key in ("sample_poles", "pole_labels", "faces", "vertices", "shape_edges"):
        assert np.array_equal(a[key], b[key]), key


def test_invariant_under_translation_and_scaling(native):
    # No absolute tolerances: moved and scaled by 1000, the crust is the same up to rounding
    # (and the merge grid's alignment, which depends on the coordinates).
    sample = datasets.torus(3000, rng=6)
    shift = np.array([1e4, -2e4, 5e3])
    base = power_crust(sample.points)
    moved = power_crust(sample.points * 1000.0 + shift)
    assert moved.surface.diagnostics.is_watertight and moved.surface.diagnostics.genus == 1
    assert moved.surface.n_faces == pytest.approx(base.surface.n_faces, rel=0.02)
    back = (moved.surface.vertices - shift) / 1000.0
    assert sample.shape.distance(back).max() <= 0.01 * sample.shape.bbox_diagonal()
    assert len(moved.poles) == pytest.approx(len(base.poles), rel=0.02)


def test_real_genus_four_scan_points(native, shared_file):
    from crustmesh.io import read_mesh

    points = read_mesh(shared_file("fertility.off")).vertices
    d = power_crust(points).surface.diagnostics
    assert d.is_watertight and d.is_manifold and d.genus == 4 and d.n_components == 1


@pytest.mark.parametrize(("name", "n_poles"), [("knot.pts", 2194), ("hotdogs.pts", 3119)])
def test_pole_count_matches_the_power_crust_program(native, shared_file, name, n_poles):
    # Without merging and without bad poles, one pole per distinct Voronoi vertex that is a first
    # or second pole of a sample of the corner-bounded diagram: the Power Crust program's
    # "num_poles" (knot.pts: 2194 without its integer rounding, see DESIGN.md; hotdogs: 3119).
    from crustmesh.io import read_points

    points = read_points(shared_file(name))
    points = getattr(points, "points", points)
    result = power_crust(points, merge_tolerance=0.0)
    assert len(result.poles) == n_poles
    assert result.surface.diagnostics.is_watertight


def test_result_reports_itself(crusts):
    _, result = crusts["torus"]
    assert isinstance(result, PowerCrustResult)
    text = repr(result)
    assert "watertight: True" in text and "genus: 1" in text and "inner" in text
    assert {"delaunay", "poles", "regular_triangulation", "labelling", "power_crust",
            "power_shape", "topology"} <= set(result.timings)
    assert result.surface.diagnostics.timings == result.timings
    assert result.sample_poles.shape == (N, 2)
    assert result.poles.shape == (len(result.pole_radii), 3)
    assert result.pole_hidden.dtype == bool and result.pole_inner.dtype == bool


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"points": np.zeros((10, 2))}, ValueError, r"shape \(N, 3\)"),
        ({"points": [[0, 0, np.nan]] * 5}, ValueError, "finite"),
        ({"points": "abc"}, TypeError, "array of numbers"),
        ({"points": np.eye(3)}, DegenerateInputError, "at least 4 distinct"),
        ({"points": np.ones((6, 3))}, DegenerateInputError, "at least 4 distinct"),
        ({"points": np.c_[np.random.default_rng(0).random((50, 2)), np.zeros(50)]},
         DegenerateInputError, "coplanar"),
        ({"points": np.outer(np.arange(10.0), [1, 2, 3])}, DegenerateInputError, "collinear"),
        ({"exclude_poles": np.zeros(7, bool)}, ValueError, r"exclude_poles must have shape"),
        ({"exclude_poles": np.zeros((50, 3), bool)}, ValueError, r"exclude_poles must have shape"),
        ({"exclude_poles": np.zeros(50, int)}, TypeError, "bool array"),
        ({"merge_tolerance": 1.5}, ValueError, r"merge_tolerance must lie in \[0, 1\]"),
        ({"merge_tolerance": -0.1}, ValueError, "merge_tolerance"),
        ({"deep_cos": -0.2}, ValueError, r"deep_cos must lie in \[0, 1\]"),
        ({"second_pass_deep_cos": 1.5}, ValueError, "second_pass_deep_cos"),
        ({"deep_cos": "a"}, TypeError, "deep_cos must be a number"),
        ({"backend": "scipy"}, ValueError, "backend must be one of 'auto', 'cgal'"),
    ],
)
def test_invalid_input(native, kwargs, error, match):
    args = {"points": datasets.sphere(50, rng=0).points, **kwargs}
    with pytest.raises(error, match=match):
        power_crust(**args)


def test_native_kernel_validates_its_input(native):
    pts = datasets.sphere(50, rng=0).points
    ok = np.zeros((50, 2), bool)
    with pytest.raises(ValueError, match=r"exclude must have shape \(50, 2\)"):
        native.power_crust(pts, np.zeros((49, 2), bool), None, 1.0, False, 0.0, -0.5, 0.25)
    bad = pts.copy()
    bad[3, 1] = np.inf
    with pytest.raises(ValueError, match="row 3 has a non-finite coordinate"):
        native.power_crust(bad, ok, None, 1.0, False, 0.0, -0.5, 0.25)
    with pytest.raises(ValueError, match="at least 4 rows"):
        native.power_crust(pts[:3], ok[:3], None, 1.0, False, 0.0, -0.5, 0.25)
    with pytest.raises(ValueError, match="merge_tolerance"):
        native.power_crust(pts, ok, None, 1.0, False, 0.0, -0.5, 2.0)
    with pytest.raises(ValueError, match="thresholds must be finite"):
        native.power_crust(pts, ok, None, 1.0, False, np.nan, -0.5, 0.25)
    with pytest.raises(ValueError, match="deep_cos must lie in"):
        native.power_crust(pts, ok, None, 1.0, False, 1.5, -0.5, 0.25)
    with pytest.raises(ArithmeticError, match="coplanar"):
        native.power_crust(np.c_[pts[:, :2], np.zeros(50)], ok, None, 1.0, False, 0.0, -0.5,
                           0.25)
    with pytest.raises(ValueError, match=r"min_radius must have shape \(50,\)"):
        native.power_crust(pts, ok, np.ones(49), 1.0, False, 0.0, -0.5, 0.25)
    with pytest.raises(ValueError, match="min_radius must be finite and >= 0; row 7"):
        native.power_crust(pts, ok, np.where(np.arange(50) == 7, -1.0, 0.0), 1.0, False, 0.0,
                           -0.5, 0.25)
    with pytest.raises(ValueError, match="bad_pole_threshold must be a finite number > 0"):
        native.power_crust(pts, ok, None, 0.0, False, 0.0, -0.5, 0.25)
    with pytest.raises(TypeError):  # nanobind rejects a wrong shape before the kernel runs
        native.power_crust(pts[:, :2].copy(), ok, None, 1.0, False, 0.0, -0.5, 0.25)


def test_missing_native_module_says_how_to_get_it(monkeypatch):
    module = importlib.import_module("crustmesh.delaunay._backends")
    monkeypatch.setattr(module, "native_module", lambda: None)
    monkeypatch.setattr(module, "native_missing_reason", lambda: "it was not built")
    with pytest.raises(BackendUnavailableError,
                       match=r"the power crust .* needs crustmesh's native CGAL module, but it was "
                             r"not built\. Install .*libcgal-dev"):
        power_crust(datasets.sphere(50, rng=0).points)


@pytest.mark.parametrize("threshold", [0.5, 0.6])
def test_native_bad_pole_test_matches_the_numpy_one(native, threshold):
    # Both test the cells bounded by eight box corners, as the Power Crust program does; the
    # NumPy counter centres the box as the program does, the kernel on the midpoint, and they
    # compute circumcentres from different vertices, so a few borderline samples may differ.
    from crustmesh.poles._compat import PowerCrustCounter

    points = datasets.torus(5000, noise=0.003, rng=1).points
    expected = PowerCrustCounter(points, rounding=False).bad_samples(threshold)
    result = power_crust(points, noise_threshold=threshold)
    assert expected.sum() > 50
    assert np.count_nonzero(result.bad_samples != expected) <= 0.01 * expected.sum() + 3
    assert result.surface.diagnostics.n_bad_poles > 0.9 * expected.sum()


def test_small_poles_are_left_out_by_radius(native):
    sample = datasets.sphere(3000, rng=2)
    every = power_crust(sample.points)
    radii = np.linalg.norm(every.poles[every.sample_poles[:, 1]] - sample.points, axis=1)
    cut = np.median(radii)
    result = power_crust(sample.points, min_pole_radius=np.full(3000, cut))
    assert result.surface.diagnostics.n_small_poles >= 0.4 * 3000
    kept = result.sample_poles[:, 1] >= 0
    assert (np.linalg.norm(result.poles[result.sample_poles[kept, 1]] - sample.points[kept],
                           axis=1) >= cut * (1 - 0.25)).all()
    with pytest.raises(ValueError, match=r"min_pole_radius must be finite and >= 0; row 0"):
        power_crust(sample.points, min_pole_radius=np.r_[-1.0, np.zeros(2999)])


def test_an_empty_power_crust_says_why(native):
    rng = np.random.default_rng(0)
    flat = np.r_[np.c_[rng.random((300, 2)), np.zeros(300)],
                 np.c_[rng.random((300, 2)), np.full(300, 1e-3)]]
    d = power_crust(flat).surface.diagnostics
    assert d.n_faces == 0
    assert any("the power crust is empty" in w for w in d.warnings)
