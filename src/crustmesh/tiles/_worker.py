"""One tile's work: gather its core and halo, triangulate, certify, grow, keep what it owns."""

from __future__ import annotations

import logging
import resource
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._memory import estimate_peak
from ..delaunay import delaunay_tetrahedra
from ..errors import MemoryLimitError
from ..methods import cocone_triangles
from ..poles import compute_poles
from ._certify import SLACK_ABS, SLACK_REL, certify_stars

__all__ = ["TileSpec", "TileSummary", "run_tile"]

logger = logging.getLogger(__name__)

#: First halo width, in median nearest-neighbour spacings of the core.
HALO_SPACINGS = 4.0
#: Safety stop: a region that failed this often is grown to the whole cloud's box.
MAX_ROUNDS = 12
#: Per-vertex data a tile returns for its core (the whole run's ``vertex_data`` of the cocone).
VERTEX_FIELDS = ("pole_vector", "polar_radius", "pole_positive", "pole_negative", "on_hull")
_SPACING_SAMPLE = 4000


@dataclass(frozen=True)
class TileSpec:
    """What a worker needs to compute one tile (small: no point arrays travel in it).

    Attributes
    ----------
    number : int
        The tile's number t, from 0.
    points_path, rows_path : str
        ``.npy`` files of the points (N, 3) float64 in working coordinates, in tile order, and
        of their rows in the input (N,) int64; read memory-mapped, slice by slice.
    out_path : str
        ``.npz`` file the worker writes the tile's result to.
    offsets : (T + 1,) ndarray of int64
        Core ranges in the files: tile u's core is ``[offsets[u], offsets[u + 1])``.
    lower, upper : (T, 3) ndarray of float64
        The cores' boxes.
    bounds : (2, 3) ndarray of float64
        The cloud's bounding box G.
    hull_points : (H, 3) ndarray of float64
        Vertices of the cloud's convex hull.
    hull_facets : (F, 3) ndarray of int64
        Triangles of the cloud's convex hull as input rows, each row sorted.
    hull_positions : (H,) ndarray of int64
        Their rows in the files.
    backend : str
        Delaunay backend.
    memory : int or None
        Bytes one tile may use (a worker slot's share), None for no limit.
    """

    number: int
    points_path: str
    rows_path: str
    out_path: str
    offsets: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    bounds: np.ndarray
    hull_points: np.ndarray
    hull_facets: np.ndarray
    hull_positions: np.ndarray
    backend: str = "auto"
    memory: int | None = None

    @property
    def core_box(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper corner of this tile's core."""
        return self.lower[self.number], self.upper[self.number]


@dataclass(frozen=True)
class TileSummary:
    """What a finished tile reports back to the driver (its arrays are in `out_path`).

    Attributes
    ----------
    number : int
        The tile's number.
    n_core, n_points : int
        Points of its core, and of its core and halo in the last round.
    rounds : int
        Triangulations computed: 1 when the first halo certified the core.
    n_queried : int
        Balls reaching beyond the region whose emptiness was checked against other tiles.
    lower, upper : (3,) ndarray of float64
        The region (core and halo) of the last round, working coordinates.
    n_faces : int
        Candidate triangles the tile owns.
    seconds : float
        Wall-clock time of the tile.
    peak_rss : int
        Peak resident memory of the worker process so far, bytes.
    """

    number: int
    n_core: int
    n_points: int
    rounds: int
    n_queried: int
    lower: np.ndarray
    upper: np.ndarray
    n_faces: int
    seconds: float
    peak_rss: int


def run_tile(spec: TileSpec) -> TileSummary:
    """Compute the cocone candidates a tile owns, certified to be the whole cloud's.

    The tile owns a triangle when its core holds the triangle's lowest-numbered vertex (input
    rows), so every triangle has exactly one owner. The owned triangles and their vertices'
    pole vectors are the whole cloud's when the stars of all the vertices of the Delaunay facets
    the tile owns are certified (`certify_stars`): then each owned facet, its dual Voronoi edge
    and the pole vectors of its vertices are the whole triangulation's, and so is the cocone's
    test. The tile holds every point of its region, its core's box grown by a halo of
    `HALO_SPACINGS` spacings at first; a ball of a failing star that reaches beyond it is checked
    against the points of the other tiles it meets (the huge empty balls outside a convex part
    pass). The cloud's hull vertices beyond a hull facet of the tile that is not the cloud's
    join the halo; while a ball holds a point or a tetrahedron is flat, the halo's width
    doubles. Then the tile is computed again; once it held half the cloud, with the whole cloud.
    After `MAX_ROUNDS` the region is the whole cloud's box.

    Parameters
    ----------
    spec : TileSpec

    Returns
    -------
    TileSummary
        The arrays go to ``spec.out_path``: "faces" (K, 3) int64 input rows ascending per row;
        "rows" (C,) the core's input rows; `VERTEX_FIELDS` for them; "n_duplicates" and
        "n_tetrahedra" (owned finite tetrahedra: lowest vertex in the core).
    """
    started = time.perf_counter()
    points = np.load(spec.points_path, mmap_mode="r")
    rows_file = np.load(spec.rows_path, mmap_mode="r")
    begin, end = int(spec.offsets[spec.number]), int(spec.offsets[spec.number + 1])
    core_lo, core_hi = spec.core_box
    g_lo, g_hi = spec.bounds
    width = HALO_SPACINGS * _spacing(np.asarray(points[begin:end]))
    lo, hi = np.maximum(core_lo - width, g_lo), np.minimum(core_hi + width, g_hi)
    extra = np.empty(0, dtype=np.int64)  # file positions of the cloud's hull vertices taken in
    n_queried = 0
    for rounds in range(1, MAX_ROUNDS + 2):
        if rounds > MAX_ROUNDS:
            lo, hi = g_lo, g_hi
        whole = bool((lo <= g_lo).all() and (hi >= g_hi).all())
        positions = _gather(spec, points, rows_file, lo, hi, extra)
        _check_memory(spec, len(positions), rounds)
        local = np.ascontiguousarray(points[positions])
        rows = np.asarray(rows_file[positions])
        core = (positions >= begin) & (positions < end)
        tri = delaunay_tetrahedra(local, backend=spec.backend)
        poles = compute_poles(tri, second=False)
        faces = cocone_triangles(tri, poles)
        tets = tri.tetrahedra
        if whole:
            break
        hull_facets = tri.hull_facets
        cert = certify_stars(local, tets, hull_facets, _required(tets, core, tri.vertex_map),
                             (lo, hi), (g_lo, g_hi), spec.hull_facets, rows)
        if cert.ok:
            break
        n_queried += len(cert.balls)
        holding = _any_point_in(spec, points, cert.centres, cert.radii, lo, hi)
        if not (holding or len(cert.facets) or cert.flat):
            break  # every ball reaching beyond the region is empty of the cloud's points
        logger.debug("tile %d round %d: %d stars uncertified%s", spec.number, rounds,
                     int(cert.failed.sum()), ", a ball holds points" if holding else "")
        tri.release()
        beyond = np.empty(0, dtype=np.int64)
        if len(cert.facets):  # the cloud's hull vertices beyond them make the tile's hull right
            beyond = np.setdiff1d(spec.hull_positions[_beyond(local, hull_facets[cert.facets],
                                                              spec.hull_points)], positions)
            extra = np.union1d(extra, beyond)
        grown_lo, grown_hi = lo, hi
        if holding or cert.flat or not len(beyond):
            margin = 2.0 * np.maximum(core_lo - lo, hi - core_hi).max()
            grown_lo, grown_hi = core_lo - margin, core_hi + margin
        lo, hi = np.maximum(grown_lo, g_lo), np.minimum(grown_hi, g_hi)
        if len(positions) > spec.offsets[-1] // 2:  # at half the cloud, the whole costs no more
            lo, hi = g_lo, g_hi
    owned = core[faces[:, 0]]  # vertex rows ascend with the local order: column 0 is lowest
    faces = faces[owned]
    n_tetrahedra = int(core[tets.min(axis=1)].sum())
    mine = np.flatnonzero(core)
    vertex = {name: getattr(poles, _POLE_ATTRIBUTES[name])[mine] for name in VERTEX_FIELDS}
    n_duplicates = int((tri.vertex_map[mine] != mine).sum())
    out = Path(spec.out_path)
    partial = out.with_name(out.stem + ".partial.npz")
    np.savez(partial, faces=rows[faces], rows=rows[mine], n_duplicates=n_duplicates,
             n_tetrahedra=n_tetrahedra, **vertex)
    partial.replace(out)  # a retried tile never leaves a half-written result behind
    tri.release()
    return TileSummary(
        number=spec.number, n_core=end - begin, n_points=len(local), rounds=rounds,
        n_queried=n_queried, lower=lo, upper=hi, n_faces=len(faces),
        seconds=time.perf_counter() - started,
        peak_rss=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
    )


def _beyond(points: np.ndarray, facets: np.ndarray, hull_points: np.ndarray) -> np.ndarray:
    """(H,) bool: the cloud's hull vertices strictly beyond the plane of one of `facets`."""
    hit = np.zeros(len(hull_points), dtype=bool)
    for start in range(0, len(facets), 512):
        f = facets[start : start + 512]
        a, b, c = points[f[:, 0]], points[f[:, 1]], points[f[:, 2]]
        normal = np.cross(b - a, c - a)
        hit |= (hull_points @ normal.T - np.einsum("ij,ij->i", a, normal) > 0).any(axis=1)
    return hit


def _check_memory(spec: TileSpec, n_points: int, rounds: int) -> None:
    """Refuse to triangulate more points than the tile's memory holds."""
    needed = estimate_peak(n_points, "cocone")
    if spec.memory is not None and needed > spec.memory:
        raise MemoryLimitError(
            f"tile {spec.number} needs {n_points:,} points (core and halo, round {rounds}) to "
            f"certify its core, about {needed / 1e9:.1f} GB, but a worker slot has "
            f"{spec.memory / 1e9:.1f} GB: the Voronoi cells of its samples reach that far "
            "(closed objects: across the object); use workers with more memory"
        )


def _any_point_in(spec: TileSpec, points, centres: np.ndarray, radii: np.ndarray,
                  lo: np.ndarray, hi: np.ndarray) -> bool:
    """Return True when a ball (b, 3), (b,) holds a point of the cloud strictly inside.

    Reads, one at a time, the cores whose boxes the balls meet and that reach out of the region
    [lo, hi], and queries their points outside it through a k-d tree (the tile's own points lie
    in no ball of its Delaunay triangulation); stops at the first point found.
    """
    from scipy.spatial import cKDTree

    inner = radii * (1 - SLACK_REL) - SLACK_ABS
    outside = ~((spec.lower >= lo).all(axis=1) & (spec.upper <= hi).all(axis=1))
    for u in np.flatnonzero(outside):
        gap = np.maximum(np.maximum(spec.lower[u] - centres, centres - spec.upper[u]), 0.0)
        meets = np.flatnonzero(np.einsum("ij,ij->i", gap, gap) < inner * inner)
        if not len(meets):
            continue
        a, b = int(spec.offsets[u]), int(spec.offsets[u + 1])
        chunk = np.asarray(points[a:b])
        chunk = chunk[~((chunk >= lo) & (chunk <= hi)).all(axis=1)]
        if not len(chunk):
            continue
        distance, _ = cKDTree(chunk).query(centres[meets], k=1,
                                           distance_upper_bound=float(inner[meets].max()))
        if (distance < inner[meets]).any():
            return True
    return False


_POLE_ATTRIBUTES = {"pole_vector": "vectors", "polar_radius": "radii",
                    "pole_positive": "positive", "pole_negative": "negative",
                    "on_hull": "on_hull"}


def _required(tets: np.ndarray, core: np.ndarray, vertex_map: np.ndarray) -> np.ndarray:
    """(n,) bool: the core's samples and every vertex of a Delaunay facet the tile owns.

    The cocone tests a facet with the pole vectors of its three vertices, so a facet the tile
    owns is decided as in the whole cloud when those three stars are certified. A tetrahedron
    whose lowest vertex is in the core gives three owned facets (those through that vertex,
    which cover its four vertices); one whose second-lowest vertex is, the facet opposite the
    lowest.
    """
    required = core & (vertex_map == np.arange(len(core)))
    ranked = np.sort(tets, axis=1)
    required[ranked[core[ranked[:, 0]]].ravel()] = True
    required[ranked[core[ranked[:, 1]], 1:].ravel()] = True
    return required


def _spacing(core: np.ndarray) -> float:
    """Median nearest-neighbour distance in `core` (N, 3), from up to a few thousand samples."""
    from scipy.spatial import cKDTree

    if len(core) < 2:
        return float(np.ptp(core, axis=0).max()) if len(core) else 0.0
    pick = np.random.default_rng(0).choice(len(core), min(len(core), _SPACING_SAMPLE),
                                           replace=False)
    distance, _ = cKDTree(core).query(core[pick], k=2)
    return float(np.median(distance[:, 1]))


def _gather(spec: TileSpec, points, rows_file, lo: np.ndarray, hi: np.ndarray,
            extra: np.ndarray) -> np.ndarray:
    """File positions of every point inside [lo, hi] and of `extra`, in input-row order.

    Reads only the cores whose boxes meet the region. Input-row order makes the first copy of
    a duplicate, and the lowest vertex of a triangle, the same here as in the whole cloud.
    """
    parts = [extra]
    meets = (spec.lower <= hi).all(axis=1) & (spec.upper >= lo).all(axis=1)
    for u in np.flatnonzero(meets):
        a, b = int(spec.offsets[u]), int(spec.offsets[u + 1])
        if u == spec.number:
            parts.append(np.arange(a, b))
            continue
        chunk = np.asarray(points[a:b])
        parts.append(a + np.flatnonzero(((chunk >= lo) & (chunk <= hi)).all(axis=1)))
    positions = np.unique(np.concatenate(parts))
    return positions[np.argsort(np.asarray(rows_file[positions]), kind="stable")]
