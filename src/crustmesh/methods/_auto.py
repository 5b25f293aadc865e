"""`method="auto"`: measure the samples, then choose the method and its options.

The one measurement that separates the inputs the crust handles from those it does not is the
noise against the sample spacing (`crustmesh.analysis.estimate_noise`): the crust needs samples
on the surface, and Gaussian noise of a tenth of the spacing already tears it into hundreds of
pieces. Moving the samples onto local quadric fits first (`denoise_points`) brings them back
within reach of the crust, and keeps what the data says: the vertices are the (moved) samples,
openings stay open, and the triangles are the crust's well-shaped ones. The power crust closes
every opening and has up to several times as many vertices as samples, so it is only the second
try: where the denoised crust stays open or in pieces and the power crust of the samples bounds
a solid (`crustmesh.methods._closed_fallback`).

Clean samples of a smooth surface get the cocone: one Delaunay triangulation instead of the
crust's two, the same vertices and filter. Creased samples, samples whose fit residuals grow
with the neighbourhood (sparse parts) and noisy ones get the crust. Measured with auto's own
options, cocone against crust: on the built-in sphere, torus and knot and `benchmarks/`'
ellipsoid and thin torus at 2k, 5k and 20k samples (two seeds), both watertight with the true
genus in 30 of 30, largest distance 0.03-1.6% of the diagonal (crust 0.03-1.7%),
1st-percentile smallest angle 3.6-4.6 degrees (crust 2.3-4.4), 1.1-1.9 x faster in CPU time
(at 100k samples 0.71-0.94 of the crust's time); on the clean shared spot, fertility,
armadillo, bunny, knot.mat and hotdogs the same topology and distance; on the open scan bun000
one component where the crust gives five. The cocone fails on creased samples (fandisk: chords
across its flat faces, 4.9% off; block.mat: 130 boundary edges) and sparse ones (knot.pts: a
19-edge hole), which the crust closes.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .._near_duplicates import (
    NEAR_DUPLICATE_RATIO,
    NearDuplicates,
    near_copies,
    near_duplicates,
    near_tolerance,
)
from ..analysis import estimate_noise, measure_noise

#: Samples the noise is estimated at (their neighbours come from all samples).
NOISE_QUERIES = 4000
#: Noise shows in every sample's fit residual, while sharp edges and sparse parts raise only
#: some: the samples are noisy when the 10th percentile of residual over median spacing
#: (16 neighbours) reaches FLOOR and a fit to 48 neighbours misses them by about as much as
#: the 16-neighbour fit (noise does not grow with the neighbourhood; creases and sparse
#: sampling do). Measured 10th percentiles: 0.001-0.064 on the clean shared data except the
#: sparse knot.pts (0.18, but its 48-neighbour residual is 1.46 x the 16-neighbour one);
#: 0.14-0.15 with Gaussian noise of 0.1% of the diagonal on 10k samples of the built-in
#: shapes, 0.3 with 0.25%, 0.65 with 1% (48/16 ratio 0.9-1.15).
FLOOR = 0.12
SCALE_RATIO = 1.25
#: Below FLOOR, from LOW_FLOOR up, the samples are noisy too when the 48-neighbour fits' median
#: residual is at most NOISE_GROWTH x the 16-neighbour one: noise does not grow with the
#: neighbourhood, what a quadric misses of a clean surface grows with the cube of its radius.
#: Measured with Gaussian noise of 0.1% of the diagonal: 1.03-1.30 on the built-in shapes,
#: the ellipsoid and thin torus of `benchmarks/` at 3k-20k samples, 1.15 on the stereo scene
#: table_scene_mug_stereo_textured.pcd (10th percentile 0.097); 1.88-2.95 on the coarse knot
#: (3k-4k) and fertility.off (4.5k), where 16-neighbour projections wrap around thin parts;
#: 2.37-25 on the clean shared data (1.39 on the range scan bun000.ply, 10th percentile 0.058).
LOW_FLOOR = 0.08
NOISE_GROWTH = 1.35
#: Noise reaches every sample alike, so the 16-neighbour residuals' 10th percentile over their
#: median is a constant of the noise, wherever the residuals grow with the neighbourhood (they
#: do for noise past about twice the spacing, which a 16-neighbour ball follows). Measured:
#: 0.71-0.75 on the built-in shapes at 6k-100k samples with noise of 0.25-1% of the diagonal
#: (48/16 ratio up to 1.35); 0.00-0.39 on the clean shared data, sparse knots and the sharp
#: shapes of `benchmarks/bench_sharp_shapes.py` whose residuals pass FLOOR.
UNIFORM = 0.6
#: The 48-neighbour residual's 10th percentile (over the spacing) from which the noise exceeds
#: the sample spacing, and 16 or 32 neighbours fit the noise itself rather than the surface.
VERY_WIDE_NOISE = 0.9
#: Projection schedules, as (neighbours, steps) pairs applied in order. Noisy inputs get 32
#: neighbours first where a quadric still follows the surface over them: 16 alone leave the
#: fit's own error at a third of sigma, so the largest distance of 6,000-10,000 moved samples
#: is 1.8-2.7 sigma at noise of 0.1-0.25% of the diagonal (32 then 16: 1.0-1.5 except the knot
#: at 6,000, 1.7-1.9; five shapes, five seeds). Measured on 10k samples of the built-in shapes,
#: five seeds (`benchmarks/bench_noise.py`): at 0.5%, 32 then 16 closed 15 of 15; at 1%, 64
#: then 16 closed 14 of 15 (16 alone: 12); on 25k torus samples with noise 1.6 x the spacing,
#: 64 then 16 gave genus 1 where 16 alone left 1,959 boundary edges.
SCHEDULES = {"light": ((16, 2),), "wide": ((32, 2), (16, 2)), "very wide": ((64, 2), (16, 2))}
#: Clean samples of a piecewise-smooth surface (a CAD part) fit their quadrics exactly on the
#: smooth patches and not at all across a crease: the samples look creased when the 10th
#: percentile of the residual over the spacing is at most EXACT_FIT and at least CREASED_SHARE
#: of them miss their fit by more than CREASE_MISS. Measured share: 0.09-0.44 on the sharp
#: shapes of `benchmarks/bench_sharp_shapes.py` at 3k-10k samples, 0.35 on fandisk.off's
#: vertices; 0 on the sphere and torus at 3k-20k, at most 0.021 on the knot (3k), 0.005 on
#: hotdogs.pts, 0.006 on knot.mat (the other clean shared data have a 10th percentile over
#: 0.01). Then the crust's chords across the creases are flipped onto them
#: (`crustmesh.filtering.recover_creases`).
EXACT_FIT = 0.005
CREASE_MISS = 0.1
CREASED_SHARE = 0.05
#: Median relative noise below which 16 neighbours do not follow the noise, so that their
#: residual against that of 32 neighbours tells whether a quadric follows the surface over 32.
WIDE_NOISE = 0.5
#: Below WIDE_NOISE, the median 32-neighbour residual over the 16-neighbour one above which a
#: quadric no longer follows the surface over 32 neighbours, and the first projections keep to
#: 16. Noise alone
#: gives 1.02-1.06 (sphere, torus, ellipsoid at 3k-20k samples, 0.1-0.25% of the diagonal), a
#: thin torus or the knot at 6k 1.04-1.12; the knot at 3k 1.24-1.53, where 32 neighbours wrap
#: around the tube and the moved samples came back with holes or a wrong genus (3 of 3 seeds).
FIT_SCALE = 1.15
#: Below WIDE_NOISE, the first projections keep to 16 neighbours also when more than
#: MISFIT_SHARE of the samples have a 32-neighbour residual over MISFIT x their 16-neighbour
#: one: a quadric misses the surface over 32 neighbours in whole regions (creases, thin parts,
#: tight bends), which the median ratio does not see, and 32-neighbour projections tear the
#: crust there or give it handles. Measured share: 0.043-0.098 on the built-in shapes at
#: 6k-20k samples and 0.1-0.5% of the diagonal (no schedule changed on them, the ellipsoid or
#: thin torus of `benchmarks/` at 3k-20k and 0.05-1%, two seeds); on the shared models'
#: vertices (seeds 0-2) 0.20-0.22 for fandisk.off at 0.25%, 0.17 for bunny.ply at 0.05%, 0.15
#: for armadillo.obj at 0.1%, 0.16-0.20 for spot.obj at 0.5% (median ratios 1.12-1.17). There,
#: 32 then 16 neighbours left fandisk with genus 2 (seed 2) and the bunny with genus 1 (seed 2)
#: or open, replaced by a power crust up to 57 sigma off (seeds 0, 1); 16 neighbours: genus 0
#: and closed on all, the armadillo's and spot's topology unchanged.
MISFIT = 1.5
MISFIT_SHARE = 0.14
#: Samples `measure_noise` fits at for a noisy input (the median over 1,000 fits is within 2% of
#: the median over all).
SIGMA_QUERIES = 1000


@dataclass(frozen=True)
class Choice:
    """What `choose` picked for a point set, and why.

    Attributes
    ----------
    method : str
        "cocone" or "crust" (see the module notes).
    schedule : tuple of (int, int)
        Projections applied first, as (neighbours, steps) pairs in order; empty for none.
    noise_level : float or None
        The measured relative noise: for noisy samples `measure_noise`'s (sigma over the
        spacing of the samples' density), for clean ones the 16-neighbour fits' median residual
        over the median spacing; None when not measured (49 samples or fewer, or mostly
        duplicates).
    reason : str
        One sentence for the diagnostics and the CLI summary.
    creases : bool
        Whether the samples look creased (see `EXACT_FIT`): the filtered crust's edges are then
        flipped onto the creases.
    sigma : float or None
        For noisy samples, the measured noise in the samples' units; else None.
    merged : NearDuplicates or None
        The samples that nearly coincide, merged before the rest was measured and to be merged
        before the reconstruction; None when no sample measured had such a neighbour.
    """

    method: str
    schedule: tuple[tuple[int, int], ...]
    noise_level: float | None
    reason: str
    creases: bool = False
    sigma: float | None = None
    merged: NearDuplicates | None = None


def choose(points: np.ndarray) -> Choice:
    """Choose the method and its options from the samples' measured noise.

    Samples that nearly coincide (`crustmesh._near_duplicates`), found among those measured,
    are merged first and the rest is measured again without them.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        The samples, already validated.

    Returns
    -------
    Choice
    """
    if len(points) <= 48:
        return Choice("crust", (), None, f"{len(points)} samples: too few to measure noise")
    at = _noise_queries(len(points))
    near = estimate_noise(points, at=at)
    if not near_copies(near.spacing, near.reach).any():
        return _choose_measured(points, near, at)
    merged = near_duplicates(points, near_tolerance(near.reach))
    kept = points[merged.kept]
    if len(kept) <= 48:
        inner = choose(kept)
    else:
        at = _noise_queries(len(kept))
        inner = _choose_measured(kept, estimate_noise(kept, at=at), at)
    return dataclasses.replace(
        inner, merged=merged,
        reason=f"{merged.n_merged} samples within {NEAR_DUPLICATE_RATIO:g} x the 16th "
               f"neighbour's distance of another merged first; {inner.reason}")


def _noise_queries(n: int) -> np.ndarray | None:
    """Return the rows to measure noise at: NOISE_QUERIES random ones, or None for all `n`."""
    if n <= NOISE_QUERIES:
        return None
    return np.sort(np.random.default_rng(0).choice(n, NOISE_QUERIES, replace=False))


def _choose_measured(points: np.ndarray, near, at: np.ndarray | None) -> Choice:
    """`choose`, given the 16-neighbour noise estimate `near` at rows `at` of `points`."""
    spacing = float(np.median(near.spacing))
    if spacing == 0:
        return Choice("crust", (), None, "most samples are duplicates: noise not measured")
    level = float(np.median(near.sigma)) / spacing
    floor = float(np.percentile(near.sigma, 10)) / spacing
    wide, growth = 0.0, np.inf
    if floor >= LOW_FLOOR:
        wide_fit = estimate_noise(points, k=48, at=at).sigma
        wide = float(np.percentile(wide_fit, 10)) / spacing
        growth = float(np.median(wide_fit)) / (level * spacing)
    if (floor < FLOOR and growth > NOISE_GROWTH) or (
            floor >= FLOOR and wide > SCALE_RATIO * level and floor < UNIFORM * level):
        why = (f"noise {level:.2f} x spacing; a tenth of the samples fit a quadric "
               f"within {floor:.2g} x spacing"
               if floor < FLOOR else
               f"fit residuals grow with the neighbourhood ({wide:.2f} vs {level:.2f} x "
               "spacing): sharp edges or sparse parts, not noise")
        residual = near.sigma / spacing
        share = float(np.mean(residual > CREASE_MISS))
        if floor <= EXACT_FIT and share >= CREASED_SHARE:
            return Choice("crust", (), level,
                          f"the samples look clean and creased ({why}; {share:.0%} miss their "
                          f"fit by over {CREASE_MISS} x spacing): the crust, then crease "
                          "flips after the filter", creases=True)
        if floor >= FLOOR:
            return Choice("crust", (), level, f"the samples look clean ({why}): the crust")
        return Choice("cocone", (), level, f"the samples look clean and smooth ({why}): the "
                                           "cocone")
    kind = "very wide" if wide >= VERY_WIDE_NOISE else "wide"
    if kind == "wide" and level < WIDE_NOISE:
        fit32 = estimate_noise(points, k=32, at=at).sigma
        grown = np.median(fit32) / np.median(near.sigma)
        misfit = np.mean(fit32 > MISFIT * near.sigma)
        kind = "light" if grown > FIT_SCALE or misfit > MISFIT_SHARE else "wide"
    # The 16-neighbour residual reads low once the noise nears the spacing; measure_noise does
    # not, and says how many neighbours reach 4 sigma: the first projections take at least as
    # many (noise of 5 x the spacing needs 256), so that they fit the surface, not the noise.
    schedule = SCHEDULES[kind]
    sigma = level * spacing
    if len(points) > 64:  # measure_noise's smallest neighbourhood
        measured = measure_noise(points, queries=SIGMA_QUERIES)
        level, sigma = measured.relative, measured.sigma
        if kind == "very wide" and measured.neighbours > schedule[0][0]:
            schedule = ((measured.neighbours, schedule[0][1]),) + schedule[1:]
    steps = ", then ".join(f"{n} with {k} neighbours" for k, n in schedule)
    return Choice("crust", schedule, level,
                  f"the samples look noisy (noise {level:.2f} x spacing on every sample): "
                  f"denoising steps first, {steps}", sigma=sigma)
