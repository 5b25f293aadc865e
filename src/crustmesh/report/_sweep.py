"""Plots of a bad-pole sweep: bad and total poles against the noise threshold."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import BackendUnavailableError

__all__ = ["plot_pole_sweep"]

_OURS = "crustmesh"
_PUBLISHED = "published (seed Table 1)"


def _require_matplotlib():
    try:
        from matplotlib.figure import Figure
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise BackendUnavailableError(
            "plotting needs matplotlib: pip install 'crustmesh[report]' (or pip install matplotlib)"
        ) from exc
    return Figure


def _column(sweep: Any, name: str) -> np.ndarray:
    if not hasattr(sweep, name):
        raise TypeError(
            f"sweep must have 1-D array attributes thresholds, n_bad_poles and n_poles; "
            f"{type(sweep).__name__} has no {name!r}"
        )
    arr = np.asarray(getattr(sweep, name), dtype=np.float64)
    if arr.ndim != 1:
        raise ValueError(f"sweep.{name} must be 1-D; got shape {arr.shape}")
    return arr


def plot_pole_sweep(sweep: Any) -> tuple[Any, Any]:
    """Plot bad poles and total poles against the noise threshold.

    Parameters
    ----------
    sweep : object
        Anything with 1-D array attributes ``thresholds``, ``n_bad_poles`` and ``n_poles`` of one
        length, and optionally ``reference``: None or a dict mapping a threshold to a
        ``(bad, total)`` pair (for example the seed paper's Table 1), drawn as separate markers.

    Returns
    -------
    fig_bad, fig_total : matplotlib.figure.Figure
        "Bad poles vs noise threshold" and "Total poles vs noise threshold". They are plain
        `Figure` objects (not registered with pyplot): save them with ``fig.savefig(path)``
        as PNG or SVG.

    Raises
    ------
    BackendUnavailableError
        If matplotlib is not installed.
    TypeError, ValueError
        If `sweep` lacks an attribute or the columns differ in length.
    """
    Figure = _require_matplotlib()
    thresholds = _column(sweep, "thresholds")
    bad = _column(sweep, "n_bad_poles")
    total = _column(sweep, "n_poles")
    if not (len(thresholds) == len(bad) == len(total)):
        raise ValueError(
            "sweep.thresholds, sweep.n_bad_poles and sweep.n_poles must have one length; got "
            f"{len(thresholds)}, {len(bad)} and {len(total)}"
        )
    reference = getattr(sweep, "reference", None)
    ref_t = ref_bad = ref_total = None
    if reference:
        items = sorted((float(t), v) for t, v in dict(reference).items())
        ref_t = np.array([t for t, _ in items])
        ref_bad = np.array([float(v[0]) for _, v in items])
        ref_total = np.array([float(v[1]) for _, v in items])
    order = np.argsort(thresholds, kind="stable")
    figures = []
    for title, ylabel, ours, ref in (
        ("Bad poles vs noise threshold", "bad poles", bad, ref_bad),
        ("Total poles vs noise threshold", "total poles", total, ref_total),
    ):
        fig = Figure(figsize=(6.0, 4.0), layout="constrained")
        ax = fig.add_subplot()
        ax.plot(thresholds[order], ours[order], "o-", color="#1f77b4", label=_OURS, zorder=3)
        if ref is not None:
            ax.plot(
                ref_t,
                ref,
                "s",
                markersize=9,
                markerfacecolor="none",
                markeredgewidth=1.6,
                color="#d62728",
                label=_PUBLISHED,
                zorder=4,
            )
        ax.set_title(title)
        ax.set_xlabel("noise threshold")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend()
        figures.append(fig)
    return figures[0], figures[1]
