"""The one result type of the sphdrp functions, and how calls swept over q, tol or theta are
stacked into one result (pure Python; no compiled module needed)."""

from __future__ import annotations

from typing import Any, Iterable, Mapping

import numpy as np

__all__ = ["Result", "stack"]

# The parameters a function is vectorised over, when its field table has them as one number.
SWEPT = ("q", "tol", "theta")


class Result(dict):
    """The result of an sphdrp function: a mapping of output names to values.

    Keys are the members of ``sphdrp <command> --format json``: the scalar fields (``float``,
    ``int``, ``str``, ``bool`` or ``None``), the columns of the table (1-D NumPy arrays, ``float64``
    for numbers with NaN where the JSON has null, else arrays of ``str``/objects), and further
    members (lists of dicts such as a sweep's ``peaks``). The table's columns are also under the
    table's name (``r["points"]["kdx"]`` is ``r["kdx"]``) and ``r["table"]`` names it.

    Attributes
    ----------
    metadata : dict
        The metadata block (tool, version, command line, conventions, ``units``), also
        ``r["metadata"]``.
    units : dict
        ``{name: unit}`` for every output name (``"1"``: dimensionless, ``"-"``: a name, flag or
        text; lengths in m, times in s), the same block as the CSV's ``# units.<name>:`` lines.
    columns : tuple of str
        The table's column names, in order (empty without a table).
    table : str or None
        The table's name (``points``, ``samples``, ``front``, ...), or None.
    shape : tuple of int
        ``()`` for a single call. A call with an array for ``q``, ``tol`` or ``theta`` is made once
        per element (the arrays broadcast against each other) and ``shape`` is their broadcast
        shape: every scalar field is then an array of that shape, every table column an array
        of shape ``shape + (rows,)`` (an object array of per-call columns when the calls' row
        counts differ), every other member an object array of that shape.
    swept : tuple of str
        The parameters given as arrays (empty for a single call).

    Any key is also an attribute when it is not a dict method (``r.kstar_dx``, ``r.kdx``).
    """

    def __init__(self, data: Mapping[str, Any] | Iterable = (), *, shape: tuple = (), swept: tuple = ()):
        super().__init__(data)
        self.shape = tuple(shape)
        self.swept = tuple(swept)

    @property
    def metadata(self) -> dict:
        m = self.get("metadata")
        return m if isinstance(m, dict) else {}

    @property
    def units(self) -> dict:
        return dict(self.metadata.get("units", {}))

    @property
    def table(self) -> str | None:
        t = self.get("table")
        return t if isinstance(t, str) else None

    @property
    def columns(self) -> tuple:
        t = self.table
        return tuple(self[t]) if t and isinstance(self.get(t), dict) else ()

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(name)
        try:
            return self[name]
        except KeyError:
            raise AttributeError(f"this sphdrp result has no member '{name}' (members: {', '.join(self)})") from None

    def __dir__(self):
        return sorted(set(super().__dir__()) | {k for k in self if k.isidentifier()})

    def rows(self) -> list[dict]:
        """The table as one dict per row (``[{"kdx": ..., "kbar_dx": ...}, ...]``)."""
        cols = self.columns
        if not cols:
            return []
        data = self[self.table]
        n = len(data[cols[0]])
        return [{c: _item(data[c][i]) for c in cols} for i in range(n)]

    def describe(self) -> str:
        """One line per output name: its unit and, where known, what it is."""
        try:
            from . import _core
            known = _core.quantity
        except ImportError:  # pragma: no cover - pure-Python use
            known = lambda name: None  # noqa: E731
        lines = []
        for name, unit in self.units.items():
            q = known(name)
            lines.append(f"{name} [{unit}]" + (f": {q['description']}" if q else ""))
        return "\n".join(lines)

    def __repr__(self) -> str:
        parts = []
        for k, v in self.items():
            if k == "metadata":
                continue
            if isinstance(v, np.ndarray):
                parts.append(f"{k}=<{v.dtype} array {v.shape}>")
            elif isinstance(v, (dict, list)):
                parts.append(f"{k}=<{type(v).__name__} of {len(v)}>")
            else:
                parts.append(f"{k}={v!r}")
        head = f"sphdrp.Result(shape={self.shape}, " if self.shape else "sphdrp.Result("
        return head + ", ".join(parts) + ")"


def _item(x: Any) -> Any:
    return x.item() if isinstance(x, np.generic) else x


def _is_scalar(v: Any) -> bool:
    return v is None or isinstance(v, (bool, int, float, str, np.generic))


def _stack_values(values: list, shape: tuple) -> Any:
    """One output member over all calls (values in C order of the broadcast shape)."""
    if all(isinstance(v, np.ndarray) for v in values):
        if len({v.shape for v in values}) == 1:
            return np.stack(values).reshape(shape + values[0].shape)
        out = np.empty(len(values), dtype=object)
        out[:] = values
        return out.reshape(shape)
    if all(isinstance(v, dict) for v in values) and not any(isinstance(v, Result) for v in values):
        keys = list(dict.fromkeys(k for v in values for k in v))
        return {k: _stack_values([v.get(k) for v in values], shape) for k in keys}
    if all(_is_scalar(v) for v in values):
        vals = [_item(v) for v in values]
        if all(isinstance(v, bool) for v in vals):
            return np.array(vals, dtype=bool).reshape(shape)
        if all(isinstance(v, int) and not isinstance(v, bool) for v in vals):
            return np.array(vals, dtype=np.int64).reshape(shape)
        if all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)) for v in vals):
            return np.array([np.nan if v is None else v for v in vals], dtype=float).reshape(shape)
        if all(isinstance(v, str) for v in vals):
            return np.array(vals, dtype=str).reshape(shape)
    out = np.empty(len(values), dtype=object)
    for i, v in enumerate(values):
        out[i] = v
    return out.reshape(shape)


def _merge_metadata(metas: list[dict]) -> dict:
    """The calls' metadata: a member equal in every call once, one that differs as a list."""
    keys = list(dict.fromkeys(k for m in metas for k in m))
    out = {}
    for k in keys:
        vals = [m.get(k) for m in metas]
        out[k] = vals[0] if all(v == vals[0] for v in vals) else vals
    return out


def stack(results: list[Result], shape: tuple, swept: dict[str, np.ndarray]) -> Result:
    """The results of one call per element of the broadcast ``swept`` arrays as one Result."""
    keys = list(dict.fromkeys(k for r in results for k in r))
    data: dict[str, Any] = {}
    for k in keys:
        vals = [r.get(k) for r in results]
        if k == "metadata":
            data[k] = _merge_metadata([v or {} for v in vals])
        elif k == "table" and all(v == vals[0] for v in vals):
            data[k] = vals[0]
        else:
            data[k] = _stack_values(vals, shape)
    table = data.get("table")
    if isinstance(table, str) and isinstance(data.get(table), dict):
        for col, v in data[table].items():  # the top-level columns are the table's own arrays
            if col not in swept and all(isinstance(r.get(table), dict) and r.get(col) is r[table].get(col)
                                        for r in results):
                data[col] = v
    for name, values in swept.items():  # the swept values themselves (e.g. theta as given)
        data.setdefault(name, np.asarray(values, dtype=float))
    return Result(data, shape=shape, swept=tuple(swept))
