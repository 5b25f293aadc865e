"""Fixtures for the I/O tests: small meshes and an LZF compressor to build PCD files."""

from __future__ import annotations

import numpy as np
import pytest

from crustmesh import Mesh


@pytest.fixture(scope="session")
def lzf():
    """liblzf's compressor ``bytes -> bytes`` (python-lzf), as PCL writes binary_compressed."""
    import lzf

    return lambda data: lzf.compress(data, 2 * len(data) + 16)


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)


@pytest.fixture
def tetra() -> Mesh:
    """A closed tetrahedron with awkward coordinates (not exactly representable in text)."""
    vertices = np.array(
        [[0.1, 0.2, 0.3], [1.0 / 3.0, -2.5e-7, 0.0], [-1e10, 7.0, 2.0 / 7.0], [np.pi, np.e, -0.0]]
    )
    faces = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    return Mesh(vertices, faces)


@pytest.fixture
def random_mesh(rng) -> Mesh:
    """200 random vertices, 300 random triangles, normals and other per-element data."""
    vertices = rng.normal(size=(200, 3))
    faces = np.array([rng.choice(200, 3, replace=False) for _ in range(300)])
    normals = rng.normal(size=(200, 3))
    vertex_data = {
        "normal": normals,
        "polar_radius": rng.random((200, 2)),
        "label": rng.integers(0, 5, 200).astype(np.int32),
        "weight": rng.random(200).astype(np.float32),
    }
    face_data = {"quality": rng.random(300)}
    return Mesh(vertices, faces, vertex_data=vertex_data, face_data=face_data)


_FUZZ_CASES = pytest.StashKey[list]()


@pytest.fixture(scope="session")
def fuzz_cases(request) -> list:
    """A one-item list counting the generated cases run by the fuzz tests of this session."""
    return request.config.stash.setdefault(_FUZZ_CASES, [0])


def pytest_terminal_summary(terminalreporter, exitstatus, config) -> None:
    """Report how many generated cases the fuzz tests ran (issue 13 asks for the count)."""
    count = config.stash.get(_FUZZ_CASES, [0])[0]
    if count:
        terminalreporter.write_line(f"fuzz: {count} generated I/O cases ran (tests/io)")
