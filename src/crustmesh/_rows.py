"""Lexicographic order of the rows of small non-negative integer arrays (faces, edges)."""

from __future__ import annotations

import numpy as np


def lexsorted_rows(rows: np.ndarray, *, in_place: bool = False) -> np.ndarray:
    """Return the rows of `rows` in lexicographic order (first column first).

    Parameters
    ----------
    rows : (K, W) ndarray of int64
        Non-negative integers (vertex indices).
    in_place : bool
        Sort `rows` itself (a C-contiguous int64 array) and return it: no (K, W) copy, which
        the tiled runner's union of all candidates cannot spare. Default: False.

    Returns
    -------
    (K, W) ndarray of int64
        The same rows, sorted.

    Notes
    -----
    When ``(max + 1) ** W`` fits in an int64, each row is packed into one integer (its digits
    in base ``max + 1``), the integers are sorted and unpacked: measured on 3M shuffled
    candidate triangles of a 1M torus, 0.2 s of CPU against 5.4 s for `numpy.lexsort` over the
    columns. Otherwise `numpy.lexsort`.
    """
    if len(rows) == 0:
        return rows
    base = int(rows.max()) + 1
    width = rows.shape[1]
    if base**width >= 2**63:
        order = np.lexsort(rows.T[::-1])
        if not in_place:
            return rows[order]
        for column in rows.T:
            column[:] = column[order]
        return rows
    key = np.zeros(len(rows), dtype=np.int64)
    for column in rows.T:
        key *= base
        key += column
    key.sort()
    out = rows if in_place else np.empty((len(rows), width), dtype=np.int64)
    digit = np.empty_like(key)
    for j in range(width - 1, -1, -1):
        np.divmod(key, base, out=(key, digit))
        out[:, j] = digit
    return out
