#!/usr/bin/python3
"""Beyond the paper: 2D anisotropy. Polar plots of the deviating point k*dx(theta) and of the
phase speed at a fixed number of points per wavelength, square and hexagonal lattices,
acoustic form kbar = |Ghat(k)|. Computed through the bindings (data written as CSV beside).

    /usr/bin/python3 python/scripts/fig_polar.py --out out/figures/fig_polar
"""
import sys

from _common import parser, run
from sphdrp.figures import make_fig_polar

if __name__ == "__main__":
    p = parser(__doc__.splitlines()[0], "out/figures/fig_polar")
    p.add_argument("--step", type=float, default=2.0, help="direction step in degrees")
    p.add_argument("--ppw", type=float, default=8.0, help="points per wavelength of the speed plot")
    p.add_argument("--form", default="acoustic", choices=["acoustic", "directional"])
    a = p.parse_args()
    sys.exit(run(make_fig_polar, a.out, step_deg=a.step, ppw=a.ppw, form=a.form))
