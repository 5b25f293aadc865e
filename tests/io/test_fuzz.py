"""Property-based tests: every reader on mutated files, every writer in round trips.

The mutated files start from small valid files that crustmesh's own writers made (or, for
formats it only reads, that the reference libraries made): bit flips, truncation, deleted and
duplicated lines, header counts replaced by huge or negative numbers, NaN/inf, other encodings
and random bytes. A reader must either return finite (N, 3) points or raise a ReadError whose
message names the file; never MemoryError, OverflowError, KeyError or another exception.
"""

from __future__ import annotations

import atexit
import re
import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest

from crustmesh import Mesh
from crustmesh.errors import ReadError
from crustmesh.io import PointCloud, read_mesh, read_points, write_mesh, write_points

hypothesis = pytest.importorskip("hypothesis")
st = pytest.importorskip("hypothesis.strategies")
from hypothesis import HealthCheck, given, settings  # noqa: E402

# derandomize: every run tries the same cases, so a CI failure reproduces.
FUZZ = settings(max_examples=110, deadline=None, database=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow])
ROUND_TRIPS = settings(max_examples=60, deadline=None, database=None, derandomize=True,
                       suppress_health_check=[HealthCheck.too_slow])

FOLDER = Path(tempfile.mkdtemp(prefix="crustmesh-fuzz-"))
atexit.register(shutil.rmtree, FOLDER, ignore_errors=True)


def _seed_mesh() -> Mesh:
    vertices = np.array([[0.1, 0.2, 0.3], [1.0, -2.5, 0.0], [-1.0, 7.0, 2.5], [3.0, 2.0, -1.0],
                         [0.5, 0.5, 0.5]])
    faces = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    colors = np.arange(15, dtype=np.uint8).reshape(5, 3) * 17
    return Mesh(vertices, faces, vertex_data={"color": colors, "weight": np.arange(5.0)})


def _pcd(data: str) -> bytes:
    rec = np.zeros(6, [("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rgb", "<u4")])
    rec["x"], rec["y"], rec["z"] = np.arange(6), np.arange(6) * 2, -np.arange(6)
    rec["rgb"] = np.arange(6) * 1000
    header = ("VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
              f"WIDTH 6\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\nDATA {data}\n").encode()
    if data == "ascii":
        return header + "".join(f"{r[0]} {r[1]} {r[2]} {r[3]}\n" for r in rec.tolist()).encode()
    if data == "binary":
        return header + rec.tobytes()
    import lzf

    plain = b"".join(np.ascontiguousarray(rec[n]).tobytes() for n in rec.dtype.names)
    packed = lzf.compress(plain, 2 * len(plain) + 16)
    return header + np.array([len(packed), len(plain)], "<u4").tobytes() + packed


def _seeds() -> dict[str, bytes]:
    """Small valid files, by name."""
    import scipy.io

    mesh = _seed_mesh()
    points = mesh.vertices
    seeds = {}
    for name, binary in [("mesh.ply", True), ("ascii.ply", False), ("mesh.obj", False),
                         ("mesh.off", False), ("mesh.stl", True), ("ascii.stl", False)]:
        write_mesh(FOLDER / name, mesh, binary=binary)
        seeds[name] = (FOLDER / name).read_bytes()
    for name in ("points.xyz", "points.pts", "points.npy", "points.ply"):
        write_points(FOLDER / name, points, point_data={"color": mesh.vertex_data["color"]}
                     if name.endswith(".ply") else None)
        seeds[name] = (FOLDER / name).read_bytes()
    seeds["points.csv"] = b"x,y,z\n" + b"".join(b"%r,%r,%r\n" % tuple(p) for p in points.tolist())
    seeds["points.txt"] = seeds["points.xyz"]
    for data in ("ascii", "binary", "binary_compressed"):
        seeds[f"{data}.pcd"] = _pcd(data)
    scipy.io.savemat(FOLDER / "points.mat", {"p": points})
    seeds["points.mat"] = (FOLDER / "points.mat").read_bytes()
    np.savez(FOLDER / "points.npz", p=points)
    seeds["points.npz"] = (FOLDER / "points.npz").read_bytes()
    try:
        import laspy
    except ImportError:
        pass
    else:
        las = laspy.LasData(laspy.LasHeader(point_format=3, version="1.2"))
        las.x, las.y, las.z = points.T
        las.write(str(FOLDER / "points.las"))
        seeds["points.las"] = (FOLDER / "points.las").read_bytes()
    for name, content in seeds.items():
        (FOLDER / name).write_bytes(content)
    return seeds


SEEDS = _seeds()
HUGE = [b"1000000000000", b"-7", b"4294967295", b"99999999999999999999", b"0"]
TOKENS = [b"nan", b"inf", b"-inf", b"1e400", b"", b"x", b"\xff\xfe", b"0x10", b"1,5", b"\x00"]


@st.composite
def mutated(draw, seed: bytes) -> bytes:
    """`seed` after one to three random mutations."""
    data = seed
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["flip", "truncate", "delete", "duplicate", "count", "token",
                                     "encoding", "random"]))
        if kind == "flip" and data:
            at = draw(st.integers(0, len(data) - 1))
            data = data[:at] + bytes([data[at] ^ (1 << draw(st.integers(0, 7)))]) + data[at + 1:]
        elif kind == "truncate":
            data = data[: draw(st.integers(0, len(data)))]
        elif kind in ("delete", "duplicate"):
            lines = data.split(b"\n")
            at = draw(st.integers(0, len(lines) - 1))
            lines[at:at + 1] = [] if kind == "delete" else [lines[at]] * 2
            data = b"\n".join(lines)
        elif kind == "count":  # a header number replaced, as a lying count
            numbers = list(re.finditer(rb"\d+", data[:400]))
            if numbers:
                m = numbers[draw(st.integers(0, len(numbers) - 1))]
                data = data[: m.start()] + draw(st.sampled_from(HUGE)) + data[m.end():]
        elif kind == "token":
            words = list(re.finditer(rb"[^\s,]+", data))
            if words:
                m = words[draw(st.integers(0, len(words) - 1))]
                data = data[: m.start()] + draw(st.sampled_from(TOKENS)) + data[m.end():]
        elif kind == "encoding":
            text = data.decode("latin-1")
            data = text.encode(draw(st.sampled_from(["utf-16", "utf-32", "utf-8-sig", "cp500"])))
        else:
            data = draw(st.binary(max_size=300))
    return data


def check_read(path: Path, data: bytes, fuzz_cases: list) -> None:
    fuzz_cases[0] += 1
    path.write_bytes(data)
    for read in (read_points, read_mesh):
        try:
            result = read(path)
        except ReadError as exc:
            assert str(path) in str(exc), f"{type(exc).__name__} without the file name: {exc}"
            continue
        except ValueError as exc:
            if read is read_mesh and "read_mesh does not support" in str(exc):
                continue
            raise
        points = result.points if isinstance(result, PointCloud) else result.vertices
        assert points.ndim == 2 and points.shape[1] == 3 and len(points) >= 1
        assert np.isfinite(points).all()


@pytest.mark.parametrize("name", sorted(SEEDS))
def test_seed_files_are_valid(name):
    assert read_points(FOLDER / name).n_points >= 4  # STL keeps only the vertices faces use


@pytest.fixture(scope="module")
def memory_bound():
    """Cap the address space 2 GiB above today's while fuzzing: a reader that allocates what a
    lying header claims gets a MemoryError (a test failure) instead of eating the machine."""
    resource = pytest.importorskip("resource")
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    with open("/proc/self/statm") as fh:
        in_use = int(fh.read().split()[0]) * resource.getpagesize()
    cap = in_use + 2 * 2**30
    if hard != resource.RLIM_INFINITY:
        cap = min(cap, hard)
    resource.setrlimit(resource.RLIMIT_AS, (cap, hard))
    yield
    resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


@pytest.mark.parametrize("name", sorted(SEEDS))
@FUZZ
@given(data=st.data())
def test_mutated_files_raise_read_errors_naming_the_file(name, data, fuzz_cases, memory_bound):
    content = data.draw(mutated(SEEDS[name]))
    check_read(FOLDER / f"fuzz-{name}", content, fuzz_cases)


finite = st.floats(-1e12, 1e12, allow_nan=False, width=64)


@st.composite
def meshes(draw) -> Mesh:
    n = draw(st.integers(3, 30))
    vertices = np.array(draw(st.lists(st.tuples(finite, finite, finite), min_size=n,
                                      max_size=n)))
    faces = np.array(draw(st.lists(st.tuples(*[st.integers(0, n - 1)] * 3), max_size=40)),
                     dtype=np.int64).reshape(-1, 3)
    colors = np.array(draw(st.lists(st.tuples(*[st.integers(0, 255)] * 3), min_size=n,
                                    max_size=n)), dtype=np.uint8)
    return Mesh(vertices, faces, vertex_data={"color": colors,
                                              "value": vertices[:, 0].astype(np.float32)})


@ROUND_TRIPS
@given(mesh=meshes(), suffix=st.sampled_from([".ply", ".obj", ".off", ".stl"]),
       binary=st.booleans())
def test_mesh_round_trips(mesh, suffix, binary, fuzz_cases):
    fuzz_cases[0] += 1
    hypothesis.assume(suffix != ".stl" or len(mesh.faces))  # STL stores faces only
    path = FOLDER / f"round{suffix}"
    write_mesh(path, mesh, binary=binary)
    back = read_mesh(path)
    if suffix == ".stl":  # a triangle soup, float32 when binary; unused vertices are not stored
        vertices = mesh.vertices.astype(np.float32) if binary else mesh.vertices
        np.testing.assert_array_equal(back.vertices[back.faces], vertices[mesh.faces])
        return
    np.testing.assert_array_equal(back.vertices, mesh.vertices)
    np.testing.assert_array_equal(back.faces, mesh.faces)
    if suffix == ".ply":
        for key, values in mesh.vertex_data.items():
            np.testing.assert_array_equal(back.vertex_data[key], values)
            assert back.vertex_data[key].dtype == values.dtype


@ROUND_TRIPS
@given(mesh=meshes(), suffix=st.sampled_from([".ply", ".xyz", ".pts", ".npy"]),
       binary=st.booleans())
def test_points_round_trips(mesh, suffix, binary, fuzz_cases):
    fuzz_cases[0] += 1
    path = FOLDER / f"round{suffix}"
    data = mesh.vertex_data if suffix == ".ply" else None
    write_points(path, mesh.vertices, binary=binary, point_data=data)
    cloud = read_points(path)
    np.testing.assert_array_equal(cloud.points, mesh.vertices)
    if data:
        np.testing.assert_array_equal(cloud.point_data["color"], data["color"])


def _lying(name: str) -> bytes:
    """The seed `name` with its row count replaced by 10**12 (or the largest its field holds)."""
    data = SEEDS[name]
    huge = b"1000000000000"
    if name.endswith(".npy"):  # keep the header's length: take the extra digits off its padding
        return data.replace(b"(5, 3), }", b"(" + huge + b", 3), }").replace(b" " * 12 + b"\n",
                                                                             b"\n", 1)
    if name.endswith(".stl"):
        return data[:80] + b"\xff\xff\xff\xff" + data[84:]
    if name.endswith(".off"):
        return data.replace(b"\n5 4 0\n", b"\n" + huge + b" 4 0\n", 1)
    if name.endswith(".ply"):
        return data.replace(b"element vertex 5", b"element vertex " + huge, 1)
    return data.replace(b"POINTS 6", b"POINTS " + huge).replace(b"WIDTH 6", b"WIDTH " + huge)


@pytest.mark.parametrize("name", ["points.npy", "mesh.off", "mesh.ply", "ascii.ply",
                                  "points.ply", "mesh.stl", "ascii.pcd", "binary.pcd",
                                  "binary_compressed.pcd"])
def test_a_header_claiming_10_to_the_12_rows_allocates_nothing(name, memory_bound):
    path = FOLDER / f"lying-{name}"
    data = _lying(name)
    assert data != SEEDS[name]
    path.write_bytes(data)
    with pytest.raises(ReadError, match=re.escape(str(path))):
        read_points(path)
