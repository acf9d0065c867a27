"""The notebooks are stored without outputs and execute without error (quick parameters,
SPHDRP_NOTEBOOK_QUICK=1) under this interpreter's kernel, with a timeout per cell."""

from __future__ import annotations

import os
from pathlib import Path

import nbformat
import pytest

from conftest import REPO

NOTEBOOKS = sorted((REPO / "notebooks").glob("*.ipynb"))


def test_the_four_notebooks_exist():
    assert {p.stem for p in NOTEBOOKS} >= {"dispersion", "design", "duct", "planning"}


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_stored_without_outputs(path):
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, f"{path.name} has outputs"


def _execute(path: Path, tmp_path: Path):
    from nbclient import NotebookClient
    nb = nbformat.read(path, as_version=4)
    os.environ["SPHDRP_NOTEBOOK_QUICK"] = "1"
    os.environ.pop("MPLBACKEND", None)  # the kernel's inline backend, so figures are outputs
    os.environ.setdefault("SPHDRP_DUCT_DIR", str(tmp_path / "no-duct-runs"))
    client = NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(path.parent)}})
    client.execute()
    return nb


def _text(nb) -> str:
    out = []
    for cell in nb.cells:
        for o in cell.get("outputs", []):
            out.append(o.get("text", ""))
            out.append(o.get("data", {}).get("text/plain", ""))
    return "\n".join(out)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_executes(path, tmp_path, sp):
    nb = _execute(path, tmp_path)
    text = _text(nb)
    assert "Traceback" not in text
    images = sum(1 for c in nb.cells for o in c.get("outputs", []) if "image/png" in o.get("data", {}))
    if path.stem == "dispersion":
        assert "k*dx = 0.3812" in text  # the library's value for the paper's case
        assert images >= 5
    if path.stem == "design":
        assert images >= 1 and "k*dx" in text
    if path.stem == "duct":
        # no runs in SPHDRP_DUCT_DIR: the notebook makes small ones with this build's sphdrp
        assert "run(s) to plot" in text
        assert images >= 1, text
