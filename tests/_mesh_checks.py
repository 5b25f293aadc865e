"""Checks any test can run on a mesh it produced (importable: ``tests/`` is on ``sys.path``)."""

from __future__ import annotations

import numpy as np

from crustmesh.quality import self_intersections


def assert_no_self_intersections(vertices, faces, source=None, *, patches_only=False):
    """Assert that no two of `faces` (K, 3) cross, as CGAL counts it (`self_intersections`).

    `source` (K,) is the filter's origin of each face (`FilterResult.source`, -1 for a
    hole-filling patch); when given, the message says how many crossing pairs involve a patch.
    With `patches_only` (needs `source`), only crossings that involve a patch fail: for input
    faces that cross each other already.
    """
    faces = np.asarray(faces)
    pairs = self_intersections(vertices, faces)
    if patches_only:
        pairs = pairs[(np.asarray(source)[pairs] < 0).any(axis=1)]
    if len(pairs) == 0:
        return
    message = f"{len(pairs)} pairs of faces intersect, e.g. {pairs[:5].tolist()}"
    if source is not None:
        patch = np.asarray(source)[pairs] < 0
        message += (
            f"; {int(patch.any(axis=1).sum())} involve a hole-filling patch face, "
            f"{int(patch.all(axis=1).sum())} are between two patch faces"
        )
    raise AssertionError(message)
