"""Scale and position: run the geometry on O(1) coordinates and map the results back exactly.

The algorithms are invariant under translation and uniform scaling, floating point is not:
circumcentres of points at 1e150 overflow, squared distances at 1e-150 underflow to zero, and
georeferenced scans (a 1e7 offset with millimetre detail) lose their detail in every
subtraction that does not start from a nearby origin. `reconstruct` therefore translates the
samples and multiplies them by a power of two so that the largest extent lies in [0.5, 1).
Both are exact: multiplying by a power of two (`numpy.ldexp`) unless it leaves the normal range,
and the translation because, per axis, it is either 0 (the coordinates already lie within twice
the axis's extent of 0) or the midpoint m of coordinates that all lie in [m / 2, 2 m], whose
differences from m are exact (Sterbenz's lemma). So the working samples are an exact similarity
of the input: every exact predicate decides as it would on the input, and a mesh without
crossing faces in working coordinates has none in the input's (a rounded translation could
turn exactly coplanar input faces, as on a CAD part's planar sides, into folds that do cross).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._mesh import Mesh
from .errors import DegenerateInputError

__all__ = ["Frame", "LENGTH_DATA", "POSITION_DATA", "require_faces"]

#: ``vertex_data`` entries holding positions (mapped back by scale and translation).
POSITION_DATA = ("pole_positive", "pole_negative")
#: ``vertex_data`` entries holding lengths (mapped back by scale only). Every other entry is
#: dimensionless (flags, unit pole vectors, indices) and is left as it is.
LENGTH_DATA = ("polar_radius", "lfs_bound", "radius")


@dataclass(frozen=True)
class Frame:
    """The similarity taking input coordinates to working ones: ``(x - centre) * 2**exponent``.

    Attributes
    ----------
    centre : (3,) ndarray of float64
        The translation, in input units: per axis 0 or the bounding box's midpoint (see the
        module notes), so that ``x - centre`` is exact.
    exponent : int
        Working coordinates are input coordinates, minus `centre`, times ``2**exponent``.

    Examples
    --------
    >>> import numpy as np
    >>> frame = Frame.of(np.array([[1e7, 0, 0], [1e7 + 3, 1, 2]]))
    >>> frame.exponent, frame.centre.tolist(), frame.forward(np.array([[1e7 + 3, 1, 2]])).tolist()
    (-2, [10000001.5, 0.0, 0.0], [[0.375, 0.25, 0.5]])
    """

    centre: np.ndarray
    exponent: int

    @classmethod
    def of(cls, points: np.ndarray) -> Frame:
        """Return the exact frame taking `points` (N, 3) near 0, largest extent in [0.5, 1).

        Points that all coincide get the identity frame (the triangulation says what is wrong).

        Raises
        ------
        DegenerateInputError
            If the points' extent exceeds the float range.
        """
        lo, hi = points.min(axis=0), points.max(axis=0)
        # Halves first: hi - lo and hi + lo overflow for coordinates near the float limit.
        half_extent = float((hi / 2 - lo / 2).max())
        if half_extent == 0:
            return cls(centre=np.zeros(3), exponent=0)
        if not np.isfinite(half_extent):
            raise DegenerateInputError("points span more than the float64 range")
        _, exp = np.frexp(half_extent)  # half_extent = m * 2**exp, m in [0.5, 1)
        middle = lo / 2 + hi / 2
        # x - middle is exact for every x in [lo, hi] when lo >= hi / 2 > 0 (or the mirror image):
        # then middle / 2 <= x <= 2 middle. Elsewhere |x| < 2 (hi - lo) already.
        far = ((lo > 0) & (lo >= hi / 2)) | ((hi < 0) & (hi <= lo / 2))
        return cls(centre=np.where(far, middle, 0.0), exponent=-int(exp) - 1)

    def forward(self, points: np.ndarray) -> np.ndarray:
        """Return `points` (N, 3) in working coordinates (C-contiguous float64)."""
        return np.ascontiguousarray(np.ldexp(points - self.centre, self.exponent))

    def positions_back(self, values: np.ndarray) -> np.ndarray:
        """Return working positions (..., 3) in input coordinates (NaN stays NaN)."""
        return np.ldexp(values, -self.exponent) + self.centre

    def lengths_back(self, values: np.ndarray) -> np.ndarray:
        """Return working lengths (any shape) in input units (NaN and inf stay as they are)."""
        return np.ldexp(values, -self.exponent)

    def mesh_back(self, mesh: Mesh, vertices: np.ndarray | None = None) -> Mesh:
        """Map `mesh` (and its ``medial_axis``) back to input coordinates, in place.

        Parameters
        ----------
        mesh : Mesh
            A result computed in working coordinates.
        vertices : (N, 3) ndarray of float64, optional
            The input rows the mesh's vertices are (the crust's vertices are the samples): used
            as they are instead of mapping the working vertices back, which rounds after a
            translation. Default: map ``mesh.vertices`` back.

        Returns
        -------
        Mesh
            `mesh`, with vertices, `POSITION_DATA` and `LENGTH_DATA` in input units.
        """
        mesh.vertices = self.positions_back(mesh.vertices) if vertices is None else vertices
        for key in POSITION_DATA:
            if key in mesh.vertex_data:
                mesh.vertex_data[key] = self.positions_back(mesh.vertex_data[key])
        for key in LENGTH_DATA:
            if key in mesh.vertex_data:
                mesh.vertex_data[key] = self.lengths_back(mesh.vertex_data[key])
        if mesh.medial_axis is not None:
            self.mesh_back(mesh.medial_axis)
        return mesh


def require_faces(mesh: Mesh) -> Mesh:
    """Return `mesh` if it has faces; otherwise raise a DegenerateInputError saying why.

    Raises
    ------
    DegenerateInputError
        If ``mesh.faces`` is empty; the message carries the counts and the diagnostics'
        warnings.
    """
    if len(mesh.faces):
        return mesh
    d = mesh.diagnostics
    reason = ""
    if d is not None:
        counts = {
            "points": d.n_points, "duplicates": d.n_duplicates, "poles": d.n_poles,
            "bad poles": d.n_bad_poles, "candidate triangles": d.n_candidates,
        }
        reason = ", ".join(f"{k} {v}" for k, v in counts.items() if v is not None)
        if d.removed:
            reason += "; the filter removed " + ", ".join(
                f"{v} ({k})" for k, v in d.removed.items())
        if d.warnings:
            reason += "; " + "; ".join(d.warnings)
    method = d.method if d is not None else "the reconstruction"
    raise DegenerateInputError(
        f"{method} produced no faces ({reason}): the points do not sample a surface this "
        "method resolves (flat, too sparse or too noisy)"
    )
