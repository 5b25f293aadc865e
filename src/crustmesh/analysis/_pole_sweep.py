"""`pole_sweep`: bad and total poles (and optionally the mesh outcome) over noise thresholds."""

from __future__ import annotations

import csv
import io
import json
import logging
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_points, check_choice
from ..delaunay import BACKENDS
from ..errors import InputError, InputTypeError
from ..io import write_text_atomic
from ..poles import COMPAT, check_threshold, pole_counter

logger = logging.getLogger(__name__)

#: Table 1 of the seed paper (Goel & Bansal), knot.pts: noise threshold -> (bad poles, total
#: poles). These are exactly what the Power Crust program prints for ``-R threshold``.
SEED_TABLE_1: Mapping[float, tuple[int, int]] = MappingProxyType({
    0.5: (909, 1528),
    0.55: (131, 2091),
    0.58: (41, 2168),
    0.6: (14, 2191),
    0.62: (2, 2201),
    0.65: (0, 2203),
})

Reconstruct = Callable[[np.ndarray, float], Any]

# Thresholds closer than this are the same row of a reference table.
_KEY_DIGITS = 9


@dataclass(frozen=True, eq=False)
class PoleSweep:
    """Pole counts over a range of noise thresholds, one row per threshold.

    Attributes
    ----------
    thresholds : (T,) ndarray of float64
        The noise thresholds r, in the order given.
    n_bad_poles, n_poles : (T,) ndarray of int64
        Bad poles and total (kept) poles at each threshold; see `crustmesh.poles.PoleCount`.
    n_bad_samples : (T,) ndarray of int64
        Samples that failed the bad-pole test.
    n_faces : (T,) ndarray of int64 or None
        Faces of the mesh reconstructed at each threshold; None without `reconstruct`.
    is_watertight : (T,) ndarray of bool or None
        Whether that mesh is watertight; None without `reconstruct`.
    n_boundary_edges : (T,) ndarray of int64 or None
        Edges of that mesh in exactly one face; None without `reconstruct`.
    compat : str or None
        "powercrust" or None (see `crustmesh.poles.count_poles`).
    backend : str
        Delaunay backend used.
    n_points : int
        Input points.
    reference : dict of float to (int, int), or None
        Published (bad poles, total poles) per threshold to compare with, e.g. `SEED_TABLE_1`.
    source : str or None
        Where the points came from (a file name), for reports.
    """

    thresholds: np.ndarray
    n_bad_poles: np.ndarray
    n_poles: np.ndarray
    n_bad_samples: np.ndarray
    compat: str | None
    backend: str
    n_points: int
    n_faces: np.ndarray | None = None
    is_watertight: np.ndarray | None = None
    n_boundary_edges: np.ndarray | None = None
    reference: dict[float, tuple[int, int]] | None = None
    source: str | None = None

    def __len__(self) -> int:
        return len(self.thresholds)

    @property
    def has_mesh_outcome(self) -> bool:
        """Whether the mesh columns were computed."""
        return self.n_faces is not None

    def reference_at(self, threshold: float) -> tuple[int, int] | None:
        """Return the reference (bad poles, total poles) at `threshold`, or None."""
        if not self.reference:
            return None
        table = {round(float(k), _KEY_DIGITS): v for k, v in self.reference.items()}
        return table.get(round(float(threshold), _KEY_DIGITS))

    def matches_reference(self) -> np.ndarray | None:
        """Return (T,) bool: the row equals its reference row; None without a reference.

        Rows with no reference value are False.
        """
        if not self.reference:
            return None
        out = np.zeros(len(self), dtype=bool)
        for k, r in enumerate(self.thresholds):
            ref = self.reference_at(r)
            out[k] = ref is not None and ref == (int(self.n_bad_poles[k]), int(self.n_poles[k]))
        return out

    def rows(self) -> list[dict[str, Any]]:
        """Return one dict per threshold (the CSV rows), JSON-ready."""
        out = []
        for k, r in enumerate(self.thresholds):
            row: dict[str, Any] = {
                "threshold": float(r),
                "n_bad_poles": int(self.n_bad_poles[k]),
                "n_poles": int(self.n_poles[k]),
                "n_bad_samples": int(self.n_bad_samples[k]),
            }
            if self.has_mesh_outcome:
                row["n_faces"] = int(self.n_faces[k])
                row["is_watertight"] = bool(self.is_watertight[k])
                row["n_boundary_edges"] = int(self.n_boundary_edges[k])
            if self.reference:
                ref = self.reference_at(r)
                row["reference_n_bad_poles"] = None if ref is None else int(ref[0])
                row["reference_n_poles"] = None if ref is None else int(ref[1])
            out.append(row)
        return out

    def as_dict(self) -> dict[str, Any]:
        """Return the sweep as a JSON-ready dict: metadata, column lists and the reference."""
        out: dict[str, Any] = {
            "source": self.source,
            "compat": self.compat,
            "backend": self.backend,
            "n_points": int(self.n_points),
            "thresholds": [float(r) for r in self.thresholds],
            "n_bad_poles": [int(x) for x in self.n_bad_poles],
            "n_poles": [int(x) for x in self.n_poles],
            "n_bad_samples": [int(x) for x in self.n_bad_samples],
        }
        if self.has_mesh_outcome:
            out["n_faces"] = [int(x) for x in self.n_faces]
            out["is_watertight"] = [bool(x) for x in self.is_watertight]
            out["n_boundary_edges"] = [int(x) for x in self.n_boundary_edges]
        out["reference"] = None if self.reference is None else [
            {"threshold": float(r), "n_bad_poles": int(b), "n_poles": int(t)}
            for r, (b, t) in sorted(self.reference.items())
        ]
        matches = self.matches_reference()
        out["matches_reference"] = None if matches is None else [bool(x) for x in matches]
        return out

    def csv_text(self) -> str:
        """Return the CSV text `to_csv` writes.

        Columns: threshold, n_bad_poles, n_poles, n_bad_samples, then n_faces,
        is_watertight, n_boundary_edges (with a mesh outcome), then reference_n_bad_poles,
        reference_n_poles (with a reference; empty where it has no row).
        """
        rows = self.rows()
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: ("" if v is None else _csv_value(v)) for k, v in row.items()})
        return buffer.getvalue()

    def to_csv(self, path: str | os.PathLike) -> Path:
        """Write one row per threshold to a CSV file (see `csv_text`), atomically.

        Returns
        -------
        Path
            The file written.

        Raises
        ------
        WriteError
            If the file cannot be written; an existing file is left as it was.
        """
        return write_text_atomic(path, self.csv_text())

    def to_json(self, path: str | os.PathLike) -> Path:
        """Write `as_dict` as JSON, atomically.

        Returns
        -------
        Path
            The file written.

        Raises
        ------
        WriteError
            If the file cannot be written; an existing file is left as it was.
        """
        return write_text_atomic(path, json.dumps(self.as_dict(), indent=2) + "\n")

    def to_table(self) -> str:
        """Return an aligned plain-text table, one row per threshold."""
        header = ["threshold", "bad poles", "total poles"]
        if self.has_mesh_outcome:
            header += ["faces", "watertight", "boundary edges"]
        if self.reference:
            header += ["ref. bad", "ref. total", "match"]
        body = []
        for row in self.rows():
            cells = [_format_threshold(row["threshold"]), str(row["n_bad_poles"]),
                     str(row["n_poles"])]
            if self.has_mesh_outcome:
                cells += [str(row["n_faces"]), "yes" if row["is_watertight"] else "no",
                          str(row["n_boundary_edges"])]
            if self.reference:
                ref_bad, ref_total = row["reference_n_bad_poles"], row["reference_n_poles"]
                if ref_bad is None:
                    cells += ["-", "-", ""]
                else:
                    same = (ref_bad, ref_total) == (row["n_bad_poles"], row["n_poles"])
                    cells += [str(ref_bad), str(ref_total), "yes" if same else "NO"]
            body.append(cells)
        widths = [max(len(h), *(len(c[i]) for c in body)) for i, h in enumerate(header)]
        lines = ["  ".join(h.rjust(w) for h, w in zip(header, widths, strict=True))]
        lines += ["  ".join(c.rjust(w) for c, w in zip(cells, widths, strict=True))
                  for cells in body]
        return "\n".join(lines)

    def __repr__(self) -> str:
        what = f"compat={self.compat!r}, backend={self.backend!r}, n_points={self.n_points}"
        if self.source:
            what = f"source={self.source!r}, " + what
        return f"PoleSweep({what}, {len(self)} thresholds)\n{self.to_table()}"


def pole_sweep(
    points: ArrayLike,
    thresholds: ArrayLike,
    *,
    compat: Literal["powercrust"] | None = None,
    backend: Literal["auto", "cgal", "scipy"] = "auto",
    reconstruct: Reconstruct | None = None,
    reference: Mapping[float, tuple[int, int]] | None = None,
    source: str | None = None,
) -> PoleSweep:
    """Count bad and total poles over several noise thresholds, with one triangulation.

    Parameters
    ----------
    points : (N, 3) array_like of float
        Samples.
    thresholds : (T,) array_like of float
        Noise thresholds r > 0, in any order (kept as given); ``r >= 1`` turns the test off.
    compat : {"powercrust"} or None
        "powercrust" counts exactly as the Power Crust program prints (the seed's Table 1);
        None uses `compute_poles` + `flag_bad_poles`. See `crustmesh.poles.count_poles`.
        Default: None.
    backend : {"auto", "cgal", "scipy"}
        Delaunay backend. Default: "auto".
    reconstruct : callable, optional
        ``reconstruct(points, threshold) -> mesh``, called once per threshold with the
        original points; the mesh needs ``.faces`` (K, 3) and may have ``.diagnostics`` with
        ``is_watertight`` and ``n_boundary_edges`` (computed from the faces when absent or
        None). For example ``lambda p, r: crustmesh.reconstruct(p, "crust", noise_threshold=r)``.
        Default: None (no mesh columns).
    reference : mapping of float to (int, int), optional
        Published (bad poles, total poles) per threshold, e.g. `SEED_TABLE_1`.
    source : str, optional
        A name for the points (a file name), kept for reports.

    Returns
    -------
    PoleSweep

    Raises
    ------
    ValueError
        If `thresholds` is empty or not 1-D, a threshold is not a finite number > 0, or
        `compat` or `backend` is unknown.
    TypeError
        If `reconstruct` is not callable or returns no ``faces``.

    See Also
    --------
    crustmesh.poles.count_poles : one threshold.
    crustmesh.poles.flag_bad_poles : the per-sample test.

    Notes
    -----
    The Delaunay triangulation and the poles are computed once; each threshold costs one
    vectorised pass over the (sample, tetrahedron) incidences, O(M), plus the
    reconstruction when asked for.

    References
    ----------
    N. Amenta, S. Choi, R. K. Kolluri, "The power crust", Proc. 6th ACM Symposium on Solid
    Modeling and Applications, 2001, pp. 249-266.

    Examples
    --------
    >>> from crustmesh import datasets
    >>> points = datasets.torus(2000, noise=0.005).points
    >>> sweep = pole_sweep(points, [0.4, 0.6, 1.0])
    >>> bool((sweep.n_bad_poles[:-1] >= sweep.n_bad_poles[1:]).all()), int(sweep.n_bad_poles[-1])
    (True, 0)
    """
    pts = as_points(points)
    values = _check_thresholds(thresholds)
    check_choice(compat, "compat", COMPAT)
    check_choice(backend, "backend", BACKENDS)
    if reconstruct is not None and not callable(reconstruct):
        raise InputTypeError(
            f"reconstruct must be a callable (points, threshold) -> mesh or None; "
            f"got {type(reconstruct).__name__}"
        )
    ref = _check_reference(reference)

    counter = pole_counter(pts, compat=compat, backend=backend)
    counts = [counter.count(r) for r in values]
    n_faces = is_watertight = n_boundary = None
    if reconstruct is not None:
        outcome = [_mesh_outcome(reconstruct(pts, float(r)), r) for r in values]
        n_faces = np.array([o[0] for o in outcome], dtype=np.int64)
        is_watertight = np.array([o[1] for o in outcome], dtype=bool)
        n_boundary = np.array([o[2] for o in outcome], dtype=np.int64)
    for c in counts:
        logger.info("r=%g: %d bad poles, %d poles", c.threshold, c.n_bad_poles, c.n_poles)
    return PoleSweep(
        thresholds=values,
        n_bad_poles=np.array([c.n_bad_poles for c in counts], dtype=np.int64),
        n_poles=np.array([c.n_poles for c in counts], dtype=np.int64),
        n_bad_samples=np.array([c.n_bad_samples for c in counts], dtype=np.int64),
        compat=compat,
        backend=counter.backend,
        n_points=len(pts),
        n_faces=n_faces,
        is_watertight=is_watertight,
        n_boundary_edges=n_boundary,
        reference=ref,
        source=source,
    )


def boundary_edge_count(faces: ArrayLike) -> tuple[int, bool]:
    """Count the edges in exactly one face and say whether every edge is in exactly two.

    Parameters
    ----------
    faces : (K, 3) array_like of int
        Triangles.

    Returns
    -------
    n_boundary_edges : int
    is_watertight : bool
        True when there is at least one face and every edge has exactly two faces.
    """
    tri = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    if len(tri) == 0:
        return 0, False
    edges = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    _, count = np.unique(edges, axis=0, return_counts=True)
    return int(np.count_nonzero(count == 1)), bool((count == 2).all())


def _mesh_outcome(mesh: Any, threshold: float) -> tuple[int, bool, int]:
    faces = getattr(mesh, "faces", None)
    if faces is None:
        raise InputTypeError(
            f"reconstruct must return a mesh with .faces; at threshold {threshold:g} it "
            f"returned {type(mesh).__name__}"
        )
    faces = np.asarray(faces)
    diagnostics = getattr(mesh, "diagnostics", None)
    watertight = getattr(diagnostics, "is_watertight", None)
    boundary = getattr(diagnostics, "n_boundary_edges", None)
    if watertight is None or boundary is None:
        counted_boundary, counted_watertight = boundary_edge_count(faces)
        boundary = counted_boundary if boundary is None else boundary
        watertight = counted_watertight if watertight is None else watertight
    return len(faces), bool(watertight), int(boundary)


def _check_thresholds(thresholds: ArrayLike) -> np.ndarray:
    try:
        values = np.asarray(thresholds, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputTypeError(
            f"thresholds must be a 1-D array of numbers; got {type(thresholds).__name__}"
        ) from exc
    if values.ndim != 1 or len(values) == 0:
        raise InputError(f"thresholds must be a non-empty 1-D array; got shape {values.shape}")
    for k, r in enumerate(values):
        check_threshold(float(r), f"thresholds[{k}]")
    return values.copy()


def _check_reference(reference: Mapping | None) -> dict[float, tuple[int, int]] | None:
    if reference is None:
        return None
    try:
        return {float(k): (int(v[0]), int(v[1])) for k, v in dict(reference).items()}
    except (TypeError, ValueError, IndexError) as exc:
        raise InputTypeError(
            "reference must map thresholds to (bad poles, total poles) pairs, like "
            f"SEED_TABLE_1; got {reference!r}"
        ) from exc


def _format_threshold(r: float) -> str:
    text = f"{r:.6f}".rstrip("0")
    whole, _, decimals = text.partition(".")
    return f"{whole}.{decimals.ljust(2, '0')}"


def _csv_value(value: Any) -> Any:
    if isinstance(value, float):
        return repr(round(value, 12))
    return value


