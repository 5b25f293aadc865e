"""The memory guard refuses work that would not fit, before starting it."""

from __future__ import annotations

from pathlib import Path

import pytest

import crustmesh
from crustmesh import _memory, datasets
from crustmesh.cli import main
from crustmesh.errors import MemoryLimitError
from crustmesh.io import write_points


@pytest.fixture
def little_memory(monkeypatch):
    """Pretend that 100 MB are available (the guard reads `available_memory`)."""
    monkeypatch.delenv(_memory.ENV_SWITCH, raising=False)
    monkeypatch.setattr(_memory, "available_memory", lambda: (100_000_000, "a test"))


def test_reconstruct_refuses_before_the_work(little_memory, monkeypatch):
    from crustmesh.methods import _api

    def no_work(*args, **kwargs):
        raise AssertionError("the triangulation started")

    monkeypatch.setattr(_api, "delaunay_tetrahedra", no_work)
    n = 100_000  # needs 1.25 * (120 MB + 1600 * n) = 350 MB or more (the power crust), > 100 MB
    points = datasets.sphere(n, rng=0).points
    with pytest.raises(MemoryLimitError, match=r"100,000 points with method='crust' needs about "
                                               r".* GB .* only 0\.1 GB is available \(a test\)\. "
                                               r"Reduce the input \(e\.g\. subsample it\) or "
                                               r"free memory; or use method 'cocone' with tiles "
                                               r"\(--method cocone --tiles auto"):
        crustmesh.reconstruct(points, "crust")
    with pytest.raises(MemoryLimitError, match="method='powercrust'"):
        crustmesh.reconstruct(points, "powercrust")
    with pytest.raises(MemoryLimitError, match=r"method='cocone' .* Reconstruct it in tiles "
                                               r"\(--tiles auto"):
        crustmesh.reconstruct(points, "cocone")


def test_small_inputs_and_the_switch_pass(little_memory, monkeypatch):
    # 2,000 points need about 1.25 * (250 MB + 3600 * 2000) = 321 MB with the crust.
    monkeypatch.setattr(_memory, "available_memory", lambda: (400_000_000, "a test"))
    mesh = crustmesh.reconstruct(datasets.sphere(2000, rng=0).points)
    assert mesh.diagnostics.is_watertight
    monkeypatch.setattr(_memory, "available_memory", lambda: (1, "a test"))
    with pytest.raises(MemoryLimitError):
        crustmesh.reconstruct(datasets.sphere(2000, rng=0).points)
    monkeypatch.setenv(_memory.ENV_SWITCH, "0")
    assert crustmesh.reconstruct(datasets.sphere(2000, rng=0).points).n_faces == 2 * 2000 - 4


def test_the_cli_refuses_with_the_message_and_writes_nothing(little_memory, tmp_path, capsys):
    src, out = tmp_path / "big.npy", tmp_path / "big.ply"
    write_points(src, datasets.sphere(100_000, rng=0).points)
    assert main(["reconstruct", str(src), "-o", str(out)]) == 1
    err = capsys.readouterr().err
    assert "error: reconstructing 100,000 points" in err and "--tiles" in err
    assert "internal error" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.npy"]


def test_the_estimate_covers_the_measured_peaks():
    # docs/memory.md: excess peak (GB) measured at 50k / 100k / 200k points, knot and torus.
    measured = {"crust": {50_000: 0.410, 100_000: 0.573, 200_000: 0.932},
                "powercrust": {50_000: 0.154, 100_000: 0.200, 200_000: 0.353}}
    for method, peaks in measured.items():
        for n, peak_gb in peaks.items():
            estimate = _memory.estimate_peak(n, method)
            assert peak_gb * 1e9 <= estimate / _memory.SAFETY <= 1.5 * peak_gb * 1e9


def _fake_files(monkeypatch, files):
    monkeypatch.setattr(_memory, "_read", lambda path: files.get(str(path)))


MEMINFO = "MemTotal:       16000000 kB\nMemAvailable:    8000000 kB\nBuffers: 1 kB\n"


def test_available_memory_reads_meminfo_without_a_cgroup_limit(monkeypatch):
    _fake_files(monkeypatch, {
        "/proc/meminfo": MEMINFO,
        # cgroup v1 without a limit reports about 2**63
        "/sys/fs/cgroup/memory/memory.limit_in_bytes": "9223372036854771712\n",
        "/sys/fs/cgroup/memory/memory.usage_in_bytes": "1000\n",
    })
    assert _memory.available_memory() == (8_000_000 * 1024, "MemAvailable in /proc/meminfo")


@pytest.mark.parametrize("limit_file, usage_file", [
    ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory.current"),
    ("/sys/fs/cgroup/memory/memory.limit_in_bytes", "/sys/fs/cgroup/memory/memory.usage_in_bytes"),
])
def test_a_cgroup_limit_below_meminfo_wins(monkeypatch, limit_file, usage_file):
    _fake_files(monkeypatch, {"/proc/meminfo": MEMINFO, limit_file: "2000000000\n",
                              usage_file: "500000000\n"})
    room, source = _memory.available_memory()
    assert room == 1_500_000_000 and str(Path(limit_file)) in source


def test_cgroup_v2_max_means_no_limit(monkeypatch):
    _fake_files(monkeypatch, {"/proc/meminfo": MEMINFO, "/sys/fs/cgroup/memory.max": "max\n",
                              "/sys/fs/cgroup/memory.current": "5\n"})
    assert _memory.available_memory()[0] == 8_000_000 * 1024


def test_nothing_readable_skips_the_check(monkeypatch):
    _fake_files(monkeypatch, {})
    assert _memory.available_memory()[0] is None
    _memory.check_memory(10**12, "crust")  # no figure to compare with: no refusal
