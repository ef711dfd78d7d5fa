"""Snakemake `script:` for the figure rules of workflow/rules/notebooks.smk.

Executes input.notebook with params.parameters (papermill, kernel python3) in the
Snakemake working directory (the repository root) and writes the normalized
executed notebook to output.notebook; the notebook itself writes the figure files.
"""

from pathlib import Path

from wingrock.notebooks import execute_notebook

execute_notebook(
    snakemake.input.notebook,  # noqa: F821  (injected by Snakemake)
    snakemake.output.notebook,  # noqa: F821
    snakemake.params.parameters,  # noqa: F821
    cwd=Path.cwd(),
    log=snakemake.log[0],  # noqa: F821
)
