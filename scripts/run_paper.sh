#!/usr/bin/env bash
# The main job: sets up the machine, builds, and reproduces the paper on built-in defaults.
# Writes the data (CSV/JSON), out/report.md and, when the Python part is built, out/figures/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# The command line and the Python module only (the C++ tests and the benchmarks: scripts/build.sh).
bash scripts/build.sh -DSPHDRP_BUILD_TESTS=OFF -DSPHDRP_BUILD_BENCH=OFF
out=${1:-out}
# --overwrite: a rerun replaces the whole earlier output (figures and duct runs under it included;
# make_figures.py remakes them), so $out never mixes two runs.
./build/apps/sphdrp/sphdrp paper --out "$out" --overwrite
if [ -f python/scripts/make_figures.py ]; then
  if [ -f scripts/install_python_path.sh ]; then bash scripts/install_python_path.sh build; fi
  /usr/bin/python3 python/scripts/make_figures.py --data "$out" --out "$out/figures"
fi
echo "main job: results in $out/ (report: $out/report.md)"
