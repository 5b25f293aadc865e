"""Fixtures for the quality tests: the shared data meshes (on top of ``shared_file``).

Until ``crustmesh.io`` lands, `load_mesh` falls back to a tiny reader of the ASCII PLY / OFF / OBJ
files in shared/data (positions and triangles only).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest


def _read_ascii_mesh(path: Path) -> tuple[np.ndarray, np.ndarray]:
    text = path.read_text()
    suffix = path.suffix.lower()
    if suffix == ".obj":
        verts, faces = [], []
        for line in text.splitlines():
            if line.startswith("v "):
                verts.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                idx = [int(tok.split("/")[0]) - 1 for tok in line.split()[1:]]
                faces.extend([idx[0], idx[i], idx[i + 1]] for i in range(1, len(idx) - 1))
        return np.array(verts), np.array(faces, np.int64)
    lines = text.splitlines()
    if suffix == ".off":
        nv, nf = (int(x) for x in lines[1].split()[:2])
        body = lines[2:]
    elif suffix == ".ply":
        end = lines.index("end_header")
        nv = int(next(ln for ln in lines if ln.startswith("element vertex")).split()[-1])
        nf = int(next(ln for ln in lines if ln.startswith("element face")).split()[-1])
        body = lines[end + 1 :]
    else:
        raise ValueError(f"unsupported test mesh {path}")
    verts = np.array([[float(x) for x in ln.split()[:3]] for ln in body[:nv]])
    rows = [ln.split() for ln in body[nv : nv + nf]]
    if any(r[0] != "3" for r in rows):
        raise ValueError(f"{path}: only triangles are supported by the test reader")
    faces = np.array([[int(x) for x in r[1:4]] for r in rows], np.int64)
    return verts, faces


def load_mesh(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Return (vertices, faces) of a shared mesh, through crustmesh.io when it exists."""
    try:
        from crustmesh.io import read_mesh
    except ImportError:
        return _read_ascii_mesh(path)
    mesh = read_mesh(path)
    return mesh.vertices, mesh.faces


@pytest.fixture(scope="session")
def shared_mesh(shared_file):
    """Return a function ``name -> (vertices, faces)`` that skips when the file is missing."""
    cache: dict[str, tuple[np.ndarray, np.ndarray]] = {}

    def get(name: str) -> tuple[np.ndarray, np.ndarray]:
        if name not in cache:
            cache[name] = load_mesh(shared_file(name))
        return cache[name]

    return get
