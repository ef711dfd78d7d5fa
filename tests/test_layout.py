"""The package's layout: subpackages by stage, a curated lazy top-level API, ``__all__`` in every module that
exports, and the rules' source inputs following the nested modules (relative paths)."""

import ast
import importlib
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import wingrock
from wingrock import pipeline

PACKAGE = Path(wingrock.__file__).parent
#: The stages from the bottom up: a module may import its own stage and those below it, never one above.
LAYERS = (
    "errors",
    "files",
    "inputs",
    "reduction",
    "model",
    "paper",
    "theory",
    "numerics",
    "studies",
    "outputs",
    "jsbsim",
    "pipeline",
)
#: The subpackages among them (the others are single modules).
STAGES = tuple(s for s in LAYERS if (PACKAGE / s).is_dir())
MODULES = sorted(
    "wingrock." + ".".join(p.relative_to(PACKAGE).with_suffix("").parts)
    for p in PACKAGE.rglob("*.py")
    if p.name != "__init__.py"
)


def test_the_package_is_grouped_by_stage():
    assert sorted(p.name for p in PACKAGE.iterdir() if p.is_dir() and (p / "__init__.py").exists()) == sorted(STAGES)
    assert sorted(p.name for p in PACKAGE.glob("*.py")) == ["__init__.py", "errors.py", "files.py", "pipeline.py"]
    assert {p.name.removesuffix(".py") for p in PACKAGE.iterdir() if p.name != "__init__.py"} >= set(LAYERS)


def _stage(path):
    """The layer of a module of the package (its subpackage, or itself at the top level)."""
    return path.relative_to(PACKAGE).parts[0].removesuffix(".py")


def test_no_module_imports_a_stage_above_its_own():
    """The layers, import-linter's idea: each module imports (anywhere in it, functions included) only modules of
    its own stage and of the stages below, so that the stages form no cycle."""
    rank = {s: i for i, s in enumerate(LAYERS)}
    upward = [
        f"{path.relative_to(PACKAGE)} ({_stage(path)}) imports wingrock.{module}"
        for path in sorted(PACKAGE.rglob("*.py"))
        if path.name != "__init__.py" or path.parent != PACKAGE
        for module in sorted(pipeline._imports(path))
        if rank[module.split(".")[0]] > rank[_stage(path)]
    ]
    assert upward == []


def test_the_layers_test_sees_an_upward_import(tmp_path, monkeypatch):
    """The check above on a stand-in package: a model module importing the paper's stage is reported."""
    fake = tmp_path / "wingrock"
    (fake / "model").mkdir(parents=True)
    (fake / "paper").mkdir()
    (fake / "paper" / "regime.py").write_text("X = 1\n")
    (fake / "model" / "eom.py").write_text("def f():\n    from wingrock.paper.regime import X\n    return X\n")
    monkeypatch.setattr(pipeline, "PACKAGE_DIR", fake)
    pipeline._imports.cache_clear()
    try:
        found = pipeline._imports(fake / "model" / "eom.py")
    finally:
        pipeline._imports.cache_clear()
    assert found == {"paper.regime"} and LAYERS.index("paper") > LAYERS.index("model")


@pytest.mark.parametrize("stage", STAGES)
def test_a_stage_imports_nothing_on_its_own(stage):
    """A subpackage's ``__init__`` holds a docstring only, so a step pays only for the modules it uses."""
    tree = ast.parse((PACKAGE / stage / "__init__.py").read_text())
    assert len(tree.body) == 1 and isinstance(tree.body[0], ast.Expr) and ast.get_docstring(tree)


@pytest.mark.build
def test_import_wingrock_loads_no_numerics():
    out = subprocess.run(
        [
            sys.executable,
            "-c",
            "import sys, wingrock; print(sorted(m for m in sys.modules if "
            "m.split('.')[0] in ('numpy', 'sympy', 'scipy', 'matplotlib') or m.startswith('wingrock.')))",
        ],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert out.strip() == "[]"


def test_the_top_level_names_are_the_modules_own():
    for name in wingrock.__all__:
        obj = getattr(wingrock, name)
        assert getattr(importlib.import_module(wingrock._API[name]), name) is obj
    with pytest.raises(AttributeError, match="no attribute 'eom'"):
        wingrock.eom  # noqa: B018 - the modules are reached through their stage, not the top level


@pytest.mark.parametrize("name", MODULES)
def test_every_module_declares_what_it_exports(name):
    module = importlib.import_module(name)
    assert isinstance(module.__all__, list | tuple) and module.__all__, name
    missing = [n for n in module.__all__ if not hasattr(module, n)]
    assert not missing, f"{name}.__all__ names {missing}"


def test_the_rules_list_nested_modules_by_relative_path():
    files = pipeline.source_files("workflow/scripts/analyse_theory.py")
    assert all(not os.path.isabs(f) and Path(f).is_file() for f in files)
    # imported by the script, and through it (higher_order imports the engine): both levels are followed
    assert {os.path.relpath(PACKAGE / m) for m in ("theory/higher_order.py", "reduction/normal_form.py")} <= set(files)
    assert pipeline.source_files("outputs.figures") == sorted(
        os.path.relpath(PACKAGE / p)
        for p in ("outputs/figures.py", "files.py", "paper/analytic.py", "paper/pitchfork.py", "reduction/orders.py")
    )
    with pytest.raises(ValueError, match="no module wingrock.figures"):
        pipeline.source_files("figures")


def _imports_of_the_whole_tree(path):
    """The wingrock modules a file imports, from the AST of the whole file (what pipeline._imports finds from
    its import statements alone)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and (node.module or "").startswith("wingrock"):
            base = node.module.removeprefix("wingrock").lstrip(".")
            found |= {base, *(f"{base}.{a.name}".lstrip(".") for a in node.names)}
        elif isinstance(node, ast.Import):
            found |= {a.name.removeprefix("wingrock.") for a in node.names if a.name.startswith("wingrock.")}
    return {m for m in found if (PACKAGE / Path(*m.split("."))).with_suffix(".py").is_file()}


def test_the_imports_found_from_the_statements_are_those_of_the_whole_syntax_tree(tmp_path):
    root = PACKAGE.parents[1]
    files = [*PACKAGE.rglob("*.py"), *(root / "workflow" / "scripts").glob("*.py")]
    assert len(files) > 90
    for path in files:
        assert pipeline._imports(path) == _imports_of_the_whole_tree(path), path
    # a docstring that only looks like an import, a parenthesised list over lines, an import inside a function
    odd = tmp_path / "odd.py"
    odd.write_text(
        '"""Usage:\n\n    from wingrock is a package\n"""\n'
        "from wingrock.model import (\n    eom,\n    linear,  # the Dutch roll\n)\n\n\ndef f():\n"
        "    import wingrock.files\n"
    )
    expected = {"model.eom", "model.linear", "files"}  # "model" is a package, no file of its own
    assert pipeline._imports(odd) == _imports_of_the_whole_tree(odd) == expected


@pytest.mark.build
def test_snakemake_lint_asks_only_for_conda():
    """``snakemake --lint`` is clean but for its advice of a conda environment per rule: these machines have
    no conda, and every rule runs in the one pinned environment of environment.txt."""
    root = PACKAGE.parents[1]
    run = subprocess.run([sys.executable, "-m", "snakemake", "--lint", "-n"], cwd=root, capture_output=True, text=True)
    lints = {
        line.strip().removeprefix("* ").rstrip(":")
        for line in (run.stdout + run.stderr).splitlines()
        if line.strip().startswith("* ")
    }
    assert lints == {"Specify a conda environment or container for each rule."}, run.stdout[-3000:]


def test_the_distribution_holds_every_module_and_declares_what_they_import():
    """``pip install .`` gives a working package: setuptools' package discovery of pyproject.toml finds every
    stage, and the declared dependencies cover every third-party package the modules import."""
    import tomllib

    from setuptools import find_packages

    root = PACKAGE.parents[1]
    project = tomllib.loads((root / "pyproject.toml").read_text())
    where = project["tool"]["setuptools"]["packages"]["find"]["where"]
    assert sorted(find_packages(str(root / where[0]))) == sorted(["wingrock", *(f"wingrock.{s}" for s in STAGES)])
    required = {re.split(r"[<>=!~ \[]", d)[0].lower() for d in project["project"]["dependencies"]}
    imported = set()
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                imported |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                imported.add(node.module.split(".")[0])
    distribution = {"yaml": "pyyaml", "traitlets": "ipykernel"}  # traitlets comes with the Jupyter kernel
    third_party = {m for m in imported - set(sys.stdlib_module_names) if m not in ("wingrock", "__future__")}
    assert {distribution.get(m, m) for m in third_party} <= required, third_party
