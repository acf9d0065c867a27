"""sphdrp.design equals `sphdrp design` (same kernel file but for the provenance's command and
timing), fails like it, and its kernel files work everywhere a kernel name does: in the
bindings as on the command line, and in the design figure."""

from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import png_ok, run_cli, python_spelling

from sphdrp import figures

SMALL = dict(dim=1, radius=2.1, objective="tam-webb", eta=1.0)
SMALL_ARGS = ["--dim", "1", "--radius", "2.1", "--objective", "tam-webb", "--eta", "1"]


@pytest.fixture(scope="module")
def design(sp):
    if "design" not in sp._core.commands():
        pytest.fail("sphdrp._core was built without sphdrp::design")
    return sp.design


def _comparable(file: dict) -> dict:
    f = json.loads(json.dumps(file))
    f.get("provenance", {}).pop("command", None)
    f.get("provenance", {}).pop("elapsed_s", None)
    for t in f.get("radius_search", {}).get("tried", []):
        t.pop("elapsed_s", None)
    return f


def test_design_equals_cli(design, cli, tmp_path):
    out = tmp_path / "k.json"
    run_cli(cli, "design", *SMALL_ARGS, "--out", str(out), "--quiet")
    r = design(**SMALL)
    assert _comparable(json.loads(out.read_text())) == _comparable(r["file"])
    assert r["kernel"].name == r["file"]["name"]


def test_kernel_file_everywhere(design, sp, cli, tmp_path):
    path = tmp_path / "designed.json"
    r = design(**SMALL, out=str(path))
    ks = sp.kstar(kernel=str(path))  # q defaults to the design q
    c = json.loads(run_cli(cli, "kstar", "--kernel", str(path), "--format", "json").stdout)
    assert ks["kstar_dx"] == c["kstar_dx"]
    # the design's own measurement of k*dx, from the same kernel data
    assert ks["kstar_dx"] == pytest.approx(r["file"]["achieved"]["kstar_dx"], rel=1e-9)
    k = sp.Kernel(str(path))
    q = k.design_q
    x = np.linspace(0, k.support_radius(q), 2001)
    # normalised in 1D: integral over [-R, R] of W = 1
    assert 2 * np.trapz(k.value(x, q, 1), x) == pytest.approx(1.0, abs=1e-6)
    cv = sp.curve(kernel=str(path), n=50)
    cc = json.loads(run_cli(cli, "curve", "--kernel", str(path), "--n", "50", "--format", "json").stdout)
    np.testing.assert_array_equal(cv["kbar_dx"], [p["kbar_dx"] for p in cc[cv["table"]]])


@pytest.mark.parametrize("args,kw", [
    (["--eta", "x"], dict(eta="x")),
    (["--lattice", "hex", "--dim", "3"], dict(lattice="hex", dim=3)),
    (["--objective", "best"], dict(objective="best")),
    (["--criterion", "group"], dict(criterion="group")),
    (["--starts", "0"], dict(starts=0)),
    (["--radius", "-1"], dict(radius=-1)),
    (["--radius", "9"], dict(radius=9)),
])
def test_design_errors_match_cli(design, cli, tmp_path, args, kw):
    p = run_cli(cli, "design", *args, "--out", str(tmp_path / "k.json"), "--quiet", check=False)
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip()
    assert line.startswith("sphdrp design: ") and "\n" not in line
    with pytest.raises(ValueError) as e:
        design(**kw)
    assert str(e.value) == python_spelling(line[len("sphdrp design: "):])


def test_design_figure(design, tmp_path):
    d = tmp_path / "kernels"
    design(**SMALL, out=str(d / "a.json"))
    design(dim=1, radius=3.1, objective="tam-webb", eta=1.5, name="wide", out=str(d / "b.json"))
    paths = figures.make_fig_design(d, tmp_path / "fig_design")
    assert png_ok(paths[0])


# A fully discrete design (--integrator --cfl): the leapfrog scheme's phase speed at C = 1.2.
FULLY_DISCRETE = dict(dim=1, radius=3.1, criterion="phase", tol=1e-3, integrator="leapfrog", cfl=1.2)
FULLY_DISCRETE_ARGS = ["--dim", "1", "--radius", "3.1", "--criterion", "phase", "--tol", "1e-3",
                       "--integrator", "leapfrog", "--cfl", "1.2"]


def test_fully_discrete_design_equals_cli(design, cli, tmp_path):
    out = tmp_path / "fd.json"
    run_cli(cli, "design", *FULLY_DISCRETE_ARGS, "--out", str(out), "--quiet")
    r = design(**FULLY_DISCRETE)
    f = r["file"]
    assert f["objective"]["integrator"] == "leapfrog"
    assert f["objective"]["cfl"] == 1.2
    assert f["objective"]["accumulated"] is False
    assert f["achieved"]["cfl_limit"] > 1.2  # stable at its design CFL number
    assert _comparable(json.loads(out.read_text())) == _comparable(f)


@pytest.mark.parametrize("args,kw", [
    (["--integrator", "leapfrog"], dict(integrator="leapfrog")),
    (["--cfl", "1.2"], dict(cfl=1.2)),
    (["--accumulated"], dict(accumulated=True)),
    (["--accumulated", "--cfl", "1.2"], dict(accumulated=True, cfl=1.2)),
    (["--integrator", "euler", "--cfl", "1"], dict(integrator="euler", cfl=1)),
    (["--integrator", "rk4", "--cfl", "1"], dict(integrator="rk4", cfl=1)),  # criterion abs
    (["--integrator", "leapfrog", "--cfl", "11", "--criterion", "phase"],
     dict(integrator="leapfrog", cfl=11, criterion="phase")),
    (["--integrator", "leapfrog", "--cfl", "0", "--criterion", "phase"],
     dict(integrator="leapfrog", cfl=0, criterion="phase")),
    (["--integrator", "leapfrog", "--cfl", "1", "--criterion", "phase", "--dim", "3"],
     dict(integrator="leapfrog", cfl=1, criterion="phase", dim=3)),
    (["--integrator", "leapfrog", "--cfl", "1", "--criterion", "phase", "--robust-q", "0.1"],
     dict(integrator="leapfrog", cfl=1, criterion="phase", robust_q=0.1)),
])
def test_fully_discrete_errors_match_cli(design, cli, tmp_path, args, kw):
    test_design_errors_match_cli(design, cli, tmp_path, args, kw)


# --target-ppw: the radius chosen by lattice shells (the line: 1.1, 2.1, 3.1 dx for 4.5 PPW).
def test_target_ppw_equals_cli_and_records_every_radius(design, cli, tmp_path):
    out = tmp_path / "t.json"
    run_cli(cli, "design", "--target-ppw", "4.5", "--out", str(out), "--quiet")
    r = design(target_ppw=4.5)
    f = r["file"]
    assert _comparable(json.loads(out.read_text())) == _comparable(f)
    s = f["radius_search"]
    assert [t["radius"] for t in s["tried"]] == [1.1, 2.1, 3.1]
    assert s["tried"][-1]["kstar_dx"] >= s["target_kstar_dx"] > s["tried"][-2]["kstar_dx"]
    assert f["design"]["radius"] == 3.1


def test_a_radius_without_a_new_shell_warns(design):
    with pytest.warns(UserWarning, match="^radius 3.6 adds no lattice shell over radius 3.1: "):
        r = design(radius=3.6)
    assert r["file"]["notes"][0].startswith("radius 3.6 adds no lattice shell")


@pytest.mark.parametrize("args,kw", [
    (["--target-ppw", "4", "--radius", "3.1"], dict(target_ppw=4, radius=3.1)),
    (["--target-ppw", "nan"], dict(target_ppw=float("nan"))),
    (["--target-ppw", "2"], dict(target_ppw=2)),
    (["--target-ppw", "4", "--max-radius", "2.5"], dict(target_ppw=4, max_radius=2.5)),
    (["--max-radius", "3"], dict(max_radius=3)),
])
def test_target_ppw_errors_match_cli(design, cli, tmp_path, args, kw):
    test_design_errors_match_cli(design, cli, tmp_path, args, kw)
