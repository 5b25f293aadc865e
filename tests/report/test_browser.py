"""Open a generated report in headless Chromium: no console errors, and the 3D view is drawn.

Needs the Debian package ``chromium`` (binary ``chromium`` or ``chromium-browser``); WebGL runs on
SwiftShader, Chromium's software renderer. Skipped when Chromium is absent, unless the ``CI``
environment variable is set, in which case a missing browser fails the test.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess

import numpy as np
import pytest
from scipy import ndimage

from crustmesh.report import write_report

from ._fixtures import medial_axis, reconstruction_like, sweep
from ._png import read_png

_FLAGS = [
    "--headless=new",
    "--no-sandbox",
    "--disable-gpu",
    "--use-gl=angle",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--enable-logging=stderr",
    "--v=0",
    "--no-first-run",
    "--no-default-browser-check",
    "--disable-extensions",
    "--hide-scrollbars",
    "--window-size=1280,1000",
    "--virtual-time-budget=8000",
]
# Chromium prints these WebGL driver notes itself (the screenshot reads the pixels back).
_BENIGN = ("GL Driver Message",)


def _browser() -> str:
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    if os.environ.get("CI"):
        pytest.fail("Chromium is required in CI (apt-get install -y chromium)")
    pytest.skip("Chromium not installed (apt-get install -y chromium); set CI=1 to require it")


def _run(browser, args, tmp_path):
    profile = tmp_path / "profile"
    cmd = [browser, *_FLAGS, f"--user-data-dir={profile}", *args]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    return done


def _page_console(stderr: str, page: str) -> list[str]:
    """Console messages and uncaught exceptions of the page, minus Chromium's own GL notes."""
    lines = []
    for line in stderr.splitlines():
        if ":CONSOLE" in line or "Uncaught" in line:
            if any(b in line for b in _BENIGN):
                continue
            lines.append(line)
    return lines


@pytest.fixture(scope="module")
def report_page(tmp_path_factory):
    pytest.importorskip("matplotlib")
    mesh = reconstruction_like()
    out = tmp_path_factory.mktemp("browser") / "report.html"
    write_report(
        out,
        mesh,
        points=mesh.vertices * 1.02,
        medial_axis=medial_axis(),
        sweep=sweep(),
        reference=mesh.vertices,
    )
    return out


def test_report_runs_without_console_errors(report_page, tmp_path):
    browser = _browser()
    done = _run(browser, ["--dump-dom", report_page.as_uri()], tmp_path)
    assert done.returncode == 0, done.stderr[-2000:]
    console = _page_console(done.stderr, report_page.as_uri())
    assert console == [], "\n".join(console)
    match = re.search(r'<body[^>]*data-viewer="([a-z-]+)"', done.stdout)
    assert match, "the viewer script did not run"
    assert match.group(1) == "ok", f"viewer state {match.group(1)!r}"
    # The controls were built: one checkbox per layer plus the wireframe toggle.
    assert done.stdout.count('type="checkbox"') >= 8


def test_report_view_is_not_blank(report_page, tmp_path):
    browser = _browser()
    shot = tmp_path / "shot.png"
    done = _run(browser, [f"--screenshot={shot}", report_page.as_uri()], tmp_path)
    assert done.returncode == 0 and shot.is_file(), done.stderr[-2000:]
    console = _page_console(done.stderr, report_page.as_uri())
    assert console == [], "\n".join(console)
    img = read_png(shot)[..., :3].astype(np.int32)
    assert img.shape[:2] == (1000, 1280)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    # The mesh is drawn light blue (#8fb3d9) under a head light: find the largest connected
    # blob of bluish pixels (text and checkboxes make only small ones).
    bluish = (b - r > 15) & (b > 50) & (b >= g)
    labels, n = ndimage.label(bluish)
    assert n > 0, "nothing bluish on the page: the mesh was not drawn"
    sizes = np.bincount(labels.ravel())[1:]
    blob = labels == 1 + int(np.argmax(sizes))
    frac = blob.mean()
    assert frac > 0.02, f"only {frac:.4f} of the screenshot shows the mesh"
    rows, cols = np.nonzero(blob)
    r0, r1, c0, c1 = rows.min(), rows.max(), cols.min(), cols.max()
    assert r1 - r0 > 150 and c1 - c0 > 150
    region = img[r0 : r1 + 1, c0 : c1 + 1]
    luminance = region @ np.array([0.299, 0.587, 0.114])
    # Shaded (not one flat colour) and not blank.
    assert luminance.std() > 10
    assert luminance[blob[r0 : r1 + 1, c0 : c1 + 1]].std() > 4
    non_background = (np.abs(region - 255).sum(axis=2) > 30).mean()
    assert non_background > 0.2
    # Keep a copy for people looking at the run.
    keep = os.environ.get("CRUSTMESH_SCREENSHOT")
    if keep:
        shutil.copy(shot, keep)
