#!/usr/bin/env bash
# The test command: sets up the machine, checks the formatting, builds, and runs every test once.
#   format                   every tracked *.cpp/*.hpp is clang-formatted (scripts/check_format.sh)
#   build (Release)          the libraries, the `sphdrp` command line and the Python module into
#                            build/ (what has to be fast: the CLI and Python tests run it)
#   install + consumer       cmake --install build into a temporary prefix; examples/cmake-consumer
#                            finds it and computes k*dx (scripts/test_consumer.sh)
#   build (ASan + UBSan)     the libraries (-O1; the api glue -O0) and every C++ test (-O0) into
#                            build-asan/
#   C++ tests                every unit and command-line test, under AddressSanitizer and
#                            UndefinedBehaviorSanitizer; the command-line tests run build/'s sphdrp
#   Python tests             bindings, plotting scripts, notebooks (against build/)
# The C++ tests in Release and the benchmarks are the second command:
#   bash scripts/build.sh && ctest --test-dir build -j2
# No ccache is used here; a fresh clone on 2 cores is the reference for the timings.
set -euo pipefail
cd "$(dirname "$0")/.."
export CTEST_OUTPUT_ON_FAILURE=1
jobs=$(nproc)
# Each stage line gives the wall time since the start and the CPU time (user + sys) of the
# finished commands so far (bash's `times`, children).
cpu_file=$(mktemp)
trap 'rm -f "$cpu_file"' EXIT
stage() {
  times >"$cpu_file"
  echo "== $* (at ${SECONDS}s, cpu $(awk 'NR == 2 { s = 0; for (i = 1; i <= 2; i++) { split($i, t, "m"); sub("s", "", t[2]); s += 60 * t[1] + t[2] } printf "%.0f", s }' "$cpu_file")s)"
}

stage "set-up"
bash scripts/setup.sh

stage "format"
bash scripts/check_format.sh

stage "build (Release)"
bash scripts/build.sh -DSPHDRP_BUILD_TESTS=OFF -DSPHDRP_BUILD_BENCH=OFF

stage "install + consumer"
bash scripts/test_consumer.sh build

stage "build (ASan + UBSan)"
# Debug with -O1 -g1 for the library: the sanitizers' usual optimisation level and line tables
# for their reports. The test files at -O0: their own code is cheap to run and -O0 halves their
# compile time. No command line here: the command-line tests run the Release one.
# Unity batches as in scripts/build.sh.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DCMAKE_UNITY_BUILD=ON \
  -DSPHDRP_SANITIZE=ON -DSPHDRP_TEST_COMPILE_OPTIONS=-O0 -DSPHDRP_API_COMPILE_OPTIONS=-O0 \
  -DSPHDRP_BUILD_APPS=OFF -DSPHDRP_BUILD_BENCH=OFF -DSPHDRP_BUILD_PYTHON=OFF -DSPHDRP_INSTALL=OFF \
  -DSPHDRP_TEST_CLI="$PWD/build/apps/sphdrp/sphdrp" >/dev/null
cmake --build build-asan -j"$jobs"

stage "C++ tests (ASan + UBSan)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan -j"$jobs" --timeout 900

if [ -d tests/python ]; then
  stage "Python tests"
  if [ -f scripts/install_python_path.sh ]; then bash scripts/install_python_path.sh build; fi
  /usr/bin/python3 -m pytest tests/python -q
fi
stage "done"
