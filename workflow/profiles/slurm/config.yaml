# Run the pipeline on a SLURM cluster (needs `pip install snakemake-executor-plugin-slurm`):
#   .venv/bin/snakemake --workflow-profile workflow/profiles/slurm
# Every angle of the sweeps (simulate_case) is its own job, so they spread over the nodes unchanged.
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
