"""Hostile input to the Python API (issue 11, item 9), the same classes as the command line's
tests/apps/hostile_test.cpp: first calls from two threads at once, a str for a list, NaN, empty
items and names, sizes that cannot fit (ValueError naming the keyword, quickly), and files that
are not regular files. Never a crash, a hang or a value silently taken apart."""

import os
import subprocess
import sys
import textwrap
import time

import pytest

import sphdrp


def _run_fresh(code, timeout=60):
    """Runs code in a fresh interpreter (first calls are first there) with this sphdrp."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([os.path.dirname(os.path.dirname(sphdrp.__file__)),
                                         env.get("PYTHONPATH", "")])
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          timeout=timeout, env=env)


@pytest.mark.parametrize("call", ["sphdrp.curve(q=1.02, n=10)", "sphdrp.kstar(q=1.02)",
                                  "sphdrp.Kernel('cubic').w([0.5], 2)"])
def test_first_calls_from_two_threads_do_not_deadlock(call):
    # Both threads make their first call at once (a barrier), in a fresh interpreter; before the
    # fix NumPy's C API was looked up lazily under a function-local static and the two deadlocked.
    r = _run_fresh(f"""
        import threading, sphdrp
        b = threading.Barrier(2)
        out = []
        def f():
            b.wait()
            out.append({call})
        ts = [threading.Thread(target=f) for _ in range(2)]
        [t.start() for t in ts]
        [t.join(20) for t in ts]
        assert len(out) == 2, "a thread did not finish"
        print("ok")
        """, timeout=40)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "ok"


@pytest.mark.parametrize("kwargs,keyword", [
    (dict(q=1.02, kdx="12"), "kdx"),
    (dict(q=1.02, kdx=b"12"), "kdx"),
])
def test_a_str_for_a_list_of_numbers_is_refused(kwargs, keyword):
    with pytest.raises(TypeError, match=f"argument '{keyword}'"):
        sphdrp.curve(**kwargs)


def test_an_empty_item_or_name_is_refused_not_dropped():
    with pytest.raises(ValueError, match="^kernels: must not be empty"):
        sphdrp.plan(fmax=1000, distance=17, max_phase_error=0.1, kernels="cubic,,quintic", quiet=True)
    with pytest.raises(ValueError, match="^kernel: must not be empty"):
        sphdrp.kstar(kernel="", q=1.02)


@pytest.mark.parametrize("call,keyword", [
    (lambda: sphdrp.kstar(q=float("nan")), "q"),
    (lambda: sphdrp.kstar(q=1.02, tol=float("inf")), "tol"),
    (lambda: sphdrp.kstar(q=1e308), "q"),
    (lambda: sphdrp.stability(q=1.02, cfl_fraction=[1e308]), "cfl_fraction"),
    (lambda: sphdrp.plan(fmax=1000, distance=17, max_phase_error=0.1, kdx_min=1e-320, quiet=True), "kdx_min"),
    (lambda: sphdrp.plan(fmax=1e308, distance=17, max_phase_error=0.1, quiet=True), "fmax"),
    (lambda: sphdrp.design(seed=-1), "seed"),
    (lambda: sphdrp.design(seed=10**20), "seed"),
    (lambda: sphdrp.kernels_eval(kernel="cubic", at=[0.5, float("nan")]), "at"),
])
def test_a_bad_number_is_refused_by_keyword(call, keyword):
    with pytest.raises(ValueError, match=f"^{keyword}: "):
        call()


@pytest.mark.parametrize("args", [(float("nan"), 1.0, 2), (0.5, float("nan"), 2), (0.5, float("inf"), 2),
                                  (0.5, -1.0, 2)])
def test_kernel_value_refuses_nan_and_bad_h(args):
    with pytest.raises(ValueError):
        sphdrp.Kernel("cubic").value(*args)


@pytest.mark.parametrize("call,keyword", [
    (lambda: sphdrp.kstar(q=100.0, dim=3), "q"),
    (lambda: sphdrp.sweep(q_min=1, q_max=100, q_step=50, dim=3, quiet=True), "q_max"),
    (lambda: sphdrp.duct(dx=0.0001), "dx"),
    (lambda: sphdrp.duct(height=30.0, dx=0.003), "dx"),
    (lambda: sphdrp.duct(dt=1e-10), "t_end"),
    (lambda: sphdrp.duct(probe=[f"1,{0.1 + 0.001 * i}" for i in range(101)]), "probe"),
])
def test_what_cannot_fit_is_refused_quickly_by_keyword(call, keyword):
    start = time.monotonic()
    with pytest.raises(ValueError, match=f"^{keyword}: "):
        call()
    assert time.monotonic() - start < 3.0


def test_a_fifo_is_refused_not_waited_on(tmp_path):
    fifo = tmp_path / "k.json"
    os.mkfifo(fifo)
    for call, keyword in [(lambda: sphdrp.kstar(kernel=str(fifo)), "kernel"),
                          (lambda: sphdrp.duct(config=str(fifo)), "config"),
                          (lambda: sphdrp.Kernel(str(fifo)), "kernel")]:
        with pytest.raises(ValueError, match=f"^{keyword}: .*not a regular file"):
            call()


def test_overwrite_never_deletes_the_config(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "c.toml").write_text("length = 0.6\nt-end = 1e-4\n")
    with pytest.raises(ValueError, match="^overwrite: "):
        sphdrp.duct(config=str(out / "c.toml"), out=str(out), overwrite=True)
    assert (out / "c.toml").exists()
