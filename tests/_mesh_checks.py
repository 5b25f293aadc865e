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


#: The issue's floor on the default path's triangles: their 1st-percentile smallest angle, degrees
#: (the crust of uniform random samples gives 3-4 there, of scans 12-16), on meshes of at least
#: `ANGLE_FLOOR_FACES` faces (a percentile of a few faces says little).
ANGLE_FLOOR_DEG = 1.0
ANGLE_FLOOR_FACES = 1000


def default_path_problems(vertices, faces) -> list[str]:
    """What a solid modeller or mesher would refuse in a mesh of the default path.

    Returns one message per problem: faces that cross (CGAL), zero-area faces, and a
    1st-percentile smallest angle under `ANGLE_FLOOR_DEG`.
    """
    from crustmesh.quality import face_quality

    faces = np.asarray(faces)
    if not len(faces):
        return []
    problems = []
    pairs = self_intersections(vertices, faces)
    if len(pairs):
        problems.append(f"{len(pairs)} pairs of faces cross, e.g. {pairs[:3].tolist()}")
    quality = face_quality(vertices, faces)
    n_zero = int(np.count_nonzero(quality["zero_area"]))
    if n_zero:
        problems.append(f"{n_zero} zero-area faces")
    if len(faces) >= ANGLE_FLOOR_FACES:
        p1 = float(np.nanpercentile(quality["min_angle_deg"], 1))
        if p1 < ANGLE_FLOOR_DEG:
            problems.append(f"1st-percentile smallest angle {p1:.2f} degrees")
    return problems
