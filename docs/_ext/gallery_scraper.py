"""Sphinx-Gallery image scraper for the PNG files an example writes.

crustmesh's pictures are PNG files (`crustmesh.report.render_png`, ``fig.savefig`` of the
plain matplotlib figures that `crustmesh.report.plot_pole_sweep` returns), not pyplot figures,
so the built-in matplotlib scraper does not see them. Examples write into their working folder
(the examples folder during the build); after each code block this moves the PNG files that
block wrote into the gallery's image folder, in the order they were written, and shows them
below the block.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from sphinx_gallery.scrapers import figure_rst


def png_files(block, block_vars, gallery_conf, **kwargs):
    """Move the PNG files written next to the example into the gallery; return their reST."""
    folder = Path(block_vars["src_file"]).parent
    written = sorted(folder.glob("*.png"), key=lambda p: (p.stat().st_mtime_ns, p.name))
    destinations = iter(block_vars["image_path_iterator"])
    images = []
    for png in written:
        destination = next(destinations)
        shutil.move(png, destination)
        images.append(str(destination))
    return figure_rst(images, gallery_conf["src_dir"])
