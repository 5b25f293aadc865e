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
from ..methods import COCONE_ANGLE_DEG, cocone_triangles
from ..poles import compute_poles
from ._certify import certify_cocone, known_box

__all__ = ["TileSpec", "TileSummary", "run_tile"]

logger = logging.getLogger(__name__)

#: Halo width around the core's box, in median nearest-neighbour spacings of the core.
HALO_SPACINGS = 6.0
#: Half-width of the first cube of points taken in around a sample the tile cannot certify,
#: in spacings; it doubles each round up to `MAX_CUBE_SPACINGS`.
GROWTH_SPACINGS = 12.0
MAX_CUBE_SPACINGS = 96.0
#: Triangulations a tile computes at most.
MAX_ROUNDS = 6
#: A round of cubes may hold this many points per core point (or `SMALL_ROUND` points, which
#: cost well under a second); past that the tile stops growing and decides as it sees.
ROUND_BUDGET = 1.5
SMALL_ROUND = 10_000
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
    hull_paths : tuple of two str
        ``.npy`` files of the positions in the files of the vertices of the cloud's convex hull
        (H,) int64, ascending, and of their pole vectors in the whole run (H, 3) float64, the
        unit sum of the hull's unit outer normals (`crustmesh.tiles._hull.cloud_hull`).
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
    hull_paths: tuple[str, str]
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
    n_uncertain : int
        Owned decisions and core samples the last round could not certify (0 unless the
        rounds ran out before the region reached the whole cloud).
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
    n_uncertain: int
    lower: np.ndarray
    upper: np.ndarray
    n_faces: int
    seconds: float
    peak_rss: int


def run_tile(spec: TileSpec) -> TileSummary:
    """Compute the cocone candidates a tile owns, certified to be the whole cloud's.

    The tile owns a triangle when its core holds the triangle's lowest-numbered vertex (input
    rows), so every triangle has exactly one owner. The tile holds every point of its region,
    its core's box grown by a halo of `HALO_SPACINGS` spacings, and certifies what the cocone
    decides there (`certify_cocone`): each owned facet's decision, from the part of its dual
    Voronoi edge whose empty balls lie in what the tile knows and from a bound on each vertex's
    pole line, and that no candidate of a core sample can be missing. Around the samples where
    that fails the tile takes in a cube of the cloud's points (`GROWTH_SPACINGS` wide at first,
    then twice as wide each round, up to `MAX_CUBE_SPACINGS`), triangulates the cubes' points
    alone and decides those facets again, for at most `MAX_ROUNDS` rounds and while the cubes
    hold no more than `ROUND_BUDGET` points per core point. What is still uncertain then is
    decided as the first round saw it and counted in ``TileSummary.n_uncertain``.

    Parameters
    ----------
    spec : TileSpec

    Returns
    -------
    TileSummary
        The arrays go to ``spec.out_path``: "faces" (K, 3) int64 input rows ascending per row;
        "rows" (C,) the core's input rows; `VERTEX_FIELDS` for them; "n_duplicates" and
        "n_tetrahedra" (the tile's tetrahedra with their lowest vertex in the core: the
        whole cloud's count but for the big ones reaching past the halo, seen as the tile
        sees them). The pole vectors
        are the whole run's where the certificate shows it (cells the tile knows entirely, the
        cloud's hull) and within the certified angle of it elsewhere; "polar_radius" and
        "pole_positive" are the tile's, the whole run's in the cells it knows entirely.
    """
    started = time.perf_counter()
    points = np.load(spec.points_path, mmap_mode="r")
    rows_file = np.load(spec.rows_path, mmap_mode="r")
    begin, end = int(spec.offsets[spec.number]), int(spec.offsets[spec.number + 1])
    core_lo, core_hi = spec.core_box
    g_lo, g_hi = spec.bounds
    spacing = _spacing(np.asarray(points[begin:end]))
    lo = np.maximum(core_lo - HALO_SPACINGS * spacing, g_lo)
    hi = np.minimum(core_hi + HALO_SPACINGS * spacing, g_hi)
    positions = _gather(spec, points, rows_file, lo, hi, {})
    _check_memory(spec, len(positions), 1)
    local = np.ascontiguousarray(points[positions])
    rows = np.asarray(rows_file[positions])
    core = (positions >= begin) & (positions < end)
    tri = delaunay_tetrahedra(local, backend=spec.backend)
    poles = compute_poles(tri, second=False)
    faces = cocone_triangles(tri, poles)
    tets = tri.tetrahedra
    hull_vectors = _hull_vectors(spec, positions)
    cert = certify_cocone(local, tets, tri.neighbours, poles.vectors, poles.positive, core,
                          _known(spec, positions, known_box((lo, hi), (g_lo, g_hi))),
                          hull_vectors, COCONE_ANGLE_DEG)
    faces = rows[faces[core[faces[:, 0]]]]  # owned: rows ascend with the local order
    n_tetrahedra = int(core[tets.min(axis=1)].sum())
    mine = np.flatnonzero(core)
    vertex = {name: getattr(poles, _POLE_ATTRIBUTES[name])[mine] for name in VERTEX_FIELDS}
    on_cloud_hull = np.isfinite(hull_vectors[mine]).all(axis=1)
    vertex["pole_vector"][on_cloud_hull] = hull_vectors[mine][on_cloud_hull]
    vertex["on_hull"] = on_cloud_hull
    n_duplicates = int((tri.vertex_map[mine] != mine).sum())
    core_rows = rows[mine]
    tri.release()
    n_points = len(local)
    seen = _sorted_rows(np.concatenate([rows[cert.candidates], rows[cert.rejected],
                                        rows[cert.uncertain_faces]]))
    uncertain = _unique_rows(rows[cert.uncertain_faces])  # row triples, as all below
    pending = np.union1d(positions[cert.uncertain_faces.ravel()],
                         positions[cert.incomplete])
    unsure = set(rows[cert.incomplete].tolist())  # core samples a candidate may be missing at
    added = removed = np.zeros((0, 3), dtype=np.int64)
    cubes: dict[int, float] = {}  # file position of a sample -> half-width of its cube
    rounds = 1
    while len(pending) and rounds < MAX_ROUNDS:
        logger.debug("tile %d round %d (%d points): %d uncertain facets, %d core samples "
                     "incomplete, %.1f s", spec.number, rounds, n_points, len(uncertain),
                     len(unsure), time.perf_counter() - started)
        rounds += 1
        for position in pending.tolist():
            cubes[position] = min(2.0 * cubes[position] if position in cubes
                                  else GROWTH_SPACINGS * spacing, MAX_CUBE_SPACINGS * spacing)
        done = _cube_round(spec, points, rows_file, cubes, pending, begin, end, rounds,
                           max(ROUND_BUDGET * (end - begin), SMALL_ROUND))
        if done is None:
            rounds -= 1
            break
        cert, rows, positions, size = done
        n_points = max(n_points, size)
        # A facet round 1 did not have can be a candidate only at a sample it left unsure.
        fresh = (~_rows_in(rows[cert.uncertain_faces], seen)
                 & np.isin(rows[cert.uncertain_faces[:, 0]], list(unsure)))
        accepted, rejected = rows[cert.candidates], rows[cert.rejected]
        decided = _sorted_rows(np.concatenate([accepted, rejected]))
        present = _sorted_rows(np.concatenate([accepted, rejected,
                                               rows[cert.uncertain_faces]]))
        # An uncertain facet of the last round whose vertices are all in this one but which is
        # no Delaunay facet of it is none of the whole cloud's either.
        still = _rows_in(uncertain, present)
        dropped = np.concatenate([rejected, uncertain[~still]])
        added = _unique_rows(_rows_not_in(np.concatenate([added, accepted]), dropped))
        removed = _unique_rows(np.concatenate([_rows_not_in(removed, accepted), dropped]))
        uncertain = _unique_rows(np.concatenate([
            uncertain[still & ~_rows_in(uncertain, decided)],
            rows[cert.uncertain_faces][fresh]]))
        unsure = ((unsure - set(rows[np.isin(positions, pending)].tolist()))
                  | set(rows[cert.incomplete].tolist()))
        stuck = np.unique(uncertain)
        pending = np.union1d(positions[np.isin(rows, stuck)], positions[cert.incomplete])
        if all(cubes.get(p, 0.0) >= MAX_CUBE_SPACINGS * spacing for p in pending.tolist()):
            break
    if len(removed):
        faces = _rows_not_in(faces, removed)
    if len(added):
        faces = np.concatenate([faces, _rows_not_in(added, faces)])
    n_uncertain = len(uncertain) + len(unsure)
    out = Path(spec.out_path)
    partial = out.with_name(out.stem + ".partial.npz")
    np.savez(partial, faces=faces, rows=core_rows, n_duplicates=n_duplicates,
             n_tetrahedra=n_tetrahedra, **vertex)
    partial.replace(out)  # a retried tile never leaves a half-written result behind
    if n_uncertain:
        logger.info("tile %d: %d decisions left uncertain after %d rounds (taken as the tile "
                    "sees them)", spec.number, n_uncertain, rounds)
    return TileSummary(
        number=spec.number, n_core=end - begin, n_points=n_points, rounds=rounds,
        n_uncertain=n_uncertain, lower=lo, upper=hi, n_faces=len(faces),
        seconds=time.perf_counter() - started,
        peak_rss=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
    )


def _cube_round(spec: TileSpec, points, rows_file, cubes: dict[int, float],
                pending: np.ndarray, begin: int, end: int, rounds: int, budget: float):
    """Decide again the facets at `pending` (file positions) from the points in the cubes only.

    Returns the certificate, the rows and file positions of the points, and their count; None
    when the cubes hold more than `budget` points (and the whole cloud is more still).
    """
    empty = (np.full(3, np.inf), np.full(3, -np.inf))
    positions = _gather(spec, points, rows_file, *empty, cubes)
    if len(positions) > budget:
        return None
    _check_memory(spec, len(positions), rounds)
    local = np.ascontiguousarray(points[positions])
    rows = np.asarray(rows_file[positions])
    core = (positions >= begin) & (positions < end)
    tri = delaunay_tetrahedra(local, backend=spec.backend)
    poles = compute_poles(tri, second=False)
    cert = certify_cocone(local, tri.tetrahedra, tri.neighbours, poles.vectors, poles.positive,
                          core, _known(spec, positions, None), _hull_vectors(spec, positions),
                          COCONE_ANGLE_DEG,
                          extra=_cube_boxes(spec, local, points, cubes),
                          focus=np.isin(positions, pending))
    tri.release()
    return cert, rows, positions, len(local)


def _known(spec: TileSpec, positions: np.ndarray, box):
    """Return the box a tile knows all points of: all space once it holds the whole cloud."""
    if len(positions) == spec.offsets[-1]:
        return np.full(3, -np.inf), np.full(3, np.inf)
    return box


def _sorted_rows(faces: np.ndarray) -> np.ndarray:
    """(k,) row triples (k, 3) as 24-byte keys, sorted: a table for `_rows_in`.

    The keys sort by their bytes (not by rows): 4x faster than sorting a structured view, and
    all that a membership test needs is one order for the table and the search.
    """
    key = np.dtype((np.void, 24))
    return np.sort(np.ascontiguousarray(faces, dtype=np.int64).reshape(-1, 3).view(key).ravel())


def _rows_in(faces: np.ndarray, table: np.ndarray) -> np.ndarray:
    """(k,) bool: the row triples (k, 3) are in `table` (from `_sorted_rows`)."""
    asked = np.ascontiguousarray(faces, dtype=np.int64).reshape(-1, 3).view(table.dtype).ravel()
    if not len(table):
        return np.zeros(len(asked), dtype=bool)
    slot = np.minimum(np.searchsorted(table, asked), len(table) - 1)
    return table[slot] == asked


def _rows_not_in(faces: np.ndarray, other: np.ndarray) -> np.ndarray:
    """Return the row triples of `faces` (k, 3) that are not rows of `other` (j, 3), in order."""
    return faces[~_rows_in(faces, _sorted_rows(other))]


def _unique_rows(faces: np.ndarray) -> np.ndarray:
    """(u, 3) int64: the distinct row triples of `faces` (k, 3), in lexicographic order."""
    faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    faces = faces[np.lexsort(faces.T[::-1])]
    distinct = np.ones(len(faces), dtype=bool)
    distinct[1:] = (faces[1:] != faces[:-1]).any(axis=1)
    return faces[distinct]


def _cube_groups(points, cubes: dict[int, float]):
    """Yield (half-width, (c, 3) centres) of the cubes, one group per width, widest last."""
    widths = np.array(list(cubes.values()))
    where = np.array(list(cubes.keys()), dtype=np.int64)
    for width in np.unique(widths):
        yield float(width), np.asarray(points[np.sort(where[widths == width])])


def _cube_boxes(spec: TileSpec, local: np.ndarray, points,
                cubes: dict[int, float]) -> tuple[np.ndarray, np.ndarray]:
    """(n, 3), (n, 3): the known box of the widest cube each local point lies in.

    As `known_box` gives it; NaN rows for points in no cube.
    """
    from scipy.spatial import cKDTree

    lo, hi = np.full(local.shape, np.nan), np.full(local.shape, np.nan)
    for width, centres in _cube_groups(points, cubes):
        _, nearest = cKDTree(centres).query(local, p=np.inf, distance_upper_bound=width)
        inside = nearest < len(centres)
        box_lo = np.maximum(centres[nearest[inside]] - width, spec.bounds[0])
        box_hi = np.minimum(centres[nearest[inside]] + width, spec.bounds[1])
        known_lo, known_hi = known_box((box_lo, box_hi), spec.bounds)
        lo[inside], hi[inside] = known_lo, known_hi
    return lo, hi


def _hull_vectors(spec: TileSpec, positions: np.ndarray) -> np.ndarray:
    """(n, 3) the whole run's pole vector of the points on the cloud's hull, NaN elsewhere.

    `positions` are file positions, ascending or not; the hull's files are read memory-mapped,
    only where the positions fall.
    """
    hull_positions, hull_vectors = (np.load(path, mmap_mode="r") for path in spec.hull_paths)
    out = np.full((len(positions), 3), np.nan)
    if len(hull_positions):
        slot = np.minimum(np.searchsorted(hull_positions, positions), len(hull_positions) - 1)
        hit = np.asarray(hull_positions[slot]) == positions
        out[hit] = hull_vectors[slot[hit]]
    return out


def _check_memory(spec: TileSpec, n_points: int, rounds: int) -> None:
    """Refuse to triangulate more points than the tile's memory holds."""
    needed = estimate_peak(n_points, "cocone")
    if spec.memory is not None and needed > spec.memory:
        raise MemoryLimitError(
            f"tile {spec.number} needs {n_points:,} points (core and halo, round {rounds}) to "
            f"certify its core, about {needed / 1e9:.1f} GB, but a worker slot has "
            f"{spec.memory / 1e9:.1f} GB; use more tiles or workers with more memory"
        )


_POLE_ATTRIBUTES = {"pole_vector": "vectors", "polar_radius": "radii",
                    "pole_positive": "positive", "pole_negative": "negative",
                    "on_hull": "on_hull"}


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
            cubes: dict[int, float]) -> np.ndarray:
    """File positions of every point inside [lo, hi] (may be empty) or a cube, in row order.

    Reads only the cores whose boxes meet the region or a cube. Input-row order makes the
    first copy of a duplicate, and the lowest vertex of a triangle, the same here as in the
    whole cloud.
    """
    from scipy.spatial import cKDTree

    groups = [(width, centres, cKDTree(centres)) for width, centres in _cube_groups(points, cubes)]
    parts = []
    for u in range(len(spec.lower)):
        a, b = int(spec.offsets[u]), int(spec.offsets[u + 1])
        if u == spec.number and (lo <= hi).all():  # the whole core
            parts.append(np.arange(a, b))
            continue
        meets = bool((spec.lower[u] <= hi).all() and (spec.upper[u] >= lo).all())
        near = [(width, tree) for width, centres, tree in groups
                if ((centres - width <= spec.upper[u]).all(axis=1)
                    & (centres + width >= spec.lower[u]).all(axis=1)).any()]
        if not meets and not near:
            continue
        chunk = np.asarray(points[a:b])
        take = ((chunk >= lo) & (chunk <= hi)).all(axis=1)
        for width, tree in near:
            distance, _ = tree.query(chunk, p=np.inf, distance_upper_bound=width * (1 + 1e-12))
            take |= distance <= width
        parts.append(a + np.flatnonzero(take))
    positions = np.unique(np.concatenate(parts))
    return positions[np.argsort(np.asarray(rows_file[positions]), kind="stable")]
