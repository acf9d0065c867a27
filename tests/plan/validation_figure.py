#!/usr/bin/python3
"""Error against wall time on the duct for the cubic spline, quintic spline, Wendland C2 and a
designed kernels across several dx (issue 6, item 4): the semi-discrete design
tests/plan/data/designed_phase3e-4_R3.1.json and the fully discrete data/kernels/drp_square_leapfrog.json: for each kernel, `sphdrp plan --kernels K
--validate N` picks N settings along that kernel's own Pareto front, runs each on the duct and
records predicted and measured phase error and wall time. Writes <out>/plan_validation.json,
<out>/plan_validation.csv and <out>/plan_error_vs_wall.png.

usage: /usr/bin/python3 tests/plan/validation_figure.py SPHDRP_BINARY OUT_DIR
"""
import csv
import io
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DESIGNED = os.path.join(HERE, "data", "designed_phase3e-4_R3.1.json")
LEAPFROG = os.path.join(HERE, "..", "..", "data", "kernels", "drp_square_leapfrog.json")
PROBLEM = ["--fmax", "1000", "--c0", "340", "--distance", "17", "--max-phase-error", "0.1"]
KERNELS = ["cubic", "quintic", "wendland_c2", DESIGNED, os.path.normpath(LEAPFROG)]


def main():
    binary, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    rows = []
    for kernel in KERNELS:
        # Uncorrected variants only: the README's validation table (corrected ones validate too, with the
        # duct's --correction first-moment).
        cmd = [binary, "plan", *PROBLEM, "--kernels", kernel, "--correction", "none", "--validate", "4",
               "--validate-max-wall", "25", "--format", "csv"]
        text = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        body = "\n".join(line for line in text.splitlines() if not line.startswith("#"))
        for r in csv.DictReader(io.StringIO(body)):
            if r["kernel"].endswith("+first-moment"):
                continue
            r["command"] = " ".join(cmd)
            rows.append(r)
    with open(os.path.join(out, "plan_validation.json"), "w") as f:
        json.dump(rows, f, indent=1)
    with open(os.path.join(out, "plan_validation.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    colours = {}
    for r in rows:
        k = r["kernel"]
        c = colours.setdefault(k, f"C{len(colours)}")
        ax.loglog(float(r["measured_wall_s"]), float(r["measured_error"]), "o", color=c)
        ax.loglog(float(r["predicted_wall_s"]), float(r["predicted_error"]), "x", color=c)
    for k, c in colours.items():
        ax.plot([], [], "o", color=c, label=k)
    ax.plot([], [], "ko", label="measured (duct)")
    ax.plot([], [], "kx", label="predicted (plan)")
    ax.axhline(0.1, color="grey", lw=0.8, ls="--")
    ax.set_xlabel("wall time (s, one thread)")
    ax.set_ylabel("phase error over 50 wavelengths at <= 1 kHz (rad)")
    ax.set_title("What accuracy costs: 2D duct, 17 m, f_max 1 kHz")
    ax.legend(fontsize=8)
    fig.tight_layout()
    ax.set_xscale("log")
    fig.savefig(os.path.join(out, "plan_error_vs_wall.png"), dpi=130)
    print(os.path.join(out, "plan_error_vs_wall.png"))


if __name__ == "__main__":
    main()
