#!/usr/bin/python3
"""Summary of one bench/run_sweep_bench.sh run: reads the per-round outputs in --dir, writes
the results JSON (--out) and prints a one-screen summary.

Timings are medians over every repetition of every round; the ratio is the NumPy median over
the sphdrp median, and the per-round ratios (same round, same machine load) show its spread.
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
from pathlib import Path

TARGET_MS = 50.0     # issue 2: sweep median wall time on 2 cores
TARGET_RATIO = 10.0  # issue 2: at least 10x faster than the NumPy baseline
TARGET_DIFF = 1e-8   # issue 2: identical k*dx to 1e-8 at every q


def gbench_times(path, name, key="real_time"):
    """Per-repetition times (ms; `key` real_time or cpu_time) of benchmark `name` in a Google
    Benchmark JSON file."""
    data = json.loads(Path(path).read_text())
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
    return [b[key] * scale[b["time_unit"]] for b in data["benchmarks"]
            if b.get("run_type") == "iteration" and b["run_name"] == name], data


def med(xs):
    return statistics.median(xs) if xs else float("nan")


def cpu_model():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def git_commit(root):
    try:
        return subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def build_info(build_dir):
    """Compiler, build type and flags from a CMake cache."""
    info = {}
    try:
        for line in (Path(build_dir) / "CMakeCache.txt").read_text().splitlines():
            for key in ("CMAKE_BUILD_TYPE", "CMAKE_CXX_COMPILER", "CMAKE_CXX_FLAGS_RELEASE"):
                if line.startswith(key + ":"):
                    info[key] = line.split("=", 1)[1]
        cxx = info.get("CMAKE_CXX_COMPILER")
        if cxx:
            info["version"] = subprocess.run([cxx, "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    except (OSError, IndexError, TypeError):
        pass
    return info


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dir", required=True)
    ap.add_argument("--rounds", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--command", default="bench/run_sweep_bench.sh", help="the driver's command line")
    ap.add_argument("--build-dir", help="the CMake build of sphdrp_sweep_bench (for its compiler and flags)")
    args = ap.parse_args()
    d = Path(args.dir)

    cpp2, cpp1, npd, npt, rounds = [], [], [], [], []
    cpu1, npcpu, ntcpu = [], [], []  # CPU times: sphdrp on 1 thread, NumPy (single-threaded here)
    context = {}
    for r in range(1, args.rounds + 1):
        t2, data = gbench_times(d / f"cpp_{r}.json", "BM_Sweep/0/real_time")
        t1, _ = gbench_times(d / f"cpp_{r}.json", "BM_Sweep/1/real_time")
        cpu1 += gbench_times(d / f"cpp_{r}.json", "BM_Sweep/1/real_time", "cpu_time")[0]
        context = data["context"]
        nd = json.loads((d / f"numpy_{r}.json").read_text())
        nt = json.loads((d / f"numpy_tuned_{r}.json").read_text())
        tn, tt = [t * 1e3 for t in nd["times_s"]], [t * 1e3 for t in nt["times_s"]]
        npcpu += [t * 1e3 for t in nd["cpu_s"]]
        ntcpu += [t * 1e3 for t in nt["cpu_s"]]
        cpp2 += t2
        cpp1 += t1
        npd += tn
        npt += tt
        rounds.append({"sphdrp_2t_ms": med(t2), "sphdrp_1t_ms": med(t1), "numpy_ms": med(tn),
                       "numpy_tuned_malloc_ms": med(tt), "ratio": med(tn) / med(t2),
                       "ratio_tuned_malloc": med(tt) / med(t2)})
    n1 = json.loads((d / "numpy_1.json").read_text())
    cmp = n1.get("compare", {})
    dense_t, dense = gbench_times(d / "dense.json", "BM_DenseCurve/1000000/real_time")
    dense_runs = [b for b in dense["benchmarks"] if b.get("run_type") == "iteration"]
    terms = dense_runs[0]["terms"] if dense_runs else float("nan")
    ns_term = med([b["ns_per_sample_term"] for b in dense_runs])  # the counter is in ns already

    s_ms, s1_ms, n_ms, nt_ms = med(cpp2), med(cpp1), med(npd), med(npt)
    result = {
        "issue": "2 (Performance): 2D square lattice, cubic spline, q = 0.5:0.001:5, criterion abs 0.005, theta 0, "
                 "k*dx refined to 1e-10",
        "command": args.command,
        "machine": {"cpu": cpu_model(), "cores": os.cpu_count(),
                    "load_start": (d / "load_start").read_text().split()[:3],
                    "load_end": (d / "load_end").read_text().split()[:3],
                    "gbench_context": {k: context.get(k) for k in
                                       ("date", "num_cpus", "mhz_per_cpu", "library_build_type")}},
        "git_commit": git_commit(Path(__file__).resolve().parent.parent),
        "build": build_info(args.build_dir) if args.build_dir else {},
        "q_values": n1["q_values"],
        "sphdrp": {"threads_2_median_ms": s_ms, "threads_1_median_ms": s1_ms,
                   "threads_2_ms": cpp2, "threads_1_ms": cpp1,
                   "note": "Google Benchmark repetitions (each the mean of its iterations), UseRealTime"},
        "numpy": {"median_ms": n_ms, "times_ms": npd, "numpy": n1["numpy"], "python": n1["python"],
                  "blas": n1["blas"], "scan_step": n1["scan_step"], "block": n1["block"],
                  "env": "OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset for this command only"},
        "numpy_tuned_malloc": {"median_ms": nt_ms, "times_ms": npt,
                               "env": "as numpy, plus MALLOC_MMAP_THRESHOLD_=1073741824 "
                                      "MALLOC_TRIM_THRESHOLD_=4294967296 MALLOC_TOP_PAD_=268435456"},
        "cpu_time_1_thread": {"sphdrp_median_ms": med(cpu1), "numpy_median_ms": med(npcpu),
                              "ratio": med(npcpu) / med(cpu1),
                              "numpy_tuned_malloc_median_ms": med(ntcpu),
                              "ratio_tuned_malloc": med(ntcpu) / med(cpu1),
                              "note": "CPU time of one thread each: less sensitive to other load than wall time"},
        "ratio_numpy_over_sphdrp": n_ms / s_ms,
        "ratio_numpy_tuned_malloc_over_sphdrp": nt_ms / s_ms,
        "rounds": rounds,
        "agreement": cmp,
        "dense_curve": {"samples": 1_000_000, "q": 4.02, "terms": terms, "median_ms": med(dense_t),
                        "ns_per_sample_per_term": ns_term},
        "targets": {"sweep_median_ms_max": TARGET_MS, "ratio_min": TARGET_RATIO, "kstar_diff_max": TARGET_DIFF},
    }
    result["targets"]["met"] = {
        "sweep_time": s_ms <= TARGET_MS,
        "ratio": result["ratio_numpy_over_sphdrp"] >= TARGET_RATIO,
        "ratio_vs_tuned_malloc": result["ratio_numpy_tuned_malloc_over_sphdrp"] >= TARGET_RATIO,
        "agreement": cmp.get("max_abs_diff", float("inf")) <= TARGET_DIFF,
    }
    Path(args.out).write_text(json.dumps(result, indent=2) + "\n")

    per = [x["ratio"] for x in rounds]
    pert = [x["ratio_tuned_malloc"] for x in rounds]
    ok = lambda b: "met" if b else "MISSED"  # noqa: E731
    met = result["targets"]["met"]
    print(f"sphdrp sweep benchmark  ({result['q_values']} q values, {cpu_model()}, {os.cpu_count()} cores,"
          f" load {' '.join(result['machine']['load_start'])} -> {' '.join(result['machine']['load_end'])})")
    print(f"  sphdrp, 2 threads     median {s_ms:8.3f} ms   ({len(cpp2)} repetitions)   target <= {TARGET_MS:g} ms:"
          f" {ok(met['sweep_time'])}")
    print(f"  sphdrp, 1 thread      median {s1_ms:8.3f} ms")
    print(f"  NumPy baseline        median {n_ms:8.3f} ms   ({len(npd)} runs)   ratio {n_ms / s_ms:6.1f}x"
          f" (per round {min(per):.1f}-{max(per):.1f}x)   target >= {TARGET_RATIO:g}x: {ok(met['ratio'])}")
    print(f"  NumPy, tuned malloc   median {nt_ms:8.3f} ms   ({len(npt)} runs)   ratio {nt_ms / s_ms:6.1f}x"
          f" (per round {min(pert):.1f}-{max(pert):.1f}x)   target >= {TARGET_RATIO:g}x:"
          f" {ok(met['ratio_vs_tuned_malloc'])}")
    print(f"  CPU time, 1 thread    sphdrp {med(cpu1):.3f} ms; NumPy {med(npcpu):.3f} ms ({med(npcpu) / med(cpu1):.1f}x),"
          f" tuned malloc {med(ntcpu):.3f} ms ({med(ntcpu) / med(cpu1):.1f}x)")
    print(f"  k*dx agreement        max |diff| {cmp.get('max_abs_diff', float('nan')):.3g} at q ="
          f" {cmp.get('q_at_max', float('nan')):.4g}; {cmp.get('n_over_1e-8', '?')} q differ by > 1e-8"
          f"   target <= 1e-8: {ok(met['agreement'])}")
    print(f"  dense curve           {med(dense_t):.3f} ms for 10^6 samples x {terms:g} terms ="
          f" {ns_term:.3f} ns per sample per term")
    print(f"  NumPy {n1['numpy']} (BLAS: {n1['blas']}), scan step {n1['scan_step']:g}, block {n1['block']}")
    print(f"  results: {args.out}")


if __name__ == "__main__":
    main()
