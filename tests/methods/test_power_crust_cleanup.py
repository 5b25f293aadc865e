"""The power crust's clean-up: the raw crust's topology, no zero-area face, no needle, no
crossing faces, and a surface within a small fraction of the spacing of the raw one."""

import numpy as np
import pytest
from _mesh_checks import assert_no_self_intersections

from crustmesh import InputError, datasets, read_points, reconstruct
from crustmesh.analysis import estimate_noise
from crustmesh.methods._power_crust import power_crust
from crustmesh.methods._power_crust_cleanup import (
    MOVE_FRACTION,
    clean_power_crust,
    sample_spacing,
)
from crustmesh.quality import (
    face_quality,
    mesh_topology,
    point_mesh_distance,
    sample_surface,
    self_intersections,
)

N = 10000
N_NOISY = 5000
SHAPES = ("sphere", "torus", "knot")
NOISE = (0.0025, 0.005, 0.01)  # sigma, as a fraction of the bounding-box diagonal


def both_crusts(points, **options):
    """The raw and the cleaned power crust of `points` (the same poles for both)."""
    return (power_crust(points, cleanup=False, **options).surface,
            power_crust(points, **options).surface)


def hausdorff(a, b, rng, k=4000):
    """Symmetric Hausdorff distance between two meshes, estimated from `k` random vertices and
    `k` area samples of each, measured to the other surface."""
    rng = np.random.default_rng(rng)

    def one_way(src, dst):
        vertices = src.vertices[rng.choice(src.n_vertices, min(k, src.n_vertices), replace=False)]
        points = np.vstack([vertices, sample_surface(src.vertices, src.faces, k, rng=rng)[0]])
        return point_mesh_distance(points, dst.vertices, dst.faces)[0].max()
    return max(one_way(a, b), one_way(b, a))


def assert_clean(raw, clean, spacing):
    """The clean-up's contract, against the raw power crust of the same poles."""
    before = mesh_topology(raw.faces, raw.n_vertices)
    after = mesh_topology(clean.faces, clean.n_vertices)
    assert after.is_watertight and after.is_manifold and after.is_oriented
    assert (after.genus, after.n_components) == (before.genus, before.n_components)
    quality = face_quality(clean.vertices, clean.faces)
    assert not quality["zero_area"].any()
    assert np.percentile(quality["min_angle_deg"], 1) >= 1.0
    assert_no_self_intersections(clean.vertices, clean.faces)
    assert hausdorff(raw, clean, rng=0) <= MOVE_FRACTION * spacing
    assert clean.n_vertices < raw.n_vertices
    d = clean.diagnostics
    assert d.is_watertight and d.genus == before.genus and "cleanup" in d.timings


@pytest.mark.parametrize("name", SHAPES)
def test_clean_built_in_shapes_keep_the_raw_topology_and_lose_the_needles(native, name):
    sample = getattr(datasets, name)(N, rng=0)
    raw, clean = both_crusts(sample.points)
    assert_clean(raw, clean, sample_spacing(sample.points))
    assert mesh_topology(clean.faces, clean.n_vertices).genus == sample.shape.genus


@pytest.mark.parametrize("noise", NOISE)
@pytest.mark.parametrize("name", SHAPES)
def test_clean_noisy_shapes_keep_the_raw_topology_and_add_no_crossing(native, name, noise):
    # The poles `reconstruct` keeps: the small ones under 4 x the measured noise left out.
    points = getattr(datasets, name)(N_NOISY, noise=noise, rng=0).points
    options = {"noise_threshold": 0.6, "min_pole_radius": 4.0 * estimate_noise(points).sigma}
    raw, clean = both_crusts(points, **options)
    assert_clean(raw, clean, sample_spacing(points))


def test_clean_bunny_has_no_zero_area_face_and_no_needle(native, shared_file):
    # The raw power crust of bunny.ply has 25k zero-area faces of 333k, angles down to 1e-13
    # degrees and 30k crossing pairs (most of them the zero-area faces).
    points = read_points(shared_file("bunny.ply")).points
    raw, clean = both_crusts(points)
    assert face_quality(raw.vertices, raw.faces)["zero_area"].sum() > 10000
    assert_clean(raw, clean, sample_spacing(points))


@pytest.mark.parametrize(("name", "genus"), [("bunny.ply", 0), ("fertility.off", 4)])
def test_clean_shared_models_have_no_crossing_faces(native, shared_file, name, genus):
    # Without the clean-up's last step, bunny.ply's crust kept 4 crossing pairs: a power face
    # with a vertex placed by hand (not planar) triangulated across its neighbour.
    points = read_points(shared_file(name)).points
    mesh = reconstruct(points, "powercrust")
    assert_no_self_intersections(mesh.vertices, mesh.faces)
    topology = mesh_topology(mesh.faces, mesh.n_vertices)
    assert topology.is_watertight and topology.is_manifold and topology.is_oriented
    assert (topology.genus, topology.n_components) == (genus, 1)


def test_crossings_the_clean_up_cannot_resolve_are_reported(native, shared_file):
    # hippo.mat: clusters of near-coincident power vertices; 32 of 57 pairs stay (measured).
    mesh = reconstruct(read_points(shared_file("hippo.mat")).points, "powercrust")
    n_pairs = len(self_intersections(mesh.vertices, mesh.faces))
    warnings = [w for w in mesh.diagnostics.warnings if "still cross" in w]
    if n_pairs:
        assert warnings == [f"{n_pairs} pairs of faces still cross after the clean-up (a solid "
                            "modeller or tetrahedral mesher will refuse them)"]
    else:
        assert warnings == []


def test_clean_noisy_sphere_has_no_crossing_faces(native):
    # Noise of 0.25% of the diagonal, seed 2: 3 crossing pairs without the last step.
    points = datasets.sphere(N, noise=0.0025, rng=2).points
    mesh = reconstruct(points, "powercrust")
    assert_no_self_intersections(mesh.vertices, mesh.faces)
    topology = mesh_topology(mesh.faces, mesh.n_vertices)
    assert topology.is_watertight and (topology.genus, topology.n_components) == (0, 1)


def test_decimate_gives_about_the_sample_count_with_the_same_topology(native):
    sample = datasets.torus(N, rng=0)
    raw = power_crust(sample.points, cleanup=False).surface
    mesh = reconstruct(sample.points, "powercrust", decimate=True)
    assert raw.n_vertices > 1.3 * N
    assert abs(mesh.n_vertices - N) <= 0.02 * N
    topology = mesh_topology(mesh.faces, mesh.n_vertices)
    assert topology.is_watertight and topology.is_manifold and topology.genus == 1
    assert topology.n_components == 1
    quality = face_quality(mesh.vertices, mesh.faces)
    assert not quality["zero_area"].any()
    assert np.percentile(quality["min_angle_deg"], 1) >= 1.0
    assert_no_self_intersections(mesh.vertices, mesh.faces)
    # Fewer vertices than the raw crust cost accuracy: still within the spacing of it.
    assert hausdorff(raw, mesh, rng=0) <= sample_spacing(sample.points)


def test_decimate_to_a_vertex_count(native):
    points = datasets.sphere(5000, rng=0).points
    mesh = power_crust(points, decimate=2000).surface
    assert abs(mesh.n_vertices - 2000) <= 40
    assert mesh.diagnostics.is_watertight and mesh.diagnostics.genus == 0


def test_merging_contracts_only_edges_and_keeps_the_topology(native):
    # A cube whose corner 7 is split in two 1e-9 apart along the edge to corner 6, as nearly
    # degenerate power cells do it: the two merge and the result is the closed cube of 12
    # triangles, none of zero area.
    cube = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], float)
    vertices = np.vstack([cube, [[1 - 1e-9, 1, 1]]])  # vertex 8, beside corner 7
    quads = [[0, 2, 3, 1], [4, 5, 7, 8, 6], [0, 1, 5, 4], [2, 6, 8, 7, 3], [0, 4, 6, 2],
             [1, 3, 7, 5]]
    offsets = np.cumsum([0] + [len(q) for q in quads])
    cleaned = clean_power_crust(vertices, offsets, np.concatenate(quads), 1.0)
    assert cleaned.counts["merged"] == 1 and len(cleaned.vertices) == 8
    assert cleaned.faces.shape == (12, 3)
    topology = mesh_topology(cleaned.faces, len(cleaned.vertices))
    assert topology.is_watertight and topology.is_oriented and topology.genus == 0
    assert not face_quality(cleaned.vertices, cleaned.faces)["zero_area"].any()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"decimate": 2}, "decimate must be True, False or a vertex count >= 4; got 2"),
        ({"decimate": "many"}, "decimate must be True, False or a vertex count >= 4"),
        ({"decimate": True, "cleanup": False}, "decimate needs cleanup=True"),
    ],
)
def test_invalid_input(native, kwargs, match):
    with pytest.raises(InputError, match=match):
        power_crust(datasets.sphere(200, rng=0).points, **kwargs)


def test_decimate_is_for_the_power_crust_only(native):
    with pytest.raises(InputError, match="decimate applies to method='powercrust' only"):
        reconstruct(datasets.sphere(200, rng=0).points, "crust", decimate=True)


def test_native_clean_up_validates_its_input(native):
    square = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    with pytest.raises(ValueError, match="out of range for 4 vertices"):
        clean_power_crust(square, np.array([0, 4]), np.array([0, 1, 2, 9]), 1.0)
    with pytest.raises(ValueError, match="polygon 0 has fewer than 3 corners"):
        clean_power_crust(square, np.array([0, 2]), np.array([0, 1]), 1.0)
    with pytest.raises(ValueError, match="must end at len"):
        clean_power_crust(square, np.array([0, 3]), np.array([0, 1, 2, 3]), 1.0)
    square[1, 2] = np.nan
    with pytest.raises(ValueError, match="vertices must be finite; row 1"):
        clean_power_crust(square, np.array([0, 4]), np.arange(4), 1.0)
