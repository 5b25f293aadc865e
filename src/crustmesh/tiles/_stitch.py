"""Stitch tiles: the union of the triangles they own, and their cores' per-vertex data."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from .._rows import lexsorted_rows
from ..errors import CrustmeshError
from ._worker import VERTEX_FIELDS

__all__ = ["Stitched", "stitch_tiles"]


@dataclass(frozen=True)
class Stitched:
    """The whole cloud's candidate triangles and vertex data, put together from its tiles.

    Attributes
    ----------
    faces : (K, 3) ndarray of int64
        Candidate triangles as input rows, vertices ascending, rows in lexicographic order
        (as `crustmesh.methods.cocone_triangles` gives them for the whole cloud).
    vertex_data : dict of str to ndarray
        `VERTEX_FIELDS`, one row per input point.
    n_duplicates : int
        Input rows merged into an earlier exact copy.
    n_tetrahedra : int
        Finite Delaunay tetrahedra of the whole cloud (each counted by the tile owning it).
    """

    faces: np.ndarray
    vertex_data: dict
    n_duplicates: int
    n_tetrahedra: int


def stitch_tiles(results: Iterable, n_points: int, n_faces: int | None = None) -> Stitched:
    """Put the tiles' results together into the whole cloud's candidates.

    Holds one result at a time besides the union: given `n_faces`, each tile's triangles go
    straight into it, sorted in place afterwards.

    Parameters
    ----------
    results : iterable of mapping
        Each tile's arrays as `crustmesh.tiles.run_tile` writes them ("faces", "rows", the
        `VERTEX_FIELDS`, "n_duplicates", "n_tetrahedra"), e.g. loaded ``.npz`` files.
    n_points : int
        Points N of the whole cloud.
    n_faces : int, optional
        Triangles K over all results (the tiles' ``TileSummary.n_faces``). Default: None, the
        results' triangles are gathered and then joined (twice the memory of the union).

    Returns
    -------
    Stitched

    Raises
    ------
    CrustmeshError
        If a point is in no core or in two, or a triangle is owned by two tiles: the ownership
        rule was broken (a bug, not bad input).
    """
    seen = np.zeros(n_points, dtype=bool)
    vertex_data: dict = {}
    faces, n_duplicates, n_tetrahedra = [], 0, 0
    union = None if n_faces is None else np.empty((n_faces, 3), dtype=np.int64)
    filled = 0
    for result in results:
        rows = np.asarray(result["rows"])
        if seen[rows].any():
            raise CrustmeshError(f"{int(seen[rows].sum())} points are in two tiles' cores")
        seen[rows] = True
        for name in VERTEX_FIELDS:
            values = np.asarray(result[name])
            if name not in vertex_data:
                vertex_data[name] = np.zeros((n_points, *values.shape[1:]), dtype=values.dtype)
            vertex_data[name][rows] = values
        tile_faces = np.asarray(result["faces"], dtype=np.int64).reshape(-1, 3)
        if union is None:
            faces.append(tile_faces)
        else:
            if filled + len(tile_faces) > len(union):
                raise CrustmeshError(f"the tiles hold more than the {n_faces} triangles their "
                                     "summaries reported")
            union[filled : filled + len(tile_faces)] = tile_faces
            filled += len(tile_faces)
        n_duplicates += int(result["n_duplicates"])
        n_tetrahedra += int(result["n_tetrahedra"])
    if not seen.all():
        raise CrustmeshError(f"{int((~seen).sum())} points are in no tile's core")
    if union is None:
        union = np.concatenate(faces) if faces else np.empty((0, 3), dtype=np.int64)
    elif filled < len(union):
        raise CrustmeshError(f"the tiles hold {filled} of the {n_faces} triangles their "
                             "summaries reported")
    union = lexsorted_rows(union, in_place=True)
    repeated = (union[1:] == union[:-1]).all(axis=1)
    if repeated.any():
        raise CrustmeshError(f"{int(repeated.sum())} triangles are owned by two tiles")
    return Stitched(union, vertex_data, n_duplicates, n_tetrahedra)
