"""PCD point clouds: ascii, binary, binary_compressed."""

from __future__ import annotations

import numpy as np
import pytest

from crustmesh.errors import ReadError
from crustmesh.io import read_points


def header(fields, sizes, types, counts, n, data, width=None, height=1):
    width = n if width is None else width
    return (
        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
        f"FIELDS {' '.join(fields)}\nSIZE {' '.join(map(str, sizes))}\n"
        f"TYPE {' '.join(types)}\nCOUNT {' '.join(map(str, counts))}\n"
        f"WIDTH {width}\nHEIGHT {height}\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {data}\n"
    ).encode()


# Fields in an unusual order with assorted sizes, types and counts around x, y, z.
FIELDS = ["normal_x", "z", "rgba", "x", "histogram", "y", "label"]
SIZES = [4, 8, 4, 4, 2, 4, 1]
TYPES = ["F", "F", "U", "F", "I", "F", "U"]
COUNTS = [1, 1, 1, 1, 3, 1, 1]
DTYPE = np.dtype([("normal_x", "<f4"), ("z", "<f8"), ("rgba", "<u4"), ("x", "<f4"),
                  ("histogram", "<i2", (3,)), ("y", "<f4"), ("label", "u1")])


def make_records(rng, n, n_nan=0):
    rec = np.zeros(n, DTYPE)
    rec["x"], rec["y"] = rng.normal(size=n), rng.normal(size=n)
    rec["z"] = rng.normal(size=n)
    rec["rgba"] = rng.integers(0, 2**32, n, dtype=np.uint64)
    rec["histogram"] = rng.integers(-100, 100, (n, 3))
    rec["label"] = 7
    nan_rows = rng.choice(n, n_nan, replace=False)
    rec["x"][nan_rows] = np.nan
    expected = np.column_stack([rec["x"], rec["y"], rec["z"]]).astype(np.float64)
    return rec, expected[np.isfinite(expected).all(axis=1)]


def soa_bytes(rec):
    return b"".join(np.ascontiguousarray(rec[name]).tobytes() for name in DTYPE.names)


def test_binary(tmp_path, rng):
    rec, expected = make_records(rng, 500, n_nan=37)
    path = tmp_path / "b.pcd"
    path.write_bytes(header(FIELDS, SIZES, TYPES, COUNTS, 500, "binary") + rec.tobytes())
    cloud = read_points(path)
    np.testing.assert_array_equal(cloud.points, expected)
    assert (cloud.n_dropped, cloud.n_rows, cloud.format) == (37, 500, "pcd")


def test_binary_compressed(tmp_path, rng, lzf):
    rec, expected = make_records(rng, 640 * 4, n_nan=300)
    plain = soa_bytes(rec)
    packed = lzf(plain)
    sizes = np.array([len(packed), len(plain)], "<u4").tobytes()
    hdr = header(FIELDS, SIZES, TYPES, COUNTS, 640 * 4, "binary_compressed", width=640, height=4)
    path = tmp_path / "c.pcd"
    path.write_bytes(hdr + sizes + packed + b"\x00" * 5)  # trailing padding is tolerated
    cloud = read_points(path)
    np.testing.assert_array_equal(cloud.points, expected)
    assert cloud.n_dropped == 300 and cloud.n_rows == 2560


def test_ascii_with_nan_and_multi_count_fields(tmp_path, rng):
    rec, expected = make_records(rng, 50, n_nan=4)
    rows = []
    for r in rec:
        values = [r["normal_x"], r["z"], r["rgba"], r["x"], *r["histogram"], r["y"], r["label"]]
        rows.append(" ".join(repr(float(v)) if isinstance(v, np.floating) else str(v)
                             for v in values))
    path = tmp_path / "a.pcd"
    path.write_bytes(header(FIELDS, SIZES, TYPES, COUNTS, 50, "ascii")
                     + ("\n".join(rows) + "\n").encode())
    cloud = read_points(path)
    np.testing.assert_array_equal(cloud.points, expected)
    assert cloud.n_dropped == 4


def test_unusual_other_fields_are_skipped_by_size(tmp_path, rng):
    # A half-float and a 16-byte opaque field: not decodable, but only their size matters.
    dtype = np.dtype([("h", "<f2"), ("x", "<f4"), ("blob", "V16"), ("y", "<f4"), ("z", "<f4")])
    rec = np.zeros(20, dtype)
    for axis in "xyz":
        rec[axis] = rng.normal(size=20)
    hdr = header(["h", "x", "blob", "y", "z"], [2, 4, 16, 4, 4], ["F", "F", "X", "F", "F"],
                 [1, 1, 1, 1, 1], 20, "binary")
    path = tmp_path / "odd.pcd"
    path.write_bytes(hdr + rec.tobytes())
    expected = np.column_stack([rec["x"], rec["y"], rec["z"]]).astype(np.float64)
    np.testing.assert_array_equal(read_points(path).points, expected)


def test_old_header_without_count_and_with_width_only(tmp_path):
    text = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nDATA ascii\n1 2 3\n4 5 6\n"
    path = tmp_path / "old.pcd"
    path.write_text(text)
    np.testing.assert_array_equal(read_points(path).points, [[1, 2, 3], [4, 5, 6]])


def test_truncated_binary(tmp_path, rng):
    rec, _ = make_records(rng, 100)
    path = tmp_path / "t.pcd"
    path.write_bytes(header(FIELDS, SIZES, TYPES, COUNTS, 100, "binary") + rec.tobytes()[:-10])
    size = DTYPE.itemsize
    with pytest.raises(
        ReadError,
        match=rf"t\.pcd: truncated PCD: DATA binary declares 100 points of {size} bytes "
        rf"\({100 * size} bytes\) but only {100 * size - 10} bytes follow",
    ):
        read_points(path)


def test_truncated_compressed(tmp_path, rng, lzf):
    rec, _ = make_records(rng, 100)
    plain = soa_bytes(rec)
    packed = lzf(plain)
    sizes = np.array([len(packed), len(plain)], "<u4").tobytes()
    path = tmp_path / "tc.pcd"
    hdr = header(FIELDS, SIZES, TYPES, COUNTS, 100, "binary_compressed")
    path.write_bytes(hdr + sizes + packed[: len(packed) // 2])
    with pytest.raises(ReadError, match=rf"declares {len(packed)} compressed bytes but only"):
        read_points(path)
    path.write_bytes(hdr + sizes[:4])
    with pytest.raises(ReadError, match="needs an 8-byte size header"):
        read_points(path)


def test_corrupt_compressed(tmp_path, rng, lzf):
    rec, _ = make_records(rng, 100)
    plain = soa_bytes(rec)
    hdr = header(FIELDS, SIZES, TYPES, COUNTS, 100, "binary_compressed")
    packed = lzf(plain)
    wrong = np.array([len(packed), len(plain) - 4], "<u4").tobytes()
    path = tmp_path / "x.pcd"
    path.write_bytes(hdr + wrong + packed)
    with pytest.raises(ReadError, match=r"decodes to \d+ bytes but 100 points of"):
        read_points(path)
    garbage = bytes([0xFF, 0xFF]) + packed
    sizes = np.array([len(garbage), len(plain)], "<u4").tobytes()
    path.write_bytes(hdr + sizes + garbage)
    with pytest.raises(ReadError, match="corrupt PCD binary_compressed data"):
        read_points(path)


def test_truncated_ascii(tmp_path):
    text = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n"
    path = tmp_path / "ta.pcd"
    path.write_text(text)
    with pytest.raises(ReadError, match="DATA ascii declares 3 points but only 2 rows"):
        read_points(path)


def test_ascii_non_numeric(tmp_path):
    text = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 2\nDATA ascii\n1 2 3\n4 five 6\n"
    path = tmp_path / "nn.pcd"
    path.write_text(text)
    with pytest.raises(ReadError, match=r"line 7, field 'y': 'five' is not a number"):
        read_points(path)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "empty file"),
        ("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\n", "no DATA line"),
        ("SIZE 4 4 4\nPOINTS 1\nDATA ascii\n", "no FIELDS line"),
        ("FIELDS x y\nSIZE 4 4\nTYPE F F\nPOINTS 1\nDATA ascii\n1 2\n", "no 'z' field"),
        ("FIELDS x y z\nSIZE 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n", "SIZE lists 2 values"),
        ("FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nPOINTS 1\nDATA ascii\n",
         r"field 'z': unsupported TYPE 'F' SIZE '2'"),
        ("FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nPOINTS 1\nDATA ascii\n", "unsupported TYPE 'Q'"),
        ("FIELDS x y z w\nSIZE 4 4 4 0\nTYPE F F F F\nPOINTS 1\nDATA ascii\n", "must be >= 1"),
        ("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 2 1\nPOINTS 1\nDATA ascii\n",
         "field 'y' has COUNT 2"),
        ("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nDATA ascii\n", "needs an integer POINTS"),
        ("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA zip\n",
         "unsupported PCD DATA 'zip'"),
        ("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 2\nDATA ascii\nnan 1 1\n1 inf 1\n",
         r"no finite points \(2 declared, 2 NaN/inf dropped\)"),
    ],
)
def test_malformed(tmp_path, text, message):
    path = tmp_path / "bad.pcd"
    path.write_text(text)
    with pytest.raises(ReadError, match=message):
        read_points(path)


@pytest.mark.parametrize("data", ["binary", "ascii", "binary_compressed"])
def test_a_field_larger_than_the_file_is_refused(tmp_path, data):
    # Found by tests/io/test_fuzz.py: COUNT 10^12 made NumPy's dtype constructor fail.
    path = tmp_path / "huge.pcd"
    head = header(["x", "y", "z", "rgb"], [4] * 4, ["F", "F", "F", "U"], [1, 1, 1, 10**12], 6,
                  data)
    path.write_bytes(head + b"\0" * 96)
    with pytest.raises(ReadError, match=r"field 'rgb': SIZE 4 x COUNT 1000000000000 bytes per "
                                        r"point is more than the whole file"):
        read_points(path)
