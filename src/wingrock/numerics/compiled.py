"""The two models of a reading as a simulation takes them: compiled right-hand sides (:class:`Models`),
their initial states (:func:`initial_attitude`, :func:`initial_states`) and the output grid that every
history shares (:func:`output_grid`).

Kept apart from :mod:`wingrock.numerics.responses` and :mod:`wingrock.numerics.simulate` so that the rules which only generate
the fields or place an initial state (generate_code, analyse_theory) import neither the integrator nor
scipy's signal tools, which are slow to import.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wingrock.inputs.aircraft import Aircraft
from wingrock.numerics import codegen

__all__ = ["DEFAULT_ATTITUDE", "initial_attitude", "initial_states", "Models", "output_grid"]

#: Initial attitude (rad) for an aircraft whose data file states none: a small disturbance of every angle.
DEFAULT_ATTITUDE = {"beta": 0.05, "phi": 0.1, "theta": 0.03}


def initial_attitude(setting, stated: dict) -> dict:
    """The initial attitude of config ``simulation.initial_attitude``: a mapping, or ``stated`` (the data
    file's stated initial attitude, else :data:`DEFAULT_ATTITUDE`)."""
    if setting != "stated":
        return dict(setting)
    if all(f"initial_{k}" in stated for k in DEFAULT_ATTITUDE):
        return {k: stated[f"initial_{k}"] for k in DEFAULT_ATTITUDE}
    return dict(DEFAULT_ATTITUDE)


def initial_states(gV: float, alpha0_deg: float, attitude: dict) -> tuple[list[float], list[float]]:
    """(y0 of the full model, x0 of the cubic model) for the attitude and zero body rates; ``gV`` is g/V."""
    b, f, th = attitude["beta"], attitude["phi"], attitude["theta"]
    betadot = gV * f * math.cos(math.radians(alpha0_deg))
    return [b, f, th, 0.0, 0.0, 0.0], [b, f, th, betadot, 0.0, 0.0]


@dataclass(frozen=True)
class Models:
    """Compiled right-hand sides of both models, with alpha0 (rad) as a run-time parameter, and g/V.

    :meth:`derive` generates them from the symbolic models (sympy); :meth:`to_dict` and :meth:`from_dict`
    carry them to the simulation jobs, which then load them from the compile cache without sympy.
    """

    full: codegen.RHS
    cubic: codegen.RHS
    gV: float

    @classmethod
    def derive(cls, ac: Aircraft, cubic, cache_dir=None) -> Models:
        """Both fields of ``ac`` and its :class:`wingrock.model.eom.CubicModel` ``cubic`` through
        :func:`wingrock.numerics.codegen.compile_rhs`; ``cache_dir`` defaults to :func:`wingrock.inputs.cache.default_cache_dir`."""
        from wingrock.model import eom  # sympy: only the generator needs it, never a simulation job

        cache_dir = cache_dir or codegen.default_cache_dir()
        return cls(
            codegen.compile_rhs(eom.Y, eom.as_floats(eom.full_model(ac)), (eom.a0,), cache_dir=cache_dir),
            codegen.compile_rhs(eom.X, eom.as_floats(cubic.first_order()), (eom.a0,), cache_dir=cache_dir),
            float(eom.Constants.of(ac).gV),
        )

    def to_dict(self) -> dict:
        """JSON-ready: each field's cache key, states, parameters, source and the source's digest (a job
        imports a cache entry only if its bytes match it); g/V as its exact repr (the JSON writer rounds
        numbers to 12 digits)."""
        fields = {
            name: {
                "key": f.key,
                "states": list(f.states),
                "params": list(f.params),
                "source": f.source,
                "digest": f.digest,
            }
            for name, f in (("full", self.full), ("cubic", self.cubic))
        }
        return {**fields, "gV": repr(self.gV)}

    @classmethod
    def from_dict(cls, data: dict, cache_dir=None) -> Models:
        """Inverse of :meth:`to_dict` (:func:`wingrock.numerics.codegen.load_rhs`, no sympy)."""
        cache_dir = cache_dir or codegen.default_cache_dir()
        full, cubic = (
            codegen.load_rhs(
                data[n]["key"],
                data[n]["source"],
                data[n]["states"],
                data[n]["params"],
                cache_dir,
                expected=data[n]["digest"],
            )
            for n in ("full", "cubic")
        )
        return cls(full, cubic, float(data["gV"]))


def output_grid(t_end, dt, t0=0.0) -> np.ndarray:
    """The uniform output grid t0 + k dt, k = 0, 1, ..., never past t_end."""
    n = int(np.floor((t_end - t0) / dt + 1e-9)) + 1
    return np.minimum(t0 + dt * np.arange(n), t_end)  # guard round-off past t_end
