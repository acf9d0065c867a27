#!/usr/bin/python3
"""Beyond the paper: SPH kernels (each at the q of its highest k*dx) beside finite-difference
stencils (central and DRP): phase and group velocity error against points per wavelength.
Computed through the bindings; the numbers used are written beside the figure as CSV.

    /usr/bin/python3 python/scripts/fig_stencils.py --out out/figures/fig_stencils
"""
import sys

from _common import parser, run
from sphdrp.figures import FD_FOR_STENCILS, SPH_FOR_STENCILS, make_fig_stencils

if __name__ == "__main__":
    p = parser(__doc__.splitlines()[0], "out/figures/fig_stencils")
    p.add_argument("--lattice", default="line", choices=["line", "square", "cubic"])
    p.add_argument("--n", type=int, default=1500, help="k dx samples per curve")
    p.add_argument("--kernels", default=",".join(SPH_FOR_STENCILS))
    p.add_argument("--stencils", default=",".join(FD_FOR_STENCILS))
    p.add_argument("--q-step", type=float, default=0.01, help="step of the sweep that finds each kernel's best q")
    p.add_argument("--kernel-dir", default=None,
                   help="also draw the designed kernels of this directory made for --lattice (e.g. data/kernels)")
    a = p.parse_args()
    sys.exit(run(make_fig_stencils, a.out, lattice=a.lattice, n=a.n, kernels=a.kernels.split(","),
                 stencils=a.stencils.split(","), q_step=a.q_step, kernel_dir=a.kernel_dir))
