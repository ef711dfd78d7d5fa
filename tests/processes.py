"""The ``build`` marker's other half: a unit test runs in the test process.

``pytest -m "not build"`` runs the unit tests alone. A test that waits for a pipeline build is marked ``build`` by
tests/conftest.py (tests/builds.py); one that starts another process (Snakemake, AUTO, a notebook kernel, a fresh
interpreter) must be marked by hand, ``@pytest.mark.build``. These hooks, imported by tests/conftest.py, record every
process that an unmarked test's own thread starts, in its set-up (the module fixtures it is the first to use) and
its call, and fail the test naming the first, so that the unit tests cannot quietly grow into builds.
"""

import multiprocessing.process
import subprocess
import threading
from contextlib import contextmanager

import pytest

__all__ = ["pytest_runtest_setup", "pytest_runtest_call"]

#: What a test started besides its own process (one line each), collected by :func:`watch`.
_STARTED = pytest.StashKey[list]()


@contextmanager
def watch(item):
    """Record every process the test's own thread starts (subprocess, multiprocessing) unless it is marked
    ``build``: a unit test runs in the test process, so that ``-m "not build"`` is the unit tests alone. The
    threads of tests/builds.py, which start the pipeline builds beside the unit tests, are not watched."""
    if item.get_closest_marker("build"):
        yield
        return
    started = item.stash.setdefault(_STARTED, [])
    main = threading.current_thread()
    popen, start = subprocess.Popen._execute_child, multiprocessing.process.BaseProcess.start

    def execute_child(self, args, *rest, **kwargs):
        if threading.current_thread() is main:
            command = args if isinstance(args, str) else " ".join(map(str, args))
            started.append(f"the command {command[:120]}")
        return popen(self, args, *rest, **kwargs)

    def process_start(self):
        if threading.current_thread() is main:
            started.append(f"the process {self.name} (target {getattr(self, '_target', None)!r})")
        return start(self)

    subprocess.Popen._execute_child = execute_child
    multiprocessing.process.BaseProcess.start = process_start
    try:
        yield
    finally:
        subprocess.Popen._execute_child, multiprocessing.process.BaseProcess.start = popen, start


@pytest.hookimpl(wrapper=True)
def pytest_runtest_setup(item):
    """Watch the set-up, where the module fixtures a test is the first to use run."""
    with watch(item):
        return (yield)


@pytest.hookimpl(wrapper=True)
def pytest_runtest_call(item):
    """Watch the call, then fail the test if its set-up or call started a process unmarked."""
    with watch(item):
        result = yield
    started = item.stash.get(_STARTED, [])
    if started:
        raise AssertionError(
            f"a test without the build marker started {len(started)} other process(es), first {started[0]}: "
            "mark it @pytest.mark.build (it runs a program, not a unit)"
        )
    return result
