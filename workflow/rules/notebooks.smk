# One rule per figure notebook (workflow/notebooks/<name>.ipynb).
#
# The including Snakefile defines, before `include: "workflow/rules/notebooks.smk"`,
#
#     FIGURE_NOTEBOOKS = {
#         "fig2": {"data": ["data/f4_phantom.yaml"],              # extra inputs
#                  "params": {"aircraft": "data/f4_phantom.yaml"}},  # extra papermill parameters
#         ...
#     }
#
# and each entry becomes rule <name> with outputs results/figures/<name>.{png,pdf,csv}
# and results/notebooks/<name>.ipynb. The notebook always receives `output_stem`
# and `data_csv` (see wingrock.notebooks.figure_parameters) and must write
# <output_stem>.png/.pdf (wingrock.figures.save_figure) and <data_csv>.
# Parameters are part of `params`, so changing one re-runs the figure.

from wingrock.notebooks import NOTEBOOK_DIR, figure_outputs, figure_parameters
from wingrock.pipeline import source_files

for _name, _spec in FIGURE_NOTEBOOKS.items():

    rule:
        name:
            _name
        input:
            notebook=str(NOTEBOOK_DIR / f"{_name}.ipynb"),
            code=source_files("workflow/scripts/run_notebook.py", "figures"),
            data=_spec.get("data", []),
        output:
            **{**figure_outputs(_name),
               "png": report(figure_outputs(_name)["png"], caption=f"../report/{_name}.rst", category="Figures")},
        log:
            f"results/logs/{_name}.log",
        params:
            parameters=figure_parameters(_name, **_spec.get("params", {})),
        script:
            "../scripts/run_notebook.py"
