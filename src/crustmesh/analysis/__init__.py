"""Analyses of a point set: its noise level, and its bad and total poles over noise thresholds.

The pole sweep reproduces the seed's Table 1.
"""

from ._noise import NoiseEstimate, estimate_noise
from ._pole_sweep import SEED_TABLE_1, PoleSweep, boundary_edge_count, pole_sweep

__all__ = [
    "SEED_TABLE_1",
    "NoiseEstimate",
    "PoleSweep",
    "boundary_edge_count",
    "estimate_noise",
    "pole_sweep",
]
