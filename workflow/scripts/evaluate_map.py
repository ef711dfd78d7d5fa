"""Rule evaluate_map: one chunk of the stability map (its values of P: onset, p1, p5, l2 and the fifth-order
beta amplitude over alpha0)."""

import numpy as np

from wingrock.files import read_json, write_json
from wingrock.model import parametric
from wingrock.pipeline import chunk, log, run_step
from wingrock.studies import parameter_studies


def main(sm):
    model = parametric.ParametricModel(read_json(sm.input.model))
    config = sm.params.map
    name, values = parameter_studies.map_axis(model, config, read_json(sm.input.sensitivity))
    mine = chunk(len(values), config["chunk_points"], int(sm.wildcards.chunk))
    alpha0 = np.linspace(*model.validity, config["alpha0_points"])
    log.info(
        "%s = %s (values %d-%d of %d)", name, values[mine.start : mine.stop], mine.start, mine.stop - 1, len(values)
    )
    points = parameter_studies.map_points(model, name, values[mine.start : mine.stop], alpha0)
    write_json(
        {
            "parameter": name,
            "index": list(mine),
            "alpha0_deg": alpha0.tolist(),
            **{k: np.asarray(v).tolist() for k, v in points.items()},
        },
        sm.output.json,
        exact=True,
    )


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
