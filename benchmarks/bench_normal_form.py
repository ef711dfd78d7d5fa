"""Benchmark the Hopf normal-form engine against a reference revision of it on the aircraft's field.

    python benchmarks/bench_normal_form.py [out.json] [--aircraft data/generic_fighter.txt]
        [--alpha0 31] [--orders 3 5 7 9] [--repeat 5] [--reference ba550d0] [--rtol 1e-12]

For each order the full model's Taylor polynomial (``higher_order.AircraftNormalForm``) is reduced at
alpha0 on the Dutch-roll pair by the working tree's ``wingrock.reduction.normal_form`` and by the
``src/wingrock/normal_form.py`` of ``--reference`` (``git show``, loaded as a temporary module),
side by side in one process. The time per reduction is CPU time (``time.process_time``): batches
of reductions lasting at least ``--batch`` seconds, the best of ``--repeat`` batches. Both
engines' results (mu, omega, c, W, the steady amplitude, the harmonics and the half peak-to-peak of
its cycle) are compared, each relative to its own size (W and the harmonics column by column); the
largest relative difference must stay below ``--rtol``. Prints a Markdown table and writes the
numbers as JSON to ``out.json`` (default ``results/bench_normal_form.json``).
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from wingrock.inputs import aircraft
from wingrock.reduction import normal_form
from wingrock.theory import higher_order

ROOT = Path(__file__).resolve().parents[1]
#: The engine before its rewrite (the reduction by dense products of the whole polynomial at every degree).
REFERENCE = "ba550d0"


def reference_engine(revision: str):
    """``src/wingrock/normal_form.py`` at ``revision`` as a module of its own."""
    source = subprocess.run(
        ["git", "show", f"{revision}:src/wingrock/normal_form.py"], cwd=ROOT, check=True, capture_output=True, text=True
    ).stdout
    name = "_normal_form_reference"
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{name}.py"
        path.write_text(source)
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module  # dataclasses look their module up while the class is built
        spec.loader.exec_module(module)
    return module


def cpu_time_per_call(fn, repeat: int, batch: float) -> float:
    """Best over ``repeat`` batches of the mean CPU seconds per call, a batch lasting >= ``batch`` s."""
    t = time.process_time()
    fn()
    single = max(time.process_time() - t, 1e-6)
    number = max(1, math.ceil(batch / single))
    best = math.inf
    for _ in range(repeat):
        t = time.process_time()
        for _ in range(number):
            fn()
        best = min(best, (time.process_time() - t) / number)
    return best


def relative(a, b, axis=None) -> float:
    """Largest |a - b| relative to the size of b (along ``axis`` separately: column by column)."""
    a, b = np.asarray(a, dtype=complex), np.asarray(b, dtype=complex)
    size = np.abs(b).max(axis=axis, keepdims=axis is not None)
    err = np.abs(a - b) / np.where(size > 0, size, 1.0)
    return float(err.max())


def differences(new, ref) -> dict[str, float]:
    """Relative differences of the outputs of two normal forms of the same field."""
    out = {
        "mu": relative(new.mu, ref.mu),
        "omega": relative(new.omega, ref.omega),
        "c": max(relative(a, b) for a, b in zip(new.c, ref.c)),
        "W": relative(new.W, ref.W, axis=0),
    }
    A_new, A_ref = new.steady_amplitude(), ref.steady_amplitude()
    if (A_new is None) != (A_ref is None):
        out["steady_amplitude"] = math.inf
    elif A_ref is not None:
        out["steady_amplitude"] = relative(A_new, A_ref)
        out["harmonics"] = relative(new.harmonics(A_ref), ref.harmonics(A_ref), axis=0)
        out["half_peak_to_peak"] = relative(new.half_peak_to_peak(A_ref), ref.half_peak_to_peak(A_ref))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", default="results/bench_normal_form.json")
    ap.add_argument("--aircraft", default="data/generic_fighter.txt")
    ap.add_argument("--alpha0", type=float, default=31.0, help="deg")
    ap.add_argument("--orders", type=int, nargs="+", default=[3, 5, 7, 9])
    ap.add_argument("--repeat", type=int, default=5, help="best of this many batches")
    ap.add_argument("--batch", type=float, default=0.2, help="CPU seconds of one batch at least")
    ap.add_argument("--reference", default=REFERENCE, help="git revision of the engine to compare with")
    ap.add_argument("--rtol", type=float, default=1e-12, help="largest relative difference allowed")
    ap.add_argument("--directions", type=int, default=4, help="directions of the timed tangent")
    args = ap.parse_args(argv)

    reference = reference_engine(args.reference)
    ac = aircraft.parse(args.aircraft)
    rows = []
    for order in args.orders:
        model = higher_order.AircraftNormalForm(ac, order=order)
        field = model.field(args.alpha0)
        dutch_roll = model.normal_form(args.alpha0)  # the pair and state the model reduces on
        if dutch_roll is None:
            raise SystemExit(f"the engine refuses the field at alpha0 = {args.alpha0:g} deg (order {order})")
        kw = {"order": order, "index": dutch_roll.index, "omega_guess": dutch_roll.omega}
        ref_field = reference.PolynomialField(field.exponents, field.coefficients)
        t_ref = cpu_time_per_call(
            lambda ref_field=ref_field, kw=kw: reference.hopf_normal_form(ref_field, **kw), args.repeat, args.batch
        )
        t_new = cpu_time_per_call(
            lambda field=field, kw=kw: normal_form.hopf_normal_form(field, **kw), args.repeat, args.batch
        )
        dC = field.coefficients[None] * np.random.default_rng(0).normal(
            size=(args.directions, *field.coefficients.shape)
        )
        t_tan = cpu_time_per_call(
            lambda field=field, dC=dC, kw=kw: normal_form.hopf_normal_form_tangent(field, dC, **kw),
            args.repeat,
            args.batch,
        )
        diff = differences(normal_form.hopf_normal_form(field, **kw), reference.hopf_normal_form(ref_field, **kw))
        rows.append(
            {
                "order": order,
                "monomials": int(field.exponents.shape[0]),
                "reference_ms": 1e3 * t_ref,
                "now_ms": 1e3 * t_new,
                "ratio": t_ref / t_new,
                "tangent_ms": 1e3 * t_tan,
                "max_relative_difference": max(diff.values()),
                "relative_differences": diff,
            }
        )

    print(
        f"{args.aircraft}, alpha0 = {args.alpha0:g} deg, CPU time per reduction "
        f"(best of {args.repeat}); reference engine: {args.reference}\n"
    )
    print(
        f"| order | today ({args.reference}) ms | now ms | ratio | max rel. difference | tangent ms ({args.directions} dirs) |"
    )
    print("| --- | --- | --- | --- | --- | --- |")
    for r in rows:
        print(
            f"| {r['order']} | {r['reference_ms']:.3g} | {r['now_ms']:.3g} | {r['ratio']:.0f} | "
            f"{r['max_relative_difference']:.1e} | {r['tangent_ms']:.3g} |"
        )
    worst = max(r["max_relative_difference"] for r in rows)
    print(f"\nlargest relative difference of the results: {worst:.2e} (allowed {args.rtol:g})")
    result = {
        "system": f"higher_order.AircraftNormalForm({args.aircraft}).field({args.alpha0:g})",
        "reference": args.reference,
        "repeat": args.repeat,
        "clock": "time.process_time",
        "tangent_directions": args.directions,
        "rows": rows,
        "max_relative_difference": worst,
    }
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=2) + "\n")
    assert worst <= args.rtol, f"the engines differ by {worst:.3g} relative (allowed {args.rtol:g})"


if __name__ == "__main__":
    main()
