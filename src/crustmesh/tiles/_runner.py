"""`reconstruct_tiled`: the cocone in tiles on Dask, the filter once on their union."""

from __future__ import annotations

import logging
import os
import shutil
import tempfile
import uuid
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from .._memory import estimate_peak
from .._normalise import Frame, require_faces
from .._stages import StageTimer
from .._validation import as_points
from ..errors import (
    BackendUnavailableError,
    InputError,
    MemoryLimitError,
    TileError,
)
from ..methods import finish_surface
from ._hull import HULL_FILES, cloud_hull, core_hull_candidates
from ._split import choose_tile_count, split_points
from ._stitch import stitch_tiles
from ._worker import TileSpec, run_tile

__all__ = ["SCHEDULERS", "TILED_METHODS", "reconstruct_tiled"]

logger = logging.getLogger(__name__)
_progress = logging.getLogger("crustmesh.stages")

#: Methods that run in tiles. The crust's second triangulation (samples and poles) needs poles
#: from beyond the tile's halo and a certificate of its own; the power crust labels poles
#: globally. Both are refused with tiles.
TILED_METHODS = ("cocone",)
#: The local schedulers `reconstruct_tiled` starts itself (an address or a Client also works).
SCHEDULERS = ("threads", "processes")
#: Tries after the first for a failing tile.
RETRIES = 2
_WRITE_CHUNK = 1_000_000
_INSTALL = "pip install 'crustmesh[distributed]' (dask and distributed)"


def reconstruct_tiled(
    points,
    method: str = "cocone",
    *,
    filter: str = "umbrella",
    max_angle_deg: float = 60.0,
    denoise: int = 0,
    creases: bool = False,
    holes: str | None = None,
    backend: str = "auto",
    tiles: int | str = "auto",
    scheduler=None,
    retries: int = RETRIES,
    work_dir: str | os.PathLike | None = None,
):
    """Reconstruct with the cocone tile by tile on Dask; the whole run's faces.

    The points are split into balanced tiles (`split_points`), written once in tile order to a
    memory-mapped ``.npy`` that each worker reads its core and halo from (`run_tile`); the
    cloud's convex hull is computed on the workers from the cores' hulls (`cloud_hull`); each
    tile returns the cocone candidates it owns, certified to be the whole cloud's (but for the
    few decisions it counts as uncertain); the union
    (`stitch_tiles`) goes through the umbrella filter, the topology and the diagnostics once
    (`crustmesh.methods.finish_surface`), as in `crustmesh.reconstruct`.

    Parameters
    ----------
    points : (N, 3) array_like of float
        The samples, any units.
    method : {"cocone"}
        Only the cocone runs in tiles. Default: "cocone".
    filter : {"umbrella", "none"}
        As in `crustmesh.reconstruct`. Default: "umbrella".
    max_angle_deg : float
        The umbrella filter's normal test angle, degrees. Default: 60.
    denoise : int
        Must be 0: denoising is not tiled. Default: 0.
    creases : bool
        Flip the stitched surface's edges toward sharp creases, as in `crustmesh.reconstruct`.
        Default: False.
    holes : {"fill", "keep"} or None
        What the filter does with openings, as in `crustmesh.reconstruct`. Default: None
        (chosen from the data).
    backend : {"auto", "cgal", "scipy"}
        Delaunay backend of the tiles. Default: "auto".
    tiles : int or "auto"
        Tile count, or "auto": enough that one tile (core and halo) fits the memory of one
        worker slot, and at least one per worker when the tiles keep 50,000 points or more.
        Default: "auto".
    scheduler : {"threads", "processes"}, str, distributed.Client or None
        "threads": a local worker with a thread per core; "processes": a local cluster of one
        single-threaded worker process per core; an address ("tcp://host:8786") of a running
        scheduler, whose workers must import crustmesh and read `work_dir`; or a Client.
        Default: None, "processes".
    retries : int
        Tries after the first for a tile that fails. Default: 2.
    work_dir : path-like, optional
        Folder for the points in tile order and the tiles' results (removed afterwards);
        on a filesystem the workers share. Default: a new folder in the system's temporary one.

    Returns
    -------
    Mesh
        As `crustmesh.reconstruct` with method "cocone"; ``diagnostics.tiling`` holds the tile
        count, the points triangulated over all tiles and in the largest tile (core and halo),
        the most rounds a tile needed, the decisions the tiles could not certify (taken as the
        tile saw them; see `run_tile`) and the largest peak resident memory a worker reported.

    Raises
    ------
    ValueError
        A method other than the cocone, denoising, or a bad `tiles` or `scheduler`.
    BackendUnavailableError
        If dask.distributed is not installed.
    TileError
        A tile failed `retries` + 1 times; the message names it and its bounds.
    MemoryLimitError
        A tile's core, or the points it needs to certify it, would not fit a worker slot.
    """
    if method not in TILED_METHODS:
        raise InputError(
            f"tiles support method 'cocone' only; got method={method!r} (the crust's second "
            "triangulation, of samples and poles, and the power crust's labelling of poles are "
            "not tiled)")
    if denoise:
        raise InputError(f"denoise is not available with tiles; got denoise={denoise!r}")
    if isinstance(retries, bool) or int(retries) != retries or retries < 0:
        raise InputError(f"retries must be an integer >= 0; got {retries!r}")
    if not (tiles == "auto" or (isinstance(tiles, (int, np.integer))
                                and not isinstance(tiles, bool) and tiles >= 1)):
        raise InputError(f"tiles must be an integer >= 1 or 'auto'; got {tiles!r}")
    pts = as_points(points)
    frame = Frame.of(pts)
    work = frame.forward(pts)
    timer = StageTimer()
    folder = Path(tempfile.mkdtemp(prefix="crustmesh-tiles-", dir=work_dir))
    try:
        with _connect(scheduler) as client:
            slots, slot_memory = _capacity(client)
            n_tiles = (choose_tile_count(len(work), method, slot_memory, slots)
                       if tiles == "auto" else int(tiles))
            with timer.stage("split"):
                layout = split_points(work, min(n_tiles, len(work)))
                _check_tile_memory(layout, method, slot_memory)
                specs = _write_tiles(work, layout, folder, backend, slot_memory, client)
            n_tiles = layout.n_tiles
            del layout  # its order (8 bytes a point) is in the points file now
            with timer.stage("tiles"):
                summaries = _run(client, specs, int(retries))
        whole = sum(s.n_points == len(work) for s in summaries)
        if whole and n_tiles > 1:
            logger.warning("tiles: %d of %d tiles certified their cores only with the whole cloud "
                           "(the tiles are small against the halo their certificates needed): "
                           "the tiles saved no memory there", whole, n_tiles)
        uncertain = sum(s.n_uncertain for s in summaries)
        if uncertain:
            logger.info("tiles: %d cocone decisions not certified within %d rounds, taken as "
                        "the tiles saw them", uncertain, max(s.rounds for s in summaries))
        with timer.stage("stitch"):
            stitched = stitch_tiles((np.load(spec.out_path) for spec in specs), len(work),
                                    sum(s.n_faces for s in summaries))
        tiling = {
            "n_tiles": n_tiles,
            "points_triangulated": sum(s.n_points for s in summaries),
            "largest_tile": max(s.n_points for s in summaries),
            "max_rounds": max(s.rounds for s in summaries),
            "n_uncertain": sum(s.n_uncertain for s in summaries),
            "peak_worker_rss": max(s.peak_rss for s in summaries),
        }
        candidates = [stitched.faces]
        n_duplicates, n_tetrahedra = stitched.n_duplicates, stitched.n_tetrahedra
        vertex_data = stitched.vertex_data
        del stitched
        # Popped into the call: the filter's result replaces the candidates, which are then
        # freed before the topology stage instead of staying here through it.
        mesh = finish_surface(
            work, candidates.pop(), vertex_data, method=method, filter=filter,
            max_angle_deg=max_angle_deg, timer=timer, backend=_backend_name(backend),
            n_duplicates=n_duplicates, n_tetrahedra=n_tetrahedra,
            counts={}, holes=holes, creases=creases, extra={"tiling": tiling},
        )
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return require_faces(frame.mesh_back(mesh, pts))


def _backend_name(backend: str) -> str:
    from ..delaunay import resolve_backend

    return resolve_backend(backend)


def _distributed():
    try:
        import distributed
    except ImportError as exc:
        raise BackendUnavailableError(f"tiles need dask.distributed: {_INSTALL}") from exc
    return distributed


@contextmanager
def _connect(scheduler):
    """Yield a distributed Client for `scheduler`, closing what this call started."""
    distributed = _distributed()
    if isinstance(scheduler, distributed.Client):
        yield scheduler
        return
    cores = os.cpu_count() or 1
    if scheduler is None or scheduler == "processes":
        cluster = distributed.LocalCluster(n_workers=cores, threads_per_worker=1,
                                           processes=True, dashboard_address=":0")
    elif scheduler == "threads":
        cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=cores,
                                           processes=False, dashboard_address=":0")
    elif isinstance(scheduler, str) and "://" in scheduler:
        try:
            client = distributed.Client(scheduler)
        except OSError as exc:  # refused, or timed out
            raise InputError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
        with client:
            yield client
        return
    else:
        raise InputError("scheduler must be one of 'threads', 'processes', a scheduler address "
                         f"('tcp://host:8786') or a distributed.Client; got {scheduler!r}")
    with cluster, distributed.Client(cluster) as client:
        logger.info("tiles: local Dask cluster, dashboard at %s", client.dashboard_link)
        yield client


def _capacity(client) -> tuple[int, int | None]:
    """Worker slots (threads) and the memory of one slot in bytes (None when unlimited)."""
    workers = client.scheduler_info()["workers"].values()
    slots = sum(int(w.get("nthreads", 1)) for w in workers) or 1
    limits = [int(w.get("memory_limit") or 0) // max(int(w.get("nthreads", 1)), 1)
              for w in workers]
    known = [m for m in limits if m > 0]
    return slots, (min(known) if known else None)


def _check_tile_memory(layout, method: str, slot_memory: int | None) -> None:
    """Warn when a tile with its halo may not fit a worker slot; refuse when its core cannot."""
    if slot_memory is None:
        return
    core = int(np.diff(layout.offsets).max())
    if estimate_peak(core, method) > slot_memory:
        raise MemoryLimitError(
            f"a tile of {core:,} points needs about {estimate_peak(core, method) / 1e9:.1f} GB "
            f"but a worker has {slot_memory / 1e9:.1f} GB: use more tiles (tiles='auto' "
            "chooses enough) or workers with more memory"
        )
    if estimate_peak(2 * core, method) > slot_memory:
        logger.warning("tiles: a tile of %d points with its halo may not fit the %.1f GB of a "
                       "worker; more tiles would", core, slot_memory / 1e9)


def _write_tiles(work: np.ndarray, layout, folder: Path, backend: str, memory: int | None,
                 client=None) -> list[TileSpec]:
    """Write the points in tile order and the cloud's hull once; return one spec per tile.

    The hull (`cloud_hull`) runs on `client`'s workers, or in this process when it is None.
    """
    points_path, rows_path = folder / "points.npy", folder / "rows.npy"
    points_file = np.lib.format.open_memmap(points_path, mode="w+", dtype=np.float64,
                                            shape=work.shape)
    rows_file = np.lib.format.open_memmap(rows_path, mode="w+", dtype=np.int64,
                                          shape=(len(work),))
    for start in range(0, len(work), _WRITE_CHUNK):
        rows = layout.order[start : start + _WRITE_CHUNK]
        points_file[start : start + len(rows)] = work[rows]
        rows_file[start : start + len(rows)] = rows
    points_file.flush()
    rows_file.flush()
    del points_file, rows_file
    cores = list(zip(layout.offsets[:-1].tolist(), layout.offsets[1:].tolist(), strict=True))
    if client is None:
        cloud_hull(str(points_path), str(folder),
                   *(core_hull_candidates(str(points_path), a, b) for a, b in cores))
    else:
        token = uuid.uuid4().hex[:8]
        parts = [client.submit(core_hull_candidates, str(points_path), a, b, pure=False,
                               key=f"crustmesh-hull-{t}-{token}")
                 for t, (a, b) in enumerate(cores)]
        client.submit(cloud_hull, str(points_path), str(folder), *parts, pure=False,
                      key=f"crustmesh-hull-{token}").result()
    bounds = np.stack([work.min(axis=0), work.max(axis=0)])
    return [
        TileSpec(number=t, points_path=str(points_path), rows_path=str(rows_path),
                 out_path=str(folder / f"tile-{t:05d}.npz"), offsets=layout.offsets,
                 lower=layout.lower, upper=layout.upper, bounds=bounds,
                 hull_paths=tuple(str(folder / name) for name in HULL_FILES),
                 backend=backend, memory=memory)
        for t in range(layout.n_tiles)
    ]


def _run(client, specs: list[TileSpec], retries: int) -> list:
    """Run every tile, retrying failed ones, and return their summaries in tile order."""
    from distributed import as_completed

    token = uuid.uuid4().hex[:8]
    tries = [0] * len(specs)
    tile_of: dict = {}
    summaries: list = [None] * len(specs)

    def submit(t: int):
        future = client.submit(run_tile, specs[t], key=f"crustmesh-tile-{t}-{token}-{tries[t]}",
                               pure=False)
        tile_of[future.key] = t
        return future

    pending = as_completed([submit(t) for t in range(len(specs))])
    done = 0
    try:
        for future in pending:
            t = tile_of[future.key]
            if future.status == "error":
                error = future.exception()
                where = _bounds_text(specs[t])
                tries[t] += 1
                if isinstance(error, MemoryLimitError):
                    raise error  # the same tile would need the same memory again
                if tries[t] > retries:
                    raise TileError(f"tile {t} of {len(specs)} ({where}) failed {tries[t]} times; "
                                    f"last: {type(error).__name__}: {error}") from error
                message = (f"tile {t} of {len(specs)} ({where}) failed "
                           f"({type(error).__name__}: {error}); retrying ({tries[t]} of "
                           f"{retries})")
                logger.warning(message)
                _progress.info(message, extra={"stage": "tiles", "event": "note"})
                pending.add(submit(t))
                continue
            summary = future.result()
            summaries[t] = summary
            done += 1
            _progress.info("tiles %d/%d: tile %d, %d core points, %d with halo, %d round(s), "
                           "%.1f s", done, len(specs), t, summary.n_core, summary.n_points,
                           summary.rounds, summary.seconds,
                           extra={"stage": "tiles", "event": "progress"})
    finally:
        if done < len(specs):
            client.cancel([f for f in pending.futures])
    return summaries


def _bounds_text(spec: TileSpec) -> str:
    lo, hi = spec.core_box
    return ("core box [" + ", ".join(f"{a:.4g}" for a in lo) + "] to ["
            + ", ".join(f"{b:.4g}" for b in hi) + "] in working coordinates")
