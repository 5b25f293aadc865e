"""Plots embedded in the HTML report: inline SVG histograms and matplotlib figures as data URIs."""

from __future__ import annotations

import base64
import html
import io
import math
from collections.abc import Sequence
from typing import Any

__all__ = ["figure_to_data_uri", "histogram_svg"]

_LABELS = {
    "min_angle_deg": ("Minimum angle", "degrees"),
    "max_angle_deg": ("Maximum angle", "degrees"),
    "aspect_ratio": ("Aspect ratio", "longest edge / (2\u221a3 inradius)"),
    "radius_ratio": ("Radius ratio", "2 inradius / circumradius"),
}


def _tick(x: float | str) -> str:
    if isinstance(x, str) or math.isinf(x):
        return "\u221e"
    return f"{x:g}"


def histogram_svg(
    name: str,
    edges: Sequence[float | str],
    counts: Sequence[int],
    *,
    width: int = 420,
    height: int = 230,
) -> str:
    """Return an inline SVG bar chart of one per-face quality histogram.

    Parameters
    ----------
    name : str
        The measure, e.g. ``"min_angle_deg"`` (sets the title and the axis label).
    edges : sequence of float
        Bin edges, ``len(counts) + 1`` of them; the last may be infinite.
    counts : sequence of int
        Faces per bin.
    width, height : int
        Size in CSS pixels.

    Returns
    -------
    str
        An ``<svg>`` element (no XML namespace declaration, which HTML does not need).

    Notes
    -----
    Bars are drawn with equal widths, one per bin, labelled with their edges, so the uneven
    bins of the aspect ratio stay readable.
    """
    title, xlabel = _LABELS.get(name, (name, ""))
    left, right, top, bottom = 52, 10, 26, 44
    pw, ph = width - left - right, height - top - bottom
    n = max(len(counts), 1)
    peak = max(max(counts, default=0), 1)
    bw = pw / n
    parts = [
        f'<svg class="hist" width="{width}" height="{height}" viewBox="0 0 {width} {height}" '
        f'role="img" aria-label="{html.escape(title)} histogram">',
        f'<text x="{width / 2:.1f}" y="16" text-anchor="middle" class="title">'
        f"{html.escape(title)}</text>",
    ]
    for i, c in enumerate(counts):
        h = ph * c / peak
        x = left + i * bw
        parts.append(
            f'<rect x="{x + 0.5:.1f}" y="{top + ph - h:.1f}" width="{max(bw - 1, 0.5):.1f}" '
            f'height="{h:.1f}"><title>[{_tick(edges[i])}, {_tick(edges[i + 1])}): {c}'
            "</title></rect>"
        )
    parts.append(
        f'<line x1="{left}" y1="{top + ph}" x2="{left + pw}" y2="{top + ph}" class="axis"/>'
        f'<line x1="{left}" y1="{top}" x2="{left}" y2="{top + ph}" class="axis"/>'
    )
    step = max(1, math.ceil(len(edges) / 8))
    for i in range(0, len(edges), step):
        x = left + i * bw
        parts.append(
            f'<text x="{x:.1f}" y="{top + ph + 14}" text-anchor="middle" class="tick">'
            f"{_tick(edges[i])}</text>"
        )
    for frac in (0, 0.5, 1):
        y = top + ph * (1 - frac)
        parts.append(
            f'<text x="{left - 4}" y="{y + 4:.1f}" text-anchor="end" class="tick">'
            f"{int(round(peak * frac))}</text>"
        )
    parts.append(
        f'<text x="{left + pw / 2:.1f}" y="{height - 6}" text-anchor="middle" class="label">'
        f"{html.escape(xlabel)}</text>"
        f'<text x="12" y="{top + ph / 2:.1f}" text-anchor="middle" class="label" '
        f'transform="rotate(-90 12 {top + ph / 2:.1f})">faces</text>'
    )
    parts.append("</svg>")
    return "".join(parts)


def figure_to_data_uri(fig: Any, *, dpi: int = 110) -> str:
    """Render a matplotlib figure to a ``data:image/png;base64,...`` URI."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")
