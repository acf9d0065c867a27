"""The figures of sphdrp: the paper's Figures 2, 3, 4 and 6, and the ones beyond it.

Every function takes data already read (``sphdrp.io.Table`` or plain dicts of NumPy arrays,
as returned by the bindings) and returns a Matplotlib figure; ``sphdrp.style.save`` writes it
as PNG and SVG. Nothing here computes dispersion: the numbers come from the C++ tools.

Notation (docs/conventions.md): x = k dx, the modified wavenumber kbar dx of Eq. 20, the deviating
point k* dx (smallest k dx where the criterion fails), PPW = 2 pi / (k dx), q = h/dx.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np

from . import style

__all__ = [
    "KDX_LABEL", "KBAR_LABEL", "curve_title", "kstar_from_samples",
    "fig2", "fig3", "fig4", "fig6", "fig_stencils", "fig_polar", "fig_design",
    "fig_duct_dispersion",
]

KDX_LABEL = r"$k\,\Delta x$ (rad per particle spacing)"
KBAR_LABEL = r"$\bar{k}\,\Delta x$ (rad per particle spacing)"
PAPER_KSTAR_Q102 = 0.372  # the paper's Section 4.1 value for the cubic spline at h = 1.02 dx

_CRITERION_TEXT = {
    "abs": r"$|\bar{k}\Delta x - k\Delta x| \leq %s$",
    "phase": r"$|\bar{k}/k - 1| \leq %s$",
    "group": r"$|\mathrm{d}\bar{k}/\mathrm{d}k - 1| \leq %s$",
}


def _col(data: Any, name: str) -> np.ndarray:
    return np.asarray(data[name], dtype=float)


def criterion_text(criterion: str = "abs", tol: float = 0.005) -> str:
    fmt = _CRITERION_TEXT.get(criterion, criterion + " %s")
    return f"{criterion} criterion " + fmt % f"{tol:g}"


def curve_title(kernel: str, q: float | None, lattice: str, *, criterion: str = "abs",
                tol: float = 0.005, theta: float = 0.0, form: str = "directional") -> str:
    qpart = f", $h = {q:g}\\,\\Delta x$" if q is not None and not math.isnan(q) else ""
    return (f"{kernel}{qpart}, {lattice} lattice, $\\theta = {theta:g}^\\circ$, {form} form\n"
            + criterion_text(criterion, tol))


def kstar_from_samples(data: Any, criterion: str = "abs", tol: float = 0.005) -> float | None:
    """First sampled k dx where the criterion fails, linearly interpolated between samples.

    A fallback for plotting curve files without the bindings; the library's bracketed root
    (``sphdrp.kstar``) is the value to report. Returns None when the criterion holds on
    every sample, 0 when it already fails at the first one.
    """
    x = _col(data, "kdx")
    if criterion == "abs":
        e = np.abs(_col(data, "abs_error"))
    elif criterion == "phase":
        e = np.abs(_col(data, "phase_velocity") - 1.0)
    else:
        e = np.abs(_col(data, "group_velocity") - 1.0)
    bad = np.nonzero(e > tol)[0]
    if len(bad) == 0:
        return None
    i = bad[0]
    if i == 0:
        return 0.0
    x0, x1, e0, e1 = x[i - 1], x[i], e[i - 1], e[i]
    return float(x0 + (tol - e0) * (x1 - x0) / (e1 - e0))


def _mark_kstar(ax, kstar: float | None, y: float | None, color: str, label: str | None = None,
                marker: str = "o"):
    if kstar is None or kstar <= 0:
        return
    ax.axvline(kstar, color=color, lw=0.8, ls=":")
    if y is not None:
        ax.plot([kstar], [y], marker=marker, color=color, ms=7, mfc="white", mew=1.6,
                ls="none", label=label, zorder=5)


def _interp(data: Any, x: float) -> float:
    return float(np.interp(x, _col(data, "kdx"), _col(data, "kbar_dx")))


def _curve_axes(ax, xmax: float = math.pi):
    ax.plot([0, xmax], [0, xmax], color=style.REFERENCE_COLOR, lw=1.0, ls="--",
            label=r"exact: $\bar{k} = k$")
    ax.set_xlim(0, xmax)
    ax.set_xlabel(KDX_LABEL)
    ax.set_ylabel(KBAR_LABEL)
    ax.set_xticks([0, math.pi / 4, math.pi / 2, 3 * math.pi / 4, math.pi],
                  ["0", r"$\pi/4$", r"$\pi/2$", r"$3\pi/4$", r"$\pi$"])


def fig2(curve: Any, kstar_dx: float | None, *, kernel: str = "cubic", q: float = 1.02,
         lattice: str = "square", criterion: str = "abs", tol: float = 0.005,
         paper_kstar: float | None = PAPER_KSTAR_Q102, extra: Mapping[str, Any] | None = None,
         extra_kstar: Mapping[str, float | None] | None = None, kstar_exact: bool = True):
    """Figure 2: kbar dx against k dx with the line kbar = k and the deviating point.

    ``curve`` holds columns kdx, kbar_dx, abs_error; ``extra`` adds curves (e.g. the 1D
    line) by label. The lower panel zooms on the small-k end: the error kbar dx - k dx with
    the tolerance band, where the deviating point is where a curve leaves the band.
    """
    fig, axs = style.new_figure(2, 1, figsize=(6.4, 6.4),
                                gridspec_kw={"height_ratios": [3, 1.5]})
    ax, axe = axs[0, 0], axs[1, 0]
    _curve_axes(ax)
    approx = "" if kstar_exact else r"$\approx$"
    main_label = f"{kernel}, {lattice}"
    x = _col(curve, "kdx")
    ax.plot(x, _col(curve, "kbar_dx"), color=style.color(0), label=main_label)
    ks_label = None
    if kstar_dx is not None and kstar_dx > 0:
        ks_label = (f"deviating point $k^*\\Delta x$ = {approx}{kstar_dx:.3f} "
                    f"(PPW {2 * math.pi / kstar_dx:.1f})")
        _mark_kstar(ax, kstar_dx, _interp(curve, kstar_dx), style.color(0), ks_label)
    if paper_kstar is not None:
        ax.plot([paper_kstar], [paper_kstar], marker="x", color="black", ms=7, ls="none",
                label=f"paper: $k^*\\Delta x$ = {paper_kstar:g}", zorder=6)
    for i, (label, data) in enumerate((extra or {}).items(), start=1):
        c = style.color(i)
        ax.plot(_col(data, "kdx"), _col(data, "kbar_dx"), color=c, ls=style.LINESTYLES[i % 4],
                label=label)
        ks = (extra_kstar or {}).get(label)
        if ks:
            _mark_kstar(ax, ks, _interp(data, ks), c,
                        f"$k^*\\Delta x$ = {approx}{ks:.3f} ({label})", marker="s")
            axe.axvline(ks, color=c, lw=0.8, ls=":")
        axe.plot(_col(data, "kdx"), _col(data, "abs_error"), color=c, ls=style.LINESTYLES[i % 4])
    ax.set_ylim(0, math.pi)
    ax.set_title("Figure 2: asymptotic dispersion relation\n"
                 + curve_title(kernel, q, lattice, criterion=criterion, tol=tol))
    ax.legend(loc="upper left")
    # Zoomed error panel: where the criterion fails.
    axe.plot(x, _col(curve, "abs_error"), color=style.color(0))
    axe.axhspan(-tol, tol, color=style.color(2), alpha=0.15, lw=0,
                label=f"tolerance $\\pm${tol:g}")
    if kstar_dx:
        axe.axvline(kstar_dx, color=style.color(0), lw=0.8, ls=":")
    if paper_kstar is not None:
        axe.axvline(paper_kstar, color="black", lw=0.8, ls=":")
    axe.set_ylabel(r"$\bar{k}\Delta x - k\Delta x$ (rad)")
    axe.set_xlabel(KDX_LABEL + " (zoom)")
    marks = [v for v in [kstar_dx, paper_kstar, *((extra_kstar or {}).values())] if v]
    axe.set_xlim(0, min(math.pi, 2.0 * max(marks)) if marks else math.pi / 2)
    axe.set_ylim(-4 * tol, 2 * tol)
    axe.legend(loc="lower left")
    return fig


def fig3(curves: Mapping[float, Any], kstars: Mapping[float, float | None] | None = None, *,
         kernel: str = "cubic", lattice: str = "square", criterion: str = "abs",
         tol: float = 0.005, kstar_exact: bool = True):
    """Figure 3: kbar dx against k dx for several h = q dx; deviating points marked."""
    fig, axs = style.new_figure(1, 1, figsize=(6.4, 5.0))
    ax = axs[0, 0]
    _curve_axes(ax)
    approx = "" if kstar_exact else r"$\approx$"
    for i, (q, data) in enumerate(sorted(curves.items())):
        c = style.color(i)
        ks = (kstars or {}).get(q)
        lab = f"$h = {q:g}\\,\\Delta x$"
        if ks:
            lab += f", $k^*\\Delta x$ = {approx}{ks:.3f}"
        ax.plot(_col(data, "kdx"), _col(data, "kbar_dx"), color=c, label=lab)
        if ks:
            _mark_kstar(ax, ks, _interp(data, ks), c)
    ax.set_ylim(0, math.pi)
    ax.set_title("Figure 3: the dispersion relation for several smoothing lengths\n"
                 + curve_title(kernel, None, lattice, criterion=criterion, tol=tol))
    ax.legend(loc="upper left")
    return fig


#: Figure 4's claims in the paper's text (Section 4.2).
PAPER_NO_NEIGHBOUR = (0.0, 0.5)
PAPER_ZERO_RANGES = ((0.5, 1.0), (1.89, 2.0))
PAPER_PEAK_CHOICES = (1.02, 2.02, 3.02, 4.02)


def fig4(sweeps: Mapping[str, Any], peaks: Mapping[str, Sequence[Mapping[str, float]]] | None = None,
         *, kernel: str = "cubic", criterion: str = "abs", tol: float = 0.005,
         show_paper: bool = True):
    """Figure 4: k* dx against q = h/dx, one panel per lattice, with peaks and the paper's
    stated ranges (no neighbour for q <= 0.5; k* dx = 0 claimed on (0.5, 1] and [1.89, 2])."""
    n = len(sweeps)
    fig, axs = style.new_figure(n, 1, figsize=(7.0, 2.9 * n + 0.6), sharex=True)
    for i, (label, data) in enumerate(sweeps.items()):
        ax = axs[i, 0]
        qv, ks = _col(data, "q"), _col(data, "kstar_dx")
        shade = []
        if show_paper:
            shade.append(ax.axvspan(*PAPER_NO_NEIGHBOUR, color="0.85", lw=0,
                                    label=r"no neighbour in the support ($q \leq 0.5$)"))
            for j, (a, b) in enumerate(PAPER_ZERO_RANGES):
                h = ax.axvspan(a, b, facecolor="none", edgecolor=style.color(1), hatch="///",
                               lw=0, alpha=0.6)
                if j == 0:
                    h.set_label(r"paper: $k^*\Delta x = 0$ on $(0.5, 1] \cup [1.89, 2]$")
                    shade.append(h)
            for j, qp in enumerate(PAPER_PEAK_CHOICES):
                h = ax.axvline(qp, color="0.4", lw=0.7, ls=":")
                if j == 0:
                    h.set_label("paper's runs: $q$ = 1.02, 2.02, 3.02, 4.02")
                    shade.append(h)
        (line,) = ax.plot(qv, ks, color=style.color(0), lw=1.2, label=f"{kernel}, {label}")
        handles = [line]
        pk = list((peaks or {}).get(label, []))
        if pk:
            px = [p["q"] for p in pk]
            py = [p["kstar_dx"] for p in pk]
            (pm,) = ax.plot(px, py, "v", color=style.color(1), ms=6,
                            label=r"peaks ($q$: $k^*\Delta x$)")
            handles.append(pm)
            for a, b in zip(px[:6], py[:6]):
                ax.annotate(f"{a:.3g}: {b:.3f}", (a, b), textcoords="offset points",
                            xytext=(5, 3), fontsize=7.5)
        ax.set_ylabel(r"$k^*\Delta x$ (rad)")
        ax.set_xlim(0, max(5.0, float(np.nanmax(qv)) if len(qv) else 5.0))
        top = float(np.nanmax(ks)) if len(ks) else 1.0
        ax.set_ylim(0, max(0.1, 1.5 * top))
        ax.legend(handles=handles, loc="upper right")
        if i == 0 and shade:
            from matplotlib.legend import Legend
            ax.add_artist(Legend(ax, shade, [h.get_label() for h in shade], loc="upper center",
                                 frameon=False, fontsize=7.5))
        ax.set_title(label, loc="left", fontsize=9.5)
    axs[-1, 0].set_xlabel(r"$q = h/\Delta x$ (smoothing length in particle spacings)")
    fig.suptitle(f"Figure 4: deviating point against smoothing length, {kernel}, "
                 + criterion_text(criterion, tol), fontsize=10.5)
    return fig


def _pulse_window(t: np.ndarray, p: np.ndarray, frac: float = 1e-3, pad: float = 0.3):
    big = np.nonzero(np.abs(p) > frac * np.nanmax(np.abs(p)))[0]
    if len(big) == 0:
        return float(t[0]), float(t[-1])
    a, b = float(t[big[0]]), float(t[big[-1]])
    w = b - a
    return max(float(t[0]), a - pad * w), min(float(t[-1]), b + pad * w)


def fig6(runs: Sequence[Mapping[str, Any]], *, kernel: str = "cubic", probe: int = 0):
    """Figure 6: centre-probe pressure against the exact solution for each h, with the
    waveform the dispersion analysis predicts (FFT of the incident pulse propagated with
    the numerical wavenumber) overlaid.

    ``runs`` items: {"q": float, "probe": table with t,p,p_exact,p_predicted,
    "summary": dict or None}.
    """
    runs = sorted(runs, key=lambda r: r["q"])
    n = len(runs)
    panels = n + (1 if n > 1 else 0)  # one panel per h, then all errors together
    ncols = 2 if panels > 1 else 1
    nrows = (panels + ncols - 1) // ncols
    fig, axs = style.new_figure(nrows, ncols, figsize=(4.0 * ncols + 0.8, 2.9 * nrows + 0.6))
    window = None
    for k, run in enumerate(runs):
        ax = axs[k // ncols, k % ncols]
        d = run["probe"]
        t = _col(d, "t") * 1e3
        pe = _col(d, "p_exact")
        ax.plot(t, pe, color="black", lw=2.2, alpha=0.35, label="exact")
        ax.plot(t, _col(d, "p"), color=style.color(k), lw=1.3, label="SPH")
        if "p_predicted" in d:
            ax.plot(t, _col(d, "p_predicted"), color=style.color(k), lw=1.0, ls="--",
                    label="predicted by the dispersion analysis")
        a, b = _pulse_window(t, pe)
        window = (a, b) if window is None else (min(window[0], a), max(window[1], b))
        ax.set_xlim(a, b)
        title = f"$h = {run['q']:g}\\,\\Delta x$"
        err = run.get("rel_l2_error")
        if err is not None:
            title += f": rel. $L_2$ error {err:.3g}"
        pdiff = run.get("prediction_rel_diff")
        if pdiff is not None:
            title += f"\nprediction differs by {pdiff:.2g}"
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("time $t$ (ms)")
        ax.set_ylabel("pressure $p$ (Pa)")
        if k == 0:
            ax.legend(loc="upper left", fontsize=7.5)
    if n > 1:
        ax = axs[n // ncols, n % ncols]
        for k, run in enumerate(runs):
            d = run["probe"]
            t = _col(d, "t") * 1e3
            ax.plot(t, _col(d, "p") - _col(d, "p_exact"), color=style.color(k),
                    label=f"$h = {run['q']:g}\\,\\Delta x$")
        ax.set_xlim(*window)
        ax.axhline(0, color="0.5", lw=0.6)
        ax.set_title("error of every run: SPH minus exact", fontsize=9)
        ax.set_xlabel("time $t$ (ms)")
        ax.set_ylabel(r"$p - p_\mathrm{exact}$ (Pa)")
        ax.legend(loc="lower left", fontsize=7.5)
    for k in range(panels, nrows * ncols):
        axs[k // ncols, k % ncols].set_visible(False)
    fig.suptitle(f"Figure 6: pressure at the duct's centre probe, {kernel} kernel", fontsize=10.5)
    return fig


_FD_COLORS = ["#000000", "#56B4E9", "#E69F00", "#882255", "#999933", "#44AA99"]
_DESIGNED_COLORS = ["#332288", "#117733", "#AA4499", "#DDCC77", "#88CCEE"]


def fig_stencils(curves: Mapping[str, Any], *, fd_names: Sequence[str] = (), lattice: str = "line",
                 tol: float = 0.005, ppw_range: tuple[float, float] = (2.0, 40.0)):
    """Beyond the paper: SPH kernels beside finite-difference stencils. Phase and group
    velocity errors |c/c0 - 1| against points per wavelength PPW = 2 pi / (k dx)."""
    fig, axs = style.new_figure(1, 2, figsize=(10.0, 4.4), sharey=True)
    fd = set(fd_names)
    isph = ifd = ides = 0
    for name, data in curves.items():
        x = _col(data, "kdx")
        ok = x > 0
        ppw = 2 * math.pi / x[ok]
        lw = 1.4
        if name in fd:
            c, ls = _FD_COLORS[ifd % len(_FD_COLORS)], "--"
            ifd += 1
        elif "designed" in name:
            c, ls, lw = _DESIGNED_COLORS[ides % len(_DESIGNED_COLORS)], "-", 2.2
            ides += 1
        else:
            c, ls = style.color(isph), "-"
            isph += 1
        for ax, col in zip(axs[0], ("phase_velocity", "group_velocity")):
            err = np.abs(_col(data, col)[ok] - 1.0)
            err = np.where(err > 0, err, np.nan)
            ax.loglog(ppw, err, color=c, ls=ls, lw=lw, label=name)
    for ax, what in zip(axs[0], ("phase", "group")):
        ax.axhline(tol, color=style.REFERENCE_COLOR, lw=0.8, ls=":")
        ax.text(ppw_range[1], tol, f" {tol:g}", va="bottom", ha="right", fontsize=7.5,
                color=style.REFERENCE_COLOR)
        ax.set_xlim(*ppw_range)
        ax.set_ylim(1e-7, 2.0)
        ax.set_xlabel(r"points per wavelength, PPW $= 2\pi/(k\Delta x)$")
        ax.set_title(f"{what} velocity error", fontsize=9.5)
        ticks = [t for t in (2, 3, 4, 5, 6, 8, 10, 15, 20, 30, 40) if ppw_range[0] <= t <= ppw_range[1]]
        ax.set_xticks(ticks, [str(t) for t in ticks])
        ax.minorticks_off()
    axs[0, 0].set_ylabel(r"$|c/c_0 - 1|$ (relative speed error)")
    handles, labels = axs[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncols=4,
               fontsize=8)
    fig.suptitle(f"SPH kernels (solid; designed kernels thick) and finite-difference stencils "
                 f"(dashed), {lattice} lattice, along x", fontsize=10.5)
    return fig


def fig_polar(theta_deg: np.ndarray, series: Mapping[str, np.ndarray], *,
              quantity: str = r"$k^*\Delta x$", title: str = "",
              second: Mapping[str, np.ndarray] | None = None,
              second_quantity: str = r"$c/c_0$"):
    """Beyond the paper: 2D anisotropy as polar plots against the propagation direction
    theta. SPH anisotropy on a lattice is small (a few 0.01 %), so each panel shows the
    relative deviation from the mean over directions, 100 (v(theta)/mean - 1) in percent, on
    a radial axis whose origin is offset so that negative deviations stay visible; the
    legend gives each mean."""
    style.apply()
    import matplotlib.pyplot as mplt
    panels = [(series, quantity)] + ([(second, second_quantity)] if second else [])
    fig = mplt.figure(figsize=(5.4 * len(panels), 5.6), layout="constrained")
    th = np.radians(np.asarray(theta_deg, dtype=float))
    for j, (data, qlab) in enumerate(panels):
        ax = fig.add_subplot(1, len(panels), j + 1, projection="polar")
        lo, hi = math.inf, -math.inf
        for i, (label, r) in enumerate(data.items()):
            r = np.asarray(r, dtype=float)
            mean = float(np.nanmean(r))
            dev = 100.0 * (r / mean - 1.0)
            lo, hi = min(lo, float(np.nanmin(dev))), max(hi, float(np.nanmax(dev)))
            ax.plot(th, dev, color=style.color(i), label=f"{label} (mean {mean:.4g})")
        span = max(hi - lo, 1e-6)
        ax.set_rlim(lo - 0.05 * span, hi + 0.05 * span)
        ax.set_rorigin(lo - 0.6 * span)
        ax.set_rlabel_position(100)
        from matplotlib.ticker import MaxNLocator
        ax.yaxis.set_major_locator(MaxNLocator(4))
        ax.set_title(qlab + ": deviation from its mean over directions (%)\n"
                     r"against the direction $\theta$ (degrees from the x axis)",
                     fontsize=9, pad=12)
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.05), ncols=1, fontsize=7.5)
    if title:
        fig.suptitle(title, fontsize=10.5)
    return fig


def fig_design(kernels: Sequence[Mapping[str, Any]] | Mapping[str, Sequence[Mapping[str, Any]]], *,
               lattice: str = "square", criterion: str = "abs", tol: float = 0.005):
    """Beyond the paper: designed kernels beside the cubic spline, one row per lattice. Left,
    the normalised kernel W(r) dx^d against r/dx; right, kbar dx against k dx along x with the
    deviating points.

    ``kernels``: a list of items for one lattice, or {lattice: items}. Items: {"name",
    "r" (r/dx), "W" (values), "curve" (table), "kstar" (float or None), optionally
    "design_kstar" (the file's achieved k*dx, minimum over directions)}.
    """
    groups = dict(kernels) if isinstance(kernels, Mapping) else {lattice: list(kernels)}
    n = len(groups)
    fig, axs = style.new_figure(n, 2, figsize=(10.0, 4.0 * n + 0.4))
    for row, (lat, items) in enumerate(groups.items()):
        ax0, ax1 = axs[row, 0], axs[row, 1]
        _curve_axes(ax1)
        for i, k in enumerate(items):
            c = style.color(i)
            ax0.plot(k["r"], k["W"], color=c, label=k["name"])
            ks = k.get("kstar")
            lab = k["name"] + (f", $k^*\\Delta x$ = {ks:.3f}" if ks else "")
            if k.get("design_kstar"):
                lab += f" (design: {k['design_kstar']:.3f})"
            ax1.plot(_col(k["curve"], "kdx"), _col(k["curve"], "kbar_dx"), color=c, label=lab)
            if ks:
                _mark_kstar(ax1, ks, _interp(k["curve"], ks), c)
        ax0.axhline(0, color="0.5", lw=0.6)
        ax0.set_xlabel(r"$r/\Delta x$ (distance in particle spacings)")
        ax0.set_ylabel(r"$W(r)\,\Delta x^d$ (normalised kernel)")
        ax0.set_title(f"kernel shape, {lat} lattice", fontsize=9.5)
        ax0.legend(loc="upper right", fontsize=7.5)
        ax1.set_ylim(0, math.pi)
        ax1.legend(loc="upper left", fontsize=7)
        ax1.set_title(f"dispersion relation along x, {lat} lattice", fontsize=9.5)
    fig.suptitle("Designed kernels beside the cubic spline: k*dx along x under each kernel's own "
                 "criterion (cubic: " + criterion_text(criterion, tol) + ")\n"
                 "design: the file's k*dx, minimum over directions (acoustic form)", fontsize=10)
    return fig


def fig_duct_dispersion(measured: Any, *, title: str = "", min_weight: float = 1e-3):
    """Beyond the paper: the phase speed measured in the duct (cross-spectrum of two probes on
    the axis; `sphdrp duct`'s dispersion_measured.csv, columns omega, f_hz, kdx, c_measured,
    c_theory, weight, phase, ambiguous, speeds as ratios to c0) against the dispersion
    analysis' c = omega/kbar. Rows marked ambiguous (phase possibly off by 2 pi) are left out.
    Frequencies whose spectral weight is below ``min_weight`` times the largest are left out
    (no signal there)."""
    f = _col(measured, "f_hz")
    cm = _col(measured, "c_measured")
    ct = _col(measured, "c_theory")
    w = _col(measured, "weight") if "weight" in measured else np.ones_like(f)
    keep = w >= min_weight * float(np.nanmax(w)) if len(w) else w > 0
    if "ambiguous" in measured:  # the phase may be off by 2 pi there (dispersion_measured.csv)
        keep = keep & (_col(measured, "ambiguous") == 0)
    fig, axs = style.new_figure(2, 1, figsize=(6.4, 6.0), sharex=True,
                                gridspec_kw={"height_ratios": [2.2, 1]})
    ax, axr = axs[0, 0], axs[1, 0]
    ax.plot(f[keep], ct[keep], color=style.color(0), label="theory: dispersion analysis")
    ax.plot(f[keep], cm[keep], "o", ms=3.5, color=style.color(1), mfc="none",
            label="measured in the duct (two-probe cross-spectrum)")
    ax.axhline(1.0, color=style.REFERENCE_COLOR, lw=0.9, ls="--", label="exact: $c = c_0$")
    ax.set_ylabel("phase speed $c/c_0$ (ratio to the sound speed)")
    ax.legend(loc="lower left")
    ax.set_title(title or "duct: measured against theoretical phase speed")
    rel = (cm - ct) / ct
    axr.plot(f[keep], 100 * rel[keep], "o", ms=3, color=style.color(1), mfc="none")
    axr.axhline(0, color=style.REFERENCE_COLOR, lw=0.8)
    axr.set_ylabel("measured / theory - 1 (%)")
    axr.set_xlabel("frequency $f$ (Hz)")
    if "kdx" in measured and keep.any():
        kd = _col(measured, "kdx")
        sec = ax.secondary_xaxis("top", functions=(
            lambda x: np.interp(x, f[keep], kd[keep]), lambda y: np.interp(y, kd[keep], f[keep])))
        sec.set_xlabel(KDX_LABEL + " (theory)")
    return fig


def fig_convergence(studies: Sequence[Mapping[str, Any]], *, title: str = ""):
    """Error against dx of the duct (``sphdrp converge``), measured (solid, markers) and
    predicted by the dispersion analysis (dashed), one colour per q; a dotted line at the finest
    error of each q whose error stops falling (last observed order below 0.3: a floor), and the
    dx where the ordering of two q reverses (``crossings``) marked.

    ``studies`` items: {"levels": list of row dicts (q, dx, measured_error, predicted_error,
    observed_order), "crossings": list or None}.
    """
    fig, axs = style.new_figure(1, 1, figsize=(6.6, 4.6))
    ax = axs[0, 0]
    rows = [r for s in studies for r in s.get("levels", [])]
    qs = sorted({float(r["q"]) for r in rows})
    ticks: set[float] = set()
    for k, q in enumerate(qs):
        mine = sorted((r for r in rows if float(r["q"]) == q), key=lambda r: -float(r["dx"]))
        dx = np.array([float(r["dx"]) for r in mine]) * 1e3
        meas = np.array([np.nan if r["measured_error"] is None else float(r["measured_error"]) for r in mine])
        pred = np.array([np.nan if r["predicted_error"] is None else float(r["predicted_error"]) for r in mine])
        c = style.color(k)
        ax.loglog(dx, meas, "o-", color=c, ms=7, label=f"$h = {q:g}\\,\\Delta x$: measured (SPH duct)")
        ax.loglog(dx, pred, "x--", color="black", ms=6, lw=0.9, zorder=3,
                  label="predicted (dispersion analysis)" if k == 0 else None)
        ticks.update(dx.tolist())
        last = mine[-1].get("observed_order") if mine else None
        if last is not None and abs(float(last)) < 0.3 and len(mine) > 1:
            ax.axhline(meas[-1], color=c, lw=0.8, ls=":")
            ax.annotate(f"floor of $h = {q:g}\\,\\Delta x$: {meas[-1]:.3g}", (dx[-1], meas[-1]),
                        textcoords="offset points", xytext=(4, 5), fontsize=8, color=c)
    for s in studies:
        for cr in s.get("crossings") or []:
            m = cr.get("measured")
            if m:
                x = float(m["dx"]) * 1e3
                ax.axvline(x, color=style.REFERENCE_COLOR, lw=0.9, ls="-.")
                ax.annotate(f"ordering of $h = {cr['q_a']:g}$ and ${cr['q_b']:g}\\,\\Delta x$\n"
                            f"reverses at $\\Delta x \\approx$ {x:.3g} mm",
                            (x, ax.get_ylim()[0]), textcoords="offset points", xytext=(4, 8), fontsize=8,
                            color=style.REFERENCE_COLOR)
    ax.set_xlabel(r"particle spacing $\Delta x$ (mm), refined to the right")
    ax.set_ylabel(r"relative $L_2$ error at the centre probe")
    ax.set_xticks(sorted(ticks), [f"{t:.3g}" for t in sorted(ticks)], minor=False)
    ax.minorticks_off()
    lo, hi = ax.get_ylim()
    yt = [m * 10.0 ** e for e in range(-6, 2) for m in (1, 2, 5) if lo <= m * 10.0 ** e <= hi]
    ax.set_yticks(yt, [f"{t:g}" for t in yt])
    ax.set_ylim(lo, hi)
    ax.invert_xaxis()  # refinement to the right
    ax.legend(loc="best", fontsize=7.5)
    ax.set_title(title or "duct error against dx at fixed q and CFL number", fontsize=10)
    return fig
