# Run the pipeline on a SLURM cluster (needs `pip install snakemake-executor-plugin-slurm`):
#   .venv/bin/snakemake --workflow-profile workflow/profiles/slurm            # the paper's figures
#   .venv/bin/snakemake --workflow-profile workflow/profiles/slurm study      # the parameter studies
# Every angle of the sweeps (simulate_case), every chunk of the stability map (evaluate_map) and of the
# uncertainty study's variants (evaluate_samples) is its own job, so they spread over the nodes unchanged;
# study.map.chunk_points and study.uncertainty.chunk_rows set the size of a chunk.
executor: slurm
jobs: 50
default-resources:
  runtime: 30
  mem_mb: 2000
  cpus_per_task: 1
set-resources:
  derive_eom:
    runtime: 10
  continue_branch:
    runtime: 20
  evaluate_samples:
    runtime: 20
