"""The diagnostics record every reconstruction carries."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class Diagnostics:
    """What a reconstruction did and what it produced.

    Counts are plain integers; `timings` maps stage names to seconds (wall clock);
    `removed` maps a filtering rule to the number of triangles it removed. Fields that do not
    apply to a method are None. `n_duplicates` counts the input rows merged into an earlier
    one: exact copies and, with ``method="auto"``, the `n_near_duplicates` within 1e-4 of the
    spacing (`crustmesh._near_duplicates`). `n_poles` counts the distinct finite poles kept
    after the bad-pole test; `n_merged_poles` those of them that merging left out;
    `n_small_poles` the poles the power crust left out as smaller than the noise.
    `noise_level` is the estimated noise over the sample spacing
    (`crustmesh.analysis.estimate_noise`), when it was computed;
    `denoise_steps` the projection steps applied to the samples first, when asked for;
    `n_candidates` the candidate triangles before filtering (the raw crust, or the cocone's);
    `n_holes_filled` the holes the filter patched, `n_holes_delaunay` those of them closed with
    faces of the samples' Delaunay triangulation, `n_loops_joined` the boundary loops of them joined
    in facing pairs by one strip of such faces; `n_handles_removed` the handles a few sample
    spacings wide (spurious, at sharp edges) cut out and closed that way, `n_handles_left` such
    handles found but left in (no cut's disks closed them); `n_inner_shells` the
    closed shells facing inward, as inner walls of a hollow solid;
    `n_stray_components` the pieces of a few triangles next to a bigger sheet that were merged
    into it, `n_samples_inserted` the samples in no face that were inserted into the sheet;
    `n_crease_flips` the edges flipped onto sharp creases (``creases=True``);
    `holes` what the filter did with openings ("fill": patched the small ones, candidates
    spanning the rest stayed; "keep": candidates spanning openings refused, and no patch, or
    by default a patch only on the loops clear of them), as asked or chosen from the data;
    `openings` the edge counts of the boundary loops, longest first; `auto_reason` why
    ``method="auto"`` chose `method`;
    `tiling`, for a tiled run (`crustmesh.tiles`), the tile count ("n_tiles"), the points
    triangulated over all tiles ("points_triangulated"), the most rounds a tile needed
    ("max_rounds") and the largest peak resident memory of a worker in bytes ("peak_worker_rss").
    """

    method: str
    backend: str
    n_points: int
    n_duplicates: int = 0
    n_near_duplicates: int = 0
    n_tetrahedra: int | None = None
    n_poles: int | None = None
    n_merged_poles: int | None = None
    n_bad_poles: int | None = None
    n_small_poles: int | None = None
    noise_level: float | None = None
    denoise_steps: int | None = None
    auto_reason: str | None = None
    n_candidates: int | None = None
    n_faces: int | None = None
    removed: dict[str, int] = field(default_factory=dict)
    holes: str | None = None
    n_holes_filled: int | None = None
    n_holes_delaunay: int | None = None
    n_loops_joined: int | None = None
    n_handles_removed: int | None = None
    n_handles_left: int | None = None
    n_inner_shells: int | None = None
    n_stray_components: int | None = None
    n_samples_inserted: int | None = None
    n_crease_flips: int | None = None
    is_manifold: bool | None = None
    is_watertight: bool | None = None
    is_oriented: bool | None = None
    n_boundary_edges: int | None = None
    n_boundary_loops: int | None = None
    n_components: int | None = None
    euler_characteristic: int | None = None
    genus: int | None = None
    openings: tuple[int, ...] | None = None
    n_vertices_unused: int | None = None
    tiling: dict[str, int] = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=dict)
    warnings: tuple[str, ...] = ()

    def as_dict(self) -> dict[str, Any]:
        """Return the record as a JSON-ready dict."""
        out = dataclasses.asdict(self)
        out["warnings"] = list(self.warnings)
        if self.openings is not None:
            out["openings"] = list(self.openings)
        return out

    def replace(self, **changes: Any) -> Diagnostics:
        """Return a copy with some fields changed."""
        return dataclasses.replace(self, **changes)

    def __repr__(self) -> str:
        rows = []
        for key, value in self.as_dict().items():
            if value is None or value == {} or value == []:
                continue
            if key == "timings":
                value = ", ".join(f"{k} {v:.3f} s" for k, v in value.items())
            elif isinstance(value, dict):
                value = ", ".join(f"{k} {v}" for k, v in value.items())
            rows.append((key, value))
        width = max(len(k) for k, _ in rows)
        return "\n".join(f"{k.rjust(width)}: {v}" for k, v in rows)


def topology_fields(topology: Any) -> dict[str, Any]:
    """Return the `Diagnostics` fields that describe a `crustmesh.quality.Topology`."""
    names = ("is_manifold", "is_watertight", "is_oriented", "n_boundary_edges",
             "n_boundary_loops", "n_components", "euler_characteristic", "genus")
    return {name: getattr(topology, name) for name in names}
