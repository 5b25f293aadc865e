"""Helpers shared by the benchmark scripts: timing medians and peak memory in a child process."""

from __future__ import annotations

import json
import signal
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def median_time(func, repeats: int) -> float:
    """Median wall-clock seconds of `repeats` calls of `func()`."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def run_child(code: str, memory_limit_gb: float = 16.0, timeout: float | None = None) -> dict:
    """Run Python `code` (which prints one JSON object last) in a fresh interpreter.

    The child runs in this folder, so it can import `_common` whatever the caller's working
    directory. Returns that object with the child's peak resident memory in GB (VmHWM) as
    "peak_gb", or {"error": reason} when the child fails, for example past `memory_limit_gb` of
    address space, killed by a signal or still running after `timeout` seconds.
    """
    limit = int(memory_limit_gb * 1e9)
    wrapper = (
        (f"import resource\nresource.setrlimit(resource.RLIMIT_AS, ({limit}, {limit}))\n")
        + code
        + (
            "\nimport json as _j\n"
            "_hwm = [l for l in open('/proc/self/status') if l.startswith('VmHWM')][0]\n"
            "print(_j.dumps({'peak_gb': int(_hwm.split()[1]) / 1e6}))\n"
        )
    )
    try:
        done = subprocess.run(
            [sys.executable, "-c", wrapper], capture_output=True, text=True, cwd=HERE,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired:
        return {"error": f"timed out after {timeout:g} s"}
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or [exit_reason(done.returncode)])[-1]
        if "MemoryError" in done.stderr or "bad_alloc" in done.stderr:
            last = f"out of memory (limit {memory_limit_gb:g} GB of address space)"
        return {"error": last}
    out = done.stdout.strip().splitlines()
    result = json.loads(out[-2])
    result.update(json.loads(out[-1]))
    return result


def reset_peak_memory() -> None:
    """Reset this process's peak resident memory (VmHWM) to its current resident memory (Linux)."""
    with open("/proc/self/clear_refs", "w") as file:
        file.write("5")


def peak_memory_gb() -> float:
    """This process's peak resident memory (VmHWM) in GB, since its start or the last reset."""
    with open("/proc/self/status") as file:
        line = next(line for line in file if line.startswith("VmHWM"))
    return int(line.split()[1]) / 1e6


def exit_reason(returncode: int) -> str:
    """'killed by SIGSEGV' for a negative return code, else 'exit status N'."""
    if returncode < 0:
        try:
            return f"killed by {signal.Signals(-returncode).name}"
        except ValueError:
            return f"killed by signal {-returncode}"
    return f"exit status {returncode}"


def parse_sizes(text: str) -> list[int]:
    """'10k,100k,1M' -> [10000, 100000, 1000000]."""
    scale = {"k": 1_000, "m": 1_000_000}
    sizes = []
    for part in text.split(","):
        part = part.strip().lower()
        sizes.append(int(float(part[:-1]) * scale[part[-1]]) if part[-1] in scale else int(part))
    return sizes
