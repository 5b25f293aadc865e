"""
Noisy inputs: crust, denoised crust and power crust
===================================================

20,000 samples of the built-in torus (genus 1) with isotropic Gaussian noise of 0.2% of its
bounding-box diagonal added to every coordinate. The crust needs noise-free samples: noise
puts small Voronoi cells between the samples and the crust opens up. Two steps of
moving-least-squares denoising (``denoise=2``) close it; the power crust stays watertight on
the raw noisy points because it leaves out the poles smaller than 4 times the noise it
measures (``small_pole_ratio``).
"""

# %%
import crustmesh
from crustmesh.report import render_png

sample = crustmesh.datasets.torus(20_000, noise=0.002, rng=1)
points = sample.points


def describe(mesh):
    """One line of the result's topology, and its distance to the true torus."""
    d = mesh.diagnostics
    off = sample.shape.distance(mesh.vertices)
    return (
        f"{d.method}: {mesh.n_faces:,} faces, watertight {d.is_watertight}, "
        f"{d.n_boundary_edges} boundary edges in {d.n_boundary_loops} loops, "
        f"{d.n_components} components, genus {d.genus} (true: {sample.shape.genus}); "
        f"vertices off the surface: mean {off.mean() / sample.shape.bbox_diagonal():.3%} "
        "of the diagonal"
    )


# %%
# The crust with the umbrella filter, on the noisy points. The estimated noise is reported
# relative to the sample spacing.
mesh = crustmesh.reconstruct(points)
print(describe(mesh))
print(f"noise level: {mesh.diagnostics.noise_level:.2f} x the spacing")
render_png(mesh, "noisy_torus_crust.png", views=("top", "iso"), size=(900, 450), up="z")

# %%
# The same crust after two denoising steps.
mesh = crustmesh.reconstruct(points, denoise=2)
print(describe(mesh))
render_png(mesh, "noisy_torus_denoised_crust.png", views=("top", "iso"), size=(900, 450), up="z")

# %%
# The power crust on the raw noisy points. Its vertices are power-diagram vertices near the
# surface, not the samples.
mesh = crustmesh.reconstruct(points, "powercrust")
print(describe(mesh))
render_png(mesh, "noisy_torus_powercrust.png", views=("top", "iso"), size=(900, 450), up="z")
