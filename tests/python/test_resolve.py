"""sphdrp.resolve() equals `sphdrp resolve` and fails like it (src/sphdrp/api/resolve.hpp).

The issue's question (Wendland C2 at h = 1.3 dx, 2 kHz, 1 % of a cycle over 20 wavelengths) in
the three h conventions gives one answer, and the answer obeys its own definitions:
PPW = wavelength / dx, dt = C dx / c0, the stability margin 1 - C / C_max.
"""

from __future__ import annotations

import json
import math

import pytest

from conftest import assert_same_as_cli as _same, run_cli

pytestmark = pytest.mark.usefixtures("sp")

QUESTION = dict(kernel="wendland_c2", correction="first-moment", frequency=2000.0, wavelengths=20.0,
                phase_error_percent=1.0)


def _cli_json(cli, *args):
    return json.loads(run_cli(cli, "resolve", *args, "--format", "json").stdout)


def test_resolve_equals_cli(sp, cli):
    args = ["--kernel", "wendland_c2", "--q", "1.3", "--correction", "first-moment", "--frequency", "2000",
            "--wavelengths", "20", "--phase-error-percent", "1", "--cfl-fraction", "0.99"]
    doc = _cli_json(cli, *args)
    py = sp.resolve(q=1.3, cfl_fraction=0.99, **QUESTION)
    expected = {k: v for k, v in doc.items() if k != "metadata"}
    _same(expected, {k: py[k] for k in expected})
    assert doc["met"] and doc["cancellation"] and 42.5 < doc["ppw"] < 43.7


def test_answer_obeys_its_definitions(sp):
    r = sp.resolve(q=1.3, dt_rule=0.25, **QUESTION)
    assert r["met"] and not r["window"]
    assert math.isclose(r["ppw"], r["wavelength"] / r["dx"], rel_tol=1e-12)
    assert math.isclose(r["dt"], r["cfl"] * r["dx"] / r["c0"], rel_tol=1e-12)
    assert math.isclose(r["dt"], 0.25 * r["h"] / r["c0"], rel_tol=1e-12)
    assert math.isclose(r["stability_margin"], 1 - r["cfl"] / r["cfl_max"], rel_tol=1e-12)
    assert r["phase_error"] <= r["max_phase_error"]
    assert r["metadata"]["units"]["dx"] == "m"


def test_code_conventions_give_the_same_answer(sp):
    # For Wendland C2 PySPH's and DualSPHysics's h is sphdrp's (support 2h in all three).
    a = sp.resolve(q=1.3, cfl_fraction=0.5, **QUESTION)
    b = sp.resolve(hdx=1.3, cfl_fraction=0.5, **QUESTION)
    c = sp.resolve(coefh=1.3 / math.sqrt(2), cfl_fraction=0.5, **QUESTION)
    assert b["q"] == a["q"] and math.isclose(c["q"], 1.3, rel_tol=1e-15)
    assert b["ppw"] == a["ppw"]
    assert b["h_convention"] == "pysph" and c["h_convention"] == "dualsphysics"


def test_floor_warns_with_the_fix(sp):
    with pytest.warns(UserWarning, match="first-moment"):
        r = sp.resolve(kernel="cubic", q=1.02, frequency=2000.0, wavelengths=20.0, phase_error_percent=1.0)
    assert r["met"] is False and r["ppw"] is None


@pytest.mark.parametrize("kwargs,name", [
    (dict(frequency=2000.0, wavelength=0.17), "wavelength|frequency"),
    (dict(frequency=float("nan")), "frequency"),
    (dict(frequency=-1.0), "frequency"),
    (dict(frequency=2000.0, cfl_fraction=1.5), "cfl_fraction"),
    (dict(frequency=2000.0, dt=1.0), "dt"),
    (dict(frequency=2000.0, cfl=1.0, dt_rule=0.25), "cfl|dt_rule"),
])
def test_hostile_inputs_refused_by_name(sp, kwargs, name):
    base = dict(kernel="wendland_c2", q=1.3, wavelengths=20.0, phase_error_percent=1.0)
    base.update(kwargs)
    with pytest.raises(ValueError, match=name):
        sp.resolve(**base)
