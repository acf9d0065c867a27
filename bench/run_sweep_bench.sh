#!/usr/bin/env bash
# Sweep benchmark driver (issue 2, "Performance"): sphdrp against its NumPy baseline in one run.
#
#   bench/run_sweep_bench.sh [--rounds N] [--build-dir DIR] [--out FILE] [--no-build]
#                            [--wait-load L]
#
# 1. builds sphdrp_sweep_bench (Release) in DIR (default build-bench),
# 2. dumps sphdrp's k*dx for the 4501-value sweep and checks the NumPy baseline against it,
# 3. times, in N interleaved rounds (default 5) so that both see the same machine load:
#    sphdrp's BM_Sweep (2 threads and 1 thread, Google Benchmark, 5 repetitions a round) and
#    bench/sweep_numpy.py (5 runs a round) twice: in the environment as it is, and with glibc's
#    allocator told to keep freed memory (MALLOC_MMAP_THRESHOLD_ / MALLOC_TRIM_THRESHOLD_ /
#    MALLOC_TOP_PAD_), which removes NumPy's page-fault cost for its multi-megabyte temporaries
#    (the baseline at its best). OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE are unset for the NumPy
#    commands only (Debian's NumPy here links the reference BLAS, so they have no effect).
# 4. runs BM_DenseCurve (10^6 samples at q = 4.02),
# 5. writes the summary JSON (default bench/results/sweep_results.json) and prints one screen.
# --wait-load L waits (up to 10 minutes) for the 1-minute load average to fall below L first:
# on a shared machine other jobs move wall times (the JSON records the load either way).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
command="bench/run_sweep_bench.sh${*:+ $*}"
rounds=5
build="$root/build-bench"
out="$here/results/sweep_results.json"
do_build=1
wait_load=""
while [ $# -gt 0 ]; do
  case "$1" in
    --rounds) rounds="$2"; shift 2 ;;
    --build-dir) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --no-build) do_build=0; shift ;;
    --wait-load) wait_load="$2"; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "run_sweep_bench.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
case "$wait_load" in ""|*[0-9]*) ;; *) echo "--wait-load: '$wait_load' must be a number" >&2; exit 2 ;; esac
case "$rounds" in ''|*[!0-9]*|0) echo "--rounds: '$rounds' must be a positive integer" >&2; exit 2 ;; esac

py=/usr/bin/python3 # Debian's Python, where numpy is installed
bin="$build/bench/sphdrp_sweep_bench"
if [ "$do_build" = 1 ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSPHDRP_BUILD_APPS=OFF -DSPHDRP_BUILD_PYTHON=OFF >/dev/null
  ninja -C "$build" -j2 sphdrp_sweep_bench >/dev/null
fi
[ -x "$bin" ] || { echo "run_sweep_bench.sh: $bin not found (build it or drop --no-build)" >&2; exit 2; }

if [ -n "$wait_load" ]; then
  for ((i = 0; i < 120; i++)); do
    awk -v l="$wait_load" '{ exit !($1 < l) }' /proc/loadavg && break
    [ "$i" = 0 ] && echo "waiting for load < $wait_load (now $(cut -d' ' -f1 /proc/loadavg))" >&2
    sleep 5
  done
fi

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
numpy_env=(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE)
tuned_env=(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE MALLOC_MMAP_THRESHOLD_=1073741824
           MALLOC_TRIM_THRESHOLD_=4294967296 MALLOC_TOP_PAD_=268435456)

cat /proc/loadavg >"$tmp/load_start"
"$bin" --dump-kstar="$tmp/sphdrp_kstar.csv" --benchmark_filter='^$' >/dev/null 2>&1 || true
[ -s "$tmp/sphdrp_kstar.csv" ] || { echo "run_sweep_bench.sh: the k*dx dump failed" >&2; exit 1; }

for ((r = 1; r <= rounds; r++)); do
  echo "round $r/$rounds" >&2
  "$bin" --benchmark_filter='^BM_Sweep/' --benchmark_repetitions=5 \
    --benchmark_out="$tmp/cpp_$r.json" --benchmark_out_format=json >/dev/null 2>&1
  cmp=()
  [ "$r" = 1 ] && cmp=(--compare "$tmp/sphdrp_kstar.csv")
  "${numpy_env[@]}" "$py" "$here/sweep_numpy.py" --repeat 5 "${cmp[@]}" --json-out "$tmp/numpy_$r.json"
  "${tuned_env[@]}" "$py" "$here/sweep_numpy.py" --repeat 5 --json-out "$tmp/numpy_tuned_$r.json"
done
"$bin" --benchmark_filter='^BM_DenseCurve/' --benchmark_repetitions=5 \
  --benchmark_out="$tmp/dense.json" --benchmark_out_format=json >/dev/null 2>&1
cat /proc/loadavg >"$tmp/load_end"

mkdir -p "$(dirname "$out")"
"$py" "$here/summarise_sweep.py" --dir "$tmp" --rounds "$rounds" --out "$out" --build-dir "$build" --command "$command"
