"""MTS predictions for the appendix aircraft against independent numerical methods."""

import json
import math
import subprocess
import sys

import pytest
import sympy as sp

from wingrock.model import eom
from wingrock.numerics import compiled
from wingrock.paper import mts
from wingrock.paper.parameters import NAMESPACE, Parameters


@pytest.fixture(scope="module", params=["R1", "R2"])
def predictor(request, appendix):
    """predict.Predictor(ac, eom.derive_cubic(ac)) of the reading (shared: conftest.appendix)."""
    return appendix(request.param).predictor


def test_mu_is_twice_the_dutch_roll_real_part(predictor):
    """mu = eta1 - kappa1 eta2/omega1^2 is the O(eps) approximation of 2 Re(lambda_DR)."""
    for a in (25.0, 29.1, 29.4, 31.0, 35.0):
        mu, two_re = predictor.parameters(a)["mu"], 2 * predictor.linear.dutch_roll(a).real
        # the neglected O(eps^2) terms are of the size of (damping/omega1)^2 times the damping
        assert abs(mu - two_re) < 0.01 + 0.05 * abs(two_re), (a, mu, two_re)
    assert abs(predictor.onset_mu() - predictor.linear.onset(20, 40)) < 0.02


def test_p1_agrees_with_the_first_lyapunov_coefficient(predictor):
    hopf = predictor.linear.onset(20, 40)
    p1, p1_l = predictor.parameters(hopf)["p1"], predictor.p1_lyapunov(hopf)
    assert p1 < 0 and p1_l < 0  # supercritical: a stable limit cycle is born
    assert abs(p1 - p1_l) < 0.06 * abs(p1_l), (p1, p1_l)


def test_symbolic_formulas_equal_the_engine_on_the_numeric_model(predictor):
    """Two paths: formulas in paper names evaluated numerically, and the engine run on numbers."""
    a = 31.0
    rhs = [e.subs(eom.a0, math.radians(a)) for e in predictor.cubic.rhs()]
    amp = mts.multiple_time_scales(rhs, eom.X)
    par = predictor.parameters(a)
    for name in (
        "mu",
        "p1",
        "p2",
        "p3",
        "p4",
        "p5",
        "q1",
        "q2",
        "q3",
        "q5",
        "m0",
        "m1",
        "m2",
        "omega2",
        "u1",
        "vartheta",
        "c2",
    ):
        value = float(sp.N(amp.explicit(getattr(amp, name))))
        assert value == pytest.approx(par[name], rel=1e-9, abs=1e-12), name


def test_steady_state_is_eq49(predictor):
    par = predictor.parameters(31.0)
    s = predictor.steady(31.0)
    assert s.limit_cycle
    assert s.beta_amp == pytest.approx(math.sqrt(-par["mu"] / (2 * par["p1"])), rel=1e-14)
    assert s.phi_amp == pytest.approx(abs(par["kappa1"]) / par["omega1"] ** 2 * s.beta_amp, rel=1e-14)
    assert not predictor.steady(29.1).limit_cycle  # mu < 0 below the onset


def test_generated_sources_evaluate_bit_for_bit(predictor):
    """What rule generate_code stores (predict.sources, through JSON) evaluates without sympy to exactly the
    predictor's numbers, and the coefficients to exactly eom.named_functions' (sympy's own lambdify)."""
    loaded = Parameters(json.loads(json.dumps(predictor.sources)))
    named = eom.named_functions(predictor.cubic)
    for a in (20.0, 25.0, 29.1, 29.4, 31.0, 35.0, 40.0):
        assert loaded.parameters_or_none(a) == predictor.parameters_or_none(a) is not None, a
        c = loaded.coefficients(a)
        assert c.keys() == named.keys()
        assert all(c[n] == f(math.radians(a)) for n, f in named.items()), a


def test_namespace_is_lambdifys():
    """The sources run with the globals lambdify gives its math-module functions (other than its symbols)."""
    x = sp.Symbol("x")
    generated = sp.lambdify(x, sp.sqrt(x) + sp.E + sp.log(x) + sp.Abs(x), "math").__globals__
    theirs = {k: v for k, v in generated.items() if not k.startswith("__") and not isinstance(v, sp.Basic)}
    assert theirs.keys() == NAMESPACE.keys()
    assert all(NAMESPACE[k] is v for k, v in theirs.items())


@pytest.mark.build
def test_a_simulation_job_gets_the_same_models_and_parameters_without_sympy(appendix, tmp_path):
    """generate_code's code.json (keys as written by the rule) read back in a fresh interpreter that imports only
    what simulate_case imports: no sympy, and the same derivatives and parameters bit for bit. One reading: the
    way back does not depend on the terms, and each fresh interpreter is costly."""
    predictor = appendix("R1").predictor
    fields = compiled.Models.derive(predictor.aircraft, predictor.cubic)
    code = {"models": fields.to_dict(), "parameters": predictor.sources}
    assert code["models"].keys() == {"full", "cubic", "gV"}
    assert all(code["models"][n].keys() == {"key", "states", "params", "source", "digest"} for n in ("full", "cubic"))
    path = tmp_path / "code.json"
    path.write_text(json.dumps(code))
    y, x, p = [0.05, 0.1, 0.03, 0.2, -0.1, 0.05], [0.05, 0.1, 0.03, 0.01, 0.02, 0.03], [math.radians(31.0)]
    job = (
        "import json, sys\n"
        "from wingrock import pipeline\n"
        "from wingrock.inputs import aircraft\n"
        "from wingrock.numerics import compiled, responses, simulate\n"
        "from wingrock import files\n"
        "from wingrock.paper import parameters\n"
        f"code = json.loads(open({str(path)!r}).read())\n"
        "m = compiled.Models.from_dict(code['models'])\n"
        f"print(json.dumps({{'full': m.full(0.0, {y}, {p}).tolist(), 'cubic': m.cubic(0.0, {x}, {p}).tolist(),\n"
        "                  'gV': m.gV, 'par': parameters.Parameters(code['parameters']).parameters(31.0),\n"
        "                  'sympy': 'sympy' in sys.modules}))\n"
    )
    out = json.loads(subprocess.run([sys.executable, "-c", job], capture_output=True, text=True, check=True).stdout)
    assert not out["sympy"]
    assert out["full"] == fields.full(0.0, y, p).tolist() and out["cubic"] == fields.cubic(0.0, x, p).tolist()
    assert out["gV"] == float(eom.Constants.of(predictor.aircraft).gV)
    assert out["par"] == predictor.parameters(31.0)
