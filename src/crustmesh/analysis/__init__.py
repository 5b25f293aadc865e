"""Analyses of a point set: bad and total poles over noise thresholds (the seed's Table 1)."""

from ._pole_sweep import SEED_TABLE_1, PoleSweep, boundary_edge_count, pole_sweep

__all__ = ["SEED_TABLE_1", "PoleSweep", "boundary_edge_count", "pole_sweep"]
