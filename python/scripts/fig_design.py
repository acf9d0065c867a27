#!/usr/bin/python3
"""Beyond the paper: the designed kernels (data/kernels/*.json, written by `sphdrp design`)
beside the cubic spline at h = 1.02 dx: their shapes and dispersion curves. Skips with a
message when no kernel file is present.

    /usr/bin/python3 python/scripts/fig_design.py --kernels data/kernels --out out/figures/fig_design
"""
import sys
from pathlib import Path

from _common import parser, run
from sphdrp.figures import make_fig_design

if __name__ == "__main__":
    p = parser(__doc__.splitlines()[0], "out/figures/fig_design")
    p.add_argument("--kernels", default=str(Path(__file__).resolve().parents[2] / "data" / "kernels"),
                   help="directory of kernel JSON files")
    a = p.parse_args()
    sys.exit(run(make_fig_design, a.kernels, a.out))
