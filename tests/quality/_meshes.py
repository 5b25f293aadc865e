"""Small meshes with known topology, built from scratch for the quality tests."""

from __future__ import annotations

import numpy as np


def cube() -> tuple[np.ndarray, np.ndarray]:
    """Unit cube [0, 1]^3, 8 vertices, 12 outward-oriented triangles."""
    v = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    # index = 4x + 2y + z
    quads = [
        (0, 1, 3, 2),  # x = 0, normal -x
        (4, 6, 7, 5),  # x = 1, normal +x
        (0, 4, 5, 1),  # y = 0, normal -y
        (2, 3, 7, 6),  # y = 1, normal +y
        (0, 2, 6, 4),  # z = 0, normal -z
        (1, 5, 7, 3),  # z = 1, normal +z
    ]
    f = []
    for a, b, c, d in quads:
        f += [(a, b, c), (a, c, d)]
    return v, np.array(f, np.int64)


def tetrahedron() -> tuple[np.ndarray, np.ndarray]:
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    f = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]], np.int64)
    return v, f


def torus(n_major: int = 24, n_minor: int = 12, major: float = 2.0, minor: float = 0.5):
    """Parametric torus grid, outward oriented: V = n_major * n_minor, F = 2 V."""
    i, j = np.meshgrid(np.arange(n_major), np.arange(n_minor), indexing="ij")
    u = 2 * np.pi * i / n_major
    w = 2 * np.pi * j / n_minor
    r = major + minor * np.cos(w)
    v = np.stack([r * np.cos(u), r * np.sin(u), minor * np.sin(w)], -1).reshape(-1, 3)
    a = i * n_minor + j
    b = ((i + 1) % n_major) * n_minor + j
    c = ((i + 1) % n_major) * n_minor + (j + 1) % n_minor
    d = i * n_minor + (j + 1) % n_minor
    f = np.concatenate(
        [np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)]
    )
    return v, f.astype(np.int64)


def open_square() -> tuple[np.ndarray, np.ndarray]:
    v = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    return v, np.array([[0, 1, 2], [0, 2, 3]], np.int64)


def grid(nx: int, ny: int) -> tuple[np.ndarray, np.ndarray]:
    """Flat nx-by-ny grid of unit squares in z = 0, two triangles each, normals +z."""
    x, y = np.meshgrid(np.arange(nx + 1), np.arange(ny + 1), indexing="ij")
    v = np.stack([x, y, np.zeros_like(x)], -1).reshape(-1, 3).astype(float)
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    a = i * (ny + 1) + j
    b = (i + 1) * (ny + 1) + j
    c = (i + 1) * (ny + 1) + j + 1
    d = i * (ny + 1) + j + 1
    f = np.concatenate(
        [np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)]
    )
    return v, f.astype(np.int64)


def double_cone(n: int = 6) -> tuple[np.ndarray, np.ndarray]:
    """Two closed cones (each a pyramid over an n-gon) touching at their common apex, vertex 0."""
    ang = 2 * np.pi * np.arange(n) / n
    ring = np.stack([np.cos(ang), np.sin(ang), np.zeros(n)], -1)
    v = np.concatenate(
        [[[0.0, 0.0, 0.0]], ring + [0, 0, 1], ring - [0, 0, 1], [[0, 0, 1]], [[0, 0, -1]]]
    )
    top = 1 + np.arange(n)
    bot = 1 + n + np.arange(n)
    ct, cb = 2 * n + 1, 2 * n + 2
    f = []
    for k in range(n):
        a, b = top[k], top[(k + 1) % n]
        f += [(0, b, a), (ct, a, b)]
        a, b = bot[k], bot[(k + 1) % n]
        f += [(0, a, b), (cb, b, a)]
    return v, np.array(f, np.int64)


def icosahedron() -> tuple[np.ndarray, np.ndarray]:
    """Unit-circumradius regular icosahedron, outward oriented."""
    t = (1 + 5**0.5) / 2
    v = np.array(
        [
            [-1, t, 0],
            [1, t, 0],
            [-1, -t, 0],
            [1, -t, 0],
            [0, -1, t],
            [0, 1, t],
            [0, -1, -t],
            [0, 1, -t],
            [t, 0, -1],
            [t, 0, 1],
            [-t, 0, -1],
            [-t, 0, 1],
        ],
        float,
    )
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    f = np.array(
        [
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ],
        np.int64,
    )
    return v, f


def icosphere(subdivisions: int, radius: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Icosahedron subdivided `subdivisions` times (each triangle into 4), projected on a sphere."""
    v, f = icosahedron()
    verts = list(v)
    for _ in range(subdivisions):
        cache: dict[tuple[int, int], int] = {}

        def mid(a: int, b: int, cache: dict = cache) -> int:
            key = (min(a, b), max(a, b))
            if key not in cache:
                p = (verts[a] + verts[b]) / 2
                verts.append(p / np.linalg.norm(p))
                cache[key] = len(verts) - 1
            return cache[key]

        nf = []
        for a, b, c in f:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = np.array(nf, np.int64)
    return radius * np.array(verts), f
