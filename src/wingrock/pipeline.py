"""Glue between Snakemake and the package: configuration checks, logging, JSON output.

Every workflow script is a thin ``main(snakemake)`` run through :func:`run_step`, which sends the
log to the rule's ``log:`` file and turns a known input error into one clear line (file, line,
value) instead of a traceback.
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
import yaml

from .aircraft import AircraftDataError

log = logging.getLogger("wingrock")


class ConfigError(ValueError):
    """A configuration value the schema rejects; the message names file, line and value."""


def _line_of(config_path: Path, keys) -> int | None:
    """1-based line of the YAML node at ``keys`` in ``config_path`` (None when absent)."""
    try:
        node = yaml.compose(config_path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError):
        return None
    line = None
    for key in keys:
        if isinstance(node, yaml.MappingNode):
            match = [v for k, v in node.value if k.value == str(key)]
            if not match:
                return line
            node = match[0]
        elif isinstance(node, yaml.SequenceNode) and isinstance(key, int) and key < len(node.value):
            node = node.value[key]
        else:
            return line
        line = node.start_mark.line + 1
    return line


def config_location(config_path: str | os.PathLike, keys) -> str:
    """``file:line`` of the key path in the configuration file, or a note that it came from --config."""
    line = _line_of(Path(config_path), keys)
    return f"{config_path}:{line}" if line else f"{config_path} (or --config)"


def check_config(config: dict, schema_path: str | os.PathLike, config_path: str | os.PathLike) -> None:
    """Validate ``config`` against the JSON schema (YAML file); raise :class:`ConfigError`.

    The message names the configuration file and line of the offending key (or says it came from
    ``--config`` on the command line), the key path and the value.
    """
    import jsonschema  # here, not at the top: every job imports this module, only the Snakefile checks

    schema = yaml.safe_load(Path(schema_path).read_text(encoding="utf-8"))
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(config), key=lambda e: list(e.path))
    if not errors:
        _check_angles(config, config_path)
        return
    err = errors[0]
    keys = list(err.absolute_path)
    if err.validator == "additionalProperties":
        extra = sorted(set(err.instance) - set(err.schema.get("properties", {})))
        keys = keys + extra[:1]
    where = config_location(config_path, keys)
    key = ".".join(str(k) for k in keys) or "<top level>"
    raise ConfigError(f"{where}: config key '{key}': {err.message}")


def _check_angles(config: dict, config_path) -> None:
    """Angles are keyed with one decimal (results/simulations/<reading>/31.0.json, summary "31.0"), so
    an angle with more decimals would be simulated at its rounded value: refuse it."""
    for keys in (["cases_deg"], ["continuation", "sweep_deg"]):
        values = config
        for k in keys:
            values = values.get(k, {}) if isinstance(values, dict) else {}
        for i, a in enumerate(values or []):
            if abs(a - round(a, 1)) > 1e-9:
                key = ".".join(keys)
                raise ConfigError(f"{config_location(config_path, [*keys, i])}: config key '{key}': {a} has more "
                                  "than one decimal; angles are keyed and simulated with one decimal")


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


def _cells(values) -> list[str]:
    """CSV cells of a column: numbers with 12 significant digits (non-finite ones empty), text as is."""
    values = np.asarray(values)
    if values.dtype.kind not in "US":
        return [f"{x:.12g}" if math.isfinite(x) else "" for x in values.astype(float).tolist()]
    bad = [v for v in values.tolist() if any(c in v for c in ',"\n')]
    if bad:
        raise ValueError(f"text cells may not hold commas, quotes or newlines: {bad[:3]}")
    return values.tolist()


def write_table(path, columns):
    """Write {column: 1-D array} as CSV: numbers with 12 significant digits (the data behind a
    figure), text columns (e.g. names) as they are."""
    names = list(columns)
    cells = [_cells(columns[n]) for n in names]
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


def run_step(main, snakemake) -> None:
    """Run ``main(snakemake)`` with logging to the rule's log file and clean input errors."""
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
    except (AircraftDataError, ConfigError) as err:
        log.error("%s", err)
        sys.exit(1)
    except (ValueError, RuntimeError) as err:  # e.g. no onset in range, AUTO failure: a property of the data
        log.error("%s: %s", type(err).__name__, err)
        log.debug("traceback", exc_info=True)  # the log file keeps it; stderr shows the one line
        sys.exit(1)
