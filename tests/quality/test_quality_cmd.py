import json

import numpy as np
import pytest

from crustmesh import Mesh
from crustmesh.cli import main

from ._meshes import cube, icosphere


@pytest.fixture()
def mesh_file(tmp_path):
    from crustmesh import io

    v, f = icosphere(3)
    path = tmp_path / "sphere.ply"
    io.write_mesh(path, Mesh(v, f))
    return path


def test_table_and_json(mesh_file, tmp_path, capsys):
    out = tmp_path / "q.json"
    assert main(["quality", str(mesh_file), "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "Topology" in text and "watertight" in text and "Triangle quality" in text
    data = json.loads(out.read_text())
    assert data["topology"]["genus"] == 0 and data["topology"]["is_watertight"]
    assert data["distance"] is None and data["mesh"] == str(mesh_file)


def test_json_to_stdout(mesh_file, capsys):
    assert main(["quality", str(mesh_file), "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["n_faces"] == 20 * 4**3  # icosphere(3): 3 subdivisions of 20 faces


def test_reference_shape(mesh_file, capsys):
    assert (
        main(
            ["quality", str(mesh_file), "--reference", "sphere", "--samples", "2000", "--json", "-"]
        )
        == 0
    )
    data = json.loads(capsys.readouterr().out)
    assert data["distance"]["reference_kind"] == "function"
    assert 0 < data["distance"]["hausdorff"] < 0.01


def test_reference_files(mesh_file, tmp_path, capsys):
    from crustmesh import io

    v, f = icosphere(4)
    ref_mesh = tmp_path / "fine.off"
    io.write_mesh(ref_mesh, Mesh(v, f))
    ref_points = tmp_path / "fine.xyz"
    io.write_points(ref_points, v)
    for ref, kind in ((ref_mesh, "mesh"), (ref_points, "points")):
        assert (
            main(
                [
                    "quality",
                    str(mesh_file),
                    "--reference",
                    str(ref),
                    "--samples",
                    "1000",
                    "--json",
                    "-",
                ]
            )
            == 0
        )
        assert json.loads(capsys.readouterr().out)["distance"]["reference_kind"] == kind


def test_bad_input(mesh_file, tmp_path, capsys):
    assert main(["quality", str(mesh_file), "--reference", "teapot"]) == 2
    captured = capsys.readouterr()
    assert "teapot" in captured.out + captured.err
    missing = tmp_path / "missing.ply"
    assert main(["quality", str(missing)]) == 2


def test_resolve_reference(tmp_path):
    from crustmesh.cli._quality_cmd import resolve_reference

    assert resolve_reference(None) is None
    with pytest.raises(ValueError, match="built-in shapes 'sphere', 'torus', 'knot'"):
        resolve_reference("no-such-file.ply")
    # A built-in name gives the exact shape: the unit sphere's signed distance at radius 2 is 1.
    sphere = resolve_reference("Sphere")
    assert sphere.signed_distance(np.array([[2.0, 0.0, 0.0]])).tolist() == [1.0]
    # A mesh file with faces gives the mesh, one without faces its points.
    from crustmesh.io import write_mesh

    v, f = cube()
    write_mesh(tmp_path / "cube.off", Mesh(v, f))
    assert resolve_reference(str(tmp_path / "cube.off")).n_faces == len(f)
    write_mesh(tmp_path / "bare.ply", Mesh(v, np.empty((0, 3), int)))
    assert len(resolve_reference(str(tmp_path / "bare.ply")).points) == 8
