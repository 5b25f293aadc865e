"""
Bad and total poles against the noise threshold
===============================================

`crustmesh.analysis.pole_sweep` counts the bad poles and the total (kept) poles of a point set
at many noise thresholds with one Delaunay triangulation, and
`crustmesh.report.plot_pole_sweep` draws both curves. With ``compat="powercrust"`` the counts
are exactly what the Power Crust program prints for ``-R r``: on its ``knot.pts`` sample they
reproduce the seed paper's Table 1 and Figures 3 and 4 (open squares).
"""

# %%
import os
from pathlib import Path

import numpy as np

import crustmesh
from crustmesh.analysis import SEED_TABLE_1, pole_sweep
from crustmesh.report import plot_pole_sweep

data = Path(os.environ.get("CRUSTMESH_DATA", "../shared/data"))

# %%
# The seed's Table 1: knot.pts (1,281 points), Power Crust compatible counting, thresholds
# 0.5 ... 1.0 every 0.05 and the paper's six rows.
path = data / "knot.pts"
if path.is_file():
    points = crustmesh.read_points(path).points
    thresholds = np.union1d(np.round(np.arange(0.5, 1.0001, 0.05), 2), list(SEED_TABLE_1))
    sweep = pole_sweep(points, thresholds, compat="powercrust", reference=SEED_TABLE_1)
    print(sweep.to_table())
    fig_bad, fig_total = plot_pole_sweep(sweep)
    fig_bad.savefig("knot_pts_bad_poles.png", dpi=100)
    fig_total.savefig("knot_pts_total_poles.png", dpi=100)
else:
    print(f"skipped: {path} is absent (set CRUSTMESH_DATA to the shared data folder)")

# %%
# The built-in trefoil-knot tube (5,000 samples), counted with crustmesh's own poles, without
# and with Gaussian noise of 0.1% of the diagonal: noise gives samples short, wide Voronoi
# cells, and many more of them fail the test at the same threshold.
thresholds = np.round(np.arange(0.3, 1.0001, 0.05), 2)
clean = pole_sweep(crustmesh.datasets.knot(5_000, rng=0).points, thresholds)
noisy = pole_sweep(crustmesh.datasets.knot(5_000, noise=0.001, rng=0).points, thresholds)
for r, bad_clean, bad_noisy in zip(thresholds, clean.n_bad_poles, noisy.n_bad_poles, strict=True):
    print(f"r = {r:.2f}: {bad_clean:5d} bad poles clean, {bad_noisy:5d} noisy")
fig_bad, fig_total = plot_pole_sweep(noisy)
fig_bad.savefig("noisy_knot_bad_poles.png", dpi=100)
fig_total.savefig("noisy_knot_total_poles.png", dpi=100)
