"""
The power shape: a medial-axis approximation
============================================

``method="powercrust"`` returns the power crust's surface and, in ``mesh.medial_axis``, its
*power shape*: the inner poles as vertices (with their polar radii in
``vertex_data["radius"]``) and the regular-triangulation triangles joining them. Where the
medial axis is a curve, as for tubes, the power shape is a set of ``edges`` instead, which the
renderer does not draw, so the pictures use shapes whose medial axis is a sheet.
"""

# %%
import os
from pathlib import Path

import crustmesh
from crustmesh.report import render_png

data = Path(os.environ.get("CRUSTMESH_DATA", "../shared/data"))


def draw_power_shape(name, views):
    """Write NAME_power_crust.png and NAME_power_shape.png; print a note when it is absent."""
    path = data / name
    if not path.is_file():
        print(f"skipped: {path} is absent (set CRUSTMESH_DATA to the shared data folder)")
        return
    mesh = crustmesh.reconstruct(crustmesh.read_points(path).points, "powercrust")
    shape = mesh.medial_axis
    print(
        f"{name}: power crust {mesh.n_faces:,} faces, watertight "
        f"{mesh.diagnostics.is_watertight}\npower shape: {shape.n_vertices:,} inner poles, "
        f"{shape.n_faces:,} triangles, {len(shape.edges):,} edges"
    )
    render_png(mesh, f"{path.stem}_power_crust.png", views=views, size=(450, 450))
    render_png(shape, f"{path.stem}_power_shape.png", views=views, size=(450, 450),
               color="#d9a38f")


# %%
# Spot (2,930 points): the surface, and the sheet inside it that its inner poles span.
draw_power_shape("spot.obj", views=("side",))

# %%
# Fertility (4,494 points, genus 4).
draw_power_shape("fertility.off", views=("front",))
