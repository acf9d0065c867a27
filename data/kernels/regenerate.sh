#!/usr/bin/env bash
# Regenerates the shipped designed kernels and times each design (issue 3: each must reproduce
# in at most 60 s on a 2-core machine). Usage: data/kernels/regenerate.sh [path/to/sphdrp] [outdir]
# Prints one line per kernel: name, wall and CPU seconds, k*dx, PPW, max |Ghat| dx, band minimum.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
sphdrp="${1:-$here/../../build/apps/sphdrp/sphdrp}"
out="${2:-$here}"
py=/usr/bin/python3

designs=(
  "drp_line_abs|--dim 1 --radius 3.1 --objective kstar --criterion abs --tol 0.005"
  "drp_line_phase|--dim 1 --radius 3.1 --objective kstar --criterion phase --tol 1e-3"
  "drp_square_abs|--dim 2 --lattice square --radius 3.1 --objective kstar --criterion abs --tol 0.005"
  "drp_square_phase|--dim 2 --lattice square --radius 3.1 --objective kstar --criterion phase --tol 1e-3"
  "drp_line_abs_robust2|--dim 1 --radius 3.1 --objective kstar --criterion abs --tol 0.005 --robust-q 0.02"
  "drp_square_abs_robust2|--dim 2 --lattice square --radius 3.1 --objective kstar --criterion abs --tol 0.005 --robust-q 0.02 --starts 1"
  "drp_hex_abs|--dim 2 --lattice hex --radius 3.1 --objective kstar --criterion abs --tol 0.005"
  "drp_cubic_abs|--dim 3 --lattice cubic --radius 3.1 --objective kstar --criterion abs --tol 0.005 --directions 3 --starts 1 --max-symbol-norm 3"
  "drp_square_leapfrog|--dim 2 --lattice square --radius 5.1 --objective kstar --criterion phase --tol 0.000318 --integrator leapfrog --cfl 1.4 --accumulated --starts 12"
)
if [ -n "${SPHDRP_ONLY:-}" ]; then
  sel=()
  for d in "${designs[@]}"; do [[ "${d%%|*}" == $SPHDRP_ONLY ]] && sel+=("$d"); done
  designs=("${sel[@]}")
fi

printf '%-24s %8s %7s %8s %7s %9s %9s\n' kernel wall_s cpu_s kstar_dx ppw max_ghat band_min
for d in "${designs[@]}"; do
  name="${d%%|*}"
  args="${d#*|}"
  TIMEFORMAT='%R %U %S'
  # shellcheck disable=SC2086
  tm=$( { time "$sphdrp" design $args --seed 1 --name "$name" --quiet --out "$out/$name.json" ; } 2>&1 )
  "$py" - "$out/$name.json" "$name" $tm <<'PY'
import json, sys
f = json.load(open(sys.argv[1])); a = f["achieved"]
band = a.get("robust_min_kstar_dx")
wall, cpu = float(sys.argv[3]), float(sys.argv[4]) + float(sys.argv[5])
print(f"{sys.argv[2]:<24} {wall:8.1f} {cpu:7.1f} {a['kstar_dx']:8.4f} {a['ppw']:7.3f} "
      f"{a['max_symbol_norm']:9.4f} {band if band is None else round(band, 4)!s:>9}")
PY
done
