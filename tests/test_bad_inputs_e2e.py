"""Bad input never costs a built result: every case of the corpus (tests/bad_inputs.py) run through Snakemake.

On the session's default build (`pipeline`), each bad input is applied as a user would (an edited data file,
a --configfile override, --config items), Snakemake is run on the default target, and the test asserts exit
status 1, the one line naming file, line and value, no job started, and every file under results/ byte for
byte as before. The runs are independent Snakemake start-ups (about 2 s each, stopped by the check at start),
two at a time.
"""

import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import pytest
from bad_inputs import CASES, prepare
from conftest import snapshot


@pytest.fixture(scope="module")
def runs(pipeline, tmp_path_factory):
    """{case id: (finished process, expected message)} for every corpus case, run in the built workdir."""
    before = snapshot(pipeline / "results")
    cases_dir = tmp_path_factory.mktemp("bad_inputs")

    def run(case):
        args, message = prepare(case, cases_dir)
        proc = subprocess.run([sys.executable, "-m", "snakemake", "-c2", *args], cwd=pipeline,
                              capture_output=True, text=True)
        return case.id, (proc, message)

    with ThreadPoolExecutor(max_workers=2) as pool:
        out = dict(pool.map(run, CASES))
    assert snapshot(pipeline / "results") == before, "a bad input changed the built results"
    return out


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input_stops_before_any_job_with_one_line(runs, case):
    proc, message = runs[case.id]
    assert proc.returncode == 1, proc.stderr[-2000:]
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    # Snakemake's own note that --config/--configfile extended the configuration may precede the one line
    assert lines[-1] == message, proc.stderr[-2000:]
    assert not any(line.startswith(("Traceback", "  File ")) for line in lines)
    assert "Building DAG" not in proc.stderr and "rule " not in proc.stderr
