"""mutation/run.py's bookkeeping: how a mutant's name gives its function, how a diff gives the lines it changes,
and that the repository's triage file is well formed (each entry with a reason). The mutation run itself is
outside the suite (mutation/README.md)."""

import importlib.util

import pytest
from builds import REPO_ROOT

spec = importlib.util.spec_from_file_location("mutation_run", REPO_ROOT / "mutation" / "run.py")
run = importlib.util.module_from_spec(spec)
spec.loader.exec_module(run)


@pytest.mark.parametrize(
    ("name", "function"),
    [
        ("wingrock.model.regime.x_classify__mutmut_12", "wingrock.model.regime.classify"),
        ("wingrock.studies.ensemble.xǁEnsembleǁ_tables__mutmut_3", "wingrock.studies.ensemble.Ensemble._tables"),
        ("wingrock.numerics.codegen.x__discard__mutmut_7", "wingrock.numerics.codegen._discard"),
    ],
)
def test_a_mutants_function(name, function):
    assert run.function_of(name) == function


def test_the_lines_a_diff_removes_and_adds():
    diff = "--- src/a.py\n+++ src/a.py\n@@ -1,3 +1,3 @@\n     x = 1\n-    if a < b:\n+    if a <= b:\n     y = 2\n"
    assert run.change_of(diff) == (("if a < b:",), ("if a <= b:",))


def test_the_triage_file_is_well_formed_and_gives_a_reason_for_every_entry():
    triage = run.load_triage()
    assert triage and all(why.strip() for why in triage.values())
    assert all(function.startswith("wingrock.") and (removed or added) for function, removed, added in triage)


def test_an_entry_without_a_reason_is_refused(tmp_path):
    bad = tmp_path / "triage.toml"
    bad.write_text('[[equivalent]]\nfunction = "wingrock.x.f"\nremoved = "a"\nadded = "b"\nwhy = " "\n')
    with pytest.raises(SystemExit, match="equivalent entry 1: needs function, removed, added and a reason"):
        run.load_triage(bad)
