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
Bad arguments raise ValueError with the library's one-line message, the parameter spelled as the
keyword (e.g. ``q: -1 must be finite and > 0``); a value of the wrong type raises TypeError.
Every function's signature and ``Parameters`` are made from the same field table as the command
line's options (``help(sphdrp.kstar)``).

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

__all__ = ["kernels", "kernels_eval", "curve", "kstar", "sweep", "stability", "wcsph", "plan", "paper", "duct", "design",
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



def kernels() -> list[dict]:
    """``sphdrp kernels list``: one dict per built-in kernel (name, support factor, source,
    normalisation per dimension)."""
    doc = _need_core().kernels()
    cols = doc[doc["table"]]
    keys = list(cols)
    n = len(cols[keys[0]]) if keys else 0
    return [{k: (cols[k][i].item() if hasattr(cols[k][i], "item") else cols[k][i]) for k in keys}
            for i in range(n)]


def kernels_document() -> dict:
    """``sphdrp kernels list --format json`` as a whole (with metadata)."""
    return _flatten(_need_core().kernels())


def _document(raw: dict, kwargs: dict) -> dict:
    return _flatten(raw)


def _paper(raw: dict, kwargs: dict) -> dict:
    if kwargs.get("out") is not None:
        _need_core().write_files(str(kwargs["out"]), list(raw["files"].items()), bool(kwargs.get("overwrite")))
    return raw


def _design(raw: dict, kwargs: dict) -> dict:
    import json as _json
    if kwargs.get("out") is not None:
        from pathlib import Path as _Path
        _Path(kwargs["out"]).parent.mkdir(parents=True, exist_ok=True)
        _need_core().write_output(raw["json"], str(kwargs["out"]))
    return {"file": _json.loads(raw["json"]), "json": raw["json"], "kernel": raw["kernel"],
            "optimiser_status": raw["status"], "evaluations": raw["evaluations"]}


def _duct(raw: dict, kwargs: dict) -> dict:
    import json as _json
    from . import io as _io
    result = {
        "summary": _json.loads(raw["summary_json"]),
        "probes": [_io.read_csv_text(t, f"probe_{i}.csv").to_dict() for i, t in enumerate(raw["probe_csv"])],
        "dispersion": (_io.read_csv_text(raw["dispersion_csv"], "dispersion_measured.csv").to_dict()
                       if raw["dispersion_csv"] else None),
        "run_toml": raw["run_toml"],
    }
    # With ``out`` the files were written into it as the run went (sphdrp._core.run).
    return result


def _define(command: str, name: str, summary: str, returns: str, post=None, examples: str = "",
            python_defaults: dict | None = None):
    from . import _api
    if _core is None:
        def unavailable(**kwargs):
            _need_core()
        unavailable.__name__ = name
        unavailable.__doc__ = summary + "\n\n(sphdrp._core is not importable in this environment.)"
        return unavailable
    return _api.make(lambda: _core, command, name, summary, returns, post, examples=examples,
                     python_defaults=python_defaults)


kernels_eval = _define(
    "kernels eval", "kernels_eval",
    "``sphdrp kernels eval``: the normalised kernel W(r = q, h = 1) and dW/dr at the given q.",
    "dict\n    NumPy columns q, w, dwdq (also under ``samples``) and ``metadata``.", _document,
    ">>> import sphdrp\n>>> sphdrp.kernels_eval(kernel='cubic', dim=1, at=[0.0])['w'][0]\n0.6666666666666666")
curve = _define(
    "curve", "curve",
    "``sphdrp curve``: the modified wavenumber kbar dx against k dx (Eq. 20), with the phase and group "
    "velocity ratios.",
    "dict\n    NumPy columns kdx, kbar_dx, abs_error, phase_velocity, group_velocity, the selection "
    "(kernel, q, dim, lattice, ...) and ``metadata``.", _document,
    ">>> import sphdrp\n>>> c = sphdrp.curve(kernel='cubic', q=1.02, n=400)\n>>> c['kdx'].shape\n(400,)")
kstar = _define(
    "kstar", "kstar",
    "``sphdrp kstar``: the deviating point k*dx, the smallest k dx > 0 where the criterion fails, and "
    "points per wavelength PPW = 2 pi / k*dx.",
    "dict\n    kstar_dx, ppw (None when k*dx = 0), status, note, criterion, tol, the selection and "
    "``metadata``, as ``sphdrp kstar --format json``.", None,
    ">>> import sphdrp\n>>> round(sphdrp.kstar(kernel='cubic', q=1.02)['kstar_dx'], 4)\n0.3812",
    python_defaults={"quiet": True})
sweep = _define(
    "sweep", "sweep",
    "``sphdrp sweep``: k*dx against q = h/dx (Figure 4), with its local peaks.",
    "dict\n    NumPy columns q, kstar_dx, ppw, neighbours and the list ``peaks``.", _document,
    python_defaults={"quiet": True})
stability = _define(
    "stability", "stability",
    "``sphdrp stability``: the exact stability limit C_max = nu_max / max_k |Ghat(k)| dx of the fully "
    "discrete scheme (leapfrog nu_max = 2, rk4 2 sqrt 2) and the fully discrete dispersion against k dx "
    "and the CFL number; with q_min, q_max, q_step the table ``limits`` against q instead.",
    "dict\n    max_symbol_norm, kdx_at_max_*, upper_bound, cfl_max_leapfrog, cfl_max_rk4, the list "
    "``limits`` and the table ``points`` (or ``limits``) as NumPy columns.", _document)
wcsph = _define(
    "wcsph", "wcsph",
    "``sphdrp wcsph``: the linear dispersion and damping of weakly-compressible SPH with moving "
    "particles (background pressure, artificial and laminar viscosity, density diffusion, first-moment "
    "correction; semi-discrete or through one step of leapfrog, rk4 or verlet at ``cfl``).",
    "dict\n    The model's fields, max_growth_rate, unstable and the table ``modes`` (kdx, mode, c_phase, "
    "c_group, growth_rate, unstable) as NumPy columns.", _document,
    ">>> import sphdrp\n>>> w = sphdrp.wcsph(kernel='cubic', q=1.3, lattice='line', kdx=[0.5])\n"
    ">>> w['mode'][0]\n'longitudinal'")
plan = _define(
    "plan", "plan",
    "``sphdrp plan``: the cheapest kernel, q, dx, dt and integrator whose predicted phase error over "
    "``distance`` (m) at ``fmax`` (Hz) stays <= ``max_phase_error`` (rad), and the Pareto front of "
    "predicted error against predicted wall time.",
    "dict\n    The problem, ``recommendation`` and ``best_builtin`` (None with ``builtin_reason``), "
    "``speedup_vs_builtin``, the table ``front`` as NumPy columns (with validate > 0 the table "
    "``validation`` and the list ``front``) and ``infeasible``.", _document,
    python_defaults={"quiet": True})
paper = _define(
    "paper", "paper",
    "``sphdrp paper``: the paper's Figures 2-4 and its stated numbers beside the toolkit's. The files "
    "are written into ``out`` only when ``out`` is given.",
    "dict\n    ``values`` (paper_values.json as a dict) and ``files`` ({name: text}).", _paper)
design = _define(
    "design", "design",
    "``sphdrp design``: a DRP-style kernel optimised with NLopt. With ``out`` the kernel file is also "
    "written, and ``sphdrp.curve(kernel=out)`` etc. use it (q defaults to the design q).",
    "dict\n    ``file`` (the kernel file as a dict), ``json`` (its text), ``kernel`` (the "
    "sphdrp.Kernel), ``optimiser_status``, ``evaluations``.", _design,
    python_defaults={"quiet": True})
duct = _define(
    "duct", "duct",
    "``sphdrp duct``: the 2D duct of Section 5 (Figure 6), compared with the exact pulse and with the "
    "dispersion analysis's prediction. The files are written into ``out`` only when ``out`` is given, "
    "as the run goes (a non-empty ``out`` is refused unless ``overwrite``); Ctrl-C stops the run at "
    "the next step, writes the record so far (``complete``: false) and raises KeyboardInterrupt. "
    "With ``checkpoint_every`` (and ``out``) the run is checkpointed into ``out``; ``resume=DIR`` "
    "continues a stopped run in DIR to the records an uninterrupted run writes.",
    "dict\n    ``summary`` (summary.json as a dict), ``probes`` (NumPy columns t, p, p_exact, "
    "p_predicted, u, v per probe), ``dispersion`` (dispersion_measured.csv's columns, or None), "
    "``run_toml`` (run.toml's text: every option as resolved; with ``out`` it is written there first, "
    "and ``sphdrp duct --config out/run.toml`` runs the same duct).", _duct,
    python_defaults={"quiet": True})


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
