"""
Real models, default reconstruction
===================================

The shared models, reconstructed with the defaults (the crust and the umbrella filter). Only
the files' vertices are read: the faces a mesh file has are ignored, and the mesh drawn here is
crustmesh's, with the input points as its vertices. The line above each picture is the result's
own diagnostics.
"""

# %%
import os
from pathlib import Path

import crustmesh
from crustmesh.report import render_png

data = Path(os.environ.get("CRUSTMESH_DATA", "../shared/data"))


def reconstruct_and_draw(name, up="y", views=("front", "iso")):
    """Reconstruct one shared file and write NAME.png; print a note when it is absent."""
    path = data / name
    if not path.is_file():
        print(f"skipped: {path} is absent (set CRUSTMESH_DATA to the shared data folder)")
        return
    points = crustmesh.read_points(path).points
    mesh = crustmesh.reconstruct(points)
    d = mesh.diagnostics
    print(
        f"{name}: {len(points):,} points -> {mesh.n_faces:,} faces; manifold {d.is_manifold}, "
        f"watertight {d.is_watertight}, genus {d.genus}, {d.n_boundary_edges} boundary edges, "
        f"{sum(d.timings.values()):.1f} s"
    )
    render_png(mesh, f"{path.stem}.png", views=views, size=(900, 450), up=up)


# %%
# The Stanford bunny (35,947 points; the original mesh has an open base, which the crust
# covers).
reconstruct_and_draw("bunny.ply")

# %%
# A single raw range scan of the bunny (40,256 points): an open surface, so the result has a
# boundary, as it should.
reconstruct_and_draw("bun000.ply")

# %%
# Armadillo (43,243 points, genus 0).
reconstruct_and_draw("armadillo.obj")

# %%
# Fertility (4,494 points, genus 4).
reconstruct_and_draw("fertility.off")

# %%
# Fandisk (7,229 points), a CAD part with sharp creases: the hardest case for pole vectors.
reconstruct_and_draw("fandisk.off")

# %%
# Spot (2,930 points).
reconstruct_and_draw("spot.obj", views=("back", "side"))

# %%
# The MyCrust knot sample (10,000 points, genus 1).
reconstruct_and_draw("knot.mat", up="z")

# %%
# The MyCrust hippo sample (23,105 points), undersampled at its ears and legs.
reconstruct_and_draw("hippo.mat")
