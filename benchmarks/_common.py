"""Helpers shared by the benchmark scripts: timing medians and peak memory in a child process."""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import time


def median_time(func, repeats: int) -> float:
    """Median wall-clock seconds of `repeats` calls of `func()`."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def run_child(code: str) -> dict:
    """Run Python `code` (which prints one JSON object last) in a fresh interpreter; return it
    with the child's peak resident memory in GB (VmHWM) added as "peak_gb"."""
    wrapper = code + (
        "\nimport json as _j\n"
        "_hwm = [l for l in open('/proc/self/status') if l.startswith('VmHWM')][0]\n"
        "print(_j.dumps({'peak_gb': int(_hwm.split()[1]) / 1e6}))\n"
    )
    out = (
        subprocess.run([sys.executable, "-c", wrapper], check=True, capture_output=True, text=True)
        .stdout.strip()
        .splitlines()
    )
    result = json.loads(out[-2])
    result.update(json.loads(out[-1]))
    return result


def parse_sizes(text: str) -> list[int]:
    """'10k,100k,1M' -> [10000, 100000, 1000000]."""
    scale = {"k": 1_000, "m": 1_000_000}
    sizes = []
    for part in text.split(","):
        part = part.strip().lower()
        sizes.append(int(float(part[:-1]) * scale[part[-1]]) if part[-1] in scale else int(part))
    return sizes
