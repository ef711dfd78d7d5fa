"""The compile cache: a damaged or altered entry is detected and rebuilt, never run; a cache folder that
cannot be one is refused when Snakemake starts.

A cache entry ``rhs_<key>.py`` is code that every job imports, possibly from a folder shared by a cluster's
nodes. These tests damage entries the way a full disk or a killed writer does (a file cut short, zero
bytes, bytes that are not UTF-8) and alter one the way a second user of a shared folder could (valid
Python, correctly sealed, computing something else), then check the field that comes back computes the
right numbers. numba's own entries (the ``.nbi`` index and ``.nbc`` data files of the integrator and of a
generated field) are damaged the same way and loaded in fresh processes, since numba reads a function's
entry once per process.
"""

import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from builds import run_snakemake

from wingrock.errors import InputError
from wingrock.inputs.checks import check_cache_dir
from wingrock.numerics import codegen, dop853
from wingrock.numerics.codegen import DamagedCodeError, compile_rhs, load_rhs

x, v = sp.symbols("x v")
#: A damped Duffing oscillator: at (x, v) = (0.5, -0.25) its acceleration is -0.5 - 0.0125 + 0.025 = -0.4875.
FIELD = ([x, v], [v, -x - 0.1 * x**3 - 0.1 * v])
STATE, ACCELERATION = np.array([0.5, -0.25]), -0.5 - 0.1 * 0.125 - 0.1 * -0.25


def _entry(tmp_path):
    field = compile_rhs(*FIELD, cache_dir=tmp_path)
    return field, tmp_path / f"rhs_{field.key}.py"


def _forget(path):
    """Drop the imported module of an entry, as a fresh job process would not have it."""
    sys.modules.pop(codegen._module_name(path), None)


@pytest.mark.parametrize("damage", ["cut", "empty", "not_utf8"])
def test_a_damaged_entry_is_regenerated(tmp_path, damage):
    field, path = _entry(tmp_path)
    intact = path.read_bytes()
    path.write_bytes({"cut": intact[: len(intact) // 2], "empty": b"", "not_utf8": b"\xff\xfe" + intact}[damage])
    _forget(path)
    again = compile_rhs(*FIELD, cache_dir=tmp_path)
    assert path.read_bytes() == intact and again.source == field.source
    assert again(0, STATE)[1] == pytest.approx(ACCELERATION, rel=1e-15)


@pytest.mark.parametrize("damage", ["cut", "altered"])
def test_a_job_imports_an_entry_only_if_its_bytes_match_the_recorded_digest(tmp_path, damage):
    field, path = _entry(tmp_path)
    text = path.read_text()
    if damage == "cut":
        path.write_text(text[: len(text) // 3])
    else:
        # a valid, correctly sealed module that computes another field: only the recorded digest tells
        body = text.partition("\n")[2].replace("out[1] =", "out[1] = 1000.0 +")
        path.write_text(codegen._sealed(body))
    _forget(path)
    job = load_rhs(field.key, field.source, field.states, field.params, tmp_path, expected=field.digest)
    assert path.read_text() == field.source
    assert job(0, STATE)[1] == pytest.approx(ACCELERATION, rel=1e-15)


def test_a_damaged_record_is_refused(tmp_path):
    field, _ = _entry(tmp_path)
    with pytest.raises(DamagedCodeError, match=field.key):
        load_rhs(field.key, field.source[:-20], field.states, field.params, tmp_path, expected=field.digest)


def test_the_seal_is_the_digest_of_the_module_below_it(tmp_path):
    field, path = _entry(tmp_path)
    first, _, body = path.read_text().partition("\n")
    assert first.split()[-1] == codegen.digest(body) == hashlib.sha256(body.encode()).hexdigest()
    assert field.digest == codegen.digest(path.read_text())


def _refusal(path, blocker, strerror, where=f"environment variable {codegen.CACHE_ENV}"):
    """The one line :func:`check_cache_dir` gives for ``path``: ``blocker`` is the file in the way (None: the
    folder is not writable)."""
    fix = f"remove the file {blocker} or set" if blocker else "make it writable or set"
    return (
        f"{where}: the compile cache must be a folder this user can write to; {fix} {codegen.CACHE_ENV} to another "
        f"folder ({path}: {strerror})"
    )


@pytest.mark.parametrize("case", ["file_as_folder", "file_as_parent", "default_under_a_file", "not_writable"])
def test_a_cache_folder_that_cannot_be_one_is_refused(tmp_path, monkeypatch, case):
    """One line naming where the folder was set, the fix and the folder; a folder that can be one is created."""
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    if case == "not_writable":
        if os.geteuid() == 0:
            pytest.skip("root writes to any folder")
        path, expected = tmp_path / "locked", None
        path.mkdir(mode=0o555)
    else:
        path = {"file_as_folder": blocker, "file_as_parent": blocker / "rhs"}.get(case, blocker / "wingrock" / "rhs")
        expected = blocker
    where = f"environment variable {codegen.CACHE_ENV}"
    if case == "default_under_a_file":
        monkeypatch.delenv(codegen.CACHE_ENV, raising=False)
        monkeypatch.setenv("XDG_CACHE_HOME", str(blocker))
        where = "the compile cache ($XDG_CACHE_HOME or ~/.cache)"
    else:
        monkeypatch.setenv(codegen.CACHE_ENV, str(path))
    strerror = {"file_as_folder": "File exists", "not_writable": "Permission denied"}.get(case, "Not a directory")
    with pytest.raises(InputError) as refused:
        check_cache_dir()
    assert str(refused.value) == _refusal(path, expected, strerror, where)
    monkeypatch.setenv(codegen.CACHE_ENV, str(tmp_path / "new" / "rhs"))
    assert check_cache_dir() == tmp_path / "new" / "rhs" and (tmp_path / "new" / "rhs").is_dir()


@pytest.mark.build
def test_snakemake_stops_at_start_on_a_bad_cache_folder(tmp_path, monkeypatch):
    """One line naming the variable, the fix and the path, exit status 1, before any job: a dry run gets no
    further than the start-up checks (it would list the jobs) and writes nothing."""
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    monkeypatch.setenv(codegen.CACHE_ENV, str(blocker))
    run = run_snakemake(tmp_path / "work", ["-n"], check=False)
    assert run.returncode == 1, run.stderr
    assert [line for line in run.stderr.splitlines() if codegen.CACHE_ENV in line] == [
        _refusal(blocker, blocker, "File exists")
    ], run.stderr
    assert "Job stats" not in run.stdout + run.stderr and not (tmp_path / "work" / "results").exists()


#: The cubic coefficients of the fields of the numba-cache tests: FIELD's and two more, an entry each.
CUBICS = (0.1, 0.2, 0.3)
#: Run in a fresh interpreter with the compile cache folder as argument (and as $WINGROCK_CACHE_DIR, where the
#: integrator is): compile (or load) every field of CUBICS and the integrator, integrate each field, print the
#: histories, the fields' keys and numba's cache hits and misses; warnings go to stderr as one line each.
_NUMBA_CHILD = f"""import json, logging, sys
import numpy as np, sympy as sp
logging.basicConfig(format="%(name)s %(levelname)s: %(message)s")
from wingrock.numerics import dop853
from wingrock.numerics.codegen import compile_rhs
from wingrock.numerics.simulate import simulate
x, v = sp.symbols("x v")
fields = [compile_rhs([x, v], [v, -x - c * x**3 - 0.1 * v], cache_dir=sys.argv[1]) for c in {CUBICS!r}]
stats = lambda f: [sum(f.stats.cache_hits.values()), sum(f.stats.cache_misses.values())]
print(json.dumps({{
    "histories": [simulate(f, np.array([0.5, -0.25]), 5.0).x.tolist() for f in fields],
    "keys": [f.key for f in fields],
    "integrator": stats(dop853.integrate),
    "fields": [stats(f.func) for f in fields],
}}))
"""
#: One line per damaged numba cache entry (group 1: the entry's path without .nbi/.nbc).
_HEALED = re.compile(
    r"wingrock\.numerics\.codegen WARNING: numba cache entry (\S+) \(\.nbi, \.nbc\) is damaged "
    r"\(\w+: .*\): removed, compiling again"
)
#: How a file is damaged: cut short (half of it), emptied, or overwritten with junk of its own length (lines
#: that pickle reads as an integer that is no number: the ValueError numba lets through).
DAMAGES = {
    "cut": lambda data: data[: len(data) // 2],
    "empty": lambda data: b"",
    "junk": lambda data: (b"I am not a pickle\n" * (len(data) // 18 + 1))[: len(data)],
}


def _numba_child(cache):
    """Run _NUMBA_CHILD on the cache folder ``cache`` in a fresh interpreter: (its report, its warnings about
    numba cache entries)."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path), **{codegen.CACHE_ENV: str(cache)})
    run = subprocess.run([sys.executable, "-c", _NUMBA_CHILD, str(cache)], env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout), [line for line in run.stderr.splitlines() if "numba cache entry" in line]


@pytest.fixture(scope="module")
def numba_cache(tmp_path_factory):
    """A compile cache folder holding numba's entries of the integrator (copied from this process's, which the
    import of dop853 compiled or loaded) and of the fields of CUBICS, and the report of the run that made it."""
    cache = tmp_path_factory.mktemp("numba_cache")
    integrator = Path(dop853.integrate.stats.cache_path)
    shutil.copytree(integrator, cache / integrator.name)
    report, healed = _numba_child(cache)
    assert healed == [] and report["integrator"] == [1, 0] and report["fields"] == [[0, 1]] * len(CUBICS)
    return cache, report


def _entries(cache, keys):
    """numba's entries (paths without .nbi/.nbc) of the integrator and of the fields ``keys`` in ``cache``."""
    (integrator,) = cache.glob("dop853_*/dop853.integrate-*.nbi")
    fields = [next((cache / "__pycache__").glob(f"rhs_{key}.rhs-*.nbi")) for key in keys]
    return [path.with_suffix("") for path in (integrator, *fields)]


def _file(entry, suffix):
    """The index (``nbi``) or the one data file (``nbc``) of a numba cache entry."""
    if suffix == "nbi":
        return entry.with_name(f"{entry.name}.nbi")
    (data,) = entry.parent.glob(f"{entry.name}.*.nbc")
    return data


@pytest.mark.parametrize(
    "suffix, damages",
    [("nbi", ("junk", "cut", "empty", "junk")), ("nbc", ("cut", "cut", "empty", "junk"))],
    ids=["index", "data"],
)
@pytest.mark.build
def test_a_damaged_numba_cache_entry_is_compiled_again(numba_cache, tmp_path, suffix, damages):
    """The index (or data) file of the integrator's entry and of each field's, each damaged as ``damages`` says
    (in that order): a fresh process compiles every one again with one warning naming it and computes the same
    histories as the undamaged cache; a second fresh process loads every entry, without a warning."""
    built, undamaged = numba_cache
    cache = tmp_path / "cache"
    shutil.copytree(built, cache)  # with the files' times, on which numba's index is keyed
    entries = _entries(cache, undamaged["keys"])
    wrecked = {}
    for entry, damage in zip(entries, damages, strict=True):
        path = _file(entry, suffix)
        wrecked[path] = DAMAGES[damage](path.read_bytes())
        path.write_bytes(wrecked[path])

    report, healed = _numba_child(cache)
    assert sorted(_HEALED.fullmatch(line).group(1) for line in healed) == sorted(map(str, entries)), healed
    assert report["histories"] == undamaged["histories"]
    assert report["integrator"] == [0, 1] and report["fields"] == [[0, 1]] * len(CUBICS)
    assert all(path.read_bytes() != damaged for path, damaged in wrecked.items())

    again, healed = _numba_child(cache)
    assert healed == [] and again["histories"] == undamaged["histories"]
    assert again["integrator"] == [1, 0] and again["fields"] == [[1, 0]] * len(CUBICS)


def _described(x):
    """A docstring."""
    return x + 1  # a comment


def _undescribed(x):
    return x + 1


def _changed(x):
    """A docstring."""
    return x + 2


def test_the_key_follows_the_generators_code_not_its_descriptions():
    """Rewording a docstring or a comment of the generator keeps every cache entry; changing its code does not."""
    assert codegen._code_of(_described).replace("_described", "f") == codegen._code_of(_undescribed).replace(
        "_undescribed", "f"
    )
    assert codegen._code_of(_described).replace("_described", "f") != codegen._code_of(_changed).replace(
        "_changed", "f"
    )


def test_the_numba_modules_of_the_project_are_cached_per_machine():
    """The integrator's and the polynomial route's numba functions are kept in the compile cache, each module's
    in a folder named by its stem and the hash of its bytes (which every clone of the same version shares), not
    in a ``__pycache__`` of the clone; other modules' functions keep numba's own locators."""
    from wingrock.numerics import quartic

    for module, functions in (
        (dop853, [dop853.integrate]),
        (quartic, [quartic.class_coefficients, quartic._dutch_roll_signs, quartic._dutch_roll_reals]),
    ):
        digest = hashlib.sha256(Path(module.__file__).read_bytes()).hexdigest()[:20]
        for function in functions:
            path = Path(function.stats.cache_path)
            assert path.name == f"{Path(module.__file__).stem}_{digest}" and "__pycache__" not in path.parts
    import numba

    elsewhere = numba.njit(cache=True)(_unrelated)
    assert Path(elsewhere.stats.cache_path).name == "__pycache__"


def _unrelated(x):
    return x + 1
