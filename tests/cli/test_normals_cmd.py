"""`crustmesh normals INPUT -o OUT.ply`."""

from __future__ import annotations

import numpy as np
import pytest

from crustmesh import datasets, read_points, write_points
from crustmesh.cli import main


@pytest.fixture
def torus(tmp_path):
    sample = datasets.torus(4000, rng=1)
    path = tmp_path / "torus.ply"
    color = np.tile(np.array([[200, 100, 50]], np.uint8), (len(sample.points), 1))
    write_points(path, sample.points, point_data={"color": color})
    return sample, path, color


def test_writes_outward_normals_as_ply_properties(torus, tmp_path, capsys):
    sample, path, color = torus
    out = tmp_path / "with-normals.ply"
    assert main(["normals", str(path), "-o", str(out)]) == 0
    assert "4000 outward unit normals from the cocone" in capsys.readouterr().out
    header = out.read_bytes().split(b"end_header")[0].decode()
    assert "property double nx\nproperty double ny\nproperty double nz" in header
    cloud = read_points(out)
    np.testing.assert_array_equal(cloud.points, sample.points)
    np.testing.assert_array_equal(cloud.point_data["color"], color)  # kept from the input
    n = cloud.point_data["normal"]
    assert (np.einsum("ij,ij->i", n, sample.normals) > 0).mean() >= 0.999
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, rtol=1e-12)


def test_quiet_and_ascii(torus, tmp_path, capsys):
    _, path, _ = torus
    out = tmp_path / "n.ply"
    assert main(["-q", "normals", str(path), "-o", str(out), "--ascii", "--method", "crust"]) == 0
    assert capsys.readouterr().out == ""
    assert b"format ascii" in out.read_bytes()[:100]


def test_invalid_input(torus, tmp_path, capsys):
    _, path, _ = torus
    out = tmp_path / "n.xyz"
    assert main(["normals", str(path), "-o", str(out)]) == 2
    assert "normals are written to .ply files" in capsys.readouterr().err
    assert not out.exists()
    assert main(["normals", str(tmp_path / "missing.xyz"), "-o", str(tmp_path / "n.ply")]) == 2
    assert "missing.xyz" in capsys.readouterr().err
    assert not (tmp_path / "n.ply").exists()
    flat = tmp_path / "flat.xyz"
    write_points(flat, np.column_stack([np.random.default_rng(0).random((50, 2)), np.zeros(50)]))
    assert main(["normals", str(flat), "-o", str(tmp_path / "f.ply")]) == 2
    assert not (tmp_path / "f.ply").exists()
