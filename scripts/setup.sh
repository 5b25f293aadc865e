#!/usr/bin/env bash
# Sets up crustmesh on a fresh Debian/Ubuntu machine: system packages, a virtual environment in
# .venv and the package built from this checkout. With --test it adds what the tests need
# (pytest, hypothesis, ruff, matplotlib, laspy, the `docs` extra that tests/docs builds the site
# with, the interop libraries Open3D, trimesh, PyVista and pandas, dask.distributed for the tiles,
# and headless Chromium for the report's browser test).
# python-lzf (compressed PCD) builds from source with g++ and python3-dev where it has no wheel.
set -euo pipefail
cd "$(dirname "$0")/.."

with_tests=0
[ "${1:-}" = "--test" ] && with_tests=1

sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
packages=(g++ cmake make libcgal-dev libtbb-dev libgmp-dev libmpfr-dev libboost-dev
          python3 python3-venv python3-dev)
# chromium: the report's browser test; libgl1 libegl1 libusb-1.0-0 libgomp1: what Open3D's
# wheel links (the interop tests run against it).
[ "$with_tests" -eq 1 ] && packages+=(chromium libgl1 libegl1 libusb-1.0-0 libgomp1)
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null

python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
if [ "$with_tests" -eq 1 ]; then
  .venv/bin/python -m pip install -q ".[test]"
else
  .venv/bin/python -m pip install -q .
fi
.venv/bin/crustmesh info
