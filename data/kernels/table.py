#!/usr/bin/python3
"""Prints the README comparison table of data/kernels (issue 3) from the `sphdrp` command line.

Usage: data/kernels/table.py [path/to/sphdrp]

Every number comes from a `sphdrp kstar` / `sphdrp sweep` / `sphdrp stability` call (printed with
--show-commands): k*dx is the abs criterion (tol 0.005) in the acoustic form, minimised over all
directions on 2D lattices; "phase" is k*dx under |kbar/k - 1| <= 1e-3; max|Ghat| dx is the largest
symbol magnitude over the Brillouin zone (it bounds the stable time step). Built-in kernels are
shown at q = 1.02 (the paper's case) and at the best q of a sweep q = 0.5..5 step 0.01 along x.
"""
import json
import math
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
sphdrp = next((a for a in sys.argv[1:] if not a.startswith("--")), os.path.join(here, "..", "..", "build", "apps", "sphdrp", "sphdrp"))
show = "--show-commands" in sys.argv


def run(args):
    cmd = [sphdrp] + args + ["--format", "json"]
    if show:
        print("#", " ".join(["sphdrp"] + args), file=sys.stderr)
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def select(sel, lattice):
    dim = "1" if lattice == "line" else "2"
    return sel + ["--dim", dim, "--lattice", lattice]


def kstar(sel, lattice, criterion="abs", tol="0.005"):
    extra = [] if lattice == "line" else ["--all-directions"]
    return run(["kstar"] + select(sel, lattice) + ["--form", "acoustic", "--criterion", criterion, "--tol", tol] + extra)


def best_q(kernel, lattice):
    d = run(["sweep", "--kernel", kernel] + select([], lattice) + ["--q-min", "0.5", "--q-max", "5", "--q-step", "0.01"])
    pts = d.get("points") or d.get("rows") or d.get("sweep")
    best = max(pts, key=lambda p: p["kstar_dx"])
    return best["q"]


def row(label, sel, lattice, radius, q):
    a = kstar(sel, lattice)
    p = kstar(sel, lattice, "phase", "1e-3")
    s = run(["stability"] + select(sel, lattice))
    nb = a.get("neighbours", s.get("neighbours", ""))
    print(f"| {label} | {lattice} | {radius} | {q} | {a['kstar_dx']:.3f} | {2 * math.pi / a['kstar_dx']:.2f} | "
          f"{p['kstar_dx']:.3f} | {nb} | {s['max_symbol_norm']:.3f} |")


print("| kernel | lattice | R (dx) | q | k*dx abs 0.005 | PPW | k*dx phase 1e-3 | neighbours | max abs(Ghat) dx |")
print("|---|---|---|---|---|---|---|---|---|")
for name in ["drp_line_abs", "drp_line_phase", "drp_line_abs_robust2", "drp_square_abs", "drp_square_phase",
             "drp_square_abs_robust2", "drp_hex_abs"]:
    path = os.path.join(here, name + ".json")
    f = json.load(open(path))
    rel = os.path.relpath(path)
    row(f"`{name}`", ["--kernel", rel], f["design"]["lattice"], f["design"]["radius"], f["design"]["q"])
for lattice in ["line", "square"]:
    row("cubic (paper)", ["--kernel", "cubic", "--q", "1.02"], lattice, 2 * 1.02, 1.02)
    for k, kappa in [("quintic", 3), ("wendland_c2", 2), ("wendland_c4", 2), ("wendland_c6", 2)]:
        q = best_q(k, lattice)
        row(f"{k} (best q)", ["--kernel", k, "--q", f"{q:g}"], lattice, round(kappa * q, 4), q)
    for st, n in [("drp_tam7", 3), ("bb_fdo11p", 5)]:
        row(f"stencil {st}", ["--stencil", st], lattice, n, "-")
