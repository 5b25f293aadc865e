"""One input, one answer: from concurrent threads, in repeated runs, with either insertion mode."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets
from crustmesh.cli import main
from crustmesh.io import write_mesh, write_points

N = 10000

# Four different inputs (shapes, seeds, a noisy one) and both methods.
CASES = [
    ("sphere", 0, 0.0, "crust"),
    ("torus", 1, 0.0, "crust"),
    ("knot", 2, 0.0, "powercrust"),
    ("torus", 3, 0.002, "crust"),
]


def _inputs():
    return [getattr(datasets, shape)(N, noise=noise, rng=seed).points
            for shape, seed, noise, _ in CASES]


def _run(points, method):
    return crustmesh.reconstruct(points, method)


def test_four_threads_give_what_four_sequential_calls_give(native):
    inputs = _inputs()
    methods = [case[3] for case in CASES]
    sequential = [_run(p, m) for p, m in zip(inputs, methods, strict=True)]
    with ThreadPoolExecutor(max_workers=4) as pool:
        concurrent = list(pool.map(_run, inputs, methods))
    for case, a, b in zip(CASES, sequential, concurrent, strict=True):
        assert np.array_equal(a.faces, b.faces), case
        assert np.array_equal(a.vertices, b.vertices), case
        assert a.diagnostics.n_poles == b.diagnostics.n_poles, case
    # The four answers differ from each other: the threads did not share one result.
    assert len({len(m.faces) for m in sequential}) == 4


def test_the_same_input_gives_a_byte_identical_ply(native, tmp_path):
    points = datasets.knot(N, rng=5).points
    first, second = tmp_path / "a.ply", tmp_path / "b.ply"
    write_mesh(first, crustmesh.reconstruct(points))
    write_mesh(second, crustmesh.reconstruct(points))
    assert first.read_bytes() == second.read_bytes()


def test_the_cli_writes_byte_identical_files(native, tmp_path):
    src = tmp_path / "knot.xyz"
    write_points(src, datasets.knot(N, rng=6).points)
    outs = [tmp_path / "a.ply", tmp_path / "b.ply"]
    for out in outs:
        assert main(["-q", "reconstruct", str(src), "-o", str(out)]) == 0
    assert outs[0].read_bytes() == outs[1].read_bytes()


@pytest.mark.parametrize("method", ["crust", "powercrust"])
def test_parallel_insertion_gives_the_same_faces(native_parallel, monkeypatch, tmp_path, method):
    # Random samples of a smooth surface are in general position (no five cospherical points
    # almost surely), so the Delaunay triangulations are unique and the insertion order, which
    # parallel insertion changes, cannot show in the faces. (Exactly cospherical inputs such as
    # mesh vertices may differ: see tests/filtering/test_filter_crust.py, fertility.off.)
    points = datasets.torus(N, rng=8).points
    meshes, files = {}, {}
    for setting in ("0", "1"):
        monkeypatch.setenv("CRUSTMESH_PARALLEL", setting)
        meshes[setting] = mesh = crustmesh.reconstruct(points, method)
        files[setting] = tmp_path / f"parallel-{setting}.ply"
        write_mesh(files[setting], crustmesh.Mesh(mesh.vertices, mesh.faces))
    assert np.array_equal(meshes["0"].faces, meshes["1"].faces)
    assert files["0"].read_bytes() == files["1"].read_bytes()
    # The per-vertex pole data agree to the last bit too: the native pole kernel computes each
    # circumcentre from its cell's vertices in rank order, whatever order CGAL stores them in.
    # (The NumPy poles, computed from CGAL's vertex order, differed by up to 5.5e-12 in polar
    # radii of about 0.3 between the two insertion modes.)
    for key, values in meshes["0"].vertex_data.items():
        other = meshes["1"].vertex_data[key]
        assert np.array_equal(values, other, equal_nan=values.dtype.kind == "f"), key
