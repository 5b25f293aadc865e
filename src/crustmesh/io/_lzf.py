"""A pure-Python LZF decompressor (the codec of PCD ``binary_compressed`` data).

LZF (Marc Lehmann's liblzf) is a byte-oriented LZ77 variant. The compressed stream is a sequence
of tokens, each starting with a control byte ``c``:

- ``c < 32``: a literal run; the next ``c + 1`` bytes are copied to the output.
- ``c >= 32``: a back reference of length ``(c >> 5) + 2`` (when ``c >> 5 == 7`` the next byte
  is added to the length) to the bytes ``((c & 31) << 8) + next_byte + 1`` positions back in the
  output. The source and destination may overlap (run-length style repeats).

Every token costs one pass of a Python loop, but the copying itself is done by slice operations
on a ``bytearray``, so a few megabytes decode in a fraction of a second.
"""

from __future__ import annotations


class LZFError(ValueError):
    """The LZF stream is corrupt or does not decode to the expected size."""


def lzf_decompress(data: bytes | bytearray | memoryview, expected_size: int) -> bytes:
    """Decompress an LZF stream.

    Parameters
    ----------
    data : bytes-like
        The compressed stream.
    expected_size : int
        The size of the decompressed data, as stored next to the stream (PCD stores it in the
        second uint32 of the data block).

    Returns
    -------
    bytes
        The decompressed data, exactly `expected_size` bytes long.

    Raises
    ------
    LZFError
        If a token runs past the end of the input, a back reference points before the start of
        the output, or the output size differs from `expected_size`.
    """
    src = bytes(data)
    n_in = len(src)
    out = bytearray()
    ip = 0
    while ip < n_in:
        ctrl = src[ip]
        ip += 1
        if ctrl < 32:
            end = ip + ctrl + 1
            if end > n_in:
                raise LZFError(
                    f"literal run of {ctrl + 1} bytes at input offset {ip - 1} runs past the end "
                    f"of the {n_in}-byte stream"
                )
            out += src[ip:end]
            ip = end
            continue
        length = ctrl >> 5
        if length == 7:
            if ip >= n_in:
                raise LZFError(f"back reference at input offset {ip - 1} is cut off")
            length += src[ip]
            ip += 1
        if ip >= n_in:
            raise LZFError(f"back reference at input offset {ip - 1} is cut off")
        length += 2
        distance = ((ctrl & 31) << 8) + src[ip] + 1
        ip += 1
        start = len(out) - distance
        if start < 0:
            raise LZFError(
                f"back reference at input offset {ip - 2} points {distance} bytes back but only "
                f"{len(out)} bytes have been decoded"
            )
        if distance >= length:
            out += out[start : start + length]
        else:
            # Overlapping copy: the last `distance` bytes repeat.
            pattern = out[start:]
            repeats = length // distance + 1
            out += (pattern * repeats)[:length]
    if len(out) != expected_size:
        raise LZFError(f"stream decodes to {len(out)} bytes, expected {expected_size}")
    return bytes(out)
