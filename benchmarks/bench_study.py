"""Benchmark one variant of a parameter study: the parametric model against re-deriving through the Python API.

    python benchmarks/bench_study.py [out.json] [--aircraft data/generic_fighter.txt] [--alpha0 31]
        [--variants 200] [--rederived 3] [--seed 0]

A variant is the aircraft with every number of its data file perturbed by 1 % (seeded normal). Side by side in
one process, CPU time (``time.process_time``) per variant:

* ``parametric, onset + p1 + regime``: :func:`wingrock.model.parametric.evaluate` without the fifth order;
* ``parametric, with the fifth-order amplitude``: the same with the limit cycle at ``--alpha0``;
* ``re-derived``: what the API offered before the parametric model, per variant: the data file's numbers
  replaced, Eq. 8 by :func:`wingrock.model.eom.derive_cubic` for the eigenvalue onset
  (:class:`wingrock.model.linear.Linearisation`), the full model's Taylor polynomial to orders 3 and 5
  (:class:`wingrock.theory.higher_order.AircraftNormalForm`) for p1 at the onset and the fifth-order amplitude.

The one-time derivation of the parametric model is timed too. Both routes' numbers are compared (onset, p1,
beta amplitude) on the re-derived variants. Prints a Markdown table and writes JSON to ``out.json`` (default
``results/bench_study.json``).
"""

from __future__ import annotations

import argparse
import copy
import json
import time
from pathlib import Path

import numpy as np

from wingrock.inputs import aircraft
from wingrock.model import eom, linear, parametric
from wingrock.theory import higher_order


def with_numbers(ac: aircraft.Aircraft, numbers: dict[str, float]) -> aircraft.Aircraft:
    """A copy of ``ac`` with the named numbers (:meth:`Aircraft.numbers`) replaced."""
    out = copy.deepcopy(ac)
    for group in (out.inertia, out.geometry, out.flight):
        for name in group:
            group[name] = float(numbers[name])
    for moment, names in out.term_names().items():
        for name, term in zip(names, out.moments[moment]):
            term.coefficient = float(numbers[name])
    return out


def rederived(ac: aircraft.Aircraft, alpha0_deg: float) -> dict:
    lo, hi = ac.validity["alpha0_min"], ac.validity["alpha0_max"]
    onset = linear.Linearisation(eom.derive_cubic(ac)).onset(lo, hi)
    p1 = higher_order.AircraftNormalForm(ac, 3).normal_form(onset).p1
    beta = higher_order.AircraftNormalForm(ac, 5).steady(alpha0_deg)["beta_amp"]
    return {"onset_deg": onset, "p1": p1, "beta_amp": beta}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default="results/bench_study.json")
    parser.add_argument("--aircraft", default="data/generic_fighter.txt")
    parser.add_argument("--alpha0", type=float, default=31.0)
    parser.add_argument("--variants", type=int, default=200)
    parser.add_argument("--rederived", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)

    ac = aircraft.parse(args.aircraft)
    t0 = time.process_time()
    model = parametric.ParametricModel.derive(ac)
    derive_s = time.process_time() - t0
    rng = np.random.default_rng(args.seed)
    P = model.nominal * (1 + 0.01 * rng.standard_normal((args.variants, len(model.nominal))))

    def per_variant(fn, rows):
        t = time.process_time()
        out = [fn(row) for row in rows]
        return (time.process_time() - t) / len(rows), out

    fast, _ = per_variant(lambda row: parametric.evaluate(model, row, fifth=False), P)
    full, ours = per_variant(lambda row: parametric.evaluate(model, row, limit_cycle_deg=args.alpha0), P)
    slow, theirs = per_variant(
        lambda row: rederived(with_numbers(ac, dict(zip(model.names, row))), args.alpha0), P[: args.rederived]
    )
    worst = {
        k: max(abs(getattr(o, k) - t[k]) / abs(t[k]) for o, t in zip(ours, theirs))
        for k in ("onset_deg", "p1", "beta_amp")
    }
    result = {
        "aircraft": args.aircraft,
        "alpha0_deg": args.alpha0,
        "variants": args.variants,
        "rederived_variants": args.rederived,
        "derive_parametric_s": derive_s,
        "per_variant_ms": {
            "parametric_onset_p1_regime": 1e3 * fast,
            "parametric_with_fifth_order": 1e3 * full,
            "rederived": 1e3 * slow,
        },
        "speedup_with_fifth_order": slow / full,
        "max_relative_difference": worst,
    }
    print("| route | CPU per variant (ms) |\n|---|---|")
    for key, value in result["per_variant_ms"].items():
        print(f"| {key} | {value:.2f} |")
    print(
        f"\none-time derivation {derive_s:.2f} s; speed-up with the fifth order {slow / full:.0f}x; "
        f"largest relative difference {worst}"
    )
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(result, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    main()
