"""The command line starts fast: importing it loads none of the heavy optional modules."""

import subprocess
import sys


def test_cli_import_leaves_heavy_modules_unloaded():
    # scipy.spatial alone cost 0.25 s of the CLI's start (python -X importtime), matplotlib more;
    # they are imported where they are used.
    # importlib.metadata (for __version__) was a sixth of it; it loads when the version is asked.
    code = ("import sys, crustmesh.cli; "
            "heavy = ('scipy.spatial', 'matplotlib', 'laspy', 'importlib.metadata'); "
            "print(sorted(m for m in heavy if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout
