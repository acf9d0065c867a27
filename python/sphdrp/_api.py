"""Python functions made from the library's field tables (one per subcommand).

Each option of each subcommand is declared once, in the C++ field table that also makes the
command line's options (``sphdrp._core.fields(command)`` describes it). From it this module
makes each function's keyword-only signature (``inspect.signature``), its numpydoc
``Parameters`` section and its call: the keyword arguments given (``None`` = not given) go to
``sphdrp._core.run``, which converts and checks them exactly as the command line does. The
``Returns`` section lists the declared output names with their units and descriptions from
``sphdrp._core.quantities()`` (sphdrp/common/quantities.cpp, the table that also writes every
output's ``units``). Every function returns an ``sphdrp.Result`` and is vectorised over the
fields named ``q``, ``tol`` and ``theta`` that take one number (``_result.SWEPT``).
"""

from __future__ import annotations

import inspect
import textwrap
from typing import Any, Callable, Iterable

import numpy as np

from . import _result

_TYPES = {"flag": "bool", "integer": "int", "real": "float", "text": "str",
          "reals": "sequence of float", "texts": "sequence of str"}
_ANNOTATIONS = {"flag": bool, "integer": int, "real": float, "text": str, "reals": Any, "texts": Any}


def _spell(text: str) -> str:
    """Backticked parameter names as Python keywords (`kdx_max` -> ``kdx_max``)."""
    out, parts = [], text.split("`")
    for i, part in enumerate(parts):
        out.append(f"``{part}``" if i % 2 == 1 and i < len(parts) - 1 else part)
    return "".join(out)


def _default(field: dict) -> Any:
    """The signature's default: the table's default where it has one, else None."""
    if field["default_note"] or field["default"] is None:
        return None
    if field["type"] == "flag" and field["negated"]:
        return None
    d = field["default"]
    return tuple(d) if isinstance(d, list) else d


def _swept_names(fields: list[dict]) -> list[str]:
    """The fields a function is vectorised over: q, tol and theta where they take one number."""
    return [f["name"] for f in fields if f["name"] in _result.SWEPT and f["type"] == "real"]


def parameter_lines(fields: list[dict], swept: Iterable[str] = ()) -> list[str]:
    """The numpydoc ``Parameters`` section of a field table."""
    swept = set(swept)
    lines = ["Parameters", "----------"]
    for f in fields:
        kind = _TYPES[f["type"]]
        if f["name"] in swept:
            kind = "float or array_like of float"
        lines.append(f"{f['name']} : {kind}, optional")
        text = _spell(f["help"])
        if f["range"] and f["type"] != "flag":
            text += f". Valid: {_spell(f['range'])}"
        if f["default_note"]:
            text += f". Default: {_spell(f['default_note'])}"
        elif f["default"] is not None and f["type"] != "flag":
            d = f["default"]
            text += ". Default: " + (", ".join(map(str, d)) if isinstance(d, list) else repr(d))
        if f["excludes"]:
            text += ". Excludes " + ", ".join(f"``{e}``" for e in f["excludes"])
        if f["name"] in swept:
            text += (". An array makes one call per element (broadcast against the other array arguments "
                     "among " + ", ".join(f"``{n}``" for n in sorted(swept)) + "); see Returns")
        lines.append("    " + text + ".")
    return lines


def _wrap(text: str, indent: str, width: int = 96, hang: str = "") -> list[str]:
    return textwrap.wrap(text, width=width, initial_indent=indent, subsequent_indent=indent + hang,
                         break_on_hyphens=False) or [indent]


def returns_lines(command: str, returns: str, keys: Iterable[str] | None, quantities: dict,
                  quantity: Callable[[str], dict | None] | None, swept: list[str]) -> list[str]:
    """The numpydoc ``Returns`` section: the Result, what it holds, each member's unit and meaning
    (sphdrp._core.quantities(), the table that also writes the outputs' ``units``)."""
    lines = ["Returns", "-------", "result : sphdrp.Result"]
    text = returns.strip()
    if text.startswith("dict\n"):  # the older form "dict\n    what it holds"
        text = text.split("\n", 1)[1]
    lines += _wrap(" ".join(t.strip() for t in text.splitlines()), "    ")
    lines += _wrap("A mapping (dict) of output names to values, with ``result.metadata`` (the JSON "
                   "output's metadata) and ``result.units`` ({name: unit}: the ``units`` block of the "
                   "command's JSON metadata and the ``# units.<name>:`` lines of its CSV); table columns are "
                   "NumPy arrays.", "    ")
    if keys:
        lines += ["", "    Members (unit in brackets; ``1``: dimensionless, ``-``: a name, flag or text):", ""]
        for k in keys:
            q = quantities.get(k) or (quantity(k) if quantity else None)
            if q is None:
                raise ValueError(f"sphdrp.{command}: output '{k}' has no entry in sphdrp/common/quantities.cpp")
            lines += _wrap(f"- ``{k}`` [{q['unit']}]: {q['description']}", "    ", hang="  ")
    elif keys is None:
        lines += _wrap(f"Its members are those of the JSON output of ``sphdrp {command}``; "
                       "``result.describe()`` lists them with their units.", "    ")
    if swept:
        names = ", ".join(f"``{n}``" for n in swept)
        lines += [""] + _wrap(f"Given an array for {names}, the function runs once per element (arrays broadcast "
                              "against each other) and ``result.shape`` is the broadcast shape: each scalar member "
                              "becomes an array of that shape, each table column an array of shape "
                              "``result.shape + (rows,)``, and the swept values are members too (``q``, ``tol``, "
                              "``theta`` as given). Metadata members that differ between the calls become lists.",
                              "    ")
    return lines


def _is_array(v: Any) -> bool:
    return isinstance(v, (list, tuple, np.ndarray)) and not (isinstance(v, np.ndarray) and v.ndim == 0)


def _swept_call(name: str, single: Callable[[dict], Any], kwargs: dict, swept: list[str],
                writes: list[str]) -> Any:
    """One call per element of the broadcast array arguments, stacked into one Result."""
    arrays = {}
    for k in swept:
        v = kwargs.get(k)
        if isinstance(v, np.ndarray) and v.ndim == 0:
            kwargs[k] = v.item()
        elif _is_array(v):
            a = np.asarray(v)
            if a.dtype.kind not in "iuf" or a.dtype == bool:
                raise TypeError(f"{name}() argument '{k}' must be a number or an array of numbers, "
                                f"not an array of {a.dtype}")
            arrays[k] = a.astype(float)
    if not arrays:
        return single(kwargs)
    for w in writes:
        if kwargs.get(w) is not None:
            raise ValueError(f"{w}: one call's output; a call with an array for "
                             + ", ".join(sorted(arrays)) + " runs once per element: call it in a loop, "
                             f"one {w} each")
    try:
        b = np.broadcast(*arrays.values())
    except ValueError:
        shapes = ", ".join(f"{k} {a.shape}" for k, a in arrays.items())
        raise ValueError(f"{', '.join(arrays)}: shapes {shapes} do not broadcast") from None
    if b.size == 0:
        raise ValueError(f"{next(iter(arrays))}: an empty array; give at least one value")
    grids = dict(zip(arrays, np.broadcast_arrays(*arrays.values())))
    results = []
    for idx in np.ndindex(*b.shape):
        kw = dict(kwargs)
        for k, g in grids.items():
            kw[k] = float(g[idx])
        results.append(_to_result(single(kw)))
    return _result.stack(results, tuple(b.shape), grids)


def _to_result(r: Any) -> Any:
    return r if isinstance(r, _result.Result) or not isinstance(r, dict) else _result.Result(r)


def make(core_getter: Callable[[], Any], command: str, name: str, summary: str, returns: str,
         post: Callable[[dict, dict], Any] | None = None, extra: list[dict] | None = None,
         examples: str = "", python_defaults: dict | None = None,
         keys: Iterable[str] | None = None) -> Callable[..., Any]:
    """A function ``name(**options)`` for ``command``. ``post(raw, kwargs)`` shapes the raw
    result; ``extra`` lists Python-only keywords (dicts like the table's) handled by ``post``;
    ``python_defaults`` are the few defaults that differ in Python (``quiet=True``: a library
    call prints no progress), shown in the signature and the docstring; ``keys`` the output
    names the Returns section describes (units and descriptions from sphdrp._core.quantities()).
    The function is vectorised over the fields named q, tol and theta that take one number."""
    core = core_getter()
    fields = core.fields(command) if core is not None else []
    python_defaults = python_defaults or {}
    for f in fields:
        if f["name"] in python_defaults:
            f["default"], f["default_note"] = python_defaults[f["name"]], ""
    extra = extra or []
    names = {f["name"] for f in fields}
    extra_names = {f["name"] for f in extra}
    swept = _swept_names(fields)
    writes = [w for w in ("out", "resume") if w in names | extra_names]

    def single(kwargs):
        c = core_getter()
        given = {k: v for k, v in kwargs.items() if k not in extra_names}
        for k, v in python_defaults.items():
            if given.get(k) is None:
                given[k] = v
        raw = c.run(command, name, given)
        return _to_result(post(raw, kwargs) if post is not None else raw)

    def function(**kwargs):
        return _swept_call(name, single, kwargs, swept, writes)

    params = []
    for f in fields + extra:
        annotation = _ANNOTATIONS[f["type"]]
        if f["name"] in swept:
            annotation = Any  # a number, or an array of numbers (one call per element)
        params.append(inspect.Parameter(f["name"], inspect.Parameter.KEYWORD_ONLY,
                                        default=python_defaults.get(f["name"], _default(f)), annotation=annotation))
    function.__signature__ = inspect.Signature(params, return_annotation=_result.Result)
    function.__name__ = function.__qualname__ = name
    function.__module__ = "sphdrp"
    doc = [summary, "", f"The options of ``sphdrp {command}``; an option not given (or None) takes "
           "the command line's default.", ""]
    doc += parameter_lines(fields + extra, swept)
    quantities = core.quantities() if core is not None and hasattr(core, "quantities") else {}
    quantity = getattr(core, "quantity", None) if core is not None else None
    doc += [""] + returns_lines(command, returns, keys, quantities, quantity, swept)
    doc += ["", "Raises", "------",
            "TypeError", "    An unknown keyword, or a value of the wrong type (a str where numbers are expected).",
            "ValueError", "    A value outside its valid range, with the one-line message the command line prints, "
            "the parameter spelled as the keyword (``q: -1 must be finite and > 0``).",
            "RuntimeError", "    A computation that failed on valid input."]
    if examples:
        doc += ["", "Examples", "--------", examples]
    function.__doc__ = "\n".join(doc)
    function.fields = fields
    function.swept = tuple(swept)
    function.command = command
    function.summary = summary
    assert not (names & extra_names)
    return function
