"""The original suite: every public reference case prints exactly its oracle (golden files).

The golden files in ``golden/reference/`` are the oracles themselves (copied from the reference
suite): on every public case Tabula's semantics gives the same program as the original system,
including the ``*_error`` cases, where the original did what its semantics says and not what the
user meant (the paper's section on synthesizer reliability), so we match them too.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from problems import REFERENCE_CASES, reference_hints

from tabula.model.load import load_case
from tabula.program.legacy import render_legacy
from tabula.session import Session
from tabula.synthesis import Status, evaluate

GOLDEN = Path(__file__).parent / "golden" / "reference"
SHARED = Path(__file__).resolve().parents[2] / "shared" / "reference"
ORACLES = SHARED / "oracles"
IDS = [p.stem for p in REFERENCE_CASES]


@pytest.fixture(scope="module", params=REFERENCE_CASES, ids=IDS)
def case_session(request) -> tuple[str, Session]:
    return request.param.stem, Session.from_case(load_case(request.param), hints=reference_hints)


def test_suite_is_present():
    assert len(REFERENCE_CASES) == 26
    assert sorted(p.stem for p in GOLDEN.glob("*.txt")) == sorted(IDS)


def test_prints_oracle_exactly(case_session):
    name, session = case_session
    golden = (GOLDEN / f"{name}.txt").read_text(encoding="utf-8")
    assert render_legacy(session.program) == golden


def test_every_recording_optimal_and_admissible(case_session):
    _, session = case_session
    assert len(session.outcomes) == len(session.recordings)
    for o in session.outcomes:
        assert o.result.status is Status.optimal, o.result.reason
        report = evaluate(o.problem, o.result.trace)
        assert report.admissible, report.violations
        assert report.cost == o.result.cost


@pytest.mark.parametrize("name", IDS)
def test_golden_files_and_cases_are_the_reference_suite(name):
    if not ORACLES.is_dir():
        pytest.skip("../shared/reference is not next to the clone: nothing to compare the copies with")
    assert (GOLDEN / f"{name}.txt").read_bytes() == (ORACLES / f"{name}.txt").read_bytes()
    here = Path(__file__).parent / "reference" / "cases" / f"{name}.json"
    assert here.read_bytes() == (SHARED / "cases" / f"{name}.json").read_bytes()
