"""Glue between Snakemake and the package: logging, JSON and CSV output, running a step.

Every workflow script is a thin ``main(snakemake)`` run through :func:`run_step`, which sends the
log to the rule's ``log:`` file and turns any exception into one line (rule, inputs, error; a bad
input names its file, line and value) while the log file keeps the traceback. The configuration
checks live in :mod:`wingrock.config` and :mod:`wingrock.checks`.
"""

from __future__ import annotations

import ast
import json
import logging
import math
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

from .checks import check_inputs
from .config import ConfigError, Sources
from .errors import InputError, one_line

__all__ = ["ConfigError", "config_location", "check_config", "write_json", "read_table", "write_table", "read_json",
           "source_files", "angle_key", "step_error", "run_step", "log"]

log = logging.getLogger("wingrock")


def config_location(config_path: str | os.PathLike, keys) -> str:
    """``file:line`` of the key path in one configuration file (used by rule scripts)."""
    return Sources((str(config_path),)).locate(keys)


def check_config(config: dict, schema_path: str | os.PathLike, config_path: str | os.PathLike) -> None:
    """:func:`wingrock.checks.check_inputs` with ``config_path`` as the only source (the current
    Snakefile's call; :func:`wingrock.checks.check_at_start` also names --configfile and --config)."""
    check_inputs(config, Sources((str(config_path),)), schema_path)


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
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=float, encoding="utf-8")
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def write_table(path, columns):
    """Write {column: 1-D array} as CSV with 12 significant digits (the data behind a figure)."""
    names = list(columns)
    arrays = [np.asarray(columns[n], dtype=float) for n in names]
    n = max(len(a) for a in arrays)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(",".join(names) + "\n")
        for i in range(n):
            fh.write(",".join(f"{a[i]:.12g}" if i < len(a) and np.isfinite(a[i]) else "" for a in arrays) + "\n")


def read_json(path: str | os.PathLike):
    return json.loads(Path(path).read_text(encoding="utf-8"))


PACKAGE_DIR = Path(__file__).resolve().parent


def _imports(path: Path) -> set[str]:
    """wingrock modules imported by a Python file (absolute ``wingrock.x`` or relative ``.x``)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level == 1 or base.split(".")[0] == "wingrock":
                sub = base.removeprefix("wingrock").lstrip(".")
                found |= {sub.split(".")[0]} if sub else {a.name for a in node.names}
        elif isinstance(node, ast.Import):
            found |= {a.name.split(".")[1] for a in node.names if a.name.startswith("wingrock.")}
    return {m for m in found if (PACKAGE_DIR / f"{m}.py").exists()}


def source_files(*entries: str) -> list[str]:
    """The package's source files a step depends on: the wingrock modules imported, transitively, by
    the given scripts (paths ending in .py) or modules (names). Rules list them as inputs, so that a
    change to the library reruns exactly the steps that use it."""
    todo = {e for e in entries if not e.endswith(".py")}
    for e in entries:
        if e.endswith(".py"):
            todo |= _imports(Path(e))
    done: set[str] = set()
    while todo:
        m = todo.pop()
        done.add(m)
        todo |= _imports(PACKAGE_DIR / f"{m}.py") - done
    return sorted(str(PACKAGE_DIR / f"{m}.py") for m in done)


def angle_key(alpha0_deg: float) -> str:
    """Summary key of an angle of attack: one decimal ("29.1", "31.0")."""
    return f"{alpha0_deg:.1f}"


def step_error(snakemake, err: BaseException) -> str:
    """One line for a failed step: the rule, its data inputs (not the library sources) and the error."""
    inputs = [str(f) for f in snakemake.input if not os.path.abspath(f).startswith(str(PACKAGE_DIR))]
    what = str(err) if isinstance(err, InputError) else f"{type(err).__name__}: {err}".rstrip(": ")
    return one_line(f"rule {snakemake.rule} (inputs: {', '.join(inputs) or 'none'}): {what}")


def run_step(main, snakemake) -> None:
    """Run ``main(snakemake)`` with logging to the rule's log file; any exception ends the step with
    the one line of :func:`step_error` on stderr and in the log, and the traceback in the log only."""
    stderr = logging.StreamHandler(sys.stderr)
    stderr.setLevel(logging.INFO)
    handlers = [stderr]
    if snakemake.log:
        Path(snakemake.log[0]).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(snakemake.log[0], mode="w", encoding="utf-8"))
    logging.basicConfig(level=logging.DEBUG, format="%(asctime)s %(name)s %(levelname)s %(message)s",
                        handlers=handlers, force=True)
    for noisy in ("matplotlib", "numba", "PIL"):
        logging.getLogger(noisy).setLevel(logging.WARNING)
    try:
        main(snakemake)
    except Exception as err:  # noqa: BLE001 - every failure becomes one line; the log keeps the traceback
        log.error("%s", step_error(snakemake, err))
        log.debug("traceback", exc_info=True)
        sys.exit(1)
