"""The one reader and writer of each file format the pipeline writes: JSON (summaries, parts) and CSV (tables,
the data behind every figure). Both are deterministic, so two builds give the same bytes."""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path

import numpy as np

__all__ = ["write_json", "read_json", "write_table", "read_table"]


def write_json(data, path: str | os.PathLike) -> None:
    """Sorted, indented JSON written atomically; floats rounded to 12 significant digits."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(_round(data), fh, indent=1, sort_keys=True, allow_nan=False)
            fh.write("\n")
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def _round(obj):
    if isinstance(obj, float):
        return float(f"{obj:.12g}") if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): _round(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_round(v) for v in obj]
    return obj


def read_table(path):
    """A CSV with a header row as {column: float array} (empty cells become nan)."""
    with open(path, encoding="utf-8") as fh:
        header, body = fh.readline().strip(), fh.read().strip()
    if not body:  # a table without rows (e.g. no branch to continue)
        return {name: np.array([], dtype=float) for name in header.split(",")}
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=float, encoding="utf-8")
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def write_table(path, columns, exact: bool = False):
    """Write {column: 1-D array} as CSV: 12 significant digits (the data behind a figure), or with
    ``exact`` the shortest text that reads back to the same double. Missing and non-finite cells are empty."""
    names = list(columns)
    arrays = [np.asarray(columns[n], dtype=float) for n in names]
    n = max(len(a) for a in arrays)
    cell = (lambda x: repr(float(x))) if exact else (lambda x: f"{x:.12g}")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(",".join(names) + "\n")
        for i in range(n):
            fh.write(",".join(cell(a[i]) if i < len(a) and np.isfinite(a[i]) else "" for a in arrays) + "\n")


def read_json(path: str | os.PathLike):
    return json.loads(Path(path).read_text(encoding="utf-8"))
