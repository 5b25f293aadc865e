"""`reconstruct` dispatches to each method and returns a Mesh that says what it is."""

import re

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets, read_mesh
from crustmesh.cli import main
from crustmesh.io import write_points


def test_powercrust_method_is_watertight_with_its_medial_axis(native):
    sample = datasets.torus(5000, rng=4)
    mesh = crustmesh.reconstruct(sample.points, "powercrust")
    d = mesh.diagnostics
    assert d.method == "powercrust" and d.is_watertight and d.genus == 1
    assert "noise" in d.timings and "poles" in d.timings
    axis = mesh.medial_axis
    assert axis is not None and axis.n_vertices > 0
    core = np.hypot(np.hypot(axis.vertices[:, 0], axis.vertices[:, 1]) - 1.0, axis.vertices[:, 2])
    assert np.median(core) < 0.05


def test_noise_threshold_leaves_bad_poles_out():
    points = datasets.torus(3000, noise=0.005, rng=1).points
    strict = crustmesh.reconstruct(points, "crust", noise_threshold=0.5, filter=None)
    off = crustmesh.reconstruct(points, "crust", noise_threshold=1.0, filter=None)
    assert strict.diagnostics.n_bad_poles > 0 and off.diagnostics.n_bad_poles == 0
    assert strict.vertex_data["bad_pole"].sum() > 0 and not off.vertex_data["bad_pole"].any()
    assert strict.diagnostics.n_poles < off.diagnostics.n_poles


def test_cli_writes_the_medial_axis(native, tmp_path, capsys):
    src = tmp_path / "s.xyz"
    write_points(src, datasets.sphere(2000, rng=0).points)
    out, axis = tmp_path / "s.ply", tmp_path / "axis.ply"
    code = main(
        [
            "reconstruct",
            str(src),
            "-o",
            str(out),
            "--method",
            "powercrust",
            "--medial-axis",
            str(axis),
        ]
    )
    assert code == 0 and "powercrust" in capsys.readouterr().out
    assert read_mesh(out).n_faces > 0 and axis.exists()
    assert main(["reconstruct", str(src), "-o", str(out), "--medial-axis", str(axis)]) == 2


def test_invalid_options():
    pts = datasets.sphere(100).points
    with pytest.raises(ValueError, match="noise_threshold must lie in"):
        crustmesh.reconstruct(pts, noise_threshold=0)
    with pytest.raises(ValueError, match="filter must be one of"):
        crustmesh.reconstruct(pts, filter="cocone")
    with pytest.raises(ValueError, match="bad_pole_policy must be one of"):
        crustmesh.reconstruct(pts, bad_pole_policy="all")
    with pytest.raises(ValueError, match="max_angle_deg must lie in"):
        crustmesh.reconstruct(pts, max_angle_deg=120)


@pytest.mark.parametrize(
    ("make", "noise", "genus"),
    [(datasets.sphere, 0.005, 0), (datasets.torus, 0.0025, 1), (datasets.knot, 0.0025, 1)],
)
def test_power_crust_leaves_out_poles_smaller_than_the_noise(native, make, noise, genus):
    # Noise of 0.25-0.5% of the diagonal (0.5-0.8 x the spacing of these 20k samples): with
    # every pole kept the power crust measured genus 4-49 and up to 3 components.
    points = make(20000, noise=noise, rng=1).points
    d = crustmesh.reconstruct(points, "powercrust").diagnostics
    assert d.is_watertight and d.n_components == 1 and d.genus == genus
    assert d.n_small_poles > 0.1 * len(points)
    assert d.noise_level > 0.4


def test_power_crust_keeps_every_pole_of_clean_samples(native):
    d = crustmesh.reconstruct(datasets.torus(5000, rng=2).points, "powercrust").diagnostics
    assert d.n_small_poles == 0 and d.noise_level < 0.02
    off = crustmesh.reconstruct(
        datasets.torus(5000, noise=0.005, rng=2).points, "powercrust", small_pole_ratio=0
    ).diagnostics
    assert off.n_small_poles == 0 and off.noise_level is None


def test_open_crust_of_noisy_samples_points_to_auto_and_the_power_crust():
    points = datasets.torus(5000, noise=0.004, rng=2).points
    noisy = crustmesh.reconstruct(points, "crust").diagnostics
    assert not noisy.is_watertight
    assert noisy.noise_level > 0.2
    assert any("powercrust" in w and "'auto'" in w for w in noisy.warnings)
    clean = crustmesh.reconstruct(datasets.torus(5000, rng=2).points, "crust").diagnostics
    assert clean.is_watertight and clean.warnings == () and clean.noise_level is None


def test_denoised_crust_of_a_noisy_torus_is_closed_with_the_true_genus(native):
    points = datasets.torus(20000, noise=0.0025, rng=1).points
    plain = crustmesh.reconstruct(points, "crust").diagnostics
    assert not plain.is_watertight and any("denoise=2" in w for w in plain.warnings)
    mesh = crustmesh.reconstruct(points, denoise=2)
    d = mesh.diagnostics
    assert d.is_watertight and d.genus == 1 and d.n_components == 1
    assert d.denoise_steps == 2 and "denoise" in d.timings
    from crustmesh.analysis import denoise_points

    # reconstruct denoises in its centred, scaled working frame (crustmesh._normalise) and
    # maps the samples back: the same steps, rounded differently (measured: up to 4.4e-16).
    np.testing.assert_allclose(mesh.vertices, denoise_points(points, iterations=2),
                               rtol=0, atol=1e-14)
    for bad in (1.5, True, -1, 101, 10**9, float("nan"), "2"):  # 10**9 steps would run for days
        with pytest.raises(ValueError, match=f"denoise must be an integer from 0 to 100; got "
                                             f"{re.escape(repr(bad))}"):
            crustmesh.reconstruct(points, denoise=bad)
