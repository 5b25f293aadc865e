"""Meshes and sweeps shared by the report tests."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
from quality._meshes import grid, icosphere, torus

from crustmesh import Diagnostics, Mesh

PUBLISHED = {
    0.5: (909, 1528),
    0.53: (131, 2091),
    0.56: (41, 2168),
    0.59: (14, 2191),
    0.62: (2, 2201),
    0.65: (0, 2203),
}


def reconstruction_like() -> Mesh:
    """An icosphere dressed like a reconstruction: poles, flags and diagnostics."""
    v, f = icosphere(3)
    n = len(v)
    rng = np.random.default_rng(0)
    pole_pos = v * 0.2
    pole_neg = v * 3.0
    pole_neg[::7] = np.nan  # at infinity
    diag = Diagnostics(
        method="crust",
        backend="scipy",
        n_points=n,
        n_poles=2 * n - n // 7,
        n_bad_poles=3,
        n_faces=len(f),
        is_manifold=True,
        is_watertight=True,
        timings={"delaunay": 0.125, "poles": 0.031, "crust": 0.5},
        removed={"normal filter": 12},
        warnings=("a warning for the report",),
    )
    return Mesh(
        v,
        f,
        vertex_data={
            "pole_positive": pole_pos,
            "pole_negative": pole_neg,
            "pole_vector": pole_pos - v,
            "bad_pole": rng.random(n) < 0.05,
            "no_umbrella": rng.random(n) < 0.02,
        },
        diagnostics=diag,
    )


def medial_axis() -> Mesh:
    v, f = torus(24, 8, major=0.3, minor=0.05)
    return Mesh(v, f, vertex_data={"radius": 0.1 + np.abs(v[:, 2])})


def open_grid() -> Mesh:
    v, f = grid(6, 4)
    return Mesh(v, f)


def sweep(with_reference: bool = True):
    t = np.array(sorted(PUBLISHED))
    return SimpleNamespace(
        thresholds=t,
        n_bad_poles=np.array([900, 131, 41, 14, 2, 0]),
        n_poles=np.array([1528, 2091, 2168, 2191, 2201, 2194]),
        reference=PUBLISHED if with_reference else None,
    )
