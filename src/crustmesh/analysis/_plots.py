"""Plots of a pole sweep: bad poles and total poles against the noise threshold.

matplotlib is imported on first use (``pip install crustmesh[report]``). Figures are built
with `matplotlib.figure.Figure`, never pyplot, so no GUI backend or global state is touched.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import BackendUnavailableError

_COLOUR = "#1f5fa8"
_REFERENCE = "#d0562b"


def plot_pole_sweep(sweep: Any) -> tuple[Any, Any]:
    """Plot bad poles and total poles against the noise threshold (the seed's Figures 3, 4).

    Parameters
    ----------
    sweep : PoleSweep or similar
        Any object with 1-D attributes ``thresholds``, ``n_bad_poles``, ``n_poles`` and
        optionally ``reference`` (dict threshold -> (bad, total), drawn as open markers),
        ``source``, ``compat`` and ``n_points`` (used in the titles).

    Returns
    -------
    fig_bad, fig_total : matplotlib.figure.Figure
        Save them with ``fig.savefig("name.png", dpi=150)`` or ``"name.svg"``.

    Raises
    ------
    BackendUnavailableError
        If matplotlib is not installed.
    """
    try:
        from matplotlib.figure import Figure
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise BackendUnavailableError(
            "plotting needs matplotlib: pip install 'crustmesh[report]'"
        ) from exc

    r = np.asarray(sweep.thresholds, dtype=float)
    order = np.argsort(r, kind="stable")
    r = r[order]
    bad = np.asarray(sweep.n_bad_poles)[order]
    total = np.asarray(sweep.n_poles)[order]
    reference = getattr(sweep, "reference", None) or {}
    ref_r = np.array(sorted(reference), dtype=float)
    ref_bad = np.array([reference[k][0] for k in sorted(reference)])
    ref_total = np.array([reference[k][1] for k in sorted(reference)])

    subtitle = _subtitle(sweep)
    figures = []
    for values, ref_values, what in ((bad, ref_bad, "Bad poles"),
                                     (total, ref_total, "Total poles")):
        fig = Figure(figsize=(6.4, 4.4), layout="constrained")
        ax = fig.add_subplot()
        ax.plot(r, values, "-o", color=_COLOUR, lw=1.8, ms=5, label="crustmesh", zorder=3)
        if len(ref_r):
            ax.plot(ref_r, ref_values, "s", ms=10, mfc="none", mec=_REFERENCE, mew=1.6,
                    label="seed paper, Table 1", zorder=4)
        every = np.concatenate([values, ref_values]).astype(float)
        top = max(float(every.max()), 1.0)
        for k, (x, y) in enumerate(zip(r, values, strict=True)):
            if k and y == values[k - 1]:
                continue  # label each value once, where a run of equal values starts
            last = k == len(r) - 1 and len(r) > 1
            ax.annotate(f"{int(y)}", (x, y), textcoords="offset points",
                        xytext=(-8, 9) if last else (8, 9), ha="right" if last else "left",
                        fontsize=8, color=_COLOUR,
                        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none",
                              "alpha": 0.8})
        ax.set_xlabel("noise threshold r")
        ax.set_ylabel(what.lower())
        ax.set_title(f"{what} against the noise threshold\n{subtitle}", fontsize=10)
        if what == "Bad poles":
            ax.set_ylim(0, top * 1.12)
        else:  # total poles vary over a narrower band: show it
            bottom = float(every.min())
            margin = max(0.12 * (top - bottom), 0.02 * top)
            ax.set_ylim(max(0.0, bottom - margin), top + margin)
        pad = 0.04 * max(float(r.max() - r.min()), 0.1)
        ax.set_xlim(r.min() - pad, r.max() + pad)
        ax.grid(True, color="0.85", lw=0.6)
        ax.legend(loc="best", frameon=False, fontsize=9)
        figures.append(fig)
    return figures[0], figures[1]


def _subtitle(sweep: Any) -> str:
    parts = []
    source = getattr(sweep, "source", None)
    if source:
        parts.append(str(source))
    n_points = getattr(sweep, "n_points", None)
    if n_points:
        parts.append(f"{int(n_points):,} points")
    compat = getattr(sweep, "compat", None)
    parts.append("Power Crust compatible counts" if compat == "powercrust"
                 else "crustmesh poles")
    return ", ".join(parts)
