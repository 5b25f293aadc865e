"""The CLI refuses bad inputs and unwritable outputs with exit 2, a named cause, and no file."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from crustmesh import datasets
from crustmesh.cli import main
from crustmesh.errors import WriteError
from crustmesh.io import check_writable, write_points


@pytest.fixture
def cloud(tmp_path) -> Path:
    path = tmp_path / "in.xyz"
    write_points(path, datasets.sphere(300, rng=1).points)
    return path


@pytest.mark.parametrize(
    ("name", "content", "cause"),
    [
        ("bad.xyz", b"1 2 3\n4 five 6\n", r"line 2, column 2: 'five' is not a number"),
        ("bad.ply", b"ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\n"
         b"property float y\nproperty float z\nend_header\n1 2 3\n", "declares 1000000000000"),
        ("bad.off", b"OFF\n1000000000000 1 0\n0 0 0\n", "OFF"),
        ("bad.pcd", b"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 9\nDATA binary\n\x00",
         "truncated PCD"),
    ],
)
def test_bad_input_exits_2_naming_file_and_cause(tmp_path, capsys, name, content, cause):
    bad = tmp_path / name
    bad.write_bytes(content)
    out = tmp_path / "out.ply"
    assert main(["reconstruct", str(bad), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err
    assert __import__("re").search(cause, err), err
    assert not out.exists() and os.listdir(tmp_path) == [name]


@pytest.mark.parametrize(
    ("output", "cause"),
    [
        ("out.xyz", r"write_mesh does not support '\.xyz'.*supported: \.obj, \.off, \.ply, \.stl"),
        ("missing/out.ply", r"the folder .*missing does not exist"),
        ("in.xyz/out.ply", r"the folder .*in\.xyz is not a folder"),
    ],
)
def test_unwritable_output_is_refused_before_reading_or_reconstructing(
    tmp_path, cloud, capsys, monkeypatch, output, cause
):
    import crustmesh.io

    def fail(*args, **kwargs):
        raise AssertionError("the input was read before the output was checked")

    monkeypatch.setattr(crustmesh.io, "read_points", fail)
    assert main(["reconstruct", str(cloud), "-o", str(tmp_path / output)]) == 2
    err = capsys.readouterr().err
    assert __import__("re").search(cause, err), err
    assert sorted(os.listdir(tmp_path)) == ["in.xyz"]


def test_medial_axis_and_json_outputs_are_checked_too(tmp_path, cloud, capsys):
    args = ["reconstruct", str(cloud), "-o", str(tmp_path / "m.ply"), "--method", "powercrust",
            "--medial-axis", str(tmp_path / "axis.txt")]
    assert main(args) == 2
    assert "axis.txt: write_mesh does not support '.txt'" in capsys.readouterr().err
    args = ["reconstruct", str(cloud), "-o", str(tmp_path / "m.ply"), "--json",
            str(tmp_path / "no" / "d.json")]
    assert main(args) == 2
    assert "does not exist" in capsys.readouterr().err
    assert sorted(os.listdir(tmp_path)) == ["in.xyz"]


def test_other_subcommands_check_their_outputs(tmp_path, cloud, capsys):
    missing = str(tmp_path / "missing" / "t.csv")
    assert main(["poles", str(cloud), "--csv", missing]) == 2
    assert "missing does not exist" in capsys.readouterr().err
    mesh = tmp_path / "m.off"
    mesh.write_text("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n")
    assert main(["quality", str(mesh), "--json", str(tmp_path / "missing" / "q.json")]) == 2
    assert "missing does not exist" in capsys.readouterr().err
    assert main(["demo", "-o", str(tmp_path / "demo.stl.gz")]) == 2


def test_check_writable(tmp_path):
    assert check_writable(tmp_path / "a.ply") == tmp_path / "a.ply"
    assert check_writable(str(tmp_path / "a.npy"), "points") == tmp_path / "a.npy"
    assert check_writable(tmp_path / "report.html", "file") == tmp_path / "report.html"
    with pytest.raises(WriteError, match=r"write_points does not support '\.obj'"):
        check_writable(tmp_path / "a.obj", "points")
    with pytest.raises(WriteError, match="is a folder, not a file"):
        check_writable(tmp_path, "file")
    with pytest.raises(ValueError, match=r"kind must be one of 'mesh', 'points', 'file'; got 'x'"):
        check_writable(tmp_path / "a.ply", "x")
    assert os.listdir(tmp_path) == []  # the probe file is gone


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux's /proc")
def test_a_folder_that_takes_no_files_is_refused(tmp_path):
    # /proc refuses new files even to root, for whom permission bits do not apply.
    with pytest.raises(WriteError, match="cannot write in the folder /proc"):
        check_writable("/proc/out.ply")
    np.testing.assert_equal(Path("/proc/out.ply").exists(), False)
