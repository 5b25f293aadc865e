"""Writes are atomic: a failure leaves no temporary file and does not touch an existing file."""

from __future__ import annotations

import os
import stat
from types import SimpleNamespace

import numpy as np
import pytest

from crustmesh.errors import WriteError
from crustmesh.io import _registry, read_mesh, write_mesh, write_points

FORMATS = [".ply", ".obj", ".off", ".stl"]


@pytest.fixture
def existing(tmp_path):
    def make(suffix):
        path = tmp_path / f"out{suffix}"
        path.write_bytes(b"precious old content")
        return path
    return make


def assert_untouched(path):
    assert path.read_bytes() == b"precious old content"
    assert sorted(p.name for p in path.parent.iterdir()) == [path.name]


@pytest.mark.parametrize("suffix", FORMATS)
@pytest.mark.parametrize("failure", [OSError(5, "Input/output error"), RuntimeError("a bug")])
def test_serializer_failing_midway(tmp_path, existing, tetra, monkeypatch, suffix, failure):
    path = existing(suffix)
    entry = _registry._FORMATS[suffix]
    real = entry.write_mesh

    def half_then_fail(fh, mesh, *, binary):
        real(fh, mesh, binary=binary)
        fh.flush()
        assert os.path.getsize(fh.name) > 0  # something really was written to the temp file
        raise failure

    monkeypatch.setattr(entry, "write_mesh", half_then_fail)
    # Only the file system's failures are write errors; a writer's bug stays what it is.
    if isinstance(failure, OSError):
        expected, match = WriteError, rf"out\{suffix}: write failed, nothing written: .*Input/out"
    else:
        expected, match = RuntimeError, "a bug"
    with pytest.raises(expected, match=match) as info:
        write_mesh(path, tetra)
    assert type(info.value) is expected
    assert_untouched(path)


def test_points_serializer_failing(existing, monkeypatch):
    path = existing(".xyz")
    entry = _registry._FORMATS[".xyz"]

    def fail(fh, points, *, binary):
        fh.write(b"1 2 3\n")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(entry, "write_points", fail)
    with pytest.raises(WriteError, match="No space left on device") as info:
        write_points(path, np.zeros((3, 3)))
    assert isinstance(info.value.__cause__, OSError)
    assert_untouched(path)


@pytest.mark.parametrize("suffix", FORMATS)
def test_bad_face_array(existing, tetra, suffix):
    path = existing(suffix)
    bad = SimpleNamespace(vertices=tetra.vertices, faces=np.array([[0, 1, 9]]))
    with pytest.raises(WriteError, match=r"nothing written: mesh.faces index 9 is out of range"):
        write_mesh(path, bad)
    assert_untouched(path)


@pytest.mark.parametrize(
    ("mesh", "message"),
    [
        (SimpleNamespace(vertices=np.zeros((3, 2)), faces=[[0, 1, 2]]), "mesh.vertices must have"),
        (SimpleNamespace(vertices=np.zeros((3, 3)), faces=[[0.0, 1, 2]]), "integer vertex indices"),
        (SimpleNamespace(vertices=[[0, 0, np.nan]] * 3, faces=[[0, 1, 2]]), "must be finite"),
        (SimpleNamespace(vertices=np.zeros((3, 3)), faces=[[0, 1, 2]],
                         vertex_data={"n": np.zeros(2)}), r"vertex_data\['n'\] must have 3 rows"),
        (np.zeros((3, 3)), "mesh must be a Mesh or have .vertices and .faces; got ndarray"),
    ],
)
def test_invalid_meshes(existing, mesh, message):
    path = existing(".ply")
    with pytest.raises(WriteError, match=message):
        write_mesh(path, mesh)
    assert_untouched(path)


def test_duck_typed_mesh_is_accepted(tmp_path, tetra):
    duck = SimpleNamespace(vertices=tetra.vertices.tolist(), faces=tetra.faces.tolist())
    write_mesh(tmp_path / "d.ply", duck)
    np.testing.assert_array_equal(read_mesh(tmp_path / "d.ply").faces, tetra.faces)


def test_missing_folder(tmp_path, tetra):
    with pytest.raises(WriteError, match=r"cannot create a temporary file in .*no_such_dir"):
        write_mesh(tmp_path / "no_such_dir" / "m.ply", tetra)


def test_success_replaces_and_cleans_up(existing, tetra):
    path = existing(".ply")
    write_mesh(path, tetra)
    assert read_mesh(path).n_faces == 4
    assert [p.name for p in path.parent.iterdir()] == [path.name]


def test_new_file_gets_normal_permissions(tmp_path, tetra):
    umask = os.umask(0o022)
    os.umask(umask)
    path = tmp_path / "perm.off"
    write_mesh(path, tetra)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask


def test_existing_file_keeps_its_permissions(existing, tetra):
    path = existing(".obj")
    path.chmod(0o640)
    write_mesh(path, tetra)
    assert stat.S_IMODE(path.stat().st_mode) == 0o640


def test_keyboard_interrupt_cleans_up_and_propagates(existing, tetra, monkeypatch):
    path = existing(".off")
    entry = _registry._FORMATS[".off"]

    def interrupted(fh, mesh, *, binary):
        fh.write(b"OFF\n")
        raise KeyboardInterrupt

    monkeypatch.setattr(entry, "write_mesh", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_mesh(path, tetra)
    assert_untouched(path)
