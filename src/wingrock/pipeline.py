"""Glue between Snakemake and the package: the modules a step imports, angle keys and grids, running a step.

Every workflow script is a thin ``main(snakemake)`` run through :func:`run_step`, which sends the
log to the rule's ``log:`` file and turns any exception into one line (rule, inputs, error; a bad
input names its file, line and value) while the log file keeps the traceback. The configuration
checks live in :mod:`wingrock.inputs.config` and :mod:`wingrock.inputs.checks`.
"""

from __future__ import annotations

import ast
import functools
import logging
import os
import re
import sys
from pathlib import Path

import numpy as np

from wingrock.errors import InputError, one_line

__all__ = ["source_files", "alpha0_grid", "chunk_count", "chunk", "step_error", "run_step", "log"]

log = logging.getLogger("wingrock")


PACKAGE_DIR = Path(__file__).resolve().parent


def _module_file(name: str) -> Path | None:
    """The source file of module ``wingrock.<name>`` (``name`` dotted, e.g. ``model.eom``), or None for a
    package or a name that is not a module of wingrock."""
    path = PACKAGE_DIR.joinpath(*name.split(".")).with_suffix(".py")
    return path if name and path.is_file() else None


#: An import statement of wingrock at any depth (its first line, or the whole of a parenthesised name list).
_IMPORT_STATEMENT = re.compile(
    r"^[ \t]*(from[ \t]+wingrock[\w.]*[ \t]+import[ \t]+(?:\([^)]*\)|[^\n]*)|import[ \t]+wingrock[^\n]*)", re.M
)


@functools.cache
def _imports(path: Path) -> frozenset[str]:
    """wingrock modules (dotted names below ``wingrock``) a Python file imports: ``from wingrock.a.b import
    x``, ``from wingrock.a import b`` and ``import wingrock.a.b``, at any depth of the file; parsed once per
    process, as every rule of a workflow asks for the same modules. Only the import statements are parsed
    (found by :data:`_IMPORT_STATEMENT`), not the whole file: Snakemake asks on every call, ``-n`` and
    ``--unlock`` included, and parsing every module of the package would be most of its start-up."""
    found = set()
    for match in _IMPORT_STATEMENT.finditer(path.read_text(encoding="utf-8")):
        try:
            statement = ast.parse(match.group(1).strip())
        except SyntaxError:  # a line of text that only looks like an import
            continue
        for node in ast.walk(statement):
            if isinstance(node, ast.ImportFrom) and node.level == 0 and (node.module or "").split(".")[0] == "wingrock":
                base = node.module.removeprefix("wingrock").lstrip(".")
                found.add(base)
                found |= {f"{base}.{a.name}".lstrip(".") for a in node.names}
            elif isinstance(node, ast.Import):
                found |= {a.name.removeprefix("wingrock.") for a in node.names if a.name.startswith("wingrock.")}
    return frozenset(m for m in found if _module_file(m))


def source_files(*entries: str) -> list[str]:
    """The package's source files a step depends on: the wingrock modules imported, transitively, by
    the given scripts (paths ending in .py) or modules (dotted names below ``wingrock``, e.g.
    ``outputs.figures``). Rules list them as inputs, so that a change to the library reruns exactly the
    steps that use it. The paths are relative to the working directory, so that a finished build moved or
    copied to another folder (with its package) has nothing to do."""
    todo = {e for e in entries if not e.endswith(".py")}
    unknown = sorted(m for m in todo if not _module_file(m))
    if unknown:
        raise ValueError(f"source_files: no module wingrock.{unknown[0]}")
    for e in entries:
        if e.endswith(".py"):
            todo |= _imports(Path(e))
    done: set[str] = set()
    while todo:
        m = todo.pop()
        done.add(m)
        todo |= _imports(_module_file(m)) - done
    return sorted(os.path.relpath(_module_file(m)) for m in done)


def alpha0_grid(grid: dict, validity: dict) -> np.ndarray:
    """The alpha0 grid (deg) of config key ``alpha0_grid``; ``auto`` bounds are the validity range."""
    lo = validity["alpha0_min"] if grid["start_deg"] == "auto" else grid["start_deg"]
    hi = validity["alpha0_max"] if grid["stop_deg"] == "auto" else grid["stop_deg"]
    return np.linspace(lo, hi, grid["points"])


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
    logging.basicConfig(
        level=logging.DEBUG, format="%(asctime)s %(name)s %(levelname)s %(message)s", handlers=handlers, force=True
    )
    for noisy in ("matplotlib", "numba", "PIL", "fontTools"):
        logging.getLogger(noisy).setLevel(logging.WARNING)
    try:
        main(snakemake)
    except Exception as err:  # noqa: BLE001 - every failure becomes one line; the log keeps the traceback
        log.error("%s", step_error(snakemake, err))
        log.debug("traceback", exc_info=True)
        sys.exit(1)
