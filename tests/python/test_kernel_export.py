"""`sphdrp kernels export --format pysph`: the exported class has PySPH's kernel interface
(pysph_kernel_interface.py, our own description of it) and evaluates as `sphdrp kernels eval`
to 1e-12 (relative; absolute near zeros) for built-in and designed kernels in 1D, 2D and 3D:
W, dW/dr through dwdq and gradient (with PySPH's sign convention, xij = xi - xj), the zero
outside the support, dW/dh, and the inflection point get_deltap() PySPH's own kernels return.
It needs nothing but the standard library (run with `python3 -I -S`).

PySPH itself cannot be installed here: the classes are checked against the interface spec and
against PySPH's published formulas and constants, not yet inside a PySPH run."""

from __future__ import annotations

import importlib.util
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO, run_cli
from pysph_kernel_interface import interface_problems

KERNELS = REPO / "data" / "kernels"

# (kernel, class name, dims)
CASES = [
    ("cubic", "SphdrpCubic", (1, 2, 3)),
    ("wendland_c2", "SphdrpWendlandC2", (1, 2, 3)),
    ("gaussian", "SphdrpGaussian", (1, 2, 3)),
    (str(KERNELS / "drp_line_phase.json"), "SphdrpDrpLinePhase", (1,)),
    (str(KERNELS / "drp_square_abs.json"), "SphdrpDrpSquareAbs", (2,)),
    (str(KERNELS / "drp_cubic_abs.json"), "SphdrpDrpCubicAbs", (3,)),
]


def load(path: Path, name: str):
    spec = importlib.util.spec_from_file_location(f"exported_{name}", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return getattr(mod, name)


@pytest.fixture(scope="module")
def exported(cli, tmp_path_factory):
    d = tmp_path_factory.mktemp("export")
    out = {}
    for kernel, cls, _ in CASES:
        f = d / f"{cls}.py"
        r = run_cli(cli, "kernels", "export", "--kernel", kernel, "--format", "pysph", "--out", str(f))
        assert r.stdout == "" and r.stderr == ""
        out[kernel] = (f, load(f, cls))
    return out


def eval_cli(cli, kernel, dim, qs):
    r = run_cli(cli, "kernels", "eval", "--kernel", kernel, "--dim", str(dim), "--at",
                ",".join(repr(float(q)) for q in qs), "--format", "json")
    s = json.loads(r.stdout)["samples"]
    return [x["w"] for x in s], [x["dwdq"] for x in s]


def close(a, b, scale):
    return abs(a - b) <= 1e-12 * max(abs(b), scale)


@pytest.mark.parametrize("kernel,cls,dims", CASES, ids=[Path(c[0]).stem for c in CASES])
def test_has_pysph_interface(exported, kernel, cls, dims):
    K = exported[kernel][1]
    for dim in dims:
        assert interface_problems(K, dim) == []
    for dim in {1, 2, 3} - set(dims):
        with pytest.raises(ValueError, match=f"Dim {dim} not supported"):
            K(dim=dim)


@pytest.mark.parametrize("kernel,cls,dims", CASES, ids=[Path(c[0]).stem for c in CASES])
def test_evaluates_as_kernels_eval(cli, exported, kernel, cls, dims):
    K = exported[kernel][1]
    for dim in dims:
        k = K(dim=dim)
        kappa = k.radius_scale
        qs = [kappa * i / 60 for i in range(0, 61)] + [0.999 * kappa, kappa * 1.25]
        w, dw = eval_cli(cli, kernel, dim, qs)
        wmax, dmax = max(map(abs, w)), max(map(abs, dw))
        for h in (1.0, 0.37):
            for q, wq, dq in zip(qs, w, dw):
                rij = q * h
                W = k.kernel(xij=[rij, 0.0, 0.0], rij=rij, h=h) * h ** dim
                assert close(W, wq, wmax), (kernel, dim, h, q, W, wq)
                # dwdq is fac / h^dim dw/dq: dW/dr = dwdq / h (PySPH); 0 at rij = 0 as PySPH's.
                D = k.dwdq(rij=rij, h=h) / h * h ** (dim + 1)
                assert close(D, dq if q > 0 else 0.0, dmax), (kernel, dim, h, q, D, dq)
                # gradient: dW/dr times the unit vector from j to i, in any direction.
                e = (0.6, -0.48, 0.64)
                grad = [0.0, 0.0, 0.0]
                k.gradient(xij=[rij * c for c in e], rij=rij, h=h, grad=grad)
                for g, c in zip(grad, e):
                    assert close(g * h ** (dim + 1), (dq if q > 0 else 0.0) * c, dmax), (kernel, dim, q)
                if q >= kappa:
                    assert W == 0.0 and D == 0.0 and grad == [0.0, 0.0, 0.0]
                    assert k.gradient_h(xij=[rij, 0, 0], rij=rij, h=h) == 0.0


@pytest.mark.parametrize("kernel,cls,dims", CASES, ids=[Path(c[0]).stem for c in CASES])
def test_gradient_sign_dh_and_deltap(exported, kernel, cls, dims):
    K = exported[kernel][1]
    for dim in dims:
        k = K(dim=dim)
        # Near the origin W decreases: the gradient with respect to xi points from i to j (-xij).
        grad = [0.0, 0.0, 0.0]
        k.gradient(xij=[0.1, 0.0, 0.0], rij=0.1, h=1.0, grad=grad)
        assert grad[0] < 0.0 and grad[1] == 0.0 and grad[2] == 0.0
        k.gradient(xij=[0.0, 0.0, 0.0], rij=0.0, h=1.0, grad=grad)
        assert grad == [0.0, 0.0, 0.0]
        # gradient_h is dW/dh (central difference).
        for q in (0.3, 0.8, 1.4):
            e = 1e-6
            fd = (k.kernel(rij=q, h=1.0 + e) - k.kernel(rij=q, h=1.0 - e)) / (2 * e)
            assert abs(k.gradient_h(rij=q, h=1.0) - fd) <= 1e-7 * max(1.0, abs(fd))
        # get_deltap: w'' = 0 there and w'' < 0 before it.
        dp = k.get_deltap()
        assert 0.0 < dp < k.radius_scale
        e = 1e-5
        d2 = (k.dwdq(rij=dp + e) - k.dwdq(rij=dp - e)) / (2 * e)
        scale = abs((k.dwdq(rij=0.02) - k.dwdq(rij=0.01)) / 0.01)
        assert abs(d2) <= 1e-6 * scale
        for q in (0.25 * dp, 0.5 * dp, 0.9 * dp):
            assert (k.dwdq(rij=q + e) - k.dwdq(rij=q - e)) < 0.0


# PySPH's own kernels, from the formulas and constants in pysph/base/kernels.py's docstrings and
# get_deltap() values: the exported classes of the same kernels give the same numbers.
PYSPH_DELTAP = {("cubic", 1): 2 / 3, ("cubic", 2): 2 / 3, ("wendland_c2", 1): 2 / 3,
                ("wendland_c2", 2): 0.5, ("wendland_c2", 3): 0.5, ("gaussian", 2): 0.70710678118654746}


def pysph_w(kernel, dim, q):
    """W at h = 1 as PySPH writes it (CubicSpline, WendlandQuintic(C2_1D))."""
    if kernel == "cubic":
        fac = {1: 2 / 3, 2: 10 / (7 * math.pi), 3: 1 / math.pi}[dim]
        return fac * (1 - 1.5 * q * q * (1 - 0.5 * q) if q <= 1 else 0.25 * (2 - q) ** 3 if q < 2 else 0.0)
    t = 1 - 0.5 * q
    if dim == 1:
        return 5 / 8 * t ** 3 * (1.5 * q + 1) if q < 2 else 0.0
    fac = {2: 7 / (4 * math.pi), 3: 21 / (16 * math.pi)}[dim]
    return fac * t ** 4 * (2 * q + 1) if q < 2 else 0.0


@pytest.mark.parametrize("kernel", ["cubic", "wendland_c2"])
def test_matches_pysph_formulas(exported, kernel):
    K = exported[kernel][1]
    for dim in (1, 2, 3):
        k = K(dim=dim)
        assert k.radius_scale == 2.0
        for i in range(0, 41):
            q = i * 0.05
            assert abs(k.kernel(rij=q) - pysph_w(kernel, dim, q)) <= 1e-14
        if (kernel, dim) in PYSPH_DELTAP:
            assert abs(k.get_deltap() - PYSPH_DELTAP[(kernel, dim)]) <= 1e-14


def test_gaussian_deltap_and_normalisation(exported):
    k = exported["gaussian"][1](dim=2)
    assert abs(k.get_deltap() - PYSPH_DELTAP[("gaussian", 2)]) <= 1e-14
    # sphdrp renormalises over q < 3; PySPH's Gaussian uses 1/pi (2D): they differ by 1 - e^-9.
    assert abs(k.fac * math.pi * (1 - math.exp(-9)) - 1) <= 1e-15


def test_needs_only_the_standard_library(exported):
    path, cls = exported[str(KERNELS / "drp_square_abs.json")][0], "SphdrpDrpSquareAbs"
    code = ("import importlib.util, sys\n"
            f"s = importlib.util.spec_from_file_location('k', {str(path)!r})\n"
            "m = importlib.util.module_from_spec(s); s.loader.exec_module(m)\n"
            f"assert 'numpy' not in sys.modules\nprint(repr(m.{cls}(dim=2).kernel(rij=0.3)))\n")
    r = subprocess.run(["/usr/bin/python3", "-I", "-S", "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert float(r.stdout) == exported[str(KERNELS / "drp_square_abs.json")][1](dim=2).kernel(rij=0.3)


def test_bindings_export_and_convert(sp, cli, tmp_path):
    e = sp.kernels_export(kernel="quintic", format="pysph", out=str(tmp_path / "q.py"))
    assert e["name"] == "SphdrpQuintic" and (tmp_path / "q.py").read_text() == e["text"]
    assert run_cli(cli, "kernels", "export", "--kernel", "quintic", "--format", "pysph").stdout.split("\n")[3:] == \
        e["text"].split("\n")[3:]  # the same file but its provenance line
    c = sp.kernels_convert(kernel="wendland_c2", hdx=1.3, dim=2)
    assert c["q"] == 1.3 and c["pysph_class"] == "WendlandQuintic"
    assert abs(c["dualsphysics_coefh"] - 1.3 / math.sqrt(2)) <= 1e-16
    assert sp.kernels_convert(kernel="wendland_c2", coefh=c["dualsphysics_coefh"], dim=2)["q"] == \
        pytest.approx(1.3, rel=1e-15)
    with pytest.raises(ValueError, match="^name: "):
        sp.kernels_export(kernel="cubic", format="c", name="int")
    with pytest.raises(ValueError, match="excludes"):
        sp.kernels_convert(kernel="cubic", q=1.0, hdx=1.0)
    t = sp.kernels_conventions()
    assert list(t["kernel"])[:3] == ["cubic", "quintic", "wendland_c2"]


def test_pysph_code_generator_translates_the_class(exported):
    """PySPH compiles a kernel through compyle's CythonGenerator (pysph/sph/
    acceleration_eval_cython_helper.py): the exported class must come out as a typed extension
    class with PySPH's C signatures. Skipped where compyle is not importable (it is not packaged
    for Debian; checked by hand with its sources, and the result compiled with Cython, on
    2026-12-21: the compiled class built as Cls(**kernel.__dict__) gave the Python class's values
    bit for bit)."""
    cython_generator = pytest.importorskip("compyle.cython_generator")
    for kernel, cls, dims in CASES:
        k = exported[kernel][1](dim=dims[-1])
        g = cython_generator.CythonGenerator()
        g.parse(k)
        code = g.get_code()
        assert f"cdef class {cls}:" in code
        for line in ("cdef public long dim", "cdef public double fac", "cdef public double radius_scale",
                     "double kernel(self, double* xij, double rij, double h)",
                     "double dwdq(self, double rij, double h)",
                     "void gradient(self, double* xij, double rij, double h, double* grad)",
                     "double gradient_h(self, double* xij, double rij, double h)",
                     "double get_deltap(self)"):
            assert line in code, (cls, line)
