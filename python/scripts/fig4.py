#!/usr/bin/python3
"""Figure 4 of the paper: k*dx against q = h/dx with the peaks marked, 1D line and 2D square
lattice, and the paper's stated ranges shaded.

    /usr/bin/python3 python/scripts/fig4.py --data out/ --out out/figures/fig4
"""
import sys

from _common import parser, run
from sphdrp.figures import make_fig4

if __name__ == "__main__":
    p = parser(__doc__.splitlines()[0], "out/figures/fig4")
    p.add_argument("--data", default="out",
                   help="directory with fig4_sweep_line.csv, fig4_sweep_square.csv, fig4_peaks.json")
    p.add_argument("--criterion", default="abs", choices=["abs", "phase", "group"])
    p.add_argument("--tol", type=float, default=0.005)
    a = p.parse_args()
    sys.exit(run(make_fig4, a.data, a.out, criterion=a.criterion, tol=a.tol))
