"""Mutation testing of the science and statistics modules, outside the default test suite.

Runs mutmut (pinned in environment.txt, configured under ``[tool.mutmut]`` in pyproject.toml: the modules it
mutates, the unit tests it runs against each mutant), then sets every mutant that no test killed against the
triage file mutation/triage.toml, where each survivor that cannot be killed is recorded as equivalent with the
reason. Prints the counts and the untriaged survivors with their diffs, and exits 1 if there is one::

    .venv/bin/python mutation/run.py            # mutate, test, triage (mutmut reuses its earlier results)
    .venv/bin/python mutation/run.py --triage   # triage the results of the last run only

A survivor is matched to a triage entry by its function and the lines its diff removes and adds (whitespace
stripped), not by mutmut's number, which moves when the function is edited. See mutation/README.md.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
import tomllib
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TRIAGE = ROOT / "mutation" / "triage.toml"
MUTMUT = [sys.executable, "-m", "mutmut"]
#: mutmut's statuses of a mutant that no test killed.
NOT_KILLED = ("survived", "no tests", "timeout", "suspicious", "segfault")


def function_of(name: str) -> str:
    """The mutated function of a mutant name (``pkg.mod.x_f__mutmut_3`` -> ``pkg.mod.f``; methods
    ``pkg.mod.xǁClassǁm__mutmut_3`` -> ``pkg.mod.Class.m``)."""
    stem = name.rsplit("__mutmut_", 1)[0]
    module, _, function = stem.rpartition(".")
    if function.startswith("xǁ"):
        function = ".".join(part for part in function[2:].split("ǁ") if part)
    elif function.startswith("x_"):
        function = function[2:]
    return f"{module}.{function}"


def change_of(diff: str) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The (removed, added) lines of a unified diff, whitespace stripped, file headers left out."""
    removed, added = [], []
    for line in diff.splitlines():
        if line.startswith(("---", "+++")):
            continue
        if line.startswith("-"):
            removed.append(line[1:].strip())
        elif line.startswith("+"):
            added.append(line[1:].strip())
    return tuple(removed), tuple(added)


def load_triage(path: Path = TRIAGE) -> dict[tuple, str]:
    """{(function, removed, added): why} of the equivalent mutants of ``path``; one line per bad entry."""
    entries = tomllib.loads(path.read_text()).get("equivalent", [])
    out = {}
    for i, entry in enumerate(entries, 1):
        missing = {"function", "removed", "added", "why"} - set(entry)
        if missing or not entry["why"].strip():
            sys.exit(f"{path}: equivalent entry {i}: needs function, removed, added and a reason (why)")
        key = (entry["function"], tuple(_lines(entry["removed"])), tuple(_lines(entry["added"])))
        out[key] = entry["why"]
    return out


def _lines(text: str) -> list[str]:
    return [line.strip() for line in text.strip().splitlines()]


def statuses() -> dict[str, tuple[str, Path]]:
    """{mutant name: (status, mutated file)} of mutmut's last run, read in this process from mutmut's records."""
    from mutmut.__main__ import status_by_exit_code
    from mutmut.mutation.data import SourceFileMutationData
    from mutmut.utils.file_utils import walk_mutatable_files

    found = {}
    for path in walk_mutatable_files():
        data = SourceFileMutationData(path=path)
        data.load()
        for name, code in data.exit_code_by_key.items():
            found[name] = (status_by_exit_code[code], path)
    return found


def diff_of(name: str, path: Path) -> str:
    """mutmut's diff of one mutant of ``path``."""
    from mutmut.mutation.diff_apply import get_diff_for_mutant

    return get_diff_for_mutant(name, path=path)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--triage", action="store_true", help="triage the last run's results without running")
    args = parser.parse_args(argv)
    triage = load_triage()
    started = time.monotonic()
    if not args.triage:
        subprocess.run([*MUTMUT, "run"], cwd=ROOT, check=False)
    run_s = time.monotonic() - started
    os.chdir(ROOT)  # mutmut reads its configuration and records relative to the working folder
    records = statuses()
    found = {name: status for name, (status, _) in records.items()}
    if not found:
        sys.exit("mutation/run.py: no mutmut results: run without --triage first")
    counts = Counter(found.values())
    used, untriaged = set(), []
    for name, status in sorted(found.items()):
        if status not in NOT_KILLED:
            continue
        diff = diff_of(name, records[name][1])
        key = (function_of(name), *change_of(diff))
        if key in triage:
            used.add(key)
        else:
            untriaged.append((name, status, diff))
    stale = [key for key in triage if key not in used]
    per_module = Counter(function_of(n).rsplit(".", 1)[0] for n in found)
    print(json.dumps({"mutants": len(found), "by_status": dict(counts), "by_module": dict(per_module)}, indent=2))
    print(
        f"equivalent (triaged): {len(used)}; untriaged: {len(untriaged)}; triage entries matching nothing: {len(stale)}"
    )
    if not args.triage:
        print(f"mutmut run: {run_s:.0f} s wall")
    for name, status, diff in untriaged:
        print(f"\n## {name} ({status})\n{diff.strip()}")
    for function, removed, added in stale:
        print(f"stale triage entry: {function}: {' / '.join(removed)} -> {' / '.join(added)}")
    return 1 if untriaged else 0


if __name__ == "__main__":
    sys.exit(main())
