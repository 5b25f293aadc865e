"""Delimited text points: .pts (Power Crust), .xyz, .txt, .csv."""

from __future__ import annotations

import numpy as np
import pytest

from crustmesh.errors import ReadError
from crustmesh.io import read_points, write_points


def write(tmp_path, name, text, mode="w"):
    path = tmp_path / name
    if mode == "wb":
        path.write_bytes(text)
    else:
        path.write_text(text)
    return path


def test_pts_comments_blank_lines_and_leading_spaces(tmp_path):
    path = write(tmp_path, "a.pts", "% power crust\n 0 0 0 \n\n# note\n-1.5 2e-3 +4\n\t7 8 9\n")
    cloud = read_points(path)
    np.testing.assert_array_equal(cloud.points, [[0, 0, 0], [-1.5, 0.002, 4], [7, 8, 9]])
    assert cloud.format == "pts" and cloud.n_rows == 3 and cloud.n_dropped == 0
    assert cloud.points.dtype == np.float64 and cloud.points.flags.c_contiguous


def test_pts_with_only_hash_or_only_percent_comments(tmp_path):
    for char in "#%":
        path = write(tmp_path, f"c{ord(char)}.pts", f"{char} header\n1 2 3\n4 5 6 {char} tail\n")
        np.testing.assert_array_equal(read_points(path).points, [[1, 2, 3], [4, 5, 6]])


def test_pts_extra_columns_are_ignored(tmp_path):
    path = write(tmp_path, "extra.pts", "1 2 3 0.5 255 0 0\n4 5 6 0.7 0 255 0\n")
    np.testing.assert_array_equal(read_points(path).points, [[1, 2, 3], [4, 5, 6]])


def test_pts_leica_count_line(tmp_path):
    path = write(tmp_path, "leica.pts", "2\n1 2 3 -120 10 20 30\n4 5 6 -100 10 20 30\n")
    assert read_points(path).points.shape == (2, 3)
    bad = write(tmp_path, "leica_bad.pts", "\n3\n1 2 3\n4 5 6\n")
    with pytest.raises(ReadError, match=r"leica_bad\.pts: line 2 declares 3 points .* 2 rows"):
        read_points(bad)


def test_csv_header_and_spaces_and_bom(tmp_path):
    path = write(tmp_path, "h.csv", "\ufeffX, Y, Z, intensity\n1, 2, 3, 9\n4,5,6,9\n")
    cloud = read_points(path)
    np.testing.assert_array_equal(cloud.points, [[1, 2, 3], [4, 5, 6]])
    assert cloud.format == "csv" and cloud.n_rows == 2


def test_csv_trailing_comma_and_crlf(tmp_path):
    path = write(tmp_path, "t.csv", b"1,2,3,\r\n4,5,6,\r\n", mode="wb")
    np.testing.assert_array_equal(read_points(path).points, [[1, 2, 3], [4, 5, 6]])


def test_xyz_and_txt_whitespace_or_commas(tmp_path):
    a = write(tmp_path, "a.xyz", "1\t2  3 0 0 1\n4 5 6 0 0 1\n")
    b = write(tmp_path, "b.txt", "x y z\n1,2,3\n4,5,6\n")
    np.testing.assert_array_equal(read_points(a).points, [[1, 2, 3], [4, 5, 6]])
    np.testing.assert_array_equal(read_points(b).points, [[1, 2, 3], [4, 5, 6]])


def test_single_point_is_still_two_dimensional(tmp_path):
    cloud = read_points(write(tmp_path, "one.xyz", "1 2 3\n"))
    assert cloud.points.shape == (1, 3)


@pytest.mark.parametrize("name", ["e.pts", "e.xyz", "e.csv"])
def test_empty_file(tmp_path, name):
    with pytest.raises(ReadError, match=rf"{name}: empty file"):
        read_points(write(tmp_path, name, ""))
    with pytest.raises(ReadError, match=rf"{name}: empty file"):
        read_points(write(tmp_path, name, "\n  \n"))


def test_only_comments_or_header(tmp_path):
    with pytest.raises(ReadError, match="no points"):
        read_points(write(tmp_path, "c.pts", "% nothing\n# here\n"))
    with pytest.raises(ReadError, match="no points"):
        read_points(write(tmp_path, "h.csv", "x,y,z\n"))


def test_wrong_column_count_names_line_and_content(tmp_path):
    path = write(tmp_path, "short.pts", "% c\n1 2 3\n\n4 5\n6 7 8\n")
    with pytest.raises(ReadError, match=r"short\.pts: line 4: expected at least 3 .* 2 .*'4 5'"):
        read_points(path)


def test_csv_column_count_uses_the_delimiter(tmp_path):
    path = write(tmp_path, "mix.csv", "1,2,3\n4 5 6\n")
    with pytest.raises(ReadError, match=r"line 2: .* found 1 field"):
        read_points(path)


def test_non_numeric_value_names_line_column_value(tmp_path):
    path = write(tmp_path, "bad.xyz", "1 2 3\n4 5 6\n7 eight 9\n")
    with pytest.raises(ReadError, match=r"bad\.xyz: line 3, column 2: 'eight' is not a number"):
        read_points(path)


def test_empty_csv_field(tmp_path):
    path = write(tmp_path, "hole.csv", "1,2,3\n4,,6\n")
    with pytest.raises(ReadError, match=r"line 2, column 2: '' is not a number"):
        read_points(path)


@pytest.mark.parametrize("token", ["nan", "NaN", "inf", "-inf", "1e999"])
def test_non_finite_values_are_rejected(tmp_path, token):
    path = write(tmp_path, "nf.pts", f"1 2 3\n4 {token} 6\n")
    with pytest.raises(ReadError, match=rf"line 2, column 2: non-finite value '{token}'"):
        read_points(path)


def test_header_only_skipped_at_the_top(tmp_path):
    # A non-numeric line below the first data line is an error, not a header.
    path = write(tmp_path, "late.csv", "1,2,3\nx,y,z\n")
    with pytest.raises(ReadError, match=r"line 2, column 1: 'x' is not a number"):
        read_points(path)


def test_pts_has_no_header_skipping(tmp_path):
    path = write(tmp_path, "hdr.pts", "x y z\n1 2 3\n")
    with pytest.raises(ReadError, match=r"line 1, column 1: 'x' is not a number"):
        read_points(path)


@pytest.mark.parametrize("name", ["r.xyz", "r.pts"])
def test_text_round_trip_is_exact(tmp_path, rng, name):
    points = np.concatenate([rng.normal(size=(500, 3)) * 10.0 ** rng.integers(-8, 8, (500, 1)),
                             [[0.1, 1 / 3, -0.0], [1e-300, -1e300, 2.0**-1074]]])
    path = tmp_path / name
    write_points(path, points)
    back = read_points(path)
    np.testing.assert_array_equal(back.points, points)
    assert back.n_rows == len(points)


def test_write_points_rejects_bad_arrays(tmp_path):
    from crustmesh.errors import WriteError

    with pytest.raises(WriteError, match=r"p\.xyz: nothing written: points must have shape"):
        write_points(tmp_path / "p.xyz", np.zeros((4, 2)))
    with pytest.raises(WriteError, match="points must be finite"):
        write_points(tmp_path / "p.xyz", np.array([[0, 0, np.nan]]))
    assert list(tmp_path.iterdir()) == []


def _big_file(path, rng, n_blocks):
    """10,000 random rows repeated `n_blocks` times (cheap to write, realistic to parse)."""
    block = np.round(rng.random((10_000, 3)) * 200 - 100, 6)
    text = "\n".join(f"{x:.6f} {y:.6f} {z:.6f}" for x, y, z in block) + "\n"
    path.write_text(text * n_blocks)
    return np.tile(block, (n_blocks, 1))


def test_a_million_lines_read_exactly(tmp_path, rng):
    # The reading speed is measured by benchmarks/bench_io.py, not here.
    path = tmp_path / "big.xyz"
    points = _big_file(path, rng, 100)
    np.testing.assert_array_equal(read_points(path).points, points)


def test_error_at_the_end_of_a_big_file_is_located(tmp_path, rng):
    path = tmp_path / "big.pts"
    _big_file(path, rng, 50)
    with open(path, "a") as fh:
        fh.write("1 2 oops\n")
    with pytest.raises(ReadError, match=r"line 500001, column 3: 'oops'"):
        read_points(path)


def test_python_float_syntax_that_loadtxt_rejects_is_accepted(tmp_path):
    # loadtxt is only an accelerator: where it is stricter than float(), the line-by-line
    # pass returns the rows instead of failing.
    path = tmp_path / "u.xyz"
    path.write_text("1_000 2 3\n4 5 6\n")
    np.testing.assert_array_equal(read_points(path).points, [[1000, 2, 3], [4, 5, 6]])
