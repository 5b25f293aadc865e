"""Connected pieces of a triangle mesh, vertices sharing a face being connected."""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .delaunay import native_module


def vertex_components(n: int, faces: np.ndarray) -> np.ndarray:
    """Return the (N,) connected-component label of each of `n` vertices of `faces` (K, 3).

    A vertex in no face is a component of its own. The labels (int32) are numbered in the order
    of each component's smallest vertex, as SciPy's `connected_components` numbers them.

    Notes
    -----
    Native (a union-find over the faces, O(K + N)) when built; else SciPy's sparse graph
    components, with the same labels: on a 1M-sample torus cocone's 2M faces, 0.05-0.11 s of
    CPU against 0.52-0.66 s (medians of 5 on a loaded machine).
    """
    native = native_module()
    if native is not None:
        rows = np.ascontiguousarray(faces, dtype=np.int64).reshape(-1, 3)
        return np.asarray(native.vertex_components(rows, int(n)))
    graph = coo_matrix(
        (np.ones(2 * len(faces)), (np.repeat(faces[:, 0], 2), faces[:, 1:].ravel())), shape=(n, n)
    )
    return connected_components(graph, directed=False)[1]
