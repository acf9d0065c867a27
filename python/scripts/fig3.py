#!/usr/bin/python3
"""Figure 3 of the paper: kbar dx against k dx for several h = q dx (cubic spline), with the
deviating points marked.

    /usr/bin/python3 python/scripts/fig3.py --data out/ --out out/figures/fig3
"""
import sys

from _common import parser, run
from sphdrp.figures import make_fig3

if __name__ == "__main__":
    p = parser(__doc__.splitlines()[0], "out/figures/fig3")
    p.add_argument("--data", default="out", help="fig3_curves.csv (long format, q column) or its directory")
    p.add_argument("--criterion", default="abs", choices=["abs", "phase", "group"])
    p.add_argument("--tol", type=float, default=0.005)
    a = p.parse_args()
    sys.exit(run(make_fig3, a.data, a.out, criterion=a.criterion, tol=a.tol))
