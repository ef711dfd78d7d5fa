"""Tests of wingrock.simulate on systems with known answers."""
import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from wingrock.simulate import (
    amplitude_trend, benchmark, compile_rhs, dominant_frequency, envelope, lambdify_rhs,
    limit_cycle, rise_time, simulate, steady_amplitude, steady_mean,
)

EPS = 0.1          # van der Pol parameter
A0 = 0.1           # van der Pol initial amplitude
x, v = sp.symbols("x v")


def _load_bench():
    path = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_rhs.py"
    spec = importlib.util.spec_from_file_location("bench_rhs", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# --- fixtures (numba compiles shared across tests) --------------------------------------

@pytest.fixture(scope="module")
def vdp():
    """x'' - eps (1 - x^2) x' + x = 0 from x = A0, x' = 0, 300 s."""
    rhs = compile_rhs([x, v], [v, EPS * (1 - x**2) * v - x])
    return simulate(rhs, [A0, 0.0], 300.0)


@pytest.fixture(scope="module")
def oscillator():
    """x'' + 2 zeta omega x' + omega^2 x = 0 with zeta, omega as runtime parameters."""
    zeta, omega = sp.symbols("zeta omega")
    return compile_rhs([x, v], [v, -2 * zeta * omega * v - omega**2 * x], params=[zeta, omega])


@pytest.fixture(scope="module")
def mixed_field():
    """The benchmark's 6-state cubic field plus trig terms and two symbolic parameters."""
    states, exprs, _ = _load_bench().cubic_test_field(n_terms=150, seed=3)
    a, b = sp.symbols("a b")
    q1, q2, q3 = states[:3]
    exprs = list(exprs)
    exprs[3] += a * sp.sin(q1) * sp.cos(q2) - b * sp.tan(q3) ** 2 + sp.Rational(1, 3) * q1 * q2
    exprs[5] += b * sp.cos(q1 + a * q3)
    return states, exprs, (a, b)


# --- compiled right-hand side -----------------------------------------------------------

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
    code = ("import sys, sympy as sp; from wingrock.simulate import compile_rhs, simulate\n"
            "from wingrock.simulate import _dop853_integrate as integ\n"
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


# --- integration ------------------------------------------------------------------------

@pytest.mark.parametrize("system", ["van_der_pol", "cubic_field", "oscillator"])
def test_numba_dop853_reproduces_solve_ivp(system, oscillator):
    # The numba integrator is a port of scipy's DOP853 (same tableau, error norm, step
    # control, initial step, dense output, and BLAS for the stage sums), so it takes the
    # same steps: equal nfev and, here, bitwise equal histories; 1e-12 allows for
    # round-off differences between BLAS builds.
    params = None
    if system == "van_der_pol":
        rhs, x0, t_end = compile_rhs([x, v], [v, EPS * (1 - x**2) * v - x]), [A0, 0.0], 300.0
    elif system == "cubic_field":
        states, exprs, x0 = _load_bench().cubic_test_field(n_terms=150, seed=0)
        rhs, t_end = compile_rhs(states, exprs), 300.0
    else:
        rhs, x0, t_end, params = oscillator, [1.0, 0.0], 300.0, [0.05, 1.3]
    fast = simulate(rhs, x0, t_end, params=params, rtol=1e-10, atol=1e-12)
    ref = simulate(rhs, x0, t_end, params=params, rtol=1e-10, atol=1e-12, integrator="scipy")
    assert fast.integrator == "numba" and ref.integrator == "scipy"
    assert fast.status == ref.status == "ok" and fast.t_stop == ref.t_stop == t_end
    np.testing.assert_array_equal(fast.t, ref.t)
    assert fast.nfev == ref.nfev
    np.testing.assert_allclose(fast.x, ref.x, rtol=0, atol=1e-12)
    assert fast.n_steps > 100 and fast.wall_time < ref.wall_time


def test_integrator_choice():
    plain = lambdify_rhs([x, v], [v, -x])
    assert simulate(plain, [1.0, 0.0], 1.0).integrator == "scipy"
    with pytest.raises(ValueError, match="integrator='numba' needs"):
        simulate(plain, [1.0, 0.0], 1.0, integrator="numba")
    fast = compile_rhs([x, v], [v, -x])
    assert simulate(fast, [1.0, 0.0], 1.0, method="RK45").integrator == "scipy"
    # t0 != 0 and an output grid not reaching t_end exactly
    sim = simulate(fast, [1.0, 0.0], 7.005, t0=2.0, dt=0.1)
    np.testing.assert_allclose(sim.t, 2.0 + 0.1 * np.arange(51), rtol=0, atol=1e-12)
    np.testing.assert_allclose(sim["x"], np.cos(sim.t - 2.0), rtol=0, atol=1e-9)
    assert sim.t_stop == 7.005 and sim.x_stop[0] == pytest.approx(np.cos(5.005), abs=1e-9)


def test_damped_oscillator_exact_and_decaying(oscillator):
    zeta, omega = 0.05, 1.3
    sim = simulate(oscillator, [1.0, 0.0], 200.0, params=[zeta, omega])
    assert sim.status == "ok" and sim.t_stop == pytest.approx(200.0)
    np.testing.assert_allclose(sim.t, 0.01 * np.arange(20001), rtol=0, atol=1e-12)
    wd = omega * np.sqrt(1 - zeta**2)
    t = sim.t
    exact = np.exp(-zeta * omega * t) * (np.cos(wd * t) + zeta * omega / wd * np.sin(wd * t))
    np.testing.assert_allclose(sim["x"], exact, rtol=0, atol=1e-8)
    trend = amplitude_trend(t, sim["x"])
    assert trend.kind == "decaying" and not limit_cycle(t, sim["x"])
    # windowed extremes sit on peaks, so the 40 s ratio is quantised to one period
    assert trend.growth_rate == pytest.approx(-zeta * omega, rel=2 * np.pi / wd / 40)


def test_growing_oscillator_is_growing(oscillator):
    zeta, omega = -0.01, 1.0
    sim = simulate(oscillator, [1.0, 0.0], 200.0, params={"zeta": zeta, "omega": omega})
    trend = amplitude_trend(sim.t, sim["x"])
    assert trend.kind == "growing" and not limit_cycle(sim.t, sim["x"])
    assert trend.growth_rate == pytest.approx(-zeta * omega, rel=2 * np.pi / 40)


def test_validity_stop_records_crossing_time():
    # x' = x leaves |x| < 10 at t = ln 10
    rhs = compile_rhs([x], [x])
    sim = simulate(rhs, [1.0], 10.0, validity={"x": 10.0})
    assert sim.status == "left_validity" and "x" in sim.message
    assert sim.t_stop == pytest.approx(np.log(10), abs=1e-8)
    assert sim.x_stop[0] == pytest.approx(10.0, rel=1e-8)
    assert sim.t[-1] <= sim.t_stop < sim.t[-1] + 0.01
    # same with a one-sided bound and with a validity function
    one_sided = simulate(rhs, [1.0], 10.0, validity={"x": (None, 10.0)})
    func = simulate(rhs, [1.0], 10.0, validity=lambda t, y: 10.0 - abs(y[0]))
    assert one_sided.t_stop == pytest.approx(np.log(10), abs=1e-8)
    assert func.t_stop == pytest.approx(np.log(10), abs=1e-8)
    assert sim.integrator == one_sided.integrator == "numba" and func.integrator == "scipy"
    scipy_stop = simulate(rhs, [1.0], 10.0, validity={"x": 10.0}, integrator="scipy")
    assert scipy_stop.t_stop == pytest.approx(sim.t_stop, abs=1e-12)
    np.testing.assert_array_equal(scipy_stop.t, sim.t)
    # x' = -x falls through the lower bound 0.1 at ln 10
    decay = simulate(compile_rhs([x], [-x]), [1.0], 10.0, validity={"x": (0.1, None)})
    assert decay.status == "left_validity"
    assert decay.t_stop == pytest.approx(np.log(10), abs=1e-8)


def test_blowup_reports_integrator_failure():
    # x' = x^2, x(0) = 1 blows up at t = 1: must end with a status, not a hang or exception
    sim = simulate(compile_rhs([x], [x**2]), [1.0], 10.0)
    assert sim.status == "integrator_failed" and "t = " in sim.message
    assert sim.integrator == "numba"
    assert sim.t_stop == pytest.approx(1.0, abs=1e-6)     # the last step reached, x ~ 1/(1 - t)
    assert sim.t[-1] <= sim.t_stop and np.all(np.isfinite(sim.x))
    old = simulate(compile_rhs([x], [x**2]), [1.0], 10.0, integrator="scipy")
    assert old.status == "integrator_failed" and 0.99 <= old.t_stop <= 1.0
    # the step limit
    capped = simulate(compile_rhs([x], [-x]), [1.0], 100.0, max_steps=5)
    assert capped.status == "integrator_failed" and "maximum number of steps" in capped.message
    assert capped.n_steps == 5 and 0 < capped.t_stop < 100
    # NaN derivative at x0 (scipy alone would loop forever on the NaN first step)
    nan = simulate(compile_rhs([x], [sp.sqrt(x)]), [-1.0], 10.0)
    assert nan.status == "integrator_failed" and nan.t_stop == 0.0


def test_start_outside_validity():
    sim = simulate(compile_rhs([x], [x]), [20.0], 10.0, validity={"x": 10.0})
    assert sim.status == "left_validity" and sim.t_stop == 0.0 and sim.t.size == 1


def test_benchmark_reports_consistent_runs():
    states, exprs, x0 = _load_bench().cubic_test_field(n_terms=40, seed=1)
    out = benchmark(states, exprs, x0, 20.0)
    assert set(out["wall_s"]) == {"compiled", "lambdify", "numba_rhs_scipy"}
    assert all(s == "ok" for s in out["status"].values())
    # the same algorithm and tolerance with two evaluations of the same field
    assert out["max_abs_diff"] < 1e-8
    assert out["nfev"]["compiled"] == out["nfev"]["numba_rhs_scipy"]
    assert out["speedup"] == pytest.approx(out["wall_s"]["lambdify"] / out["wall_s"]["compiled"])


# --- measurements -----------------------------------------------------------------------

def test_van_der_pol_limit_cycle(vdp):
    t, y = vdp.t, vdp["x"]
    assert vdp.status == "ok"
    assert limit_cycle(t, y)
    # limit-cycle amplitude 2 + O(eps^2)
    assert steady_amplitude(t, y) == pytest.approx(2.0, abs=1e-2)
    assert steady_mean(t, y) == pytest.approx(0.0, abs=1e-6)           # odd symmetry
    # Lindstedt: omega = 1 - eps^2/16 + 17 eps^4/3072 + O(eps^6)
    w = dominant_frequency(t, y)
    eps4 = 17 * EPS**4 / 3072
    assert w == pytest.approx(1 - EPS**2 / 16, abs=2 * eps4)
    assert w == pytest.approx(1 - EPS**2 / 16 + 17 * EPS**4 / 3072, abs=1e-7)
    # averaging: A(t) = 2 / sqrt(1 + (4/A0^2 - 1) exp(-eps t)); vdP has no O(eps^2) term in
    # the averaged amplitude equation, so the 95 % time is good to O(eps^2) relative (~0.8 s)
    t95 = np.log((4 / A0**2 - 1) / (1 / 0.95**2 - 1)) / EPS
    assert rise_time(t, y) == pytest.approx(t95, abs=EPS**2 * t95)


def test_frequency_of_pure_sinusoid():
    t = np.arange(0.0, 100.0, 0.01)
    w = 2.345
    y = 0.7 * np.sin(w * t + 0.3) + 0.2
    assert dominant_frequency(t, y) == pytest.approx(w, rel=1e-6)
    assert dominant_frequency(t, y, window=None) == pytest.approx(w, rel=1e-6)


def test_envelope_and_mean_of_offset_periodic_signal():
    t = np.arange(0.0, 100.0, 0.01)
    w = 2.345
    y = 0.3 + np.cos(w * t) + 0.4 * np.cos(2 * w * t + 1.0)
    # whole-cycle average removes the partial-cycle bias a plain window mean has (~2e-3 here)
    assert steady_mean(t, y) == pytest.approx(0.3, abs=1e-6)
    tp, vp = envelope(t, 0.7 * np.sin(w * t + 0.3))
    np.testing.assert_allclose(vp, 0.7, rtol=1e-7)                    # parabola-refined
    np.testing.assert_allclose(np.diff(tp), 2 * np.pi / w, rtol=1e-5)
    _, vmin = envelope(t, 0.7 * np.sin(w * t), kind="min")
    np.testing.assert_allclose(vmin, -0.7, rtol=1e-7)


def test_rise_time_on_known_envelope():
    # y = A(t) sin t with the logistic amplitude of the averaged van der Pol equation
    t = np.arange(0.0, 300.0, 0.01)
    amp = 2 / np.sqrt(1 + (4 / A0**2 - 1) * np.exp(-EPS * t))
    t95 = np.log((4 / A0**2 - 1) / (1 / 0.95**2 - 1)) / EPS
    # residual bias: the peak of A sin t shifts by A'/A, changing the peak value by
    # O((A'/A)^2) ~ 1e-5 relative, i.e. ~3e-3 s at the 95 % point
    assert rise_time(t, amp * np.sin(t)) == pytest.approx(t95, abs=1e-2)
    assert limit_cycle(t, amp * np.sin(t))
