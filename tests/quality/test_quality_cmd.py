import argparse
import json

import numpy as np
import pytest

from crustmesh import Mesh

from ._meshes import cube, icosphere


def _run(argv):
    """Run through crustmesh's own CLI when `quality` is wired in, else through its parser."""
    from crustmesh.cli import _main

    parser = _main.build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    if "quality" in sub.choices:
        return _main.main(argv)
    from crustmesh.cli import _quality_cmd

    parser = argparse.ArgumentParser(prog="crustmesh")
    parser.add_argument("-q", "--quiet", action="store_true")
    _quality_cmd.register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except (ValueError, TypeError, FileNotFoundError) as exc:  # the dispatcher's exit code 2
        print(f"error: {exc}")
        return 2


@pytest.fixture()
def mesh_file(tmp_path):
    io = pytest.importorskip("crustmesh.io")
    v, f = icosphere(3)
    path = tmp_path / "sphere.ply"
    io.write_mesh(path, Mesh(v, f))
    return path


def test_table_and_json(mesh_file, tmp_path, capsys):
    out = tmp_path / "q.json"
    assert _run(["quality", str(mesh_file), "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "Topology" in text and "watertight" in text and "Triangle quality" in text
    data = json.loads(out.read_text())
    assert data["topology"]["genus"] == 0 and data["topology"]["is_watertight"]
    assert data["distance"] is None and data["mesh"] == str(mesh_file)


def test_json_to_stdout(mesh_file, capsys):
    assert _run(["quality", str(mesh_file), "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["n_faces"] == 1280


def test_reference_shape(mesh_file, capsys):
    pytest.importorskip("crustmesh.datasets")
    assert (
        _run(
            ["quality", str(mesh_file), "--reference", "sphere", "--samples", "2000", "--json", "-"]
        )
        == 0
    )
    data = json.loads(capsys.readouterr().out)
    assert data["distance"]["reference_kind"] == "function"
    assert 0 < data["distance"]["hausdorff"] < 0.01


def test_reference_files(mesh_file, tmp_path, capsys):
    io = pytest.importorskip("crustmesh.io")
    v, f = icosphere(4)
    ref_mesh = tmp_path / "fine.off"
    io.write_mesh(ref_mesh, Mesh(v, f))
    ref_points = tmp_path / "fine.xyz"
    io.write_points(ref_points, v)
    for ref, kind in ((ref_mesh, "mesh"), (ref_points, "points")):
        assert (
            _run(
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
    assert _run(["quality", str(mesh_file), "--reference", "teapot"]) == 2
    captured = capsys.readouterr()
    assert "teapot" in captured.out + captured.err
    missing = tmp_path / "missing.ply"
    assert _run(["quality", str(missing)]) == 2


def test_resolve_reference():
    from crustmesh.cli._quality_cmd import resolve_reference

    assert resolve_reference(None) is None
    with pytest.raises(ValueError, match="built-in shapes 'sphere', 'torus', 'knot'"):
        resolve_reference("no-such-file.ply")
    v, f = cube()
    assert np.asarray(v).shape == (8, 3)
