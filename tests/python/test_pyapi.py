"""sphdrp as a scientific Python package (issue 15, item 7): numpydoc docstrings with
Parameters, Returns (every member with its unit) and runnable Examples on every function; one
result type (sphdrp.Result: a mapping of NumPy arrays with metadata and units); functions
vectorised over q, tol and theta; errors naming the Python keyword, never a command-line flag;
and a module docstring that is an overview."""

from __future__ import annotations

import doctest
import inspect
import math
import re
from pathlib import Path

import numpy as np
import pytest

import sphdrp

# Every exported function with a summary (those _define makes, one per subcommand, and kernels):
# a function added for a new subcommand is checked here without editing this file.
EXPORTED = [n for n in sphdrp.__all__ if callable(getattr(sphdrp, n, None)) and getattr(getattr(sphdrp, n), "summary", None)]
assert {"kernels", "kernels_eval", "curve", "kstar", "sweep", "stability", "plan", "paper", "design", "duct"} <= set(EXPORTED)
ROOT = Path(__file__).resolve().parents[2]


def _functions():
    return [getattr(sphdrp, n) for n in EXPORTED]


# ---- docstrings ----------------------------------------------------------------------------

@pytest.mark.parametrize("name", EXPORTED)
def test_every_function_has_numpydoc_parameters_returns_and_examples(sp, name):
    doc = inspect.getdoc(getattr(sp, name))
    for section in ("Returns\n-------", "Examples\n--------"):
        assert section in doc, (name, section)
    if name != "kernels":
        assert "Parameters\n----------" in doc and "Raises\n------" in doc
    assert ">>> " in doc.split("Examples\n--------")[1]


@pytest.mark.parametrize("name", EXPORTED)
def test_docstrings_spell_keywords_not_flags(sp, name):
    # A flag may appear only inside a command line shown as such (``sphdrp duct --config ...``).
    doc = inspect.getdoc(getattr(sp, name))
    doc = re.sub(r"``sphdrp [^`]*``", "", doc)
    assert not re.findall(r"(?<![-\w])--[a-z][\w-]*", doc), name


@pytest.mark.parametrize("name", ["kernels_eval", "curve", "kstar", "sweep", "stability", "plan"])
def test_returns_lists_each_member_with_its_unit(sp, name):
    doc = inspect.getdoc(getattr(sp, name))
    returns = doc.split("Returns\n-------")[1].split("Raises\n------")[0]
    members = dict(re.findall(r"- ``(\w+)`` \[([^\]]+)\]", returns))
    assert members, returns
    q = sp._core.quantities()
    for m, unit in members.items():
        entry = q.get(m) or sp._core.quantity(m)
        assert entry["unit"] == unit, m


@pytest.mark.parametrize("name", ["curve", "kstar", "stability", "sweep", "design", "duct"])
def test_swept_parameters_are_documented_as_arrays(sp, name):
    f = getattr(sp, name)
    doc = inspect.getdoc(f)
    assert f.swept, name
    for p in f.swept:
        assert re.search(rf"^{p} : float or array_like of float, optional$", doc, re.M), (name, p)
    assert "result.shape" in doc


def _run_doctests(obj, name):
    parser = doctest.DocTestParser()
    test = parser.get_doctest(obj.__doc__ or "", {"sphdrp": sphdrp, "np": np}, name, None, 0)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS)
    out = []
    runner.run(test, out=out.append)
    return runner.summarize(verbose=False), "".join(out)


@pytest.mark.parametrize("name", EXPORTED + ["Kernel", "<module>"])
def test_docstring_examples_run(sp, name, tmp_path, monkeypatch):
    # Every example of every exported function (and of the module docstring and the Kernel
    # class) runs and prints what it shows, so that the documentation cannot rot.
    monkeypatch.chdir(tmp_path)
    obj = sp if name == "<module>" else getattr(sp, name)
    (failed, attempted), report = _run_doctests(obj, name)
    assert attempted > 0, name
    assert failed == 0, report


def test_module_docstring_is_an_overview(sp):
    doc = sp.__doc__
    assert "dx = 1" in doc and "q = h/dx" in doc
    for name in EXPORTED:
        assert re.search(rf"^{name}\(\)\s+\S", doc, re.M), name
    assert "Result" in doc and "units" in doc
    text = _help_text(sp)
    assert "FUNCTIONS" in text or "Functions" in text


def _help_text(obj) -> str:
    import pydoc
    return pydoc.render_doc(obj, renderer=pydoc.plaintext)


def test_class_docstrings(sp):
    assert "Attributes" in sp.Result.__doc__ and "shape" in sp.Result.__doc__
    assert len(sp.Kernel.__doc__.splitlines()) > 3
    assert "Examples" in sp.Kernel.__doc__


# ---- one result shape ----------------------------------------------------------------------

CALLS = {
    "kernels": dict(),
    "kernels_eval": dict(kernel="cubic", at=[0.0, 0.5]),
    "curve": dict(kernel="cubic", q=1.02, n=5),
    "kstar": dict(kernel="cubic", q=1.02),
    "sweep": dict(kernel="cubic", dim=1, q_min=1.0, q_max=1.2, q_step=0.1),
    "stability": dict(kernel="cubic", q=1.02, n=3),
}


@pytest.mark.parametrize("name", sorted(CALLS))
def test_every_function_returns_a_result_with_metadata_and_units(sp, name):
    r = getattr(sp, name)(**CALLS[name])
    assert isinstance(r, sp.Result) and isinstance(r, dict)
    assert r.metadata["tool"] == "sphdrp" and r.metadata is r["metadata"]
    assert r.shape == ()
    for c in r.columns:
        assert c in r.units, c
        assert r[c] is r[r.table][c]
        assert getattr(r, c) is r[c]
    for k, v in r.items():
        if k not in ("metadata", "table", r.table):
            assert k in r.units, (name, k)


def test_result_rows_and_describe(sp):
    k = sp.kernels()
    rows = k.rows()
    assert rows[0]["name"] == k["name"][0] and rows[0]["support_factor"] == 2.0
    d = sp.curve(kernel="cubic", q=1.02, n=3).describe()
    assert "kbar_dx [1]: kbar dx" in d


# ---- vectorised over q, tol, theta ---------------------------------------------------------

def test_kstar_over_an_array_of_q_equals_the_loop(sp):
    qs = np.array([1.02, 1.3, 1.5, 2.02])
    r = sp.kstar(kernel="cubic", q=qs)
    assert r.shape == (4,) and r.swept == ("q",)
    loop = [sp.kstar(kernel="cubic", q=float(q)) for q in qs]
    np.testing.assert_array_equal(r["kstar_dx"], [x["kstar_dx"] for x in loop])
    np.testing.assert_array_equal(r["q"], qs)
    assert r["ppw"].dtype == float and r["status"].dtype.kind == "U"
    assert list(r["kernel"]) == ["cubic"] * 4
    assert r["metadata"]["tool"] == "sphdrp" and isinstance(r["metadata"]["command_line"], str)
    # A metadata member that differs between the calls becomes the list of the calls' values.
    t = sp.kstar(kernel="cubic", q=1.02, tol=[0.005, 0.001])
    assert isinstance(t.metadata["criterion"], list) and len(t.metadata["criterion"]) == 2


def test_q_tol_theta_broadcast(sp):
    r = sp.kstar(kernel="cubic", q=[1.02, 1.3], tol=[[0.005], [0.001], [0.01]], theta=[0.0, 30.0])
    assert r.shape == (3, 2)
    assert r["kstar_dx"][1, 1] == sp.kstar(kernel="cubic", q=1.3, tol=0.001, theta=30.0)["kstar_dx"]
    np.testing.assert_array_equal(r["tol"][:, 0], [0.005, 0.001, 0.01])
    np.testing.assert_array_equal(r["theta"], [[0.0, 30.0]] * 3)


def test_curve_over_q_stacks_columns_with_a_leading_axis(sp):
    c = sp.curve(kernel="cubic", q=np.array([1.02, 2.02]), n=50)
    assert c["kbar_dx"].shape == (2, 50) and c["points"]["kbar_dx"] is c["kbar_dx"]
    np.testing.assert_array_equal(c["kbar_dx"][1], sp.curve(kernel="cubic", q=2.02, n=50)["kbar_dx"])
    assert c.columns == ("kdx", "kbar_dx", "abs_error", "phase_velocity", "group_velocity")


def test_sweep_over_theta(sp):
    s = sp.sweep(kernel="cubic", q_min=1.0, q_max=1.2, q_step=0.1, theta=[0, 45])
    assert s["kstar_dx"].shape == (2, 3)
    assert s["theta_deg"].tolist() == [0.0, 45.0]


def test_swept_scalars_and_zero_d_arrays_are_single_calls(sp):
    a = sp.kstar(kernel="cubic", q=np.float64(1.02))
    b = sp.kstar(kernel="cubic", q=np.array(1.02))
    assert a.shape == b.shape == () and a["kstar_dx"] == b["kstar_dx"]


def test_swept_errors_name_the_keyword(sp):
    with pytest.raises(ValueError, match=r"^q: -1(\.0)? must be"):
        sp.kstar(kernel="cubic", q=[1.02, -1.0])
    with pytest.raises(TypeError, match="argument 'q' must be a number or an array of numbers"):
        sp.kstar(kernel="cubic", q=["a", "b"])
    with pytest.raises(ValueError, match="^q: an empty array"):
        sp.kstar(kernel="cubic", q=[])
    with pytest.raises(ValueError, match="do not broadcast"):
        sp.kstar(kernel="cubic", q=[1.0, 1.1], tol=[0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="^out: "):
        sp.duct(q=[1.02, 1.3], out="never-written")
    assert not Path("never-written").exists()


def test_a_field_that_takes_a_list_is_not_swept(sp):
    # plan's q is a list of candidates (type reals), not a parameter to sweep.
    assert "q" not in sp.plan.swept


# ---- errors spelled for Python -------------------------------------------------------------

BASE = {
    "kernels eval": dict(kernel="cubic", at=[0.5]),
    "curve": dict(kernel="cubic", q=1.02, n=4),
    "kstar": dict(kernel="cubic", q=1.02),
    "sweep": dict(kernel="cubic", dim=1, q_min=1.0, q_max=1.1, q_step=0.1),
    "stability": dict(kernel="cubic", q=1.02, n=3),
    "plan": dict(fmax=1000, distance=17, max_phase_error=0.1, kernels="cubic", q=[1.02], integrators="leapfrog",
                 cfl_fractions=[0.5]),
    "paper": dict(n=10, q_step=0.1),
    "design": dict(dim=1, radius=2.1, objective="tam-webb", eta=1.0, max_evaluations=20, starts=1),
    "duct": dict(length=1.5, height=0.06, t_end=0.001),
}
BAD = {"real": math.nan, "integer": -(10 ** 15), "text": "", "reals": [math.nan], "texts": [""]}


def _bad_calls(sp):
    by_command = {getattr(sp, n).command: getattr(sp, n) for n in EXPORTED if hasattr(getattr(sp, n), "command")}
    for command in sp._core.commands():
        fn = by_command.get(command)
        assert fn is not None, f"no Python function for `sphdrp {command}`"
        for f in sp._core.fields(command):
            if f["type"] == "flag" or f["name"] in ("out", "resume", "config"):
                continue
            if command not in BASE and f["type"] not in ("text", "texts"):
                continue  # no small base call known: only what is refused before any computation
            kw = dict(BASE.get(command, {}))
            kw[f["name"]] = BAD[f["type"]]
            yield command, f["name"], fn, kw


def test_every_bad_value_of_every_field_is_refused_with_the_python_name(sp, tmp_path, monkeypatch):
    # Each command's fields, one at a time, with a bad value: the message (if refused) names
    # keywords as Python spells them, never `--flag`.
    monkeypatch.chdir(tmp_path)
    checked = 0
    for command, field, fn, kw in _bad_calls(sp):
        try:
            fn(**kw)
        except (ValueError, TypeError, RuntimeError) as e:
            msg = str(e)
            assert "--" not in msg, (command, field, msg)
            checked += 1
    assert checked > 50


def test_a_deep_error_with_a_relation_names_the_keyword(sp):
    # plan --validate with no qualifying front setting: the limit is named as the keyword.
    with pytest.raises(ValueError) as e:
        sp.plan(**BASE["plan"], validate=1, validate_max_wall=1e-6)
    assert "validate_max_wall" in str(e.value) and "--" not in str(e.value)


def test_no_library_message_spells_a_command_line_flag():
    # The class: library code names parameters (`kdx_max` in backticks, spelled by each front end),
    # never `--kdx-max`. A flag in a string literal is allowed only in a command to reproduce a
    # result ("sphdrp kstar --kernel ...", composed piece by piece in paper_report.cpp).
    offenders = []
    for path in sorted((ROOT / "src" / "sphdrp").rglob("*.cpp")):
        text = path.read_text()
        text = re.sub(r"//[^\n]*", "", text)
        for m in re.finditer(r'"((?:[^"\\\n]|\\.)*)"', text):
            lit = m.group(1)
            if (re.search(r"(^|[\s(`])--[a-z]", lit) and "sphdrp " not in lit
                    and path.name != "paper_report.cpp"):
                offenders.append(f"{path.relative_to(ROOT)}: \"{lit}\"")
    assert not offenders, "\n".join(offenders)


# ---- units in the files ----------------------------------------------------------------------

def test_the_csv_units_are_the_results_units(sp, cli):
    # The CLI's CSV carries '# units.<name>:' lines (column names unchanged); sphdrp.io reads
    # them, and they equal the Python result's units.
    from conftest import run_cli
    from sphdrp import io
    t = io.read_csv_text(run_cli(cli, "curve", "--kernel", "cubic", "--q", "1.02", "--n", "3").stdout)
    assert t.columns == ["kdx", "kbar_dx", "abs_error", "phase_velocity", "group_velocity"]
    units = sp.curve(kernel="cubic", q=1.02, n=3).units
    assert t.units == units and t.units["kdx"] == "1"
