#!/usr/bin/env bash
# The test command: sets up the machine, checks the formatting, builds, and runs every test once.
#   format                   every tracked *.cpp/*.hpp is clang-formatted (scripts/check_format.sh)
#   build (Release)          the libraries, the `sphdrp` command line and the Python module into
#                            build/ (what has to be fast: the CLI and Python tests run it)
#   build (ASan + UBSan)     the libraries (-O1; the api glue -O0) and every C++ test (-O0) into
#                            build-asan/
#   install + consumer       cmake --install build into a temporary prefix; examples/cmake-consumer
#                            finds it and computes k*dx (scripts/test_consumer.sh)
#   Python tests             bindings, plotting scripts, notebooks (against build/)
#   C++ tests                every unit and command-line test, under AddressSanitizer and
#                            UndefinedBehaviorSanitizer; the command-line tests run build/'s sphdrp
# The C++ tests in Release and the benchmarks are the second command:
#   bash scripts/build.sh && ctest --test-dir build -j2
#
# Nothing here waits while a core is free: the two builds run side by side, and the install
# check and the Python tests (they need build/ only) run beside the sanitizer build and its
# tests. Each part writes its own log; a part's log is printed when it ends, in full when it
# failed. No ccache is used here; a fresh clone on 2 cores is the reference for the timings.
set -euo pipefail
# Job control: each background part is a process group of its own, so that an interrupted or
# failed run stops the whole of every part (ninja, the compilers, pytest), not only its shell.
set -m
cd "$(dirname "$0")/.."
export CTEST_OUTPUT_ON_FAILURE=1
jobs=$(nproc)
logs=$(mktemp -d "${TMPDIR:-/tmp}/sphdrp-test.XXXXXX")
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -- "-$p" 2>/dev/null || true; done
  rm -rf "$logs"
}
trap cleanup EXIT
# Each line gives the wall time since the start.
stage() { echo "== $* (at ${SECONDS}s)"; }
# finish NAME PID: waits for a background part, prints its log; a failed part ends the command.
finish() {
  local name=$1 pid=$2 status=0
  wait "$pid" || status=$?
  if [ "$status" -ne 0 ]; then
    stage "$name FAILED (status $status); its log:"
    cat "$logs/$name.log"
    exit "$status"
  fi
  stage "$name done"
  cat "$logs/$name.log"
}

stage "set-up"
bash scripts/setup.sh

stage "format"
bash scripts/check_format.sh

stage "build (Release) and build (ASan + UBSan), side by side"
bash scripts/build.sh -DSPHDRP_BUILD_TESTS=OFF -DSPHDRP_BUILD_BENCH=OFF >"$logs/release-build.log" 2>&1 &
release=$!
pids+=("$release")
# Debug with -O1 -g1 for the library: the sanitizers' usual optimisation level and line tables
# for their reports. The test files at -O0: their own code is cheap to run and -O0 halves their
# compile time. No command line here: the command-line tests run the Release one.
# One unity file per target, as in scripts/build.sh.
{
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=0 \
    -DSPHDRP_SANITIZE=ON -DSPHDRP_TEST_COMPILE_OPTIONS=-O0 -DSPHDRP_API_COMPILE_OPTIONS=-O0 \
    -DSPHDRP_BUILD_APPS=OFF -DSPHDRP_BUILD_BENCH=OFF -DSPHDRP_BUILD_PYTHON=OFF -DSPHDRP_INSTALL=OFF \
    -DSPHDRP_TEST_CLI="$PWD/build/apps/sphdrp/sphdrp" >/dev/null
  cmake --build build-asan -j"$jobs"
} >"$logs/asan-build.log" 2>&1 &
asan=$!
pids+=("$asan")
finish release-build "$release"

{
  bash scripts/test_consumer.sh build
  if [ -d tests/python ]; then
    if [ -f scripts/install_python_path.sh ]; then bash scripts/install_python_path.sh build; fi
    /usr/bin/python3 -m pytest tests/python -q
  fi
} >"$logs/consumer-and-python-tests.log" 2>&1 &
python=$!
pids+=("$python")
stage "install + consumer and Python tests started beside the sanitizer build"
finish asan-build "$asan"

stage "C++ tests (ASan + UBSan)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan -j"$jobs" --timeout 900
finish consumer-and-python-tests "$python"
pids=()
# The CPU time (user + sys) of every part, from bash's `times` (children, all waited for now).
times >"$logs/times"  # not in a pipeline: a subshell has no children of its own
cpu=$(awk 'NR == 2 { s = 0; for (i = 1; i <= 2; i++) { split($i, t, "m"); sub("s", "", t[2]); s += 60 * t[1] + t[2] } printf "%.0f", s }' "$logs/times")
stage "done, ${cpu} CPU s in all"
