"""Analyses of a point set: its noise, and its bad and total poles over noise thresholds.

`denoise_points` removes noise; the pole sweep reproduces the seed's Table 1.
"""

from ._noise import (
    MAX_DENOISE_STEPS,
    NoiseEstimate,
    NoiseLevel,
    denoise_points,
    estimate_noise,
    measure_noise,
)
from ._pole_sweep import SEED_TABLE_1, PoleSweep, boundary_edge_count, pole_sweep

__all__ = [
    "MAX_DENOISE_STEPS",
    "SEED_TABLE_1",
    "NoiseEstimate",
    "NoiseLevel",
    "PoleSweep",
    "boundary_edge_count",
    "denoise_points",
    "estimate_noise",
    "measure_noise",
    "pole_sweep",
]
