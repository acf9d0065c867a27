"""What PySPH asks of a smoothing kernel, written down in our own words (no PySPH code).

Read from PySPH's pysph/base/kernels.py (the kernel classes) and from how PySPH compiles a kernel
into its accelerated loops (pysph/sph/acceleration_eval_cython_helper.py hands the kernel
instance to compyle's CythonGenerator, which turns the class into a typed extension class):

Construction and attributes
- A kernel is made as ``Kernel(dim=D)``; ``dim`` is a keyword argument.
- The instance carries ``radius_scale`` (support radius in units of h; the neighbour search uses
  radius_scale * h), ``dim`` (an int) and ``fac`` (the normalisation of dimension dim at h = 1).
- Everything in the instance's ``__dict__`` is a plain int or float: the generator declares each
  attribute with a C type guessed from its value, and the compiled kernel is built from the
  instance's attributes by keyword.

Methods (names, argument names, order and defaults; the generator infers each argument's C type
from its default: a list of numbers is a double array, a float a double)
- ``kernel(self, xij=[0., 0, 0], rij=1.0, h=1.0)`` -> W(rij, h), a float.
- ``dwdq(self, rij=1.0, h=1.0)`` -> fac / h**dim times dw/dq at q = rij/h (so dW/dr = dwdq / h);
  zero for rij <= 1e-12.
- ``gradient(self, xij=[0., 0, 0], rij=1.0, h=1.0, grad=[0, 0, 0])`` -> returns nothing; writes
  grad[0], grad[1], grad[2] = dW/dr * xij / rij, xij = xi - xj, i.e. the gradient of W with
  respect to xi; zero for rij <= 1e-12.
- ``gradient_h(self, xij=[0., 0, 0], rij=1.0, h=1.0)`` -> dW/dh.
- ``get_deltap(self)`` -> a float: the q of the kernel's inflection point (used for the tensile
  instability correction, W(deltap h)).
- No other public method: the generator translates every public method.

Method bodies must be what the generator can translate: scalar arithmetic, comparisons,
if/elif/else, returns, calls of the instance's own methods and of functions of the math module;
every local variable holds a float (the generator declares all of them double); no imports,
loops over Python objects, containers, comprehensions, exceptions or ** (powers are products, as
in PySPH's kernels) in the methods.

Conventions PySPH's own kernels keep: W is zero outside the support (rij >= radius_scale * h for
a kernel that vanishes smoothly there), and a 1D-only or 2D/3D-only kernel raises ValueError in
its constructor for a dimension it does not support.
"""

from __future__ import annotations

import ast
import inspect
import textwrap

ARRAY = [0., 0, 0]

METHODS = {
    "kernel": [("xij", ARRAY), ("rij", 1.0), ("h", 1.0)],
    "dwdq": [("rij", 1.0), ("h", 1.0)],
    "gradient": [("xij", ARRAY), ("rij", 1.0), ("h", 1.0), ("grad", [0, 0, 0])],
    "gradient_h": [("xij", ARRAY), ("rij", 1.0), ("h", 1.0)],
    "get_deltap": [],
}
RETURNS_VALUE = {"kernel": True, "dwdq": True, "gradient": False, "gradient_h": True, "get_deltap": True}
ATTRIBUTES = {"radius_scale": float, "dim": int, "fac": float}
MATH_NAMES = {"exp", "sqrt", "pow", "fabs", "log", "sin", "cos", "pi"}

_ALLOWED_NODES = (
    ast.FunctionDef, ast.arguments, ast.arg, ast.Expr, ast.Constant, ast.Name, ast.Load, ast.Store,
    ast.Assign, ast.AugAssign, ast.BinOp, ast.UnaryOp, ast.BoolOp, ast.Compare, ast.If, ast.Return,
    ast.Attribute, ast.Call, ast.Subscript, ast.List, ast.Add, ast.Sub, ast.Mult, ast.Div, ast.USub,
    ast.UAdd, ast.Lt, ast.LtE, ast.Gt, ast.GtE, ast.Eq, ast.NotEq, ast.And, ast.Or, ast.Not,
)


def _values_equal(a, b) -> bool:
    return type(a) is type(b) and a == b if not isinstance(a, list) else (
        isinstance(b, list) and len(a) == len(b) and all(_values_equal(x, y) for x, y in zip(a, b)))


def interface_problems(cls, dim: int) -> list[str]:
    """Every way in which ``cls`` departs from the interface above (empty: it conforms)."""
    problems = []
    try:
        k = cls(dim=dim)
    except Exception as e:  # noqa: BLE001 - reported as a problem
        return [f"{cls.__name__}(dim={dim}) raised {e!r}"]
    for name, typ in ATTRIBUTES.items():
        if not isinstance(getattr(k, name, None), typ) or isinstance(getattr(k, name), bool):
            problems.append(f"attribute {name} is not a {typ.__name__}")
    if k.dim != dim:
        problems.append("dim is not the dim given")
    for name, value in vars(k).items():
        if type(value) not in (int, float):
            problems.append(f"instance attribute {name} is a {type(value).__name__}, not an int or float")
    public = {n for n in dir(cls) if not n.startswith("_") and callable(getattr(cls, n))}
    if public != set(METHODS):
        problems.append(f"public methods {sorted(public)} differ from {sorted(METHODS)}")
    for name, args in METHODS.items():
        fn = getattr(cls, name, None)
        if fn is None:
            continue
        params = list(inspect.signature(fn).parameters.values())
        if [p.name for p in params] != ["self"] + [a for a, _ in args]:
            problems.append(f"{name}: arguments {[p.name for p in params]}")
            continue
        for p, (_, default) in zip(params[1:], args):
            if not _values_equal(p.default, default):
                problems.append(f"{name}({p.name}): default {p.default!r}, PySPH's is {default!r}")
        problems += _body_problems(fn, name)
    return problems


def _body_problems(fn, name: str) -> list[str]:
    tree = ast.parse(textwrap.dedent(inspect.getsource(fn))).body[0]
    out = []
    returns = False
    for node in ast.walk(tree):
        if not isinstance(node, _ALLOWED_NODES):
            out.append(f"{name}: {type(node).__name__} is not in the translatable subset")
        if isinstance(node, ast.Return) and node.value is not None:
            returns = True
        if isinstance(node, ast.Call):
            f = node.func
            own = isinstance(f, ast.Attribute) and isinstance(f.value, ast.Name) and f.value.id == "self" \
                and f.attr in METHODS
            if not own and not (isinstance(f, ast.Name) and f.id in MATH_NAMES):
                out.append(f"{name}: calls {ast.unparse(f)}")
        if isinstance(node, ast.Constant) and not isinstance(node.value, (int, float)) \
                and not (node.value is None):
            out.append(f"{name}: constant {node.value!r}")
        if isinstance(node, (ast.Assign, ast.AugAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for t in targets:
                if isinstance(t, ast.Attribute):
                    out.append(f"{name}: assigns an attribute")
    if returns != RETURNS_VALUE[name]:
        out.append(f"{name}: {'returns' if returns else 'does not return'} a value")
    return out
