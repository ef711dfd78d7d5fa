"""The one reader and writer of each file format the pipeline writes: JSON (summaries, parts), CSV (tables,
the data behind every figure) and Markdown tables (reports). All are deterministic: two builds give the same bytes."""

from __future__ import annotations

import json
import math
import os
import tempfile
import warnings
from pathlib import Path

import numpy as np

__all__ = ["write_json", "read_json", "write_table", "read_table", "markdown_table"]


def write_json(data, path: str | os.PathLike, exact: bool = False) -> None:
    """Sorted, indented JSON written atomically; floats rounded to 12 significant digits, or with ``exact``
    the shortest text that reads back to the same double (data that later steps compute with)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(_round(data, exact), fh, indent=1, sort_keys=True, allow_nan=False)
            fh.write("\n")
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def _round(obj, exact=False):
    if isinstance(obj, float):
        return (obj if exact else float(f"{obj:.12g}")) if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): _round(v, exact) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_round(v, exact) for v in obj]
    return obj


def read_table(path):
    """A CSV with a header row as {column: float array} (empty cells become nan); a column with text cells
    (names, regimes) as a str array."""
    with open(path, encoding="utf-8") as fh:
        names = fh.readline().strip().split(",")
    try:
        with warnings.catch_warnings():  # a table without rows (a header only) is a result, not a fault
            warnings.filterwarnings("ignore", "loadtxt: input contained no data", UserWarning)
            data = np.loadtxt(
                path,
                delimiter=",",
                skiprows=1,
                ndmin=2,
                encoding="utf-8",
                converters=lambda cell: float(cell) if cell else math.nan,
            )
    except ValueError:  # text cells: column by column
        with open(path, encoding="utf-8") as fh:
            rows = [line.rstrip("\n").split(",") for line in fh.readlines()[1:]]
        return {name: _column([r[i] for r in rows]) for i, name in enumerate(names)}
    if data.size == 0:  # a table without rows (e.g. no branch to continue)
        data = np.empty((0, len(names)))
    return {name: data[:, i] for i, name in enumerate(names)}


def _column(cells: list[str]) -> np.ndarray:
    try:
        return np.array([float(c) if c else math.nan for c in cells])
    except ValueError:
        return np.array(cells, dtype=str)


def _cells(values, exact: bool) -> list[str]:
    """CSV cells of a column: numbers with 12 significant digits, or with ``exact`` the shortest text that
    reads back to the same double (non-finite ones empty); text as it is."""
    values = np.asarray(values)
    if values.dtype.kind in "US":
        bad = [v for v in values.tolist() if any(c in v for c in ',"\n')]
        if bad:
            raise ValueError(f"text cells may not hold commas, quotes or newlines: {bad[:3]}")
        return values.tolist()
    number = repr if exact else (lambda x: f"{x:.12g}")
    return [number(x) if math.isfinite(x) else "" for x in values.astype(float).tolist()]


def write_table(path, columns, exact: bool = False):
    """Write {column: 1-D array} as CSV: numbers with 12 significant digits (the data behind a figure), or
    ``exact``ly; text columns (e.g. names) as they are. Missing and non-finite cells are empty."""
    names = list(columns)
    cells = [_cells(columns[n], exact) for n in names]
    n = max(len(c) for c in cells)
    rows = zip(*(c + [""] * (n - len(c)) for c in cells))
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(",".join(names) + "\n")
        fh.writelines(",".join(row) + "\n" for row in rows)


def markdown_table(header, rows) -> list[str]:
    """Lines of a Markdown table; cells are printed with ``str``."""
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(x) for x in r) + " |" for r in rows]
    return out


def read_json(path: str | os.PathLike):
    return json.loads(Path(path).read_text(encoding="utf-8"))
