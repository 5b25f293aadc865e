#!/usr/bin/env bash
# Builds crustmesh's native module with AddressSanitizer and UndefinedBehaviorSanitizer into a
# separate environment (.venv-asan, build dir build/asan) and runs the tests that exercise native
# code under them. Reports every sanitizer finding and exits 1 if there is one.
#
# Usage: bash scripts/sanitize.sh [PYTEST ARGS...]
#   default tests: tests/delaunay tests/poles tests/filtering tests/methods
# Needs what scripts/setup.sh installs (g++, cmake, libcgal-dev, ...). Slow: -O1 with
# instrumentation, about 3x the normal test time.
set -euo pipefail
cd "$(dirname "$0")/.."

venv=.venv-asan
logs=build/asan-logs
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g -O1"

if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/python" -m pip install -q --upgrade pip
fi
"$venv/bin/python" -m pip install -q \
  -Cbuild-dir=build/asan \
  -Ccmake.build-type=RelWithDebInfo \
  "-Ccmake.define.CMAKE_CXX_FLAGS=$flags" \
  "-Ccmake.define.CMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined" \
  ".[test]"

# The sanitizer runtimes must be loaded before Python's own libraries; Python leaks by design
# (interned objects, module state), so leak detection is off. Findings go to $logs.
rm -rf "$logs" && mkdir -p "$logs"
preload="$(g++ -print-file-name=libasan.so):$(g++ -print-file-name=libubsan.so)"
tests=("$@")
[ ${#tests[@]} -eq 0 ] && tests=(tests/delaunay tests/poles tests/filtering tests/methods)

status=0
# The numbers of threads stay as in CI; CRUSTMESH_PARALLEL is left to the tests (conftest).
LD_PRELOAD="$preload" \
ASAN_OPTIONS="detect_leaks=0:abort_on_error=0:halt_on_error=1:log_path=$PWD/$logs/asan" \
UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$PWD/$logs/ubsan" \
  "$venv/bin/python" -m pytest -q -p no:cacheprovider "${tests[@]}" || status=$?

findings=$(find "$logs" -type f | wc -l)
if [ "$findings" -gt 0 ]; then
  echo "sanitize.sh: $findings sanitizer report(s) in $logs:"
  for f in "$logs"/*; do
    echo "== $f"
    head -n 40 "$f"
  done
  exit 1
fi
if [ "$status" -ne 0 ]; then
  echo "sanitize.sh: no sanitizer report, but the tests failed (exit $status)"
  exit "$status"
fi
echo "sanitize.sh: no AddressSanitizer or UndefinedBehaviorSanitizer finding in ${tests[*]}"
