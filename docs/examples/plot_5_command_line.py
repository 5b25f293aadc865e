"""
The same from the command line
==============================

Every picture in this gallery can be made without Python: ``crustmesh reconstruct`` writes the
mesh and ``crustmesh report --png DIR`` its HTML report and a PNG montage (front, side, top,
iso). This example runs exactly those commands through `crustmesh.cli.main`, which takes the
arguments the ``crustmesh`` program does and returns its exit code::

    crustmesh reconstruct $CRUSTMESH_DATA/fertility.off -o fertility-mesh.ply
    crustmesh report fertility-mesh.ply -o fertility-report.html --png .
"""

# %%
import os
from pathlib import Path

from crustmesh.cli import main

data = Path(os.environ.get("CRUSTMESH_DATA", "../shared/data"))
path = data / "fertility.off"
if path.is_file():
    assert main(["reconstruct", str(path), "-o", "fertility-mesh.ply"]) == 0
    assert main(["report", "fertility-mesh.ply", "-o", "fertility-report.html", "--png", "."]) == 0
    # sphinx_gallery_start_ignore
    # The docs build keeps only the picture.
    Path("fertility-mesh.ply").unlink()
    Path("fertility-report.html").unlink()
    # sphinx_gallery_end_ignore
else:
    print(f"skipped: {path} is absent (set CRUSTMESH_DATA to the shared data folder)")
