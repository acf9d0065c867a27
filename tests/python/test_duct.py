"""sphdrp.duct equals `sphdrp duct` (same summary, same probe series to the last digit), fails
like it, and its output feeds Figure 6. Small scenes only (a 1.2 m x 0.18 m duct)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import png_ok, run_cli, python_spelling

from sphdrp import figures, io

SMALL = ["--length", "1.2", "--height", "0.18"]
TIMING = {"wall_s", "setup_s", "particle_steps_per_s", "achieved_bandwidth_gb_s"}


@pytest.fixture(scope="module")
def duct(sp):
    if "duct" not in sp._core.commands():
        pytest.fail("sphdrp._core was built without sphdrp::acoustics")
    return sp.duct


def _comparable(d: dict) -> dict:
    """A summary without what differs between two runs of the same duct: the timings, how the run
    was started (``command_line``) and the record files, written only into an ``out``."""
    r = {k: v for k, v in d.items() if k not in TIMING and k != "command_line"}
    r["files"] = [f for f in d["files"] if f not in ("run.toml", "kernel.json")]
    return r


def test_duct_equals_cli(duct, cli, tmp_path):
    out = tmp_path / "cli"
    run_cli(cli, "duct", *SMALL, "--q", "2.02", "--probe", "0.6,0.09", "--probe", "0.9,0.09",
            "--out", str(out), "--quiet")
    r = duct(length=1.2, height=0.18, q=2.02, probe=[(0.6, 0.09), "0.9,0.09"])
    s = json.loads((out / "summary.json").read_text())
    assert _comparable(s) == _comparable(r["summary"])
    assert len(r["probes"]) == 2
    for i in range(2):
        t = io.read_csv(out / f"probe_{i}.csv")
        assert t.columns == ["t", "p", "p_exact", "p_predicted", "u", "v"]
        for c in t.columns:
            np.testing.assert_array_equal(t[c], r["probes"][i][c])
    assert r["dispersion"] is not None
    m = io.read_csv(out / "dispersion_measured.csv")
    for c in m.columns:
        np.testing.assert_array_equal(m[c], r["dispersion"][c])


def test_duct_physics_is_sane(duct):
    # Independent checks: the exact pulse peaks at A = 0.5 Pa, the SPH pulse arrives close to it,
    # and the analysis predicts the simulated waveform better than the exact solution does.
    r = duct(length=1.2, height=0.18)
    p = r["probes"][0]
    assert np.max(p["p_exact"]) == pytest.approx(0.5, rel=1e-3)
    err = r["summary"]["probes"][0]["rel_l2_error"]
    assert 0 < err < 0.2
    pred = np.linalg.norm(p["p"] - p["p_predicted"]) / np.linalg.norm(p["p_exact"])
    assert pred < 0.1 * err  # the analysis explains the error (issue 4's target)
    # summary.json measures over the pulse window, here over the whole record, which holds
    # the window: the window's difference cannot be larger.
    window = r["summary"]["probes"][0]["prediction_rel_diff"]
    assert 0 < window <= pred * (1 + 1e-6)


@pytest.mark.parametrize("args,kw", [
    (["--dx", "-1"], dict(dx=-1)),
    (["--q", "nan"], dict(q=math.nan)),
    (["--integrator", "euler"], dict(integrator="euler")),
    (["--pml-order", "9"], dict(pml_order=9)),
    (["--operator", "fast"], dict(operator="fast")),
    (["--probe", "100,0.1"], dict(probe=[(100, 0.1)])),
    (["--probe", "1;2"], dict(probe=["1;2"])),
    (["--config", "/nonexistent/duct.toml"], dict(config="/nonexistent/duct.toml")),
    (["--dt", "1e-3"], dict(dt=1e-3)),
])
def test_duct_errors_match_cli(duct, cli, tmp_path, args, kw):
    p = run_cli(cli, "duct", *args, "--out", str(tmp_path / "o"), "--quiet", check=False)
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip()
    assert line.startswith("sphdrp duct: ") and "\n" not in line
    with pytest.raises(ValueError) as e:
        duct(**kw)
    assert str(e.value) == python_spelling(line[len("sphdrp duct: "):])
    assert not (tmp_path / "o").exists()


def test_figure6_from_real_runs(duct, tmp_path):
    for q in (1.02, 2.02):
        duct(length=1.2, height=0.18, q=q, out=str(tmp_path / "duct" / f"q{q}"))
    paths = figures.make_fig6([tmp_path / "duct"], tmp_path / "fig6")
    assert png_ok(paths[0])
    runs = [figures.load_duct_run(r) for r in figures.find_duct_runs([tmp_path / "duct"])]
    errs = {r["q"]: r["rel_l2_error"] for r in runs}
    assert set(errs) == {1.02, 2.02}
    assert errs[1.02] < errs[2.02]  # the paper's Figure 6 ordering, on a small duct


def test_duct_single_precision(duct, cli, tmp_path):
    # --precision single: fields, weights and stepping in float; the same tiny duct as above.
    kw = dict(length=1.2, height=0.18, q=2.02, probe=[(0.6, 0.09), (0.9, 0.09)])
    s = duct(**kw, precision="single")
    d = duct(**kw, precision="double")
    assert s["summary"]["precision"] == "single"
    assert d["summary"]["precision"] == "double"
    assert duct(**kw)["summary"]["precision"] == "double"  # the default
    for ps, pd in zip(s["probes"], d["probes"], strict=True):
        np.testing.assert_array_equal(ps["t"], pd["t"])
        np.testing.assert_array_equal(ps["p_exact"], pd["p_exact"])  # the exact solution stays double
        assert not np.array_equal(ps["p"], pd["p"])  # it did run in float
        assert np.max(np.abs(ps["p"] - pd["p"])) <= 1e-5 * np.max(np.abs(pd["p"]))
    # and the binding's single run is the command line's
    out = tmp_path / "cli"
    run_cli(cli, "duct", *SMALL, "--q", "2.02", "--probe", "0.6,0.09", "--probe", "0.9,0.09",
            "--precision", "single", "--out", str(out), "--quiet")
    assert _comparable(json.loads((out / "summary.json").read_text())) == _comparable(s["summary"])
    for i in range(2):
        t = io.read_csv(out / f"probe_{i}.csv")
        np.testing.assert_array_equal(t["p"], s["probes"][i]["p"])


@pytest.mark.parametrize("args,kw", [
    (["--precision", "quad"], dict(precision="quad")),
    (["--precision", "Single"], dict(precision="Single")),
    (["--precision", "single", "--operator", "naive"], dict(precision="single", operator="naive")),
])
def test_duct_precision_errors_match_cli(duct, cli, tmp_path, args, kw):
    test_duct_errors_match_cli(duct, cli, tmp_path, args, kw)


def test_duct_refuses_a_non_empty_out_unless_overwrite(duct, tmp_path):
    out = tmp_path / "old"
    out.mkdir()
    (out / "stray.csv").write_text("an earlier run")
    with pytest.raises(ValueError) as e:
        duct(length=1.2, height=0.18, out=str(out))
    assert str(e.value).startswith(f"out: '{out}' is not empty")
    assert "or overwrite to replace its contents" in str(e.value)
    assert [p.name for p in out.iterdir()] == ["stray.csv"]
    assert (out / "stray.csv").read_text() == "an earlier run"
    r = duct(length=1.2, height=0.18, out=str(out), overwrite=True)
    assert r["summary"]["complete"] is True
    assert sorted(p.name for p in out.iterdir()) == ["probe_0.csv", "run.toml", "summary.json"]
    assert "overwrite" not in r["summary"]["inputs"]
    # Without out nothing is written, and the texts are the same as the files'.
    r2 = duct(length=1.2, height=0.18)
    assert _comparable(r2["summary"]) == _comparable(json.loads((out / "summary.json").read_text()))


def test_paper_refuses_a_non_empty_out_before_computing(sp, tmp_path):
    out = tmp_path / "paper"
    out.mkdir()
    (out / "stray.md").write_text("old")
    with pytest.raises(ValueError, match=r"^out: .* is not empty"):
        sp.paper(out=str(out), q_step=0.1, n=20)
    assert (out / "stray.md").read_text() == "old"
    sp.paper(out=str(out), q_step=0.1, n=20, overwrite=True)
    assert not (out / "stray.md").exists()
    assert (out / "paper_values.json").exists()


CTRL_C = r"""
import sys, sphdrp
try:
    sphdrp.duct(t_end=2.0, out=sys.argv[1])
except KeyboardInterrupt:
    print("KeyboardInterrupt")
    sys.exit(130)
print("finished")
"""


def test_ctrl_c_stops_duct_at_the_next_step_and_raises_keyboard_interrupt(duct, tmp_path):
    # A 45455-step run (tens of seconds) interrupted once its first probe rows are on disk.
    import os
    import signal
    import subprocess
    import sys
    import time
    out = tmp_path / "run"
    p = subprocess.Popen([sys.executable, "-c", CTRL_C, str(out)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    probe = out / "probe_0.csv"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and p.poll() is None:
        if probe.exists() and probe.read_text().count("\n") > 300:
            break
        time.sleep(0.01)
    assert p.poll() is None, p.communicate()
    p.send_signal(signal.SIGINT)
    try:
        stdout, stderr = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        p.kill()
        pytest.fail("sphdrp.duct did not stop within 60 s of SIGINT")
    assert p.returncode == 130, stderr
    assert stdout.strip() == "KeyboardInterrupt"
    s = json.loads((out / "summary.json").read_text())
    assert s["complete"] is False
    assert s["stopped_reason"] == "SIGINT"
    t = io.read_csv(probe)
    assert t.columns == ["t", "p", "p_exact", "p_predicted", "u", "v"]
    assert len(t["t"]) == s["steps_completed"] > 0
    assert not [n.name for n in out.iterdir() if n.name.startswith(".") or ".tmp" in n.name]


def test_duct_tone_burst_and_correction(duct):
    # sphdrp.duct(source='tone-burst', ...): the exact burst in p_exact, recorded in the summary.
    r = duct(length=1.2, height=0.18, source="tone-burst", frequency=400.0, cycles=3,
             correction="first-moment", probe=[(0.6, 0.09)])
    s = r["summary"]
    assert s["source"] == {"kind": "tone-burst", "A": 0.5, "t0": 0.0, "frequency_hz": 400.0, "cycles": 3}
    assert s["inputs"]["correction"] == "first-moment"
    p = r["probes"][0]
    x = s["probes"][0]["position"][0]
    tau = p["t"] - x / 340.0
    inside = (tau >= 0) & (tau <= 3 / 400.0)
    exact = np.where(inside, 0.5 * np.sin(2 * np.pi * 400 * tau) * 0.5 * (1 - np.cos(2 * np.pi * 400 * tau / 3)), 0)
    np.testing.assert_allclose(p["p_exact"], exact, rtol=0, atol=1e-12)
    assert 0 < s["probes"][0]["rel_l2_error"] < 0.05
    assert duct(length=1.2, height=0.18)["summary"]["source"]["kind"] == "gaussian"


@pytest.mark.parametrize("args,kw,name", [
    (["--frequency", "400"], dict(frequency=400.0), "frequency"),
    (["--cycles", "3"], dict(cycles=3), "cycles"),
    (["--source", "tone-burst", "--frequency", "1e6"], dict(source="tone-burst", frequency=1e6), "frequency"),
    (["--source", "tone-burst", "--cycles", "0"], dict(source="tone-burst", cycles=0), "cycles"),
    (["--source", "tone-burst", "--bandwidth", "300"], dict(source="tone-burst", bandwidth=300.0), "bandwidth"),
    (["--source", "chirp"], dict(source="chirp"), "source"),
    (["--correction", "first-moment", "--operator", "naive"], dict(correction="first-moment", operator="naive"),
     "correction"),
])
def test_duct_source_errors_name_the_keyword(duct, cli, tmp_path, args, kw, name):
    test_duct_errors_match_cli(duct, cli, tmp_path, args, kw)
    with pytest.raises(ValueError, match=rf"^{name}\b"):
        duct(**kw)


def test_duct_writes_its_record_and_the_cli_reruns_it(sp, duct, cli, tmp_path):
    import tomllib
    out = tmp_path / "py"
    r = duct(length=1.2, height=0.18, q=1.3, integrator="rk4", probe=[(0.6, 0.09)], out=str(out))
    assert (out / "run.toml").read_text() == r["run_toml"]  # written, and returned
    record = tomllib.loads(r["run_toml"])
    assert record["q"] == 1.3 and record["integrator"] == "rk4" and record["probe"] == [[0.6, 0.09]]
    assert "out" not in record and "quiet" not in record  # where and how loudly: not recorded
    s = r["summary"]
    # The same options (TOML has no null: an unset one, kernel-sha256 of a built-in kernel, is left out).
    assert s["resolved"]["kernel-sha256"] is None
    assert {k: v for k, v in s["resolved"].items() if v is not None} == record
    assert s["version"] == sp.__version__ != "unknown"
    assert s["command_line"].startswith("python: sphdrp.duct(")
    assert "q=1.3" in s["command_line"] and "integrator='rk4'" in s["command_line"]
    assert s["files"][0] == "run.toml"
    # The command line runs the same duct from the record: the same probe series to the last bit.
    again = tmp_path / "cli"
    run_cli(cli, "duct", "--config", str(out / "run.toml"), "--out", str(again), "--quiet")
    assert (again / "probe_0.csv").read_text() == (out / "probe_0.csv").read_text()
    # Without out nothing is written, and the record names the same options.
    assert tomllib.loads(duct(length=1.2, height=0.18, q=1.3, integrator="rk4", probe=[(0.6, 0.09)])["run_toml"]) \
        == record


RESUMABLE = dict(length=1.2, height=0.09, t_end=0.5, probe=[(0.3, 0.045), (0.9, 0.045)], threads=1)


def test_duct_resume_continues_a_stopped_run_to_the_uninterrupted_record(duct, cli, tmp_path):
    # A run stopped by SIGTERM (the command line, a real signal) with checkpoints, continued by
    # sphdrp.duct(resume=DIR): the probe files are an uninterrupted sphdrp.duct run's, byte for byte.
    import signal
    import subprocess
    import time
    stopped = tmp_path / "stopped"
    args = [cli, "duct", "--length", "1.2", "--height", "0.09", "--t-end", "0.5", "--probe", "0.3,0.045",
            "--probe", "0.9,0.045", "--threads", "1", "--checkpoint-every", "4000", "--quiet",
            "--out", str(stopped)]
    p = subprocess.Popen(args, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    probe = stopped / "probe_0.csv"
    while time.monotonic() < deadline and p.poll() is None:
        if probe.exists() and probe.read_text().count("\n") > 20:
            break
        time.sleep(0.001)
    assert p.poll() is None, "the run ended before the signal"
    p.send_signal(signal.SIGTERM)
    p.communicate(timeout=60)
    assert p.returncode == -signal.SIGTERM
    first = json.loads((stopped / "summary.json").read_text())
    assert first["complete"] is False and "checkpoint.bin" in first["files"]

    r = duct(resume=str(stopped))
    s = r["summary"]
    assert s["complete"] is True
    assert s["resumed_from_step"] == first["steps_completed"]
    assert s["resume_command_line"].startswith("python: sphdrp.duct(") and "resume=" in s["resume_command_line"]
    assert not (stopped / "checkpoint.bin").exists()
    whole = tmp_path / "whole"
    w = duct(**RESUMABLE, out=str(whole))
    assert s["files"] == w["summary"]["files"]
    for name in ("probe_0.csv", "probe_1.csv", "dispersion_measured.csv"):
        assert (stopped / name).read_bytes() == (whole / name).read_bytes(), name
    for i in range(2):
        for c in r["probes"][i]:
            np.testing.assert_array_equal(r["probes"][i][c], w["probes"][i][c])
    # Nothing left to resume.
    with pytest.raises(ValueError, match=r"^resume: .*checkpoint.bin' does not exist"):
        duct(resume=str(stopped))


def test_duct_checkpoint_options_are_checked(duct, tmp_path):
    with pytest.raises(ValueError, match=r"^checkpoint_every: 0 is outside 1\.\.1000000000"):
        duct(**RESUMABLE, checkpoint_every=0, out=str(tmp_path / "a"))
    with pytest.raises((ValueError, TypeError), match="checkpoint_every"):
        duct(**RESUMABLE, checkpoint_every=1.5, out=str(tmp_path / "a"))
    with pytest.raises(ValueError, match=r"^checkpoint_every: needs out "):
        duct(**RESUMABLE, checkpoint_every=10)
    assert not (tmp_path / "a").exists()
    # A complete run with checkpoints leaves none behind, and its records are the plain run's.
    c = duct(**RESUMABLE, checkpoint_every=1000, out=str(tmp_path / "c"))
    assert not (tmp_path / "c" / "checkpoint.bin").exists()
    assert "checkpoint.bin" not in c["summary"]["files"]
    plain = duct(**RESUMABLE)
    for a, b in zip(c["probes"], plain["probes"], strict=True):
        for col in a:
            np.testing.assert_array_equal(a[col], b[col])
    (tmp_path / "c" / "checkpoint.bin").write_bytes(b"")
    with pytest.raises(ValueError, match=r"^resume: takes no other option but quiet and checkpoint_every "):
        duct(resume=str(tmp_path / "c"), q=2.0)
    with pytest.raises(ValueError, match=r"^resume: .*truncated"):
        duct(resume=str(tmp_path / "c"))
