"""wingrock: Go & Ramnath's three-degree-of-freedom wing-rock theory, rebuilt from the appendix data.

The package is grouped by the pipeline's stages, from the bottom up (a module imports only its own stage and
those below it; tests/test_layout.py checks it):

* :mod:`wingrock.errors` and :mod:`wingrock.files` -- the one input-error class, the one reader and writer of
  JSON, CSV and Markdown tables;
* :mod:`wingrock.inputs` -- the aircraft data file, the workflow configuration and their checks, the angles,
  the compile cache folder;
* :mod:`wingrock.reduction` -- the Hopf normal form of any polynomial system to any odd order (the engine) and
  the names of the theory's orders;
* :mod:`wingrock.model` -- the equations of motion (sympy), their Taylor series, the linearisation, the regime,
  and the parametric model that evaluates every variant of an aircraft without sympy;
* :mod:`wingrock.paper` -- the paper's theory: multiple time scales, the analytic solution, the centre
  manifold and the predictions for one aircraft;
* :mod:`wingrock.theory` -- the higher-order wing-rock theory: the full model reduced to orders 3 to 15;
* :mod:`wingrock.numerics` -- code generation, the DOP853 integrator, simulations, signals, continuation;
* :mod:`wingrock.studies` -- sensitivities, stability maps, uncertainty and the ensemble of readings;
* :mod:`wingrock.outputs` -- the figures, the figure notebooks and the reports;
* :mod:`wingrock.jsbsim` -- a real aircraft from JSBSim, judged by JSBSim;
* :mod:`wingrock.pipeline` -- the Snakemake glue.

The names below are the entry points a dynamicist uses on an aircraft of their own. They are imported on
first use, so ``import wingrock`` costs nothing and a pipeline step pays only for the modules it uses.
"""

import importlib

#: Public name -> the module that defines it.
_API = {
    "InputError": "wingrock.errors",
    "Aircraft": "wingrock.inputs.aircraft",
    "parse": "wingrock.inputs.aircraft",
    "candidates": "wingrock.inputs.aircraft",
    "derive_cubic": "wingrock.model.eom",
    "full_model": "wingrock.model.eom",
    "ParametricModel": "wingrock.model.parametric",
    "Predictor": "wingrock.paper.predict",
    "PolynomialField": "wingrock.reduction.normal_form",
    "hopf_normal_form": "wingrock.reduction.normal_form",
    "ReductionError": "wingrock.reduction.normal_form",
    "AircraftNormalForm": "wingrock.theory.higher_order",
}

__all__ = sorted(_API)


def __getattr__(name: str):
    if name in _API:
        value = getattr(importlib.import_module(_API[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'wingrock' has no attribute {name!r}")


def __dir__():
    return sorted({*globals(), *__all__})
