#!/usr/bin/python3
"""Which kernel and h/dx resolve best: `sphdrp rank` on the square, hexagonal and cubic lattices.
k*dx (minimum over directions, acoustic form) against q = h/dx for every built-in kernel, one
panel per lattice and criterion; each kernel's best q marked, its robustness band (k*dx within
5 % of the best) drawn as a bar under the curve. Computed through the bindings (sphdrp.rank);
the ranking tables are written as CSV beside. With --data DIR, DIR/rank_<lattice>.json
(`sphdrp rank --lattice L --curves --format json --out DIR/rank_L.json`) is read instead.

    /usr/bin/python3 python/scripts/fig_rank.py --out docs/figures/fig_rank
"""
import json
import sys
from pathlib import Path

from _common import parser

import numpy as np

import sphdrp
from sphdrp import style

LATTICES = ("square", "hex", "cubic")


def make_fig_rank(out: Path, *, lattices=LATTICES, criteria=("abs", "phase", "group"), q_min: float = 0.6,
                  q_max: float = 2.5, q_step: float = 0.02, band: float = 5.0, tol: float = 0.005,
                  min_neighbours: int = 0, data: Path | None = None) -> list[Path]:
    fig, axes = style.new_figure(len(lattices), len(criteria), figsize=(4.0 * len(criteria), 3.0 * len(lattices)),
                                 sharex=True)
    written = []
    for i, lattice in enumerate(lattices):
        if data is not None and (Path(data) / f"rank_{lattice}.json").is_file():
            doc = json.loads((Path(data) / f"rank_{lattice}.json").read_text())
            table = doc["ranking"]
            r = {"curves": doc["curves"], "ranking": {c: [row[c] if row[c] is not None else float("nan")
                                                          for row in table] for c in table[0]}}
        else:
            r = sphdrp.rank(lattice=lattice, criteria=list(criteria), q_min=q_min, q_max=q_max, q_step=q_step,
                            band=band, tol=tol, min_neighbours=min_neighbours, curves=True)
        kernels = []
        for c in r["curves"]:
            if c["kernel"] not in kernels:
                kernels.append(c["kernel"])
        rows = r["ranking"]
        for j, criterion in enumerate(criteria):
            ax = axes[i][j]
            for k, kernel in enumerate(kernels):
                curve = next(c for c in r["curves"] if c["kernel"] == kernel and c["criterion"] == criterion)
                colour = style.color(k)
                ax.plot(curve["q"], curve["kstar_dx"], color=colour, lw=1.2, label=kernel)
                at = [n for n in range(len(rows["kernel"]))
                      if rows["kernel"][n] == kernel and rows["criterion"][n] == criterion]
                if not at or not np.isfinite(float(rows["q"][at[0]])):
                    continue
                n = at[0]
                ax.plot([rows["q"][n]], [rows["kstar_dx"][n]], "o", color=colour, ms=4)
                ax.plot([rows["band_q_min"][n], rows["band_q_max"][n]], [-0.02 - 0.025 * k] * 2, color=colour,
                        lw=3, solid_capstyle="butt", marker="|", ms=6)
            best = [n for n in range(len(rows["kernel"])) if rows["criterion"][n] == criterion and rows["rank"][n] == 1]
            title = f"{lattice}, {criterion}"
            if best:
                n = best[0]
                title += f": {rows['kernel'][n]} at q = {rows['q'][n]:g} ({rows['ppw'][n]:.3g} PPW)"
            ax.set_title(title)
            if i == len(lattices) - 1:
                ax.set_xlabel("q = h/dx")
            if j == 0:
                ax.set_ylabel("k*dx (min over directions)")
        csv = Path(out).parent / f"{Path(out).name}_{lattice}.csv"
        csv.parent.mkdir(parents=True, exist_ok=True)
        cols = list(rows.keys()) if isinstance(rows, dict) else []
        with open(csv, "w") as f:
            f.write(f"# fig_rank: sphdrp rank --lattice {lattice} --q-min {q_min:g} --q-max {q_max:g} "
                    f"--q-step {q_step:g} --band {band:g} --tol {tol:g}\n")
            f.write(",".join(cols) + "\n")
            for n in range(len(rows[cols[0]])):
                f.write(",".join("" if (isinstance(rows[c][n], float) and not np.isfinite(rows[c][n]))
                                 else str(rows[c][n]) for c in cols) + "\n")
        written.append(csv)
    axes[0][0].legend(loc="upper right", ncol=1)
    fig.suptitle(f"sphdrp rank: k*dx against q, acoustic form, tol {tol:g}; best q (dot) and the band within "
                 f"{band:g} % of it (bars)")
    return style.save(fig, out) + written


if __name__ == "__main__":
    p = parser(__doc__.splitlines()[0], "out/figures/fig_rank")
    p.add_argument("--q-min", type=float, default=0.6)
    p.add_argument("--q-max", type=float, default=2.5)
    p.add_argument("--q-step", type=float, default=0.02)
    p.add_argument("--band", type=float, default=5.0, help="robustness band, percent of the best k*dx")
    p.add_argument("--lattices", default=",".join(LATTICES))
    p.add_argument("--data", default=None, help="read DIR/rank_<lattice>.json (sphdrp rank --curves --format json)")
    a = p.parse_args()
    for path in make_fig_rank(Path(a.out), lattices=a.lattices.split(","), q_min=a.q_min, q_max=a.q_max,
                              q_step=a.q_step, band=a.band, data=a.data):
        print(f"wrote {path}")
    sys.exit(0)
