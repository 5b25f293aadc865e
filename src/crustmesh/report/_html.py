"""`write_report`: one self-contained HTML page with a WebGL view, tables and plots."""

from __future__ import annotations

import base64
import datetime as _dt
import html
import json
import logging
from importlib import resources
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np

from .._validation import as_faces, as_points
from ..io import write_text_atomic
from ..quality import QualityReport, mesh_quality
from ._decimate import cluster_vertices, subsample_points
from ._plots import figure_to_data_uri, histogram_svg

logger = logging.getLogger(__name__)

__all__ = ["write_report"]

_COLORS = {
    "mesh": "#8fb3d9",
    "mesh_back": "#e8913a",
    "points": "#555555",
    "pole_positive": "#1b9e77",
    "pole_negative": "#7570b3",
    "bad_pole": "#e41a1c",
    "no_umbrella": "#e7298a",
    "nonmanifold": "#111111",
    "boundary": "#e41a1c",
    "medial_axis": "#f2c14e",
}

_CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 0;
       color: #1d2330; background: #f5f6f8; }
header { background: #1d2330; color: #fff; padding: 14px 24px; }
header h1 { margin: 0; font-size: 20px; font-weight: 600; }
header .sub { color: #b8c0d0; font-size: 13px; margin-top: 4px; }
main { padding: 16px 24px 40px; max-width: 1400px; }
section { background: #fff; border-radius: 6px; padding: 12px 16px; margin: 14px 0;
          box-shadow: 0 1px 2px rgba(0,0,0,.08); }
h2 { font-size: 16px; margin: 4px 0 10px; }
h3 { font-size: 14px; margin: 12px 0 6px; color: #3a4356; }
.badges span { display: inline-block; padding: 3px 9px; margin: 0 6px 6px 0; border-radius: 11px;
               font-size: 13px; background: #e4e8ef; }
.badges span.good { background: #d4f0d9; color: #14532d; }
.badges span.bad { background: #fbd9d7; color: #7f1d1d; }
#crustmesh-viewer { display: flex; gap: 16px; align-items: flex-start; }
#crustmesh-canvas { flex: 1 1 0; min-width: 280px; height: 600px; border: 1px solid #d5dae3;
                    border-radius: 4px; background: #fff; cursor: grab; }
#crustmesh-controls { flex: 0 0 230px; font-size: 14px; }
@media (max-width: 760px) { #crustmesh-viewer { flex-direction: column; }
  #crustmesh-canvas { width: 100%; flex: none; } }
#crustmesh-controls label { display: block; margin: 4px 0; }
.note { font-size: 13px; color: #5a6478; }
.warn { color: #9a3412; }
table { border-collapse: collapse; font-size: 13px; }
td, th { padding: 3px 10px 3px 0; text-align: left; vertical-align: top; }
th { color: #3a4356; font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr + tr td { border-top: 1px solid #eef0f4; }
.grid { display: flex; flex-wrap: wrap; gap: 18px; }
svg.hist rect { fill: #5b8cc7; }
svg.hist .axis { stroke: #555; stroke-width: 1; }
svg.hist text { font-size: 11px; fill: #333; }
svg.hist text.title { font-size: 13px; font-weight: 600; }
img.plot { max-width: 560px; width: 100%; }
"""


def _b64(array: np.ndarray, dtype: str) -> str:
    return base64.b64encode(np.ascontiguousarray(array, dtype=dtype).tobytes()).decode("ascii")


def _points_layer(
    label: str,
    points: np.ndarray,
    color: str,
    *,
    size: float = 3.0,
    visible: bool = False,
    n_total: int | None = None,
) -> dict[str, Any]:
    return {
        "kind": "points",
        "label": label,
        "n": int(len(points) if n_total is None else n_total),
        "positions": _b64(points, "<f4"),
        "color": color,
        "size": size,
        "visible": visible,
    }


def _triangles_layer(
    label: str,
    vertices: np.ndarray,
    faces: np.ndarray,
    color: str,
    *,
    visible: bool = True,
    wireframe: bool = False,
    alpha: float = 1.0,
    values: np.ndarray | None = None,
    n_total: int | None = None,
) -> dict[str, Any]:
    used = np.unique(faces)
    remap = np.zeros(len(vertices), np.int64)
    remap[used] = np.arange(len(used))
    layer = {
        "kind": "triangles",
        "label": label,
        "n": int(len(faces) if n_total is None else n_total),
        "positions": _b64(vertices[used], "<f4"),
        "indices": _b64(remap[faces], "<u4"),
        "color": color,
        "back_color": _COLORS["mesh_back"],
        "visible": visible,
        "wireframe": wireframe,
        "alpha": alpha,
    }
    if values is not None:
        v = np.asarray(values, dtype=np.float64)[used]
        finite = np.isfinite(v)
        lo, hi = (float(v[finite].min()), float(v[finite].max())) if finite.any() else (0.0, 1.0)
        scaled = np.where(finite, (v - lo) / (hi - lo if hi > lo else 1.0), 0.0)
        layer["values"] = _b64(scaled, "<f4")
        layer["value_range"] = [lo, hi]
    return layer


def _segments_layer(
    label: str, vertices: np.ndarray, segments: np.ndarray, color: str, *, visible: bool = True
) -> dict[str, Any]:
    used = np.unique(segments)
    remap = np.zeros(len(vertices), np.int64)
    remap[used] = np.arange(len(used))
    return {
        "kind": "lines",
        "label": label,
        "n": int(len(segments)),
        "positions": _b64(vertices[used], "<f4"),
        "indices": _b64(remap[segments], "<u4"),
        "color": color,
        "visible": visible,
    }


def _vertex_flags(mesh: Any, name: str, n: int) -> np.ndarray | None:
    values = getattr(mesh, "vertex_data", {}).get(name)
    if values is None:
        return None
    arr = np.asarray(values)
    if arr.shape != (n,):
        raise ValueError(f"mesh.vertex_data[{name!r}] must have shape ({n},); got {arr.shape}")
    return arr.astype(bool)


def _vertex_positions(mesh: Any, name: str, n: int) -> np.ndarray | None:
    values = getattr(mesh, "vertex_data", {}).get(name)
    if values is None:
        return None
    arr = np.asarray(values, dtype=np.float64)
    if arr.shape != (n, 3):
        raise ValueError(f"mesh.vertex_data[{name!r}] must have shape ({n}, 3); got {arr.shape}")
    return arr


def _table(rows: list[tuple[str, Any]], header: tuple[str, ...] | None = None) -> str:
    out = ["<table>"]
    if header:
        out.append("<tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in header) + "</tr>")
    for row in rows:
        cells = []
        for i, cell in enumerate(row):
            text = html.escape(str(cell))
            cls = ' class="num"' if i > 0 and _is_number(cell) else ""
            tag = "th" if i == 0 else "td"
            cells.append(f"<{tag}{cls}>{text}</{tag}>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    out.append("</table>")
    return "".join(out)


def _is_number(x: Any) -> bool:
    return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool)


def _fmt(value: Any) -> str:
    if value is None:
        return "n/a"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, (list, tuple)):
        return ", ".join(map(str, value)) if value else "none"
    if isinstance(value, dict):
        return ", ".join(f"{k} {v}" for k, v in value.items()) if value else "none"
    return str(value)


def _diagnostics_html(mesh: Any) -> str:
    diag = getattr(mesh, "diagnostics", None)
    if diag is None:
        return (
            '<p class="note">No diagnostics: this mesh was not produced by a reconstruction '
            "in this session (for example, it was read from a file).</p>"
        )
    d = diag.as_dict()
    timings = d.pop("timings", {}) or {}
    removed = d.pop("removed", {}) or {}
    warnings = d.pop("warnings", []) or []
    rows = [(k.replace("_", " "), _fmt(v)) for k, v in d.items()]
    parts = ['<div class="grid"><div>', _table(rows), "</div>"]
    if timings:
        total = sum(float(v) for v in timings.values())
        trows = [
            (stage, f"{float(sec):.3f}", f"{100 * float(sec) / total:.1f}%" if total > 0 else "")
            for stage, sec in timings.items()
        ]
        trows.append(("total", f"{total:.3f}", ""))
        parts += [
            "<div><h3>Timings per stage</h3>",
            _table(trows, ("stage", "seconds", "share")),
            "</div>",
        ]
    if removed:
        parts += [
            "<div><h3>Triangles removed, by rule</h3>",
            _table([(k, v) for k, v in removed.items()], ("rule", "triangles")),
            "</div>",
        ]
    parts.append("</div>")
    if warnings:
        parts.append(
            "<h3>Warnings</h3><ul>"
            + "".join(f'<li class="warn">{html.escape(str(w))}</li>' for w in warnings)
            + "</ul>"
        )
    return "".join(parts)


def _quality_html(report: QualityReport) -> str:
    parts = ['<div class="grid">']
    for title, rows in report.sections():
        if title == "Triangle quality":
            header = ("measure",) + tuple(rows[0][1].split())
            body = [(name, *vals.split()) for name, vals in rows[1:]]
            parts.append(f"<div><h3>{html.escape(title)}</h3>{_table(body, header)}</div>")
        else:
            parts.append(f"<div><h3>{html.escape(title)}</h3>{_table(rows)}</div>")
    parts.append("</div>")
    return "".join(parts)


def _histograms_html(report: QualityReport) -> str:
    svgs = [
        histogram_svg(name, m["histogram"]["edges"], m["histogram"]["counts"])
        for name, m in report.triangles.items()
    ]
    note = ""
    if report.n_zero_area_faces:
        note = (
            f'<p class="note">{report.n_zero_area_faces} zero-area faces are left out of '
            "the histograms.</p>"
        )
    return '<div class="grid">' + "".join(svgs) + "</div>" + note


def _sweep_html(sweep: Any) -> str:
    from ._sweep import _column, plot_pole_sweep

    thresholds = _column(sweep, "thresholds")
    bad = _column(sweep, "n_bad_poles")
    total = _column(sweep, "n_poles")
    reference = dict(getattr(sweep, "reference", None) or {})
    header = ("noise threshold", "bad poles", "total poles")
    rows = []
    for t, b, n in zip(thresholds, bad, total, strict=True):
        row = [f"{t:g}", int(b), int(n)]
        if reference:
            match = next((v for k, v in reference.items() if abs(float(k) - t) < 1e-9), None)
            row.append("" if match is None else f"{int(match[0])} / {int(match[1])}")
        rows.append(tuple(row))
    if reference:
        header = header + ("published (bad / total)",)
    parts = ['<div class="grid">']
    try:
        fig_bad, fig_total = plot_pole_sweep(sweep)
    except ImportError as exc:
        parts.append(f'<p class="note">Plots unavailable: {html.escape(str(exc))}</p>')
    else:
        for fig, alt in (
            (fig_bad, "Bad poles vs noise threshold"),
            (fig_total, "Total poles vs noise threshold"),
        ):
            parts.append(f'<img class="plot" alt="{alt}" src="{figure_to_data_uri(fig)}">')
    parts.append("</div>")
    parts.append(_table(rows, header))
    return "".join(parts)


def _badges(report: QualityReport) -> str:
    t = report.topology

    def badge(text: str, good: bool | None) -> str:
        cls = "" if good is None else (' class="good"' if good else ' class="bad"')
        return f"<span{cls}>{html.escape(text)}</span>"

    items = [
        badge("watertight" if t.is_watertight else "not watertight", t.is_watertight),
        badge("manifold" if t.is_manifold else "not manifold", t.is_manifold),
        badge("oriented" if t.is_oriented else "not oriented", t.is_oriented),
        badge(f"genus {t.genus}" if t.genus is not None else "genus n/a", None),
        badge(f"{t.n_components} component{'s' if t.n_components != 1 else ''}", None),
        badge(
            f"{t.n_boundary_loops} boundary loop{'s' if t.n_boundary_loops != 1 else ''}",
            t.n_boundary_loops == 0,
        ),
    ]
    if report.distance is not None and report.distance.hausdorff_rel is not None:
        items.append(badge(f"Hausdorff {report.distance.hausdorff_rel:.2e} of bbox diagonal", None))
    return '<div class="badges">' + "".join(items) + "</div>"


def write_report(
    path: str | PathLike,
    mesh: Any,
    *,
    points: Any = None,
    medial_axis: Any = None,
    sweep: Any = None,
    reference: Any = None,
    title: str | None = None,
    max_view_faces: int = 200_000,
) -> Path:
    """Write a single self-contained HTML report of a mesh.

    The page opens offline: an interactive 3D view (a small WebGL viewer embedded in the page;
    drag to orbit, wheel to zoom, shift-drag to pan, double-click to reset), the reconstruction
    diagnostics and timings, the quality table (`crustmesh.quality.mesh_quality`), histograms of
    the triangle quality and, when given, the pole-sweep plots. Geometry is embedded as base64
    Float32/Uint32 arrays, plots as inline SVG or PNG data URIs. Nothing is loaded from a
    network. Adding ``#show=all`` (or ``#show=wireframe,poles p+``: layer labels, comma
    separated) to the page's address turns layers on when it opens.

    Parameters
    ----------
    path : str or os.PathLike
        The HTML file to write (parent folders are created).
    mesh : Mesh
        The mesh (``vertices`` (N, 3), ``faces`` (K, 3)). Optional per-vertex layers are read
        from ``mesh.vertex_data``: ``"pole_positive"``, ``"pole_negative"`` (N, 3) pole
        positions (NaN rows: at infinity, not drawn), ``"bad_pole"`` (N,) bool (samples whose
        poles are bad), ``"no_umbrella"`` (N,) bool (vertices without an umbrella) and
        ``"pole_vector"`` (N, 3) (for the normal agreement; otherwise ``pole_positive - vertex``
        is used). ``mesh.diagnostics`` fills the diagnostics table when present.
    points : (P, 3) array_like or PointCloud, optional
        The input samples, drawn as a point layer.
    medial_axis : Mesh, optional
        A medial-axis approximation (the power shape), drawn translucent and coloured by
        ``medial_axis.vertex_data["radius"]`` when present; its ``edges`` as lines.
    sweep : object, optional
        A pole sweep (see `plot_pole_sweep`); adds its plots and a table.
    reference : array_like, Mesh or distance function, optional
        The true surface, for the distance metrics (see `crustmesh.quality.mesh_distance`).
    title : str, optional
        Page title. Default: built from the diagnostics and sizes.
    max_view_faces : int
        Above this many faces the *view* (only) is decimated by vertex clustering, and point
        layers are subsampled to 2.5 times this many points; the page says so. Metrics always
        use the full mesh. Default: 200 000.

    Returns
    -------
    pathlib.Path
        `path`.

    Raises
    ------
    ValueError, TypeError
        If the mesh arrays or vertex data have the wrong shape, or `max_view_faces` < 1.
    """
    if (
        isinstance(max_view_faces, bool)
        or not isinstance(max_view_faces, (int, np.integer))
        or max_view_faces < 1
    ):
        raise ValueError(f"max_view_faces must be an integer >= 1; got {max_view_faces!r}")
    vertices = as_points(mesh.vertices, "mesh.vertices", min_rows=0)
    faces = as_faces(mesh.faces, len(vertices), "mesh.faces")
    n = len(vertices)
    vertex_data = getattr(mesh, "vertex_data", {}) or {}
    pole_pos = _vertex_positions(mesh, "pole_positive", n)
    pole_neg = _vertex_positions(mesh, "pole_negative", n)
    pole_vectors = vertex_data.get("pole_vector")
    if pole_vectors is None and pole_pos is not None:
        pole_vectors = pole_pos - vertices
    if pole_vectors is not None:
        pole_vectors = np.asarray(pole_vectors, dtype=np.float64)
        if pole_vectors.shape != (n, 3):
            pole_vectors = None
    report = mesh_quality(vertices, faces, reference=reference, pole_vectors=pole_vectors)
    max_view_points = int(2.5 * max_view_faces)

    notes: list[str] = []
    layers: list[dict[str, Any]] = []
    if len(faces):
        view_v, view_f = cluster_vertices(vertices, faces, max_view_faces)
        if len(view_f) < len(faces):
            notes.append(
                f"The 3D view is reduced: {len(view_f):,} of {len(faces):,} faces after vertex "
                "clustering, for display only. Every number on this page uses the full mesh."
            )
        layers.append(
            _triangles_layer(
                "mesh", view_v, view_f, _COLORS["mesh"], wireframe=True, n_total=len(faces)
            )
        )
    loops = report.topology.boundary_loops
    if loops:
        segs = np.concatenate([np.stack([lp, np.roll(lp, -1)], axis=1) for lp in loops])
        layers.append(_segments_layer("boundary edges", vertices, segs, _COLORS["boundary"]))
    if points is not None:
        pts = as_points(np.asarray(getattr(points, "points", points)), "points", min_rows=0)
        shown = subsample_points(pts, max_view_points)
        if len(shown) < len(pts):
            notes.append(f"Input points: {len(shown):,} of {len(pts):,} shown.")
        layers.append(
            _points_layer(
                "input points",
                shown,
                _COLORS["points"],
                size=2.0,
                visible=not len(faces),
                n_total=len(pts),
            )
        )
    for name, arr, label in (
        (("pole_positive"), pole_pos, "poles p+"),
        (("pole_negative"), pole_neg, "poles p\u2212"),
    ):
        if arr is None:
            continue
        finite = arr[np.isfinite(arr).all(axis=1)]
        shown = subsample_points(finite, max_view_points)
        if len(shown) < len(finite):
            notes.append(f"{label}: {len(shown):,} of {len(finite):,} shown.")
        layers.append(_points_layer(label, shown, _COLORS[name], size=2.5, n_total=len(finite)))
    for name, label in (
        ("bad_pole", "samples with bad poles"),
        ("no_umbrella", "vertices without an umbrella"),
    ):
        flags = _vertex_flags(mesh, name, n)
        if flags is None:
            continue
        layers.append(
            _points_layer(
                label,
                subsample_points(vertices[flags], max_view_points),
                _COLORS[name],
                size=5.0,
                n_total=int(flags.sum()),
            )
        )
    nm = report.topology.nonmanifold_vertices
    if len(nm):
        layers.append(
            _points_layer(
                "non-manifold vertices",
                vertices[nm],
                _COLORS["nonmanifold"],
                size=5.0,
                visible=len(nm) <= 500,
            )
        )
    if medial_axis is not None:
        mv = as_points(medial_axis.vertices, "medial_axis.vertices", min_rows=0)
        mf = as_faces(medial_axis.faces, len(mv), "medial_axis.faces")
        radius = (getattr(medial_axis, "vertex_data", {}) or {}).get("radius")
        if len(mf):
            view_mv, view_mf = cluster_vertices(mv, mf, max_view_faces)
            values = None
            if radius is not None and len(view_mf) == len(mf):
                values = np.asarray(radius, dtype=np.float64).reshape(-1)
                values = values if len(values) == len(mv) else None
            if len(view_mf) < len(mf):
                notes.append(f"Medial axis: {len(view_mf):,} of {len(mf):,} faces shown.")
            layers.append(
                _triangles_layer(
                    "medial axis",
                    view_mv,
                    view_mf,
                    _COLORS["medial_axis"],
                    visible=False,
                    alpha=0.55,
                    values=values,
                    n_total=len(mf),
                )
            )
        medial_edges = getattr(medial_axis, "edges", None)
        medial_edges = as_faces(
            np.empty((0, 2), np.int64) if medial_edges is None else medial_edges, len(mv),
            "medial_axis.edges", corners=2,
        )
        if len(medial_edges):
            layers.append(
                _segments_layer(
                    "medial curves" if len(mf) else "medial axis", mv, medial_edges,
                    _COLORS["medial_axis"], visible=False,
                )
            )
        elif not len(mf) and len(mv):
            layers.append(_points_layer("medial axis", mv, _COLORS["medial_axis"]))

    used = np.unique(faces) if len(faces) else np.arange(n)
    box_src = vertices[used] if len(used) else np.zeros((1, 3))
    if not len(faces) and points is not None and len(pts):
        box_src = pts
    data = {
        "bbox": [box_src.min(axis=0).tolist(), box_src.max(axis=0).tolist()],
        "layers": layers,
    }
    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    viewer_js = resources.files("crustmesh.report").joinpath("_viewer.js").read_text("utf-8")
    viewer_js = viewer_js.replace("</script", "<\\/script")

    diag = getattr(mesh, "diagnostics", None)
    if title is None:
        what = f"{diag.method} reconstruction" if diag is not None else "mesh"
        title = (
            f"crustmesh report: {what}, {report.n_vertices:,} vertices, {report.n_faces:,} faces"
        )
    import crustmesh

    version = getattr(crustmesh, "__version__", "")
    stamp = _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    notes_html = "".join(f'<p class="note">{html.escape(t)}</p>' for t in notes)
    sweep_section = ""
    if sweep is not None:
        sweep_section = (
            f"<section><h2>Bad poles and noise threshold</h2>{_sweep_html(sweep)}</section>"
        )
    ref_note = ""
    if report.distance is not None:
        ref_note = f'<p class="note">Distances: {html.escape(report.distance.method)}.</p>'
    page = f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="crustmesh {html.escape(version)}">
<title>{html.escape(title)}</title>
<style>{_CSS}</style>
</head>
<body>
<header><h1>{html.escape(title)}</h1>
<div class="sub">crustmesh {html.escape(version)} &middot; {html.escape(stamp)}</div></header>
<main>
<section id="summary"><h2>Summary</h2>{_badges(report)}</section>
<section id="view"><h2>3D view</h2>
<div id="crustmesh-viewer"><canvas id="crustmesh-canvas"></canvas>
<div id="crustmesh-controls"><div class="note">Drag: orbit &middot; wheel: zoom &middot;
shift-drag: pan &middot; double-click: reset. Blue: front faces, orange: back faces.</div></div>
</div>
<p id="crustmesh-status" class="note"></p>{notes_html}
</section>
<section id="diagnostics"><h2>Diagnostics</h2>{_diagnostics_html(mesh)}</section>
<section id="quality"><h2>Quality</h2>{_quality_html(report)}{ref_note}</section>
<section id="histograms"><h2>Triangle quality histograms</h2>{_histograms_html(report)}</section>
{sweep_section}
</main>
<script type="application/json" id="crustmesh-data">{payload}</script>
<script>
{viewer_js}
</script>
</body>
</html>
"""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out, page)
    logger.info("wrote report %s (%d bytes)", out, len(page))
    return out
