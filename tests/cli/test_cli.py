import json
import re

import numpy as np
import pytest

from crustmesh import datasets, read_mesh
from crustmesh.cli import main
from crustmesh.io import write_points


@pytest.fixture
def torus_file(tmp_path):
    path = tmp_path / "torus.xyz"
    write_points(path, datasets.torus(3000, rng=0).points)
    return path


def test_reconstruct_end_to_end(torus_file, tmp_path, capsys):
    out = tmp_path / "torus.ply"
    assert main(["reconstruct", str(torus_file), "-o", str(out)]) == 0
    summary = capsys.readouterr().out
    assert "3000 points" in summary and "triangles" in summary
    mesh = read_mesh(out)
    assert mesh.n_vertices == 3000 and mesh.n_faces > 5000


def test_json_diagnostics(torus_file, tmp_path, capsys):
    report = tmp_path / "d.json"
    code = main(
        ["-q", "reconstruct", str(torus_file), "-o", str(tmp_path / "t.obj"), "--json", str(report)]
    )
    assert code == 0
    assert capsys.readouterr().out == ""  # --quiet prints nothing
    data = json.loads(report.read_text())
    assert data["n_points"] == 3000 and data["backend"] in {"cgal", "scipy"}


def test_quiet_works_after_the_subcommand_too(torus_file, tmp_path, capsys):
    assert main(["reconstruct", str(torus_file), "-o", str(tmp_path / "t.ply"), "-q"]) == 0
    assert main(["-q", "quality", str(tmp_path / "t.ply")]) == 0
    assert capsys.readouterr().out == ""


def test_demo_writes_to_the_current_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["-q", "demo", "--points", "2000"]) == 0
    mesh = read_mesh(tmp_path / "crustmesh-demo-knot.ply")
    assert mesh.n_vertices == 2000


def test_noisy_input_gets_a_noise_line_and_a_warning(tmp_path, capsys):
    path = tmp_path / "noisy.xyz"
    write_points(path, datasets.torus(5000, noise=0.004, rng=2).points)
    crust = ["reconstruct", str(path), "-o", str(tmp_path / "crust.ply"), "--method", "crust"]
    assert main(crust) == 0
    summary = capsys.readouterr().out
    assert "noise      about" in summary
    assert "warning    the samples look noisy" in summary and "powercrust" in summary
    assert main(["reconstruct", str(path), "-o", str(tmp_path / "auto.ply")]) == 0
    summary = capsys.readouterr().out
    assert "method     crust on" in summary and "(auto: the samples look noisy" in summary
    assert "watertight yes" in summary and "warning" not in summary
    out = tmp_path / "power.ply"
    args = ["reconstruct", str(path), "-o", str(out), "--method", "powercrust"]
    assert main([*args, "--small-pole-ratio", "4"]) == 0
    summary = capsys.readouterr().out
    assert "below the noise" in summary and "watertight yes" in summary
    assert main([*args, "--small-pole-ratio", "-1"]) == 2
    assert "small_pole_ratio" in capsys.readouterr().err
    smooth = ["reconstruct", str(path), "-o", str(tmp_path / "smooth.ply"), "--denoise", "2"]
    assert main(smooth) == 0
    summary = capsys.readouterr().out
    assert "watertight yes" in summary and "denoised   2 step(s)" in summary


def test_an_open_surface_reports_its_kept_opening(tmp_path, capsys):
    rng = np.random.default_rng(2)
    points = rng.normal(size=(4000, 3))
    points /= np.linalg.norm(points, axis=1)[:, None]
    points[:, 2] = np.abs(points[:, 2])  # a hemisphere: its rim is an opening
    path = tmp_path / "bowl.xyz"
    write_points(path, points)
    assert main(["reconstruct", str(path), "-o", str(tmp_path / "bowl.ply")]) == 0
    summary = capsys.readouterr().out
    assert "openings   1 (" in summary and "kept: triangles spanning them refused" in summary
    assert main(["reconstruct", str(path), "-o", str(tmp_path / "cap.ply"), "--holes",
                 "fill"]) == 0
    assert "openings" not in capsys.readouterr().out  # covered by the cap of hull facets


def test_a_noisy_open_surface_reports_its_wide_loops_kept(tmp_path, capsys):
    """Denoised, the tube's crust has no candidate across its rims; its wide loops stay open,
    and the summary counts only the patches of its small gaps as repairs."""
    rng = np.random.default_rng(0)
    angle, height = rng.uniform(0, 2 * np.pi, 12000), rng.uniform(-1, 1, 12000)
    points = np.c_[np.cos(angle), np.sin(angle), height]
    points += rng.normal(scale=0.0025 * float(np.linalg.norm(np.ptp(points, axis=0))),
                         size=points.shape)
    path = tmp_path / "tube.xyz"
    write_points(path, points)
    assert main(["reconstruct", str(path), "-o", str(tmp_path / "tube.ply")]) == 0
    summary = capsys.readouterr().out
    assert "openings   2 (" in summary, summary
    assert "kept: wide loops with no sample across, not patched" in summary
    repaired = re.search(r"repaired   (\d+) hole\(s\) filled", summary)
    assert repaired and int(repaired.group(1)) < 20, summary  # measured 4


def test_info(capsys):
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "crustmesh" in out and "backend (auto)" in out


def test_version_is_the_installed_distribution(capsys):
    from importlib.metadata import version

    assert main(["--version"]) == 0
    assert capsys.readouterr().out == f"crustmesh {version('crustmesh')}\n"
    import crustmesh

    assert crustmesh.__version__ == version("crustmesh")
    with pytest.raises(AttributeError, match="no attribute 'version_'"):
        crustmesh.version_  # noqa: B018


def test_exit_codes(tmp_path, capsys):
    assert main([]) == 2  # no subcommand: usage error
    assert main(["reconstruct"]) == 2  # missing arguments
    capsys.readouterr()
    missing = tmp_path / "missing.xyz"
    assert main(["reconstruct", str(missing), "-o", str(tmp_path / "o.ply")]) == 2
    assert capsys.readouterr().err.endswith(f"error: {missing}: no such file\n")
    assert main(["reconstruct", str(tmp_path), "-o", str(tmp_path / "o.ply")]) == 2
    assert f"{tmp_path}: is a directory" in capsys.readouterr().err
    bad = tmp_path / "bad.xyz"
    bad.write_text("0 0 0\n1 0 0\n0 1 oops\n0 0 1\n")
    assert main(["reconstruct", str(bad), "-o", str(tmp_path / "o.ply")]) == 2
    err = capsys.readouterr().err
    assert "line 3" in err and "oops" in err
    flat = tmp_path / "flat.xyz"
    write_points(flat, np.c_[np.random.default_rng(0).random((20, 2)), np.zeros(20)])
    assert main(["reconstruct", str(flat), "-o", str(tmp_path / "o.ply")]) == 2
    assert "coplanar" in capsys.readouterr().err
    assert not (tmp_path / "o.ply").exists()  # nothing half-written


def test_internal_errors_exit_1(torus_file, tmp_path, monkeypatch, capsys):
    import crustmesh

    def broken(*args, **kwargs):
        raise RuntimeError("boom")

    monkeypatch.setattr(crustmesh, "reconstruct", broken)
    assert main(["reconstruct", str(torus_file), "-o", str(tmp_path / "o.ply")]) == 1
    assert "internal error" in capsys.readouterr().err


@pytest.mark.parametrize("error", [ValueError("bad shape"), TypeError("not a number"),
                                   IndexError("index 2000 is out of bounds")])
def test_the_programs_own_value_and_type_errors_are_internal(torus_file, tmp_path, monkeypatch,
                                                            capsys, error):
    # A ValueError raised by crustmesh's own code is a bug (exit 1), not bad input (exit 2).
    import crustmesh

    def broken(*args, **kwargs):
        raise error

    monkeypatch.setattr(crustmesh, "reconstruct", broken)
    out = tmp_path / "o.ply"
    assert main(["reconstruct", str(torus_file), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert f"internal error: {type(error).__name__}: {error}" in err
    assert "in broken" in err and "test_cli.py" in err  # the last frame
    assert "please report" in err
    assert not out.exists()


def test_option_out_of_range_is_bad_input(torus_file, tmp_path, capsys):
    # The library's own validation (`InputError`) is the user's fault: exit 2, naming the option.
    out = tmp_path / "o.ply"
    assert main(["reconstruct", str(torus_file), "-o", str(out), "--noise-threshold", "-1"]) == 2
    assert "noise_threshold must lie in (0, inf); got -1.0" in capsys.readouterr().err
    assert not out.exists()


def test_a_writer_bug_is_internal_but_a_full_disk_is_bad_output(torus_file, tmp_path,
                                                                monkeypatch, capsys):
    from crustmesh.io import _registry

    entry = _registry._FORMATS[".ply"]
    out = tmp_path / "o.ply"

    def buggy(fh, mesh, *, binary):
        fh.write(b"ply\n")
        raise KeyError("vertex")

    monkeypatch.setattr(entry, "write_mesh", buggy)
    assert main(["reconstruct", str(torus_file), "-o", str(out)]) == 1
    assert "internal error: KeyError" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["torus.xyz"]

    def full(fh, mesh, *, binary):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(entry, "write_mesh", full)
    assert main(["reconstruct", str(torus_file), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "o.ply: write failed, nothing written" in err and "No space left" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["torus.xyz"]


def test_an_empty_mesh_is_not_a_success(tmp_path, capsys):
    # Two parallel sheets 1e-3 apart enclose no volume the power crust resolves
    # (tests/methods/test_power_crust.py::test_an_empty_power_crust_says_why).
    rng = np.random.default_rng(0)
    flat = np.r_[np.c_[rng.random((300, 2)), np.zeros(300)],
                 np.c_[rng.random((300, 2)), np.full(300, 1e-3)]]
    src, out = tmp_path / "sheets.xyz", tmp_path / "o.ply"
    write_points(src, flat)
    assert main(["reconstruct", str(src), "-o", str(out), "--method", "powercrust"]) == 2
    assert "produced no faces" in capsys.readouterr().err
    assert not out.exists()


def test_info_says_what_is_missing_without_the_native_module(monkeypatch, capsys):
    import crustmesh.delaunay as delaunay
    from crustmesh.delaunay import _backends

    for module in (delaunay, _backends):
        monkeypatch.setattr(module, "native_module", lambda: None)
        monkeypatch.setattr(module, "native_missing_reason", lambda: "it was not built")
    assert main(["info"]) == 1
    captured = capsys.readouterr()
    assert "native module       MISSING: it was not built" in captured.out
    assert "backend (auto)      scipy" in captured.out
    assert "crustmesh demo" in captured.err and "libcgal-dev" in captured.err


def test_info_reports_the_native_module(native, capsys):
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "native module       built" in out
    assert f"CGAL                {native.cgal_version}" in out
    if native.parallel:
        assert "parallel insertion  off (CRUSTMESH_PARALLEL=1 turns it on)" in out
    else:
        assert "parallel insertion  not built (" in out


def test_decimate_brings_the_power_crust_to_the_sample_count(tmp_path, capsys):
    path = tmp_path / "s.xyz"
    write_points(path, datasets.sphere(3000, rng=3).points)
    out = tmp_path / "s.ply"
    args = ["reconstruct", str(path), "-o", str(out), "--method", "powercrust"]
    assert main([*args, "--decimate"]) == 0
    assert "watertight yes" in capsys.readouterr().out
    assert abs(read_mesh(out).n_vertices - 3000) <= 60
    assert main([*args, "--decimate", "1500"]) == 0
    assert abs(read_mesh(out).n_vertices - 1500) <= 30
    assert main(["reconstruct", str(path), "-o", str(out), "--method", "crust", "--decimate"]) == 2
    assert "decimate applies to method='powercrust' only" in capsys.readouterr().err


def test_creases_option_and_summary(tmp_path, capsys):
    from crustmesh.datasets import box_union
    from crustmesh.io import write_points
    from crustmesh.quality import sample_surface

    vertices, faces = box_union([[(0, 0, 0), (1, 1, 1)]])
    points, _ = sample_surface(vertices, faces, 3000, rng=np.random.default_rng(3))
    cube = tmp_path / "cube.xyz"
    write_points(cube, points)
    out = tmp_path / "cube.ply"
    assert main(["reconstruct", str(cube), "-o", str(out)]) == 0
    summary = capsys.readouterr().out
    assert "look clean and creased" in summary and "edge(s) flipped onto sharp creases" in summary
    assert main(["reconstruct", str(cube), "-o", str(out), "--creases", "off"]) == 0
    summary = capsys.readouterr().out
    assert "creases=False as asked" in summary and "flipped onto" not in summary
    raw = tmp_path / "raw.ply"
    assert main(["reconstruct", str(cube), "-o", str(raw), "--raw", "--creases", "on"]) == 2
    assert "--creases on needs" in capsys.readouterr().err and not raw.exists()
