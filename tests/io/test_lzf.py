"""The pure-Python LZF decoder."""

from __future__ import annotations

import numpy as np
import pytest

from crustmesh.io._lzf import LZFError, lzf_decompress


def test_literal_run():
    assert lzf_decompress(b"\x02abc", 3) == b"abc"


def test_short_back_reference():
    # "abc" then length 3 (ctrl >> 5 == 1) at distance 3 (offset byte 2).
    assert lzf_decompress(b"\x02abc" + bytes([1 << 5, 2]), 6) == b"abcabc"


def test_overlapping_back_reference_repeats_a_run():
    # "a" then a length-8 copy from distance 1: a run of a's.
    assert lzf_decompress(b"\x00a" + bytes([6 << 5, 0]), 9) == b"a" * 9


def test_long_back_reference_uses_the_extra_length_byte():
    # ctrl >> 5 == 7: length = 7 + extra + 2.
    stream = b"\x01ab" + bytes([7 << 5, 20, 1])
    assert lzf_decompress(stream, 2 + 29) == (b"ab" * 16)[:31]


def test_far_back_reference_uses_the_high_offset_bits():
    head = bytes(range(256)) * 2  # 512 literal bytes in runs of 32
    stream = b"".join(bytes([31]) + head[i:i + 32] for i in range(0, 512, 32))
    distance = 500 - 1
    stream += bytes([(2 << 5) | (distance >> 8), distance & 0xFF])  # length 4
    out = lzf_decompress(stream, 516)
    assert out[512:] == head[12:16]


@pytest.mark.parametrize("seed", range(5))
def test_round_trip_with_the_test_compressor(lzf, seed):
    rng = np.random.default_rng(seed)
    pieces = [rng.integers(0, 4, 5000).astype(np.uint8).tobytes(), b"\x00" * 3000,
              rng.bytes(2000), b"xyz" * 700, np.float32(np.nan).tobytes() * 1000]
    data = b"".join(pieces[i] for i in rng.permutation(len(pieces)))
    packed = lzf(data)
    assert len(packed) < len(data)
    assert lzf_decompress(packed, len(data)) == data


@pytest.mark.parametrize(
    ("stream", "size", "message"),
    [
        (b"\x05ab", 6, "literal run of 6 bytes .* runs past the end"),
        (b"\x00a" + bytes([1 << 5]), 4, "cut off"),
        (b"\x00a" + bytes([7 << 5]), 4, "cut off"),
        (b"\x00a" + bytes([1 << 5, 5]), 4, "points 6 bytes back but only 1"),
        (b"\x02abc", 4, "decodes to 3 bytes, expected 4"),
    ],
)
def test_corrupt_streams(stream, size, message):
    with pytest.raises(LZFError, match=message):
        lzf_decompress(stream, size)
