#!/usr/bin/python3
"""The main job's last step: every figure, PNG + SVG, from the data the C++ tools wrote.

    ./build/apps/sphdrp/sphdrp paper --out out --overwrite
    /usr/bin/python3 python/scripts/make_figures.py --data out --out out/figures

Paper figures (2, 3, 4) come from `sphdrp paper`'s files in --data; Figure 6 and the duct's
measured phase speed from `sphdrp duct` directories found under --duct (default: --data).
When there is none, the four Table 1 runs are made first (unless --no-duct-runs):
`sphdrp duct --q Q --out DATA/duct/qQ --overwrite` for Q = 1.02, 2.02, 3.02, 4.02, and one more at
q = 1.02 with two probes on the axis for the measured phase speed (a second or two each);
the designed kernels from --kernels (default data/kernels); the stencil and anisotropy
figures are computed through the bindings. A figure whose data is absent is skipped with a
message. Writes out/figures/index.md (each figure with the command that regenerates it) and,
when out/report.md exists, a "Figures" section in it (replaced on every run).

Exit status: 0 when every figure was written or skipped, 1 when one failed on its data.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import traceback
from pathlib import Path

import _common  # noqa: F401  (finds the sphdrp package)
import sphdrp  # noqa: E402
from sphdrp import figures  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
BEGIN, END = "<!-- sphdrp figures: begin -->", "<!-- sphdrp figures: end -->"

CAPTIONS = {
    "fig2": "Figure 2: kbar dx against k dx, cubic spline, h = 1.02 dx, deviating point marked",
    "fig3": "Figure 3: the same for several h",
    "fig4": "Figure 4: k*dx against q, 1D line and 2D square lattice, peaks and the paper's ranges",
    "fig6": "Figure 6: centre-probe pressure against the exact solution, with the predicted waveform",
    "fig_duct_dispersion": "Duct: measured against theoretical phase speed",
    "fig_stencils": "SPH kernels beside FD stencils: phase and group velocity error against PPW",
    "fig_polar": "2D anisotropy: k*dx and phase speed against direction",
    "fig_design": "Designed kernels: shapes and dispersion curves beside the cubic spline",
}


DUCT_Q = (1.02, 2.02, 3.02, 4.02)


def run_ducts(root: Path, quick: bool = False) -> list[str]:
    """The Table 1 duct runs for Figure 6 (and two axis probes for the measured phase speed),
    through the `sphdrp` executable of this build when known, else through the bindings
    (which give the same files). Returns the commands."""
    import subprocess
    small = ["--length", "1.2", "--height", "0.18"] if quick else []
    jobs = [(f"q{q}", ["--q", repr(q)]) for q in DUCT_Q]
    jobs.append(("q1.02_two_probes", ["--q", "1.02", "--probe", "2,0.15", "--probe", "4,0.15"]
                 if not quick else ["--q", "1.02", "--probe", "0.5,0.09", "--probe", "0.9,0.09"]))
    cli = sphdrp.cli_path()
    cmds = []
    for name, args in jobs:
        out = root / name
        # --overwrite: a directory left without a readable run (no summary.json) is remade whole.
        cmd = ["sphdrp", "duct", *args, *small, "--out", str(out), "--overwrite", "--quiet"]
        cmds.append(" ".join(cmd))
        if cli and Path(cli).is_file():
            p = subprocess.run([cli, *cmd[1:]], capture_output=True, text=True, timeout=1800)
            if p.returncode != 0:
                print(f"make_figures: {' '.join(cmd)} failed: {p.stderr.strip()}", file=sys.stderr)
        elif sphdrp.have_core() and hasattr(sphdrp._core, "duct"):
            kw = {"q": float(args[1])}
            probes = [args[i + 1] for i, x in enumerate(args) if x == "--probe"]
            if probes:
                kw["probe"] = probes
            if quick:
                kw.update(length=1.2, height=0.18)
            sphdrp.duct(out=str(out), overwrite=True, **kw)
        else:
            print("make_figures: no sphdrp executable or duct binding; duct runs skipped")
            return []
        print(f"make_figures: {' '.join(cmd)}")
    return cmds


def fig6_ordering(roots, commands) -> list[str]:
    """Report lines: Figure 6's claim (the error grows with h; h = 1.02 dx is best) against the
    duct runs found, with the analysis' prediction beside each."""
    runs = []
    for r in figures.find_duct_runs(roots):
        try:
            d = figures.load_duct_run(r)
        except (ValueError, KeyError, OSError):
            continue
        if len(d["summary"].get("probes", [])) == 1 and str(d["kernel"]) == "cubic":
            runs.append(d)
    if not runs:
        return []
    by_q = {}
    for d in runs:
        by_q.setdefault(d["q"], d)
    qs = sorted(by_q)
    errs = [by_q[q]["rel_l2_error"] for q in qs]
    increasing = all(a < b for a, b in zip(errs, errs[1:]))
    cmd_for = {}
    for c in commands:
        parts = c.split()
        if "--q" in parts and "--probe" not in parts:
            cmd_for[float(parts[parts.index("--q") + 1])] = c
    lines = ["", "### Figure 6: the duct's centre probe (cubic spline, Table 1)", "",
             "The paper: h = 1.02 dx gives results \"almost the same as the exact results\" and the "
             "error grows with the smoothing length. Measured (rel. L2 error of the centre probe "
             "against the exact pulse; the analysis' predicted waveform against the simulated one):", "",
             "| h/dx | rel_l2_error | prediction_rel_diff | command |", "|---|---|---|---|"]
    for q in qs:
        d = by_q[q]
        e, pr = d["rel_l2_error"], d["prediction_rel_diff"]
        lines.append(f"| {q:g} | {e:.4g} | {pr:.3g} | `{cmd_for.get(q, 'sphdrp duct --q ' + repr(q))}` |"
                     if e is not None and pr is not None else f"| {q:g} | {e} | {pr} | |")
    lines += ["", f"Error strictly increasing with h: {'yes' if increasing else 'no'} "
              f"(the paper's ordering {'holds' if increasing else 'does not hold'})."]
    return lines


def _write(path: Path, text: str) -> None:
    """Atomic: a reader sees the old or the new file, never half of one."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    tmp.replace(path)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--data", default="out", help="directory written by `sphdrp paper --out`")
    p.add_argument("--out", default=None, help="figure directory (default DATA/figures)")
    p.add_argument("--duct", nargs="*", default=None,
                   help="duct output directories or their parents (default: DATA)")
    p.add_argument("--kernels", default=str(REPO / "data" / "kernels"),
                   help="directory of designed kernel files")
    p.add_argument("--no-duct-runs", action="store_true",
                   help="do not run `sphdrp duct` when no duct output is found")
    p.add_argument("--quick", action="store_true",
                   help="coarser computed figures (tests): fewer samples, 10-degree polar step")
    p.add_argument("--only", default=None, help="comma-separated subset of: " + ", ".join(CAPTIONS))
    a = p.parse_args(argv)

    data = Path(a.data)
    out = Path(a.out) if a.out else data / "figures"
    duct = [Path(d) for d in a.duct] if a.duct else [data]
    n = 300 if a.quick else 1500
    duct_cmds = []
    if not a.no_duct_runs and not figures.find_duct_runs(duct) and (a.only is None or any(
            x in a.only for x in ("fig6", "fig_duct_dispersion"))):
        duct_cmds = run_ducts(data / "duct", quick=a.quick)
        duct = [data / "duct"]
    here = "python/scripts"
    jobs = {
        "fig2": (lambda o: figures.make_fig2(data, o), f"{here}/fig2.py --data {data} --out {{out}}"),
        "fig3": (lambda o: figures.make_fig3(data, o), f"{here}/fig3.py --data {data} --out {{out}}"),
        "fig4": (lambda o: figures.make_fig4(data, o), f"{here}/fig4.py --data {data} --out {{out}}"),
        "fig6": (lambda o: figures.make_fig6(duct, o),
                 f"{here}/fig6.py --data {' '.join(map(str, duct))} --out {{out}}"),
        "fig_duct_dispersion": (lambda o: figures.make_fig_duct_dispersion(duct, o),
                                f"{here}/fig_duct_dispersion.py --data {' '.join(map(str, duct))} --out {{out}}"),
        "fig_stencils": (lambda o: figures.make_fig_stencils(o, n=n, q_step=0.05 if a.quick else 0.01,
                                                             kernel_dir=Path(a.kernels)),
                         f"{here}/fig_stencils.py --n {n} --kernel-dir {a.kernels} --out {{out}}"),
        "fig_polar": (lambda o: figures.make_fig_polar(o, step_deg=10.0 if a.quick else 2.0),
                      f"{here}/fig_polar.py --step {10 if a.quick else 2} --out {{out}}"),
        "fig_design": (lambda o: figures.make_fig_design(Path(a.kernels), o),
                       f"{here}/fig_design.py --kernels {a.kernels} --out {{out}}"),
    }
    if a.only:
        wanted = a.only.split(",")
        unknown = [w for w in wanted if w not in jobs]
        if unknown:
            print(f"--only: unknown figure(s) {', '.join(unknown)}; valid: {', '.join(jobs)}",
                  file=sys.stderr)
            return 2
        jobs = {k: v for k, v in jobs.items() if k in wanted}

    written, skipped, failed = {}, {}, {}
    for name, (make, cmd) in jobs.items():
        t0 = time.perf_counter()
        stem = out / name
        try:
            paths = make(stem)
            written[name] = (paths, "/usr/bin/python3 " + cmd.format(out=stem))
            print(f"make_figures: {name}: wrote {', '.join(str(x) for x in paths)} "
                  f"({time.perf_counter() - t0:.1f} s)")
        except figures.Skip as e:
            skipped[name] = str(e)
            print(f"make_figures: {name}: skipped: {e}")
        except Exception as e:  # noqa: BLE001 - report every figure, then fail
            failed[name] = f"{type(e).__name__}: {e}"
            print(f"make_figures: {name}: FAILED: {e}", file=sys.stderr)
            traceback.print_exc()

    out.mkdir(parents=True, exist_ok=True)
    # figures.json keeps every figure's last state, so a partial run (--only) updates its
    # entries and the index still lists them all.
    state_path = out / "figures.json"
    state = json.loads(state_path.read_text()) if state_path.is_file() else {}
    for name, (paths, cmd) in written.items():
        state[name] = {"status": "written", "files": [x.name for x in paths], "command": cmd}
    for name, why in skipped.items():
        state[name] = {"status": "skipped", "reason": why}
    for name, why in failed.items():
        state[name] = {"status": "failed", "reason": why}
    if duct_cmds:
        state["_duct_runs"] = duct_cmds
    _write(state_path, json.dumps(state, indent=2) + "\n")
    order = [n for n in CAPTIONS if n in state]
    lines = ["# sphdrp figures", "",
             "Each figure with the command that regenerates it (PNG and SVG side by side).", ""]
    if state.get("_duct_runs"):
        lines += ["Duct runs made for Figure 6:", ""] + [f"    {c}" for c in state["_duct_runs"]] + [""]
    for name in order:
        e = state[name]
        if e["status"] == "written":
            png = next((f for f in e["files"] if f.endswith(".png")), e["files"][0])
            lines += [f"## {CAPTIONS[name]}", "", f"![{name}]({png})", "", f"    {e['command']}", ""]
    rest = [n for n in order if state[n]["status"] != "written"]
    if rest:
        lines += ["## Not written", ""] + [f"- {n}: {state[n]['status']}: {state[n]['reason']}"
                                           for n in rest] + [""]
    _write(out / "index.md", "\n".join(lines))

    report = data / "report.md"
    if report.is_file():
        rel = out.resolve().relative_to(data.resolve()) if out.resolve().is_relative_to(
            data.resolve()) else out.resolve()
        section = [BEGIN, "## Figures", "",
                   "Written by `python/scripts/make_figures.py`; regenerate one with its command.", ""]
        for name in order:
            e = state[name]
            if e["status"] == "written":
                png = next((f for f in e["files"] if f.endswith(".png")), e["files"][0])
                section += [f"- {CAPTIONS[name]}: [{png}]({rel}/{png})", f"  `{e['command']}`"]
            else:
                section.append(f"- {CAPTIONS[name]}: {e['status']} ({e['reason']})")
        section += fig6_ordering(duct, state.get("_duct_runs", []))
        section += ["", END]
        text = report.read_text()
        if BEGIN in text and END in text:
            text = text[:text.index(BEGIN)] + "\n".join(section) + text[text.index(END) + len(END):]
        else:
            text = text.rstrip("\n") + "\n\n" + "\n".join(section) + "\n"
        _write(report, text)

    print(f"make_figures: {len(written)} written, {len(skipped)} skipped, {len(failed)} failed "
          f"-> {out}/index.md")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
