"""The tie-break certificate (``tabula/synthesis/search/certificate.py``) on the shared example problems.

It must accept no optimum but the least one in candidate order (the traces Z3's own tie-break passes
through on the way are such optima), and, measured, it accepts every reference optimum; the generated
problems against brute force are in ``test_synthesis.py``.
"""

from __future__ import annotations

import pytest
from problems import reference_examples

from tabula.synthesis import Status, get_backend
from tabula.synthesis.bounded.tiebreak import TieBreak
from tabula.synthesis.search.bounds import Bounds
from tabula.synthesis.search.certificate import is_least
from tabula.synthesis.search.tables import Tables

FEASIBLE = [e for e in reference_examples() if e.astar_cost is not None]


def _indices(problem, trace) -> tuple[int, ...]:
    return tuple(problem.by_action[a].index for a in trace.actions)


def _certify(problem, indices, cost) -> bool:
    tables = Tables(problem)
    return is_least(tables, Bounds(tables), indices, cost, len(indices))


@pytest.mark.parametrize("example", FEASIBLE, ids=lambda e: e.id)
def test_every_reference_optimum_is_certified(example):
    """The bounds are tight enough on the reference suite that no solver need settle its tie-breaks
    (a weaker bound fails here, not in the answers)."""
    result = get_backend("astar").solve(example.problem)
    assert result.status is Status.optimal
    assert _certify(example.problem, _indices(example.problem, result.trace), result.cost.total)


def test_the_optima_z3_passes_on_its_way_to_the_least_are_not_certified(monkeypatch):
    """Z3 without the exact search's bounds settles the tie-break itself by asking for a smaller trace
    until there is none: every trace it asks that of, but the last, is an optimum that is not the least."""
    asked: list[tuple[int, ...]] = []
    original = TieBreak.require_smaller

    def recording(self, trace, options=None):
        asked.append(tuple(trace))
        return original(self, trace, options)

    monkeypatch.setattr(TieBreak, "require_smaller", recording)
    rejected = 0
    for example in FEASIBLE:
        asked.clear()
        result = get_backend("z3", exact_bound=False).solve(example.problem)
        assert result.status is Status.optimal
        least = _indices(example.problem, result.trace)
        assert asked and asked[-1] == least
        for trace in asked[:-1]:
            assert trace > least
            assert not _certify(example.problem, trace, result.cost.total)
            rejected += 1
    assert rejected >= 1  # the suite has such ties (3 at seed 0): the test is not empty


def test_a_trace_of_another_length_or_cost_is_not_certified():
    """A claimed cost or length that is not the optimum's proves nothing: a cheaper or as cheap and
    shorter trace than claimed is found as an earlier end (the certificate gives up)."""
    example = next(e for e in FEASIBLE if e.id.startswith("T1_groceries"))
    result = get_backend("astar").solve(example.problem)
    least = _indices(example.problem, result.trace)
    longer = least + least[-1:]
    assert not _certify(example.problem, longer, result.cost.total)
    assert not _certify(example.problem, least, result.cost.total + 1)
