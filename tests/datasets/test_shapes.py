import numpy as np
import pytest

from crustmesh import datasets
from crustmesh.quality import mesh_topology


@pytest.mark.parametrize("make", [datasets.sphere, datasets.torus, datasets.knot])
def test_samples_lie_on_the_surface_with_outward_normals(make):
    sample = make(5000, rng=1)
    assert sample.points.shape == (5000, 3)
    assert sample.shape.distance(sample.points).max() < 1e-9
    step = 1e-4 * sample.shape.bbox_diagonal()
    outside = sample.shape.signed_distance(sample.points + step * sample.normals)
    assert (outside > 0).all()


def test_sampling_is_uniform_by_area():
    # Torus: the share of samples on the outer half (cos v > 0) is (pi R + 2 r) / (2 pi R).
    sample = datasets.torus(200000, rng=0)
    ring = np.hypot(sample.points[:, 0], sample.points[:, 1])
    share = np.mean(ring > 1.0)
    expected = (np.pi + 2 * 0.35) / (2 * np.pi)
    assert abs(share - expected) < 0.005


def test_knot_tube_sampling_is_uniform_by_area():
    # The tube's area over a parameter slice [t0, t1] is 2 pi a * integral |c'(t)| dt (the
    # curvature term integrates to zero around the tube), so slices hold samples in that ratio.
    shape = datasets.KnotTube()
    pts = shape.sample(100000, rng=2).points
    _, nearest = shape._tree.query(pts)
    t = shape._t[nearest]
    edges = np.linspace(0, 2 * np.pi, 9)
    counts, _ = np.histogram(t, edges)
    fine = np.linspace(0, 2 * np.pi, 80001)
    speed = np.linalg.norm(shape._tangent(fine), axis=1)
    arc = np.array(
        [
            speed[(fine >= lo) & (fine < hi)].sum()
            for lo, hi in zip(edges[:-1], edges[1:], strict=True)
        ]
    )
    assert np.allclose(counts / counts.sum(), arc / arc.sum(), atol=0.005)


def test_noise_and_seeds():
    a = datasets.sphere(1000, rng=5)
    b = datasets.sphere(1000, rng=5)
    assert np.array_equal(a.points, b.points)
    noisy = datasets.sphere(20000, noise=0.01, rng=5)
    sigma = np.std(noisy.shape.signed_distance(noisy.points))
    assert abs(sigma - 0.01 * noisy.shape.bbox_diagonal()) < 0.002


def test_invalid_input():
    with pytest.raises(ValueError, match="n must be an integer >= 4"):
        datasets.sphere(3)
    with pytest.raises(ValueError, match="noise must lie in"):
        datasets.torus(100, noise=-1)
    with pytest.raises(ValueError, match="minor_radius must lie in"):
        datasets.Torus(1.0, 2.0)
    with pytest.raises(ValueError, match="shape must be one of"):
        datasets.shape_by_name("cube")


@pytest.mark.parametrize(
    ("boxes", "genus", "volume"),
    [
        ([[(0, 0, 0), (2, 1, 1)], [(0, 0, 1), (1, 1, 2)]], 0, 3.0),  # an L
        ([[(0, 0, 0), (2, 0.5, 0.5)], [(0, 1.5, 0), (2, 2, 0.5)],  # a square frame
          [(0, 0, 0), (0.5, 2, 0.5)], [(1.5, 0, 0), (2, 2, 0.5)]], 1, 1.5),
        ([[(0, 0, 0), (1, 1, 1)], [(0.2, 0.2, 0.2), (0.8, 0.8, 3)]], 0, 1.0 + 0.36 * 2),
    ],
)
def test_box_union_is_a_closed_outward_solid(boxes, genus, volume):
    vertices, faces = datasets.box_union(boxes)
    topo = mesh_topology(faces, len(vertices))
    assert topo.is_watertight and topo.is_oriented and topo.n_components == 1
    assert topo.genus == genus
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    assert np.einsum("ij,ij->", a, np.cross(b, c)) / 6 == pytest.approx(volume)


@pytest.mark.parametrize("boxes", [[], [[0, 0, 0], [1, 1, 1]], [[(0, 0, 0), (1, 0, 1)]],
                                   [[(0, 0, 0), (1, np.nan, 1)]]])
def test_box_union_refuses_bad_boxes(boxes):
    with pytest.raises(ValueError, match="box"):
        datasets.box_union(boxes)
