"""Glue between Snakemake and the package: the modules a step imports, angle keys and grids, running a step.

Every workflow script is a thin ``main(snakemake)`` run through :func:`run_step`, which sends the
log to the rule's ``log:`` file and turns any exception into one line (rule, inputs, error; a bad
input names its file, line and value) while the log file keeps the traceback. The configuration
checks live in :mod:`wingrock.config` and :mod:`wingrock.checks`.
"""

from __future__ import annotations

import ast
import functools
import logging
import os
import sys
from pathlib import Path

import numpy as np

from .errors import InputError, one_line

__all__ = ["source_files", "alpha0_grid", "angle_key", "chunk_count", "chunk", "step_error", "run_step", "log"]

log = logging.getLogger("wingrock")


PACKAGE_DIR = Path(__file__).resolve().parent


@functools.cache
def _imports(path: Path) -> frozenset[str]:
    """wingrock modules imported by a Python file (absolute ``wingrock.x`` or relative ``.x``); parsed once
    per process, as every rule of a workflow asks for the same modules."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level == 1 or base.split(".")[0] == "wingrock":
                sub = base.removeprefix("wingrock").lstrip(".")
                found |= {sub.split(".")[0]} if sub else {a.name for a in node.names}
        elif isinstance(node, ast.Import):
            found |= {a.name.split(".")[1] for a in node.names if a.name.startswith("wingrock.")}
    return frozenset(m for m in found if (PACKAGE_DIR / f"{m}.py").exists())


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


def alpha0_grid(grid: dict, validity: dict) -> np.ndarray:
    """The alpha0 grid (deg) of config key ``alpha0_grid``; ``auto`` bounds are the validity range."""
    lo = validity["alpha0_min"] if grid["start_deg"] == "auto" else grid["start_deg"]
    hi = validity["alpha0_max"] if grid["stop_deg"] == "auto" else grid["stop_deg"]
    return np.linspace(lo, hi, grid["points"])


def angle_key(alpha0_deg: float) -> str:
    """Summary key of an angle of attack: one decimal ("29.1", "31.0")."""
    return f"{alpha0_deg:.1f}"


def chunk_count(items: int, per_chunk: int) -> int:
    """Jobs that hold ``items`` items, ``per_chunk`` each (the last may hold fewer); 0 for no items."""
    return -(-items // per_chunk)


def chunk(items: int, per_chunk: int, index: int) -> range:
    """The items of job ``index`` of :func:`chunk_count`."""
    return range(index * per_chunk, min(items, (index + 1) * per_chunk))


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
