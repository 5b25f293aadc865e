"""`method="auto"`'s second try on noisy samples: the power crust, where it bounds a solid.

Denoised samples of a closed object can still leave the crust open or in pieces (thin parts,
noise near the spacing). The power crust of the samples as they are is closed by construction;
it is the right answer when the samples bound a solid, and a wrong one on an open scan or a
scene, where it closes the openings with sheets far from every sample. So it replaces the crust
only when (a) it is watertight and in one piece once its noise bubbles are gone, (b) at most
`FAR_SHARE` of its area lies farther than `FAR_SPACINGS` sample spacings from every sample,
(c) at most `UNCOVERED_SHARE` of the samples lie far from it (`uncovered_share`), and (d) its
genus is no higher than the crust's plus half the crust's boundary loops: a tube torn across
leaves two loops and one handle fewer, and a power crust with more handles than that has tunnels
through thin parts (a thin disk and a thin box of the sharp-shape bench with noise of 0.25-0.5%
of the diagonal: genus 11-22 beside a crust of genus 0 with one loop). Measured on
fertility.off's vertices with noise of 0.25% (seed 3): the crust genus 3 with two loops, the
power crust genus 4, the truth's.

A closed crust is tried too when it carries handles a few spacings wide that
`remove_small_handles` found but could not close (``n_handles_left``): no surface feature that
small is resolved by the samples, so the crust has that many handles too many, and the power
crust replaces it only when it has exactly that many fewer (besides (a) and (b)). Measured on
fertility.off's vertices with noise of 0.25% of the diagonal (seed 2): the crust had genus 5, one
handle found across a narrow gap where the moved samples lie 3.7 sigma off; the power crust
genus 4, the truth's.

Measured (noise of 0.5% and 1% of the diagonal, two seeds; the same figure for ``area > 5
spacings``): on the shared spot, fertility, fandisk and armadillo, 0 to 0.008 of the power
crust's area; on the open range scan bun000.ply, clean and with noise of 0.25% and 0.5%, 0.19 to
0.50. The denoised crust came back closed in one piece, of the true genus, in 2 of those 16
noisy runs; with this second try, in 8 (spot 4, fandisk 4; fertility and armadillo keep a wrong
genus or pieces either way).

On many samples the power crust is first built on a random `SUBSAMPLE_RATIO`-th of them
(`bounds_no_solid`), and the full one is not built where that one already shows the samples
bound no solid: more than `SUBSAMPLE_FAR_SHARE` of its area far from its samples (caps over
openings), or `SUBSAMPLE_GENUS_MARGIN` handles more than (d) allows (a thin slab riddled with
tunnels along a noisy open sheet). Measured (the raw power crust without its bubbles, an
eighth of the samples against all of them): far share 0.47 against 0.42 on the stereo scene
table_scene_mug_stereo_textured.pcd (2.2 s against 18.5 s), 0.17-0.47 against 0.33-0.40 on
bun000.ply with noise of 0.1-0.5% of the diagonal; genus 113-338 against 3-2,675 on a noisy
hemisphere (30k samples, noise of 0.1-0.5%), 332-501 against 1-3,032 on a terrain (50k, 0.1
and 0.3%). On every closed input (the shared spot, fertility, fandisk and armadillo with
noise of 0.25-1% and two seeds, 10k samples of five shapes with 0.25-1%, 100k torus samples
with 0.5%: 40 runs): far share 0.000 (the full power crust: at most 0.008, and 0.055 on the
100k torus, whose denoised crust is closed anyway), genus within 3 of the full one's.
"""

from __future__ import annotations

import logging

import numpy as np
from scipy.spatial import cKDTree

from .._components import vertex_components
from .._diagnostics import topology_fields
from .._mesh import Mesh
from .._spatial import query_in_order
from ._power_crust_cleanup import sample_spacing

logger = logging.getLogger("crustmesh")

#: A face lies far from the samples when its centroid is farther than this many sample spacings
#: (median nearest-neighbour distances) from every sample.
FAR_SPACINGS = 5.0
#: The largest share of the power crust's area that may lie far from the samples.
FAR_SHARE = 0.01
#: A sample is left out by the power crust when no vertex of it lies within this many noise
#: sigmas plus `UNCOVERED_SPACINGS` sample spacings.
UNCOVERED_SIGMAS = 6.0
UNCOVERED_SPACINGS = 2.0
#: The largest share of the samples the power crust may leave out. Measured (without its noise
#: bubbles): 0 to 0.0036 on the shared spot, fertility and fandisk with noise of 0.25-1% of the
#: diagonal (two seeds), 0.002-0.027 on armadillo.obj with 0.25-0.5%, 0.068 and 0.21 with 1%
#: (thinner limbs, but closed with the true genus 0 where the crust stays open); 0.88 on two
#: tori 2.3 tube radii apart with noise of 1% (a quarter of the tube radius), whose power crust
#: fell apart into bubbles beside a piece of 135 vertices.
UNCOVERED_SHARE = 1 / 3
#: A closed piece of the power crust whose bounding box has a diagonal of at most this many noise
#: sigmas, beside a bigger piece, is a noise bubble (measured: 3-10.5 sigma on armadillo.obj's
#: vertices with noise of 0.5-1% of the diagonal, beside a main sheet of 57-130 sigma).
BUBBLE_SIGMAS = 16.0
#: `bounds_no_solid` reads the power crust of every this-many-th sample, when that leaves at
#: least `SUBSAMPLE_MIN` of them.
SUBSAMPLE_RATIO = 8
SUBSAMPLE_MIN = 4000
#: The share of the subsample's power crust area far from its samples above which the full
#: power crust is not tried (5 x `FAR_SHARE`: a margin for the subsample's coarser spacing).
SUBSAMPLE_FAR_SHARE = 0.05
#: Handles of the subsample's power crust beyond what (d) allows, above which the full power
#: crust is not tried.
SUBSAMPLE_GENUS_MARGIN = 10


def is_closed(mesh: Mesh) -> bool:
    """Whether `mesh` (with diagnostics) is watertight and in one piece."""
    d = mesh.diagnostics
    return bool(d.is_watertight) and d.n_components == 1


def drop_bubbles(mesh: Mesh, sigma: float) -> tuple[Mesh, int]:
    """Remove the closed pieces no bigger than `BUBBLE_SIGMAS` x `sigma` beside a bigger piece.

    Parameters
    ----------
    mesh : Mesh
        A power crust surface; its ``face_data`` is kept for the faces that stay.
    sigma : float
        The samples' noise, in the mesh's units.

    Returns
    -------
    mesh : Mesh
        The surface without the bubbles, its unused vertices removed (the same object when
        there is none).
    n_bubbles : int
    """
    faces, vertices = mesh.faces, mesh.vertices
    if not len(faces):
        return mesh, 0
    n = len(vertices)
    label = vertex_components(n, faces)
    face_label = label[faces[:, 0]]
    pieces = np.unique(face_label)
    if len(pieces) == 1:
        return mesh, 0
    used = np.zeros(n, dtype=bool)
    used[faces.ravel()] = True
    low = np.full((label.max() + 1, 3), np.inf)
    high = np.full((label.max() + 1, 3), -np.inf)
    np.minimum.at(low, label[used], vertices[used])
    np.maximum.at(high, label[used], vertices[used])
    size = np.linalg.norm(high - low, axis=1)
    biggest = pieces[np.argmax(size[pieces])]
    bubble = size <= BUBBLE_SIGMAS * sigma
    bubble[biggest] = False
    keep = ~bubble[face_label]
    n_bubbles = int(np.count_nonzero(bubble[pieces]))
    if not n_bubbles:
        return mesh, 0
    kept = faces[keep]
    remap = np.full(n, -1, dtype=np.int64)
    stay = np.unique(kept)
    remap[stay] = np.arange(len(stay))
    out = Mesh(vertices[stay], remap[kept],
               face_data={k: v[keep] for k, v in mesh.face_data.items()},
               medial_axis=mesh.medial_axis)
    return out, n_bubbles


def uncovered_share(mesh: Mesh, samples: np.ndarray, sigma: float, spacing: float) -> float:
    """Return the share of `samples` with no vertex of `mesh` near (see `UNCOVERED_SIGMAS`).

    Parameters
    ----------
    mesh : Mesh
    samples : (N, 3) ndarray of float64
        In the mesh's units.
    sigma, spacing : float
        The samples' noise and their median nearest-neighbour distance, in the same units.

    Returns
    -------
    float
        In [0, 1]; 1 for a mesh without vertices.
    """
    if not len(mesh.vertices) or not len(samples):
        return 1.0 if len(samples) else 0.0
    reach = UNCOVERED_SIGMAS * sigma + UNCOVERED_SPACINGS * spacing
    near = query_in_order(cKDTree(mesh.vertices), samples, distance_upper_bound=reach)[0]
    return float(np.count_nonzero(np.isinf(near))) / len(samples)


def far_share(mesh: Mesh, samples: np.ndarray, spacing: float | None = None) -> float:
    """Return the share of `mesh`'s area over `FAR_SPACINGS` sample spacings from the samples.

    Parameters
    ----------
    mesh : Mesh
    samples : (N, 3) ndarray of float64
        In the mesh's units.
    spacing : float, optional
        The samples' `sample_spacing`, when the caller has it.

    Returns
    -------
    float
        In [0, 1]; 1 for a mesh of zero area.
    """
    spacing = sample_spacing(samples) if spacing is None else spacing
    tree = cKDTree(samples)
    corners = mesh.vertices[mesh.faces]
    area = 0.5 * np.linalg.norm(np.cross(corners[:, 1] - corners[:, 0],
                                         corners[:, 2] - corners[:, 0]), axis=1)
    total = float(area.sum())
    if total <= 0:
        return 1.0
    far = query_in_order(tree, corners.mean(axis=1),
                         distance_upper_bound=FAR_SPACINGS * spacing)[0]
    return float(area[np.isinf(far)].sum()) / total


def _what_the_crust_left(crust: Mesh) -> str:
    """Return the clause of ``auto_reason`` saying why the power crust is tried."""
    d = crust.diagnostics
    if is_closed(crust) and d.genus is not None and d.n_handles_left:
        handles = "handle" if d.n_handles_left == 1 else "handles"
        return (f"the denoised crust has genus {d.genus} with {d.n_handles_left} {handles} a "
                "few spacings wide left in")
    pieces = "one piece" if d.n_components == 1 else f"{d.n_components} pieces"
    return f"the denoised crust left {d.n_boundary_edges} boundary edges in {pieces}"


def _loops(n: int) -> str:
    return f"{n} boundary loop" + ("" if n == 1 else "s")


def subsample(samples: np.ndarray) -> np.ndarray | None:
    """Return a random `SUBSAMPLE_RATIO`-th of `samples` (seeded), or None when too few.

    Parameters
    ----------
    samples : (N, 3) ndarray of float64

    Returns
    -------
    (N // SUBSAMPLE_RATIO, 3) ndarray of float64 or None
        In the input order; None when that would be under `SUBSAMPLE_MIN` samples.
    """
    n = len(samples) // SUBSAMPLE_RATIO
    if n < SUBSAMPLE_MIN:
        return None
    rng = np.random.default_rng(0)
    return samples[np.sort(rng.choice(len(samples), n, replace=False))]


def bounds_no_solid(crust: Mesh, power: Mesh, samples: np.ndarray, sigma: float) -> str | None:
    """Say why the samples bound no solid, from the power crust of a `subsample` of them.

    Parameters
    ----------
    crust : Mesh
        The denoised samples' crust, with diagnostics, as for `judge`.
    power : Mesh
        The raw power crust of `samples`.
    samples : (M, 3) ndarray of float64
        The subsample, in the mesh's units.
    sigma : float
        The samples' measured noise, in the same units.

    Returns
    -------
    str or None
        One clause for ``diagnostics.auto_reason`` when the power crust (without its noise
        bubbles) puts more than `SUBSAMPLE_FAR_SHARE` of its area far from every sample, or
        has `SUBSAMPLE_GENUS_MARGIN` handles more than (d) allows; None otherwise.
    """
    closed, _ = drop_bubbles(power, sigma)
    if not len(closed.faces):
        return None
    left = _what_the_crust_left(crust)
    every = f"the power crust of every {SUBSAMPLE_RATIO}th sample"
    share = far_share(closed, samples)
    if share > SUBSAMPLE_FAR_SHARE:
        return (f"{left}; {every} puts {share:.0%} of its area over {FAR_SPACINGS:g} spacings "
                "from them (the samples bound no solid): kept the crust")
    from ..quality import mesh_topology

    d = crust.diagnostics
    genus = mesh_topology(closed.faces, closed.n_vertices).genus
    loops = len(d.openings or ())
    if (genus is not None and d.genus is not None
            and genus > d.genus + loops // 2 + SUBSAMPLE_GENUS_MARGIN):
        return (f"{left}; {every} has genus {genus} where the crust has {d.genus} with "
                f"{_loops(loops)} (a slab of tunnels: the samples bound no solid): kept the crust")
    return None


def judge(crust: Mesh, power: Mesh, samples: np.ndarray, sigma: float) -> tuple[bool, str]:
    """Decide whether `power` should replace the open `crust`, and say why.

    Parameters
    ----------
    crust : Mesh
        The denoised samples' crust, with diagnostics: not closed (see `is_closed`), or closed
        with ``n_handles_left`` handles a few spacings wide in it.
    power : Mesh
        The power crust of the samples as they are, cleaned or not (the clean-up keeps its
        topology and moves it by a fraction of the spacing).
    samples : (N, 3) ndarray of float64
        The samples, in both meshes' units.
    sigma : float
        The samples' measured noise, in the same units.

    Returns
    -------
    replace : bool
    reason : str
        One clause for ``diagnostics.auto_reason``.
    """
    d = crust.diagnostics
    left = _what_the_crust_left(crust)
    spurious = is_closed(crust) and d.genus is not None and bool(d.n_handles_left)
    closed, n_bubbles = drop_bubbles(power, sigma)
    if not len(closed.faces):
        return False, f"{left}; the power crust is empty: kept the crust"
    spacing = sample_spacing(samples)
    share = far_share(closed, samples, spacing)
    if share > FAR_SHARE:
        return False, (f"{left}; the power crust puts {share:.0%} of its area over "
                       f"{FAR_SPACINGS:g} spacings from every sample (the samples bound no "
                       "solid): kept the crust")
    left_out = uncovered_share(closed, samples, sigma, spacing)
    if left_out > UNCOVERED_SHARE:
        return False, (f"{left}; the power crust leaves {left_out:.0%} of the samples over "
                       f"{UNCOVERED_SIGMAS:g} sigma and {UNCOVERED_SPACINGS:g} spacings from "
                       "it: kept the crust")
    from ..quality import mesh_topology

    topology = mesh_topology(closed.faces, closed.n_vertices)
    if not (topology.is_watertight and topology.n_components == 1):
        return False, (f"{left}; the power crust is no better ({topology.n_components} "
                       f"pieces, watertight {topology.is_watertight}): kept the crust")
    if spurious and topology.genus != d.genus - d.n_handles_left:
        return False, (f"{left}; the power crust has genus {topology.genus}, not "
                       f"{d.genus - d.n_handles_left}: kept the crust")
    torn = len(d.openings or ()) // 2
    if d.genus is not None and topology.genus is not None and topology.genus > d.genus + torn:
        return False, (f"{left}; the power crust has genus {topology.genus} where the crust "
                       f"has {d.genus} with {_loops(len(d.openings or ()))} (tunnels through "
                       "thin parts): kept the crust")
    bubbles = f" ({n_bubbles} noise bubbles dropped)" if n_bubbles else ""
    return True, (f"{left}; the power crust of the samples{bubbles} is closed and follows "
                  "them: the power crust instead")


def without_bubbles(power: Mesh, sigma: float) -> Mesh:
    """Return `power` (with diagnostics) without its noise bubbles, its diagnostics updated."""
    closed, n_bubbles = drop_bubbles(power, sigma)
    if not n_bubbles:
        return power
    from ..quality import mesh_topology

    topology = mesh_topology(closed.faces, closed.n_vertices)
    closed.diagnostics = power.diagnostics.replace(
        n_faces=closed.n_faces, n_stray_components=n_bubbles, **topology_fields(topology))
    return closed
