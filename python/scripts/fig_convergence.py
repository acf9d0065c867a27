#!/usr/bin/python3
"""Convergence of the duct: error against dx at fixed q and CFL number, measured and predicted,
for h = 1.02 dx (whose 1.1 % small-k speed error sets a floor) and h = 2.02 dx (which converges),
with the dx where the ordering of Figure 6 reverses.

Reads `sphdrp converge --format json --out FILE` documents (one or more). Skips with a message
when there is none.

    sphdrp converge --q 1.02,2.02 --dx-max 0.06 --levels 9 --ratio 1.4142135623730951 \\
        --format json --out out/converge/converge.json
    /usr/bin/python3 python/scripts/fig_convergence.py --data out/converge/converge.json \\
        --out out/figures/convergence
"""
import sys

from _common import parser, run
from sphdrp.figures import make_fig_convergence

if __name__ == "__main__":
    p = parser(__doc__.splitlines()[0], "out/figures/convergence")
    p.add_argument("--data", nargs="+", default=["out/converge/converge.json"],
                   help="`sphdrp converge --format json` files")
    a = p.parse_args()
    sys.exit(run(make_fig_convergence, a.data, a.out))
