#!/usr/bin/env bash
# The test command: sets up the machine, builds, and runs every test —
# C++ unit and command-line tests (Release), the same unit tests under AddressSanitizer and
# UndefinedBehaviorSanitizer, and the Python tests (bindings, plotting scripts, notebooks).
set -euo pipefail
cd "$(dirname "$0")/.."
export CTEST_OUTPUT_ON_FAILURE=1
stage() { echo "== $* (at ${SECONDS}s)"; }

stage "set-up"
bash scripts/setup.sh

stage "build (Release)"
bash scripts/build.sh

stage "C++ tests (Release)"
ctest --test-dir build -j"$(nproc)" --timeout 600

stage "C++ unit tests under ASan + UBSan"
# -O1 -g1: the sanitizers' usual optimisation level, line tables for their reports, and a
# quicker compile than RelWithDebInfo.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DSPHDRP_SANITIZE=ON -DSPHDRP_BUILD_BENCH=OFF -DSPHDRP_BUILD_PYTHON=OFF >/dev/null
cmake --build build-asan -j"$(nproc)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan -j"$(nproc)" -L unit --timeout 900

if [ -d tests/python ]; then
  stage "Python tests"
  if [ -f scripts/install_python_path.sh ]; then bash scripts/install_python_path.sh build; fi
  /usr/bin/python3 -m pytest tests/python -q
fi
stage "done"
