"""Tests of wingrock.rhs: generated right-hand sides against sympy, and the on-disk cache."""
import os
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from wingrock.rhs import compile_rhs, lambdify_rhs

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


def test_disk_cache_across_processes(tmp_path):
    # a fresh interpreter must load numba's cached machine code, not recompile or fail
    # (nor recompile the integrator, compiled and cached once for every rhs)
    code = ("import sys, sympy as sp; from wingrock.rhs import compile_rhs\n"
            "from wingrock.simulate import simulate; from wingrock.dop853 import integrate as integ\n"
            "x, v = sp.symbols('x v')\n"
            f"r = compile_rhs([x, v], [v, sp.sin(x) - x**3], cache_dir={str(tmp_path)!r})\n"
            "s = simulate(r, [1.0, 0.0], 1.0)\n"
            "print(sum(r.func.stats.cache_hits.values()), r(0, [1.0, 2.0])[1],\n"
            "      sum(integ.stats.cache_hits.values()), sum(integ.stats.cache_misses.values()))")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    out = [subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                          text=True, check=True).stdout.split() for _ in range(2)]
    assert [o[0] for o in out] == ["0", "1"]
    assert float(out[1][1]) == pytest.approx(np.sin(1.0) - 1.0, rel=1e-15)
    assert [o[2:] for o in out] == [["1", "0"], ["1", "0"]]
