"""The figures against their baselines, and the reproducibility of figure files and executed notebooks.

The pipeline is built once per session exactly as `snakemake -c2` builds it (the repository's
Snakefile and config, in tests/_output/pipeline/), and each figure it produced is compared with the
committed baseline:

* the PNG with matplotlib.testing.compare.compare_images at RMS <= PNG_RMS_TOL
  (pixel values 0-255); on failure the diff image is written beside the new PNG;
* the plotted data CSV: same header and shape, numpy.isclose(rtol=CSV_RTOL, atol=CSV_ATOL) everywhere.

Regenerate the baselines after an intended change (then look at them before committing):

    WINGROCK_UPDATE_BASELINES=1 .venv/bin/python -m pytest tests/test_figures.py
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import matplotlib.pyplot as plt
import nbformat
import numpy as np
import pytest
from builds import BUILD_TARGETS, DEFAULT, FIGURES, run_snakemake
from matplotlib.testing.compare import compare_images

from wingrock.outputs.figures import apply_style, save_figure
from wingrock.outputs.notebooks import KERNEL, NOTEBOOK_DIR, execute_notebook, figure_outputs

# Same pinned environment gives RMS 0 (byte-identical PNG); the tolerance only
# absorbs anti-aliasing/FreeType rounding on another machine. A changed curve,
# label or tick is far above it.
PNG_RMS_TOL = 1.0
# Plotted data come from double-precision computations (simulations at rtol 1e-10);
# differences beyond these are real changes, not rounding.
CSV_RTOL = 1e-7
CSV_ATOL = 1e-10

UPDATE_BASELINES = os.environ.get("WINGROCK_UPDATE_BASELINES") == "1"
BASELINE_DIR = Path(__file__).parent / "baseline"


def png_mismatch(baseline, actual):
    """None if the PNGs agree within PNG_RMS_TOL, else a message naming the diff image."""
    actual.with_name(actual.stem + "-failed-diff.png").unlink(missing_ok=True)  # stale from a former run
    result = compare_images(str(baseline), str(actual), PNG_RMS_TOL, in_decorator=True)
    if result is None:
        return None
    return f"{actual} differs from {baseline}: RMS {result['rms']:.3f} > {PNG_RMS_TOL}; diff image: {result['diff']}"


def csv_mismatch(baseline, actual):
    """None if the CSVs have the same header and shape and allclose data, else a message."""
    headers = [path.read_text().splitlines()[0] for path in (baseline, actual)]
    if headers[0] != headers[1]:
        return f"{actual}: header {headers[1]!r} != baseline {headers[0]!r}"
    # empty cells (no branch there) read as nan and must match nan
    expected, got = (np.atleast_2d(np.genfromtxt(path, delimiter=",", skip_header=1)) for path in (baseline, actual))
    if expected.shape != got.shape:
        return f"{actual}: shape {got.shape} != baseline {expected.shape}"
    bad = ~np.isclose(got, expected, rtol=CSV_RTOL, atol=CSV_ATOL, equal_nan=True)
    if bad.any():
        row, col = np.argwhere(bad)[0]
        return (
            f"{actual}: {bad.sum()} values differ from {baseline} (rtol={CSV_RTOL}, atol={CSV_ATOL}); "
            f"first at row {row}, column {headers[0].split(',')[col]!r}: "
            f"{got[row, col]!r} != {expected[row, col]!r}"
        )
    return None


@pytest.mark.parametrize("name", FIGURES)
def test_figure_matches_baseline(name, pipeline):
    """The first of these waits for what is left of the session's default build (builds.PIPELINE, started in the
    background at the beginning of the session): the figures compared are the pipeline's own."""
    out = {ext: pipeline / figure_outputs(name, DEFAULT)[ext] for ext in ("png", "pdf", "csv")}
    baseline = {ext: BASELINE_DIR / f"{name}.{ext}" for ext in ("png", "csv")}
    if UPDATE_BASELINES:
        for ext, path in baseline.items():
            shutil.copyfile(out[ext], path)
        pytest.skip(f"baselines of {name} rewritten: {baseline['png']}, {baseline['csv']}")
    for path in baseline.values():
        assert path.exists(), (
            f"missing baseline {path}; create it with "
            "WINGROCK_UPDATE_BASELINES=1 .venv/bin/python -m pytest tests/test_figures.py"
        )
    assert out["pdf"].stat().st_size > 0
    assert (msg := png_mismatch(baseline["png"], out["png"])) is None, msg
    assert (msg := csv_mismatch(baseline["csv"], out["csv"])) is None, msg


def test_comparison_detects_changes(repo_root, output_dir):
    """The checks pass an identical copy and catch a small change in picture or data."""
    name = FIGURES[0]
    baseline_png = BASELINE_DIR / f"{name}.png"
    baseline_csv = BASELINE_DIR / f"{name}.csv"
    work = output_dir / "perturbed"
    work.mkdir(exist_ok=True)

    same_png, same_csv = work / "same.png", work / "same.csv"
    shutil.copyfile(baseline_png, same_png)
    shutil.copyfile(baseline_csv, same_csv)
    assert png_mismatch(baseline_png, same_png) is None
    assert csv_mismatch(baseline_csv, same_csv) is None

    # A 20 x 20 pixel black square: about 0.1 % of the picture.
    image = plt.imread(baseline_png)
    image[:20, :20, :3] = 0.0
    changed_png = work / "changed.png"
    plt.imsave(changed_png, image)
    msg = png_mismatch(baseline_png, changed_png)
    assert msg is not None and "diff image" in msg
    assert (work / "changed-failed-diff.png").exists()

    # One value off by 100 times the relative tolerance.
    lines = baseline_csv.read_text().splitlines()
    values = lines[len(lines) // 2].split(",")
    values[-1] = repr(float(values[-1]) * (1 + 100 * CSV_RTOL) + 100 * CSV_ATOL)
    lines[len(lines) // 2] = ",".join(values)
    changed_csv = work / "changed.csv"
    changed_csv.write_text("\n".join(lines) + "\n")
    assert csv_mismatch(baseline_csv, changed_csv) is not None


@pytest.mark.parametrize(
    "path", sorted((Path(__file__).parents[1] / NOTEBOOK_DIR).glob("*.ipynb")), ids=lambda p: p.stem
)
def test_committed_notebook_is_clean(path):
    """Figure notebooks are committed without outputs, for kernel python3, with a parameters cell."""
    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    assert nb.metadata.kernelspec.name == "python3"
    assert nb.metadata.language_info.name == "python"
    code = [cell for cell in nb.cells if cell.cell_type == "code"]
    assert all(not cell.outputs and cell.execution_count is None for cell in code)
    assert sum("parameters" in cell.metadata.get("tags", []) for cell in code) == 1


def test_save_figure_is_byte_reproducible(output_dir):
    """Two saves of the same drawing give identical PNG and PDF bytes without date stamps."""
    apply_style()
    files = []
    for run in ("a", "b"):
        fig, ax = plt.subplots()
        t = np.linspace(0.0, 1.0, 50)
        ax.plot(t, t**3, label=r"$\beta^3$")
        ax.legend()
        files.append(save_figure(fig, output_dir / "save_figure" / run / "fig"))
        plt.close(fig)
    (png_a, pdf_a), (png_b, pdf_b) = files
    assert png_a.read_bytes() == png_b.read_bytes()
    assert pdf_a.read_bytes() == pdf_b.read_bytes()
    assert b"CreationDate" not in pdf_a.read_bytes() and b"ModDate" not in pdf_a.read_bytes()
    assert b"Software" not in png_a.read_bytes()


@pytest.mark.build
def test_kernel_channels_are_sockets_of_the_job_not_tcp_ports(tmp_path):
    """A figure job's kernel talks over Unix sockets in a folder of its own, removed afterwards: TCP ports, which
    jupyter_client picks before the kernel binds them, could be picked by two jobs at once (a kernel of a test
    build died of "Address already in use")."""
    spec = {"name": KERNEL, "language": "python", "display_name": "Python 3"}
    nb = nbformat.v4.new_notebook(metadata={"kernelspec": spec, "language_info": {"name": "python"}})
    nb.cells = [
        nbformat.v4.new_code_cell(
            "import json, ipykernel.connect\n"
            "info = json.load(open(ipykernel.connect.get_connection_file()))\n"
            "print(info['transport'], info['ip'])"
        )
    ]
    nbformat.write(nb, tmp_path / "channels.ipynb")
    execute_notebook(tmp_path / "channels.ipynb", tmp_path / "executed.ipynb", {}, cwd=tmp_path)
    transport, ip = nbformat.read(tmp_path / "executed.ipynb", as_version=4).cells[-1].outputs[0]["text"].split()
    assert transport == "ipc" and Path(ip).parent.name.startswith("wingrock-kernel-")
    assert not Path(ip).parent.exists()


@pytest.mark.build
def test_figure_kernels_do_not_import_sympy():
    """The figure notebooks import wingrock.outputs.figures only; it must not pull in sympy (a costly import in every figure job)."""
    code = "import sys, wingrock.outputs.figures; print('sympy' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout == "False\n"


def test_two_clean_builds_are_byte_identical(regime_builds, supercritical_twin):
    """Two builds from scratch of the supercritical test aircraft give byte-identical figures (PNG, PDF), data
    (CSV, JSON), executed notebooks and report, and the executed notebooks carry no run times.

    Reproducibility is a property of two clean builds, so it needs two: the first is the session's build of
    that aircraft, in the default build's folder; the second is made in a folder of its own, started in the
    background at the beginning of the session (builds.SUPERCRITICAL_TWIN), so the test waits only for what is
    left of it. They are the small configuration (builds.SMALL), which runs every rule of the default target and
    writes every kind of file at a fraction of the default aircraft's cost: the default build's figures are checked against their baselines instead (above)."""
    first = regime_builds["supercritical_fighter"].parents[1]
    kinds = {".png", ".pdf", ".csv", ".json", ".ipynb", ".md"}
    built = sorted(
        p.relative_to(supercritical_twin)
        for folder in ("supercritical_fighter", "shared")
        for p in (supercritical_twin / "results" / folder).rglob("*")
        if p.is_file() and p.suffix in kinds and "benchmarks" not in p.parts and "logs" not in p.parts
    )
    assert {p.suffix for p in built} == kinds and len(built) > 40
    for path in built:
        assert (first / path).read_bytes() == (supercritical_twin / path).read_bytes(), path
    executed = (supercritical_twin / "results" / "supercritical_fighter" / "notebooks" / "fig2.ipynb").read_text()
    for stamp in ('"start_time"', '"end_time"', '"duration"', '"execution"'):
        assert stamp not in executed


def test_second_build_does_nothing(pipeline_idle):
    """Run after every other build in the default build's folder (a test aircraft is built there too)."""
    out = run_snakemake(pipeline_idle, BUILD_TARGETS)
    assert "Nothing to be done" in out.stdout + out.stderr
