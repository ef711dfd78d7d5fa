"""Benchmark one variant of a parameter study: the parametric model against a reference revision of it and against
re-deriving the variant through the Python API.

    python benchmarks/bench_study.py [out.json] [--aircraft data/generic_fighter.txt] [--alpha0 31]
        [--variants 200] [--rederived 3] [--seed 0] [--reference 6ee118d] [--repeat 3] [--chunk 10]

A variant is the aircraft with every number of its data file perturbed by 1 % (seeded normal). CPU time
(``time.process_time``) per variant, the mean over the variants, the best of ``--repeat`` rounds:

* ``parametric_onset_p1_regime``: :func:`wingrock.model.parametric.evaluate` without the fifth order;
* ``parametric_with_fifth_order``: the same with the limit cycle at ``--alpha0``;
* ``rederived``: what the API offered before the parametric model, per variant: the data file's numbers
  replaced, Eq. 8 by :func:`wingrock.model.eom.derive_cubic` for the eigenvalue onset
  (:class:`wingrock.model.linear.Linearisation`), the full model's Taylor polynomial to orders 3 and 5
  (:class:`wingrock.theory.higher_order.AircraftNormalForm`) for p1 at the onset and the fifth-order amplitude
  (on the first ``--rederived`` variants, once).

The two parametric routes are timed for this tree and, side by side in the same process, for the package as it
was at the git revision ``--reference`` (``git archive`` of ``src/wingrock`` into a temporary folder, imported as
``wingrock`` while it runs: the modules of the two trees are swapped in ``sys.modules``), the two trees taking
turns every ``--chunk`` variants so that both see the same drift of a shared machine. Both trees' results must
agree on every variant: the same regimes and refusals, the onsets to ``--onset-tol`` deg, p1 and the fifth-order
amplitudes to ``--rtol`` relative (d mu / d alpha0 is reported: the reference's is a central difference). The
largest differences of this tree's numbers to the re-derived ones and the one-time derivation of the parametric
model are reported too. Prints a Markdown table and writes JSON to ``out.json`` (default
``results/bench_study.json``).
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import importlib
import io
import json
import math
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

import numpy as np

from wingrock.inputs import aircraft
from wingrock.model import eom, linear, parametric
from wingrock.theory import higher_order

ROOT = Path(__file__).resolve().parents[1]
#: The parametric model before the fast path of one variant (the onsets by brentq on the eigenvalues).
REFERENCE = "6ee118d"
#: The routes timed for both trees, and the keyword arguments of :func:`wingrock.model.parametric.evaluate`.
ROUTES = {"parametric_onset_p1_regime": {"fifth": False}, "parametric_with_fifth_order": {}}
#: The results of a variant compared between the trees: the angles absolutely (deg), the others relatively; the
#: slope of mu at the onset is reported, not required to agree (the reference's is a central difference).
ANGLES, NUMBERS, REPORTED = ("onset_deg",), ("p1", "beta_amp", "phi_amp", "theta_mean", "lateral_freq"), ("mu_per_deg",)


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


def _ours() -> dict:
    return {k: m for k, m in sys.modules.items() if k == "wingrock" or k.startswith("wingrock.")}


@contextlib.contextmanager
def using(modules: dict):
    """The package of ``modules`` (a ``sys.modules`` snapshot of ``wingrock`` and its submodules) imported as
    ``wingrock`` inside the block, so that the imports inside its functions find its own modules."""
    saved = _ours()
    for name in saved:
        del sys.modules[name]
    sys.modules.update(modules)
    try:
        yield
    finally:
        for name in _ours():
            modules[name] = sys.modules.pop(name)  # what the block imported belongs to that tree too
        sys.modules.update(saved)


def reference_package(revision: str, folder: Path) -> dict:
    """``src/wingrock`` at ``revision`` (``git archive`` into ``folder``, which must outlive its use) imported as
    ``wingrock``: the snapshot of its modules for :func:`using`."""
    archive = subprocess.run(
        ["git", "archive", revision, "src/wingrock"], cwd=ROOT, check=True, capture_output=True
    ).stdout
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(folder, filter="data")
    modules: dict = {}
    sys.path.insert(0, str(folder / "src"))
    try:
        with using(modules):
            for name in ("wingrock.inputs.aircraft", "wingrock.model.parametric", "wingrock.paper.regime"):
                importlib.import_module(name)
    finally:
        sys.path.remove(str(folder / "src"))
    if not Path(modules["wingrock"].__file__).is_relative_to(folder):
        raise RuntimeError(f"the reference package was not imported from {folder}")
    return modules


def timed_rounds(trees: dict, P, alpha0: float, repeat: int, chunk: int) -> tuple[dict, dict]:
    """{tree: {route: best CPU seconds per variant}} over ``repeat`` rounds and {tree: {route: the variants'
    results}}; ``trees``: {name: (modules, model)}. In a round the variants go by chunks of ``chunk``, each chunk
    through every tree and route in turn, so that the trees share the machine's load as it drifts."""
    best = {tree: dict.fromkeys(ROUTES, math.inf) for tree in trees}
    results = {tree: {route: [] for route in ROUTES} for tree in trees}
    for _ in range(repeat):
        spent = {tree: dict.fromkeys(ROUTES, 0.0) for tree in trees}
        found = {tree: {route: [] for route in ROUTES} for tree in trees}
        for start in range(0, len(P), chunk):
            rows = P[start : start + chunk]
            for tree, (modules, model) in trees.items():
                with using(modules):
                    evaluate = sys.modules["wingrock.model.parametric"].evaluate
                    for route, kw in ROUTES.items():
                        kw = {"limit_cycle_deg": alpha0, **kw}
                        t = time.process_time()
                        out = [evaluate(model, row, **kw) for row in rows]
                        spent[tree][route] += time.process_time() - t
                        found[tree][route] += [v.to_dict() for v in out]
        for tree in trees:
            for route in ROUTES:
                best[tree][route] = min(best[tree][route], spent[tree][route] / len(P))
        results = found
    return best, results


def differences(ours: list[dict], theirs: list[dict]) -> dict:
    """The largest differences of two trees' results on the same variants: the angles in deg, the other numbers
    relative to the reference's, and how many variants differ in regime, refusal or which results exist."""
    out = {k: 0.0 for k in (*ANGLES, *NUMBERS, *REPORTED)}
    out["different_regimes_or_refusals"] = 0
    for a, b in zip(ours, theirs):
        missing = any((a[k] is None) != (b[k] is None) for k in out if k in a)
        if a["regime"] != b["regime"] or a["refused"] != b["refused"] or missing:
            out["different_regimes_or_refusals"] += 1
            continue
        for k in ANGLES:
            if b[k] is not None:
                out[k] = max(out[k], abs(a[k] - b[k]))
        for k in (*NUMBERS, *REPORTED):
            if b[k] is not None and b[k] != a[k]:
                out[k] = max(out[k], abs(a[k] - b[k]) / abs(b[k]))
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default="results/bench_study.json")
    parser.add_argument("--aircraft", default="data/generic_fighter.txt")
    parser.add_argument("--alpha0", type=float, default=31.0)
    parser.add_argument("--variants", type=int, default=200)
    parser.add_argument("--rederived", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--reference", default=REFERENCE, help="git revision of the package to compare with")
    parser.add_argument("--repeat", type=int, default=3, help="rounds of both trees, the best of each kept")
    parser.add_argument("--chunk", type=int, default=10, help="variants timed at a time, the trees alternating")
    parser.add_argument("--onset-tol", type=float, default=1e-9, help="largest onset difference allowed (deg)")
    parser.add_argument("--rtol", type=float, default=1e-10, help="largest relative difference allowed otherwise")
    args = parser.parse_args(argv)

    ac = aircraft.parse(args.aircraft)
    t0 = time.process_time()
    model = parametric.ParametricModel.derive(ac)
    derive_s = time.process_time() - t0
    rng = np.random.default_rng(args.seed)
    P = model.nominal * (1 + 0.01 * rng.standard_normal((args.variants, len(model.nominal))))

    with tempfile.TemporaryDirectory(prefix="wingrock-reference-") as tmp:
        theirs = reference_package(args.reference, Path(tmp))
        with using(theirs):
            their_model = sys.modules["wingrock.model.parametric"].ParametricModel.derive(
                sys.modules["wingrock.inputs.aircraft"].parse(args.aircraft)
            )
        trees = {"reference": (theirs, their_model), "now": (_ours(), model)}
        best, results = timed_rounds(trees, P, args.alpha0, args.repeat, args.chunk)

    t = time.process_time()
    slow = [rederived(with_numbers(ac, dict(zip(model.names, row))), args.alpha0) for row in P[: args.rederived]]
    slow_s = (time.process_time() - t) / args.rederived
    ours = results["now"]["parametric_with_fifth_order"]
    worst = {k: max(abs(o[k] - s[k]) / abs(s[k]) for o, s in zip(ours, slow)) for k in ("onset_deg", "p1", "beta_amp")}
    against_reference = {route: differences(results["now"][route], results["reference"][route]) for route in ROUTES}
    result = {
        "aircraft": args.aircraft,
        "alpha0_deg": args.alpha0,
        "variants": args.variants,
        "rederived_variants": args.rederived,
        "reference": args.reference,
        "repeat": args.repeat,
        "chunk": args.chunk,
        "clock": "time.process_time",
        "derive_parametric_s": derive_s,
        "per_variant_ms": {
            **{route: 1e3 * best["now"][route] for route in ROUTES},
            "rederived": 1e3 * slow_s,
        },
        "reference_per_variant_ms": {route: 1e3 * best["reference"][route] for route in ROUTES},
        "ratio_to_reference": {route: best["reference"][route] / best["now"][route] for route in ROUTES},
        "speedup_with_fifth_order": slow_s / best["now"]["parametric_with_fifth_order"],
        "max_relative_difference": worst,
        "difference_to_reference": against_reference,
    }
    print(f"{args.aircraft}, {args.variants} variants, CPU time per variant (best of {args.repeat} rounds)\n")
    print(f"| route | reference ({args.reference}) ms | now ms | ratio |\n|---|---|---|---|")
    for route in ROUTES:
        print(
            f"| {route} | {result['reference_per_variant_ms'][route]:.3g} | {result['per_variant_ms'][route]:.3g} "
            f"| {result['ratio_to_reference'][route]:.2f} |"
        )
    print(f"| rederived | | {result['per_variant_ms']['rederived']:.4g} | |")
    print(
        f"\none-time derivation {derive_s:.2f} s; speed-up with the fifth order over re-deriving "
        f"{result['speedup_with_fifth_order']:.0f}x; largest relative difference to re-deriving {worst}; "
        f"to the reference {against_reference}"
    )
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(result, indent=1, sort_keys=True) + "\n")
    for route, diff in against_reference.items():
        assert diff["different_regimes_or_refusals"] == 0, f"{route}: regimes or refusals differ: {diff}"
        assert all(diff[k] <= args.onset_tol for k in ANGLES), f"{route}: onsets differ: {diff}"
        assert all(diff[k] <= args.rtol for k in NUMBERS), f"{route}: results differ: {diff}"


if __name__ == "__main__":
    main()
