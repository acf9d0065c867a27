"""sphdrp.rank() equals `sphdrp rank` and fails like it.

Both front ends run sphdrp::api::rank (src/sphdrp/api/rank.hpp), so the JSON the CLI prints
parses back to exactly the doubles the bindings return (compared with ==). Independently: each
row's k*dx is the largest of that kernel's curve over the admissible q, and sphdrp.kstar at the
row's q gives it.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import run_cli, python_spelling

pytestmark = pytest.mark.usefixtures("sp")

ARGS = dict(lattice="hex", kernels=["cubic", "wendland_c2"], criteria=["abs", "phase"], q_min=0.9, q_max=1.5,
            q_step=0.05, min_neighbours=8)
CLI_ARGS = ["--lattice", "hex", "--kernels", "cubic,wendland_c2", "--criteria", "abs,phase", "--q-min", "0.9",
            "--q-max", "1.5", "--q-step", "0.05", "--min-neighbours", "8"]


def _value(x):
    if isinstance(x, np.generic):
        x = x.item()
    if isinstance(x, float) and math.isnan(x):
        return None
    return x


def test_rank_equals_cli(sp, cli):
    py = sp.rank(**ARGS, curves=True)
    doc = json.loads(run_cli(cli, "rank", *CLI_ARGS, "--curves", "--quiet", "--format", "json").stdout)
    cols = py["ranking"]
    rows = [{c: _value(cols[c][i]) for c in cols} for i in range(len(cols["kernel"]))]
    assert rows == doc["ranking"]
    assert py["curves"] == doc["curves"]
    for key in ("lattice", "criteria", "q_min", "q_max", "q_step", "min_neighbours", "band_percent"):
        assert py[key] == doc[key]
    assert py["metadata"]["command_line"].startswith("python: sphdrp.rank(")


def test_rank_rows_are_the_curves_best(sp):
    py = sp.rank(**ARGS, curves=True)
    rows = py["ranking"]
    for i in range(len(rows["kernel"])):
        kernel, criterion = rows["kernel"][i], rows["criterion"][i]
        curve = next(c for c in py["curves"] if c["kernel"] == kernel and c["criterion"] == criterion)
        best = max(k for k, n in zip(curve["kstar_dx"], curve["neighbours"]) if n >= ARGS["min_neighbours"])
        assert rows["kstar_dx"][i] == best
        k = sp.kstar(kernel=kernel, q=float(rows["q"][i]), lattice="hex", all_directions=True, form="acoustic",
                     criterion=criterion)
        assert k["kstar_dx"] == pytest.approx(best, abs=1e-12)
        assert rows["band_q_min"][i] <= rows["q"][i] <= rows["band_q_max"][i]


@pytest.mark.parametrize("args,kw", [
    ("rank --band 0", dict(band=0)),
    ("rank --criteria foo", dict(criteria=["foo"])),
    ("rank --min-neighbours -1", dict(min_neighbours=-1)),
    ("rank --kernel-dir /nonexistent", dict(kernel_dir="/nonexistent")),
])
def test_rank_errors_match_cli(sp, cli, args, kw):
    p = run_cli(cli, *args.split(), check=False)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    expected = lines[0][len("sphdrp rank: "):]
    with pytest.raises(ValueError) as e:
        sp.rank(**kw)
    assert str(e.value) == python_spelling(expected)


def test_rank_exported(sp):
    assert "rank" in sp.__all__
    assert "robustness band" in sp.rank.__doc__


def test_fig_rank_script_from_saved_json(sp, cli, tmp_path):
    from conftest import run_script
    data = tmp_path / "rank"
    data.mkdir()
    run_cli(cli, "rank", "--lattice", "square", "--kernels", "cubic,quintic", "--q-min", "0.8", "--q-max", "1.4",
            "--q-step", "0.1", "--curves", "--quiet", "--format", "json", "--out", str(data / "rank_square.json"))
    out = tmp_path / "fig"
    p = run_script("fig_rank.py", "--data", str(data), "--lattices", "square", "--out", str(out))
    assert p.returncode == 0, p.stderr
    assert out.with_suffix(".png").stat().st_size > 0
    table = (tmp_path / "fig_square.csv").read_text().splitlines()
    assert table[1].startswith("criterion,rank,kernel,q,")
    assert len(table) == 2 + 6  # 3 criteria x 2 kernels
