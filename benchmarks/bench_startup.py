"""The CLI's fixed cost: how long `crustmesh --version` takes before any work, beside Python.

Usage: python benchmarks/bench_startup.py [--repeats 15]

Runs, in fresh interpreters and interleaved round by round (so that all see the same load on a
shared machine), a bare Python, Python importing NumPy and the ``crustmesh`` command with
``--version`` and ``info --help``; prints each one's median wall-clock seconds, its cost over the
bare interpreter and that cost as a multiple of NumPy's import.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

CLI = str(Path(sys.executable).with_name("crustmesh"))
COMMANDS = {
    "python": [sys.executable, "-c", "pass"],
    "python + import numpy": [sys.executable, "-c", "import numpy"],
    "crustmesh --version": [CLI, "--version"],
    "crustmesh info --help": [CLI, "info", "--help"],
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15)
    args = parser.parse_args()
    times: dict[str, list[float]] = {label: [] for label in COMMANDS}
    for _ in range(args.repeats):
        for label, command in COMMANDS.items():
            start = time.perf_counter()
            subprocess.run(command, check=True, capture_output=True)
            times[label].append(time.perf_counter() - start)
    median = {label: statistics.median(values) for label, values in times.items()}
    bare = median["python"]
    numpy_cost = median["python + import numpy"] - bare
    print(f"{'command':24s} {'median s':>9s} {'over python s':>14s} {'x numpy import':>15s}")
    for label, value in median.items():
        print(f"{label:24s} {value:9.3f} {value - bare:14.3f} {(value - bare) / numpy_cost:15.2f}")


if __name__ == "__main__":
    main()
