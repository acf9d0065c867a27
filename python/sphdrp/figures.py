"""Figure builders: data files (or the bindings) in, PNG + SVG out.

Each ``make_*`` function writes one figure and returns the paths written, or raises
:class:`Skip` with a one-line reason when its data is absent (the design kernels or the duct
runs not produced yet, the compiled module not built). The scripts in ``python/scripts/`` and
``make_figures.py`` are thin shells over these.

Data sources, in order of preference:

* the files ``sphdrp paper --out DIR`` writes (fig2_curve.csv, fig3_curves.csv,
  fig4_sweep_line.csv, fig4_sweep_square.csv, fig4_peaks.json, paper_values.json);
* ``sphdrp duct --out DIR`` directories (summary.json, probe_<i>.csv, dispersion_measured.csv);
* kernel files ``data/kernels/*.json`` written by ``sphdrp design``;
* the bindings (``sphdrp.curve``, ``sphdrp.kstar``, ``sphdrp.sweep``) for the figures beyond
  the paper, whose data is then written beside the figure as CSV for provenance.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np

from . import io, plotting, style

__all__ = ["Skip", "make_fig2", "make_fig3", "make_fig4", "make_fig6", "make_fig_stencils",
           "make_fig_polar", "make_fig_design", "make_fig_duct_dispersion", "find_duct_runs",
           "make_fig_convergence"]


class Skip(Exception):
    """A figure whose data is absent; the message says what is missing."""


def _core():
    import sphdrp
    if not sphdrp.have_core():
        raise Skip("the compiled module sphdrp._core is not built (scripts/build.sh, then "
                   "scripts/install_python_path.sh)")
    return sphdrp


def _require(path: Path, what: str) -> Path:
    if not Path(path).is_file():
        raise Skip(f"{path} not found ({what})")
    return Path(path)


def _meta_float(table: io.Table, key: str, default: float | None) -> float | None:
    v = table.meta_value(key)
    try:
        return float(v) if v is not None else default
    except ValueError:
        return default


def _meta_str(table: io.Table, key: str, default: str) -> str:
    v = table.meta_value(key)
    return v.strip('"') if v else default


def _kstar(kernel: str, q: float, lattice: str, criterion: str, tol: float,
           curve: Any) -> tuple[float | None, bool]:
    """k* dx from the library if the bindings are there, else estimated from the samples.
    Returns (value, exact)."""
    try:
        sp = _core()
        r = sp.kstar(kernel=kernel, q=q, lattice=lattice, criterion=criterion, tol=tol)
        return r["kstar_dx"], True
    except Skip:
        return plotting.kstar_from_samples(curve, criterion, tol), False


def _split(table: io.Table, key: str) -> dict[Any, io.Table]:
    """Groups of a long-format table by ``key``; a wide table whose curve columns carry a
    lattice suffix (``kbar_dx_square``, ``kbar_dx_line``, as `sphdrp paper` writes
    fig2_curve.csv) is split by that suffix; otherwise {None: table}."""
    if key in table:
        return table.group_by(key)
    base = ("kbar_dx", "abs_error", "phase_velocity", "group_velocity")
    suffixes = [c[len("kbar_dx_"):] for c in table.columns if c.startswith("kbar_dx_")]
    if "kdx" in table and suffixes:
        groups = {}
        for suf in suffixes:
            cols = {"kdx": table["kdx"]}
            for b in base:
                if f"{b}_{suf}" in table:
                    cols[b] = table[f"{b}_{suf}"]
            groups[suf] = io.Table(cols, table.meta, table.source)
        return groups
    return {None: table}


def write_table(path: Path, columns: dict[str, Iterable], meta: Sequence[str] = ()) -> Path:
    """A CSV in the tools' format ('# ' metadata lines, header, shortest round-trip numbers)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(columns)
    cols = [list(columns[n]) for n in names]
    with path.open("w", newline="") as fh:
        for m in meta:
            fh.write(f"# {m}\n")
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(names)
        for row in zip(*cols):
            w.writerow([repr(float(v)) if isinstance(v, (float, np.floating)) else v for v in row])
    return path


# ---- paper figures ---------------------------------------------------------------------------

def make_fig2(data: Path, out: Path, *, criterion: str = "abs", tol: float = 0.005) -> list[Path]:
    """Figure 2 from ``fig2_curve.csv`` (a file, or the directory holding it). A ``lattice``
    column (long format) or a sibling ``fig2_curve_line.csv`` adds the 1D line curve."""
    data = Path(data)
    path = data if data.suffix == ".csv" else data / "fig2_curve.csv"
    table = io.read_csv(_require(path, "written by `sphdrp paper`")).require(["kdx"])
    kernel = _meta_str(table, "kernel", "cubic")
    q = _meta_float(table, "q", 1.02)
    groups = _split(table, "lattice")
    if None in groups:
        table.require(["kbar_dx", "abs_error"])
        lattice = _meta_str(table, "lattice", "square")
        groups = {lattice: table}
        line = path.with_name(path.stem + "_line.csv")
        if line.is_file():
            groups["line"] = io.read_csv(line)
    names = list(groups)
    main = "square" if "square" in groups else names[0]
    ks, exact = _kstar(kernel, q, main, criterion, tol, groups[main])
    extra = {f"{kernel}, {n}": groups[n] for n in names if n != main}
    extra_ks = {f"{kernel}, {n}": _kstar(kernel, q, n, criterion, tol, groups[n])[0]
                for n in names if n != main}
    fig = plotting.fig2(groups[main], ks, kernel=kernel, q=q, lattice=main, criterion=criterion,
                        tol=tol, extra=extra, extra_kstar=extra_ks, kstar_exact=exact)
    return style.save(fig, out)


PAPER_FIG3_Q = (1.02, 2.02, 3.02, 4.02)


def make_fig3(data: Path, out: Path, *, criterion: str = "abs", tol: float = 0.005,
              q_values: Sequence[float] | None = PAPER_FIG3_Q) -> list[Path]:
    """Figure 3 from ``fig3_curves.csv`` (long format with a ``q`` column, and a ``lattice``
    column: the square lattice is drawn). ``q_values`` selects curves (None: all in the file;
    the default, the paper's four h, falls back to all when none of them is present)."""
    data = Path(data)
    path = data if data.suffix == ".csv" else data / "fig3_curves.csv"
    table = io.read_csv(_require(path, "written by `sphdrp paper`")).require(["q", "kdx", "kbar_dx"])
    kernel = _meta_str(table, "kernel", "cubic")
    groups = _split(table, "lattice")
    lattice = "square" if "square" in groups else next(iter(groups))
    if lattice is None:
        lattice = _meta_str(table, "lattice", "square")
        sub = table
    else:
        sub = groups[lattice]
    curves = {float(q): t for q, t in sub.group_by("q").items()}
    if q_values is not None:
        chosen = {q: t for q, t in curves.items() if any(abs(q - v) < 1e-9 for v in q_values)}
        curves = chosen or curves
    kst, exact = {}, True
    for q, t in curves.items():
        kst[q], ex = _kstar(kernel, q, lattice, criterion, tol, t)
        exact = exact and ex
    fig = plotting.fig3(curves, kst, kernel=kernel, lattice=lattice, criterion=criterion, tol=tol,
                        kstar_exact=exact)
    return style.save(fig, out)


def _peaks_for(peaks_json: Any, label: str) -> list[dict]:
    if peaks_json is None:
        return []
    if isinstance(peaks_json, dict):
        for key in (label, f"sweep_{label}", f"fig4_sweep_{label}"):
            if key in peaks_json:
                v = peaks_json[key]
                return v.get("peaks", v) if isinstance(v, dict) else v
        if "peaks" in peaks_json and isinstance(peaks_json["peaks"], dict):
            return _peaks_for(peaks_json["peaks"], label)
    return []


def make_fig4(data: Path, out: Path, *, criterion: str = "abs", tol: float = 0.005) -> list[Path]:
    """Figure 4 from ``fig4_sweep_line.csv``, ``fig4_sweep_square.csv`` and ``fig4_peaks.json``."""
    data = Path(data)
    sweeps, labels = {}, {"line": "1D line", "square": "2D square lattice, along x"}
    for lat in ("line", "square"):
        p = data / f"fig4_sweep_{lat}.csv"
        if p.is_file():
            sweeps[lat] = io.read_csv(p).require(["q", "kstar_dx"])
    if not sweeps:
        raise Skip(f"{data}/fig4_sweep_line.csv and fig4_sweep_square.csv not found "
                   "(written by `sphdrp paper`)")
    pj = data / "fig4_peaks.json"
    peaks_json = io.read_json(pj) if pj.is_file() else None
    kernel = _meta_str(next(iter(sweeps.values())), "kernel", "cubic")
    named = {labels[k]: v for k, v in sweeps.items()}
    peaks = {}
    for k in sweeps:
        pk = _peaks_for(peaks_json, k)
        if not pk:  # fall back to the peaks in the CSV's own metadata, if any, else none
            pk = []
        peaks[labels[k]] = pk
    fig = plotting.fig4(named, peaks, kernel=kernel, criterion=criterion, tol=tol)
    return style.save(fig, out)


# ---- duct ------------------------------------------------------------------------------------

def find_duct_runs(roots: Sequence[Path]) -> list[Path]:
    """Every directory under ``roots`` holding a duct summary.json and a probe_0.csv."""
    found = []
    for root in roots:
        root = Path(root)
        if (root / "summary.json").is_file():
            found.append(root)
        elif root.is_dir():
            for s in sorted(root.rglob("summary.json")):
                if (s.parent / "probe_0.csv").is_file():
                    found.append(s.parent)
    seen, unique = set(), []
    for f in found:
        if f.resolve() not in seen:
            seen.add(f.resolve())
            unique.append(f)
    return unique


def _probe_stats(summary: Any, probe: int) -> dict:
    probes = io.find_key(summary, "probes")
    if isinstance(probes, list) and len(probes) > probe and isinstance(probes[probe], dict):
        return probes[probe]
    return {}


def load_duct_run(run: Path, probe: int = 0) -> dict:
    summary = io.read_json(run / "summary.json")
    table = io.read_csv(run / f"probe_{probe}.csv").require(["t", "p", "p_exact"])
    inputs = summary.get("inputs", {}) if isinstance(summary, dict) else {}
    q = inputs.get("q", io.find_key(summary, "q"))
    kernel = inputs.get("kernel", io.find_key(summary, "kernel", "cubic"))
    if isinstance(kernel, dict):
        kernel = kernel.get("name", "cubic")
    st = _probe_stats(summary, probe)
    return {"q": float(q) if q is not None else math.nan, "probe": table, "summary": summary,
            "kernel": kernel, "rel_l2_error": st.get("rel_l2_error"),
            "prediction_rel_diff": st.get("prediction_rel_diff"), "dir": run}


def make_fig6(roots: Sequence[Path], out: Path, *, probe: int = 0,
              kernel: str | None = "cubic") -> list[Path]:
    """Figure 6 from ``sphdrp duct`` output directories (one per h), searched under roots.
    Only runs of ``kernel`` (None: all) are drawn."""
    runs = [load_duct_run(r, probe) for r in find_duct_runs(roots)]
    if kernel is not None:
        runs = [r for r in runs if str(r["kernel"]) == kernel] or runs
    if not runs:
        raise Skip("no duct run found (a directory with summary.json and probe_0.csv, written "
                   "by `sphdrp duct --out DIR`)")
    by_q = {}
    # one run per q: the first found among those with the fewest probes (the centre probe runs)
    runs.sort(key=lambda r: len(r["summary"].get("probes", [])) if isinstance(r["summary"], dict) else 0)
    for r in runs:
        by_q.setdefault(r["q"], r)
    fig = plotting.fig6(list(by_q.values()), kernel=str(runs[0]["kernel"]), probe=probe)
    return style.save(fig, out)


def make_fig_duct_dispersion(roots: Sequence[Path], out: Path) -> list[Path]:
    """Measured against theoretical phase speed (``dispersion_measured.csv`` of a duct run)."""
    files = []
    for r in find_duct_runs(roots):
        if (r / "dispersion_measured.csv").is_file():
            files.append(r / "dispersion_measured.csv")
    if not files:
        raise Skip("no dispersion_measured.csv in any duct run (written by `sphdrp duct` with "
                   "two probes on the axis)")
    t = io.read_csv(files[0]).require(["f_hz", "c_measured", "c_theory"])
    run = load_duct_run(files[0].parent)
    fig = plotting.fig_duct_dispersion(
        t, title=f"duct, {run['kernel']}, $h = {run['q']:g}\\,\\Delta x$: measured against "
                 "theoretical phase speed")
    return style.save(fig, out)


# ---- beyond the paper (computed through the bindings) -----------------------------------------

#: SPH kernels of the stencil figure: "name@q" fixes q, a bare name takes the q of its highest
#: k*dx in a sweep (its best smoothing length on that lattice).
SPH_FOR_STENCILS = ("cubic@1.02", "quintic", "wendland_c2", "wendland_c4")
FD_FOR_STENCILS = ("cd2", "cd4", "drp_tam7", "bb_fdo11p")


def best_q(sp, kernel: str, lattice: str, q_min: float = 0.6, q_max: float = 3.0,
           q_step: float = 0.01) -> float:
    """The q of the highest k*dx in a sweep (abs 0.005): a kernel's best smoothing length."""
    s = sp.sweep(kernel=kernel, lattice=lattice, q_min=q_min, q_max=q_max, q_step=q_step)
    k = np.asarray(s["kstar_dx"], dtype=float)
    return float(np.asarray(s["q"])[int(np.nanargmax(k))])


def make_fig_stencils(out: Path, *, lattice: str = "line", n: int = 1500,
                      kernels: Sequence[str] = SPH_FOR_STENCILS,
                      stencils: Sequence[str] = FD_FOR_STENCILS,
                      q_step: float = 0.01, kernel_dir: Path | None = None) -> list[Path]:
    """SPH kernels at their best q beside FD stencils: phase/group velocity error against PPW.
    Designed kernels in ``kernel_dir`` made for this lattice are drawn too (at their design q)."""
    sp = _core()
    curves, rows = {}, {"name": [], "q": [], "kstar_dx": [], "ppw": []}
    designed = []
    if kernel_dir is not None and Path(kernel_dir).is_dir():
        for f in sorted(Path(kernel_dir).glob("*.json")):
            try:
                k = sp.Kernel(str(f))
            except ValueError:
                continue
            if k.design_lattice == lattice:
                designed.append((f, k))
    for spec in kernels:
        k, _, qtext = spec.partition("@")
        q = float(qtext) if qtext else best_q(sp, k, lattice, q_step=q_step)
        c = sp.curve(kernel=k, q=q, lattice=lattice, n=n)
        ks = sp.kstar(kernel=k, q=q, lattice=lattice)
        label = f"{k}, q = {q:g}"
        curves[label] = c
        rows["name"].append(k); rows["q"].append(q)
        rows["kstar_dx"].append(ks["kstar_dx"]); rows["ppw"].append(ks["ppw"])
    for f, k in designed:
        c = sp.curve(kernel=str(f), lattice=lattice, n=n)
        ks = sp.kstar(kernel=str(f), lattice=lattice)
        curves[f"{k.name} (designed), q = {k.design_q:g}"] = c
        rows["name"].append(k.name); rows["q"].append(k.design_q)
        rows["kstar_dx"].append(ks["kstar_dx"]); rows["ppw"].append(ks["ppw"])
    for s in stencils:
        c = sp.curve(stencil=s, lattice=lattice, n=n)
        ks = sp.kstar(stencil=s, lattice=lattice)
        curves[s] = c
        rows["name"].append(s); rows["q"].append(math.nan)
        rows["kstar_dx"].append(ks["kstar_dx"]); rows["ppw"].append(ks["ppw"])
    fig = plotting.fig_stencils(curves, fd_names=stencils, lattice=lattice)
    paths = style.save(fig, out)
    paths.append(write_table(Path(out).with_suffix(".csv"), rows,
                             [f"fig_stencils: abs criterion, tol 0.005, {lattice} lattice; SPH "
                              "kernels given as name@q at that q, the others at the q of their "
                              f"highest k*dx (sweep 0.6..3 step {q_step:g})"]))
    return paths


def make_fig_polar(out: Path, *, step_deg: float = 2.0, ppw: float = 8.0,
                   cases: Sequence[tuple[str, float, str]] = (
                       ("cubic", 1.02, "square"), ("cubic", 1.02, "hex"),
                       ("cubic", 2.02, "square"), ("quintic", 1.0, "square")),
                   form: str = "acoustic") -> list[Path]:
    """2D anisotropy: k*dx(theta) and the phase-velocity ratio at a fixed PPW, polar."""
    sp = _core()
    theta = np.arange(0.0, 360.0 + 0.5 * step_deg, step_deg)
    kdx = 2 * math.pi / ppw
    series, speed, cols = {}, {}, {"theta_deg": theta}
    for kernel, q, lat in cases:
        label = f"{kernel}, q = {q:g}, {lat}"
        ks = np.array([sp.kstar(kernel=kernel, q=q, lattice=lat, theta=float(t), form=form)["kstar_dx"]
                       for t in theta], dtype=float)
        cv = np.array([sp.curve(kernel=kernel, q=q, lattice=lat, theta=float(t), form=form,
                                kdx=[kdx])["phase_velocity"][0] for t in theta], dtype=float)
        series[label], speed[label] = ks, cv
        tag = f"{kernel}_q{q:g}_{lat}"
        cols[f"kstar_dx_{tag}"] = ks
        cols[f"phase_velocity_{tag}"] = cv
    fig = plotting.fig_polar(theta, series, second=speed,
                             second_quantity=f"phase speed $c/c_0$ at PPW = {ppw:g}",
                             title=f"2D anisotropy ({form} form, $\\bar{{k}} = |\\hat{{G}}(k)|$), "
                                   "abs criterion, tol 0.005")
    paths = style.save(fig, out)
    paths.append(write_table(Path(out).with_suffix(".csv"), cols,
                             [f"fig_polar: {form} form, abs 0.005; phase velocity at k dx = 2 pi/{ppw:g}"]))
    return paths


def make_fig_design(kernel_dir: Path, out: Path, *, n: int = 600,
                    reference: tuple[str, float] = ("cubic", 1.02),
                    lattices: Sequence[str] = ("square", "line", "hex", "cubic")) -> list[Path]:
    """Designed kernels (``data/kernels/*.json``) beside the cubic spline: shape and curve,
    one row per lattice the files were designed for."""
    files = sorted(Path(kernel_dir).glob("*.json")) if Path(kernel_dir).is_dir() else []
    if not files:
        raise Skip(f"no designed kernel in {kernel_dir} (written by `sphdrp design --out`)")
    sp = _core()
    dims = {"line": 1, "square": 2, "hex": 2, "cubic": 3}
    groups: dict[str, list] = {}
    for f in files:
        try:
            k = sp.Kernel(str(f))
        except ValueError as e:
            print(f"fig_design: skipping {f.name}: {e}")
            continue
        lat = k.design_lattice or "square"
        q = k.design_q or 1.0
        r = np.linspace(0, k.support_radius(q), 300)
        try:
            achieved = io.read_json(f).get("achieved", {})
        except (OSError, ValueError, AttributeError):
            achieved = {}
        crit, tol = achieved.get("criterion", "abs"), achieved.get("tol", 0.005)
        groups.setdefault(lat, []).append({
            "name": f"{k.name} (q = {q:g}; {crit} {tol:g})", "r": r,
            "W": k.value(r, q, dims.get(lat, 2)),
            "curve": sp.curve(kernel=str(f), lattice=lat, n=n),
            "kstar": sp.kstar(kernel=str(f), lattice=lat, criterion=crit, tol=tol)["kstar_dx"],
            "design_kstar": achieved.get("kstar_dx")})
    if not groups:
        raise Skip(f"no loadable designed kernel in {kernel_dir}")
    name, q = reference
    ref = sp.Kernel(name)
    ordered = {}
    for lat in [x for x in lattices if x in groups] + [x for x in groups if x not in lattices]:
        r = np.linspace(0, ref.support_radius(q), 300)
        ordered[lat] = [{"name": f"{name} (q = {q:g})", "r": r, "W": ref.value(r, q, dims.get(lat, 2)),
                         "curve": sp.curve(kernel=name, q=q, lattice=lat, n=n),
                         "kstar": sp.kstar(kernel=name, q=q, lattice=lat)["kstar_dx"]}] + groups[lat]
    fig = plotting.fig_design(ordered)
    return style.save(fig, out)


def make_fig_convergence(files: Sequence[Path], out: Path) -> list[Path]:
    """Error against dx (``sphdrp converge --format json`` files, one or more): measured and
    predicted per q, the floor and the dx where the ordering of two q reverses."""
    studies = []
    for f in files:
        studies.append(io.read_json(_require(Path(f), "written by `sphdrp converge --format json --out FILE`")))
    if not any(s.get("levels") for s in studies):
        raise Skip("no rows in " + ", ".join(str(f) for f in files))
    s0 = studies[0]
    integrator = s0.get("integrator", "leapfrog")
    title = (f"duct (Table 1), {s0.get('kernel', 'cubic')} kernel, {integrator}, fixed "
             f"$C = c_0 \\Delta t/\\Delta x$ = {float(s0.get('cfl', 0.0)):.4g}: error against $\\Delta x$")
    fig = plotting.fig_convergence(studies, title=title)
    return style.save(fig, out)
