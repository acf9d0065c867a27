#!/usr/bin/python3
"""NumPy baseline for the sweep benchmark (issue 2, "Performance").

The same sweep as bench/sweep_bench.cpp's BM_Sweep, written the way a user fluent in NumPy
would write it without sphdrp:

* Cubic spline M4 (Monaghan 1992), 2D normalisation sigma = 10/(7 pi), square lattice, dx = 1,
  particle volume 1, h = q: the SPH gradient weights are (Eq. 3 / Eq. 8 of the paper)
      w_j = V grad_i W_ij = -(sigma / q^3) w'(r_j / q) o_j / r_j.
* Along x the symbol is a sine series (Eq. 20):  kbar dx = sum_m c_m sin(m k dx),
      c_m(q) = 2 b_m(q),   b_m(q) = sum over offsets with o_x = m of the x-weights,
  the factor 2 merging the mirrored offsets o_x = -m. All q at once: one matrix product
  C = 2 W P with W (q x offsets) the x-weights and P (offsets x m) the indicator o_x = m.
* Deviating point, criterion abs: the smallest k dx with |kbar dx - k dx| > tol (Tam & Webb
  1993, tol 0.005). A vectorised scan on the grid k dx = j * step (blocks of grid points, all
  still-unresolved q at once, one matrix product per block) brackets the first failing grid
  point; a vectorised safeguarded Newton iteration (bisection whenever the Newton step leaves
  the bracket) refines every bracket to 1e-10 or better. q that never fail up to pi get pi.
  A failure window narrower than the scan step can be stepped over: sphdrp's scan cannot
  (its steps are bounded by the symbol's derivative bounds). --scan-step sets the step.

Usage: /usr/bin/python3 bench/sweep_numpy.py [--repeat N] [--scan-step S] [--block B]
           [--compare sphdrp_kstar.csv] [--json-out FILE] [--kstar-out FILE]
"""

import argparse
import json
import math
import platform
import statistics
import sys
import time

import numpy as np

SIGMA_2D = 10.0 / (7.0 * math.pi)  # Monaghan (1992), 2D cubic spline
KAPPA = 2.0                        # support radius 2h


def cubic_dwdq(s):
    """dw/dq of the M4 shape 1 - 1.5 s^2 + 0.75 s^3 (s < 1), (2 - s)^3 / 4 (s < 2), written in
    truncated powers: w'(s) = 3 (1 - s)_+^2 - 0.75 (2 - s)_+^2 (two clips, no branches)."""
    a = np.maximum(2.0 - s, 0.0)
    b = np.maximum(1.0 - s, 0.0)
    return 3.0 * (b * b) - 0.75 * (a * a)


def sweep_grid(q_min, q_max, q_step):
    """q_min + i q_step, i = 0..n, q <= q_max (1e-9 slack), q <= 1/kappa dropped (no neighbour)."""
    n = int(math.floor((q_max - q_min) / q_step + 1e-9)) + 1
    q = q_min + np.arange(n, dtype=np.float64) * q_step
    return q[q > (1.0 / KAPPA) * (1.0 + 1e-15)]


def sine_coefficients(q):
    """m = 1..M and C[i, m-1] = c_m(q_i), the sine-series coefficients along x.

    Offsets (m, +-o_y) share r and the x-weight, so only o_x = m > 0, o_y >= 0 are kept with
    multiplicity 2 for o_y > 0; the constant factors m / r go into the indicator matrix:
        c_m(q) = -2 sigma / q^3 sum_n w'(r_n / q) P[n, m],  P[n, m] = mult_n m / r_n [o_x,n = m].
    """
    R = KAPPA * float(q.max())
    n = int(math.ceil(R)) + 1
    ox, oy = np.meshgrid(np.arange(1, n + 1), np.arange(0, n + 1), indexing="ij")
    ox, oy = ox.ravel().astype(np.float64), oy.ravel().astype(np.float64)
    r = np.hypot(ox, oy)
    keep = r < R
    ox, oy, r = ox[keep], oy[keep], r[keep]
    mult = np.where(oy > 0.0, 2.0, 1.0)
    M = int(ox.max())
    m = np.arange(1, M + 1, dtype=np.float64)
    P = (ox[:, None] == m[None, :]) * (mult * ox / r)[:, None]             # offsets x m
    dw = cubic_dwdq(r[None, :] / q[:, None])                               # q x offsets, 0 outside
    return m, (-2.0 * SIGMA_2D / q**3)[:, None] * (dw @ P)


def kstar_abs(m, C, tol=0.005, step=1e-3, block=64, xtol=1e-10, kdx_max=math.pi):
    """k*dx for every row of C (criterion abs) and a flag 'found' (False: holds up to kdx_max)."""
    nq = C.shape[0]
    a = np.full(nq, np.nan)
    b = np.full(nq, np.nan)
    nsteps = int(math.ceil(kdx_max / step - 1e-12))
    active = np.arange(nq)
    j0 = 1
    while active.size and j0 <= nsteps:
        j = np.arange(j0, min(j0 + block, nsteps + 1))
        x = np.minimum(j * step, kdx_max)
        F = C[active] @ np.sin(np.outer(m, x)) - x[None, :]
        fail = np.abs(F) > tol
        hit = fail.any(axis=1)
        if hit.any():
            first = fail[hit].argmax(axis=1)
            rows = active[hit]
            b[rows] = x[first]
            a[rows] = (j[first] - 1) * step
            active = active[~hit]
        j0 += block
    found = ~np.isnan(b)
    kstar = np.full(nq, kdx_max)
    if not found.any():
        return kstar, found

    # Safeguarded Newton on g(x) = sgn * (kbar(x) - x) - tol, g(lo) <= 0 < g(hi).
    rows = np.nonzero(found)[0]
    Cr, lo, hi = C[rows], a[rows], b[rows]

    def f_and_df(x):
        mx = np.outer(x, m)
        return (Cr * np.sin(mx)).sum(1) - x, (Cr * m * np.cos(mx)).sum(1) - 1.0

    fb, _ = f_and_df(hi)
    sgn = np.sign(fb)
    x = 0.5 * (lo + hi)
    done = np.zeros(rows.size, dtype=bool)
    for _ in range(100):
        f, df = f_and_df(x)
        g, dg = sgn * f - tol, sgn * df
        pos = g > 0.0
        hi = np.where(pos, x, hi)
        lo = np.where(pos, lo, x)
        with np.errstate(divide="ignore", invalid="ignore"):
            xn = x - g / dg
        bad = ~np.isfinite(xn) | (xn <= lo) | (xn >= hi)
        xn = np.where(bad, 0.5 * (lo + hi), xn)
        done |= (np.abs(xn - x) < 0.01 * xtol) | (hi - lo < xtol)
        x = np.where(done, x, xn)
        if done.all():
            break
    kstar[rows] = x
    return kstar, found


def run_sweep(q_min, q_max, q_step, tol, step, block):
    q = sweep_grid(q_min, q_max, q_step)
    m, C = sine_coefficients(q)
    k, found = kstar_abs(m, C, tol=tol, step=step, block=block)
    return q, k, found


def blas_name():
    try:
        cfg = np.show_config(mode="dicts")  # numpy >= 1.25
        return json.dumps(cfg.get("Build Dependencies", {}).get("blas", {}))
    except TypeError:
        pass
    try:
        info = np.__config__.get_info("blas_opt_info")
        return ",".join(info.get("libraries", [])) or "unknown"
    except Exception:  # pragma: no cover
        return "unknown"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--q-min", type=float, default=0.5)
    ap.add_argument("--q-max", type=float, default=5.0)
    ap.add_argument("--q-step", type=float, default=0.001)
    ap.add_argument("--tol", type=float, default=0.005)
    ap.add_argument("--scan-step", type=float, default=1e-3, help="k dx grid step of the bracketing scan")
    ap.add_argument("--block", type=int, default=64, help="grid points per vectorised scan block")
    ap.add_argument("--repeat", type=int, default=21)
    ap.add_argument("--compare", help="sphdrp's q,kstar_dx,status CSV (sphdrp_sweep_bench --dump-kstar)")
    ap.add_argument("--json-out")
    ap.add_argument("--kstar-out")
    args = ap.parse_args()
    for name in ("scan_step", "q_step", "tol"):
        v = getattr(args, name)
        if not (math.isfinite(v) and v > 0):
            sys.exit(f"--{name.replace('_', '-')}: {v} must be finite and > 0")
    if args.repeat < 1 or args.block < 1:
        sys.exit("--repeat, --block: must be >= 1")

    run = lambda: run_sweep(args.q_min, args.q_max, args.q_step, args.tol, args.scan_step, args.block)  # noqa: E731
    q, k, found = run()  # warm-up (and the result compared below)
    times, cpu = [], []
    for _ in range(args.repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        run()
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)

    out = {
        "implementation": "numpy",
        "python": platform.python_version(),
        "numpy": np.__version__,
        "blas": blas_name(),
        "q_values": int(q.size),
        "scan_step": args.scan_step,
        "block": args.block,
        "repeat": args.repeat,
        "times_s": times,
        "median_s": statistics.median(times),
        "min_s": min(times),
        "cpu_s": cpu,
        "cpu_median_s": statistics.median(cpu),
        "found": int(found.sum()),
    }
    if args.kstar_out:
        with open(args.kstar_out, "w") as fh:
            fh.write("q,kstar_dx\n")
            for qi, ki in zip(q, k):
                fh.write(f"{qi:.17g},{ki:.17g}\n")
    if args.compare:
        ref = np.genfromtxt(args.compare, delimiter=",", names=True, dtype=None, encoding="utf-8")
        rq, rk = np.asarray(ref["q"], float), np.asarray(ref["kstar_dx"], float)
        if rq.size != q.size or np.max(np.abs(rq - q)) > 1e-12:
            sys.exit(f"--compare: q grids differ ({rq.size} vs {q.size} values)")
        diff = np.abs(rk - k)
        worst = np.argsort(diff)[::-1][:10]
        out["compare"] = {
            "max_abs_diff": float(diff.max()),
            "q_at_max": float(q[diff.argmax()]),
            "n_over_1e-8": int((diff > 1e-8).sum()),
            "worst": [{"q": float(q[i]), "sphdrp": float(rk[i]), "numpy": float(k[i]), "diff": float(diff[i])}
                      for i in worst if diff[i] > 1e-8],
        }
    text = json.dumps(out, indent=2)
    if args.json_out:
        with open(args.json_out, "w") as fh:
            fh.write(text + "\n")
    else:
        print(text)


if __name__ == "__main__":
    main()
