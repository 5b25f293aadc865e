import csv
import json
import os
from types import SimpleNamespace

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets
from crustmesh.analysis import SEED_TABLE_1, PoleSweep, boundary_edge_count, pole_sweep
from crustmesh.errors import WriteError
from crustmesh.poles import count_poles

TETRAHEDRON = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])


@pytest.fixture(scope="module")
def knot_points(shared_file):
    return np.loadtxt(shared_file("knot.pts"))


@pytest.fixture(scope="module")
def table(knot_points):
    return pole_sweep(knot_points, list(SEED_TABLE_1), compat="powercrust",
                      reference=SEED_TABLE_1, source="knot.pts")


@pytest.fixture(scope="module")
def torus_points():
    return datasets.torus(2000, noise=0.005, rng=1).points


def test_seed_table_1_constant():
    # The seed paper's Table 1 (shared/seed/crust-umbrella-paper.txt), as DESIGN.md section 2
    # quotes it: bad poles / poles of knot.pts at -R 0.5 ... 0.65.
    assert dict(SEED_TABLE_1) == {0.5: (909, 1528), 0.55: (131, 2091), 0.58: (41, 2168),
                                  0.6: (14, 2191), 0.62: (2, 2201), 0.65: (0, 2203)}
    with pytest.raises(TypeError):
        SEED_TABLE_1[0.7] = (0, 0)


def test_sweep_reproduces_table_1(table):
    assert isinstance(table, PoleSweep) and len(table) == 6
    assert table.thresholds.tolist() == list(SEED_TABLE_1)
    assert list(zip(table.n_bad_poles.tolist(), table.n_poles.tolist(), strict=True)) == \
        list(SEED_TABLE_1.values())
    assert table.matches_reference().all()
    assert table.compat == "powercrust" and table.n_points == 1281
    assert not table.has_mesh_outcome and table.n_faces is None


def test_sweep_over_the_wide_grid_is_monotone(knot_points):
    grid = np.round(np.arange(0.5, 1.0001, 0.05), 2)
    sweep = pole_sweep(knot_points, grid, compat="powercrust", reference=SEED_TABLE_1)
    assert (np.diff(sweep.n_bad_poles) <= 0).all() and (np.diff(sweep.n_poles) >= 0).all()
    assert sweep.n_bad_poles[-1] == 0
    # The grid shares 0.5, 0.55, 0.6, 0.65 with the table; only those rows have references.
    assert sweep.reference_at(0.55) == (131, 2091) and sweep.reference_at(0.7) is None
    assert sweep.matches_reference().sum() == 4


def test_sweep_equals_count_poles(torus_points):
    thresholds = [0.7, 0.3, 0.5, 1.0]  # any order, kept as given
    sweep = pole_sweep(torus_points, thresholds, backend="scipy")
    assert sweep.thresholds.tolist() == thresholds
    for k, r in enumerate(thresholds):
        one = count_poles(torus_points, r, backend="scipy")
        assert (sweep.n_bad_poles[k], sweep.n_poles[k], sweep.n_bad_samples[k]) == \
            (one.n_bad_poles, one.n_poles, one.n_bad_samples)
    assert sweep.reference is None and sweep.matches_reference() is None


def test_boundary_edge_count():
    assert boundary_edge_count(TETRAHEDRON) == (0, True)
    assert boundary_edge_count(TETRAHEDRON[:3]) == (3, False)
    assert boundary_edge_count([[0, 1, 2]]) == (3, False)
    assert boundary_edge_count(np.zeros((0, 3), int)) == (0, False)
    # An edge in three faces is neither boundary nor watertight.
    assert boundary_edge_count([[0, 1, 2], [0, 1, 3], [0, 1, 4]]) == (6, False)


def test_mesh_outcome_from_faces_or_diagnostics(torus_points):
    calls = []

    def fake(points, threshold):
        calls.append(threshold)
        if threshold < 0.5:  # no diagnostics: computed from the faces
            return SimpleNamespace(faces=TETRAHEDRON[:3])
        diagnostics = SimpleNamespace(is_watertight=True, n_boundary_edges=None)
        return SimpleNamespace(faces=TETRAHEDRON, diagnostics=diagnostics)

    sweep = pole_sweep(torus_points, [0.4, 0.6], backend="scipy", reconstruct=fake)
    assert calls == [0.4, 0.6]
    assert sweep.n_faces.tolist() == [3, 4]
    assert sweep.is_watertight.tolist() == [False, True]
    assert sweep.n_boundary_edges.tolist() == [3, 0]
    assert "watertight" in sweep.to_table() and "boundary edges" in sweep.to_table()


def test_mesh_outcome_with_the_real_reconstruct():
    points = datasets.sphere(1500, rng=2).points
    sweep = pole_sweep(points, [0.5, 0.6], backend="scipy",
                       reconstruct=lambda p, r: crustmesh.reconstruct(
                           p, "crust", noise_threshold=r, backend="scipy"))
    mesh = crustmesh.reconstruct(points, "crust", noise_threshold=0.6, backend="scipy")
    assert sweep.n_faces[1] == mesh.n_faces
    assert sweep.n_boundary_edges[1] == boundary_edge_count(mesh.faces)[0]
    assert sweep.is_watertight[1] == mesh.diagnostics.is_watertight


def test_files_and_dicts(table, tmp_path):
    csv_path = table.to_csv(tmp_path / "t.csv")
    json_path = table.to_json(tmp_path / "t.json")
    rows = list(csv.DictReader(csv_path.read_text().splitlines()))
    assert [(float(r["threshold"]), int(r["n_bad_poles"]), int(r["n_poles"])) for r in rows] == \
        [(k, *v) for k, v in SEED_TABLE_1.items()]
    assert rows[0]["reference_n_bad_poles"] == "909"
    data = json.loads(json_path.read_text())
    assert data == json.loads(json.dumps(table.as_dict()))
    assert data["n_bad_poles"] == [909, 131, 41, 14, 2, 0]
    assert data["matches_reference"] == [True] * 6
    assert data["reference"][0] == {"threshold": 0.5, "n_bad_poles": 909, "n_poles": 1528}
    assert sorted(os.listdir(tmp_path)) == ["t.csv", "t.json"]  # no temporary files left


def test_writes_are_atomic(table, tmp_path):
    target = tmp_path / "t.json"
    target.write_text("old")
    with pytest.raises(WriteError, match="t.json"):
        table.to_json(tmp_path / "missing" / "t.json")
    table.to_json(target)
    assert json.loads(target.read_text())["n_points"] == 1281
    assert sorted(os.listdir(tmp_path)) == ["t.json"]


def test_table_and_repr(table):
    text = table.to_table()
    lines = text.splitlines()
    assert lines[0].split() == ["threshold", "bad", "poles", "total", "poles", "ref.", "bad",
                                "ref.", "total", "match"]
    assert lines[1].split() == ["0.50", "909", "1528", "909", "1528", "yes"]
    assert len(lines) == 7
    assert repr(table).startswith("PoleSweep(source='knot.pts', compat='powercrust'")
    assert text in repr(table)


def test_reference_rows_are_matched_with_tolerance(torus_points):
    sweep = pole_sweep(torus_points, [0.1 + 0.45, 0.3], backend="scipy",
                       reference={0.55: (1, 2)})
    assert sweep.reference_at(0.55) == (1, 2) and sweep.reference_at(0.3) is None
    assert sweep.matches_reference().tolist() == [False, False]
    assert "NO" in sweep.to_table()


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"thresholds": []}, ValueError, r"thresholds must be a non-empty 1-D array; got shape"),
        ({"thresholds": [[0.5]]}, ValueError, r"thresholds must be a non-empty 1-D array"),
        ({"thresholds": [0.5, 0.0]}, ValueError, r"thresholds\[1\] must lie in \(0, inf\)"),
        ({"thresholds": [np.nan]}, ValueError, r"thresholds\[0\] must be finite; got nan"),
        ({"thresholds": ["x"]}, TypeError, r"thresholds must be a 1-D array of numbers"),
        ({"thresholds": [0.5], "compat": "power"}, ValueError, r"compat must be one of"),
        ({"thresholds": [0.5], "backend": "qhull"}, ValueError, r"backend must be one of"),
        ({"thresholds": [0.5], "reconstruct": 3}, TypeError, r"reconstruct must be a callable"),
        ({"thresholds": [0.5], "reconstruct": lambda p, r: None}, TypeError,
         r"reconstruct must return a mesh with \.faces; at threshold 0.5 it returned NoneType"),
        ({"thresholds": [0.5], "reference": {0.5: 3}}, TypeError,
         r"reference must map thresholds to \(bad poles, total poles\) pairs"),
    ],
)
def test_invalid_input(torus_points, kwargs, error, match):
    with pytest.raises(error, match=match):
        pole_sweep(torus_points[:200], **kwargs)
