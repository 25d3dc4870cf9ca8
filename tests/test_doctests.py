"""Every docstring example under tabula/ runs and prints what it says (examples needing WordNet included)."""

from __future__ import annotations

import doctest
import importlib

import pytest

from conftest import REPO

# Modules whose examples fail today, each with the reason; the lead fixes them (in files this change does not
# own) and empties the list. A module listed here that passes makes the test fail, so the list cannot go stale.
KNOWN_FAILURES: dict[str, str] = {
}

MODULES = sorted(
    ".".join(path.relative_to(REPO).with_suffix("").parts).removesuffix(".__init__")
    for path in (REPO / "tabula").rglob("*.py")
)


def _run(module_name: str) -> doctest.TestResults:
    """Run the module's docstring examples (cwd: the source tree, so examples may name examples/...)."""
    module = importlib.import_module(module_name)
    runner = doctest.DocTestRunner()
    for test in doctest.DocTestFinder(exclude_empty=True).find(module, module_name):
        runner.run(test)
    return runner.summarize(verbose=False)


def test_modules_are_found():
    assert "tabula.session" in MODULES and "tabula" in MODULES and "tabula.model.schema" in MODULES


@pytest.mark.parametrize("module_name", MODULES)
def test_docstring_examples_run(module_name: str, monkeypatch):
    monkeypatch.chdir(REPO)
    result = _run(module_name)
    if module_name in KNOWN_FAILURES:
        assert result.failed > 0, f"{module_name} passes now: remove it from KNOWN_FAILURES"
    else:
        assert result.failed == 0, f"{module_name}: {result.failed} of {result.attempted} examples failed"


def test_known_failures_name_real_modules():
    assert set(KNOWN_FAILURES) <= set(MODULES)
