"""A* reference backend: the exact search of :mod:`tabula.synthesis.search` (docs/synthesis.md).

The optimal cost first (A* over cost keys), then the fewest actions among the cost-optimal traces,
then the lexicographically smallest of those (docs/semantics.md, "Tie-breaking"). A limit (time or
nodes) ends the search with the best trace it has (status ``feasible``, with the proven lower bound)
or, with none, status ``timeout``; a fast first answer (:mod:`tabula.synthesis.search.beam`) is
computed first so that a trace is there early.
"""

from __future__ import annotations

import time

from tabula.errors import InputError
from tabula.synthesis.backends.base import Answer, TimedBackend, impossible_requirement, unmet_requirement
from tabula.synthesis.limits import check_time_limit
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.result import Status
from tabula.synthesis.search.beam import first_answer
from tabula.synthesis.search.exact import Limits, Outcome, Search
from tabula.synthesis.search.tables import Tables

__all__ = ["AStarBackend"]

EXACT_FIRST = 0.3
"""The exact search runs alone for this share of the time limit before the fast first answer."""

BEAM_SHARE = 0.5
"""At most this share of the time left then goes to the fast first answer."""


class AStarBackend(TimedBackend):
    """Exact reference search. Limits end in status ``feasible`` (a trace) or ``timeout``, never a hang."""

    name = "astar"

    def __init__(self, node_limit: int = 2_000_000, time_limit: float = 60.0) -> None:
        if isinstance(node_limit, bool) or not isinstance(node_limit, int) or node_limit < 0:
            raise InputError("node_limit", node_limit, "a node limit must be a whole number >= 0")
        self.node_limit = node_limit
        self.time_limit = check_time_limit(time_limit)

    def search(self, problem: TraceProblem, time_limit: float) -> Answer:
        started = time.perf_counter()
        reason = impossible_requirement(problem, name_precondition=True)
        if reason:
            return Answer(Status.infeasible, reason=reason)
        tables = Tables(problem)
        deadline = started + time_limit
        exact = Search(tables)
        outcome = exact.run(Limits(started + EXACT_FIRST * time_limit, self.node_limit))
        if not outcome.exact:  # not proved early: get a trace fast, then go on
            now = time.perf_counter()
            first = first_answer(tables, now + BEAM_SHARE * max(0.0, deadline - now))
            outcome = exact.run(Limits(deadline, self.node_limit), first)
        return _answer(problem, outcome)


def _answer(problem: TraceProblem, outcome: Outcome) -> Answer:
    if outcome.exact and outcome.best is not None:
        return Answer(Status.optimal, outcome.best.trace, nodes=outcome.nodes, lower_bound=outcome.cost)
    if outcome.exact:
        return Answer(Status.infeasible, reason=_explain(problem, outcome.furthest), nodes=outcome.nodes)
    if outcome.best is None:
        return Answer(Status.timeout, reason="search limit reached before any trace was found",
                      nodes=outcome.nodes, lower_bound=outcome.lower_bound)
    settled = outcome.lower_bound is not None and outcome.cost == outcome.lower_bound
    reason = ("search limit reached after the optimal cost was proved, before the tie-break was settled"
              if settled else "search limit reached before optimality was proved")
    return Answer(Status.feasible, outcome.best.trace, reason, outcome.nodes, lower_bound=outcome.lower_bound)


def _explain(problem: TraceProblem, furthest: tuple | None) -> str:
    """Which requirement the most advanced prefix could not meet."""
    if furthest is None:
        return "no trace ends at a visit after which every requirement holds"
    _, wi, hk, det = furthest[:4]
    covered = [bool(det >> d & 1) for d in range(len(problem.detached))]
    return (unmet_requirement(problem, wi, hk, covered)
            or "no trace ends at a visit after which every requirement holds")
