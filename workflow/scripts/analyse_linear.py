"""Rule analyse_linear: eigenvalues at the cases and the eigenvalue onset (summary part)."""
from wingrock import aircraft, eom, linear, paper
from wingrock.pipeline import ConfigError, angle_key, config_location, log, read_json, run_step, write_json


def main(sm):
    ac = aircraft.load(sm.input.aircraft)
    lo, hi = ac.validity["alpha0_min"], ac.validity["alpha0_max"]
    for a in sm.params.cases:
        if not lo <= a <= hi:
            where = config_location(sm.params.configfile, ["cases_deg", sm.params.cases.index(a)])
            raise ConfigError(f"{where}: case alpha0 = {a} deg lies outside the validity range "
                              f"[{lo:g}, {hi:g}] deg declared in {ac.source}")
    lin = linear.Linearisation(eom.from_dict(read_json(sm.input.coefficients)))
    onset = lin.onset(lo, hi)
    log.info("eigenvalue onset %.4f deg (paper %.2f)", onset, paper.ONSET_DEG)
    cases = {}
    for a in sm.params.cases:
        dr = lin.dutch_roll(a)
        cases[angle_key(a)] = {"omega1": lin.omega1(a), "Omega": lin.Omega(a), "dutch_roll": [dr.real, dr.imag],
                               "eigenvalues": [[z.real, z.imag] for z in lin.eigenvalues(a)]}
    write_json({"onset_deg": {"paper": paper.ONSET_DEG, "eigenvalue": onset}, "linear": cases}, sm.output.json)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
