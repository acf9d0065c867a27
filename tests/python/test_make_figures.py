"""The main job's figure step: make_figures.py writes every figure it has data for (PNG + SVG),
skips the others with a message, writes index.md and a Figures section into report.md."""

from __future__ import annotations

import shutil
import subprocess

import pytest

from conftest import png_ok, run_script


def test_make_figures_on_small_data(small_data, tmp_path):
    data = tmp_path / "out"
    shutil.copytree(small_data, data)
    (data / "report.md").write_text("# report\n\nbody\n")
    p = run_script("make_figures.py", "--data", str(data), "--duct", str(data / "duct"),
                   "--kernels", str(tmp_path / "no-kernels"), "--quick")
    assert p.returncode == 0, p.stdout + p.stderr
    figs = data / "figures"
    for name in ("fig2", "fig3", "fig4", "fig6", "fig_stencils", "fig_polar"):
        assert png_ok(figs / f"{name}.png"), name
        assert (figs / f"{name}.svg").stat().st_size > 5000
    assert "fig_design: skipped" in p.stdout
    index = (figs / "index.md").read_text()
    assert "fig2.png" in index and "python/scripts/fig2.py" in index and "Not written" in index
    report = (data / "report.md").read_text()
    assert report.startswith("# report") and "## Figures" in report
    # Re-running replaces the section instead of appending a second one.
    p = run_script("make_figures.py", "--data", str(data), "--duct", str(data / "duct"),
                   "--kernels", str(tmp_path / "no-kernels"), "--quick", "--only", "fig2")
    assert p.returncode == 0, p.stderr
    assert (data / "report.md").read_text().count("## Figures") == 1


def test_make_figures_rejects_unknown_figure(tmp_path):
    p = run_script("make_figures.py", "--data", str(tmp_path), "--only", "fig99")
    assert p.returncode == 2
    assert p.stderr.strip().startswith("--only: unknown figure(s) fig99")


def test_main_job_paper_output(cli, tmp_path, sp):
    """`sphdrp paper --out DIR` then make_figures.py, as scripts/run_paper.sh does."""
    h = subprocess.run([cli, "paper", "--help"], capture_output=True, text=True)
    if h.returncode != 0:
        pytest.skip("this build's sphdrp has no `paper` subcommand yet")
    out = tmp_path / "out"
    p = subprocess.run([cli, "paper", "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    p = run_script("make_figures.py", "--data", str(out), "--out", str(out / "figures"), "--quick",
                   "--only", "fig2,fig3,fig4")
    assert p.returncode == 0, p.stdout + p.stderr
    for name in ("fig2", "fig3", "fig4"):
        assert png_ok(out / "figures" / f"{name}.png")
    assert "## Figures" in (out / "report.md").read_text()
