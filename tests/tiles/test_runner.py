"""Tiled runs against whole runs on the built-in shapes, on local Dask clusters."""

import logging

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets
from crustmesh.errors import InputError, MemoryLimitError, TileError

distributed = pytest.importorskip("distributed")

N = 6_000  # small tiles: their certificates take in much of the cloud (see the 100k test)


@pytest.fixture(scope="module")
def cluster_client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as cluster, \
            distributed.Client(cluster) as client:
        yield client


@pytest.fixture(scope="module")
def samples():
    return {"torus": datasets.torus(N, rng=5), "knot": datasets.knot(N, rng=5)}


@pytest.fixture(scope="module")
def whole(samples):
    return {name: crustmesh.reconstruct(s.points, "cocone") for name, s in samples.items()}


def _face_set(faces):
    return {tuple(f) for f in np.sort(faces, axis=1).tolist()}


def _check_against_whole(mesh, reference, sample, n_tiles):
    d = mesh.diagnostics
    assert d.tiling["n_tiles"] == n_tiles
    assert d.is_watertight and d.is_manifold and d.n_components == 1
    assert d.genus == sample.shape.genus
    # Tiles count the tetrahedra with their lowest vertex in their core as they see them: the
    # big ones reaching past a halo (across a tube, the torus's hole) differ.
    assert d.n_tetrahedra == pytest.approx(reference.diagnostics.n_tetrahedra, rel=0.25)
    assert abs(d.n_candidates - reference.diagnostics.n_candidates) <= (
        1e-3 * reference.diagnostics.n_candidates)
    mine, theirs = _face_set(mesh.faces), _face_set(reference.faces)
    assert len(mine) == len(mesh.faces)  # no face twice
    assert len(mine & theirs) >= 0.999 * len(theirs)
    assert np.array_equal(mesh.vertices, sample.points)
    # Pole lines: the whole run's where a tile knows the cell or the hull (up to rounding:
    # circumcentres of tetrahedra whose vertices come in another order); elsewhere a tile's
    # farthest Voronoi vertex of a cell it cuts short (test_certify checks the bound).
    assert np.array_equal(mesh.vertex_data["on_hull"], reference.vertex_data["on_hull"])
    cos = np.abs(np.einsum("ij,ij->i", mesh.vertex_data["pole_vector"],
                           reference.vertex_data["pole_vector"]))
    assert np.mean(cos > 1 - 1e-9) >= 0.4


@pytest.mark.slow
@pytest.mark.parametrize("shape", ["torus", "knot"])
@pytest.mark.parametrize("n_tiles", [8, 27])
def test_tiles_on_worker_processes_give_the_whole_runs_faces(cluster_client, samples, whole,
                                                             shape, n_tiles):
    mesh = crustmesh.reconstruct(samples[shape].points, "cocone", tiles=n_tiles,
                                 scheduler=cluster_client)
    _check_against_whole(mesh, whole[shape], samples[shape], n_tiles)


@pytest.mark.slow
def test_tiles_of_a_100k_torus_stay_near_their_share(cluster_client):
    sample = datasets.torus(100_000, rng=3)
    reference = crustmesh.reconstruct(sample.points, "cocone")
    mesh = crustmesh.reconstruct(sample.points, "cocone", tiles=8, scheduler=cluster_client)
    _check_against_whole(mesh, reference, sample, 8)
    tiling = mesh.diagnostics.tiling
    assert tiling["largest_tile"] <= 2 * 100_000 / 8  # core and halo: not the whole cloud
    assert tiling["points_triangulated"] <= 1.6 * 100_000


def test_threads_scheduler_and_auto(samples, whole):
    mesh = crustmesh.reconstruct(samples["knot"].points, "cocone", tiles=8, scheduler="threads")
    _check_against_whole(mesh, whole["knot"], samples["knot"], 8)
    # 'auto' on a small cloud: one tile (tiles below 50,000 points cost more than they save).
    mesh = crustmesh.reconstruct(samples["torus"].points, "cocone", tiles="auto",
                                 scheduler="threads")
    _check_against_whole(mesh, whole["torus"], samples["torus"], 1)


def test_duplicates_are_merged_as_in_one_piece(samples):
    points = samples["knot"].points
    rng = np.random.default_rng(1)
    copies = points[rng.choice(len(points), 300, replace=False)]
    cloud = np.concatenate([points, copies])[rng.permutation(len(points) + len(copies))]
    reference = crustmesh.reconstruct(cloud, "cocone")
    mesh = crustmesh.reconstruct(cloud, "cocone", tiles=6, scheduler="threads")
    assert mesh.diagnostics.n_duplicates == reference.diagnostics.n_duplicates == 300
    mine, theirs = _face_set(mesh.faces), _face_set(reference.faces)
    assert len(mine & theirs) >= 0.999 * len(theirs)
    assert mesh.diagnostics.is_watertight


def test_a_failing_tile_is_retried_and_reported(monkeypatch, caplog, samples, whole, tmp_path):
    import uuid

    from crustmesh.tiles import _runner

    real = _runner.run_tile

    def flaky(spec, log=tmp_path):  # the function travels by value: it keeps count in files
        (log / f"call-{spec.number}-{uuid.uuid4().hex}").touch()
        if spec.number == 3 and not (log / "failed").exists():
            (log / "failed").touch()
            raise OSError("disk hiccup")
        return real(spec)

    monkeypatch.setattr(_runner, "run_tile", flaky)
    with caplog.at_level(logging.WARNING, logger="crustmesh.tiles"):
        mesh = crustmesh.reconstruct(samples["knot"].points, "cocone", tiles=8,
                                     scheduler="threads")
    calls = [int(p.name.split("-")[1]) for p in tmp_path.glob("call-*")]
    assert calls.count(3) == 2 and all(calls.count(t) == 1 for t in range(8) if t != 3)
    assert any("tile 3 of 8 (core box [" in r.getMessage() and "disk hiccup" in r.getMessage()
               and "retrying (1 of 2)" in r.getMessage() for r in caplog.records)
    _check_against_whole(mesh, whole["knot"], samples["knot"], 8)


def test_a_tile_failing_every_try_stops_the_run(monkeypatch, samples):
    from crustmesh.tiles import _runner

    def broken(spec):
        raise OSError("disk gone")

    monkeypatch.setattr(_runner, "run_tile", broken)
    with pytest.raises(TileError, match=r"tile \d of 4 \(core box \[.*\] to \[.*\] in working "
                                        r"coordinates\) failed 3 times; last: OSError: disk gone"):
        crustmesh.reconstruct(samples["knot"].points, "cocone", tiles=4, scheduler="threads")


def test_a_tile_too_big_for_a_worker_is_refused_not_retried(samples, tmp_path):
    from crustmesh._normalise import Frame
    from crustmesh.tiles import run_tile, split_points
    from crustmesh.tiles._runner import _write_tiles

    work = Frame.of(samples["knot"].points).forward(samples["knot"].points)
    specs = _write_tiles(work, split_points(work, 4), tmp_path, "auto", memory=10**8)
    with pytest.raises(MemoryLimitError, match=r"tile 0 needs [\d,]+ points \(core and halo, "
                                               r"round 1\) to certify its core"):
        run_tile(specs[0])
    assert not list(tmp_path.glob("tile-*"))  # nothing half-written


def test_invalid_input(samples):
    points = samples["knot"].points
    with pytest.raises(InputError, match="tiles support method 'cocone' only; got "
                                         "method='crust'"):
        crustmesh.reconstruct(points, "crust", tiles=8)
    with pytest.raises(InputError, match="tiles support method 'cocone' only; got "
                                         "method='powercrust'"):
        crustmesh.reconstruct(points, "powercrust", tiles=8)
    with pytest.raises(InputError, match="scheduler needs tiles; got scheduler='threads'"):
        crustmesh.reconstruct(points, "cocone", scheduler="threads")
    for bad in (0, -1, 2.5, "many", True):
        with pytest.raises(InputError, match="tiles must be an integer >= 1 or 'auto'"):
            crustmesh.reconstruct(points, "cocone", tiles=bad)
    with pytest.raises(InputError, match="scheduler must be one of 'threads', 'processes', a "
                                         "scheduler address"):
        crustmesh.reconstruct(points, "cocone", tiles=2, scheduler="gpu")
    with pytest.raises(InputError, match="denoise is not available with tiles"):
        crustmesh.reconstruct(points, "cocone", tiles=2, denoise=1)
