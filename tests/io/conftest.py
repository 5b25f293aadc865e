"""Fixtures for the I/O tests: small meshes and an LZF compressor to build PCD files."""

from __future__ import annotations

import numpy as np
import pytest

from crustmesh import Mesh


def lzf_compress(data: bytes) -> bytes:
    """A small greedy LZF compressor (test helper; the library only decompresses).

    Emits back references (including overlapping ones for runs) wherever a 3-byte prefix was
    seen within the last 8192 bytes, literal runs of up to 32 bytes otherwise.
    """
    out = bytearray()
    literal = bytearray()
    table: dict[bytes, int] = {}
    i = 0
    n = len(data)

    def flush() -> None:
        for start in range(0, len(literal), 32):
            chunk = literal[start:start + 32]
            out.append(len(chunk) - 1)
            out.extend(chunk)
        literal.clear()

    while i < n:
        key = data[i:i + 3]
        ref = table.get(key) if len(key) == 3 else None
        table[key] = i
        if ref is not None and 0 < i - ref <= 8192:
            length = 0
            while i + length < n and length < 264 and data[ref + length] == data[i + length]:
                length += 1
            if length >= 3:
                flush()
                distance = i - ref - 1
                code = length - 2
                if code < 7:
                    out.append((code << 5) | (distance >> 8))
                else:
                    out.append((7 << 5) | (distance >> 8))
                    out.append(code - 7)
                out.append(distance & 0xFF)
                i += length
                continue
        literal.append(data[i])
        i += 1
    flush()
    return bytes(out)


@pytest.fixture(scope="session")
def lzf():
    """The test LZF compressor ``bytes -> bytes``."""
    return lzf_compress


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
