"""`reconstruct`: points in, a mesh and its diagnostics out."""

from __future__ import annotations

import dataclasses
import logging
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike

from .. import _choices, interop
from .._diagnostics import Diagnostics, topology_fields
from .._memory import check_memory
from .._mesh import Mesh
from .._near_duplicates import NEAR_DUPLICATE_RATIO, NearDuplicates, near_copies
from .._normalise import Frame, require_faces
from .._stages import StageTimer
from .._validation import as_points, check_choice, check_count, check_range
from ..analysis import MAX_DENOISE_STEPS, denoise_points, estimate_noise
from ..delaunay import delaunay_tetrahedra
from ..errors import DegenerateInputError, InputError, MemoryLimitError
from ..poles import POLICIES, compute_poles, flag_bad_poles
from ._auto import choose
from ._closed_fallback import bounds_no_solid, is_closed, judge, subsample, without_bubbles

if TYPE_CHECKING:
    from ._power_crust import RawPowerCrust

logger = logging.getLogger(__name__)

#: The values of `reconstruct`'s ``method=``.
METHODS = _choices.METHODS
#: The values of `reconstruct`'s ``holes=``.
HOLES = _choices.HOLES
#: `reconstruct`'s ``holes=`` -> `filter_crust`'s ``openings=``.
_OPENINGS = {"fill": "cover", "keep": "keep", None: "auto"}
#: Relative noise (`NoiseEstimate.relative`) above which an open crust gets a warning: the
#: clean shared data measure at most 0.08 except at sharp edges and on the sparse knot.pts.
NOISY = 0.2
FILTERS = ("umbrella", "none")
#: `reconstruct`'s default bad-pole threshold (Power Crust's ``-R``).
NOISE_THRESHOLD = 0.6


def reconstruct(
    points: ArrayLike,
    method: Literal["auto", "crust", "cocone", "powercrust"] = "auto",
    *,
    holes: Literal["fill", "keep"] | None = None,
    filter: Literal["umbrella", "none"] | None = "umbrella",
    noise_threshold: float = NOISE_THRESHOLD,
    bad_pole_policy: Literal["second", "both"] = "second",
    max_angle_deg: float = 60.0,
    merge_tolerance: float | None = None,
    small_pole_ratio: float = 4.0,
    denoise: int | None = None,
    creases: bool | None = None,
    decimate: bool | int = False,
    backend: Literal["auto", "cgal", "scipy"] = "auto",
    tiles: int | Literal["auto"] | None = None,
    scheduler=None,
) -> Mesh:
    """Reconstruct a triangle mesh from surface samples.

    Parameters
    ----------
    points : (N, 3) array_like of float, or a point cloud
        Samples of a surface, in any units; exact duplicates are merged and counted. An Open3D,
        trimesh, PyVista, laspy or pandas point cloud, or a `PointCloud` from `read_points`,
        gives its coordinates, and its per-point attributes (colours, normals, intensity,
        other columns: `crustmesh.interop.point_data`) become ``vertex_data`` of the crust and
        the cocone (whose vertices are the input points) where crustmesh has no entry of that
        name.
    method : {"auto", "crust", "cocone", "powercrust"}
        "auto" measures the noise of the samples against their spacing and chooses the method
        and its options (`crustmesh.methods.choose`: the cocone for clean smooth samples, the
        crust for creased, sparse or noisy ones; with ``holes="fill"``, the power crust of the
        samples where the noisy samples' crust stays open or in pieces and the power crust
        bounds a solid; the choice and the reason are in ``diagnostics.method`` and
        ``diagnostics.auto_reason``). "crust": Delaunay triangles
        of samples and poles between samples (Amenta, Bern & Kamvysselis); the mesh's vertices
        are the input points. "cocone": the Delaunay triangles whose dual Voronoi edge meets
        the cocones of their vertices (Amenta, Choi, Dey & Leekha): one triangulation instead
        of two, same vertices, same filter. "powercrust": the boundary of the union of inner
        polar balls' power cells (Amenta, Choi & Kolluri); its vertices are
        power-diagram vertices near the surface, and ``mesh.medial_axis`` holds the power shape.
        Default: "auto".
    holes : {"fill", "keep"} or None
        For the crust and the cocone: "fill" closes the boundary loops of at most 60 edges
        that the umbrellas and their completion leave (200 with the samples' Delaunay faces),
        with patches that cross no face; candidate triangles that span a wider opening with
        empty balls (a cut-off cap, a rim on the convex hull) stay. "keep" (a range scan, a
        scene) adds no patch and refuses the candidates spanning openings: those over 8 local
        sample spacings long, and the ones edge-connected to them over 4. None chooses from
        the data: where such candidates hold 3% or more of the candidates' area (an open
        hemisphere 33%, the range scan bun000.ply 15%, bunny.ply's closed base 0.9%) they are
        refused and the loops through their vertices stay open, while the other loops (gaps
        in the sampling) are patched as with "fill" (``diagnostics.holes`` is then "keep");
        otherwise "fill". Loops left open are reported in ``diagnostics.openings``. The power
        crust's surface bounds a solid and is always closed: "keep" is refused for it.
        Default: None.
    filter : {"umbrella", "none"} or None
        For the crust and the cocone: "umbrella" turns the candidate triangles into a
        manifold, oriented surface (`crustmesh.filtering.filter_crust`); None or "none" returns
        the raw candidates (unoriented, possibly non-manifold). Default: "umbrella".
    noise_threshold : float
        Bad-pole threshold r > 0 (Power Crust's ``-R``): a sample whose Voronoi cell is not long
        and skinny under r has bad poles, which are left out of the crust's second
        triangulation and of the power crust (the cocone reads only the pole vectors). r >= 1
        turns the test off. Default: 0.6. With "auto", a value other than the default (or
        `bad_pole_policy` or `merge_tolerance` given) picks the crust where the cocone would
        do.
    bad_pole_policy : {"second", "both"}
        Poles left out at a bad sample. Default: "second".
    max_angle_deg : float
        The umbrella filter's normal test angle, degrees in (0, 90]. Default: 60.
    merge_tolerance : float or None
        Poles whose centre lies within ``merge_tolerance * lfs`` of a larger kept pole are
        merged into it, lfs being the smallest polar radius of the samples claiming the pole.
        Uniform tubes otherwise put thousands of almost equal poles along their medial curve,
        and the crust's second triangulation (or the power diagram) grows faster than linearly.
        For the crust, merging can only add candidate triangles (every empty ball stays empty).
        0 keeps every pole, as the original algorithms do; must lie in [0, 1]. Default: None,
        0.1 for the crust and 0.25 for the power crust.
    small_pole_ratio : float
        For the power crust: a pole whose polar radius is below ``small_pole_ratio * sigma`` is
        left out, sigma being the noise estimated at its sample (`estimate_noise`, the residual
        of a local quadric fit). Noise puts small Voronoi balls between the samples that the
        power crust would otherwise turn into tunnels and bubbles (the "big balls" rule of
        Dey & Goswami's Robust Cocone, with the measured noise as the scale). On clean samples
        sigma is about 0 and nothing is left out. 0 turns it off. Default: 4.
    denoise : int or None
        Moving-least-squares steps applied to the samples first (`denoise_points`): each moves
        every sample onto a quadric fitted to its 16 nearest neighbours. For noisy scans: on 20k
        samples of a sphere, torus and knot with noise of 0.1-0.25% of the diagonal, two steps
        turn the crust from hundreds of holes into one watertight surface of the true genus.
        It also rounds sharp edges and thin or sparsely sampled parts, so it is off by default.
        The crust's vertices are then the moved samples. Default: None, chosen by "auto" from
        the measured noise, 0 for the other methods.
    creases : bool or None
        For the filtered crust and cocone: flip edges toward sharp creases after the filter
        (`crustmesh.filtering.recover_creases`; same vertices, faces and topology, no face
        crossing). On fandisk.off's vertices the largest distance to the true mesh falls from
        1.43% to 0.65% of the diagonal; on smooth shapes the flips line edges up with the
        curvature and thin the triangles a little. Default: None, chosen by "auto" (on when
        the samples fit their local quadrics exactly except along creases), off for the other
        methods.
    decimate : bool or int
        For the power crust: decimate its surface to about this many vertices (True: the number
        of distinct samples); see `crustmesh.methods._power_crust.power_crust`. Default: False.
    backend : {"auto", "cgal", "scipy"}
        Delaunay backend. Default: "auto" (CGAL when built). Filtering and the power crust
        always need the native module.
    tiles : int, "auto" or None
        Cut the cloud into this many tiles (k-d median splits, each with a halo grown until
        its triangles are certified to be the whole cloud's), compute the candidates tile by
        tile on Dask and run the filter once on their union (`crustmesh.tiles`). "auto" picks
        the count from the point count and the memory per worker. Only the cocone supports
        tiles ("auto" then picks it); needs ``crustmesh[distributed]``. Default: None (one
        piece, no Dask).
    scheduler : {"threads", "processes"}, str, distributed.Client or None
        Where the tiles run: "threads" (one local worker process's threads), "processes" (a
        local cluster of worker processes), the address of a running Dask scheduler
        ("tcp://host:8786"; its workers must see the same files), or a Client. Default: None,
        "processes". Only with `tiles`.

    Returns
    -------
    Mesh
        For the power crust: its surface (power-diagram vertices, outward faces) with the power
        shape in ``mesh.medial_axis``; the bad poles are flagged on the samples' Delaunay
        triangulation (without the bounding-box sites) and their second poles (both with
        "both") left out. For the crust: ``faces`` (K, 3), counter-clockwise seen from outside
        when filtered; ``vertex_data`` holds, per input point, "pole_vector" (N, 3),
        "polar_radius" (N, 2), "pole_positive" and "pole_negative" (N, 3, NaN where a pole is
        at infinity or absent), "on_hull" (N,), "bad_pole" (N,), "lfs_bound" (N,) and, when
        filtered, "no_umbrella" (N,); ``diagnostics`` holds the counts, the topology of the
        result and the timings per stage. The cocone's are the same, without "bad_pole" and
        "lfs_bound", and with p- left out (it reads only the pole vectors).

    Raises
    ------
    DegenerateInputError
        Fewer than 4 distinct points, all points coplanar or collinear, or no faces result.
    ValueError
        An option outside its range; the message names it.
    MemoryLimitError
        The estimated peak memory exceeds what is available (`crustmesh._memory`); with
        tiles, the peak of one tile exceeds the memory of one worker.
    TileError
        A tile failed on every retry (the message names its number and bounds).

    References
    ----------
    N. Amenta, M. Bern, M. Kamvysselis, "A new Voronoi-based surface reconstruction
    algorithm", SIGGRAPH 1998.
    U. Adamy, J. Giesen, M. John, "Surface reconstruction using umbrella filters",
    Computational Geometry 21 (2002).
    N. Amenta, S. Choi, R. K. Kolluri, "The power crust", Solid Modeling 2001.
    T. K. Dey, S. Goswami, "Provable surface reconstruction from noisy samples",
    Computational Geometry 35 (2006).

    Examples
    --------
    >>> from crustmesh import datasets
    >>> mesh = reconstruct(datasets.sphere(2000).points)
    >>> mesh.n_vertices, mesh.diagnostics.is_watertight
    (2000, True)
    """
    pts = as_points(points)
    point_data = interop.point_data(points)
    frame = Frame.of(pts)  # work on O(1) coordinates; results are mapped back on return
    samples, pts = pts, frame.forward(pts)
    check_choice(method, "method", METHODS)
    if holes is not None:
        holes = check_choice(holes, "holes", HOLES)
    if denoise is not None:
        denoise = check_count(denoise, "denoise", MAX_DENOISE_STEPS)
    schedule = ((16, denoise),) if denoise else ()  # (neighbours, steps) pairs
    auto_reason, auto_noise, merged, inputs = None, None, None, samples
    timer = StageTimer()
    if method == "auto":
        with timer.stage("auto"):
            choice = choose(pts)
        method, auto_reason, auto_noise = choice.method, choice.reason, choice.noise_level
        merged = choice.merged
        if merged is not None:
            samples, pts = samples[merged.kept], pts[merged.kept]
            point_data = {key: values[merged.kept] for key, values in point_data.items()}
        pole_options = (merge_tolerance is not None or noise_threshold != NOISE_THRESHOLD
                        or bad_pole_policy != "second")
        if method == "cocone" and pole_options:
            method = "crust"  # merge_tolerance and the bad-pole options act on the crust only
            auto_reason += "; the crust instead, for the crust's pole options given"
        if tiles is not None and choice.schedule and denoise is None:
            raise InputError(f"tiles do not denoise, and auto measured {auto_reason}; "
                             "reconstruct without tiles, or pass denoise=0 (--denoise 0) to "
                             "tile the samples as they are")
        if method == "crust" and tiles is not None:
            method = "cocone"
            auto_reason += "; the cocone instead, the one method that runs in tiles"
        schedule = choice.schedule if denoise is None else schedule
        if creases is None:
            creases = choice.creases and filter == "umbrella"
        elif creases != choice.creases:
            auto_reason += f" (creases={creases!r} as asked)"
        logger.info("auto: %s: %s", method, auto_reason)
    n_steps = sum(steps for _, steps in schedule)
    if method == "powercrust" and holes == "keep":
        raise InputError("holes='keep' needs method 'crust' or 'cocone': the power crust's "
                         "surface bounds a solid and is always closed")
    filter_name = check_choice("none" if filter is None else filter, "filter", FILTERS)
    threshold = check_range(noise_threshold, "noise_threshold", 0.0, low_open=True)
    check_choice(bad_pole_policy, "bad_pole_policy", POLICIES)
    check_range(max_angle_deg, "max_angle_deg", 0.0, 90.0, low_open=True)
    if merge_tolerance is not None:
        merge_tolerance = check_range(merge_tolerance, "merge_tolerance", 0.0, 1.0)
    small_pole_ratio = check_range(small_pole_ratio, "small_pole_ratio", 0.0)
    if creases is not None and not isinstance(creases, bool):
        raise InputError(f"creases must be True, False or None; got {creases!r}")
    if creases and (method == "powercrust" or filter_name != "umbrella"):
        raise InputError("creases=True needs method 'crust' or 'cocone' with filter='umbrella' "
                         f"(its flips keep a manifold a manifold); got method={method!r}, "
                         f"filter={filter!r}")
    if decimate is not False and method != "powercrust":
        raise InputError(f"decimate applies to method='powercrust' only; got method={method!r}")
    if method == "powercrust" and backend == "scipy":
        raise InputError("method='powercrust' needs the CGAL backend; got backend='scipy'")
    if tiles is not None:
        from ..tiles import reconstruct_tiled

        mesh = reconstruct_tiled(
            samples, method, filter=filter_name, max_angle_deg=max_angle_deg, denoise=n_steps,
            creases=bool(creases), holes=holes, backend=backend, tiles=tiles,
            scheduler=scheduler,
        )
        if auto_reason is not None:
            mesh.diagnostics = mesh.diagnostics.replace(auto_reason=auto_reason,
                                                        noise_level=auto_noise)
        return _unmerge(mesh, merged, inputs, moved=False)
    if scheduler is not None:
        raise InputError(f"scheduler needs tiles; got scheduler={scheduler!r} and tiles=None")
    check_memory(len(pts), method)  # refuse before the work rather than be OOM-killed in it

    original = pts
    if schedule:
        with timer.stage("denoise"):
            for k, steps in schedule:
                pts = denoise_points(pts, steps, k=k)
        logger.info("denoise: %d steps moved the samples by up to %.3g", n_steps,
                    float(np.linalg.norm(pts - original, axis=1).max()))
    if method == "powercrust":
        mesh = _power_crust_surface(*_raw_power_crust(pts, threshold, bad_pole_policy,
                                                      merge_tolerance, small_pole_ratio),
                                    decimate)
        if point_data:
            logger.info("powercrust: point_data %s dropped: its vertices are not the input "
                        "points", sorted(point_data))
        mesh.diagnostics = mesh.diagnostics.replace(
            denoise_steps=n_steps or None,
            auto_reason=auto_reason,
            timings={**timer.timings, **mesh.diagnostics.timings},
        )
        return _unmerge(require_faces(frame.mesh_back(mesh)), merged, inputs, moved=True)

    with timer.stage("delaunay"):
        tri = delaunay_tetrahedra(pts, backend=backend)
    n_tetrahedra = tri.n_tetrahedra
    with timer.stage("poles"):
        poles = compute_poles(tri, second=method != "cocone")
    counts: dict = {}
    if method == "cocone":
        from ._cocone import cocone_triangles

        with timer.stage("cocone"):
            faces = cocone_triangles(tri, poles)
        tri.release()
        bad = None
    else:
        from ._crust import CRUST_MERGE_TOLERANCE, crust_triangles

        with timer.stage("poles"):
            bad = flag_bad_poles(tri, poles, threshold, policy=bad_pole_policy)
        tri.release()
        with timer.stage("crust"):
            faces, n_inserted = crust_triangles(
                tri, poles, bad.kept_pole_indices,
                CRUST_MERGE_TOLERANCE if merge_tolerance is None else merge_tolerance,
            )
        counts = {"n_poles": bad.n_poles, "n_merged_poles": bad.n_poles - n_inserted,
                  "n_bad_poles": bad.n_dropped}
    vertex_data = {
        "pole_vector": poles.vectors,
        "polar_radius": poles.radii,
        "pole_positive": poles.positive,
        "pole_negative": poles.negative,
        "on_hull": poles.on_hull,
    }
    if bad is not None:
        vertex_data.update(bad_pole=bad.bad, lfs_bound=bad.lfs_bound)
    for key, values in point_data.items():
        if key in vertex_data:
            logger.warning("point_data[%r] not kept: the mesh's own %r takes its place", key, key)
        else:
            vertex_data[key] = values
    mesh = finish_surface(
        pts, faces, vertex_data, method=method, filter=filter_name, holes=holes,
        max_angle_deg=max_angle_deg, timer=timer, backend=tri.backend,
        n_duplicates=tri.n_duplicates, n_tetrahedra=n_tetrahedra, counts=counts,
        denoise=n_steps, creases=bool(creases),
        extra={"auto_reason": auto_reason, "noise_level": auto_noise},
    )
    if (auto_reason is not None and choice.schedule and denoise is None
            and holes != "keep"
            and filter_name == "umbrella"
            and (not is_closed(mesh) or mesh.diagnostics.n_handles_left)):
        power = _power_crust_second_try(mesh, original, choice.sigma, threshold,
                                        bad_pole_policy, merge_tolerance, small_pole_ratio)
        if power is not None:
            if point_data:
                logger.info("auto: point_data %s dropped: the power crust's vertices are not "
                            "the samples", sorted(point_data))
            return _unmerge(require_faces(frame.mesh_back(power)), merged, inputs, moved=True)
    return _unmerge(require_faces(frame.mesh_back(mesh, None if n_steps else samples)), merged,
                    inputs, moved=bool(n_steps))


def _unmerge(mesh: Mesh, merged: NearDuplicates | None, inputs: np.ndarray,
             moved: bool) -> Mesh:
    """Give back the rows `merged` left out: the samples' mesh gets one vertex per input row.

    Parameters
    ----------
    mesh : Mesh
        The result for the kept rows, in input coordinates.
    merged : NearDuplicates or None
        What `choose` merged; None returns `mesh` as it is.
    inputs : (N, 3) ndarray of float64
        Every input row.
    moved : bool
        Whether the mesh's vertices moved off the samples (denoised): a merged row's vertex is
        then its representative's, else the row itself. Ignored for the power crust, whose
        vertices are not the samples.
    """
    if merged is None:
        return mesh
    d = mesh.diagnostics
    mesh.diagnostics = d.replace(n_points=len(inputs),
                                 n_duplicates=d.n_duplicates + merged.n_merged,
                                 n_near_duplicates=merged.n_merged - merged.n_exact)
    if d.method == "powercrust":
        return mesh
    slot = merged.slot
    mesh.vertices = mesh.vertices[slot] if moved else inputs
    mesh.faces = merged.kept[mesh.faces]
    mesh.vertex_data = {key: values[slot] for key, values in mesh.vertex_data.items()}
    return mesh


def finish_surface(
    pts: np.ndarray,
    faces: np.ndarray,
    vertex_data: dict,
    *,
    method: str,
    filter: str,
    max_angle_deg: float,
    timer: StageTimer,
    backend: str,
    n_duplicates: int,
    n_tetrahedra: int | None,
    counts: dict,
    holes: str | None = None,
    denoise: int = 0,
    creases: bool = False,
    extra: dict | None = None,
) -> Mesh:
    """Filter candidate triangles into a surface and describe it: the stages after the method.

    Shared by `reconstruct` and the tiled runner (`crustmesh.tiles`), which computes the
    candidates tile by tile and runs these global stages once on their union.

    Parameters
    ----------
    pts : (N, 3) ndarray of float64
        The samples in working coordinates.
    faces : (K, 3) ndarray of int64
        Candidate triangles as rows of `pts`, vertices ascending, rows in lexicographic order.
    vertex_data : dict of str to ndarray
        Per-sample data; must hold "pole_vector" (N, 3). "no_umbrella" is added when filtered.
    method, filter : str
        The method's name and "umbrella" or "none".
    max_angle_deg : float
        The umbrella filter's normal test angle, degrees.
    timer : StageTimer
        Collects the filter, topology and noise stages; its timings go into the diagnostics.
    backend : str
        The Delaunay backend used.
    n_duplicates : int
        Input rows merged into an earlier exact copy.
    n_tetrahedra : int or None
        Finite Delaunay tetrahedra of the samples.
    counts : dict
        Further `Diagnostics` fields of the method (pole counts).
    holes : {"fill", "keep"} or None
        See `reconstruct`. Default: None, chosen by the filter from the data.
    denoise : int
        Denoising steps applied to the samples first. Default: 0.
    creases : bool
        Flip the filtered surface's edges toward sharp creases. Default: False.
    extra : dict, optional
        Further `Diagnostics` fields: the tiled runner's, `reconstruct`'s "auto_reason" and
        "noise_level" (the noise measured by ``method="auto"``, None when not measured).

    Returns
    -------
    Mesh
        In working coordinates (the caller maps it back).
    """
    extra = dict(extra or {})
    n_candidates = len(faces)
    filtered: dict = {}
    if filter == "umbrella":
        from ..filtering import filter_crust

        with timer.stage("filter"):
            result = filter_crust(pts, faces, vertex_data["pole_vector"],
                                  max_angle_deg=max_angle_deg, openings=_OPENINGS[holes],
                                  **({"max_hole_edges": 0} if holes == "keep" else {}))
        faces = result.faces
        vertex_data["no_umbrella"] = result.no_umbrella
        if holes is None and result.openings_kept and extra.get("auto_reason"):
            refused = result.removed["opening"]
            extra["auto_reason"] += ("; openings kept: " + (
                f"{refused} candidate triangles spanning them refused, their loops left open"
                if refused else "their wide boundary loops left open, not patched"))
        filtered = {
            "holes": "keep" if result.openings_kept else "fill",
            "removed": {k: v for k, v in result.removed.items() if v},
            "n_holes_filled": result.n_holes_filled,
            "n_holes_delaunay": result.n_holes_delaunay,
            "n_loops_joined": result.n_loops_joined,
            "n_handles_removed": result.n_handles_removed,
            "n_handles_left": result.n_handles_left,
            "n_inner_shells": result.n_inner_shells,
            "n_stray_components": result.n_stray_components,
            "n_samples_inserted": result.n_inserted,
        }
        if creases:
            from ..filtering import recover_creases

            with timer.stage("creases"):
                flips = recover_creases(pts, faces)
            faces = flips.faces
            filtered["n_crease_flips"] = flips.n_flips
    with timer.stage("topology"):
        topology_fields = _topology_fields(faces, len(pts), n_duplicates)
    warnings, noise_level = [], extra.pop("noise_level", None)
    n_near = 0
    if (filter == "umbrella" and not topology_fields["is_watertight"] and len(pts) > 16
            and noise_level is None):
        with timer.stage("noise"):
            near = estimate_noise(pts)
        n_near = int(near_copies(near.spacing, near.reach).sum())
        noise_level = None if n_near else near.relative  # over a spacing the copies shrink
    if n_near:
        warnings.append(
            f"{n_near} samples lie within {NEAR_DUPLICATE_RATIO:g} x the 16th neighbour's "
            f"distance of another (near copies: a scan pass repeated?) and the {method} has "
            f"{topology_fields['n_boundary_edges']} boundary edges: such pairs make triangles "
            "across the surface; method='auto' merges them first"
        )
        logger.warning("%s: %s", method, warnings[-1])
    elif noise_level is not None and noise_level > NOISY and not denoise and (
            filter == "umbrella" and not topology_fields["is_watertight"]):
        warnings.append(
            f"the samples look noisy (local fits miss them by about {noise_level:.2f} x the "
            f"sample spacing; sharp edges do that too) and the {method} has "
            f"{topology_fields['n_boundary_edges']} boundary edges: the {method} needs "
            "noise-free samples; for noise, method='auto', denoise=2 or method='powercrust' help"
        )
        logger.warning("%s: %s", method, warnings[-1])

    diagnostics = Diagnostics(
        method=method,
        backend=backend,
        n_points=len(pts),
        n_duplicates=n_duplicates,
        n_tetrahedra=n_tetrahedra,
        **counts,
        n_candidates=n_candidates,
        n_faces=len(faces),
        **filtered,
        **topology_fields,
        noise_level=noise_level,
        denoise_steps=denoise or None,
        **extra,
        timings=dict(timer.timings),
        warnings=tuple(warnings),
    )
    return Mesh(pts, faces, vertex_data=vertex_data, diagnostics=diagnostics)


def _raw_power_crust(
    pts: np.ndarray,
    threshold: float,
    policy: str,
    merge_tolerance: float | None,
    small_pole_ratio: float,
) -> tuple[RawPowerCrust, float | None]:
    """Return the raw power crust of `pts`, leaving out bad and small poles.

    The second value is the noise level the small-pole test measured (None when it is off).
    """
    timer = StageTimer()
    min_radius, noise_level = None, None
    if small_pole_ratio > 0 and len(pts) > 16:
        with timer.stage("noise"):
            noise = estimate_noise(pts)
        min_radius, noise_level = small_pole_ratio * noise.sigma, noise.relative
    from ._power_crust import compute_power_crust

    options = {} if merge_tolerance is None else {"merge_tolerance": merge_tolerance}
    raw = compute_power_crust(pts, noise_threshold=threshold, bad_pole_policy=policy,
                              min_pole_radius=min_radius, **options)
    return dataclasses.replace(raw, timings={**timer.timings, **raw.timings}), noise_level


def _power_crust_surface(
    raw: RawPowerCrust,
    noise_level: float | None,
    decimate: bool | int = False,
    cleanup: bool = True,
    log_warnings: bool = True,
) -> Mesh:
    """Return the power crust of `raw` as a Mesh (with its power shape)."""
    result = raw.result(cleanup=cleanup, decimate=decimate, log_warnings=log_warnings)
    surface = result.surface
    surface.medial_axis = result.medial_axis
    surface.diagnostics = surface.diagnostics.replace(noise_level=noise_level)
    return surface


def _power_crust_second_try(
    crust: Mesh,
    samples: np.ndarray,
    sigma: float,
    threshold: float,
    policy: str,
    merge_tolerance: float | None,
    small_pole_ratio: float,
) -> Mesh | None:
    """Return the power crust of noisy `samples` where it should replace their `crust`.

    The crust is open, in pieces or has handles a few spacings wide left in it.

    None keeps the crust. Updates ``crust.diagnostics.auto_reason`` either way (see
    `_closed_fallback`). The decision reads the power crust before its clean-up, which can be
    slow; only the one kept is cleaned.
    """
    d = crust.diagnostics
    try:
        check_memory(len(samples), "powercrust")
    except MemoryLimitError as exc:
        logger.info("auto: no power crust to close the crust: %s", exc)
        crust.diagnostics = d.replace(auto_reason=f"{d.auto_reason}; no power crust tried ({exc})")
        return None
    timer = StageTimer()
    with timer.stage("powercrust"):
        raw, why = None, _subsample_bounds_no_solid(crust, samples, sigma, threshold, policy,
                                                    merge_tolerance, small_pole_ratio)
        replace = False
        if why is None:
            try:
                raw, noise_level = _raw_power_crust(samples, threshold, policy, merge_tolerance,
                                                    small_pole_ratio)
            except DegenerateInputError as exc:
                why = f"no power crust ({exc}): kept the crust"
        if raw is not None:
            replace, why = judge(crust, _power_crust_surface(raw, noise_level, cleanup=False,
                                                             log_warnings=False), samples, sigma)
        if replace:
            power = without_bubbles(_power_crust_surface(raw, noise_level), sigma)
        del raw
    seconds = timer.timings["powercrust"]
    reason = f"{d.auto_reason}; {why}"
    logger.info("auto: %s", why)
    if not replace:
        crust.diagnostics = d.replace(auto_reason=reason,
                                      timings={**d.timings, "powercrust": seconds})
        return None
    power.diagnostics = power.diagnostics.replace(
        auto_reason=reason, noise_level=d.noise_level,
        timings={**d.timings, "powercrust": seconds})  # the crust's stages, then the power crust
    return power


def _subsample_bounds_no_solid(crust: Mesh, samples: np.ndarray, sigma: float,
                               threshold: float, policy: str, merge_tolerance: float | None,
                               small_pole_ratio: float) -> str | None:
    """Why the power crust of a `subsample` of `samples` shows they bound no solid, or None."""
    sub = subsample(samples)
    if sub is None:
        return None
    try:
        raw, noise_level = _raw_power_crust(sub, threshold, policy, merge_tolerance,
                                            small_pole_ratio)
    except DegenerateInputError:
        return None
    return bounds_no_solid(crust, _power_crust_surface(raw, noise_level, cleanup=False,
                                                       log_warnings=False), sub, sigma)


def _topology_fields(faces: np.ndarray, n_vertices: int, n_duplicates: int) -> dict:
    """Diagnostics fields describing the topology of `faces`."""
    from ..quality import mesh_topology

    topo = mesh_topology(faces, n_vertices)
    return {
        **topology_fields(topo),
        "openings": tuple(len(loop) for loop in topo.boundary_loops),
        "n_vertices_unused": n_vertices - n_duplicates - topo.n_vertices_used,
    }
