"""`recover_creases`: edge flips that bring a mesh's edges back onto the sharp creases.

At a sharp crease the crust's triangles can be chords: an edge joins samples on the two sides
of the crease and the surface cuts the corner. Flipping the interior edge (a, b) of the faces
(a, b, c), (b, a, d) to (c, d) changes the dihedral angles at that edge and at the four sides
of the quad only; the pass takes a flip when it lowers the total absolute mean curvature, the
sum over edges of length x absolute dihedral angle (Dyn, Hormann, Kim & Levin 2001), by more than a
bend of `min_turn_deg` along the flipped edge would, best gain first, until no flip passes.
A flip is refused when the edge (c, d) is in the mesh already, when a new face's smallest
angle falls below ``min(min_angle_deg, the old faces' smallest angle)``, or when a new face
crosses the other or any face of the mesh (exact predicates, CGAL's definition of a
self-intersection; a uniform grid of the faces finds the ones near the quad). Flips keep the
vertices, the face count, the orientation, manifoldness, the boundary and so the topology.

Measured (native pass after the default filter, ``min_turn_deg`` about 1.15, i.e. 0.02 rad):

- fandisk.off's vertices: largest distance to the true mesh from 1.43% to 0.65% of the
  diagonal (result to truth; 0.57% to 0.42% truth to result), 258 flips, 0.1 CPU s, the 1st
  percentile of the smallest angle from 32.8 to 26.8 degrees; the faces left farther than 0.5%
  are four (39 before), next to a crease whose right edge a single flip cannot reach.
- uniform samples of sharp shapes (`benchmarks/bench_sharp_shapes.py` cube, wedge30, lblock,
  cylinder, tri60 at 3k and 10k, two seeds): the largest distance fell in 12 of 20 runs, rose
  in one (tri60 3k: 1.81 to 1.83%); the topology cannot change.
- smooth shapes (`crustmesh.datasets` at 3k and 30k): no flip on the sphere; on the torus and
  the knot the criterion aligns edges with the principal curvature directions (500-7,600
  flips): the knot at 3k moves from 0.95% to 0.73% of the diagonal, the torus from 0.29% to
  0.31%, the 1st percentile of the smallest angle drops by up to 1.5 degrees. That is why the
  pass is not part of `filter_crust`; `crustmesh.reconstruct` runs it after the filter with
  ``creases=True``, which ``method="auto"`` chooses for samples that look creased.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_faces, as_points
from ..delaunay import require_native
from ..errors import InputError
from ..quality import mesh_topology

__all__ = ["CreaseFlips", "recover_creases"]


@dataclass(frozen=True, repr=False)
class CreaseFlips:
    """What `recover_creases` did.

    Attributes
    ----------
    faces : (F, 3) ndarray of int64
        The input's rows, the flipped ones rewritten (same orientation, same count).
    changed : (F,) ndarray of bool
        Rows a flip rewrote.
    n_flips : int
        Flips taken.
    n_crossing : int
        Flips refused because a new face would have crossed a face of the mesh.
    """

    faces: np.ndarray
    changed: np.ndarray
    n_flips: int
    n_crossing: int

    def __repr__(self) -> str:
        return (f"CreaseFlips(faces={len(self.faces)}, flips {self.n_flips}, refused for a "
                f"crossing {self.n_crossing})")


def recover_creases(
    points: ArrayLike,
    faces: ArrayLike,
    *,
    min_turn_deg: float = math.degrees(0.02),
    min_angle_deg: float = 1.0,
) -> CreaseFlips:
    """Flip edges where that lowers the total absolute mean curvature (crease chords).

    Parameters
    ----------
    points : (N, 3) array_like of float
        Vertex coordinates, any units.
    faces : (F, 3) array_like of int
        An oriented 2-manifold triangle set (possibly with boundary) as rows of `points`, no
        face with collinear corners: `filter_crust`'s output, for example.
    min_turn_deg : float
        A flip of the edge (a, b) must lower the total absolute mean curvature (the sum over
        edges of length x absolute dihedral angle in radians) by more than
        ``radians(min_turn_deg) * length(a, b)``; degrees, in (0, 180). Default: about 1.15
        (0.02 radians; see the module notes for the measurements).
    min_angle_deg : float
        The new faces' smallest angle must reach ``min(min_angle_deg, the smallest angle of the
        two faces they replace)``; degrees in [0, 60). Default: 1.

    Returns
    -------
    CreaseFlips

    Raises
    ------
    ValueError
        If a shape is wrong, an index is out of range, an option is outside its range or the
        faces are not an oriented 2-manifold.
    BackendUnavailableError
        If the native module was not built.

    Notes
    -----
    O(F log F): one gain per edge, then a priority queue re-evaluated where a flip changed
    the neighbourhood; the crossing test looks at the faces in the grid cells (one mean edge
    length wide) the new faces overlap.

    References
    ----------
    N. Dyn, K. Hormann, S.-J. Kim, D. Levin, "Optimizing 3D triangulations using discrete
    curvature analysis", Mathematical Methods for Curves and Surfaces, Oslo 2000 (2001).

    Examples
    --------
    >>> import numpy as np
    >>> points = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    >>> recover_creases(points, [[0, 1, 2], [0, 2, 3]]).n_flips  # a flat square: no gain
    0
    """
    pts = as_points(points, min_rows=0)
    tri = as_faces(faces, len(pts))
    if not (0 < float(min_turn_deg) < 180):
        raise InputError(f"min_turn_deg must lie in (0, 180); got {min_turn_deg!r}")
    if not (0 <= float(min_angle_deg) < 60):
        raise InputError(f"min_angle_deg must lie in [0, 60); got {min_angle_deg!r}")
    topo = mesh_topology(tri, len(pts))
    if not (topo.is_manifold and topo.is_oriented):
        raise InputError("recover_creases needs an oriented 2-manifold: the faces have "
                         f"{topo.n_nonmanifold_edges} non-manifold edges, "
                         f"{topo.n_nonmanifold_vertices} non-manifold vertices and "
                         f"{'consistent' if topo.is_oriented else 'inconsistent'} orientation")
    native = require_native("recover_creases")
    out, changed, n_flips, n_crossing = native.recover_creases(
        pts, np.ascontiguousarray(tri), math.radians(float(min_turn_deg)),
        math.radians(float(min_angle_deg)),
    )
    return CreaseFlips(
        faces=np.asarray(out, dtype=np.int64).reshape(-1, 3),
        changed=np.asarray(changed).astype(bool),
        n_flips=int(n_flips),
        n_crossing=int(n_crossing),
    )
