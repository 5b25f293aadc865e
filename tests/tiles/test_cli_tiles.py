import io
import logging

import numpy as np
import pytest

from crustmesh import datasets
from crustmesh.cli import main
from crustmesh.cli._progress import install_progress

pytest.importorskip("distributed")


class FakeTTY(io.StringIO):
    def isatty(self):
        return True


def teardown_function():
    install_progress(quiet=True, verbose=False)
    logging.getLogger("crustmesh").setLevel(logging.NOTSET)


def test_reconstruct_in_tiles_writes_the_whole_runs_mesh(tmp_path, capsys):
    from crustmesh.io import read_mesh

    path = tmp_path / "knot.npy"
    np.save(path, datasets.knot(8000, rng=2).points)
    whole, tiled = tmp_path / "whole.ply", tmp_path / "tiled.ply"
    assert main(["reconstruct", str(path), "-o", str(whole), "--method", "cocone", "-q"]) == 0
    assert main(["reconstruct", str(path), "-o", str(tiled), "--method", "cocone",
                 "--tiles", "4", "--scheduler", "threads"]) == 0
    out = capsys.readouterr().out
    assert "tiles      4 (" in out and "watertight yes" in out and "genus 1" in out
    a, b = read_mesh(whole), read_mesh(tiled)
    assert np.array_equal(a.vertices, b.vertices)
    theirs = {tuple(f) for f in np.sort(a.faces, axis=1).tolist()}
    mine = {tuple(f) for f in np.sort(b.faces, axis=1).tolist()}
    assert len(mine & theirs) >= 0.999 * len(theirs)


def test_bad_tile_options_exit_2(tmp_path, capsys):
    path = tmp_path / "knot.npy"
    np.save(path, datasets.knot(2000, rng=2).points)
    out = str(tmp_path / "m.ply")
    assert main(["reconstruct", str(path), "-o", out, "--method", "cocone", "--tiles", "0"]) == 2
    assert "must be a positive integer or 'auto'; got '0'" in capsys.readouterr().err
    assert main(["reconstruct", str(path), "-o", out, "--method", "crust", "--tiles", "2"]) == 2
    assert "tiles support method 'cocone' only; got method='crust'" in capsys.readouterr().err
    assert main(["reconstruct", str(path), "-o", out, "--method", "cocone", "--scheduler",
                 "threads"]) == 2
    assert not (tmp_path / "m.ply").exists()


def test_tile_progress_on_a_terminal():
    stream = FakeTTY()
    install_progress(quiet=False, verbose=False, stream=stream)
    stages = logging.getLogger("crustmesh.stages")
    stages.info("tiles %d/%d: tile %d", 1, 2, 0, extra={"stage": "tiles", "event": "progress"})
    stages.info("tile 1 of 2 failed; retrying", extra={"stage": "tiles", "event": "note"})
    text = stream.getvalue()
    assert "\r\033[K  tiles 1/2: tile 0" in text and "tiles 1/2: tile 0\n" not in text
    assert text.endswith("tile 1 of 2 failed; retrying\n")


def test_an_unreachable_scheduler_is_bad_input(tmp_path, capsys):
    import dask

    path = tmp_path / "sphere.npy"
    np.save(path, datasets.sphere(500, rng=0).points)
    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        code = main(["reconstruct", str(path), "-o", str(tmp_path / "o.ply"), "--method",
                     "cocone", "--tiles", "2", "--scheduler", "tcp://127.0.0.1:9"])
    assert code == 2
    assert "cannot reach the Dask scheduler at tcp://127.0.0.1:9" in capsys.readouterr().err
    assert not (tmp_path / "o.ply").exists()
