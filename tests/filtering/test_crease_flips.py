"""recover_creases: edge flips that lower the total absolute mean curvature put chords across
sharp creases back onto the creases, and keep every output rule."""

from __future__ import annotations

import numpy as np
import pytest

import crustmesh
from crustmesh.filtering import filter_crust, recover_creases
from crustmesh.quality import mesh_topology

from ._checks import assert_output_rules, hausdorff_to_mesh, signed_volume

pytestmark = pytest.mark.usefixtures("native")


def grid_cube(k=6):
    """The unit cube's surface as a k x k grid of cells per side, two triangles per cell,
    outward: (vertices (V, 3), faces (F, 3))."""
    index: dict[tuple, int] = {}
    faces = []

    def vertex(p):
        key = tuple(np.round(p, 9))
        return index.setdefault(key, len(index))

    g = np.linspace(0.0, 1.0, k + 1)
    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3
        for side in (0.0, 1.0):
            for i in range(k):
                for j in range(k):
                    corners = []
                    for di, dj in ((0, 0), (1, 0), (1, 1), (0, 1)):
                        p = np.zeros(3)
                        p[axis], p[u], p[v] = side, g[i + di], g[j + dj]
                        corners.append(vertex(p))
                    a, b, c, d = corners if side == 1.0 else corners[::-1]
                    faces += [(a, b, c), (a, c, d)]
    vertices = np.array(sorted(index, key=index.get), dtype=float)
    return vertices, np.array(faces, dtype=np.int64)


def in_a_side(vertices, face):
    """Whether the face lies in a side of the unit cube (a coordinate 0 or 1 at all corners)."""
    corners = vertices[face]
    return bool(np.any(np.all(corners == 0.0, axis=0) | np.all(corners == 1.0, axis=0)))


def flip(faces, a, b):
    """Flip the interior edge (a, b) of an oriented face set in place: (a, b, c), (b, a, d)
    become (a, d, c), (d, b, c)."""
    rows = {}
    for i, f in enumerate(faces):
        for k in range(3):
            rows[(f[k], f[(k + 1) % 3])] = (i, f[(k + 2) % 3])
    (i, c), (j, d) = rows[(a, b)], rows[(b, a)]
    faces[i], faces[j] = (a, d, c), (d, b, c)


def with_chords(vertices, faces):
    """Flip every other crease edge of the grid cube away from its corners into a chord that
    cuts the corner, no two chords in one face; returns the faces and the chord count."""
    faces = faces.copy()
    used: set[int] = set()
    n = 0
    normals = np.cross(vertices[faces[:, 1]] - vertices[faces[:, 0]],
                       vertices[faces[:, 2]] - vertices[faces[:, 0]])
    edges = {}
    for i, f in enumerate(faces):
        for k in range(3):
            edges.setdefault(tuple(sorted((f[k], f[(k + 1) % 3]))), []).append(i)
    for (a, b), (i, j) in sorted(edges.items()):
        crease = abs(normals[i] @ normals[j]) < 1e-12
        if not crease or i in used or j in used:
            continue
        neighbours = {g for e, pair in edges.items() for g in pair if set(e) & {a, b}}
        if neighbours & used:
            continue
        f = faces[i]
        k = list(f).index(a)
        first, second = (a, b) if f[(k + 1) % 3] == b else (b, a)
        kept = faces.copy()
        flip(faces, first, second)
        if in_a_side(vertices, faces[i]) or in_a_side(vertices, faces[j]):
            faces = kept  # next to a corner the chord stays in a side: no chord there
            continue
        used |= neighbours
        n += 1
    return faces, n


def test_chords_on_a_grid_cube_go_back_to_the_creases():
    """Every chord cuts a 90-degree corner; flipping it back makes the quad's two faces and
    its sides flat, so the pass restores the cube exactly: every face in a side of the cube."""
    vertices, faces = grid_cube()
    chorded, n_chords = with_chords(vertices, faces)
    assert n_chords >= 12  # of the 12 x 6 crease edges
    assert sum(not in_a_side(vertices, f) for f in chorded) == 2 * n_chords
    assert_output_rules(vertices, chorded)

    result = recover_creases(vertices, chorded)
    assert result.n_flips == n_chords
    assert result.changed.sum() == 2 * n_chords
    assert all(in_a_side(vertices, f) for f in result.faces)
    topo = assert_output_rules(vertices, result.faces)
    assert topo.is_watertight and topo.genus == 0
    assert signed_volume(vertices, result.faces) == pytest.approx(1.0)


def test_flat_and_convex_meshes_are_left_alone():
    """The correct grid cube: every flip would put a bend where there was none."""
    vertices, faces = grid_cube(4)
    result = recover_creases(vertices, faces)
    assert result.n_flips == 0 and not result.changed.any()
    np.testing.assert_array_equal(result.faces, faces)


def _sampled_cube(n, seed):
    """Uniform random samples of the unit cube's surface."""
    rng = np.random.default_rng(seed)
    side = rng.integers(0, 6, n)
    p = rng.random((n, 3))
    p[np.arange(n), side % 3] = (side >= 3).astype(float)
    return p


@pytest.mark.parametrize("seed", [0, 1])
def test_sampled_cube_rules_kept(seed):
    """Random cube samples: the default crust cuts its corners; the flips keep the topology
    and every output rule."""
    points = _sampled_cube(3000, seed)
    mesh = crustmesh.reconstruct(points, creases=False)
    before = mesh_topology(mesh.faces, len(points))
    result = recover_creases(mesh.vertices, mesh.faces)
    assert result.n_flips > 0
    topo = assert_output_rules(mesh.vertices, result.faces)
    assert (topo.is_watertight, topo.genus, topo.n_components) == (
        before.is_watertight, before.genus, before.n_components)
    assert signed_volume(mesh.vertices, result.faces) > 0
    # Not asserted: the largest distance to the cube, 20,000 area samples, measured 0.0373 ->
    # 0.0263 (seed 0) and 0.0362 -> 0.0371 (seed 1, farther) of a diagonal of 1.73.


def test_fandisk_within_one_percent(shared_file):
    """fandisk's vertices: the default filter leaves 1.4% of the diagonal between the result and
    the true mesh at its creases; after the flips both ways are within 1% (measured 0.65% and
    0.42%), the result stays watertight and of genus 0, nothing crosses, and the 1st percentile
    of the smallest angle stays far above 1 degree (measured 26.8)."""
    from crustmesh.io import read_mesh

    truth = read_mesh(shared_file("fandisk.off"))
    crust = crustmesh.reconstruct(truth.vertices, "crust", filter=None)
    points = crust.vertices
    filtered = filter_crust(points, crust.faces, crust.vertex_data["pole_vector"])
    diag = float(np.linalg.norm(truth.vertices.max(0) - truth.vertices.min(0)))
    forward0, _ = hausdorff_to_mesh(points, filtered.faces, truth.vertices, truth.faces)
    result = recover_creases(points, filtered.faces)
    topo = assert_output_rules(points, result.faces)
    assert topo.is_watertight and topo.genus == 0 and topo.n_components == 1
    forward, backward = hausdorff_to_mesh(points, result.faces, truth.vertices, truth.faces)
    assert forward0 > 0.01 * diag  # what there was to gain
    assert forward <= 0.01 * diag and backward <= 0.01 * diag, (forward / diag, backward / diag)
    t = points[result.faces]
    smallest = np.min([np.degrees(np.arctan2(
        np.linalg.norm(np.cross(t[:, (k + 1) % 3] - t[:, k], t[:, (k + 2) % 3] - t[:, k]),
                       axis=1),
        np.einsum("ij,ij->i", t[:, (k + 1) % 3] - t[:, k], t[:, (k + 2) % 3] - t[:, k])))
        for k in range(3)], axis=0)
    assert np.percentile(smallest, 1) >= 1.0


def test_invalid_input():
    points = np.random.default_rng(0).random((5, 3))
    with pytest.raises(ValueError, match="min_turn_deg"):
        recover_creases(points, [[0, 1, 2]], min_turn_deg=0)
    with pytest.raises(ValueError, match="min_angle_deg"):
        recover_creases(points, [[0, 1, 2]], min_angle_deg=60)
    with pytest.raises(ValueError, match="oriented 2-manifold"):
        recover_creases(points, [[0, 1, 2], [0, 1, 3]])  # edge 0 -> 1 twice
    with pytest.raises(ValueError, match="out of range"):
        recover_creases(points, [[0, 1, 5]])
