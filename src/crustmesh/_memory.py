"""Memory guard: refuse a reconstruction that would not fit before it starts.

The peak memory of `reconstruct` grows about linearly with the point count (two Delaunay
triangulations of about 6.5 tetrahedra per point, poles, candidate triangles), so measured
figures predict it. Running out of memory otherwise ends in the kernel's OOM killer
minutes into the work, with no message at all.
"""

from __future__ import annotations

import logging
import os
from pathlib import Path

from .errors import MemoryLimitError

__all__ = ["BYTES_PER_POINT", "FIXED_BYTES", "available_memory", "check_memory", "estimate_peak"]

logger = logging.getLogger(__name__)

#: Peak memory of `reconstruct` (with its defaults) above that of the process before the call,
#: modelled as ``FIXED_BYTES + BYTES_PER_POINT * n``: a line over the largest excess measured by
#: ``python benchmarks/bench_memory.py --sizes 50k,100k,200k --shapes knot,torus`` (peak
#: resident memory of a process running `reconstruct`, minus that of one that only drew the
#: points) on 2026-12-15; the table is in docs/memory.md. Nothing above 200k points was measured.
#: The cocone's: 2.14 GB peak resident memory on 1M torus samples (benchmarks/bench_peers.py's
#: method, 2026-12-15) before the Voronoi vertices were kept (+32 B for each of the torus's 19
#: cells per point), rounded up.
BYTES_PER_POINT = {"crust": 3600, "cocone": 2800, "powercrust": 1600}
FIXED_BYTES = {"crust": 250_000_000, "cocone": 150_000_000, "powercrust": 120_000_000}
#: Head room over the estimate: the measured spread between shapes plus the allocator's slack.
SAFETY = 1.25
#: Set to "0" to skip the check (for example when swap makes up the difference).
ENV_SWITCH = "CRUSTMESH_MEMORY_CHECK"

_NO_LIMIT = 1 << 60  # cgroup v1 reports "no limit" as about 2**63


def estimate_peak(n_points: int, method: str) -> int:
    """Return the expected peak memory (bytes) of reconstructing `n_points` with `method`."""
    return int(SAFETY * (FIXED_BYTES[method] + BYTES_PER_POINT[method] * n_points))


def available_memory() -> tuple[int | None, str]:
    """Return the memory this process can still use, in bytes, and where the figure comes from.

    The smaller of the kernel's MemAvailable (/proc/meminfo) and the room left under the
    process's cgroup memory limit (v2 ``memory.max`` or v1 ``memory.limit_in_bytes``), when
    there is one. (None, reason) when neither can be read (not Linux).
    """
    figures: list[tuple[int, str]] = []
    meminfo = _read(Path("/proc/meminfo"))
    if meminfo:
        for line in meminfo.splitlines():
            if line.startswith("MemAvailable:"):
                figures.append((int(line.split()[1]) * 1024, "MemAvailable in /proc/meminfo"))
    room = _cgroup_room()
    if room is not None:
        figures.append(room)
    if not figures:
        return None, "neither /proc/meminfo nor a cgroup memory limit is readable"
    return min(figures)


def check_memory(n_points: int, method: str) -> None:
    """Raise a MemoryLimitError if reconstructing `n_points` would not fit in memory.

    Raises
    ------
    MemoryLimitError
        If `estimate_peak` exceeds `available_memory`; the message gives both figures and what
        to do. ``CRUSTMESH_MEMORY_CHECK=0`` turns the check off.
    """
    if os.environ.get(ENV_SWITCH) == "0":
        return
    available, source = available_memory()
    needed = estimate_peak(n_points, method)
    if available is None:
        logger.debug("memory guard: %s; not checked", source)
        return
    if needed <= available:
        return
    raise MemoryLimitError(
        f"reconstructing {n_points:,} points with method={method!r} needs about "
        f"{needed / 1e9:.1f} GB ({FIXED_BYTES[method] / 1e6:.0f} MB and "
        f"{BYTES_PER_POINT[method]:,} bytes per point, measured, plus {SAFETY - 1:.0%} head "
        f"room), but only {available / 1e9:.1f} GB is available "
        f"({source}). {_remedy(method)} {ENV_SWITCH}=0 skips this check."
    )


def _remedy(method: str) -> str:
    """Return the advice for too little memory with `method`."""
    if method == "cocone":
        return ("Reconstruct it in tiles (--tiles auto, or tiles='auto' in Python; "
                "crustmesh[distributed]), reduce the input (e.g. subsample it) or free memory.")
    return ("Reduce the input (e.g. subsample it) or free memory; or use method 'cocone' with "
            "tiles (--method cocone --tiles auto; crustmesh[distributed]).")


def _read(path: Path) -> str | None:
    try:
        return path.read_text()
    except OSError:
        return None


def _cgroup_room() -> tuple[int, str] | None:
    """Bytes left under the cgroup memory limit, or None without a limit."""
    root = Path("/sys/fs/cgroup")
    for limit_file, usage_file in (("memory.max", "memory.current"),
                                   ("memory/memory.limit_in_bytes",
                                    "memory/memory.usage_in_bytes")):
        limit, usage = _read(root / limit_file), _read(root / usage_file)
        if limit is None or usage is None or limit.strip() == "max":
            continue
        try:
            limit_bytes, usage_bytes = int(limit), int(usage)
        except ValueError:
            continue
        if limit_bytes >= _NO_LIMIT:
            continue
        return (max(limit_bytes - usage_bytes, 0),
                f"cgroup limit {limit_bytes / 1e9:.1f} GB in {root / limit_file}")
    return None
