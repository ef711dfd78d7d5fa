"""Shared fixtures and hooks: the repository root, the git-ignored output folder, the pipeline builds (defined and
scheduled in tests/builds.py, whose docstring says how to use them), the paper's aircraft, and the check that a
test without the ``build`` marker starts no other process (tests/processes.py)."""

import importlib.util
import os
from types import SimpleNamespace

import builds
import pytest
from processes import pytest_runtest_call, pytest_runtest_setup  # noqa: F401 - hooks: unit tests stay in-process

# One BLAS thread in the test process: its linear algebra is small, and a second OpenBLAS thread only spins
# against the pipeline builds that share the cores. Snakemake sets the jobs' own (threads: 1). Before any test
# module imports numpy.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

#: Not collected: tests/_output/ holds the pipeline builds, whose working directories link tests/ back (the test
#: aircraft), so that collecting it would recurse without end on any run after the first.
collect_ignore = ["_output"]


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(session, config, items):
    """Tests without a build first, then those waiting for one (builds.stage; stable: the order within each
    stays)."""
    items.sort(key=lambda item: builds.stage(getattr(item, "fixturenames", ())))


def pytest_itemcollected(item):
    """Mark a test that waits for a build ``build`` (so that ``-m "not build"`` runs the unit tests alone), and
    start the builds it needs as soon as it is collected, while pytest collects the other modules, unless an
    option may still deselect it (builds.DESELECTING_OPTIONS): then they wait for the end of collection."""
    if builds.stage(getattr(item, "fixturenames", ())):
        item.add_marker(pytest.mark.build)
    if not any(getattr(item.config.option, name, None) for name in builds.DESELECTING_OPTIONS):
        builds.start(getattr(item, "fixturenames", ()))


def pytest_collection_finish(session):
    """Start every build a selected test needs (the default build first) that has not started yet."""
    if session.config.option.collectonly:
        return
    builds.start({f for item in session.items for f in getattr(item, "fixturenames", ())})


def pytest_sessionfinish(session):
    """A build nobody waited for (a failure with -x, an interrupt) is stopped, not left running."""
    builds.stop_all()


@pytest.fixture(scope="session")
def repo_root():
    """The repository (builds.REPO_ROOT)."""
    return builds.REPO_ROOT


@pytest.fixture(scope="session")
def output_dir():
    """tests/_output/ (git-ignored): pipeline builds, regenerated figures, diff images."""
    builds.OUTPUT_DIR.mkdir(parents=True, exist_ok=True)
    return builds.OUTPUT_DIR


@pytest.fixture(scope="session")
def pipeline():
    """The working directory of one full build of the default aircraft (every figure, summary, report)."""
    return builds.PIPELINE.wait()


@pytest.fixture(scope="session")
def regime_builds(pipeline):
    """{test aircraft: its results folder} once each is built with builds.SMALL; the supercritical and the
    stable one are built in the default build's working directory, whose results must come out of them
    untouched."""
    for build in builds.REGIME_BUILDS.values():
        build.wait()
    first = next(iter(builds.REGIME_BUILDS.values()))
    assert builds.snapshot(pipeline / builds.DEFAULT) == first.before, (
        "a test aircraft's build changed the default aircraft's results"
    )
    return {name: build.workdir / "results" / name for name, build in builds.REGIME_BUILDS.items()}


@pytest.fixture(scope="session")
def supercritical_twin():
    """The working directory of the second clean build of the first test aircraft (builds.SUPERCRITICAL_TWIN)."""
    return builds.SUPERCRITICAL_TWIN.wait()


@pytest.fixture(scope="session")
def study_builds():
    """{"local": working directory, "cluster": working directory} of the two study builds
    (builds.STUDY_BUILDS), and the cluster build's Snakemake output under "cluster_output"."""
    out = {name: build.wait() for name, build in builds.STUDY_BUILDS.items()}
    return {**out, "cluster_output": builds.STUDY_BUILDS["cluster"].output}


@pytest.fixture(scope="session")
def jsbsim_build():
    """The working directory of the JSBSim F-16 build (builds.JSBSIM_BUILD)."""
    return builds.JSBSIM_BUILD.wait()


@pytest.fixture(scope="session")
def pipeline_idle(pipeline):
    """The default build's working directory once no build runs in it any more."""
    for build in builds.REGIME_BUILDS.values():
        if build.started and build.workdir == pipeline:
            build.finished_ok()  # its failure is reported by regime_builds
    return pipeline


@pytest.fixture(scope="session")
def appendix():
    """The paper's aircraft per reading, derived on first use: ``appendix("R1")`` has ``ac`` (parsed data
    file), ``cubic`` (Eq. 8), ``full`` (the full model), ``predictor`` (wingrock.paper.predict.Predictor),
    ``linear`` (its Linearisation) and ``hopf`` (the eigenvalue onset in the validity range, deg). Derived once
    per session because Eq. 8 is slow to derive, and shared by every module that checks these objects: do not
    modify them."""
    from wingrock.inputs import aircraft
    from wingrock.model import eom
    from wingrock.paper import predict

    cache = {}

    def get(reading):
        if reading not in cache:
            ac = aircraft.parse(builds.DATA, reading)
            cubic = eom.derive_cubic(ac)
            predictor = predict.Predictor(ac, cubic)
            linear = predictor.linear
            cache[reading] = SimpleNamespace(
                ac=ac,
                cubic=cubic,
                full=eom.full_model(ac),
                predictor=predictor,
                linear=linear,
                hopf=linear.onset(ac.validity["alpha0_min"], ac.validity["alpha0_max"]),
            )
        return cache[reading]

    return get


@pytest.fixture(scope="session")
def bench_rhs():
    """benchmarks/bench_rhs.py as a module (its seeded cubic test field)."""
    spec = importlib.util.spec_from_file_location("bench_rhs", builds.REPO_ROOT / "benchmarks" / "bench_rhs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
