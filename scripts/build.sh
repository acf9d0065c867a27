#!/usr/bin/env bash
# Configures and builds sphdrp into build/ (Release): the libraries, the command line, the
# Python module, the C++ tests and the benchmarks (when Google Benchmark is found); extra
# arguments go to cmake (scripts/test.sh leaves the tests and benchmarks out:
# -DSPHDRP_BUILD_TESTS=OFF -DSPHDRP_BUILD_BENCH=OFF). Usage: scripts/build.sh [cmake args]
# With the C++ tests in Release (the second command of the README):
#   bash scripts/build.sh && ctest --test-dir build -j2
set -euo pipefail
cd "$(dirname "$0")/.."
# Every part is named ON first, so that a build/ configured by scripts/test.sh gets them back.
# CMAKE_UNITY_BUILD with CMAKE_UNITY_BUILD_BATCH_SIZE=0: each target's sources are compiled as
# one file, so that the heavy headers (CLI11, pybind11, nlohmann/json, Eigen, fmt) are parsed and
# their inline code generated once per target instead of once per file. A clean build takes
# about a third of the CPU time of a file-by-file one (and 80 % of batches of 8 files). The
# targets compile side by side, the longest (the api glue) in about a quarter of the total. For
# editing, a build without it (-DCMAKE_UNITY_BUILD=OFF) recompiles one file instead of its target.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=0 -DSPHDRP_BUILD_APPS=ON \
  -DSPHDRP_BUILD_PYTHON=ON -DSPHDRP_BUILD_TESTS=ON -DSPHDRP_BUILD_BENCH=ON "$@" >/dev/null
cmake --build build -j"$(nproc)"
