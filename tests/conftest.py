"""Fixtures shared by every test folder."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from _mesh_checks import assert_no_self_intersections, default_path_problems

# The real test files live beside the repository (``<repo>/../shared/data``) and are never copied
# into it. ``CRUSTMESH_DATA`` points somewhere else when set.
_REPO = Path(__file__).resolve().parents[1]

# CGAL's parallel insertion may resolve degenerate (cospherical) point sets differently from run
# to run; the tests want one answer per input. test_backends checks the parallel path itself.
os.environ.setdefault("CRUSTMESH_PARALLEL", "0")
_DEFAULT_DATA = _REPO / ".." / "shared" / "data"


def shared_data_dir() -> Path | None:
    """Return the folder of real test files, or None when it is absent."""
    env = os.environ.get("CRUSTMESH_DATA")
    candidate = Path(env) if env else _DEFAULT_DATA
    candidate = candidate.resolve()
    return candidate if candidate.is_dir() else None


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """The folder of real test files (``../shared/data`` or ``$CRUSTMESH_DATA``); skip if absent.

    Tests needing one file should still check it exists, e.g.
    ``path = shared_data / "knot.pts"; if not path.exists(): pytest.skip(...)``, or use
    ``shared_file``.
    """
    found = shared_data_dir()
    if found is None:
        where = os.environ.get("CRUSTMESH_DATA") or str(_DEFAULT_DATA.resolve())
        pytest.skip(f"shared test data not found at {where} (set CRUSTMESH_DATA)")
    return found


@pytest.fixture(scope="session")
def shared_file(shared_data: Path):
    """Return a function ``name -> Path`` that skips the test when that data file is missing."""

    def get(name: str) -> Path:
        path = shared_data / name
        if not path.is_file():
            pytest.skip(f"shared test file {name} not found in {shared_data}")
        return path

    return get


@pytest.fixture(scope="session")
def native():
    """The compiled CGAL module; skip without it unless CRUSTMESH_REQUIRE_NATIVE=1 (then fail)."""
    from crustmesh.delaunay import native_module

    module = native_module()
    if module is None:
        _skip_unless_required("crustmesh._native is not built")
    return module


@pytest.fixture(scope="session")
def no_self_intersections(native):
    """Return ``check(vertices, faces, source=None)`` asserting that no two faces cross (CGAL).

    For tests outside a package; modules inside one import
    ``_mesh_checks.assert_no_self_intersections`` directly.
    """
    return assert_no_self_intersections


@pytest.fixture(scope="session")
def native_parallel(native):
    """The native module built with CGAL's parallel insertion; skip when the build left it out.

    Parallel insertion is opt-in (``pip install -Ccmake.define.CRUSTMESH_PARALLEL_DELAUNAY=ON``),
    so its absence is not a broken install and skips even under CRUSTMESH_REQUIRE_NATIVE=1.
    """
    if not native.parallel:
        pytest.skip("crustmesh._native was built without CRUSTMESH_PARALLEL_DELAUNAY=ON")
    return native


def _skip_unless_required(reason: str) -> None:
    # setup.sh installs CGAL and TBB, so CI (CRUSTMESH_REQUIRE_NATIVE=1) must never skip.
    if os.environ.get("CRUSTMESH_REQUIRE_NATIVE") == "1":
        pytest.fail(f"CRUSTMESH_REQUIRE_NATIVE=1 but {reason}")
    pytest.skip(reason)


@pytest.fixture(autouse=True)
def _default_path_meshes_are_fit_for_the_next_tool(monkeypatch):
    """Check every mesh ``reconstruct``'s default path (``method="auto"``) returns in any test:
    no crossing faces, no zero-area face, no needles (see `default_path_problems`)."""
    import functools
    import sys

    from crustmesh.methods import _api

    real = _api.reconstruct
    made = []

    @functools.wraps(real)
    def checked(points, method="auto", *args, **kwargs):
        mesh = real(points, method, *args, **kwargs)
        if method == "auto" and kwargs.get("filter", "umbrella") not in (None, "none") and len(
                mesh.faces):
            made.append(mesh)  # filter=None asks for the raw candidates, not a surface
        return mesh

    tests = str(Path(__file__).parent)
    for name, module in list(sys.modules.items()):
        ours = name == "crustmesh" or name.startswith("crustmesh.")
        ours = ours or str(getattr(module, "__file__", None) or "").startswith(tests)
        if ours and getattr(module, "reconstruct", None) is real:
            monkeypatch.setattr(module, "reconstruct", checked)
    yield
    for mesh in made:
        problems = default_path_problems(mesh.vertices, mesh.faces)
        assert not problems, f"the default path returned a mesh with {'; '.join(problems)}"
