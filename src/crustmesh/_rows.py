"""Orders of small non-negative integers: rows (faces, edges) lexicographically, stable argsorts."""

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


def stable_argsort(values: np.ndarray, bound: int) -> np.ndarray:
    """Return ``np.argsort(values, kind="stable")`` for integers in ``[0, bound)``.

    Parameters
    ----------
    values : (K,) ndarray of int
        Non-negative integers below `bound` (vertex indices).
    bound : int
        An upper bound, exclusive, of `values`.

    Returns
    -------
    (K,) ndarray of int64
        The stable order: equal values keep their positions' order.

    Notes
    -----
    When ``bound * K`` fits in an int64, each value is made distinct by its position (value
    * K + position) and NumPy's default (vectorised) argsort orders those: measured on the
    2M smallest vertices of a 1M-torus cocone's candidates, 0.09 s of CPU against 0.25 s for
    the stable (merge) sort. Otherwise the stable sort itself.
    """
    k = len(values)
    if int(bound) * k >= 2**63:
        return np.argsort(values, kind="stable")
    key = values.astype(np.int64) * k
    key += np.arange(k)
    return np.argsort(key)
