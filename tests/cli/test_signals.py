"""SIGINT and SIGTERM stop a reconstruction inside its native stages: exit 130 / 143, no file."""

from __future__ import annotations

import signal
import subprocess
import sys

import numpy as np
import pytest

from crustmesh import datasets


@pytest.fixture(scope="module")
def big_input(tmp_path_factory):
    # Large enough that its Delaunay stage runs for seconds on any machine.
    path = tmp_path_factory.mktemp("signals") / "torus.npy"
    np.save(path, datasets.torus(400_000, rng=1).points)
    return path


@pytest.mark.parametrize(("signum", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signal_stops_the_native_stage(native, big_input, tmp_path, signum, code):
    output = tmp_path / "out.ply"
    process = subprocess.Popen(
        [sys.executable, "-m", "crustmesh.cli", "-v", "reconstruct", str(big_input),
         "-o", str(output)],
        stderr=subprocess.PIPE, text=True,
        # A shell without job control starts background jobs with SIGINT ignored, and Python
        # keeps an ignored SIGINT ignored: give the child the default disposition.
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    seen = []
    for line in process.stderr:  # wait until the native Delaunay stage has started
        seen.append(line)
        if "delaunay ..." in line:
            break
    process.send_signal(signum)
    _, rest = process.communicate(timeout=120)  # a hang guard, not a speed test
    log = "".join(seen) + rest
    assert process.returncode == code, log
    # It stopped inside the stage, not after it, and left neither the output nor a temporary.
    assert "delaunay done" not in log, log
    assert list(tmp_path.iterdir()) == []
