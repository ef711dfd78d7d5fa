"""The pieces of wingrock.numerics.codegen on small constructed inputs: the parameter array a field is called
with, the checks of a field's symbols, the numbers printed as doubles, the seal of a generated module, the
cache folder's default, the atomic writer, and the removal of a damaged numba cache entry.

numba reads a function's cache entry once per process, so the end-to-end behaviour of a damaged entry is
tested in fresh processes (tests/test_cache.py); here :func:`codegen._discard` is called in-process on an
object with the attributes of numba's ``FunctionCache`` that it uses, over a folder of ``.nbi`` / ``.nbc``
files, so that its removal, its warning and its fallback are checked where each can be seen.
"""

import errno
import hashlib
import locale
import logging
import os
import re
import stat
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import sympy as sp

from wingrock.numerics import codegen
from wingrock.numerics.codegen import RHS, DamagedCodeError

x, v, a, b = sp.symbols("x v a b")


def _field(params=("a", "b"), func=None):
    return RHS(func, ("x", "v"), params, "numba", 0.0)


# --- the parameter array -------------------------------------------------------------------------------------


def test_param_array_orders_named_values_as_the_field_declares_them():
    """A mapping by name or by sympy symbol, in any order, gives the values in the order of ``params``, as floats."""
    field = _field()
    np.testing.assert_array_equal(field.param_array({"b": 2, "a": 1}), [1.0, 2.0])
    np.testing.assert_array_equal(field.param_array({b: "2.5", a: -1}), [-1.0, 2.5])
    p = field.param_array((3, 4))
    assert p.dtype == np.float64 and p.shape == (2,) and list(p) == [3.0, 4.0]
    assert field.param_array(np.array([[5.0], [6.0]])).shape == (2,)


def test_param_array_without_values():
    """No values: an empty array for a field without parameters, else an error naming the parameters."""
    empty = _field(params=()).param_array()
    assert empty.shape == (0,) and empty.dtype == np.float64
    with pytest.raises(ValueError) as err:
        _field().param_array()
    assert str(err.value) == "parameter values required for ('a', 'b')"


@pytest.mark.parametrize(
    "values, message",
    [
        ({"a": 1.0}, "parameters missing ['b'], unknown []"),
        ({"a": 1.0, "b": 2.0, "d": 0.0, "c": 0.0}, "parameters missing [], unknown ['c', 'd']"),
        ({"b": 1.0, "z": 2.0}, "parameters missing ['a'], unknown ['z']"),
        ((1.0,), "expected 2 parameter values, got 1"),
        ((1.0, 2.0, 3.0), "expected 2 parameter values, got 3"),
    ],
)
def test_param_array_refuses_values_that_do_not_fit(values, message):
    """A missing or unknown name, or a count other than the field's, is refused with what is wrong."""
    with pytest.raises(ValueError) as err:
        _field().param_array(values)
    assert str(err.value) == message


def test_calling_a_field_passes_a_float_time_and_float_arrays():
    """``rhs(t, y, p)``: the integer time and states arrive as a float and a float64 array, named parameters as
    the ordered parameter array (what a numba function of SIGNATURE accepts)."""
    seen = []

    def func(t, y, p):
        seen.append((t, y, p))
        return -y

    out = _field(func=func)(2, [1, 3], {"b": 5, "a": 4})
    ((t, y, p),) = seen
    assert type(t) is float and t == 2.0
    assert y.dtype == np.float64 and list(y) == [1.0, 3.0] and list(p) == [4.0, 5.0]
    assert list(out) == [-1.0, -3.0]
    _field(params=(), func=func)(0, [0.5, 0.25])
    assert seen[-1][2].shape == (0,)


# --- the field's symbols -------------------------------------------------------------------------------------


def test_symbols_of_strings_are_sympy_symbols():
    """States, expressions and parameters given as strings are read as the sympy symbols they name."""
    states, exprs, params = codegen._symbols(["x", "v"], ["v", "-x - a*v"], ["a"])
    assert states == (x, v) and params == (a,) and exprs == [v, -x - a * v]


@pytest.mark.parametrize(
    "states, exprs, params, message",
    [
        ([x, v], [v], [], "2 states but 1 expressions"),
        ([x], [v, x], [], "1 states but 2 expressions"),
        (
            [x, v],
            [v, -b * x - a * sp.Symbol("k")],
            [a],
            "expressions contain symbols that are neither states nor params: ['b', 'k']",
        ),
    ],
)
def test_symbols_refuses_a_field_that_does_not_fit(states, exprs, params, message):
    """One expression per state, and no symbol that is neither a state nor a parameter (named, sorted)."""
    with pytest.raises(ValueError) as err:
        codegen._symbols(states, exprs, params)
    assert str(err.value) == message


# --- numbers as doubles --------------------------------------------------------------------------------------


def test_integers_stay_exact_up_to_two_to_the_53():
    """Integers of magnitude up to 2**53 (every one a double holds exactly) stay integers; one beyond becomes the
    nearest double; a fraction becomes its double; exponents stay exact."""
    edge = sp.Integer(2**53)
    assert codegen._as_doubles(edge) == edge and codegen._as_doubles(edge).is_Integer
    assert codegen._as_doubles(-edge).is_Integer
    beyond = codegen._as_doubles(sp.Integer(2**53 + 1))
    assert beyond.is_Float and float(beyond) == 2.0**53
    third = codegen._as_doubles(sp.Rational(1, 3) * x)
    assert third == sp.Float(1 / 3) * x and third.args[0].is_Float
    root = codegen._as_doubles(sp.Rational(2, 3) * x ** sp.Rational(1, 2))
    assert root.has(sp.sqrt(x)) and not root.has(sp.Rational(2, 3))
    assert codegen._as_doubles(sp.Pow(sp.Rational(1, 4), x)) == sp.Pow(sp.Float(0.25), x)
    assert codegen._as_doubles(sp.sin(sp.Rational(1, 2) * x)) == sp.sin(sp.Float(0.5) * x)


# --- the seal and the digest ---------------------------------------------------------------------------------


def test_digest_is_sha256_of_utf8():
    """The FIPS 180-2 test vector of "abc", and a non-ASCII text hashed as its UTF-8 bytes."""
    assert codegen.digest("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    assert codegen.digest("\u00e9") == hashlib.sha256(b"\xc3\xa9").hexdigest()
    assert _field().digest == codegen.digest("")


def test_a_sealed_module_is_intact_and_any_change_breaks_the_seal():
    """The seal is the SHA-256 of the lines below it; a changed line, a cut, another hash name or a changed
    prefix fails, as does an empty file."""
    body = "import math\n\n\ndef rhs(t, y, p):\n    return y\n"
    sealed = codegen._sealed(body)
    first, _, rest = sealed.partition("\n")
    assert rest == body and first == "# sha256 of the lines below: " + hashlib.sha256(body.encode()).hexdigest()
    assert codegen._intact(sealed)
    assert not codegen._intact(sealed.replace("return y", "return -y"))
    assert not codegen._intact(sealed[: len(sealed) // 2])
    assert not codegen._intact(first.replace("sha256", "sha512") + "\n" + rest)
    assert not codegen._intact(first.removeprefix("# ") + "\n" + rest)
    assert not codegen._intact("")


# --- the cache folder and its files --------------------------------------------------------------------------


def test_default_cache_dir_falls_back_to_the_home_folder(monkeypatch, tmp_path):
    """An unset or empty $WINGROCK_CACHE_DIR and $XDG_CACHE_HOME: ~/.cache/wingrock/rhs."""
    monkeypatch.setenv("HOME", str(tmp_path))
    monkeypatch.setenv(codegen.CACHE_ENV, "")
    monkeypatch.setenv("XDG_CACHE_HOME", "")
    assert codegen.default_cache_dir() == tmp_path / ".cache" / "wingrock" / "rhs"
    monkeypatch.delenv(codegen.CACHE_ENV)
    monkeypatch.delenv("XDG_CACHE_HOME")
    assert codegen.default_cache_dir() == tmp_path / ".cache" / "wingrock" / "rhs"
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert codegen.default_cache_dir() == tmp_path / "xdg" / "wingrock" / "rhs"


def test_read_gives_none_for_a_missing_or_non_utf8_file(tmp_path):
    """A missing entry and one whose bytes are not UTF-8 read as None (both are written again)."""
    path = tmp_path / "rhs_k.py"
    assert codegen._read(path) is None
    path.write_bytes(b"\xff\xfe not UTF-8")
    assert codegen._read(path) is None
    path.write_bytes("# \u00e9\n".encode())
    assert codegen._read(path) == "# \u00e9\n"


def test_write_creates_a_readable_file_and_replaces_only_when_told(tmp_path):
    """A new file readable by others sharing the folder (0644, not mkstemp's 0600); an existing one is kept
    unless ``replace``; no temporary file is left either way."""
    path = tmp_path / "rhs_k.py"
    codegen._write(path, "first \u00e9\n")
    assert path.read_text(encoding="utf-8") == "first \u00e9\n"
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
    codegen._write(path, "second\n")
    assert path.read_text(encoding="utf-8") == "first \u00e9\n"
    codegen._write(path, "third\n", replace=True)
    assert path.read_text(encoding="utf-8") == "third\n"
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
    assert [p.name for p in tmp_path.iterdir()] == ["rhs_k.py"]


def test_write_goes_through_a_whole_hidden_temporary_beside_the_module(tmp_path, monkeypatch):
    """When the file is linked (or renamed) into place, the temporary holds the whole text and lies in the module's
    own folder (a link or rename is atomic only within one file system), hidden and named after the module
    (.rhs_k.<random>.tmp): one that a killed writer leaves is never taken for a module."""
    seen = []

    def spy(real):
        def call(src, dst, *args, **kwargs):
            seen.append((Path(src), Path(src).read_text(encoding="utf-8"), Path(dst)))
            return real(src, dst, *args, **kwargs)

        return call

    monkeypatch.setattr(os, "link", spy(os.link))
    monkeypatch.setattr(os, "replace", spy(os.replace))
    path = tmp_path / "rhs_k.py"
    codegen._write(path, "first\n")
    codegen._write(path, "second\n", replace=True)
    assert [(text, dst) for _, text, dst in seen] == [("first\n", path), ("second\n", path)]
    for src, _, _ in seen:
        assert src.parent == tmp_path and re.fullmatch(r"\.rhs_k\.\w+\.tmp", src.name), src


def test_write_writes_utf8_whatever_the_locale(tmp_path):
    """A field whose state names are not ASCII (the module's first comment lists them) is written and read back as
    UTF-8 under a locale whose encoding is ASCII (a job's locale does not decide what a shared cache holds)."""
    before = locale.setlocale(locale.LC_CTYPE)
    try:
        locale.setlocale(locale.LC_CTYPE, "C")
        codegen._write(tmp_path / "rhs_k.py", "# states \u03b2, \u03c6\n")
        assert codegen._read(tmp_path / "rhs_k.py") == "# states \u03b2, \u03c6\n"
    finally:
        locale.setlocale(locale.LC_CTYPE, before)
    assert (tmp_path / "rhs_k.py").read_bytes() == "# states \u03b2, \u03c6\n".encode()


def test_module_name_and_which_functions_are_ours(tmp_path):
    """A generated module is imported as wingrock_rhs_<key>; numba entries are healed for functions of wingrock
    and of generated fields only."""
    assert codegen._module_name(tmp_path / "rhs_0123abcd.py") == "wingrock_rhs_0123abcd"
    ours = ["wingrock", "wingrock.numerics.dop853", "wingrock_rhs_0123abcd"]
    theirs = ["wingrockish", "numba.core", "__main__", "", None]
    assert [codegen._ours(SimpleNamespace(__module__=m)) for m in ours] == [True] * 3
    assert [codegen._ours(SimpleNamespace(__module__=m)) for m in theirs] == [False] * 5
    assert codegen._ours(object()) is False


def test_load_rhs_refuses_a_record_that_does_not_match_its_digest(tmp_path):
    """A recorded source whose digest is not the recorded one, or that is not sealed: DamagedCodeError naming
    the field and the digest's first 12 digits, and nothing written."""
    source = codegen._sealed("def rhs(t, y, p):\n    return y\n")
    wrong = "0123456789abcdef" * 4
    with pytest.raises(DamagedCodeError) as err:
        codegen.load_rhs("k1", source, ("x",), (), tmp_path, expected=wrong)
    assert str(err.value) == "the recorded source of field k1 does not match its digest 0123456789ab..."
    unsealed = "def rhs(t, y, p):\n    return y\n"
    with pytest.raises(DamagedCodeError, match=f"field k2 does not match its digest {codegen.digest(unsealed)[:12]}"):
        codegen.load_rhs("k2", unsealed, ("x",), (), tmp_path)
    assert list(tmp_path.iterdir()) == []


def test_lambdify_rhs_is_the_field_in_plain_numpy():
    """The damped oscillator v' = -x - a v at (x, v) = (0.5, -0.25), a = 0.2: -0.5 + 0.05 = -0.45; a field of
    integer constants gives floats too."""
    start = time.perf_counter()
    field = codegen.lambdify_rhs(["x", "v"], [v, -x - a * v], [a])
    wall = time.perf_counter() - start
    assert (field.states, field.params, field.backend) == (("x", "v"), ("a",), "lambdify")
    assert 0 < field.compile_time <= wall
    out = field(0.0, [0.5, -0.25], [0.2])
    assert out.dtype == np.float64 and out.tolist() == pytest.approx([-0.25, -0.45], rel=1e-15)
    constant = codegen.lambdify_rhs([x, v], [sp.Integer(1), sp.Integer(0)]).func(0.0, np.zeros(2), np.zeros(0))
    assert constant.dtype == np.float64 and constant.tolist() == [1.0, 0.0]  # floats, as a compiled field returns


# --- a damaged numba cache entry -----------------------------------------------------------------------------

#: numba's file name base of a function's entry (module, function, line, Python version), and a neighbour's.
BASE, NEIGHBOUR = "rhs_0123.rhs-7.py312", "rhs_0123.other-9.py312"


class FunctionCache:
    """The attributes of numba's ``FunctionCache`` that :func:`codegen._discard` uses: the folder, the entry's
    file name base and ``disable()`` (counted)."""

    def __init__(self, folder):
        self.cache_path = str(folder)
        self._impl = SimpleNamespace(filename_base=BASE)
        self.disabled = 0

    def disable(self):
        self.disabled += 1


def _entry_files(folder, index=True):
    """An entry of BASE (its index unless not ``index``, two data files) and one of NEIGHBOUR; all their paths."""
    names = [f"{BASE}.nbi"] * index + [f"{BASE}.1.nbc", f"{BASE}.2.nbc", f"{NEIGHBOUR}.nbi", f"{NEIGHBOUR}.1.nbc"]
    for name in names:
        (folder / name).write_bytes(b"I am not a pickle\n")
    return [folder / name for name in names]


def _warnings(caplog):
    return [(r.name, r.levelno, r.getMessage()) for r in caplog.records]


@pytest.mark.parametrize("index", [True, False], ids=["index_and_data", "data_only"])
def test_discard_removes_the_entrys_files_with_one_warning(tmp_path, caplog, index):
    """The index and every data file of the damaged entry go (also when its index is already missing), the
    neighbouring entry stays; one warning names the entry and the error on one line; the cache stays enabled."""
    _entry_files(tmp_path, index)
    cache = FunctionCache(tmp_path)
    with caplog.at_level(logging.WARNING, logger="wingrock.numerics.codegen"):
        codegen._discard(cache, EOFError("Ran out\n    of input"))
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"{NEIGHBOUR}.1.nbc", f"{NEIGHBOUR}.nbi"]
    assert cache.disabled == 0
    entry = tmp_path / BASE
    assert _warnings(caplog) == [
        (
            "wingrock.numerics.codegen",
            logging.WARNING,
            f"numba cache entry {entry} (.nbi, .nbc) is damaged (EOFError: Ran out of input): removed, compiling again",
        )
    ]


def test_discard_compiles_without_the_cache_when_the_files_cannot_go(tmp_path, caplog):
    """An index that cannot be removed (a folder in its place): the function's cache is disabled, once, and the
    warning gives the system's reason."""
    (tmp_path / f"{BASE}.nbi").mkdir()
    (tmp_path / f"{BASE}.1.nbc").write_bytes(b"")
    with pytest.raises(OSError) as probe:  # the reason the system gives for removing a folder as a file
        os.unlink(tmp_path / f"{BASE}.nbi")
    assert probe.value.errno in (errno.EISDIR, errno.EPERM)
    cache = FunctionCache(tmp_path)
    with caplog.at_level(logging.WARNING, logger="wingrock.numerics.codegen"):
        codegen._discard(cache, ValueError("invalid literal for int() with base 10: b'I am'"))
    assert cache.disabled == 1
    assert [m for _, _, m in _warnings(caplog)] == [
        f"numba cache entry {tmp_path / BASE} (.nbi, .nbc) is damaged (ValueError: invalid literal for int() with "
        f"base 10: b'I am'): not removed ({probe.value.strerror}), compiling without the cache"
    ]


@pytest.mark.parametrize("length", [159, 160, 161, 400])
def test_discard_keeps_at_most_160_characters_of_the_error(tmp_path, caplog, length):
    """A reason ("ValueError: ...") of up to 160 characters is kept whole; a longer one is cut to its first 157
    and "...", 160 in all."""
    reason = "ValueError: " + "".join(chr(ord("a") + i % 26) for i in range(length - len("ValueError: ")))
    assert len(reason) == length
    with caplog.at_level(logging.WARNING, logger="wingrock.numerics.codegen"):
        codegen._discard(FunctionCache(tmp_path), ValueError(reason.removeprefix("ValueError: ")))
    shown = reason if length <= 160 else reason[:157] + "..."
    assert [m for _, _, m in _warnings(caplog)] == [
        f"numba cache entry {tmp_path / BASE} (.nbi, .nbc) is damaged ({shown}): removed, compiling again"
    ]


# --- the generated module and the compiled field -------------------------------------------------------------


def test_the_generated_module_is_the_field_line_by_line():
    """A shared subexpression hoisted once, 1/3 as its double, an integer beyond 2**53 as the nearest double
    (2**53 + 1 -> 9007199254740992.0), the states and parameters unpacked by position, the whole under its seal;
    ``cache`` is numba's ``cache=`` flag."""
    exprs = [sp.sin(x) * v + sp.Rational(1, 3), sp.sin(x) * a - sp.Integer(2**53 + 1) * x**2]
    body = (
        "# generated by wingrock.numerics.codegen.compile_rhs; states x, v; params a\n"
        "import math\n"
        "import numba\n"
        "import numpy as np\n"
        "\n"
        "\n"
        "@numba.njit('float64[:](float64, float64[:], float64[:])', cache=True)\n"
        "def rhs(t, y, p):\n"
        "    _y0 = y[0]\n"
        "    _y1 = y[1]\n"
        "    _p0 = p[0]\n"
        "    _c0 = math.sin(_y0)\n"
        "    out = np.empty(2)\n"
        "    out[0] = _c0*_y1 + 0.3333333333333333\n"
        "    out[1] = _c0*_p0 - 9007199254740992.0*_y0**2\n"
        "    return out\n"
    )
    seal = "# sha256 of the lines below: " + hashlib.sha256(body.encode()).hexdigest() + "\n"
    assert codegen._rhs_source((x, v), exprs, (a,), cache=True) == seal + body
    w = sp.Symbol("w")
    # a*(x + v) factored out of both expressions (sympy's "basic" optimizations), 2/3 of a product as its double
    exprs = [sp.exp(a * x + a * v), a * x * v + a * v**2, sp.Rational(2, 3) * x * w]
    lines = codegen._rhs_source((x, v, w), exprs, (a,), cache=False).splitlines()
    assert lines[1] == "# generated by wingrock.numerics.codegen.compile_rhs; states x, v, w; params a"
    assert lines[7] == "@numba.njit('float64[:](float64, float64[:], float64[:])', cache=False)"
    assert lines[9:] == [
        "    _y0 = y[0]",
        "    _y1 = y[1]",
        "    _y2 = y[2]",
        "    _p0 = p[0]",
        "    _c0 = _p0*(_y0 + _y1)",
        "    out = np.empty(3)",
        "    out[0] = math.exp(_c0)",
        "    out[1] = _c0*_y1",
        "    out[2] = 0.6666666666666666*_y0*_y2",
        "    return out",
    ]
    two = codegen._rhs_source((x,), [-b * a * x], (a, b), cache=False).splitlines()
    assert two[1] == "# generated by wingrock.numerics.codegen.compile_rhs; states x; params a, b"
    assert two[-5:-3] == ["    _p0 = p[0]", "    _p1 = p[1]"]


#: A damped linear oscillator with its stiffness as parameter: at (x, v) = (0.5, -0.25), a = 2 its derivative
#: is (-0.25, -1 + 0.025) = (-0.25, -0.975).
FIELD = ([x, v], [v, -a * x - 0.1 * v], [a])
STATE, P, DERIVATIVE = [0.5, -0.25], [2.0], [-0.25, -0.975]


@pytest.fixture(scope="module")
def cached(tmp_path_factory):
    """FIELD compiled into a fresh cache folder (one numba compile): (field, folder, wall time of the call)."""
    folder = tmp_path_factory.mktemp("rhs_cache")
    # A module of this key that the process imported before (another test module, an earlier pass of a mutation
    # run) would be reused, and numba would write nothing into the new folder.
    sys.modules.pop(f"wingrock_rhs_{codegen.cache_key(*FIELD)}", None)
    start = time.perf_counter()
    field = codegen.compile_rhs(*FIELD, cache_dir=folder)
    return field, folder, time.perf_counter() - start


def test_compile_rhs_into_a_cache_folder_keeps_the_module_and_numbas_machine_code(cached):
    field, folder, wall = cached
    assert field.key == codegen.cache_key(*FIELD) and field.backend == "numba"
    assert re.fullmatch("[0-9a-f]{20}", field.key)
    assert (field.states, field.params) == (("x", "v"), ("a",))
    assert (folder / f"rhs_{field.key}.py").read_text(encoding="utf-8") == field.source
    assert "cache=True)" in field.source and codegen._intact(field.source)
    assert len(list((folder / "__pycache__").glob(f"rhs_{field.key}.rhs-*.nbi"))) == 1
    assert 0 < field.compile_time <= wall
    assert field(0.0, STATE, P).tolist() == pytest.approx(DERIVATIVE, rel=1e-15)


def test_compile_time_counts_the_code_generation(cached, tmp_path, monkeypatch):
    """A cache miss generates the module, then loads it: compile_time spans both (here a generation made to take
    0.2 s, and a load that reuses the module this process imported already)."""
    generate = codegen._rhs_source

    def slow(*args, **kwargs):
        time.sleep(0.2)
        return generate(*args, **kwargs)

    monkeypatch.setattr(codegen, "_rhs_source", slow)
    field = codegen.compile_rhs(*FIELD, cache_dir=tmp_path)
    assert field.func is cached[0].func and field.compile_time >= 0.2


def test_load_rhs_writes_the_entry_into_a_folder_it_creates(cached, tmp_path):
    """A job on a node whose cache folder (and its parent) does not exist yet: the folders are made, the entry
    written from the recorded source; in a process that imported the field already, its module is reused."""
    field, _, _ = cached
    target = tmp_path / "node" / "rhs"
    start = time.perf_counter()
    job = codegen.load_rhs(field.key, field.source, ["x", "v"], ["a"], target, expected=field.digest)
    wall = time.perf_counter() - start
    assert (target / f"rhs_{field.key}.py").read_text(encoding="utf-8") == field.source
    assert (job.states, job.params, job.backend, job.key, job.source) == (
        ("x", "v"),
        ("a",),
        "numba",
        field.key,
        field.source,
    )
    assert job.func is field.func and 0 < job.compile_time <= wall


def test_a_process_that_imported_an_altered_entry_gets_the_recorded_field(tmp_path, caplog):
    """An entry altered and correctly sealed (as a second user of a shared folder could) passes compile_rhs's
    seal check and is imported; a later load_rhs with the build's recorded source and digest rewrites it, warns
    once, and gives the recorded field, not the module already imported. The field: v' = -x - 0.3 v, at
    (0.5, -0.25) -0.5 + 0.075 = -0.425; the altered one adds 1000."""
    field = ([x, v], [v, -x - 0.3 * v])
    key = codegen.cache_key(*field, [])
    source = codegen._rhs_source((x, v), field[1], (), cache=True)
    path = tmp_path / f"rhs_{key}.py"
    path.write_text(codegen._sealed(source.partition("\n")[2].replace("out[1] =", "out[1] = 1000.0 +")))
    sys.modules.pop(codegen._module_name(path), None)
    altered = codegen.compile_rhs(*field, cache_dir=tmp_path)
    assert altered(0.0, STATE)[1] == pytest.approx(999.575, rel=1e-15)
    with caplog.at_level(logging.WARNING, logger="wingrock.numerics.codegen"):
        job = codegen.load_rhs(key, source, ("x", "v"), (), tmp_path, expected=codegen.digest(source))
    assert [r.getMessage() for r in caplog.records] == [
        f"cache entry {path} is damaged or altered (its digest is not the recorded one): rewritten"
    ]
    assert path.read_text(encoding="utf-8") == source
    assert job(0.0, STATE)[1] == pytest.approx(-0.425, rel=1e-15)


def test_compile_rhs_in_memory():
    """Without a cache folder: no key, numba's cache off (the module has no file; a traceback names its origin),
    the same numbers."""
    start = time.perf_counter()
    field = codegen.compile_rhs(*FIELD)
    wall = time.perf_counter() - start
    assert (field.key, field.backend, field.states, field.params) == ("", "numba", ("x", "v"), ("a",))
    assert "cache=False)" in field.source and codegen._intact(field.source)
    assert field.func.py_func.__code__.co_filename == "<wingrock.numerics.codegen.compile_rhs>"  # in tracebacks
    assert 0 < field.compile_time <= wall
    assert field(0.0, STATE, P).tolist() == pytest.approx(DERIVATIVE, rel=1e-15)
