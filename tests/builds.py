"""The pipeline builds of the test session: what each builds, and when it runs.

To test the default aircraft's results, request the session fixture ``pipeline`` (tests/conftest.py): it
returns the working directory of one full build (Snakemake's ``-c2``, the repository's Snakefile and
config/config.yaml, every figure, summary and report of :data:`BUILD_TARGETS`), whose results are under
``pipeline / DEFAULT``::

    import json

    from builds import DEFAULT

    def test_summary_names_the_aircraft(pipeline):
        summary = json.loads((pipeline / DEFAULT / "summary.json").read_text())

Nothing else is needed: the build starts in the background as soon as collection meets the test, the test is
run after every test that needs no build, and a failed build fails it with the end of Snakemake's output. The
other build fixtures:

* ``regime_builds``: the test aircraft of tests/data/ (:data:`REGIME_AIRCRAFT`) with a small configuration
  (:data:`SMALL`), each drawing the figures of :data:`REGIME_FIGURES`: the supercritical and then the stable
  one in the default build's folder after it (the fixture checks that the default aircraft's results come
  out of them untouched), the subcritical one in its own;
* ``supercritical_twin``: a second clean build of the supercritical test aircraft, the same targets and
  configuration in a folder of its own (the determinism test);
* ``pipeline_idle``: the default build's folder once every build in it has finished (for tests that run
  Snakemake there themselves, with :func:`run_snakemake`);
* ``jsbsim_build``: the JSBSim F-16 (target ``jsbsim``) with a small configuration (:data:`JSBSIM_SMALL`), in
  a folder of its own;
* ``study_builds``: the parameter studies of the paper's aircraft with a small configuration
  (:data:`STUDY_SMALL`), once with the local executor and once through snakemake-executor-plugin-cluster-generic
  with a submit script that starts every job as a separate local process (tests/cluster/submit.sh), each in a
  folder of its own.

Each build is a :class:`Build` in tests/_output/<name>/ (git-ignored), whose working directory links the
repository's read-only inputs (:data:`PIPELINE_INPUTS`). To add one: define the :class:`Build` here, list it
in :data:`ALL`, give the fixture that waits for it its builds in :data:`BUILDS_OF` and its place in the run
order in :data:`STAGE`, and write that fixture in tests/conftest.py (``return MY_BUILD.wait()``).

Scheduling (the hooks of tests/conftest.py call :func:`start`, :func:`stage` and :func:`stop_all`). A build
starts when the first selected test that needs it is collected, or at the end of collection if an option may
still deselect tests (:data:`DESELECTING_OPTIONS`), so that the builds run while the unit tests run; a
selection without build fixtures (``pytest tests/test_mts.py``) starts none. The tests that need a build run
after the others, in the order of :data:`STAGE`. The builds that nothing waits for early (the twin, the
subcritical test aircraft and the studies, in folders of their own) run at lower priority
(:data:`BACKGROUND_NICE`), so that the default build, the two test aircraft after it, the bad inputs there
and the unit tests get the cores first. Each build is a process group of the test session, not a session of
its own: the kernel's autogroup scheduling shares the CPU equally between sessions whatever their nice. The
DOP853 port (compiled eagerly, cache=True) is compiled into numba's cache when collection imports the test
modules that use it, normally ahead of the builds' first simulation jobs, so that the builds side by side do
not each compile it cold. The suite runs in one process: pytest-xdist would duplicate the session's builds
per worker unless they were coordinated through files, and on a 2-core machine its workers make even the unit
tests alone slower, at more CPU.
"""

import os
import shutil
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pytest
import yaml

from wingrock.outputs.notebooks import figure_outputs

#: The repository (the parent of tests/).
REPO_ROOT = Path(__file__).resolve().parents[1]
#: tests/_output/ (git-ignored): the builds' working directories, regenerated figures, diff images.
OUTPUT_DIR = REPO_ROOT / "tests" / "_output"
#: The paper's data file (the default aircraft).
DATA = REPO_ROOT / "data" / "generic_fighter.txt"
#: Read-only inputs a pipeline run needs, linked into each Snakemake working directory.
PIPELINE_INPUTS = ("Snakefile", "workflow", "config", "data", "tests")
#: The default aircraft's results folder, relative to a build's working directory.
DEFAULT = "results/generic_fighter"
#: The figures of the default build (each with its baseline in tests/baseline/).
FIGURES = ("fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig_bifurcation", "fig_threshold", "fig_sensitivity")
#: Everything a reader compares for the default aircraft: figures, their data, executed notebooks, the summary
#: and the report.
BUILD_TARGETS = [
    *(path for n in FIGURES for path in figure_outputs(n, DEFAULT).values()),
    f"{DEFAULT}/summary.json",
    f"{DEFAULT}/report/replication.md",
]
#: The small configuration of the test aircraft builds (merged over config/config.yaml): one reading, 100 s
#: simulations, a coarse alpha0 grid, no sweep, the orders of the theory at 8 branch points.
SMALL = {
    "readings": ["R1"],
    "reading": "R1",
    "alpha0_grid": {"points": 41},
    "simulation": {"t_end_s": 100.0, "window_s": 20.0},
    "continuation": {"sweep_deg": []},
    "theory": {"branch_points": 8},
}
#: test aircraft (tests/data/<name>.txt) -> its regime (each file's header says which term was changed to get it).
REGIME_AIRCRAFT = {
    "supercritical_fighter": "supercritical",
    "subcritical_fighter": "subcritical",
    "stable_fighter": "no_onset",
}
#: test aircraft -> the figures its build draws. The supercritical one draws all seven, at its own angles. The
#: others draw those whose code takes a path of its own in their regime; their other figures would draw the
#: same curves from other numbers. Subcritical: histories that stop where the motion leaves the validity range
#: (Figs. 5-7) and an unstable branch with a fold. No onset: mu without a root (Fig. 4) and no branch at all
#: (empty tables).
REGIME_FIGURES = {
    "supercritical_fighter": FIGURES,
    "subcritical_fighter": ("fig5", "fig6", "fig7", "fig_bifurcation", "fig_threshold"),
    "stable_fighter": ("fig4", "fig_bifurcation"),
}
#: The small configuration of the study builds: the paper's aircraft, reading R1, its limit-cycle angle given (so
#: that the studies need none of the default build's jobs), a map of 5 x 4 points in 3 jobs and 16 samples of
#: the data file's five uncertain numbers (112 variants) in 3 jobs.
STUDY_SMALL = {
    "readings": ["R1"],
    "reading": "R1",
    "study": {
        "limit_cycle_deg": 31.0,
        "map": {"points": 5, "alpha0_points": 4, "chunk_points": 2},
        "uncertainty": {"samples": 16, "chunk_rows": 40},
    },
}
#: The small configuration of the JSBSim build: the F-16 trimmed every 2 deg from 30 to 46 deg (both Hopf points
#: inside), open-loop simulations of 150 s at 38 deg (with the project's frames) and 40 deg (the sweep).
JSBSIM_SMALL = {
    "jsbsim": {
        "alpha0_deg": {"start": 30, "stop": 46, "step": 2},
        "simulate_deg": [38],
        "sweep_angles_deg": {"start": 38, "stop": 40, "step": 2},
        "simulation": {"t_end_s": 150, "window_s": 60},
    }
}
#: The cluster-generic executor with the fake submit script, two jobs at a time (a remote executor needs
#: --jobs; -c2 stays the cores of each job), status checks every second.
CLUSTER_ARGS = (
    "--jobs",
    "2",
    "--executor",
    "cluster-generic",
    "--cluster-generic-submit-cmd",
    str(REPO_ROOT / "tests" / "cluster" / "submit.sh"),
    "--seconds-between-status-checks",
    "1",
)
#: Priority (nice) of the builds that run beside the critical path (the default build, then two test aircraft
#: in its folder, then the bad inputs there), which the unit tests run beside as well.
BACKGROUND_NICE = 10
#: Options that may still deselect a collected test (-k, -m, --deselect, --lf, --sw, --collect-only).
DESELECTING_OPTIONS = ("keyword", "markexpr", "deselect", "lf", "stepwise", "collectonly")


def regime_targets(name):
    """What a test aircraft's build makes: everything of the default target (Snakefile, rule all) but the
    figures outside :data:`REGIME_FIGURES`."""
    res = f"results/{name}"
    return [
        f"{res}/summary.json",
        f"{res}/report/replication.md",
        *(f"{res}/eom/{r}/coefficients.{e}" for r in SMALL["readings"] for e in ("csv", "md")),
        *(f"{res}/analysis/{r}/{n}" for r in SMALL["readings"] for n in ("parameters.csv", "formulas.md")),
        *(path for n in REGIME_FIGURES[name] for path in figure_outputs(n, res).values()),
    ]


def link_inputs(workdir):
    """Create ``workdir`` (if needed) and link :data:`PIPELINE_INPUTS` from the repository into it, so that every
    relative path of the rules works there and results/ is written inside it; returns it as a Path."""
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
    return f"snakemake failed ({proc.returncode}): {' '.join(cmd)}\n{proc.stdout[-3000:]}\n{proc.stderr[-5000:]}"


def run_snakemake(workdir, targets, config_overrides=None, extra_args=(), check=True):
    """Run the repository's pipeline with ``sys.executable -m snakemake -c2`` in ``workdir``, in the foreground.

    ``workdir`` is prepared by :func:`link_inputs`. ``config_overrides`` (a nested dict) is written to a YAML
    file passed with ``--configfile``; Snakemake merges it over config/config.yaml. Returns the finished
    process; a failed run fails the calling test with the end of Snakemake's output (unless ``check`` is false).
    """
    workdir = link_inputs(workdir)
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
    """One pipeline build in the background: Snakemake as in :func:`run_snakemake`, watched by a thread of its own.

    ``name`` is its folder tests/_output/<name>/, emptied first, unless ``after`` (another Build) names the
    build whose folder it shares: it then starts when that one has finished successfully, and first takes
    a snapshot of that build's default results (``before``) for the test to compare with afterwards. ``nice``
    lowers the priority of Snakemake and its jobs (os.setpriority, inherited by every job it starts), so
    that builds nothing waits for early yield the cores to the default build and the unit tests.
    ``extra_args`` are appended to Snakemake's command line.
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
        """True once :meth:`start` has been called."""
        return self._thread is not None

    def start(self):
        """Start the build in the background unless it has started already; returns the build."""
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
            link_inputs(self.workdir)
            self._cmd = _snakemake_command(self.workdir, self.targets, self.config_overrides, self.extra_args)
            with self._lock:
                if self._stopped:
                    self._error = "stopped at the end of the session"
                    return
                # a process group of its own, so that stop() reaches Snakemake's jobs as well; not a session of
                # its own, which the kernel's autogroup scheduling would give an equal share whatever its nice
                self._popen = subprocess.Popen(
                    self._cmd,
                    cwd=self.workdir,
                    stdout=subprocess.PIPE,
                    stderr=subprocess.PIPE,
                    text=True,
                    process_group=0,
                )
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
        """Wait for the build (starting it if needed); True if Snakemake finished with status 0."""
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


def _regime_build(folder, name, **kwargs):
    return Build(folder, regime_targets(name), {**SMALL, "aircraft": f"tests/data/{name}.txt"}, **kwargs)


#: The default aircraft, every figure, summary and report (fixture ``pipeline``).
PIPELINE = Build("pipeline", BUILD_TARGETS)
#: The determinism test's second build: the supercritical test aircraft once more, from nothing, in a folder of
#: its own (fixture ``supercritical_twin``).
SUPERCRITICAL_TWIN = _regime_build(
    "aircraft_supercritical_fighter_again", "supercritical_fighter", nice=BACKGROUND_NICE
)
_FIRST = _regime_build("aircraft_supercritical_fighter", "supercritical_fighter", after=PIPELINE)
#: test aircraft -> its build (fixture ``regime_builds``): the supercritical and then the stable one in the
#: default build's folder after it, the subcritical one in its own.
REGIME_BUILDS = {
    "supercritical_fighter": _FIRST,
    "subcritical_fighter": _regime_build("aircraft_subcritical_fighter", "subcritical_fighter", nice=BACKGROUND_NICE),
    "stable_fighter": _regime_build("aircraft_stable_fighter", "stable_fighter", after=_FIRST),
}
assert set(REGIME_BUILDS) == set(REGIME_AIRCRAFT)
#: "local" / "cluster" -> the study build with that executor (fixture ``study_builds``).
STUDY_BUILDS = {
    "local": Build("study_local", ["study"], STUDY_SMALL, nice=BACKGROUND_NICE),
    "cluster": Build("study_cluster", ["study"], STUDY_SMALL, nice=BACKGROUND_NICE, extra_args=CLUSTER_ARGS),
}
#: The JSBSim F-16 with :data:`JSBSIM_SMALL` (fixture ``jsbsim_build``).
JSBSIM_BUILD = Build("jsbsim", ["jsbsim"], JSBSIM_SMALL, nice=BACKGROUND_NICE)
#: Every build of the session (stopped at its end by :func:`stop_all`).
ALL = (PIPELINE, *REGIME_BUILDS.values(), SUPERCRITICAL_TWIN, *STUDY_BUILDS.values(), JSBSIM_BUILD)
#: fixture -> the builds it waits for, in the order they are started.
BUILDS_OF = {
    "pipeline": [PIPELINE],
    "regime_builds": [PIPELINE, *REGIME_BUILDS.values()],
    "supercritical_twin": [SUPERCRITICAL_TWIN],
    "pipeline_idle": [PIPELINE],
    "study_builds": list(STUDY_BUILDS.values()),
    "jsbsim_build": [JSBSIM_BUILD],
}
#: fixture -> place in the run order (0: tests without a build; the others after them in this order).
STAGE = {
    "pipeline": 1,
    "pipeline_idle": 2,
    "regime_builds": 3,
    "supercritical_twin": 4,
    "study_builds": 5,
    "jsbsim_build": 6,
}


def stage(fixturenames):
    """A test's place in the run order: the latest :data:`STAGE` of its fixtures (0 if it needs no build)."""
    return max((STAGE.get(f, 0) for f in fixturenames), default=0)


def start(fixturenames):
    """Start every build that one of ``fixturenames`` needs (:data:`BUILDS_OF`; a build started already is left
    as it is)."""
    for fixture, builds in BUILDS_OF.items():
        if fixture in fixturenames:
            for build in builds:
                build.start()


def stop_all():
    """Stop every build that still runs (:meth:`Build.stop`), so that none outlives the session."""
    for build in ALL:
        build.stop()
