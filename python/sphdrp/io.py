"""Readers for the files the C++ tools write.

Column contract (docs/conventions.md, "Command-line contract"):

* curve CSV ``kdx,kbar_dx,abs_error,phase_velocity,group_velocity`` (velocities as ratios
  to c0), possibly in long format with extra key columns such as ``q`` or ``lattice``;
* sweep CSV ``q,kstar_dx,ppw,neighbours``;
* duct probe CSV ``t,p,p_exact,p_predicted,u,v`` beside a ``summary.json``.

Every CSV may start with ``# `` metadata comment lines; they are kept in ``Table.meta``.
Numbers are parsed with :func:`float`, which reads the shortest round-trip decimal the tools
print exactly, so values compare bit for bit with the library's.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any, Iterable

import numpy as np

__all__ = ["Table", "read_csv", "read_csv_text", "read_json", "find_key"]


def _to_number(text: str) -> float | None:
    t = text.strip()
    if t == "" or t.lower() in ("null", "none"):
        return math.nan
    try:
        return float(t)
    except ValueError:
        return None


class Table:
    """Columns of a CSV file as NumPy arrays, with the file's ``# `` metadata lines.

    Numeric columns are ``float64`` arrays; a column holding any non-numeric text stays an
    array of ``str``. ``table["kdx"]`` returns a column, ``table.columns`` their order.
    """

    def __init__(self, columns: dict[str, np.ndarray], meta: list[str] | None = None,
                 source: str | None = None):
        self._data = dict(columns)
        self.meta = list(meta or [])
        self.source = source
        lengths = {len(v) for v in self._data.values()}
        if len(lengths) > 1:
            raise ValueError(f"{source or 'table'}: columns of unequal length {sorted(lengths)}")

    @property
    def columns(self) -> list[str]:
        return list(self._data)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self._data[name]
        except KeyError:
            raise KeyError(f"{self.source or 'table'}: no column '{name}' "
                           f"(columns: {', '.join(self._data)})") from None

    def __contains__(self, name: str) -> bool:
        return name in self._data

    def __len__(self) -> int:
        return len(next(iter(self._data.values()))) if self._data else 0

    def require(self, names: Iterable[str]) -> "Table":
        """Raise ValueError naming the file and the missing columns, else return self."""
        missing = [n for n in names if n not in self._data]
        if missing:
            raise ValueError(f"{self.source or 'table'}: missing column(s) {', '.join(missing)} "
                             f"(has: {', '.join(self._data)})")
        return self

    def select(self, mask: np.ndarray) -> "Table":
        return Table({k: v[mask] for k, v in self._data.items()}, self.meta, self.source)

    def group_by(self, name: str) -> dict[Any, "Table"]:
        """Split a long-format table by the values of one column, in order of appearance."""
        col = self[name]
        keys: list[Any] = []
        for v in col.tolist():
            if v not in keys:
                keys.append(v)
        return {k: self.select(col == k) for k in keys}

    def meta_value(self, key: str) -> str | None:
        """The value of a ``# key: value`` or ``# key = value`` metadata line, if any."""
        for line in self.meta:
            for sep in (":", "="):
                if sep in line:
                    k, v = line.split(sep, 1)
                    if k.strip() == key:
                        return v.strip()
        return None

    def to_dict(self) -> dict[str, np.ndarray]:
        return dict(self._data)

    @property
    def units(self) -> dict[str, str]:
        """``{name: unit}`` from the file's ``# units.<name>: <unit>`` metadata lines."""
        out = {}
        for line in self.meta:
            if line.startswith("units.") and ":" in line:
                k, v = line[len("units."):].split(":", 1)
                out[k.strip()] = v.strip()
        return out


def read_csv(path: str | Path) -> Table:
    """Read a CSV written by the tools: leading ``#`` lines are metadata, then a header row."""
    path = Path(path)
    with path.open(newline="") as fh:
        return _parse_csv(fh, str(path))


def read_csv_text(text: str, source: str = "csv text") -> Table:
    """The same for CSV text in memory (e.g. what the bindings return)."""
    return _parse_csv(text.splitlines(keepends=True), source)


def _parse_csv(lines, source: str) -> Table:
    meta: list[str] = []
    rows: list[list[str]] = []
    header: list[str] | None = None
    for line in lines:
        if header is None and line.startswith("#"):
            meta.append(line[1:].strip())
            continue
        if not line.strip():
            continue
        if header is None:
            header = [h.strip() for h in next(csv.reader([line]))]
        else:
            rows.append(next(csv.reader([line])))
    if header is None:
        raise ValueError(f"{source}: no header row")
    columns: dict[str, np.ndarray] = {}
    for i, name in enumerate(header):
        cells = [r[i] if i < len(r) else "" for r in rows]
        nums = [_to_number(c) for c in cells]
        if all(n is not None for n in nums):
            columns[name] = np.array(nums, dtype=float)
        else:
            columns[name] = np.array([c.strip() for c in cells], dtype=str)
    return Table(columns, meta, source)


def read_json(path: str | Path) -> Any:
    with Path(path).open() as fh:
        return json.load(fh)


def find_key(obj: Any, key: str, default: Any = None) -> Any:
    """First value stored under ``key`` anywhere in a nested JSON object (depth first)."""
    if isinstance(obj, dict):
        if key in obj:
            return obj[key]
        for v in obj.values():
            r = find_key(v, key, None)
            if r is not None:
                return r
    elif isinstance(obj, list):
        for v in obj:
            r = find_key(v, key, None)
            if r is not None:
                return r
    return default
