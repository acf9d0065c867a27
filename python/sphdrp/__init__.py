"""sphdrp: dispersion analysis and design of SPH kernels for acoustics.

The functions mirror the command line: one per subcommand, keyword arguments named after its
options (``--all-directions`` -> ``all_directions``, ``--kdx-max`` -> ``kdx_max``)::

    >>> import sphdrp
    >>> r = sphdrp.kstar(kernel="cubic", dim=2, q=1.02)      # sphdrp kstar --format json
    >>> round(r["kstar_dx"], 3), r["criterion"], r["lattice"]
    (0.381, 'abs', 'square')
    >>> c = sphdrp.curve(kernel="cubic", q=1.02, n=400)       # NumPy columns
    >>> c["kdx"].shape, c["kbar_dx"].dtype
    ((400,), dtype('float64'))

Results are dicts with the members of ``sphdrp <subcommand> --format json`` (``metadata``,
the scalar fields, ``peaks`` for a sweep); a table (curve points, sweep points, kernel
samples) comes as NumPy columns both under its JSON name and at the top level
(``c["kdx"]``). The numbers are the library's own doubles, passed through the same code
(``sphdrp::api``) the command line runs, so they equal its output to the last printed digit.
Bad arguments raise ValueError with the command line's one-line message
(e.g. ``--q: -1 must be finite and > 0``).

``sphdrp.plotting`` (figures), ``sphdrp.io`` (readers for the tools' CSV/JSON) and
``sphdrp.style`` work without the compiled module.
"""

from __future__ import annotations

from typing import Any

try:
    from . import _core  # the compiled extension (built into <build>/python/sphdrp/)
    _CORE_ERROR: Exception | None = None
except ImportError as _e:  # pure-Python use (plotting from files) still works
    _core = None
    _CORE_ERROR = _e

try:
    from . import _build_info  # written by CMake: where the CLI and the sources are
except ImportError:
    _build_info = None

__all__ = ["kernels", "kernels_eval", "curve", "kstar", "sweep", "stability", "plan", "paper", "duct", "design",
           "Kernel", "have_core", "cli_path", "__version__"]

__version__ = getattr(_core, "__version__", "unknown")


def have_core() -> bool:
    """Whether the compiled module sphdrp._core is importable."""
    return _core is not None


def _need_core():
    if _core is None:
        raise ImportError(
            "sphdrp._core (the compiled module) is not importable: build the project "
            "(scripts/build.sh) and run scripts/install_python_path.sh, or put "
            "<build>/python on sys.path" + (f" ({_CORE_ERROR})" if _CORE_ERROR else ""))
    return _core


def cli_path() -> str | None:
    """Path of the `sphdrp` executable of the build this package belongs to, if known."""
    if _build_info is not None and getattr(_build_info, "CLI", ""):
        return _build_info.CLI
    return None


def _flatten(doc: dict) -> dict:
    """Expose the table's columns at the top level too (without hiding a scalar field)."""
    name = doc.get("table")
    if name and isinstance(doc.get(name), dict):
        for col, values in doc[name].items():
            doc.setdefault(col, values)
    return doc


def _list(x: Any) -> list[float] | None:
    if x is None:
        return None
    if isinstance(x, (int, float)):
        return [float(x)]
    return [float(v) for v in list(x)]


def kernels() -> list[dict]:
    """``sphdrp kernels list``: one dict per built-in kernel (name, support factor, source,
    normalisation per dimension)."""
    doc = _need_core().kernels()
    name = doc.get("table")
    if name and isinstance(doc.get(name), dict):
        cols = doc[name]
        keys = list(cols)
        n = len(cols[keys[0]]) if keys else 0
        return [{k: (cols[k][i].item() if hasattr(cols[k][i], "item") else cols[k][i])
                 for k in keys} for i in range(n)]
    for key in ("kernels", "rows"):
        if isinstance(doc.get(key), list):
            return doc[key]
    return [doc]


def kernels_document() -> dict:
    """``sphdrp kernels list --format json`` as a whole (with metadata)."""
    return _flatten(_need_core().kernels())


def kernels_eval(*, kernel: str = "cubic", dim: int = 2, at) -> dict:
    """``sphdrp kernels eval --kernel K --dim D --at q1,q2,...``: NumPy columns q, w, dwdq
    (the normalised W(r = q, h = 1) and dW/dr)."""
    return _flatten(_need_core().kernels_eval(kernel=kernel, dim=dim, at=_list(at)))


def curve(*, kernel: str | None = None, stencil: str | None = None, q: float | None = None,
          dim: int | None = None, lattice: str | None = None, theta: float | None = None,
          elevation: float = 0.0, form: str = "directional", correction: str = "none",
          kdx=None, n: int | None = None, kdx_max: float | None = None) -> dict:
    """``sphdrp curve``: kbar dx against k dx (Eq. 20) as NumPy columns kdx, kbar_dx,
    abs_error, phase_velocity, group_velocity; either ``kdx=[...]`` or ``n=N[, kdx_max=X]``."""
    return _flatten(_need_core().curve(
        kernel=kernel, stencil=stencil, q=q, dim=dim, lattice=lattice, theta=theta,
        elevation=elevation, form=form, correction=correction, kdx=_list(kdx), n=n,
        kdx_max=kdx_max))


def kstar(*, kernel: str | None = None, stencil: str | None = None, q: float | None = None,
          dim: int | None = None, lattice: str | None = None, theta: float | None = None,
          elevation: float = 0.0, form: str = "directional", correction: str = "none",
          criterion: str = "abs", tol: float = 0.005, all_directions: bool = False,
          kdx_max: float | None = None) -> dict:
    """``sphdrp kstar``: the deviating point; keys as the JSON output (kstar_dx, ppw,
    criterion, tol, kernel, q, dim, lattice, theta_deg, status, ...)."""
    return _need_core().kstar(
        kernel=kernel, stencil=stencil, q=q, dim=dim, lattice=lattice, theta=theta,
        elevation=elevation, form=form, correction=correction, criterion=criterion, tol=tol,
        all_directions=all_directions, kdx_max=kdx_max)


def sweep(*, kernel: str = "cubic", dim: int | None = None, lattice: str | None = None,
          theta: float | None = None, elevation: float = 0.0, all_directions: bool = False,
          form: str = "directional", correction: str = "none", criterion: str = "abs",
          tol: float = 0.005, q_min: float = 0.5, q_max: float = 5.0, q_step: float = 0.01,
          min_prominence: float = 0.005, threads: int = 0) -> dict:
    """``sphdrp sweep``: NumPy columns q, kstar_dx, ppw, neighbours and the ``peaks`` list
    (Figure 4)."""
    return _flatten(_need_core().sweep(
        kernel=kernel, dim=dim, lattice=lattice, theta=theta, elevation=elevation,
        all_directions=all_directions, form=form, correction=correction, criterion=criterion,
        tol=tol, q_min=q_min, q_max=q_max, q_step=q_step, min_prominence=min_prominence,
        threads=threads))


def _names(x: Any) -> list[str]:
    """A comma-separated string or a sequence of names, as the CLI's comma-separated lists."""
    if x is None:
        return []
    if isinstance(x, str):
        return [v for v in x.split(",") if v]
    return [str(v) for v in x]


def stability(*, kernel: str | None = None, stencil: str | None = None, q: float | None = None,
              dim: int | None = None, lattice: str | None = None, theta: float | None = None,
              elevation: float = 0.0, form: str = "acoustic", correction: str = "none",
              integrator: str = "all", cfl=None, cfl_fraction=None, kdx=None, n: int | None = None,
              kdx_max: float | None = None, q_min: float | None = None, q_max: float | None = None,
              q_step: float | None = None, c0: float | None = None, dx: float | None = None) -> dict:
    """``sphdrp stability``: the exact stability limit C_max = nu_max / max_k |Ghat(k)| dx of
    the fully discrete scheme (leapfrog nu_max = 2, rk4 2 sqrt 2) and the fully discrete
    dispersion against k dx and the CFL number.

    With ``q`` (or a stencil, or a kernel file at its design q): the fields max_symbol_norm,
    kdx_at_max_*, upper_bound, cfl_max_leapfrog, cfl_max_rk4, the list ``limits`` (with dt_max
    when ``c0`` and ``dx`` are given) and the table ``points`` as NumPy columns (integrator,
    cfl, cfl_fraction, kdx, kbar_dx, nu, amplification, kbar_eff_dx, phase_velocity,
    group_velocity, semi_phase_velocity, semi_group_velocity, stable). The CFL numbers are
    ``cfl`` (absolute) or ``cfl_fraction`` of each limit (default 0.5); the k dx grid is ``kdx``
    or ``n`` points up to ``kdx_max`` (default 100 up to pi). ``form`` defaults to acoustic here.

    With ``q_min``, ``q_max``, ``q_step``: the table ``limits`` against q instead.
    Bad arguments raise ValueError with the command line's message."""
    return _flatten(_need_core().stability(
        kernel=kernel, stencil=stencil, q=q, dim=dim, lattice=lattice, theta=theta,
        elevation=elevation, form=form, correction=correction, integrator=integrator,
        cfl=_list(cfl) or [], cfl_fraction=_list(cfl_fraction), kdx=_list(kdx) or [], n=n,
        kdx_max=kdx_max, q_min=q_min, q_max=q_max, q_step=q_step, c0=c0, dx=dx))


def plan(*, fmax: float, distance: float, max_phase_error: float, c0: float = 340.0,
         dim: int | None = None, lattice: str | None = None, kernels=None, kernel_dir: str = "",
         q=None, correction: str = "both", integrators=("leapfrog", "rk4"),
         cfl_fractions=None, max_cfl_fraction: float | None = None, refine: bool | None = None,
         length: float | None = None, width: float = 0.3, depth: float = 0.3,
         time_span: float | None = None, direction=(1.0, 0.0, 0.0), walls: bool | None = None,
         kdx_min: float | None = None,
         samples: int | None = None,
         calibrate: bool = False, cost_t_particle: float | None = None,
         cost_t_pair: float | None = None, validate: int = 0, validate_max_wall: float = 120.0,
         threads: int = 0) -> dict:
    """``sphdrp plan``: the cheapest kernel, q, dx, dt and integrator whose predicted phase
    error over ``distance`` (m) at ``fmax`` (Hz) stays <= ``max_phase_error`` (rad), and the
    Pareto front of predicted error against predicted wall time.

    Returns the members of ``sphdrp plan --format json``: the problem (fmax, c0, distance,
    wavelengths, ...), ``recommendation`` and ``best_builtin`` (dicts, or None with
    ``builtin_reason``), ``speedup_vs_builtin``, the table ``front`` as NumPy columns, and
    ``infeasible`` (the kernel choices that cannot meet the bound, and why). ``kernels`` and the
    other lists take a sequence or a comma-separated string, as the CLI options do. With
    ``validate=N`` the front is run on the duct solver (slow): the table becomes
    ``validation`` and the front moves to the list ``front``. ``direction`` (a unit vector),
    ``samples`` (error-model samples) and ``cost_t_particle``/``cost_t_pair`` (the cost model's
    constants, s) and ``walls`` (the duct's mirror walls across, 2D square lattice) expose the
    planner's remaining settings; ``max_cfl_fraction`` and
    ``refine`` its refinement (where the planner has one). None takes the planner's default
    (``cfl_fractions``, ``kdx_min``, ``samples``, ``max_cfl_fraction``, ``refine``).
    Raises ValueError with the command line's message on bad input, and when no setting meets
    the bound (the message gives the smallest reachable error)."""
    return _flatten(_need_core().plan(
        fmax=fmax, c0=c0, distance=distance, max_phase_error=max_phase_error, dim=dim,
        lattice=lattice, kernels=_names(kernels), kernel_dir=kernel_dir, q=_list(q) or [],
        correction=correction, integrators=_names(integrators),
        cfl_fractions=_list(cfl_fractions), max_cfl_fraction=max_cfl_fraction, refine=refine,
        length=length, width=width, depth=depth,
        time_span=time_span, direction=[float(v) for v in direction], walls=walls, kdx_min=kdx_min,
        samples=samples, calibrate=calibrate, cost_t_particle=cost_t_particle,
        cost_t_pair=cost_t_pair, validate=validate, validate_max_wall=validate_max_wall,
        threads=threads))


def duct(*, config: str | None = None, kernel: str | None = None, q: float | None = None,
         dx: float | None = None, dt: float | None = None, integrator: str | None = None,
         length: float | None = None, height: float | None = None, pml_layers: int | None = None,
         pml_alpha: float | None = None, pml_order: int | None = None, probe=None,
         t_end: float | None = None, operator: str | None = None, precision: str | None = None,
         threads: int | None = None, allow_unstable: bool = False, rho0: float | None = None, c0: float | None = None,
         pml_reference: bool = False, out: str | None = None) -> dict:
    """``sphdrp duct``: the 2D duct of Section 5 (Figure 6). Options not given take the
    command line's defaults (Table 1); ``probe`` is a list of (x, y) in metres or "x,y";
    ``precision`` is ``--precision``: "double" (default) or "single" (fields, weights and time
    stepping in float; assembly, exact solution and outputs stay double; needs the assembled
    operator). The summary's "precision" names the one used.

    Returns {"summary": the summary.json dict, "probes": [NumPy columns t, p, p_exact,
    p_predicted, u, v per probe], "dispersion": the dispersion_measured.csv columns or None}.
    With ``out``, also writes the files the command line writes (summary.json last)."""
    core = _need_core()
    if not hasattr(core, "duct"):
        raise ImportError("this build of sphdrp._core has no duct solver (sphdrp::acoustics)")
    if probe is not None:
        if isinstance(probe, str) or (len(probe) == 2 and all(isinstance(v, (int, float)) for v in probe)):
            probe = [probe]
        probe = [p if isinstance(p, str) else f"{float(p[0])!r},{float(p[1])!r}" for p in probe]
    raw = core.duct(config=config, kernel=kernel, q=q, dx=dx, dt=dt, integrator=integrator,
                    length=length, height=height, pml_layers=pml_layers, pml_alpha=pml_alpha,
                    pml_order=pml_order, probe=probe, t_end=t_end, operator=operator,
                    precision=precision, threads=threads, allow_unstable=allow_unstable, rho0=rho0, c0=c0,
                    pml_reference=pml_reference)
    import json as _json
    from . import io as _io
    result = {
        "summary": _json.loads(raw["summary_json"]),
        "probes": [_io.read_csv_text(t, f"probe_{i}.csv").to_dict()
                   for i, t in enumerate(raw["probe_csv"])],
        "dispersion": (_io.read_csv_text(raw["dispersion_csv"], "dispersion_measured.csv").to_dict()
                       if raw["dispersion_csv"] else None),
    }
    if out is not None:
        from pathlib import Path as _Path
        d = _Path(out)
        d.mkdir(parents=True, exist_ok=True)
        files = [(f"probe_{i}.csv", t) for i, t in enumerate(raw["probe_csv"])]
        if raw["dispersion_csv"]:
            files.append(("dispersion_measured.csv", raw["dispersion_csv"]))
        files.append(("summary.json", raw["summary_json"]))
        for name, text in files:
            tmp = d / (name + ".tmp")
            tmp.write_text(text)
            tmp.replace(d / name)
    return result


def paper(*, out: str | None = None, q_step: float = 0.001, tol: float = 0.005, n: int = 400,
          threads: int = 0) -> dict:
    """``sphdrp paper``: the paper's Figures 2-4 and its stated numbers beside the toolkit's.
    Returns {"values": paper_values.json as a dict, "files": {name: text}}; with ``out`` the
    files (fig2_curve.csv, ..., report.md) are also written there, each atomically."""
    raw = _need_core().paper(q_step=q_step, tol=tol, n=n, threads=threads)
    if out is not None:
        from pathlib import Path as _Path
        d = _Path(out)
        d.mkdir(parents=True, exist_ok=True)
        for name, text in raw["files"].items():
            tmp = d / (name + ".tmp")
            tmp.write_text(text)
            tmp.replace(d / name)
    return raw


def design(*, dim: int | None = None, lattice: str | None = None, radius: float = 3.1,
           q: float | None = None, directions: int | None = None, objective: str = "kstar",
           eta: str | float = "sweep", criterion: str = "abs", tol: float = 0.005,
           form: str = "acoustic", robust_q: float | None = None, no_consistency: bool = False,
           nonneg: bool = False, max_symbol_norm: float | None = None,
           integrator: str | None = None, cfl: float | None = None, accumulated: bool = False,
           algorithm: str = "slsqp",
           starts: int = 4, seed: int = 1, max_evaluations: int = 3000, name: str | None = None,
           out: str | None = None, progress: bool = False) -> dict:
    """``sphdrp design``: a DRP-style kernel optimised with NLopt (keyword arguments are the
    options; ``no_consistency``/``nonneg`` the flags). Returns {"file": the kernel file (the
    JSON `sphdrp design` writes, as a dict; its provenance names this call), "json": its text,
    "kernel": the sphdrp.Kernel, "optimiser_status", "evaluations"}. With ``out`` the file is
    also written, and ``sphdrp.curve(kernel=out)`` etc. use it (q defaults to the design q).

    Fully discrete design (``--integrator``, ``--cfl``, ``--accumulated``): ``integrator``
    ("leapfrog" or "rk4") with ``cfl`` = c0 dt/dx in (0, 10] bounds the phase speed of the scheme
    marched by that integrator at that CFL number and keeps it stable there (needs
    ``criterion="phase"``); ``accumulated=True`` bounds instead the phase error accumulated over a
    fixed distance (the planner's error model). ``cfl`` is required with ``integrator``, and
    ``cfl``/``accumulated`` are refused without it, with the command line's messages
    (ValueError). The file's objective then names the integrator and cfl, and its achieved
    values include cfl_limit."""
    core = _need_core()
    if not hasattr(core, "design"):
        raise ImportError("this build of sphdrp._core has no kernel design (sphdrp::design)")
    raw = core.design(dim=dim, lattice=lattice, radius=radius, q=q, directions=directions,
                      objective=objective, eta=eta, criterion=criterion, tol=tol, form=form,
                      robust_q=robust_q, no_consistency=no_consistency, nonneg=nonneg,
                      max_symbol_norm=max_symbol_norm, integrator=integrator, cfl=cfl,
                      accumulated=accumulated, algorithm=algorithm, starts=starts,
                      seed=seed, max_evaluations=max_evaluations, name=name, progress=progress)
    import json as _json
    result = {"file": _json.loads(raw["json"]), "json": raw["json"], "kernel": raw["kernel"],
              "optimiser_status": raw["status"], "evaluations": raw["evaluations"]}
    if out is not None:
        from pathlib import Path as _Path
        p = _Path(out)
        p.parent.mkdir(parents=True, exist_ok=True)
        tmp = p.with_name(p.name + ".tmp")
        tmp.write_text(raw["json"])
        tmp.replace(p)
    return result


def __getattr__(name: str):
    # sphdrp.Kernel and any further binding, resolved lazily so a missing module only
    # fails when used.
    if name.startswith("__"):
        raise AttributeError(name)
    if _core is not None and hasattr(_core, name):
        return getattr(_core, name)
    if name == "Kernel":
        _need_core()
    raise AttributeError(f"module 'sphdrp' has no attribute '{name}'")
