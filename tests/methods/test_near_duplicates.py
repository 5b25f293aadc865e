"""Samples that nearly coincide: `auto` merges them before it measures and reconstructs."""

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets
from crustmesh._near_duplicates import near_duplicates
from crustmesh.methods import choose


def _with_near_copies(points, share, offset, seed=3):
    """`points` and, appended, copies of a `share` of them moved `offset` in random directions."""
    rng = np.random.default_rng(seed)
    rows = rng.choice(len(points), int(share * len(points)), replace=False)
    jitter = rng.normal(size=(len(rows), 3))
    jitter *= offset / np.linalg.norm(jitter, axis=1, keepdims=True)
    return np.vstack([points, points[rows] + jitter]), rows


def test_clusters_are_transitive_and_keep_their_first_row():
    points = np.array([[0.0, 0, 0], [1, 0, 0], [0, 0, 0.9e-3], [0, 0, 1.8e-3], [1, 0, 0]])
    merged = near_duplicates(points, 1e-3)
    np.testing.assert_array_equal(merged.representative, [0, 1, 0, 0, 1])
    np.testing.assert_array_equal(merged.kept, [0, 1])
    np.testing.assert_array_equal(merged.slot, [0, 1, 0, 0, 1])
    assert (merged.n_merged, merged.n_exact) == (3, 1)


@pytest.mark.parametrize("offset", [1e-12, 1e-9, 1e-6])
def test_a_repeated_scan_pass_is_merged_and_comes_back_closed(offset, no_self_intersections):
    """Half of 3,000 sphere samples again, 1e-12 to 1e-6 of the radius away: before the merge
    `auto` left 1,000-1,300 boundary edges in 4-142 components here."""
    clean = datasets.sphere(3000, rng=1).points
    points, rows = _with_near_copies(clean, 0.5, offset)
    mesh = crustmesh.reconstruct(points)
    d = mesh.diagnostics
    assert d.is_watertight and d.n_components == 1 and d.genus == 0, d
    assert (d.n_duplicates, d.n_near_duplicates, d.n_points) == (1500, 1500, 4500)
    assert "1500 samples within" in d.auto_reason
    np.testing.assert_array_equal(mesh.vertices, points)  # one vertex per input row, unmoved
    np.testing.assert_array_equal(np.unique(mesh.faces), np.arange(3000))  # the copies unused
    assert d.n_vertices_unused == 0
    # a copy's per-vertex data is its original's
    np.testing.assert_array_equal(mesh.vertex_data["pole_vector"][3000:],
                                  mesh.vertex_data["pole_vector"][rows])
    no_self_intersections(mesh.vertices, mesh.faces)


def test_noisy_samples_with_near_copies_are_denoised_after_the_merge():
    points, _ = _with_near_copies(datasets.torus(10000, noise=0.005, rng=0).points, 0.3, 1e-9)
    mesh = crustmesh.reconstruct(points)
    d = mesh.diagnostics
    assert d.n_near_duplicates == 3000 and d.denoise_steps, d.auto_reason
    assert d.is_watertight and d.n_components == 1 and d.genus == 1, d
    assert mesh.n_vertices == len(points)


def test_samples_without_near_copies_are_not_merged():
    """Uniform random samples: none is 1e-4 of the spacing from another; exact copies are left
    to the Delaunay step, as before."""
    clean = datasets.torus(20000, rng=2).points
    assert choose(clean).merged is None
    mesh = crustmesh.reconstruct(np.vstack([clean, clean[:50]]))
    assert (mesh.diagnostics.n_duplicates, mesh.diagnostics.n_near_duplicates) == (50, 0)


def test_explicit_methods_keep_every_sample():
    points, _ = _with_near_copies(datasets.sphere(2000, rng=1).points, 0.1, 1e-9)
    mesh = crustmesh.reconstruct(points, "cocone")
    assert mesh.diagnostics.n_near_duplicates == 0
    assert len(np.unique(mesh.faces)) > 2000  # the copies are vertices of faces


def test_an_explicit_method_torn_by_near_copies_says_so_instead_of_noise():
    """The crust of the repeated pass tears; the copies, not noise, are named as the cause
    (the noise over a spacing the copies shrink read 1e4-1e10 before)."""
    points, _ = _with_near_copies(datasets.sphere(3000, rng=1).points, 0.5, 1e-9)
    d = crustmesh.reconstruct(points, "crust").diagnostics
    assert not d.is_watertight
    assert d.noise_level is None
    (warning,) = d.warnings
    assert warning.startswith("3000 samples lie within") and "merges them first" in warning
