"""Rule simulate_extremes: the full model's simulation of the consistent members at the two extremes of the
fifth-order beta amplitude, at the amplitudes' angle (ensemble/extremes.json), so that the spread the report
gives is not only the theory's."""

from wingrock.files import read_json, write_json
from wingrock.inputs import aircraft
from wingrock.model import parametric
from wingrock.numerics import compiled, responses
from wingrock.pipeline import log, run_step
from wingrock.studies import ensemble


def main(sm):
    summary = read_json(sm.input.summary)
    out = {}
    if summary.get("extremes"):
        ens = ensemble.Ensemble(
            aircraft.candidates(sm.input.data), parametric.ParametricModel(read_json(sm.input.model))
        )
        ac = aircraft.parse(sm.input.data)
        settings = responses.Settings.from_config(sm.params.simulation)
        attitude = compiled.initial_attitude(sm.params.simulation["initial_attitude"], ac.stated)
        angle = summary["criteria"]["limit_cycle_deg"]
        for key, row in summary["extremes"].items():
            sim = ensemble.simulate_member(ens, row["member"], angle, settings, attitude)
            log.info(
                "%s (member %d) at %g deg: %s, beta amplitude %s",
                key,
                row["member"],
                angle,
                sim["message"],
                sim.get("beta_amp"),
            )
            out[key] = {
                "member": row["member"],
                "labels": row["labels"],
                "alpha0_deg": angle,
                "theory": {k: row[k] for k in ("beta_amp", "phi_amp", "theta_mean")},
                "simulation": sim,
            }
    write_json({"extremes": out}, sm.output.json)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
