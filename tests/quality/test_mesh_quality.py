import json

import numpy as np
import pytest

from crustmesh.quality import HISTOGRAM_BINS, QualityReport, mesh_quality

from ._meshes import cube, grid, icosphere, open_square, tetrahedron, torus


def test_cube_area_volume():
    v, f = cube()
    q = mesh_quality(v, f)
    assert isinstance(q, QualityReport)
    assert q.area == pytest.approx(6.0) and q.volume == pytest.approx(1.0)
    assert q.topology.is_watertight and q.topology.genus == 0
    assert q.bbox_diagonal == pytest.approx(np.sqrt(3))
    assert q.n_zero_area_faces == 0
    tri = q.triangles["min_angle_deg"]["percentiles"]
    assert tri["min"] == pytest.approx(45) and tri["max"] == pytest.approx(45)
    assert q.triangles["max_angle_deg"]["percentiles"]["p50"] == pytest.approx(90)
    assert q.distance is None and q.pole_angle_deg is None


def test_inverted_cube_has_negative_volume():
    v, f = cube()
    assert mesh_quality(v, f[:, ::-1]).volume == pytest.approx(-1.0)


def test_tetrahedron_and_torus_volume():
    v, f = tetrahedron()
    assert mesh_quality(v, f).volume == pytest.approx(1 / 6)
    v, f = torus(64, 32, major=2.0, minor=0.5)
    q = mesh_quality(v, f)
    # Inscribed polyhedral torus: a little less than 2 pi^2 R r^2.
    exact = 2 * np.pi**2 * 2.0 * 0.5**2
    assert 0.98 * exact < q.volume < exact
    assert q.topology.genus == 1


def test_open_mesh_has_no_volume():
    v, f = open_square()
    q = mesh_quality(v, f)
    assert q.volume is None and q.area == pytest.approx(1.0)
    assert "n/a (not watertight)" in q.to_table()


def test_equilateral_quality_is_one():
    v, f = icosphere(0)  # the icosahedron: every face equilateral
    q = mesh_quality(v, f)
    for name in ("aspect_ratio", "radius_ratio"):
        pct = q.triangles[name]["percentiles"]
        assert pct["min"] == pytest.approx(1) and pct["max"] == pytest.approx(1)
    assert q.triangles["min_angle_deg"]["percentiles"]["p50"] == pytest.approx(60)


def test_histograms_use_fixed_bins_and_count_every_nonzero_face():
    v, f = icosphere(3)
    q = mesh_quality(v, f)
    for name, edges in HISTOGRAM_BINS.items():
        h = q.triangles[name]["histogram"]
        assert h["edges"] == edges.tolist()
        assert sum(h["counts"]) == len(f)


def test_zero_area_faces_counted_apart():
    v, f = grid(3, 3)
    v = np.concatenate([v, [[10, 0, 0], [11, 0, 0], [12, 0, 0]]])
    n = len(v)
    f = np.concatenate([f, [[n - 3, n - 2, n - 1]]])
    q = mesh_quality(v, f)
    assert q.n_zero_area_faces == 1
    assert sum(q.triangles["aspect_ratio"]["histogram"]["counts"]) == len(f) - 1
    assert np.isfinite(q.triangles["aspect_ratio"]["percentiles"]["max"])


def test_pole_vectors_agreement():
    v, f = icosphere(3)
    rng = np.random.default_rng(0)
    signs = rng.choice([-1.0, 1.0], size=(len(v), 1))
    q = mesh_quality(v, f, pole_vectors=v * signs * 3.0)  # unoriented, any length
    exact = mesh_quality(v, f, pole_vectors=v)
    assert q.pole_angle_deg == pytest.approx(exact.pole_angle_deg)
    # Independent: angle between each face normal and the radial direction at its corners.
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    ang = np.degrees(np.arccos(np.clip(np.abs(np.einsum("ki,kji->kj", n, v[f])), 0, 1)))
    assert q.pole_angle_deg["median"] == pytest.approx(np.median(ang))
    assert q.pole_angle_deg["p95"] == pytest.approx(np.percentile(ang, 95))
    # A 45-degree tilt on a flat grid.
    gv, gf = grid(4, 4)
    tilted = np.tile([1.0, 0.0, 1.0], (len(gv), 1))
    tilted[0] = np.nan  # skipped
    qg = mesh_quality(gv, gf, pole_vectors=tilted)
    assert qg.pole_angle_deg["median"] == pytest.approx(45)
    assert qg.pole_angle_deg["n"] == 3 * len(gf) - np.sum(gf == 0)


def test_reference_distances_included():
    v, f = icosphere(2)

    class Sphere:
        def distance(self, p):
            return np.abs(np.linalg.norm(p, axis=1) - 1)

    q = mesh_quality(v, f, reference=Sphere(), n_samples=2000)
    assert q.distance is not None and q.distance.mesh_to_reference["max"] > 0
    assert "Distance to reference" in q.to_table()


def test_as_dict_json_and_table():
    v, f = icosphere(2)
    q = mesh_quality(v, f, pole_vectors=v, reference=v * 1.01, n_samples=2000)
    d = q.as_dict()
    text = json.dumps(d)
    assert "ndarray" not in text
    assert d["topology"]["genus"] == 0 and d["volume"] == pytest.approx(q.volume)
    assert d["triangles"]["aspect_ratio"]["histogram"]["edges"][-1] == "inf"
    assert set(d["triangles"]["min_angle_deg"]["percentiles"]) == {
        "min",
        "p1",
        "p5",
        "p50",
        "p95",
        "p99",
        "max",
    }
    assert d["distance"]["relative"]["hausdorff"] == pytest.approx(
        d["distance"]["hausdorff"] / d["distance"]["bbox_diagonal"]
    )
    table = q.to_table()
    lines = table.splitlines()
    assert lines[0] == "Topology" and any(line.strip().startswith("genus") for line in lines)
    # Aligned: in every section the values start in one column.
    rows = [ln for ln in lines if ln.startswith("  ")]
    width = max(len(k) for _, sec in q.sections() for k, _ in sec)
    assert all(ln[2] != " " and ln[2 + width : 4 + width] == "  " for ln in rows)
    assert repr(q).startswith("QualityReport(") and "watertight=True" in repr(q)


def test_invalid_input():
    v, f = cube()
    with pytest.raises(ValueError, match="pole_vectors must have shape"):
        mesh_quality(v, f, pole_vectors=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="faces must have shape"):
        mesh_quality(v, np.zeros((3, 2), int))


def test_shared_bunny(shared_mesh):
    v, f = shared_mesh("bunny.ply")
    q = mesh_quality(v, f)
    assert q.topology.n_boundary_loops == 5 and q.topology.genus == 0
    assert q.volume is None
    assert q.n_vertices - q.topology.n_vertices_used == 1113  # SOURCES.md (bunny.ply)
    assert 0.05 < q.area < 0.06  # square metres: the bunny is about 15 cm across


def test_shared_fertility(shared_mesh):
    v, f = shared_mesh("fertility.off")
    q = mesh_quality(v, f)
    assert q.topology.genus == 4 and q.topology.is_watertight and q.volume != 0
