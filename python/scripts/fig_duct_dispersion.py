#!/usr/bin/python3
"""Beyond the paper: the phase speed measured in the duct (cross-spectrum of two probes on the
axis, dispersion_measured.csv of `sphdrp duct`) against the dispersion analysis' curve.
Skips with a message when no duct run holds that file.

    /usr/bin/python3 python/scripts/fig_duct_dispersion.py --data out/duct --out out/figures/fig_duct_dispersion
"""
import sys

from _common import parser, run
from sphdrp.figures import make_fig_duct_dispersion

if __name__ == "__main__":
    p = parser(__doc__.splitlines()[0], "out/figures/fig_duct_dispersion")
    p.add_argument("--data", nargs="+", default=["out/duct"], help="duct output directories or their parents")
    a = p.parse_args()
    sys.exit(run(make_fig_duct_dispersion, a.data, a.out))
