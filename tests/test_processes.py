"""The check of tests/processes.py: an unmarked test that starts a process fails, naming it; a marked one, a
test whose thread beside it starts one, and a test that starts none pass. Run as a pytest session of its own on
a file of such tests (itself a process, so this test is a build)."""

import subprocess
import sys
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent
CASES = """
import multiprocessing, subprocess, sys, threading
import pytest

def test_unmarked_command():
    subprocess.run([sys.executable, "-c", "pass"], check=True)

@pytest.fixture(scope="module")
def started_in_setup():
    return subprocess.run([sys.executable, "-c", "print(2)"], capture_output=True, text=True).stdout

def test_unmarked_fixture(started_in_setup):
    assert started_in_setup == "2\\n"

def test_unmarked_process():
    p = multiprocessing.get_context("spawn").Process(target=print)
    p.start()
    p.join()

@pytest.mark.build
def test_marked_command():
    subprocess.run([sys.executable, "-c", "pass"], check=True)

def test_thread_beside_it():
    t = threading.Thread(target=subprocess.run, args=([sys.executable, "-c", "pass"],))
    t.start()
    t.join()

def test_in_process():
    assert sum(range(4)) == 6
"""


@pytest.mark.build
def test_an_unmarked_test_that_starts_a_process_fails_naming_it(tmp_path):
    (tmp_path / "test_cases.py").write_text(CASES)
    (tmp_path / "conftest.py").write_text("from processes import pytest_runtest_call, pytest_runtest_setup\n")
    (tmp_path / "pytest.ini").write_text("[pytest]\nmarkers =\n    build: a build\n")
    run = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-rfE", "-p", "no:cacheprovider", "-p", "no:xdist", str(tmp_path)],
        cwd=tmp_path,
        env={"PYTHONPATH": str(TESTS), "PATH": "/usr/bin:/bin"},
        capture_output=True,
        text=True,
    )
    failed = sorted(line.split("::")[1].split()[0] for line in run.stdout.splitlines() if line.startswith("FAILED"))
    assert failed == ["test_unmarked_command", "test_unmarked_fixture", "test_unmarked_process"], run.stdout
    assert "3 failed, 3 passed" in run.stdout, run.stdout
    assert "started 1 other process(es), first the command " in run.stdout
    assert f"first the command {sys.executable} -c print(2)" in run.stdout
    assert "first the process " in run.stdout and "mark it @pytest.mark.build" in run.stdout
