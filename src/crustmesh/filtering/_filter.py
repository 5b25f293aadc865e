"""`filter_crust`: from the raw crust to a manifold, oriented, watertight surface.

Design
------
The raw crust of a good sample is already close to the surface: our measurements on uniform
random samples of the built-in shapes show that every crust triangle lies within ~25 degrees of
the pole vectors, and that the surplus (up to twice the faces of the true surface) comes from
nearly flat Delaunay slivers whose four faces are all in the crust (both diagonals of a flat
quadrilateral). The filter therefore spends its effort on choosing among near-coplanar
alternatives and on guaranteeing the output rules, in this order:

1. **Clean input** (native). Degenerate faces (repeated index, or area below 1e-12 of the squared
   longest edge) and exact duplicates (native) are dropped: rules "degenerate", "duplicate".
   With ``openings="keep"`` (or "auto" finding them) so are the candidates spanning a real
   opening (`opening_faces`: over 8 local spacings long), rule "opening"; the hole patches
   (steps 8-9) then leave the loops through their vertices open.
2. **Normal filtering** (native; Amenta, Bern & Kamvysselis 1998). A face is dropped when its
   normal makes more than `max_angle_deg` with the (unoriented) pole vectors at its vertices,
   ``|cos| < cos(max_angle_deg)``. By default (``normal_test="any"``) the face survives when at
   least one vertex agrees; ``"all"`` asks every vertex with a finite pole vector to agree. The
   default, 60 degrees on any vertex, is the crust paper's kind of *large-angle* filter, not the
   cocone's pi/8. Measured: on uniform samples of the built-in shapes every crust triangle is
   within ~25 degrees of its poles, so the filter removes nothing there; on real meshes'
   vertices (not epsilon-samples) and at sharp creases the pole vectors deviate by 40-90 degrees
   from true faces (fandisk: 90th percentile 44 degrees), and the "all vertices" test at 60 or 85
   degrees opened holes no later step could close (fandisk 197 -> 365 boundary edges, block.mat
   307 -> 662). Its job is to drop faces standing across the surface.
3. **Umbrellas** (native; Adamy, Giesen & John 2000/2002). In the tangent plane of each sample
   (perpendicular to its pole vector) every candidate triangle at the sample is an angular wedge.
   The sample's umbrella is the cycle of wedges that winds exactly once around it (a disk whose
   projection does not fold) and minimises the sum of ``cost * angle`` over its wedges: the
   weighting by angle makes one big triangle and two small ones covering the same angle
   comparable. The cost of a triangle is ``R / h + 2 (1 - min |cos|)``: R its circumradius (the
   radius of the smallest ball through its vertices, the "small empty ball" preference), h the
   mean nearest-candidate-neighbour distance of its vertices, and the alignment term. The exact
   minimum is found by a shortest path over the angularly sorted neighbours, started at every
   wedge that crosses a reference ray. A vertex whose candidates leave an empty half-plane, or
   that has no once-winding cycle (a real boundary, a sharp corner the pole vector misjudges), gets
   no umbrella (`FilterResult.no_umbrella`) and abstains. A triangle is *agreed* when all its
   voting vertices (at least two) chose it.
4. **Sharp edges** (native; Amenta, Choi, Dey & Leekha 2000), when ``sharp_angle_deg > 0``.
   Repeatedly remove candidates at an edge with a single candidate or whose candidates all fit a
   wedge narrower than `sharp_angle_deg`, except agreed triangles: protecting them keeps the
   pruning from eating the surface from a real boundary or from a missing triangle inward. Off by
   default, measured: at 10 degrees it turned knot.pts from watertight to 211 boundary edges and
   block.mat from 318 to 379; at 30 degrees fertility and armadillo kept more holes. The final
   cleanup and the completion rules already exclude every configuration it would remove.
5. **Outer sheet** (native). Walk the outside of the candidate complex from, per
   vertex-connected component, the triangle a ray from +x meets first, crossing each edge to the
   next candidate in the angular order around the edge on the outer side. With
   ``outer_sheet=True`` candidates never reached from either side (inner sheets, the lower faces
   of flat slivers) are removed; with the default ``"prefer"`` they only vote in no umbrella and
   come last in the completion. Measured: removing them makes the uniform torus and knot samples
   watertight on its own, but on real meshes' vertices the walk leaks through the candidates'
   holes and picks caps over concave parts (armadillo: 1,580 boundary edges removing, 77
   preferring, before hole filling).
6. **Umbrellas again and completion** (native). Umbrellas are recomputed on the survivors; the
   agreed triangles form the start set and the remaining candidates are added greedily, most
   votes first, then cheapest, whenever every corner keeps a valid partial fan (each edge in at
   most two faces, wedges not overlapping in the tangent plane, consistent ccw order, a fan closing
   into a disk only if it is its vertex's only fan). This fills the holes left where umbrellas
   disagree, with candidate triangles, without breaking the rules.
7. **Cleanup and orientation** (native). Until nothing changes: an edge in more than two faces
   keeps its two cheapest ("edge"); a vertex whose faces form several fans keeps the largest
   ("vertex"); a breadth-first orientation over the manifold edges removes each face that
   conflicts with its already oriented neighbours ("orientation"). Every round removes faces or
   stops, so it terminates, and at the fixpoint the output rules hold by construction, whatever
   the input. Finally each component is turned so that the face a ray from +x meets first faces
   +x: outward, from the geometry, per component.
8. **Small holes** (native), with `fill_holes`. Each boundary loop of at most `max_hole_edges`
   edges is closed by its minimum-area triangulation (dynamic programming over the loop,
   Barequet & Sharir; Liepa) that adds no edge already in the mesh, and step 7 runs again on the
   result (the patches are the first to go at a conflict). Longer loops stay boundaries. The
   default, 60 edges, was measured against 20: it closes fandisk's six crease holes (205
   boundary edges; the result stays 1.2-1.35% of the diagonal from the true surface either
   way), cuts the crust of a 20k torus with noise of 0.1% of the diagonal from 2,085 to 255
   boundary edges, and leaves a single range scan open (bun000: its 586-edge outer border).
   Before the patches, *facing loops* (`join_facing_loops`): at a concave junction (a
   column standing on a slab) the umbrellas of both walls can leave the corner out all the way
   round, so the crust is two pieces whose boundary loops face each other a spacing or two
   apart; two loops of different components, every vertex of each within 3 mean edge lengths
   of the other, are joined by one strip of Delaunay faces (the minimum cut of step 9, taken
   only as an annulus: nothing crossing, no boundary added). Measured: block.mat's bottom
   column (loops of 56 and 53 edges) had come out as its own closed shell, each loop capped by
   its minimum-area patch, two shells back to back at z = -10.
9. **Delaunay patches** (`delaunay_patches`), with `fill_holes`: each loop still open, of at most
   `max_delaunay_edges` edges is closed by faces of the samples' Delaunay triangulation chosen
   by a minimum cut between the tetrahedra the oriented mesh puts inside and outside (Tight
   Cocone's marking, locally), peeling the mesh around the hole where it contradicts itself;
   a patch is taken only when it closes its loops as disks, keeps the manifold, crosses
   nothing and leaves out no sample the stray step would not put back. Measured: it closes
   block.mat's 88-edge loop along its sharp edges (the minimum-area patch could not); hippo's
   six thin-part loops (52-129 edges) and knot.pts's cocone loop (19) stay open. Run first,
   before the minimum-area patches, it closed most loops (fandisk 20 of 24) but no result came
   closer to the truth (fandisk 1.4% of the diagonal: the faces that cut the creases' corners
   are the umbrellas' own next to the holes) and the filter took 2-3 times as long.
10. **Small handles** (`remove_small_handles`), with `fill_holes`: at sharp edges the umbrellas
   can leave a tunnel one or two sample spacings wide (chord triangles under the edge facing
   into the solid; the mesh is watertight but of the wrong genus). Around the faces that face
   away from a corner's mean normal, every vertex whose two-ring neighbourhood is not a disk
   is cut out with its faces, and the cut is closed by Delaunay patches (each loop by a
   disk); the result is taken only when the genus went down and no boundary edge or
   component was added. On a mesh without folds it costs one pass over the faces.

The Delaunay context: step 9 triangulates the samples once more (only when a loop is left),
because the crust's own triangulation (of samples and poles) is gone by then and the cocone's
is released before the filter; the candidates of both are faces of the samples' triangulation.

Guarantees: for any input that does not raise, every edge is in at most two output faces, every
vertex's faces form one fan (a disk, or a half-disk on a boundary), there are no duplicate or
degenerate faces, and adjacent faces are consistently oriented. Watertightness is the goal on
good samples, not a guarantee.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .._rows import stable_argsort
from .._spatial import spatial_order
from .._validation import as_faces, as_points
from ..delaunay import require_native
from ..errors import InputError
from ._delaunay_patches import delaunay_patches
from ._facing_loops import join_facing_loops
from ._handles import remove_small_handles
from ._nesting import orient_components
from ._openings import (
    OPENING_AREA_SHARE,
    area_share,
    opening_faces,
    pieces_clear_of,
    wide_loop_rim,
)
from ._strays import merge_stray_pieces

logger = logging.getLogger(__name__)

__all__ = ["FilterResult", "filter_crust"]

# Native state codes (cpp/filtering.hpp) -> rule names.
_OUTER_MODES = {False: 0, True: 1, "prefer": 2}
RULES = ("kept", "duplicate", "normal", "sharp_edge", "outer_sheet", "umbrella", "edge",
         "vertex", "orientation")


@dataclass(frozen=True, repr=False)
class FilterResult:
    """What `filter_crust` kept, and why it removed the rest.

    Attributes
    ----------
    faces : (F, 3) ndarray of int64
        Kept faces as rows of the input points, consistently oriented, outward (counter-clockwise
        seen from the outside of the solid): a closed shell inside an odd number of other closed
        shells (the inner wall of a hollow object) faces inward, every other component has
        positive signed volume when closed; open pieces other than the largest agree with the
        sheet nearest to them.
    removed : dict of str to int
        Input faces removed, per rule, each face counted once under the first rule that removed
        it: "degenerate", "opening" (spanning an opening), "duplicate", "normal", "sharp_edge",
        "outer_sheet", "umbrella" (a candidate neither agreed by the umbrellas nor admitted by
        the completion), "edge", "vertex", "orientation" (the final cleanup), "peeled" (next
        to a hole, rebuilt by its Delaunay patch), "handle" (around a handle a few spacings
        wide, replaced by a Delaunay patch), "stray" (in a small piece next to a bigger sheet),
        "split" (replaced by the faces that insert a left-out sample).
    n_holes_filled : int
        Boundary loops patched with faces that are not candidates: facing-loop strips,
        minimum-area patches and Delaunay patches.
    n_faces_filled : int
        Faces of those patches that were kept.
    no_umbrella : (N,) ndarray of bool
        Vertices that could not get an umbrella from their surviving candidates (including
        vertices with no candidate at all).
    source : (F,) ndarray of int64
        Row of the input `faces` each output face comes from; -1 for faces of the hole patches
        and of the insertion of left-out samples.
    n_stray_components : int
        Components of a few faces dropped because they lay within a few sample spacings of a
        bigger sheet (`merge_stray_pieces`).
    n_inserted : int
        Samples in no face that were inserted into the face or edge of the sheet nearest them.
    n_left_out : int
        Samples still in no face (exact duplicates not counted).
    n_inner_shells : int
        Closed shells turned to face inward because they lie inside an odd number of others.
    n_holes_delaunay : int
        Boundary loops closed with Delaunay faces (`delaunay_patches`), counted in
        `n_holes_filled` too; their faces are in `n_faces_filled`.
    n_handles_removed : int
        Handles a few sample spacings wide cut out and closed with Delaunay faces
        (`remove_small_handles`); the new faces are in `n_faces_filled`.
    n_handles_left : int
        Such handles found but left in the mesh: no cut's disks closed them.
    n_loops_joined : int
        Boundary loops closed by `join_facing_loops`: pairs of loops facing each other across a
        gap (as at a concave junction) joined by a strip of Delaunay faces, and the loops the
        strip's region reached, closed with it; counted in `n_holes_filled` too, their faces in
        `n_faces_filled`.
    n_completion_groups : int
        Edge-connected groups of candidates that the umbrellas did not agree on but the
        completion step admitted (each closes, or helps close, a gap between umbrellas).
    n_faces_completed : int
        Candidates admitted by the completion step and kept.
    openings_kept : bool
        Whether the candidates spanning openings were refused (``openings="keep"``, or "auto"
        finding them) or "auto" found wide loops to leave open; no patch then closes a loop
        through their vertices.
    timings : dict of str to float
        Wall-clock seconds per step.
    """

    faces: np.ndarray
    removed: dict[str, int]
    n_holes_filled: int
    n_faces_filled: int
    no_umbrella: np.ndarray
    source: np.ndarray
    n_stray_components: int = 0
    n_inserted: int = 0
    n_left_out: int = 0
    n_inner_shells: int = 0
    n_holes_delaunay: int = 0
    n_handles_removed: int = 0
    n_handles_left: int = 0
    n_loops_joined: int = 0
    n_completion_groups: int = 0
    n_faces_completed: int = 0
    openings_kept: bool = False
    timings: dict[str, float] = field(default_factory=dict)

    def __repr__(self) -> str:
        removed = ", ".join(f"{k} {v}" for k, v in self.removed.items() if v)
        timings = ", ".join(f"{k} {v:.3f} s" for k, v in self.timings.items())
        return (f"FilterResult(faces={len(self.faces)}, removed: {removed or 'none'}, "
                f"completed {self.n_completion_groups} ({self.n_faces_completed} faces), "
                f"holes filled {self.n_holes_filled} ({self.n_faces_filled} faces), "
                f"no umbrella {int(self.no_umbrella.sum())}, timings: {timings})")


def filter_crust(
    points: ArrayLike,
    faces: ArrayLike,
    pole_vectors: ArrayLike,
    *,
    max_angle_deg: float = 60.0,
    sharp_angle_deg: float = 0.0,
    outer_sheet: bool | str = "prefer",
    fill_holes: bool = True,
    max_hole_edges: int = 60,
    normal_test: str = "any",
    max_delaunay_edges: int = 200,
    openings: str = "cover",
) -> FilterResult:
    """Filter crust triangles into a manifold, consistently oriented surface.

    Parameters
    ----------
    points : (N, 3) array_like of float
        The samples (the crust's vertices), any units.
    faces : (K, 3) array_like of int
        Candidate triangles (the raw crust) as rows of `points`, in any vertex order.
    pole_vectors : (N, 3) array_like of float
        Unoriented normal estimates per sample (``Poles.vectors``); NaN rows are allowed (merged
        duplicates): such a vertex neither vetoes a face in the normal test nor votes for one.
    max_angle_deg : float
        Largest angle, in degrees within (0, 90], between a face's normal and the pole vectors
        of its vertices (see `normal_test`). Default: 60 (see the module notes for why).
    sharp_angle_deg : float
        An edge whose candidate triangles all fit a wedge narrower than this (degrees, in
        [0, 180)) is sharp; 0 turns the sharp-edge pruning off. Default: 0 (see the notes).
    outer_sheet : bool or "prefer"
        True removes the candidates the walk over the outside does not reach; "prefer" keeps
        them as a last resort; False skips the walk. Default: "prefer".
    fill_holes : bool
        Complete the agreed umbrellas with further candidate triangles, then close the boundary
        loops of at most `max_hole_edges` edges. Default: True.
    max_hole_edges : int
        Longest boundary loop (in edges) closed by a minimum-area patch; shorter than 3 turns the
        patching off. Default: 60.
    normal_test : {"any", "all"}
        Whether one vertex ("any") or every vertex ("all") must pass the normal test.
        Default: "any".
    max_delaunay_edges : int
        Longest boundary loop (in edges) closed with faces of the samples' Delaunay
        triangulation (`delaunay_patches`) before the minimum-area patches; used only when
        `max_hole_edges` is 3 or more. Default: 200 (hippo.mat's open thin parts have loops of
        up to 129 edges; a single range scan's outer border, bun000's 586, stays open).
    openings : {"cover", "keep", "auto"}
        Candidates that span an opening (`opening_faces`: over 8 local spacings long, and those
        edge-connected to them over 4) are the Delaunay triangles over a range scan's border, a
        cut-off cap or a rim on the convex hull. "cover" keeps them as candidates; "keep"
        refuses them (rule "opening"); "auto" refuses them when they hold at least
        `OPENING_AREA_SHARE` of the candidates' area, and then patches only the loops through
        none of their vertices (the sampling gaps, not the openings), and keeps them otherwise
        (`FilterResult.openings_kept` says which). "auto" also leaves open the boundary loops
        that `wide_loops` finds when the area they enclose, with that of the candidates
        spanning openings, reaches that share (openings no candidate spans, as on denoised
        samples). Default: "cover".

    Returns
    -------
    FilterResult

    Raises
    ------
    ValueError
        If a shape is wrong, an index is out of range, or an option is outside its range.
    BackendUnavailableError
        If the native module was not built.

    Notes
    -----
    O(K log K) time, dominated by the native adjacency and umbrella steps; the per-vertex
    umbrella search runs in parallel with TBB. The output rules hold for every input; see the
    module documentation for the steps and the choices behind them.

    References
    ----------
    N. Amenta, M. Bern, M. Kamvysselis, "A new Voronoi-based surface reconstruction algorithm",
    SIGGRAPH 1998.
    N. Amenta, S. Choi, T. K. Dey, N. Leekha, "A simple algorithm for homeomorphic surface
    reconstruction", SoCG 2000 (the Cocone).
    U. Adamy, J. Giesen, M. John, "Surface reconstruction using umbrella filters", Computational
    Geometry 21 (2002) 63-86.
    T. K. Dey, S. Goswami, "Tight Cocone: a water-tight surface reconstructor", SM 2003.

    Examples
    --------
    >>> import crustmesh
    >>> sample = crustmesh.datasets.sphere(2000, rng=0)
    >>> crust = crustmesh.reconstruct(sample.points, filter=None)
    >>> result = filter_crust(sample.points, crust.faces, crust.vertex_data["pole_vector"])
    >>> len(result.faces) == 2 * 2000 - 4  # closed, genus 0: F = 2V - 4 (Euler)
    True
    """
    started = time.perf_counter()
    pts = as_points(points)
    n = len(pts)
    tri = as_faces(faces, n)
    n_rows = len(tri)
    normals = np.asarray(pole_vectors, dtype=np.float64)
    if normals.shape != (n, 3):
        raise InputError(f"pole_vectors must have shape ({n}, 3) like points; got {normals.shape}")
    normals = np.ascontiguousarray(normals)
    if not (0 < float(max_angle_deg) <= 90):
        raise InputError(f"max_angle_deg must lie in (0, 90]; got {max_angle_deg!r}")
    if normal_test not in ("any", "all"):
        raise InputError(f"normal_test must be one of 'any', 'all'; got {normal_test!r}")
    if outer_sheet not in (True, False, "prefer"):
        raise InputError(f"outer_sheet must be True, False or 'prefer'; got {outer_sheet!r}")
    if openings not in ("cover", "keep", "auto"):
        raise InputError(f"openings must be one of 'cover', 'keep', 'auto'; got {openings!r}")
    if not (0 <= float(sharp_angle_deg) < 180):
        raise InputError(f"sharp_angle_deg must lie in [0, 180); got {sharp_angle_deg!r}")
    native = require_native("filter_crust (the umbrella filter)")
    timings: dict[str, float] = {}
    removed = dict.fromkeys(RULES[1:], 0)
    removed = {"degenerate": 0, "opening": 0, **removed, "peeled": 0, "handle": 0}

    # The kernels chase vertex and face ids through their adjacency: number the vertices along
    # a space-filling curve and the faces by their first vertex, so that neighbours are near in
    # memory (the results are mapped back at the end).
    t0 = time.perf_counter()
    perm = spatial_order(pts)
    inv = np.empty_like(perm)
    inv[perm] = np.arange(n)
    pts, normals = np.take(pts, perm, axis=0), np.take(normals, perm, axis=0)
    tri = np.take(inv, tri)
    rows = stable_argsort(np.minimum(np.minimum(tri[:, 0], tri[:, 1]), tri[:, 2]), n)
    tri = np.take(tri, rows, axis=0)

    # 1-2. Per-triangle geometry (native): degenerate faces, normal test, cost.
    geometry = native.face_geometry(pts, np.ascontiguousarray(tri), normals,
                                    math.cos(math.radians(float(max_angle_deg))),
                                    normal_test == "all")
    good = ~np.asarray(geometry["flat"], dtype=bool)
    removed["degenerate"] = int(len(tri) - np.count_nonzero(good))
    openings_kept, rim, opening_area = False, None, 0.0
    if openings != "cover":
        opening = opening_faces(tri, np.asarray(geometry["span"]))
        opening_area = area_share(pts, tri[good], opening[good]) if opening.any() else 0.0
        openings_kept = openings == "keep" or opening_area >= OPENING_AREA_SHARE
        if openings_kept:
            removed["opening"] = int(np.count_nonzero(opening & good))
            if openings == "auto":  # patch the loops clear of the openings only
                rim = np.zeros(n, dtype=bool)
                rim[tri[opening & good].ravel()] = True
            good &= ~opening
    rows, tri = rows[good], tri[good]
    alive = np.asarray(geometry["alive"])[good]
    cost = np.ascontiguousarray(np.asarray(geometry["cost"])[good])
    timings["geometry"] = time.perf_counter() - t0

    # 3-7. Native graph work.
    t0 = time.perf_counter()
    out = native.filter_crust(
        pts, np.ascontiguousarray(tri), normals, cost, alive,
        math.radians(float(sharp_angle_deg)), _OUTER_MODES[outer_sheet], 4 if fill_holes else 0,
    )
    for name, seconds in out["timings"]:
        timings[name] = timings.get(name, 0.0) + seconds
    timings["native"] = time.perf_counter() - t0
    state = np.asarray(out["state"])
    counts = np.bincount(state, minlength=len(RULES))
    for code, name in enumerate(RULES[1:], start=1):
        removed[name] = int(counts[code])
    kept = np.flatnonzero(state == 0)
    oriented = _apply_flip(tri[kept], np.asarray(out["flip"])[kept])
    source = rows[kept]
    n_holes_filled = n_faces_filled = 0

    # 8. Small holes left: minimum-area triangulations of their loops, then the cleanup again;
    # 9. the loops still open: Delaunay patches (peeling around them where needed).
    n_holes_delaunay = 0
    n_handles_removed = n_handles_left = 0
    n_loops_joined = 0
    if fill_holes and max_hole_edges >= 3 and out["n_boundary_edges"] > 0:
        # 8a. Two loops facing each other across a gap (a concave junction): one strip.
        t0 = time.perf_counter()
        face_cost = cost[kept]
        strips = join_facing_loops(pts, oriented, tri, max_edges=int(max_delaunay_edges),
                                   avoid=rim)
        if strips.n_loops:  # the strips' faces are checked: the cleanup keeps them first
            face_cost = np.concatenate([face_cost[strips.keep], np.zeros(len(strips.faces))])
            oriented, source, removed["peeled"] = _swap_faces(oriented, source, strips.keep,
                                                              strips.faces)
            n_loops_joined = strips.n_loops
            n_holes_filled += strips.n_loops
            n_faces_filled += len(strips.faces)
        timings["facing_loops"] = time.perf_counter() - t0
        if openings == "auto":  # 8b. wide loops left: openings where the candidates had none
            t0 = time.perf_counter()
            rim, openings_kept = wide_loop_rim(
                pts, oriented, opening_area, rim, max(int(max_hole_edges), int(max_delaunay_edges)))
            timings["wide_loops"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        patch, _, n_loops_filled = native.fill_holes(pts, oriented, int(max_hole_edges))
        patch = np.asarray(patch)
        if rim is not None and len(patch):
            clear, n_touching = pieces_clear_of(patch, rim)
            patch, n_loops_filled = patch[clear], int(n_loops_filled) - n_touching
        if len(patch):
            both = np.concatenate([oriented, patch])
            worst = float(cost.max()) + 1.0 if len(cost) else 1.0
            both_cost = np.concatenate([face_cost, np.full(len(patch), worst)])
            again = native.cleanup_faces(pts, both, np.ascontiguousarray(both_cost))
            state2 = np.asarray(again["state"])
            lost = state2[: len(oriented)][source >= 0]  # candidates only, not strips
            for code in np.unique(lost[lost != 0]):
                removed[RULES[code]] += int((lost == code).sum())
            keep2 = np.flatnonzero(state2 == 0)
            oriented = _apply_flip(both[keep2], np.asarray(again["flip"])[keep2])
            source = np.concatenate([source, np.full(len(patch), -1)])[keep2]
            n_holes_filled += int(n_loops_filled)
            n_faces_filled += int((keep2 >= len(face_cost)).sum())
        timings["hole_filling"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        closing = delaunay_patches(pts, oriented, tri, max_edges=int(max_delaunay_edges),
                                   avoid=rim)
        if closing.n_loops:
            oriented, source, n_peeled = _swap_faces(oriented, source, closing.keep,
                                                     closing.faces)
            removed["peeled"] += n_peeled
            n_holes_delaunay = closing.n_loops
            n_holes_filled += closing.n_loops
            n_faces_filled += len(closing.faces)
        timings["delaunay_patches"] = time.perf_counter() - t0

    # 10. Handles a few spacings wide (at sharp edges): cut out, closed with disks.
    if fill_holes:
        t0 = time.perf_counter()
        handles = remove_small_handles(pts, oriented, tri, max_edges=int(max_delaunay_edges))
        if handles.n_handles:
            oriented, source, removed["handle"] = _swap_faces(oriented, source, handles.keep,
                                                              handles.faces)
            n_handles_removed = handles.n_handles
            n_faces_filled += len(handles.faces)
        n_handles_left = handles.n_left
        timings["handles"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    strays = merge_stray_pieces(pts, oriented)
    source = np.asarray(source)
    removed["stray"] = int(np.count_nonzero(strays.stray & (source >= 0)))
    removed["split"] = int(np.count_nonzero(~strays.kept & ~strays.stray & (source >= 0)))
    oriented = strays.faces(oriented)
    source = np.concatenate([source[strays.kept], np.full(len(strays.new_faces), -1)])
    timings["strays"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    oriented, n_inner_shells, n_open_flipped = orient_components(pts, oriented)
    timings["nesting"] = time.perf_counter() - t0
    if n_open_flipped:
        logger.info("filter_crust: %d open pieces turned to agree with the sheet next to them",
                    n_open_flipped)
    no_umbrella = ~np.asarray(out["has_umbrella"]).astype(bool)[inv]
    # Back to the input's numbering; candidates in input order, then the hole patches.
    source = np.asarray(source)
    order = _input_order(source, n_rows)
    oriented, source = perm[oriented[order]], source[order]
    timings["total"] = time.perf_counter() - started
    logger.info("filter_crust: %d faces from %d candidates in %.2f s", len(oriented), len(tri),
                timings["total"])
    return FilterResult(
        faces=np.ascontiguousarray(oriented, dtype=np.int64),
        removed=removed,
        n_holes_filled=n_holes_filled,
        n_faces_filled=n_faces_filled,
        no_umbrella=no_umbrella,
        source=np.asarray(source, dtype=np.int64),
        n_stray_components=strays.n_stray_components,
        n_inserted=strays.n_inserted,
        n_left_out=strays.n_left_out,
        n_inner_shells=n_inner_shells,
        n_holes_delaunay=n_holes_delaunay,
        n_handles_removed=n_handles_removed,
        n_handles_left=n_handles_left,
        n_loops_joined=n_loops_joined,
        n_completion_groups=int(out["n_completion_groups"]),
        n_faces_completed=int(out["n_completed_faces"]),
        openings_kept=openings_kept,
        timings=timings,
    )


def _swap_faces(faces: np.ndarray, source: np.ndarray, keep: np.ndarray,
                new: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """Keep `faces[keep]` and append the patch faces `new` (source -1).

    Returns the faces, their sources and how many candidate faces (source >= 0) were dropped.
    """
    dropped = int(np.count_nonzero(~keep & (source >= 0)))
    return (np.concatenate([faces[keep], new]),
            np.concatenate([source[keep], np.full(len(new), -1)]), dropped)


def _input_order(source: np.ndarray, n_rows: int) -> np.ndarray:
    """Order of the output faces: by input row (`source`, (F,) in [0, n_rows)), then the patches.

    The patches (source -1) keep their order. The rows are distinct, so placing each face at its
    row does what a stable sort would.
    """
    own = np.flatnonzero(source >= 0)
    at_row = np.full(n_rows, -1, dtype=np.int64)
    at_row[source[own]] = own
    return np.concatenate([at_row[at_row >= 0], np.flatnonzero(source < 0)])


def _apply_flip(faces: np.ndarray, flip: np.ndarray) -> np.ndarray:
    """(F, 3) copy of `faces` with the rows where `flip` (F,) is set reversed."""
    out = faces.copy()
    rev = flip.astype(bool)
    out[rev] = out[rev][:, ::-1]
    return out

