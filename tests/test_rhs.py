"""Tests of wingrock.rhs: generated right-hand sides against sympy, and the on-disk cache."""
import hashlib
import os
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from wingrock import rhs
from wingrock.rhs import compile_rhs, lambdify_rhs
from wingrock.simulate import simulate

x, v = sp.symbols("x v")


@pytest.fixture(scope="module")
def mixed_field(bench_rhs):
    """The benchmark's 6-state cubic field plus trig terms and two symbolic parameters."""
    states, exprs, _ = bench_rhs.cubic_test_field(n_terms=150, seed=3)
    a, b = sp.symbols("a b")
    q1, q2, q3 = states[:3]
    exprs = list(exprs)
    exprs[3] += a * sp.sin(q1) * sp.cos(q2) - b * sp.tan(q3) ** 2 + sp.Rational(1, 3) * q1 * q2
    exprs[5] += b * sp.cos(q1 + a * q3)
    return states, exprs, (a, b)


def test_compiled_equals_lambdify_and_sympy(mixed_field):
    states, exprs, params = mixed_field
    fast = compile_rhs(states, exprs, params)
    plain = lambdify_rhs(states, exprs, params)
    rng = np.random.default_rng(7)
    for _ in range(50):
        y = rng.uniform(-1, 1, len(states))
        p = rng.uniform(-2, 2, len(params))
        f = fast(0.0, y, p)
        np.testing.assert_allclose(f, plain(0.0, y, p), rtol=1e-12, atol=1e-12 * np.abs(f).max())
    # one point against sympy's own arbitrary-precision evaluation
    subs = dict(zip(states + params, list(y) + list(p)))
    exact = np.array([float(e.evalf(30, subs=subs)) for e in exprs])
    np.testing.assert_allclose(fast(0.0, y, p), exact, rtol=1e-12, atol=1e-12 * np.abs(exact).max())
    # parameters by name give the same as by position
    named = fast(0.0, y, {"b": p[1], "a": p[0]})
    np.testing.assert_array_equal(named, fast(0.0, y, p))


def test_huge_rationals_print_as_doubles():
    # exact sympy numbers from the aircraft data: p/q and integers beyond int64 must become
    # double literals, or numba fails with "Int value is too large"
    a0 = sp.Symbol("alpha0")
    big = sp.Integer(241962000000000000000)
    exprs = [v, sp.Rational(2915037195, 11089436) * a0**3 * x - big * x**3 * v**2
             + sp.Rational(1, 3) * sp.sqrt(1 + x**2)]
    rhs = compile_rhs([x, v], exprs, [a0])
    assert "241962000000000000000" not in rhs.source and "11089436" not in rhs.source
    y, p = np.array([0.7, 2e-10]), np.array([0.5])
    exact = float(exprs[1].evalf(30, subs={x: y[0], v: y[1], a0: p[0]}))
    assert rhs(0.0, y, p)[1] == pytest.approx(exact, rel=1e-14)


def test_disk_cache_reused_and_invalidated(tmp_path):
    k = sp.Symbol("k")
    first = compile_rhs([x, v], [v, -x - 0.3 * x**3], cache_dir=tmp_path)
    again = compile_rhs([x, v], [v, -x - 0.3 * x**3], cache_dir=tmp_path)
    assert again.func is first.func                 # same source: module reused in-process
    changed = compile_rhs([x, v], [v, -x - 0.5 * x**3], cache_dir=tmp_path)
    y = np.array([2.0, 1.0])
    assert first(0, y)[1] == pytest.approx(-2 - 0.3 * 8, rel=1e-15)
    assert again(0, y)[1] == pytest.approx(-2 - 0.3 * 8, rel=1e-15)
    assert changed(0, y)[1] == pytest.approx(-2 - 0.5 * 8, rel=1e-15)
    assert len(list(tmp_path.glob("rhs_*.py"))) == 2
    with pytest.raises(ValueError, match="neither states nor params"):
        compile_rhs([x, v], [v, -k * x])


def test_cache_key_tells_apart_adjacent_doubles_and_orders():
    key = rhs.cache_key([x, v], [v, -0.1 * x], [])
    assert key == rhs.cache_key([x, v], [v, -0.1 * x], [])
    assert key != rhs.cache_key([x, v], [v, -np.nextafter(0.1, 1) * x], [])
    assert key != rhs.cache_key([v, x], [-0.1 * x, v], [])


def test_cache_hit_skips_code_generation(tmp_path, monkeypatch):
    first = compile_rhs([x, v], [v, -x - 0.2 * x**3], cache_dir=tmp_path)
    (path,) = tmp_path.glob("rhs_*.py")
    assert path.name == f"rhs_{rhs.cache_key([x, v], [v, -x - 0.2 * x**3], [])}.py"
    monkeypatch.delitem(sys.modules, f"wingrock_rhs_{path.stem[4:]}")   # as in a new process
    monkeypatch.setattr(rhs, "_rhs_source", lambda *a, **k: pytest.fail("code generated on a hit"))
    again = compile_rhs([x, v], [v, -x - 0.2 * x**3], cache_dir=tmp_path)
    assert again.func is not first.func and again.source == first.source
    y = np.array([0.3, -1.1])
    assert again(0, y).tobytes() == first(0, y).tobytes()


def test_writer_keeps_a_module_another_job_wrote_first(tmp_path, monkeypatch):
    # another job writes the module between our existence check and our write: ours is dropped
    # and the file, whose mtime numba's cache index is keyed on, stays untouched
    generate = rhs._rhs_source
    target = tmp_path / f"rhs_{rhs.cache_key([x, v], [v, -x], [])}.py"

    def racing(*args, **kwargs):
        target.write_text(generate(*args, **kwargs))
        os.utime(target, ns=(1, 1))
        return generate(*args, **kwargs)

    monkeypatch.setattr(rhs, "_rhs_source", racing)
    field = compile_rhs([x, v], [v, -x], cache_dir=tmp_path)
    assert target.stat().st_mtime_ns == 1 and field(0, [1.0, 0.0])[1] == -1.0
    assert [p.name for p in tmp_path.iterdir() if p.is_file()] == [target.name]   # no temporary left


_CHILD = """import hashlib, sys, sympy as sp
from wingrock.rhs import compile_rhs
from wingrock.simulate import simulate
from wingrock.dop853 import integrate
x, v = sp.symbols('x v')
r = compile_rhs([x, v], [v, sp.sin(x) - x**3], cache_dir=sys.argv[1])
s = simulate(r, [1.0, 0.0], 5.0)
print(sum(r.func.stats.cache_hits.values()), sum(r.func.stats.cache_misses.values()),
      sum(integrate.stats.cache_hits.values()), sum(integrate.stats.cache_misses.values()),
      hashlib.sha256(s.x.tobytes()).hexdigest())
"""


def _children(cache_dir, n):
    """Run _CHILD in ``n`` fresh interpreters at once; their printed words."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    procs = [subprocess.Popen([sys.executable, "-c", _CHILD, str(cache_dir)], env=env, text=True,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE) for _ in range(n)]
    outs = [p.communicate() for p in procs]
    assert all(p.returncode == 0 for p in procs), [err for _, err in outs]
    return [out.split() for out, _ in outs]


def test_racing_jobs_then_a_fresh_process_share_one_cache_entry(tmp_path):
    """Slow (about 10 s, three fresh interpreters that import numba and compile or load the field and the
    integrator): a cache shared between processes can only be shown with separate processes."""
    # two jobs compiling the same field at once both succeed and leave one module; a later fresh
    # interpreter loads numba's cached machine code: no recompile of the rhs (nor of the
    # integrator, compiled and cached once for every rhs); all three give bit for bit the
    # history of an in-memory compile
    a, b = _children(tmp_path, 2)
    entry = f"rhs_{rhs.cache_key([x, v], [v, sp.sin(x) - x**3], [])}.py"
    assert [p.name for p in tmp_path.iterdir() if p.is_file()] == [entry]
    (again,) = _children(tmp_path, 1)
    assert again[:4] == ["1", "0", "1", "0"]
    memory = simulate(compile_rhs([x, v], [v, sp.sin(x) - x**3]), [1.0, 0.0], 5.0)
    assert a[4] == b[4] == again[4] == hashlib.sha256(memory.x.tobytes()).hexdigest()


def test_default_cache_dir(monkeypatch, tmp_path):
    monkeypatch.setenv(rhs.CACHE_ENV, str(tmp_path / "mine"))
    assert rhs.default_cache_dir() == tmp_path / "mine"
    monkeypatch.delenv(rhs.CACHE_ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert rhs.default_cache_dir() == tmp_path / "wingrock" / "rhs"
