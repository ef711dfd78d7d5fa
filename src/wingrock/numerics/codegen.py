"""Code generation of a numba right-hand side from a sympy vector field.

:func:`compile_rhs` turns a first-order field dx/dt = f(x; p) into a numba-compiled
``rhs(t, y, p)`` with the signature :data:`SIGNATURE` that :mod:`wingrock.numerics.dop853` integrates;
:func:`lambdify_rhs` is the plain ``sympy.lambdify`` reference used for checks and for
:func:`wingrock.numerics.simulate.benchmark`.

With a ``cache_dir`` (the pipeline uses :func:`default_cache_dir`) a field is generated and
compiled once per machine: the module ``rhs_<key>.py``, keyed by :func:`cache_key`, is written
there once (atomically, so jobs may race) and imported, and numba keeps its machine code in
``__pycache__`` beside it.  :func:`load_rhs` imports a generated field from its key, source and digest
(``RHS.key``, ``RHS.source``, ``RHS.digest``) without sympy, which only the generator imports.

A cache entry is code that every job imports, from a folder that may be shared (a cluster's nodes) and
may hold a damaged file (a full disk, a network file system, a killed writer). It is never imported
unchecked: the first line of a generated module holds the SHA-256 of the lines below it, so
:func:`compile_rhs` detects a damaged entry and writes it again, and :func:`load_rhs` imports an entry
only if its bytes match the digest the build recorded (``code.json``), rewriting it from the recorded
source otherwise. numba's own cache files of this project's functions (``.nbi`` index and ``.nbc`` data, of a
generated field and of :mod:`wingrock.numerics.dop853`) are checked by loading them: after
:func:`heal_numba_cache` a damaged one is removed and compiled again, with one warning, where numba itself
would fail.
"""

from __future__ import annotations

import ast
import contextlib
import functools
import glob
import hashlib
import importlib.util
import inspect
import logging
import os
import sys
import tempfile
import textwrap
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from wingrock.errors import one_line
from wingrock.inputs.cache import CACHE_ENV, default_cache_dir  # re-exported: the folder of the compiled code

__all__ = [
    "SIGNATURE",
    "CACHE_ENV",
    "RHS",
    "compile_rhs",
    "load_rhs",
    "lambdify_rhs",
    "cache_key",
    "default_cache_dir",
    "digest",
    "DamagedCodeError",
    "heal_numba_cache",
    "cache_per_machine",
]

log = logging.getLogger(__name__)

#: numba signature of every generated right-hand side: dy/dt = rhs(t, y, p).
SIGNATURE = "float64[:](float64, float64[:], float64[:])"


@dataclass(frozen=True)
class RHS:
    """A compiled vector field ``func(t, y, p) -> dy/dt`` with ``p`` a float64 parameter array.

    ``func`` is what :func:`wingrock.numerics.simulate.simulate` hands to ``solve_ivp`` (through ``args=(p,)``);
    calling the object itself is the convenient, slower form ``rhs(t, y, p=None)``.
    """

    func: Callable
    states: tuple[str, ...]
    params: tuple[str, ...]
    backend: str
    compile_time: float
    source: str = ""
    key: str = ""

    @property
    def digest(self) -> str:
        """SHA-256 of :attr:`source` (hex): what a job checks a cache entry's bytes against."""
        return digest(self.source)

    def param_array(self, values=None) -> np.ndarray:
        """Parameter values as the array ``func`` expects; ``values`` is a sequence in the
        order of ``params`` or a mapping from parameter name (or symbol) to value."""
        if values is None:
            if self.params:
                raise ValueError(f"parameter values required for {self.params}")
            return np.zeros(0)
        if isinstance(values, Mapping):
            named = {str(k): float(v) for k, v in values.items()}
            missing = [n for n in self.params if n not in named]
            extra = sorted(set(named) - set(self.params))
            if missing or extra:
                raise ValueError(f"parameters missing {missing}, unknown {extra}")
            values = [named[n] for n in self.params]
        p = np.asarray(values, dtype=float).reshape(-1)
        if p.size != len(self.params):
            raise ValueError(f"expected {len(self.params)} parameter values, got {p.size}")
        return p

    def __call__(self, t, y, p=None):
        return self.func(float(t), np.asarray(y, dtype=float), self.param_array(p))


def _symbols(states, exprs, params):
    import sympy as sp

    states = tuple(sp.sympify(s) for s in states)
    params = tuple(sp.sympify(s) for s in params)
    exprs = [sp.sympify(e) for e in exprs]
    if len(exprs) != len(states):
        raise ValueError(f"{len(states)} states but {len(exprs)} expressions")
    unknown = set().union(*(e.free_symbols for e in exprs)) - set(states) - set(params)
    if unknown:
        raise ValueError(f"expressions contain symbols that are neither states nor params: {sorted(map(str, unknown))}")
    return states, exprs, params


_EXACT_INT = 2**53  # integers beyond this print as doubles (numba: int64 literals only)


def _as_doubles(expr):
    """``expr`` with every non-integer Rational and every integer larger than 2**53 in
    magnitude replaced by the nearest double, as a Float: the generated code then holds one
    float literal per coefficient instead of p/q (or a literal too large for int64, e.g.
    241962000000000000000).  Exponents stay exact (x**(1/2) still prints as sqrt)."""
    import sympy as sp

    if expr.is_Rational:
        if expr.is_Integer and abs(expr) <= _EXACT_INT:
            return expr
        return sp.Float(float(expr))
    if expr.is_Pow:
        return sp.Pow(_as_doubles(expr.base), expr.exp)
    if not expr.args or expr.is_Atom:
        return expr
    return expr.func(*(_as_doubles(a) for a in expr.args))


@functools.cache
def _printer():
    """Python printer for numba: ``math.`` functions, floats printed round-trip exactly,
    numbers that are not small integers as double literals (see :func:`_as_doubles`)."""
    from sympy.printing.pycode import PythonCodePrinter

    class Printer(PythonCodePrinter):
        def __init__(self):
            super().__init__({"fully_qualified_modules": True})

        def _print_Float(self, expr):
            return repr(float(expr))

        def _print_Rational(self, expr):
            return self._print_Integer(expr) if expr.is_Integer else repr(float(expr))

        def _print_Integer(self, expr):
            return str(expr.p) if abs(expr.p) <= _EXACT_INT else repr(float(expr))

    return Printer()


def _rhs_source(states, exprs, params, cache: bool) -> str:
    """Source of a module defining ``rhs(t, y, p)``, common subexpressions hoisted; ``cache``
    is numba's ``cache=`` (machine code kept beside a module file)."""
    import sympy as sp

    ys = sp.symbols(f"_y0:{len(states)}")
    ps = sp.symbols(f"_p0:{len(params)}")
    subs = dict(zip(states + params, ys + ps))
    exprs = [_as_doubles(e.xreplace(subs)) for e in exprs]
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("_c"), optimizations="basic")
    printer = _printer()
    lines = [
        "# generated by wingrock.numerics.codegen.compile_rhs; states "
        + ", ".join(map(str, states))
        + "; params "
        + ", ".join(map(str, params)),
        "import math",
        "import numba",
        "import numpy as np",
        "",
        "",
        f"@numba.njit({SIGNATURE!r}, cache={cache})",
        "def rhs(t, y, p):",
    ]
    lines += [f"    {y} = y[{i}]" for i, y in enumerate(ys)]
    lines += [f"    {q} = p[{i}]" for i, q in enumerate(ps)]
    lines += [f"    {c} = {printer.doprint(v)}" for c, v in temps]
    lines.append(f"    out = np.empty({len(ys)})")
    lines += [f"    out[{i}] = {printer.doprint(e)}" for i, e in enumerate(reduced)]
    lines.append("    return out")
    return _sealed("\n".join(lines) + "\n")


_SEAL = "# sha256 of the lines below: "


def digest(text: str) -> str:
    """SHA-256 (hex) of ``text`` encoded as UTF-8."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _sealed(body: str) -> str:
    """``body`` under a first line holding its digest (:func:`_intact` checks it)."""
    return f"{_SEAL}{digest(body)}\n{body}"


def _intact(text: str) -> bool:
    """Whether a generated module's first line holds the digest of the rest (a file cut short, or
    altered, fails)."""
    first, _, body = text.partition("\n")
    return first.startswith(_SEAL) and first.removeprefix(_SEAL) == digest(body)


class DamagedCodeError(ValueError):
    """A recorded source that does not match its recorded digest: the build's own record is damaged."""


def _code_of(func) -> str:
    """The code of ``func`` without its docstring and comments (``ast.unparse``): what it does, not how it
    is described, so that editing a docstring does not invalidate the cache."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(func)))
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (
            isinstance(body, list)
            and body
            and isinstance(body[0], ast.Expr)
            and isinstance(getattr(body[0], "value", None), ast.Constant)
            and isinstance(body[0].value.value, str)
        ):
            node.body = body[1:] or [ast.Pass()]
    return ast.unparse(tree)


@functools.cache
def _generator() -> bytes:
    """What the generated code depends on besides the field: the code of the generating functions, the
    signature and sympy's version (its printers)."""
    import sympy as sp

    parts = [_code_of(f) for f in (_as_doubles, _printer, _rhs_source, _sealed)]
    return "".join([*parts, SIGNATURE, str(_EXACT_INT), sp.__version__]).encode()


def cache_key(states, exprs, params) -> str:
    """SHA-256 (20 hex digits) of the field (sympy's ``srepr`` of states, expressions and
    parameters, in order) and of the generator (:func:`_generator`); much cheaper to compute than
    the code."""
    import sympy as sp

    generator = _generator()
    field = sp.srepr((tuple(states), tuple(exprs), tuple(params))).encode()
    return hashlib.sha256(generator + field).hexdigest()[:20]


def _read(path: Path) -> str | None:
    """The text of ``path``, or None if it is missing or not UTF-8."""
    try:
        return path.read_text(encoding="utf-8")
    except (FileNotFoundError, UnicodeDecodeError):
        return None


def _write(path: Path, text: str, *, replace: bool = False) -> None:
    """Write ``text`` to ``path`` atomically: readers never see a half-written module. By default create
    it, keeping a file another process wrote first (its mtime, on which numba's cache index is keyed, never
    changes); with ``replace``, write over a damaged file (numba then recompiles)."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=".tmp")
    try:
        os.fchmod(fd, 0o644)  # mkstemp's 0600 would hide it from others sharing the cache folder
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        if replace:
            os.replace(tmp, path)
        else:
            with contextlib.suppress(FileExistsError):
                os.link(tmp, path)
    finally:
        with contextlib.suppress(FileNotFoundError):  # os.replace moved it
            os.unlink(tmp)


#: Prefix of the module name a generated field is imported under (numba's cached code re-imports it by name).
_MODULE_PREFIX = "wingrock_rhs_"


def _module_name(path: Path) -> str:
    return f"{_MODULE_PREFIX}{path.stem.removeprefix('rhs_')}"


def _import(path: Path):
    name = _module_name(path)
    module = sys.modules.get(name)
    if module is None:
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        # numba's cached code re-imports its module by name when it is loaded
        sys.modules[name] = module
        heal_numba_cache()  # before the module's eager compile loads numba's cache entry
        spec.loader.exec_module(module)
    return module


def _ours(py_func) -> bool:
    """Whether numba's cache entries of ``py_func`` are this project's: a function of :mod:`wingrock` or of a
    generated field."""
    module = getattr(py_func, "__module__", None) or ""
    return module == "wingrock" or module.startswith(("wingrock.", _MODULE_PREFIX))


#: Longest description of the error a damaged numba cache entry raised kept in its warning (pickle may quote
#: a whole line of junk).
_MAX_REASON = 160


def _discard(cache, err: Exception) -> None:
    """Remove the damaged entry of the numba ``cache`` (a ``FunctionCache``: one function's index file and its
    data files), so that the compile that follows saves a new one, and log one warning naming it; if the files
    cannot be removed, the function is compiled without the cache instead."""
    entry = Path(cache.cache_path) / cache._impl.filename_base
    files = [entry.with_name(f"{entry.name}.nbi"), *entry.parent.glob(f"{glob.escape(entry.name)}.*.nbc")]
    try:
        for file in files:
            file.unlink(missing_ok=True)
        outcome = "removed, compiling again"
    except OSError as failed:
        cache.disable()
        outcome = f"not removed ({failed.strerror or failed}), compiling without the cache"
    reason = one_line(f"{type(err).__name__}: {err}")
    if len(reason) > _MAX_REASON:
        reason = reason[: _MAX_REASON - 3] + "..."
    log.warning("numba cache entry %s (.nbi, .nbc) is damaged (%s): %s", entry, reason, outcome)


@functools.cache
def heal_numba_cache() -> None:
    """Make numba compile this project's functions again where their cache entry on disk is damaged.

    numba treats a missing or stale cache entry as a miss, but a damaged one (an index ``.nbi`` or data
    ``.nbc`` file cut short, emptied or overwritten, as a network file system or a disk error leaves it) makes
    loading it raise (``ValueError: invalid literal for int() with base 10``, ``EOFError``,
    ``pickle.UnpicklingError``, ...) and the compile fail. After this call, for a function of :mod:`wingrock`
    or of a generated field, any error while loading its entry is a miss: the entry's files are removed
    (:func:`_discard`, one warning naming them) and the function is compiled and saved again. Other modules'
    numba caches behave as numba's own. Idempotent; imports numba, so it is called where numba is about to
    compile (before a generated module is imported, in :mod:`wingrock.numerics.dop853`).
    """
    from numba.core.caching import FunctionCache

    load = FunctionCache.load_overload

    @functools.wraps(load)
    def load_overload(self, sig, target_context):
        if not _ours(self._py_func):
            return load(self, sig, target_context)
        try:
            return load(self, sig, target_context)
        except Exception as err:  # whatever a damaged file makes pickle or numba raise: a cache miss
            _discard(self, err)
            return None

    FunctionCache.load_overload = load_overload


#: Resolved paths of the module files whose numba functions :func:`cache_per_machine` keeps in the compile cache.
_MACHINE_CACHED: set[str] = set()


def cache_per_machine(module_file) -> None:
    """Make numba keep the machine code of the ``cache=True`` functions of ``module_file`` in the compile cache of
    :func:`default_cache_dir`, in a folder named by the file's stem and a hash of its bytes (``dop853_<hash>``),
    which every clone of the same version shares, instead of numba's default ``__pycache__`` beside the file,
    which every clone would compile anew (numba's own locators where that folder is not writable); a damaged
    entry there is compiled again (:func:`heal_numba_cache`). Called by such a module at its import, before its
    functions compile."""
    _MACHINE_CACHED.add(str(Path(module_file).resolve()))
    _install_machine_locator()
    heal_numba_cache()


@functools.cache
def _install_machine_locator() -> None:
    """Put the locator of :func:`cache_per_machine` first among numba's cache locators (once; imports numba)."""
    from numba.core.caching import CacheImpl, _CacheLocator, _SourceFileBackedLocatorMixin

    class _MachineCacheLocator(_SourceFileBackedLocatorMixin, _CacheLocator):
        def __init__(self, py_func, py_file):
            self._py_file = py_file
            self._lineno = py_func.__code__.co_firstlineno
            digest = hashlib.sha256(Path(py_file).read_bytes()).hexdigest()[:20]
            self._cache_path = str(default_cache_dir() / f"{Path(py_file).stem}_{digest}")

        def get_cache_path(self):
            return self._cache_path

        @classmethod
        def from_function(cls, py_func, py_file):
            if str(Path(py_file).resolve()) not in _MACHINE_CACHED:
                return None  # any other module: numba's own locators
            return super().from_function(py_func, py_file)  # None if the folder is not writable: numba's own

    CacheImpl._locator_classes.insert(0, _MachineCacheLocator)


def compile_rhs(states, exprs, params=(), cache_dir=None) -> RHS:
    """Compile the vector field ``d states/dt = exprs`` with numba.

    Parameters
    ----------
    states : sequence of sympy symbols, the state vector x (its order is the order of y).
    exprs : sequence of sympy expressions f(x; p), one per state (polynomials, sin, cos,
        tan and anything else sympy prints as Python ``math``).
    params : sequence of sympy symbols left symbolic and supplied at integration time.
    cache_dir : folder for the generated module ``rhs_<key>.py`` and numba's cache of its machine
        code (``__pycache__`` there), e.g. :func:`default_cache_dir`; None compiles in memory.
        The key is :func:`cache_key`: changed expressions, state or parameter order, or a
        changed generator never pick up a stale module, and a hit skips code generation.

    The generated source (with common subexpressions eliminated) is in ``RHS.source``;
    ``RHS.compile_time`` includes code generation. A cache entry whose first line does not hold the
    digest of the rest (damaged) is generated again and replaced.
    """
    start = time.perf_counter()
    states, exprs, params = _symbols(states, exprs, params)
    names = tuple(map(str, states)), tuple(map(str, params))
    if cache_dir is None:
        source = _rhs_source(states, exprs, params, cache=False)
        namespace = {}
        exec(compile(source, "<wingrock.numerics.codegen.compile_rhs>", "exec"), namespace)
        return RHS(namespace["rhs"], *names, "numba", time.perf_counter() - start, source)
    key = cache_key(states, exprs, params)
    path = Path(cache_dir) / f"rhs_{key}.py"
    source = _read(path)
    if source is None or not _intact(source):
        source = _rhs_source(states, exprs, params, cache=True)
    return replace(load_rhs(key, source, *names, cache_dir), compile_time=time.perf_counter() - start)


def load_rhs(key: str, source: str, states, params, cache_dir, expected: str | None = None) -> RHS:
    """The generated field ``rhs_<key>.py`` of ``cache_dir``, imported only if its bytes are ``source``
    (their SHA-256 is ``expected``, the digest a build recorded with the source; by default the digest of
    ``source``). A missing entry (a wiped cache, another machine) is written from ``source``, a damaged or
    altered one replaced by it. What :func:`compile_rhs` returned for ``key`` and ``source``, without
    sympy. Raises :class:`DamagedCodeError` if ``source`` itself does not match ``expected`` or its seal."""
    start = time.perf_counter()
    recorded = digest(source)
    expected = expected or recorded
    if recorded != expected or not _intact(source):
        raise DamagedCodeError(f"the recorded source of field {key} does not match its digest {expected[:12]}...")
    path = Path(cache_dir) / f"rhs_{key}.py"
    text = _read(path)
    if text is None:
        path.parent.mkdir(parents=True, exist_ok=True)
        _write(path, source)
        text = _read(path)  # this process's bytes, or those of one that wrote first
    if text is None or digest(text) != expected:
        log.warning("cache entry %s is damaged or altered (its digest is not the recorded one): rewritten", path)
        _write(path, source, replace=True)
        sys.modules.pop(_module_name(path), None)
    return RHS(_import(path).rhs, tuple(states), tuple(params), "numba", time.perf_counter() - start, source, key)


def lambdify_rhs(states, exprs, params=()) -> RHS:
    """The same vector field through plain ``sympy.lambdify(modules='numpy')``: the slow
    reference implementation, independent of :func:`compile_rhs`'s code generation."""
    import sympy as sp

    states, exprs, params = _symbols(states, exprs, params)
    start = time.perf_counter()
    f = sp.lambdify([states, params], exprs, modules="numpy")

    def func(t, y, p):
        return np.array(f(y, p), dtype=float)

    return RHS(func, tuple(map(str, states)), tuple(map(str, params)), "lambdify", time.perf_counter() - start)
