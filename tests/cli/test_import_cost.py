"""The command line starts fast: building its parser loads none of the heavy modules."""

import subprocess
import sys


def _fresh_python(code: str) -> str:
    """What `code` prints in a new interpreter."""
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True).stdout


def test_cli_parser_leaves_heavy_modules_unloaded():
    # NumPy's import alone is most of a 0.3 s budget; scipy.spatial cost 0.25 s more (python -X
    # importtime), matplotlib more, importlib.metadata (for the version) 0.3 s with this venv.
    # They load where they are used, so `crustmesh --help` and `--version` need none of them.
    out = _fresh_python(
        "import sys; from crustmesh.cli._main import build_parser; build_parser(); "
        "import crustmesh; crustmesh.__version__; "
        "heavy = ('numpy', 'scipy', 'matplotlib', 'laspy', 'importlib.metadata', "
        "'crustmesh._native'); "
        "print(sorted(m for m in heavy if m in sys.modules))"
    )
    assert out.strip() == "[]", out


def test_public_names_load_on_first_use():
    out = _fresh_python(
        "import sys, crustmesh; before = 'crustmesh.methods' in sys.modules; "
        "from crustmesh import reconstruct, Mesh, io; "
        "print(before, reconstruct.__module__, Mesh.__name__, io.__name__, "
        "sorted(set(crustmesh.__all__) ^ set(crustmesh._SOURCES))); "
        "exec('from crustmesh import *')"
    )
    assert out.split() == ["False", "crustmesh.methods._api", "Mesh", "crustmesh.io", "[]"]
