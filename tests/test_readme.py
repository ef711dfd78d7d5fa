"""The README and the documents: short, every link to a file or heading the repository has, every Python snippet
run with the numbers its last line's comment states, and the results at a glance those of the default build's
summary (wingrock.outputs.glance)."""

import json
import re
from pathlib import Path

import pytest
from builds import DEFAULT

from wingrock.outputs import glance

REPO_ROOT = Path(__file__).resolve().parents[1]
README = REPO_ROOT / "README.md"
#: The documents a reader is sent to: the README, docs/ and the configuration's.
DOCUMENTS = [README, *sorted((REPO_ROOT / "docs").glob("*.md")), REPO_ROOT / "config" / "README.md"]
#: The README's length a newcomer reads in five minutes.
MAX_README_LINES = 200
_SNIPPET = re.compile(r"^```python\n(.*?)^```", re.S | re.M)
_LINK = re.compile(r"\]\(([^)\s]+)\)")
_NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


def snippets():
    """(document, line, code) of every Python snippet of the documents."""
    out = []
    for path in DOCUMENTS:
        text = path.read_text()
        for m in _SNIPPET.finditer(text):
            line = text[: m.start()].count("\n") + 2
            out.append(pytest.param(path, line, m.group(1), id=f"{path.name}:{line}"))
    return out


def _slug(heading: str) -> str:
    """GitHub's anchor of a Markdown heading."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def _headings(path: Path) -> set[str]:
    return {_slug(line.lstrip("#")) for line in path.read_text().splitlines() if line.startswith("#")}


def test_the_readme_is_short():
    assert len(README.read_text().splitlines()) <= MAX_README_LINES


@pytest.mark.parametrize("path", DOCUMENTS, ids=lambda p: str(p.relative_to(REPO_ROOT)))
def test_every_link_names_a_file_or_heading_the_repository_has(path):
    for target in _LINK.findall(path.read_text()):
        if "://" in target or target.startswith("mailto:"):
            continue
        name, _, anchor = target.partition("#")
        file = (path.parent / name).resolve() if name else path
        assert file.exists(), f"{path.name}: {target} names no file"
        if anchor and file.suffix == ".md":
            assert anchor in _headings(file), f"{path.name}: {target} names no heading of {file.name}"


def _values(value):
    """The numbers of a snippet's last value, in order (a tuple's items, nested one level)."""
    items = value if isinstance(value, tuple | list) else (value,)
    out = []
    for item in items:
        if isinstance(item, bool):
            continue
        if isinstance(item, int | float):
            out.append(item)
        elif hasattr(item, "__float__") and not hasattr(item, "__len__"):
            out.append(float(item))
    return out


@pytest.mark.parametrize("path, line, code", snippets())
def test_every_python_snippet_runs_and_gives_the_numbers_it_states(path, line, code, monkeypatch):
    """Each snippet runs from the repository's root; where its last line is an expression with a comment, the
    comment's numbers are the expression's, to the digits they are given with."""
    monkeypatch.chdir(REPO_ROOT)
    lines = code.rstrip("\n").split("\n")
    *body, last = lines
    expression, _, comment = last.partition("  # ")
    namespace = {}
    exec(compile("\n".join(body), f"{path.name}:{line}", "exec"), namespace)  # noqa: S102 - the documents' code
    value = eval(expression, namespace) if comment else exec(last, namespace)  # noqa: S307
    stated = _NUMBER.findall(comment)
    got = _values(value)
    assert len(got) >= len(stated), (expression, value, comment)
    for text, number in zip(stated, got):
        digits = len(text.split(".")[1]) if "." in text and "e" not in text else 0
        assert abs(number - float(text)) <= 0.5 * 10.0**-digits * (1 + 1e-9), (expression, number, text)


def test_the_glance_section_is_rewritten_between_its_markers_alone():
    summary = {
        "reading": "R9",
        "angles": {"stable_deg": None, "unstable_deg": None, "limit_cycle_deg": None},
        "cases": {},
        "onset_deg": {"eigenvalue": None, "mts_mu": None, "continuation": None},
    }
    text = f"before\n{glance.BEGIN}\nold\n{glance.END}\nafter\n"
    once = glance.rewrite(text, summary)
    assert once.startswith(f"before\n{glance.BEGIN}\n") and once.endswith(f"\n{glance.END}\nafter\n")
    assert "old" not in once and "| wing-rock onset |  | none |" in once and "ours (R9)" in once
    assert glance.rewrite(once, summary) == once


def test_the_readmes_results_at_a_glance_are_the_default_builds(pipeline):
    summary = json.loads((pipeline / DEFAULT / "summary.json").read_text())
    text = README.read_text()
    assert glance.rewrite(text, summary) == text, "rerun: python -m wingrock.outputs.glance <summary.json> README.md"
