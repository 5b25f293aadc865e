"""Reports: a self-contained HTML page, pole-sweep plots and PNG snapshots.

matplotlib is optional and imported only inside the functions that draw with it
(`plot_pole_sweep`, `render_png`, and the sweep plots of `write_report`).

- `write_report`: one offline HTML file with a WebGL view, diagnostics, quality tables and plots.
- `plot_pole_sweep`: "Bad poles vs noise threshold" and "Total poles vs noise threshold" figures.
- `render_png`: a PNG montage of a mesh from several viewpoints.
"""

from ._html import write_report
from ._render import VIEWS, render_png
from ._sweep import plot_pole_sweep

__all__ = ["VIEWS", "plot_pole_sweep", "render_png", "write_report"]
