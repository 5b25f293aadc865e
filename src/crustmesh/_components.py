"""Connected pieces of a triangle mesh, vertices sharing a face being connected."""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components


def vertex_components(n: int, faces: np.ndarray) -> np.ndarray:
    """Return the (N,) connected-component label of each of `n` vertices of `faces` (K, 3).

    A vertex in no face is a component of its own.
    """
    graph = coo_matrix(
        (np.ones(2 * len(faces)), (np.repeat(faces[:, 0], 2), faces[:, 1:].ravel())), shape=(n, n)
    )
    return connected_components(graph, directed=False)[1]
