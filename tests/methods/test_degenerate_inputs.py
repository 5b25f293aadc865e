"""Degenerate and random point sets through every method: a valid mesh or a clear InputError."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets
from crustmesh.errors import InputError
from crustmesh.methods import METHODS
from crustmesh.quality import face_quality, mesh_topology


def _grid(n=9):
    g = np.linspace(0.0, 1.0, n)
    return np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)


def _cospherical(n=600):
    # All on one sphere to the last bit that numpy gives: every Delaunay ball is nearly one.
    p = np.random.default_rng(1).normal(size=(n, 3))
    return p / np.linalg.norm(p, axis=1, keepdims=True)


def _collinear_subsets():
    rng = np.random.default_rng(2)
    line = np.outer(np.linspace(0, 1, 200), [1.0, 2.0, 3.0])
    return np.concatenate([line, line + [0, 0, 1], rng.random((50, 3))])


def _duplicates():
    p = datasets.sphere(500, rng=3).points
    return np.concatenate([p, p[:200], p[::7]])


def _tight_clusters():
    rng = np.random.default_rng(4)
    centres = rng.random((12, 3))
    return (centres[:, None, :] + 1e-9 * rng.normal(size=(12, 40, 3))).reshape(-1, 3)


def _few(k):
    return lambda: np.random.default_rng(k).random((k, 3))


CASES = {
    "grid": _grid,
    "cospherical": _cospherical,
    "collinear_subsets": _collinear_subsets,
    "duplicates": _duplicates,
    "tight_clusters": _tight_clusters,
    "four_points": _few(4),
    "seven_points": _few(7),
    "random_cube": lambda: np.random.default_rng(5).random((3000, 3)),
    "coplanar": lambda: np.random.default_rng(6).random((300, 3)) * [1, 1, 0],
    "collinear": lambda: np.outer(np.arange(50.0), [1, 1, 1]),
}


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("case", sorted(CASES))
def test_valid_mesh_or_clear_error(native, method, case):
    points = CASES[case]()
    try:
        mesh = crustmesh.reconstruct(points, method)
    except InputError as exc:  # DegenerateInputError among them: the reason is in the message
        assert str(exc)
        return
    faces = mesh.faces
    assert len(faces) > 0 and faces.min() >= 0 and faces.max() < len(mesh.vertices)
    assert np.isfinite(mesh.vertices[np.unique(faces)]).all()
    topology = mesh_topology(faces, len(mesh.vertices))
    assert topology.n_degenerate_faces == 0 and topology.n_duplicate_faces == 0
    # Samples along straight lines gave hole patches of nearly collinear corners.
    assert not face_quality(mesh.vertices, faces)["zero_area"].any()
    if method != "powercrust":  # the umbrella filter's output rules hold for any input
        assert topology.is_manifold and topology.is_oriented
    assert mesh.diagnostics.is_manifold == topology.is_manifold


@pytest.mark.parametrize("path", ["cloud.xyz", Path("cloud.ply")])
def test_a_path_given_as_the_points_says_how_to_read_it(path):
    with pytest.raises(InputError, match=r"got (str|PosixPath|WindowsPath); to read a file, "
                                         r"pass crustmesh.read_points\(path\)"):
        crustmesh.reconstruct(path)
