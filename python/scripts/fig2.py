#!/usr/bin/python3
"""Figure 2 of the paper: kbar dx against k dx for the cubic spline at h = 1.02 dx, with the
line kbar = k and the deviating point (abs criterion, tol 0.005) marked.

    sphdrp paper --out out/ --overwrite && /usr/bin/python3 python/scripts/fig2.py --data out/ --out out/figures/fig2
"""
import sys

from _common import parser, run
from sphdrp.figures import make_fig2

if __name__ == "__main__":
    p = parser(__doc__.splitlines()[0], "out/figures/fig2")
    p.add_argument("--data", default="out", help="fig2_curve.csv or the directory holding it")
    p.add_argument("--criterion", default="abs", choices=["abs", "phase", "group"])
    p.add_argument("--tol", type=float, default=0.005)
    a = p.parse_args()
    sys.exit(run(make_fig2, a.data, a.out, criterion=a.criterion, tol=a.tol))
