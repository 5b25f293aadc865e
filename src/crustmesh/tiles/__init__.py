"""Tiled reconstruction on Dask: split, certify tile by tile, stitch, filter once.

Needs ``crustmesh[distributed]`` (dask and distributed), imported when tiles first run.
"""

from ._certify import CoconeCertificate, certify_cocone, known_box
from ._runner import SCHEDULERS, TILED_METHODS, reconstruct_tiled
from ._split import TileLayout, choose_tile_count, split_points
from ._stitch import Stitched, stitch_tiles
from ._worker import TileSpec, TileSummary, run_tile

__all__ = [
    "SCHEDULERS",
    "TILED_METHODS",
    "CoconeCertificate",
    "Stitched",
    "TileLayout",
    "TileSpec",
    "TileSummary",
    "certify_cocone",
    "choose_tile_count",
    "known_box",
    "reconstruct_tiled",
    "run_tile",
    "split_points",
    "stitch_tiles",
]
