"""Shared fixtures: the repository root, the git-ignored output folder, pipeline builds and the paper's aircraft.

Pipeline builds. The default aircraft is built once per session (`pipeline`): the figure tests compare it with
the baselines, and the other end-to-end tests (two test aircraft, bad inputs) run in the same working
directory, so that they also check that the default aircraft's results survive them. The builds are Snakemake
processes (``-c2``) started in the background as soon as collection shows that a selected test needs them
(:func:`pytest_itemcollected`, :func:`pytest_collection_finish`), so that they run while the unit tests run;
the tests that need a build are moved behind the others (:func:`pytest_collection_modifyitems`) and wait for
it in their fixture:

* ``pipeline``: the default aircraft, every figure, summary and report (:data:`BUILD_TARGETS`);
* ``regime_builds``: the test aircraft of tests/data/ with a small configuration (:data:`SMALL`), each drawing
  the figures of :data:`REGIME_FIGURES`: the supercritical and then the stable one in the default build's
  folder after it (whose results must come out of them untouched), the subcritical one in its own;
* ``supercritical_twin``: a second clean build of the supercritical test aircraft, the same targets and
  configuration in a folder of its own (the determinism test);
* ``pipeline_idle``: the default build's folder once every build in it has finished (for tests that run
  Snakemake there themselves);
* ``study_builds``: the parameter studies of the paper's aircraft with a small configuration (:data:`STUDY_SMALL`),
  once with the local executor and once through snakemake-executor-plugin-cluster-generic with a submit script
  that starts every job as a separate local process (tests/cluster/submit.sh), each in a folder of its own.

A selection without these fixtures (``pytest tests/test_mts.py``) starts no build. The builds that nothing
waits for early (the twin and the subcritical test aircraft, in folders of their own) run at lower priority
(:data:`BACKGROUND_NICE`), so that the default build, the two test aircraft after it, the bad inputs there and
the unit tests get the cores first, and the others take what they leave. Each build is a process group of the
test session, not a session of its own: the kernel's autogroup scheduling shares the CPU equally between
sessions whatever their nice (the suite took 148 s with the builds in sessions of their own, 134 s without).
The DOP853 port is compiled into numba's cache while the test modules are imported, before any
build starts, so the builds side by side do not each compile it cold. (pytest-xdist would duplicate the
session's builds per worker unless they were coordinated through files; on the 2-core machine ``-n 2`` made
the unit tests alone slower, 117 s against 94 s, and 20 % more CPU, so the suite runs in one process.)

The paper's aircraft (`appendix`): the parsed data file, Eq. 8, the full model, the MTS predictor and the Hopf
point of each reading, derived once per session for the modules that check them (derive_cubic alone takes
about 4 s a reading).
"""

import importlib.util
import os
import shutil
import signal
import subprocess
import sys
import threading
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

from wingrock.notebooks import figure_outputs

# One BLAS thread in the test process: its linear algebra is small, and a second OpenBLAS thread only spins
# against the pipeline builds that share the two cores (one run each: 273 s and 519 s of CPU without, 255 s
# and 482 s with). Snakemake sets the jobs' own (threads: 1). Before any test module imports numpy.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

REPO_ROOT = Path(__file__).resolve().parents[1]
OUTPUT_DIR = REPO_ROOT / "tests" / "_output"
DATA = REPO_ROOT / "data" / "generic_fighter.txt"
# Read-only inputs a pipeline run needs, linked into each Snakemake working directory.
PIPELINE_INPUTS = ("Snakefile", "workflow", "config", "data", "tests")
#: Everything a reader compares for the default aircraft: figures, their data, executed notebooks, the summary
#: and the report.
DEFAULT = "results/generic_fighter"
FIGURES = ("fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig_bifurcation", "fig_sensitivity")
BUILD_TARGETS = [*(path for n in FIGURES for path in figure_outputs(n, DEFAULT).values()),
                 f"{DEFAULT}/summary.json", f"{DEFAULT}/report/replication.md"]
#: Not collected: tests/_output/ holds the pipeline builds, whose working directories link tests/ back (the test
#: aircraft), so that collecting it would recurse without end on any run after the first.
collect_ignore = ["_output"]
#: The small configuration of the test aircraft builds (merged over config/config.yaml): one reading, 100 s
#: simulations, a coarse alpha0 grid, no sweep, the orders of the theory at 8 branch points.
SMALL = {"readings": ["R1"], "reading": "R1", "alpha0_grid": {"points": 41},
         "simulation": {"t_end_s": 100.0, "window_s": 20.0},
         "continuation": {"sweep_deg": []}, "theory": {"branch_points": 8}}
#: test aircraft (tests/data/<name>.txt) -> its regime (each file's header says which term was changed to get it).
REGIME_AIRCRAFT = {"supercritical_fighter": "supercritical", "subcritical_fighter": "subcritical",
                   "stable_fighter": "no_onset"}
#: test aircraft -> the figures its build draws. The supercritical one draws all seven, at its own angles. The
#: others draw those whose code takes a path of its own in their regime; their other figures would draw the
#: same curves from other numbers, at about 2.5 s of CPU each. Subcritical: histories that stop where the
#: motion leaves the validity range (Figs. 5-7) and an unstable branch with a fold. No onset: mu without a root
#: (Fig. 4) and no branch at all (empty tables).
REGIME_FIGURES = {"supercritical_fighter": FIGURES,
                  "subcritical_fighter": ("fig5", "fig6", "fig7", "fig_bifurcation"),
                  "stable_fighter": ("fig4", "fig_bifurcation")}


def regime_targets(name):
    """What a test aircraft's build makes: everything of the default target (Snakefile, rule all) but the
    figures outside :data:`REGIME_FIGURES`."""
    res = f"results/{name}"
    return [f"{res}/summary.json", f"{res}/report/replication.md",
            *(f"{res}/eom/{r}/coefficients.{e}" for r in SMALL["readings"] for e in ("csv", "md")),
            *(f"{res}/analysis/{r}/{n}" for r in SMALL["readings"] for n in ("parameters.csv", "formulas.md")),
            *(path for n in REGIME_FIGURES[name] for path in figure_outputs(n, res).values())]


def _link_inputs(workdir):
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    for name in PIPELINE_INPUTS:
        if not (workdir / name).exists():
            (workdir / name).symlink_to(REPO_ROOT / name)
    return workdir


def _snakemake_command(workdir, targets, config_overrides=None, extra_args=()):
    # the targets first: --configfile takes every argument up to the next option
    cmd = [sys.executable, "-m", "snakemake", "-c2", "--directory", str(workdir), *targets]
    if config_overrides:
        overrides = Path(workdir) / "config_overrides.yaml"
        overrides.write_text(yaml.safe_dump(config_overrides))
        cmd += ["--configfile", str(overrides)]
    return [*cmd, *extra_args]


def _failure(proc, cmd):
    return (f"snakemake failed ({proc.returncode}): {' '.join(cmd)}\n"
            f"{proc.stdout[-3000:]}\n{proc.stderr[-5000:]}")


def run_snakemake(workdir, targets, config_overrides=None, extra_args=(), check=True):
    """Run the repository's pipeline with ``sys.executable -m snakemake -c2`` in ``workdir``.

    ``workdir`` (created if needed) links Snakefile, workflow/, config/ and data/ from the repository,
    so every relative path of the rules works and results/ is written inside it. ``config_overrides``
    (a nested dict) is written to a YAML file passed with ``--configfile``; Snakemake merges it over
    config/config.yaml. Returns the finished process; a failed run fails the calling test with the
    end of Snakemake's output (unless ``check`` is false).
    """
    workdir = _link_inputs(workdir)
    cmd = _snakemake_command(workdir, targets, config_overrides, extra_args)
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True)
    if check and proc.returncode != 0:
        pytest.fail(_failure(proc, cmd))
    return proc


def snapshot(directory):
    """{relative path: bytes} of every file under ``directory`` (to show that a run left them alone)."""
    directory = Path(directory)
    return {p.relative_to(directory): p.read_bytes() for p in sorted(directory.rglob("*")) if p.is_file()}


class Build:
    """One pipeline build, run by ``run_snakemake`` in a thread of its own.

    ``name`` is its folder tests/_output/<name>/, emptied first, unless ``after`` (another Build) names the
    build whose folder it shares: it then starts when that one has finished successfully, and first takes
    a snapshot of that build's results (``before``) for the test to compare with afterwards. ``nice``
    lowers the priority of Snakemake and its jobs (os.setpriority, inherited by every job it starts), so
    that builds nothing waits for early yield the cores to the default build and the unit tests.
    """

    def __init__(self, name, targets, config_overrides=None, after=None, nice=0, extra_args=()):
        self.name, self.targets, self.config_overrides, self.after = name, targets, config_overrides, after
        self.nice, self.extra_args = nice, tuple(extra_args)
        self.workdir = after.workdir if after else OUTPUT_DIR / name
        self.before = None
        self._thread, self._popen, self._proc, self._cmd, self._error = None, None, None, None, None
        self._stopped = False
        self._lock = threading.Lock()

    @property
    def started(self):
        return self._thread is not None

    def start(self):
        with self._lock:
            if self._thread is None:
                self._thread = threading.Thread(target=self._run, name=f"build {self.name}", daemon=True)
                self._thread.start()
        return self

    def _run(self):
        try:
            if self.after:
                if not self.after.finished_ok():
                    self._error = f"not started: the build {self.after.name} it follows failed"
                    return
                self.before = snapshot(self.workdir / DEFAULT)
            else:
                shutil.rmtree(self.workdir, ignore_errors=True)
            _link_inputs(self.workdir)
            self._cmd = _snakemake_command(self.workdir, self.targets, self.config_overrides, self.extra_args)
            with self._lock:
                if self._stopped:
                    self._error = "stopped at the end of the session"
                    return
                # a process group of its own, so that stop() reaches Snakemake's jobs as well; not a session of
                # its own, which the kernel's autogroup scheduling would give an equal share whatever its nice
                self._popen = subprocess.Popen(self._cmd, cwd=self.workdir, stdout=subprocess.PIPE,
                                               stderr=subprocess.PIPE, text=True, process_group=0)
                if self.nice:  # before Snakemake has parsed the workflow, let alone started a job
                    os.setpriority(os.PRIO_PROCESS, self._popen.pid, self.nice)
            out, err = self._popen.communicate()
            self._proc = subprocess.CompletedProcess(self._cmd, self._popen.returncode, out, err)
        except Exception as err:  # reported to the test that waits for the build
            self._error = f"{type(err).__name__}: {err}"

    def stop(self):
        """End the build if it still runs (the session ends without waiting for it), with its jobs."""
        with self._lock:
            self._stopped = True
            if self._popen is not None and self._popen.poll() is None:
                os.killpg(self._popen.pid, signal.SIGTERM)

    def finished_ok(self):
        """Wait for the build; True if Snakemake finished with status 0."""
        self.start()._thread.join()
        return self._error is None and self._proc.returncode == 0

    def wait(self):
        """The build's working directory once it has finished; a failed build fails the calling test."""
        if not self.finished_ok():
            pytest.fail(f"build {self.name}: {self._error}" if self._error else _failure(self._proc, self._cmd))
        return self.workdir

    @property
    def output(self):
        """What Snakemake printed (stdout and stderr) once the build has finished."""
        return self._proc.stdout + self._proc.stderr


#: Priority (nice) of the builds that run beside the critical path (the default build, then two test aircraft
#: in its folder, then the bad inputs there), which the unit tests run beside as well.
BACKGROUND_NICE = 10
PIPELINE = Build("pipeline", BUILD_TARGETS)


def _regime_build(folder, name, **kwargs):
    return Build(folder, regime_targets(name), {**SMALL, "aircraft": f"tests/data/{name}.txt"}, **kwargs)


#: The determinism test's second build: the supercritical test aircraft once more, from nothing, in a folder of
#: its own.
SUPERCRITICAL_TWIN = _regime_build("aircraft_supercritical_fighter_again", "supercritical_fighter",
                                   nice=BACKGROUND_NICE)
_FIRST = _regime_build("aircraft_supercritical_fighter", "supercritical_fighter", after=PIPELINE)
REGIME_BUILDS = {
    "supercritical_fighter": _FIRST,
    "subcritical_fighter": _regime_build("aircraft_subcritical_fighter", "subcritical_fighter", nice=BACKGROUND_NICE),
    "stable_fighter": _regime_build("aircraft_stable_fighter", "stable_fighter", after=_FIRST),
}
assert set(REGIME_BUILDS) == set(REGIME_AIRCRAFT)
#: The small configuration of the study builds: the paper's aircraft, reading R1, its limit-cycle angle given (so
#: that the studies need none of the default build's jobs), a map of 5 x 4 points in 3 jobs and 16 samples of
#: the data file's five uncertain numbers (112 variants) in 3 jobs.
STUDY_SMALL = {"readings": ["R1"], "reading": "R1",
               "study": {"limit_cycle_deg": 31.0, "map": {"points": 5, "alpha0_points": 4, "chunk_points": 2},
                         "uncertainty": {"samples": 16, "chunk_rows": 40}}}
#: The cluster-generic executor with the fake submit script, two jobs at a time (a remote executor needs
#: --jobs; -c2 stays the cores of each job), status checks every second instead of every 10 s.
CLUSTER_ARGS = ("--jobs", "2", "--executor", "cluster-generic", "--cluster-generic-submit-cmd",
                str(REPO_ROOT / "tests" / "cluster" / "submit.sh"), "--seconds-between-status-checks", "1")
STUDY_BUILDS = {"local": Build("study_local", ["study"], STUDY_SMALL, nice=BACKGROUND_NICE),
                "cluster": Build("study_cluster", ["study"], STUDY_SMALL, nice=BACKGROUND_NICE, extra_args=CLUSTER_ARGS)}
#: fixture -> the builds it waits for, in the order they are started.
BUILDS_OF = {"pipeline": [PIPELINE], "regime_builds": [PIPELINE, *REGIME_BUILDS.values()],
             "supercritical_twin": [SUPERCRITICAL_TWIN], "pipeline_idle": [PIPELINE],
             "study_builds": list(STUDY_BUILDS.values())}
#: fixture -> place in the run order (0: tests without a build; the others after them in this order).
STAGE = {"pipeline": 1, "pipeline_idle": 2, "regime_builds": 3, "supercritical_twin": 4, "study_builds": 5}


def _stage(item):
    return max((STAGE.get(f, 0) for f in getattr(item, "fixturenames", ())), default=0)


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(session, config, items):
    """Tests without a build first, then those waiting for one (stable: the order within each stays)."""
    items.sort(key=_stage)


def _start_builds(fixturenames):
    """Start every build that one of ``fixturenames`` needs (a build started already is left as it is)."""
    for fixture, builds in BUILDS_OF.items():
        if fixture in fixturenames:
            for build in builds:
                build.start()


#: Options that may still deselect a collected test (-k, -m, --deselect, --lf, --sw, --collect-only).
DESELECTING_OPTIONS = ("keyword", "markexpr", "deselect", "lf", "stepwise", "collectonly")


def pytest_itemcollected(item):
    """Start the builds a test needs as soon as it is collected, while pytest collects the other modules (about
    4 s of imports on one core), unless an option may still deselect it: then they wait for the end of
    collection."""
    if not any(getattr(item.config.option, name, None) for name in DESELECTING_OPTIONS):
        _start_builds(getattr(item, "fixturenames", ()))


def pytest_collection_finish(session):
    """Start every build a selected test needs (the default build first) that has not started yet."""
    if session.config.option.collectonly:
        return
    _start_builds({f for item in session.items for f in getattr(item, "fixturenames", ())})


def pytest_sessionfinish(session):
    """A build nobody waited for (a failure with -x, an interrupt) is stopped, not left running."""
    for build in (PIPELINE, *REGIME_BUILDS.values(), SUPERCRITICAL_TWIN, *STUDY_BUILDS.values()):
        build.stop()


@pytest.fixture(scope="session")
def repo_root():
    return REPO_ROOT


@pytest.fixture(scope="session")
def output_dir():
    """tests/_output/ (git-ignored): pipeline builds, regenerated figures, diff images."""
    OUTPUT_DIR.mkdir(parents=True, exist_ok=True)
    return OUTPUT_DIR


@pytest.fixture(scope="session")
def pipeline():
    """The working directory of one full build of the default aircraft (every figure, summary, report)."""
    return PIPELINE.wait()


@pytest.fixture(scope="session")
def regime_builds(pipeline):
    """{test aircraft: its results folder} once each is built with :data:`SMALL`; the supercritical and the
    stable one are built in the default build's working directory, whose results must come out of them
    untouched."""
    for build in REGIME_BUILDS.values():
        build.wait()
    first = next(iter(REGIME_BUILDS.values()))
    assert snapshot(pipeline / DEFAULT) == first.before, \
        "a test aircraft's build changed the default aircraft's results"
    return {name: build.workdir / "results" / name for name, build in REGIME_BUILDS.items()}


@pytest.fixture(scope="session")
def supercritical_twin():
    """The working directory of the second clean build of the first test aircraft (:data:`SUPERCRITICAL_TWIN`)."""
    return SUPERCRITICAL_TWIN.wait()


@pytest.fixture(scope="session")
def study_builds():
    """{"local": working directory, "cluster": working directory} of the two study builds
    (:data:`STUDY_BUILDS`), and the cluster build's Snakemake output under "cluster_output"."""
    out = {name: build.wait() for name, build in STUDY_BUILDS.items()}
    return {**out, "cluster_output": STUDY_BUILDS["cluster"].output}


@pytest.fixture(scope="session")
def pipeline_idle(pipeline):
    """The default build's working directory once no build runs in it any more."""
    for build in REGIME_BUILDS.values():
        if build.started and build.workdir == pipeline:
            build.finished_ok()  # its failure is reported by regime_builds
    return pipeline


@pytest.fixture(scope="session")
def appendix():
    """The paper's aircraft per reading, built on first use: ``appendix("R1")`` has ``ac`` (parsed data
    file), ``cubic`` (Eq. 8), ``full`` (the full model), ``predictor`` (wingrock.predict.Predictor),
    ``linear`` (its Linearisation) and ``hopf`` (the eigenvalue onset in the validity range, deg). Shared by
    every module that checks these objects: do not modify them."""
    from wingrock import aircraft, eom, predict

    cache = {}

    def get(reading):
        if reading not in cache:
            ac = aircraft.parse(DATA, reading)
            cubic = eom.derive_cubic(ac)
            predictor = predict.Predictor(ac, cubic)
            linear = predictor.linear
            cache[reading] = SimpleNamespace(
                ac=ac, cubic=cubic, full=eom.full_model(ac), predictor=predictor, linear=linear,
                hopf=linear.onset(ac.validity["alpha0_min"], ac.validity["alpha0_max"]))
        return cache[reading]

    return get


@pytest.fixture(scope="session")
def bench_rhs():
    """benchmarks/bench_rhs.py as a module (its seeded cubic test field)."""
    spec = importlib.util.spec_from_file_location("bench_rhs", REPO_ROOT / "benchmarks" / "bench_rhs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
