"""Benchmark the ensemble of readings: members per second of the linear filter and of the full evaluation.

    python benchmarks/bench_ensemble.py [out.json] [--aircraft data/generic_fighter.txt] [--classes 4096]
        [--members 40]

CPU time (``time.process_time``) in one process, on the union's parametric model of the data file's declared
candidates (:mod:`wingrock.studies.ensemble`):

* ``numba kernels``: compiling the polynomial route's kernels (:func:`wingrock.numerics.quartic.compile_all`),
  or loading them from the machine's compile cache where an earlier run compiled them (``kernels_compiled``
  says which), with numba's import, once per process, before the linear filter is timed;
* ``linear filter``: :func:`wingrock.studies.ensemble.scan_classes` on ``--classes`` linear classes (onset on the
  81-point scan, refined, and Re lambda_DR at the stable and wing-rock angles), per class and per member (a
  class stands for all its members), by the characteristic polynomial and, back to back on the same classes, by
  the Dutch-roll eigenvalues (``route="eigenvalues"``), with the ratio of their CPU times (and with the kernels'
  compile or load counted in the polynomial route's) and the largest difference of their onsets;
* ``full evaluation``: :func:`wingrock.studies.ensemble.evaluate_members` (exact onset, p1, regime, the fifth-order
  cycles at the wing-rock and limit-cycle angles) of ``--members`` members;
* the estimate of the whole ensemble on one core: every class through the filter, plus the full evaluation of
  the members of the classes the sample passed, scaled.

Prints a Markdown table and writes JSON to ``out.json`` (default ``results/bench_ensemble.json``).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from wingrock.inputs import aircraft
from wingrock.model import parametric
from wingrock.studies import ensemble


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", default="results/bench_ensemble.json")
    ap.add_argument("--aircraft", default="data/generic_fighter.txt")
    ap.add_argument("--classes", type=int, default=4096)
    ap.add_argument("--members", type=int, default=40)
    args = ap.parse_args(argv)
    cands = aircraft.candidates(args.aircraft)
    if cands is None:
        raise SystemExit(f"{args.aircraft} declares no [candidates]: there is no ensemble to benchmark")
    t = time.process_time()
    model = parametric.ParametricModel.derive(cands.union)
    derive = time.process_time() - t
    ens = ensemble.Ensemble(cands, model)
    crit = ensemble.criteria({}, aircraft.parse(args.aircraft).stated)
    rng = np.random.default_rng(0)
    classes = np.sort(rng.choice(ens.n_classes, size=min(args.classes, ens.n_classes), replace=False))
    t = time.process_time()
    from wingrock.numerics import quartic  # numba's import counted with the kernels

    compiled = quartic.compile_all()
    kernels = time.process_time() - t
    t = time.process_time()
    scan = ensemble.scan_classes(ens, classes, crit)
    linear = time.process_time() - t
    t = time.process_time()
    check = ensemble.scan_classes(ens, classes, crit, route="eigenvalues")
    eigen = time.process_time() - t
    onsets_differ = float(np.nanmax(np.abs(scan["onset_deg"] - check["onset_deg"]), initial=0.0))
    sizes = ens.class_sizes()
    members = ens.choices(rng.choice(ens.size, size=args.members, replace=False))
    t = time.process_time()
    ensemble.evaluate_members(ens, members, crit)
    full = time.process_time() - t
    passed = float(sizes[classes][scan["linear_consistent"]].sum()) / sizes[classes].sum()
    estimate = ens.n_classes * linear / len(classes) + ens.size * passed * full / len(members)
    out = {
        "aircraft": args.aircraft,
        "members": ens.size,
        "linear_classes": ens.n_classes,
        "derive_s": derive,
        "linear_classes_per_s": len(classes) / linear,
        "linear_members_per_s": float(sizes[classes].sum()) / linear,
        "linear_s": linear,
        "linear_eigenvalues_s": eigen,
        "linear_ratio": eigen / linear,
        "kernels_s": kernels,
        "kernels_compiled": compiled,
        "linear_ratio_with_kernels": eigen / (linear + kernels),
        "linear_onsets_largest_difference_deg": onsets_differ,
        "full_members_per_s": len(members) / full,
        "fraction_passing_linear_filter": passed,
        "whole_ensemble_one_core_s": estimate,
    }
    print("| step | rate |\n|---|---|")
    print(f"| derive the union's model | {derive:.1f} s |")
    print(
        f"| linear filter | {out['linear_classes_per_s']:.0f} classes/s = {out['linear_members_per_s']:.0f} members/s |"
    )
    print(
        f"| linear filter, eigenvalue route (same {len(classes)} classes) | {eigen:.2f} s against {linear:.2f} s: "
        f"{eigen / linear:.1f}x; onsets differ by at most {onsets_differ:.1e} deg |"
    )
    print(
        f"| numba kernels, {'compiled (cold cache)' if compiled else 'loaded from the cache'} | {kernels:.2f} s: "
        f"{eigen / (linear + kernels):.1f}x with the linear filter |"
    )
    print(f"| full evaluation | {out['full_members_per_s']:.1f} members/s |")
    print(f"| whole ensemble ({ens.size} members), one core | about {estimate:.0f} s |")
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
