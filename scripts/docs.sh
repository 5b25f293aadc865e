#!/usr/bin/env bash
# Builds the documentation site into docs/_build/html, with warnings as errors (-W): a docstring
# numpydoc cannot parse, a broken reference or a failing gallery example fails the build.
# Sets up .venv first when it is missing (scripts/setup.sh) and installs the `docs` extra into
# it when Sphinx or one of its extensions is missing. The API reference documents the crustmesh
# installed in .venv: after changing the code, `.venv/bin/pip install .` before building.
# The gallery reads the shared models from $CRUSTMESH_DATA, or ../shared/data beside the checkout.
# Extra arguments go to sphinx-build (for example -D plot_gallery=0 to skip running the gallery).
set -euo pipefail
cd "$(dirname "$0")/.."

[ -x .venv/bin/python ] || bash scripts/setup.sh
if ! .venv/bin/python -c "import sphinx, numpydoc, sphinxarg, sphinx_gallery, myst_parser, \
pydata_sphinx_theme, matplotlib" 2>/dev/null; then
  .venv/bin/python -m pip install -q ".[docs]"
fi
MPLBACKEND=agg .venv/bin/python -m sphinx -W --keep-going -b html "$@" docs docs/_build/html
echo "docs: open docs/_build/html/index.html"
