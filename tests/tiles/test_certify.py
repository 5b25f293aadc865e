"""What a tile certifies about the cocone is what the whole run decides.

The oracle is the whole cloud's own run: its Delaunay triangulation, its pole vectors and the
native cocone's candidates, against the certificate's NumPy geometry on one tile's points.
"""

import numpy as np
import pytest

from crustmesh import datasets
from crustmesh._normalise import Frame
from crustmesh.delaunay import delaunay_tetrahedra
from crustmesh.methods import COCONE_ANGLE_DEG, cocone_triangles
from crustmesh.poles import compute_poles
from crustmesh.tiles import certify_cocone, known_box, split_points


def _rows(faces):
    return {tuple(f) for f in np.sort(faces, axis=1).tolist()}


@pytest.fixture(scope="module")
def torus():
    points = datasets.torus(20_000, rng=4).points
    work = Frame.of(points).forward(points)
    tri = delaunay_tetrahedra(work)
    poles = compute_poles(tri, second=False)
    hull = np.where(poles.on_hull[:, None], poles.vectors, np.nan)  # what the driver hands out
    return work, poles.vectors, hull, _rows(cocone_triangles(tri, poles))


@pytest.mark.parametrize("tile", [0, 5])
@pytest.mark.parametrize("halo", [0.03, 0.08])
def test_certified_decisions_are_the_whole_runs(torus, tile, halo):
    work, whole_vectors, whole_hull, whole_faces = torus
    layout = split_points(work, 8)
    bounds = (work.min(axis=0), work.max(axis=0))
    lo = np.maximum(layout.lower[tile] - halo, bounds[0])
    hi = np.minimum(layout.upper[tile] + halo, bounds[1])
    rows = np.flatnonzero(((work >= lo) & (work <= hi)).all(axis=1))
    core_rows = layout.order[layout.offsets[tile]:layout.offsets[tile + 1]]
    core = np.isin(rows, core_rows)
    local = np.ascontiguousarray(work[rows])
    tri = delaunay_tetrahedra(local)
    poles = compute_poles(tri, second=False)
    cert = certify_cocone(local, tri.tetrahedra, tri.neighbours, poles.vectors, poles.positive,
                          core, known_box((lo, hi), bounds), whole_hull[rows], COCONE_ANGLE_DEG)
    # The pole bound holds: the whole run's pole line is within delta of the tile's.
    used = np.zeros(len(rows), dtype=bool)
    used[tri.tetrahedra.ravel()] = True
    cos = np.abs(np.einsum("ij,ij->i", poles.vectors[used], whole_vectors[rows[used]]))
    angle = np.arccos(np.minimum(cos, 1.0))
    assert (angle <= cert.delta[used] + 1e-9).all()
    assert np.median(cert.delta[core]) < np.radians(10)  # and it is tight enough to decide with
    # Every owned facet the tile decides is decided as in the whole run.
    tile_faces = rows[cocone_triangles(tri, poles)]
    owned = tile_faces[core[np.searchsorted(rows, tile_faces.min(axis=1))]]
    uncertain = _rows(rows[cert.uncertain_faces])
    decided = _rows(owned) - uncertain
    assert decided <= whole_faces
    assert len(decided) > 0.95 * len(_rows(owned))
    # No whole-run candidate of a complete core sample is missing from the tile.
    complete = set(rows[core & ~cert.incomplete].tolist())
    mine = {f for f in whole_faces if f[0] in complete}
    assert mine <= _rows(owned) | uncertain
    # The certificate sees what it cannot know: the thin halo leaves decisions open.
    if halo == 0.03:
        assert len(uncertain) + cert.incomplete.sum() > 0


def test_known_box_opens_the_faces_shared_with_the_cloud_box():
    lo, hi = known_box((np.array([0.0, 0.2, 0.0]), np.array([0.5, 1.0, 1.0])),
                       (np.zeros(3), np.ones(3)))
    assert lo[0] == -np.inf and lo[2] == -np.inf and hi[1] == hi[2] == np.inf
    assert 0.2 < lo[1] < 0.2 + 1e-8 and 0.5 - 1e-8 < hi[0] < 0.5


def test_native_passes_name_a_bad_index():
    native = pytest.importorskip("crustmesh._native")
    points = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    tetrahedra = np.array([[0, 1, 2, 4]])  # vertex 4 of 4 points
    neighbours = np.full((1, 4), -1)
    centres = np.full((1, 3), 0.5)
    with pytest.raises(ValueError, match="tetrahedra row 0 has vertex 4"):
        native.certificate_pole_spread(points, tetrahedra, neighbours, centres,
                                       np.array([0]), np.array([0]), points, np.ones(4))
    with pytest.raises(ValueError, match=r"facet 0 is \(tet 0, face 5\)"):
        native.certificate_pole_spread(points, tetrahedra - (tetrahedra == 4), neighbours,
                                       centres, np.array([0]), np.array([5]), points,
                                       np.ones(4))
