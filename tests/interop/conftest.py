"""Shared inputs of the interop tests: a sphere sample and its crust."""

from __future__ import annotations

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets


@pytest.fixture(scope="module")
def sphere():
    return datasets.sphere(3000, rng=0)


@pytest.fixture(scope="module")
def sphere_mesh(sphere):
    """The crust of the sample, with a colour and a normal per vertex as a scan would carry."""
    mesh = crustmesh.reconstruct(sphere.points)
    rng = np.random.default_rng(5)
    mesh.vertex_data["color"] = rng.integers(0, 256, (mesh.n_vertices, 3)).astype(np.uint8)
    mesh.vertex_data["normal"] = sphere.normals
    return mesh
