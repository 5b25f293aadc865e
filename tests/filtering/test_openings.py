"""Openings: candidates spanning a real opening are refused where the data shows one."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

import crustmesh
from crustmesh.filtering._openings import (
    OPENING_SPACINGS,
    area_share,
    opening_faces,
    unsampled_loops,
    wide_loops,
)
from crustmesh.quality import mesh_topology

pytestmark = pytest.mark.usefixtures("native")


def _unit_vectors(n, rng):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1)[:, None]


def _spacing(points):
    return float(np.median(cKDTree(points).query(points, k=2)[0][:, 1]))


def _open_surfaces():
    """Open surfaces with a known rim: samples (N, 3) and the distance (N,) of a point to it."""
    rng = np.random.default_rng(5)
    hemisphere = _unit_vectors(9000, rng)
    hemisphere[:, 2] = np.abs(hemisphere[:, 2])
    cut = _unit_vectors(12000, rng)
    cut = cut[cut[:, 2] < 0.6]  # a sphere with a cap of radius 0.8 cut off
    angle, height = rng.uniform(0, 2 * np.pi, 9000), rng.uniform(-1, 1, 9000)
    tube = np.c_[np.cos(angle), np.sin(angle), height]
    return {
        "hemisphere": (hemisphere, lambda p: p[:, 2], lambda p: np.linalg.norm(p, axis=1) - 1),
        "cut sphere": (cut, lambda p: 0.6 - p[:, 2], lambda p: np.linalg.norm(p, axis=1) - 1),
        "tube": (tube, lambda p: 1 - np.abs(p[:, 2]),
                 lambda p: np.linalg.norm(p[:, :2], axis=1) - 1),
    }


def test_a_seed_spreads_to_the_long_faces_it_touches_and_no_further():
    # A strip of faces, each sharing an edge with the next: spans 9, 5, 5, 3, 5 and a lone 5.
    faces = np.array([[0, 1, 2], [1, 2, 3], [2, 3, 4], [3, 4, 5], [4, 5, 6], [7, 8, 9]])
    span = np.array([9.0, 5.0, 5.0, 3.0, 5.0, 5.0])
    assert opening_faces(faces, span).tolist() == [True, True, True, False, False, False]
    assert not opening_faces(faces, np.minimum(span, 8.0)).any()  # no seed, no opening


def test_area_share_weighs_by_area():
    points = np.array([[0.0, 0, 0], [2, 0, 0], [0, 2, 0], [0, 0, 6]])
    faces = np.array([[0, 1, 2], [0, 1, 3], [0, 2, 3]])
    assert area_share(points, faces, np.array([True, False, False])) == pytest.approx(2 / 14)
    assert area_share(points, faces[:0], np.zeros(0, dtype=bool)) == 0.0


def test_a_loop_is_wide_when_its_area_over_its_length_is_a_wide_disks():
    def circle(n, radius=1.0):
        t = np.linspace(0, 2 * np.pi, n, endpoint=False)
        return radius * np.c_[np.cos(t), np.sin(t), np.zeros(n)]

    # 40 edges of 0.157: a disk of diameter 2 = 12.7 edges; 20 edges of 0.31: 6.4 edges.
    wide, area = wide_loops(circle(40), [np.arange(40)])
    assert wide.tolist() == [True] and area[0] == pytest.approx(np.pi, rel=0.01)
    assert wide_loops(circle(20), [np.arange(20)])[0].tolist() == [False]
    # The same loop far away and scaled: the same answer, the area in the new units.
    far = 1e3 * circle(40) + [1e6, -2e6, 5e5]
    wide, area = wide_loops(far, [np.arange(40)])
    assert wide.tolist() == [True] and area[0] == pytest.approx(np.pi * 1e6, rel=0.01)
    # Unit edges around a 20 x 20 square: 4 x area / length = 20 edges, wide; around a
    # 100 x 3 strip (a tear along a sharp edge) 5.8 edges, though it encloses 300.
    def rectangle(a, b):
        corners = [(x, 0) for x in range(a)] + [(a, y) for y in range(b)]
        corners += [(a - x, b) for x in range(a)] + [(0, b - y) for y in range(b)]
        return np.c_[np.array(corners, dtype=float), np.zeros(len(corners))]

    square, strip = rectangle(20, 20), rectangle(100, 3)
    wide, area = wide_loops(square, [np.arange(len(square))])
    assert wide.tolist() == [True] and area[0] == pytest.approx(400)
    wide, area = wide_loops(strip, [np.arange(len(strip))])
    assert wide.tolist() == [False] and area[0] == pytest.approx(300)
    assert OPENING_SPACINGS == 8.0


def _noisy_open_surfaces(seed):
    """A tube and half a torus, with Gaussian noise of 0.25% of the diagonal (0.6 spacings):
    samples (N, 3), distance to the rim (N,) and to the surface (N,), sigma."""
    rng = np.random.default_rng(seed)
    angle, height = rng.uniform(0, 2 * np.pi, 12000), rng.uniform(-1, 1, 12000)
    tube = np.c_[np.cos(angle), np.sin(angle), height]
    u, v = rng.uniform(0, np.pi, 15000), rng.uniform(0, 2 * np.pi, 15000)
    ring = 1 + 0.35 * np.cos(v)
    half_torus = np.c_[ring * np.cos(u), ring * np.sin(u), 0.35 * np.sin(v)]
    return {
        "tube": (tube, lambda p: 1 - np.abs(p[:, 2]),
                 lambda p: np.linalg.norm(p[:, :2], axis=1) - 1),
        "half torus": (half_torus, lambda p: np.abs(p[:, 1]),
                       lambda p: np.hypot(np.hypot(p[:, 0], p[:, 1]) - 1, p[:, 2]) - 0.35),
    }


def test_unsampled_loops_are_those_no_sample_lies_across():
    t = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    rim = np.c_[np.cos(t), np.sin(t), np.zeros(60)]
    loop = [np.arange(60)]
    assert unsampled_loops(rim, loop).tolist() == [True]
    rng = np.random.default_rng(0)
    disk = np.sqrt(rng.uniform(0, 0.9, 800))[:, None] * rim[rng.integers(0, 60, 800)]
    assert unsampled_loops(np.vstack([rim, disk]), loop).tolist() == [False]  # a missing face
    lifted = disk + [0, 0, 0.5]  # the samples half a radius (5 edges) above the disk
    assert unsampled_loops(np.vstack([rim, lifted]), loop).tolist() == [True]


@pytest.mark.parametrize("name", ["tube", "half torus"])
def test_a_noisy_open_surface_keeps_its_rims_open(name):
    """Denoised samples leave the crust no candidate across the rims (its poles clear them),
    but the rims are wide loops: left open by default (measured on the tube, 4 seeds: 78-86
    boundary edges, every face within 1.7 sigma of the cylinder), capped when asked to fill."""
    clean, to_rim, off_surface = _noisy_open_surfaces(0)[name]
    spacing = _spacing(clean)
    sigma = 0.0025 * float(np.linalg.norm(np.ptp(clean, axis=0)))
    points = clean + np.random.default_rng(1).normal(scale=sigma, size=clean.shape)
    mesh = crustmesh.reconstruct(points)
    d = mesh.diagnostics
    assert d.method == "crust" and d.holes == "keep", d.auto_reason
    assert "openings kept: their wide boundary loops left open" in d.auto_reason
    topology = mesh_topology(mesh.faces, len(mesh.vertices))
    assert topology.n_boundary_loops == 2 and d.n_components == 1 and topology.is_oriented
    rim = np.unique(np.concatenate(topology.boundary_loops))
    assert to_rim(mesh.vertices[rim]).max() < 4 * spacing + 3 * sigma
    centroids = mesh.vertices[mesh.faces].mean(axis=1)
    assert np.abs(off_surface(centroids)).max() < 3 * sigma  # no cap, no chord across
    filled = crustmesh.reconstruct(points, holes="fill").diagnostics
    assert filled.holes == "fill" and filled.n_boundary_edges < d.n_boundary_edges


@pytest.mark.parametrize("name", ["hemisphere", "cut sphere", "tube"])
def test_an_open_surface_keeps_its_rim_open_by_default(name):
    """The default run refuses the Delaunay triangles over the opening: every face lies on the
    surface, and the boundary runs along the rim; asked to fill, the opening is covered."""
    points, to_rim, off_surface = _open_surfaces()[name]
    spacing = _spacing(points)
    mesh = crustmesh.reconstruct(points)
    d = mesh.diagnostics
    assert d.holes == "keep" and d.removed["opening"] > 0
    assert f"openings kept: {d.removed['opening']} candidate triangles" in d.auto_reason
    topology = mesh_topology(mesh.faces, len(mesh.vertices))
    assert topology.n_boundary_loops == (2 if name == "tube" else 1)
    assert d.n_components == 1 and topology.n_nonmanifold_edges == 0 and topology.is_oriented
    rim = np.unique(np.concatenate(topology.boundary_loops))
    assert to_rim(mesh.vertices[rim]).max() < 4 * spacing
    centroids = mesh.vertices[mesh.faces].mean(axis=1)
    assert np.abs(off_surface(centroids)).max() < 2 * spacing  # no cap across the opening
    filled = crustmesh.reconstruct(points, holes="fill").diagnostics
    assert filled.holes == "fill" and "opening" not in filled.removed
    assert filled.n_boundary_edges < d.n_boundary_edges


@pytest.mark.parametrize("name", ["sphere", "torus", "knot"])
def test_closed_shapes_have_no_opening(name):
    points = crustmesh.datasets.shape_by_name(name).sample(6000, rng=3).points
    d = crustmesh.reconstruct(points).diagnostics
    assert d.holes == "fill" and "opening" not in d.removed and d.is_watertight


def test_keep_refuses_the_spanning_faces_even_where_auto_would_not(shared_file):
    """bunny.ply's base holes hold 0.9% of the candidates' area: closed by default, opened when
    asked to keep them."""
    from crustmesh.io import read_points

    points = read_points(shared_file("bunny.ply")).points
    default = crustmesh.reconstruct(points).diagnostics
    kept = crustmesh.reconstruct(points, holes="keep").diagnostics
    assert default.holes == "fill" and default.is_watertight
    assert kept.holes == "keep" and kept.removed["opening"] > 0 and not kept.is_watertight


def test_an_unknown_openings_mode_is_refused():
    from crustmesh.filtering import filter_crust

    sample = crustmesh.datasets.sphere(500, rng=0)
    crust = crustmesh.reconstruct(sample.points, filter=None)
    with pytest.raises(ValueError, match="openings must be one of 'cover', 'keep', 'auto'"):
        filter_crust(sample.points, crust.faces, crust.vertex_data["pole_vector"],
                     openings="close")


def test_auto_patches_a_gap_and_keeps_the_opening():
    """A hemisphere's candidates without those at the sample nearest the pole (a gap the
    umbrellas cannot close): "auto" patches the gap and keeps the rim open; "keep" with no
    patches leaves both open."""
    from crustmesh.filtering import filter_crust

    points, to_rim, _ = _open_surfaces()["hemisphere"]
    spacing = _spacing(points)
    raw = crustmesh.reconstruct(points, "cocone", filter=None)
    pole = int(np.argmax(points[:, 2]))
    candidates = raw.faces[~(raw.faces == pole).any(axis=1)]
    args = (points, candidates, raw.vertex_data["pole_vector"])
    auto = filter_crust(*args, openings="auto")
    kept = filter_crust(*args, openings="keep", max_hole_edges=0)
    assert auto.openings_kept and kept.openings_kept and auto.removed["opening"] > 0
    loops = mesh_topology(auto.faces, len(points)).boundary_loops
    assert len(loops) == 1 and to_rim(points[loops[0]]).max() < 4 * spacing
    loops = mesh_topology(kept.faces, len(points)).boundary_loops
    assert len(loops) == 2
    assert sorted(to_rim(points[loop]).min() > 0.9 for loop in loops) == [False, True]
