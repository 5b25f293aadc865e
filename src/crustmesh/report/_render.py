"""Static PNG snapshots of a mesh from several viewpoints (matplotlib mplot3d)."""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np

from .._validation import as_faces, as_points, check_choice
from ..errors import InputError
from ._decimate import cluster_vertices
from ._sweep import _require_matplotlib

logger = logging.getLogger(__name__)

__all__ = ["VIEWS", "render_png"]

#: Camera (elevation, azimuth) in degrees for each named view, in matplotlib's z-up frame (the
#: mesh is rotated into it first, see ``up``): "front" looks along +y, "side" along -x, "top"
#: down the up axis.
VIEWS: dict[str, tuple[float, float]] = {
    "front": (0.0, -90.0),
    "back": (0.0, 90.0),
    "side": (0.0, 0.0),
    "top": (90.0, -90.0),
    "bottom": (-90.0, -90.0),
    "iso": (28.0, -55.0),
}


def _camera_direction(elev: float, azim: float) -> np.ndarray:
    e, a = math.radians(elev), math.radians(azim)
    return np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])


def render_png(
    mesh: Any,
    path: str | PathLike,
    *,
    views: Sequence[str] = ("front", "side", "top", "iso"),
    size: tuple[int, int] = (800, 600),
    max_faces: int = 100_000,
    color: str = "#8fb3d9",
    up: str = "y",
) -> Path:
    """Write one PNG montage of a mesh seen from several viewpoints.

    Parameters
    ----------
    mesh : Mesh
        Any object with ``vertices`` (N, 3) and ``faces`` (K, 3).
    path : str or os.PathLike
        The PNG file to write (parent folders are created).
    views : sequence of str
        Names from `VIEWS` ("front", "back", "side", "top", "bottom", "iso"), one panel each,
        laid out in a grid of up to two columns. Default: front, side, top, iso.
    size : (int, int)
        Width and height of the whole image, in pixels. Default: (800, 600).
    max_faces : int
        Above this many faces the picture (only) is decimated by vertex clustering.
        Default: 100 000.
    color : str
        Base colour of the surface.
    up : {"y", "z", "x"}
        The mesh's up axis. Default: "y", the convention of most scanned meshes (PLY, OBJ) and
        of the HTML viewer; "front" then looks at the mesh from +z.

    Returns
    -------
    pathlib.Path
        `path`.

    Raises
    ------
    BackendUnavailableError
        If matplotlib is not installed.
    ValueError
        If a view name is unknown or `size` is not positive.

    Notes
    -----
    Faces are flat shaded by a light at the camera (two-sided, so inward-facing faces show
    too) and drawn with matplotlib's painter's algorithm, which can misorder a few faces where
    surfaces interpenetrate. Axes are scaled equally.
    """
    Figure = _require_matplotlib()
    from matplotlib.colors import to_rgb
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    for v in views:
        check_choice(v, "views", VIEWS)
    if len(views) == 0:
        raise InputError("views must name at least one view; got an empty sequence")
    width, height = (int(size[0]), int(size[1]))
    if width <= 0 or height <= 0:
        raise InputError(f"size must be two positive pixel counts; got {size!r}")
    check_choice(up, "up", ("x", "y", "z"))
    verts = as_points(mesh.vertices, "mesh.vertices", min_rows=0)
    tri = as_faces(mesh.faces, len(verts), "mesh.faces")
    # A proper rotation taking the up axis to z (so orientation and shading are unchanged).
    if up == "y":
        verts = np.stack([verts[:, 0], -verts[:, 2], verts[:, 1]], axis=1)
    elif up == "x":
        verts = np.stack([verts[:, 1], verts[:, 2], verts[:, 0]], axis=1)
    reduced = len(tri) > max_faces
    if reduced:
        verts, tri = cluster_vertices(verts, tri, max_faces)
        logger.info("render_png: view decimated to %d faces", len(tri))
    used = np.unique(tri)
    if len(used):
        lo, hi = verts[used].min(axis=0), verts[used].max(axis=0)
    else:
        lo, hi = np.zeros(3), np.ones(3)
    extent = np.maximum(hi - lo, 1e-12 * max(float(np.max(hi - lo)), 1.0))
    centre = (lo + hi) / 2
    half = extent.max() / 2
    corners = verts[tri]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    norm = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.divide(normals, norm, out=np.zeros_like(normals), where=norm > 0)
    base = np.array(to_rgb(color))

    n_cols = 1 if len(views) == 1 else 2
    n_rows = math.ceil(len(views) / n_cols)
    dpi = 100
    fig = Figure(figsize=(width / dpi, height / dpi), dpi=dpi)
    fig.subplots_adjust(left=0, right=1, bottom=0, top=1, wspace=0, hspace=0)
    for i, name in enumerate(views):
        elev, azim = VIEWS[name]
        ax = fig.add_subplot(n_rows, n_cols, i + 1, projection="3d")
        light = _camera_direction(elev, azim)
        light = light + 0.35 * np.cross([0.0, 0.0, 1.0], light) + np.array([0.0, 0.0, 0.3])
        light /= np.linalg.norm(light)
        shade = 0.35 + 0.65 * np.abs(normals @ light)
        facecolors = np.clip(base[None, :] * shade[:, None], 0, 1)
        # Edges in the face colour hide the anti-aliasing seams between neighbouring faces.
        coll = Poly3DCollection(
            corners, facecolors=facecolors, edgecolors=facecolors, linewidths=0.25
        )
        ax.add_collection3d(coll)
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        ax.set_zlim(centre[2] - half, centre[2] + half)
        ax.set_proj_type("ortho")
        ax.set_box_aspect((1, 1, 1), zoom=1.1)
        ax.view_init(elev=elev, azim=azim)
        ax.set_axis_off()
        ax.set_title(name, y=0.92, fontsize=10)
    if reduced:
        fig.text(0.01, 0.01, f"view decimated to {len(tri)} faces", fontsize=8, color="0.4")
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, format="png", dpi=dpi)
    return out
