"""The Power Crust: the boundary of the union of the inner power cells, and the power shape."""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from .._diagnostics import Diagnostics, topology_fields
from .._mesh import Mesh
from .._stages import StageTimer
from .._validation import as_points, check_choice, check_range
from ..delaunay import first_copies, require_native, use_parallel
from ..errors import DegenerateInputError, InputError, InputTypeError
from ..poles import POLICIES
from ..quality import mesh_topology
from ._power_crust_cleanup import CleanedCrust, clean_power_crust, sample_spacing

logger = logging.getLogger(__name__)

__all__ = ["PowerCrustResult", "RawPowerCrust", "compute_power_crust", "power_crust"]

BACKENDS = ("auto", "cgal")


# How a pole got its label (`PowerCrustResult.pole_stage`).
STAGES = ("seed", "queue", "second_pass", "default")


@dataclass(frozen=True, eq=False, repr=False)
class PowerCrustResult:
    """The power crust of a point set, its power shape and the labelled poles.

    Attributes
    ----------
    surface : Mesh
        The power crust: the power-diagram faces between inner and outer poles, triangulated
        and oriented outward (normals from the inner toward the outer pole); cleaned (see
        `power_crust`'s ``cleanup``) unless asked otherwise. Its vertices are power-diagram
        vertices (V, 3), **not** the input samples: the surface runs through (or, after pole
        merging, close to) the samples. ``face_data`` holds ``"inner_pole"`` and
        ``"outer_pole"`` (K,) rows of `poles` (-1 for an outer bounding site, which good input
        never produces) and ``"power_face"`` (K,), the power-diagram face each triangle was cut
        from. ``diagnostics`` reports the topology and timings.
    medial_axis : Mesh
        The power shape: vertices are the inner poles (M, 3) with ``vertex_data["radius"]``
        (M,), their polar radii; faces are the regular-triangulation triangles joining three
        inner poles, in no particular orientation (the power shape is a 2-complex, generally
        not a manifold); its ``edges`` are `medial_edges`.
    medial_edges : (E, 2) ndarray of int64
        Regular-triangulation edges joining two inner poles that lie in no triangle of
        `medial_axis`, as rows of ``medial_axis.vertices``.
    poles : (P, 3) ndarray of float64
        Centres of the polar balls kept (after merging), in the input's units.
    pole_radii : (P,) ndarray of float64
        Their radii (the square roots of the power-diagram weights).
    pole_inner : (P,) ndarray of bool
        The inside/outside label of each pole.
    pole_stage : (P,) ndarray of int8
        How each pole got its label: index into `STAGES` ("seed": outside the samples' bounding
        box; "queue": the priority-queue propagation; "second_pass"; "default": not reached,
        taken as outer).
    pole_hidden : (P,) ndarray of bool
        Poles whose power cell is empty (they are not vertices of the regular triangulation).
    sample_poles : (N, 2) ndarray of int64
        For every input row, its first and second pole as rows of `poles` (the pole that
        replaced it when it was merged), -1 when it has none or it was left out.
    bad_samples : (N,) ndarray of bool
        Input rows that failed the bad-pole test (all False when it was off).
    timings : dict of str to float
        Seconds per stage.
    cleanup : dict of str to int
        What the clean-up did (`CleanedCrust.counts`); empty without it.
    """

    surface: Mesh
    medial_axis: Mesh
    medial_edges: np.ndarray
    poles: np.ndarray
    pole_radii: np.ndarray
    pole_inner: np.ndarray
    pole_stage: np.ndarray
    pole_hidden: np.ndarray
    sample_poles: np.ndarray
    bad_samples: np.ndarray
    timings: dict[str, float] = field(default_factory=dict)
    cleanup: dict[str, int] = field(default_factory=dict)

    @property
    def n_inner(self) -> int:
        """Number of poles labelled inner."""
        return int(np.count_nonzero(self.pole_inner))

    @property
    def n_outer(self) -> int:
        """Number of poles labelled outer."""
        return int(len(self.pole_inner) - self.n_inner)

    def __repr__(self) -> str:
        d = self.surface.diagnostics
        rows = [
            ("surface", f"{self.surface.n_vertices} vertices, {self.surface.n_faces} faces"),
            ("watertight", d.is_watertight if d is not None else None),
            ("manifold", d.is_manifold if d is not None else None),
            ("genus", d.genus if d is not None else None),
            ("poles", f"{len(self.poles)} ({self.n_inner} inner, {self.n_outer} outer)"),
            ("medial_axis", f"{self.medial_axis.n_vertices} vertices, {self.medial_axis.n_faces} "
                            f"triangles, {len(self.medial_edges)} edges"),
            ("timings", ", ".join(f"{k} {v:.3f} s" for k, v in self.timings.items())),
        ]
        width = max(len(k) for k, _ in rows)
        return "PowerCrustResult(\n" + "\n".join(
            f"  {k.rjust(width)}: {v}" for k, v in rows) + "\n)"


def power_crust(
    points: ArrayLike,
    *,
    cleanup: bool = True,
    decimate: bool | int = False,
    log_warnings: bool = True,
    **options,
) -> PowerCrustResult:
    """Reconstruct a watertight surface and a medial-axis approximation with the Power Crust.

    1. Eight sites at the corners of a cube of half-width 4 times the largest extent of the
       samples' bounding box (centred on it) are added, so that every sample's Voronoi cell is
       bounded: each sample gets a finite first pole p1 (its farthest Voronoi vertex) and second
       pole p2 (the farthest with (v - s) . (p1 - s) <= 0). The corner sites get no poles.
    2. Poles the caller marks, the bad poles under `noise_threshold` and the poles smaller than
       `min_pole_radius` are left out, and nearly coincident polar balls are merged (see
       `merge_tolerance`). Each pole is weighted by its squared polar radius r^2.
    3. The regular triangulation of the weighted poles (CGAL ``Regular_triangulation_3``) is
       built, and the poles are labelled inner or outer by a greedy priority-queue propagation:
       poles outside the samples' bounding box start outer with confidence 1; a labelled pole
       of confidence c gives the opposite label with confidence ``c * -cos(angle p1 s p2)`` to
       the other pole of each of its samples, and its own label with confidence ``c * w`` to its
       regular-triangulation neighbours whose balls intersect deeply,
       ``w = (r1^2 + r2^2 - d^2) / (2 r1 r2) > deep_cos``; the most confident unlabelled pole is
       labelled next. A second pass labels what the queue left (see `second_pass_deep_cos`);
       anything still unreached is taken as outer.
    4. The power crust is the set of power-diagram faces between an inner and an outer pole: the
       dual polygon of each inner/outer regular-triangulation edge, fanned and oriented
       outward. It is the boundary of the union of the inner power cells, so it is always
       closed; indexed by regular-triangulation cell, every edge of it lies in exactly two faces
       and every vertex has a single fan, so it is also combinatorially a closed 2-manifold
       (geometrically, vertices of nearly degenerate cells can coincide). The power shape is
       the set of regular-triangulation triangles and edges joining inner poles.
    5. With `cleanup`, the polygons are cleaned into triangles other tools accept
       (`crustmesh.methods._power_crust_cleanup`): polygon edges shorter than 1e-3 times the
       sample spacing (the median nearest-neighbour distance) are contracted, each polygon is
       triangulated for its largest smallest angle, and faces with an angle below 1 degree are
       repaired by edge collapses and flips that keep the topology, fold no face and cross no
       face nearby, moving the surface by at most 0.25 times the spacing. Last, the pairs of
       faces that still cross (CGAL's self_intersections) are resolved by flips, collapses and
       vertex moves checked against the whole mesh.

    Parameters
    ----------
    points : (N, 3) array_like of float
        Samples of a closed surface, in any units. Exact duplicates are merged and counted.
    **options
        The parameters of steps 1-4, passed to `compute_power_crust`: ``exclude_poles``,
        ``noise_threshold``, ``bad_pole_policy``, ``min_pole_radius``, ``merge_tolerance``,
        ``deep_cos``, ``second_pass_deep_cos`` and ``backend``.
    cleanup : bool
        Clean the triangles (step 5). False returns each power face fanned from one vertex, as
        the power diagram gives it: zero-area faces and needles included. Default: True.
    decimate : bool or int
        After the clean-up, collapse edges (CGAL's Surface_mesh_simplification, Lindstrom-Turk
        cost, link condition kept) until the surface has about this many vertices; True means
        the number of distinct samples (the power crust has several times as many). Needs
        `cleanup`. Default: False.
    log_warnings : bool
        Log the warnings (unlabelled poles, faces at a bounding site, ...); they are in
        ``surface.diagnostics.warnings`` either way. Default: True.

    Returns
    -------
    PowerCrustResult
        ``.surface`` (the power crust `Mesh`), ``.medial_axis`` (the power shape `Mesh`),
        ``.medial_edges``, the labelled poles, ``.n_inner``, ``.n_outer`` and ``.timings``.

    Raises
    ------
    ValueError
        If `points` is not (N, 3) and finite, `exclude_poles` has the wrong shape or type, or a
        threshold is out of range.
    DegenerateInputError
        Fewer than 4 distinct points, or all points coplanar or collinear.
    BackendUnavailableError
        The native module is not built.

    See Also
    --------
    crustmesh.poles.compute_poles : Poles of the unbounded Voronoi diagram.

    Notes
    -----
    Cost: one Delaunay triangulation of N + 8 points and one regular triangulation of at most
    2N weighted poles (usually far fewer after merging), O(N log N) expected for well-sampled
    smooth surfaces; labelling and extraction are linear in the triangulation's size. All of it
    runs in native code with the GIL released; only the result crosses into Python. Both
    triangulations insert in parallel exactly when `crustmesh.delaunay` does (see
    `crustmesh.delaunay.use_parallel`). The output does not depend on CGAL's memory layout: the
    same input gives the same arrays on every run.

    The guarantees of the paper (the power crust is within O(r) of the surface and its normals
    converge) hold for an r-sample with small r; on undersampled or noisy input the crust stays
    watertight but may pick up extra handles or pockets: pass the bad poles in `exclude_poles`.

    References
    ----------
    N. Amenta, S. Choi, R. K. Kolluri, "The power crust", Proc. 6th ACM Symposium on Solid
    Modeling and Applications, 2001, pp. 249-266.

    N. Amenta, S. Choi, R. K. Kolluri, "The power crust, unions of balls, and the medial axis
    transform", Computational Geometry 19 (2001), pp. 127-153.

    Examples
    --------
    >>> from crustmesh import datasets
    >>> result = power_crust(datasets.sphere(2000).points)
    >>> result.surface.diagnostics.is_watertight, result.surface.diagnostics.genus
    (True, 0)
    """
    _as_target(decimate, cleanup)  # refused before the work, not after
    return compute_power_crust(points, **options).result(
        cleanup=cleanup, decimate=decimate, log_warnings=log_warnings)


@dataclass(frozen=True, eq=False, repr=False)
class RawPowerCrust:
    """The power diagram's faces between inner and outer poles, before the triangles are made.

    `result` turns it into a `PowerCrustResult`, cleaned or not; it can be called more than once
    (``method="auto"`` judges the raw power crust and cleans only the one it keeps).

    Attributes
    ----------
    native : dict
        What the native ``power_crust`` returned (arrays by name).
    n_points : int
        Input rows.
    unique_points : (U, 3) ndarray of float64
        The distinct samples, in input order.
    row_to_unique : (N,) ndarray of int64
        For every input row, its row of `unique_points`.
    timings : dict of str to float
        Seconds per stage so far.
    """

    native: dict
    n_points: int
    unique_points: np.ndarray
    row_to_unique: np.ndarray
    timings: dict[str, float]

    def result(self, *, cleanup: bool = True, decimate: bool | int = False,
               log_warnings: bool = True) -> PowerCrustResult:
        """Return the power crust and power shape (see `power_crust`'s step 5 and options)."""
        raw = self.native
        target_vertices = _as_target(decimate, cleanup)
        timings = dict(self.timings)
        timer = StageTimer()
        cleaned = None
        if cleanup and len(raw["faces"]):
            with timer.stage("cleanup"):
                cleaned = clean_power_crust(
                    raw["vertices"], raw["polygon_offsets"], raw["polygon_vertices"],
                    sample_spacing(self.unique_points),
                    target_vertices=(len(self.unique_points) if target_vertices is True
                                     else target_vertices),
                )
        with timer.stage("topology"):
            surface, medial_axis, medial_edges, inner, warnings = _assemble(raw, cleaned)
            topology = mesh_topology(surface.faces, surface.n_vertices)
        timings.update(timer.timings)
        if cleaned is not None:
            timings.update(cleaned.timings)

        if not len(surface.faces):
            warnings.append(
                "the power crust is empty: no pole was labelled inner (the samples enclose no "
                "volume the poles resolve: flat, too sparse, or every inner pole left out)"
            )
        elif not topology.is_watertight:
            warnings.append("the power crust is not watertight (degenerate power faces)")
        if cleaned is not None and cleaned.counts.get("crossings_left"):
            warnings.append(f"{cleaned.counts['crossings_left']} pairs of faces still cross "
                            "after the clean-up (a solid modeller or tetrahedral mesher will "
                            "refuse them)")
        n_duplicates = self.n_points - len(self.unique_points)
        surface.diagnostics = Diagnostics(
            method="powercrust",
            backend="cgal",
            n_points=self.n_points,
            n_duplicates=n_duplicates,
            n_tetrahedra=int(raw["n_delaunay_cells"]),
            n_poles=int(raw["n_raw_poles"]),
            n_merged_poles=int(raw["n_raw_poles"]) - len(inner),
            n_bad_poles=int(raw["n_excluded"]) + int(raw["n_bad_poles"]),
            n_small_poles=int(raw["n_small_poles"]),
            n_faces=surface.n_faces,
            **topology_fields(topology),
            timings=timings,
            warnings=tuple(warnings),
        )
        logger.info(
            "power crust: %d points (%d duplicates), %d poles (%d before merging, %d inner), "
            "%d faces, watertight %s, genus %s",
            self.n_points, n_duplicates, len(inner), raw["n_raw_poles"], int(inner.sum()),
            surface.n_faces, topology.is_watertight, topology.genus,
        )
        for message in warnings if log_warnings else ():
            logger.warning("power crust: %s", message)
        return PowerCrustResult(
            surface=surface,
            medial_axis=medial_axis,
            medial_edges=medial_edges,
            poles=raw["pole_points"],
            pole_radii=raw["pole_radii"],
            pole_inner=inner,
            pole_stage=raw["pole_stage"],
            pole_hidden=raw["pole_hidden"].astype(bool),
            sample_poles=raw["sample_poles"][self.row_to_unique],
            bad_samples=raw["bad_samples"][self.row_to_unique].astype(bool),
            timings=timings,
            cleanup={} if cleaned is None else cleaned.counts,
        )


def compute_power_crust(
    points: ArrayLike,
    *,
    exclude_poles: ArrayLike | None = None,
    noise_threshold: float = 1.0,
    bad_pole_policy: Literal["second", "both"] = "second",
    min_pole_radius: ArrayLike | None = None,
    merge_tolerance: float = 0.25,
    deep_cos: float = 0.0,
    second_pass_deep_cos: float = -0.5,
    backend: Literal["auto", "cgal"] = "auto",
) -> RawPowerCrust:
    """Return the raw power crust: steps 1-4 of `power_crust` (the same errors).

    Parameters
    ----------
    points : (N, 3) array_like of float
        Samples of a closed surface, in any units. Exact duplicates are merged and counted.
    exclude_poles : (N,) or (N, 2) array_like of bool, optional
        Poles to leave out, for example the bad poles of a noise test. (N,): the second pole of
        each flagged sample (the Power Crust default for a bad pole); (N, 2): the first (column
        0) and second (column 1) pole of each sample. A pole shared by several samples is kept
        when one of them keeps it. Default: keep all.
    noise_threshold : float
        Bad-pole threshold r > 0 (Power Crust's ``-R``; see `crustmesh.poles.flag_bad_poles`),
        tested on this triangulation with its box corners, as the Power Crust program does.
        r >= 1 turns the test off. Default: 1 (off).
    bad_pole_policy : {"second", "both"}
        Poles left out at a bad sample. Default: "second".
    min_pole_radius : (N,) array_like of float, optional
        Per sample, the smallest polar radius kept: its poles with smaller radii are left out
        (`reconstruct` passes ``small_pole_ratio`` times the estimated noise). Default: none.
    merge_tolerance : float
        A pole is merged into a larger pole whose centre lies within ``merge_tolerance * lfs``,
        lfs being the smaller polar radius of the sample it belongs to (an estimate of the local
        feature size). The merged ball lies inside the larger one grown by that distance, so the
        union of balls, which the power crust approximates, moves by at most
        ``merge_tolerance * lfs``. Merging removes the near-degenerate clusters of poles that
        constant-radius tubes and spheres produce (thousands of almost equal balls along a medial
        curve), whose power diagram is otherwise of super-linear size and whose vertices are
        ill-conditioned. 0 keeps every pole (the original algorithm). Must lie in [0, 1].
        Default: 0.25.
    deep_cos : float
        First-pass threshold on the cosine w of the angle at which two neighbouring polar balls
        meet; a labelled pole propagates its label to neighbours with w > deep_cos. The
        default 0 (the balls meet at more than 90 degrees, as in the Power Crust program's
        ``-t``) separates the cases well: an inner and an outer ball of a well-sampled surface
        meet at an angle near 180 degrees (w near -1), balls on one side overlap deeply (w near
        1). Must lie in [0, 1]. Default: 0.
    second_pass_deep_cos : float
        Threshold of the second pass. An unlabelled pole takes the label of its most deeply
        intersecting labelled neighbour when w exceeds this threshold, the side opposite its
        labelled opposite poles deciding when both an inner and an outer neighbour qualify;
        else the side opposite its labelled opposite poles. Looser than `deep_cos` because only
        poles the confident propagation could not reach are left; -0.5 (balls meeting at up to
        120 degrees) still rejects the shallow intersections of inner/outer pairs. Must lie in
        [-1, 1]. Default: -0.5.
    backend : {"auto", "cgal"}
        The regular triangulation needs CGAL (the native module); "auto" uses it and raises
        `BackendUnavailableError` when it is missing. Default: "auto".

    Returns
    -------
    RawPowerCrust
        Its `RawPowerCrust.result` makes the triangles (step 5), cleaned or not.
    """
    timer = StageTimer()
    with timer.stage("prepare"):
        pts = as_points(points)
        check_choice(backend, "backend", BACKENDS)
        merge_tolerance = check_range(merge_tolerance, "merge_tolerance", 0.0, 1.0)
        deep_cos = check_range(deep_cos, "deep_cos", 0.0, 1.0)
        second_pass_deep_cos = check_range(second_pass_deep_cos, "second_pass_deep_cos", -1.0, 1.0)
        exclude = _as_exclude(exclude_poles, len(pts))
        threshold = check_range(noise_threshold, "noise_threshold", 0.0, low_open=True)
        check_choice(bad_pole_policy, "bad_pole_policy", POLICIES)
        min_radius = _as_min_radius(min_pole_radius, len(pts))
        native = require_native("the power crust (a regular triangulation)")
        first, vertex_map = first_copies(pts)
        unique_rows = np.flatnonzero(first)
        if len(unique_rows) < 4:
            raise DegenerateInputError(
                f"points must contain at least 4 distinct points; got {len(unique_rows)}"
            )
        if vertex_map is None:
            row_to_unique = np.arange(len(pts), dtype=np.int64)
            unique_exclude = exclude
        else:
            row_to_unique = np.searchsorted(unique_rows, vertex_map)
            unique_exclude = np.zeros((len(unique_rows), 2), dtype=bool)
            np.logical_or.at(unique_exclude, row_to_unique, exclude)
        if min_radius is not None:
            min_radius = np.ascontiguousarray(min_radius[unique_rows])
        unique_pts = np.ascontiguousarray(pts[unique_rows])
    try:
        raw = native.power_crust(unique_pts, unique_exclude, min_radius, threshold,
                                 bad_pole_policy == "both", deep_cos, second_pass_deep_cos,
                                 merge_tolerance, use_parallel())
    except ArithmeticError as exc:
        raise DegenerateInputError(f"points cannot be triangulated in 3D: {exc}") from None
    timings = dict(timer.timings)
    timings.update(raw["timings"])
    return RawPowerCrust(native=raw, n_points=len(pts), unique_points=unique_pts,
                         row_to_unique=row_to_unique, timings=timings)


def _as_target(decimate: bool | int, cleanup: bool) -> bool | int:
    """`decimate` checked: False/0 (off), True (the sample count) or a vertex count >= 4."""
    if isinstance(decimate, (bool, np.bool_)):
        target: bool | int = bool(decimate)
    elif isinstance(decimate, (int, np.integer)) and decimate >= 4:
        target = int(decimate)
    else:
        raise InputError(f"decimate must be True, False or a vertex count >= 4; got {decimate!r}")
    if target is not False and not cleanup:
        raise InputError("decimate needs cleanup=True; got cleanup=False")
    return target


def _as_min_radius(min_pole_radius: ArrayLike | None, n: int) -> np.ndarray | None:
    """(n,) float64 array of smallest kept polar radii, or None."""
    if min_pole_radius is None:
        return None
    arr = np.asarray(min_pole_radius, dtype=np.float64)
    if arr.shape != (n,):
        raise InputError(f"min_pole_radius must have shape ({n},) to match points; got {arr.shape}")
    bad = ~(np.isfinite(arr) & (arr >= 0))
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise InputError(f"min_pole_radius must be finite and >= 0; row {row} is {arr[row]}")
    return arr


def _as_exclude(exclude_poles: ArrayLike | None, n: int) -> np.ndarray:
    """(n, 2) C-contiguous bool array of (first, second) poles to leave out."""
    if exclude_poles is None:
        return np.zeros((n, 2), dtype=bool)
    arr = np.asarray(exclude_poles)
    if arr.dtype != np.bool_:
        raise InputTypeError(f"exclude_poles must be a bool array; got dtype {arr.dtype}")
    if arr.shape == (n,):
        out = np.zeros((n, 2), dtype=bool)
        out[:, 1] = arr
        return out
    if arr.shape != (n, 2):
        raise InputError(
            f"exclude_poles must have shape ({n},) or ({n}, 2) to match points; got {arr.shape}"
        )
    return np.ascontiguousarray(arr)


def _assemble(
    raw: dict, cleaned: CleanedCrust | None
) -> tuple[Mesh, Mesh, np.ndarray, np.ndarray, list[str]]:
    """Build the surface (`cleaned` when given) and medial-axis meshes from the native result."""
    polygon_poles = raw["polygon_poles"]
    if cleaned is None:
        vertices, faces, face_polygon = raw["vertices"], raw["faces"], raw["face_polygon"]
    else:
        vertices, faces, face_polygon = cleaned.vertices, cleaned.faces, cleaned.face_polygon
    surface = Mesh(
        vertices,
        faces,
        face_data={
            "inner_pole": polygon_poles[face_polygon, 0],
            "outer_pole": polygon_poles[face_polygon, 1],
            "power_face": face_polygon,
        },
    )
    inner = raw["pole_labels"] == 1
    inner_ids = np.flatnonzero(inner)
    remap = np.full(len(inner), -1, dtype=np.int64)
    remap[inner_ids] = np.arange(len(inner_ids), dtype=np.int64)
    medial_edges = remap[raw["shape_edges"]]
    medial_axis = Mesh(
        raw["pole_points"][inner_ids],
        remap[raw["shape_triangles"]],
        vertex_data={"radius": raw["pole_radii"][inner_ids]},
        edges=medial_edges,
    )

    warnings = []
    n_default = int(np.count_nonzero(raw["pole_stage"] == STAGES.index("default")))
    if n_default:
        warnings.append(f"{n_default} poles were reached by no label and taken as outer")
    n_site_faces = int(np.count_nonzero(polygon_poles[:, 1] < 0))
    if n_site_faces:
        warnings.append(f"{n_site_faces} power faces border a bounding site (inner poles far out)")
    if raw["n_unbounded_faces"]:
        warnings.append(f"{raw['n_unbounded_faces']} unbounded power faces were skipped")
    if raw["n_unreliable_centres"]:
        logger.debug("power crust: %d Voronoi vertices skipped (flat or far-off cells)",
                     raw["n_unreliable_centres"])
    if raw["n_exact_vertices"]:
        logger.debug("power crust: %d power vertices recomputed exactly", raw["n_exact_vertices"])
    return surface, medial_axis, medial_edges, inner, warnings
