#!/usr/bin/python3
"""Figure 6 of the paper: centre-probe pressure against the exact solution for h = 1.02 to
4.02 dx, with the waveform the dispersion analysis predicts overlaid.

Reads `sphdrp duct --out DIR` directories (summary.json, probe_<i>.csv with columns
t,p,p_exact,p_predicted,u,v), one per h, found under the given roots. Skips with a message
when there is none.

    for q in 1.02 2.02 3.02 4.02; do sphdrp duct --q $q --out out/duct/q$q --overwrite; done
    /usr/bin/python3 python/scripts/fig6.py --data out/duct --out out/figures/fig6
"""
import sys

from _common import parser, run
from sphdrp.figures import make_fig6

if __name__ == "__main__":
    p = parser(__doc__.splitlines()[0], "out/figures/fig6")
    p.add_argument("--data", nargs="+", default=["out/duct"], help="duct output directories or their parents")
    p.add_argument("--probe", type=int, default=0, help="probe index (default 0, the centre)")
    p.add_argument("--kernel", default="cubic", help="only runs of this kernel ('all' for every run)")
    a = p.parse_args()
    sys.exit(run(make_fig6, a.data, a.out, probe=a.probe, kernel=None if a.kernel == "all" else a.kernel))
