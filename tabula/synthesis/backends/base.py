"""What every backend shares: the reasons a problem has no trace, and one ``solve`` around a search.

A backend's :meth:`TimedBackend.search` returns an :class:`Answer` (status, trace, reason and
counters); :meth:`TimedBackend.solve` times it, runs the independent checker on the trace
(:func:`tabula.synthesis.checker.evaluate`, which gives the cost broken down by penalty and the
objects created) and builds the :class:`~tabula.synthesis.result.SynthesisResult`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import ClassVar, Sequence

from tabula.errors import SynthesisError
from tabula.model.trace import Trace
from tabula.synthesis.checker import evaluate
from tabula.synthesis.limits import check_time_limit
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.result import Stats, Status, SynthesisResult

__all__ = ["Answer", "TimedBackend", "hint_text", "impossible_requirement", "unmet_requirement"]


# ---------------------------------------------------------------- reasons


def hint_text(problem: TraceProblem, j: int) -> str:
    """Core command ``j`` as its alternatives read: ``put(groceries, _) or ...``."""
    return " or ".join(a.describe() for a in problem.hints[j].alternatives)


def impossible_requirement(problem: TraceProblem, *, name_precondition: bool) -> str | None:
    """The first core command or detached entity that no candidate matches, or whose candidates relaxed
    reachability never enables (so no trace meets it); None if there is none.

    ``name_precondition``: say which precondition no reachable state has (A*'s wording) rather than
    that the preconditions cannot be met (the bounded backends')."""
    reach = problem.relaxed_applicable
    for j, matches in enumerate(problem.hint_matches):
        head = f"core command {j + 1} ({hint_text(problem, j)})"
        if not matches:
            return f"{head} matches no action the robot can take in this world"
        if not matches & reach:
            if name_precondition:
                return f"{head} can never run: no reachable state has {_blocked(problem, matches)}"
            return f"{head} can never be performed: its preconditions cannot be met"
    for entity, matches in zip(problem.detached, problem.detached_matches):
        head = f"the entity {entity!r} named in the utterance"
        if not matches:
            return f"{head} is not an argument of any action the robot can take"
        if not matches & reach:
            if name_precondition:
                return f"{head} can never be used: no reachable state has {_blocked(problem, matches)}"
            return f"{head} is only an argument of actions that can never be performed"
    return None


def _blocked(problem: TraceProblem, matches: frozenset[int]) -> str | None:
    return problem.blocked_precondition(problem.candidates[min(matches)])


def unmet_requirement(problem: TraceProblem, waypoints_met: int, hints_met: int, covered: Sequence[bool]) -> str | None:
    """Which requirement the most advanced trace a search found cannot meet: waypoints first, then core
    commands, then detached entities (``covered[d]``: entity ``d`` is used); None if it meets them all."""
    if waypoints_met < len(problem.waypoints):
        where = problem.waypoints[waypoints_met]
        return f"waypoint {waypoints_met + 1} ({where!r}) cannot be reached with every earlier requirement met"
    if hints_met < len(problem.hints):
        return f"core command {hints_met + 1} ({hint_text(problem, hints_met)}): no reachable state meets its preconditions"
    missing = [e for e, done in zip(problem.detached, covered) if not done]
    if missing:
        return f"the entity {missing[0]!r} cannot be used with every other requirement met"
    return None


# ---------------------------------------------------------------- results


@dataclass(frozen=True)
class Answer:
    """What a search found, before the checker looked at it."""

    status: Status
    trace: Trace | None = None
    reason: str | None = None
    """Why there is no trace (infeasible) or why it may not be optimal (timeout)."""
    nodes: int = 0
    """Nodes expanded (A*) or solver calls (bounded backends)."""
    length_bound: int | None = None
    """The bound on first-visit positions the answer was found at (bounded backends)."""
    encoded_cost: int | None = None
    """The cost the solver's model claims for the trace: None when there is nothing to cross-check."""
    lower_bound: int | None = None
    """A proven lower bound on the optimal cost (the optimum itself when the status is optimal)."""


class TimedBackend:
    """A backend around one :meth:`search`: ``solve`` times it and checks and assembles its answer."""

    name: ClassVar[str]
    time_limit: float

    def search(self, problem: TraceProblem, time_limit: float) -> Answer:
        raise NotImplementedError

    def solve(self, problem: TraceProblem, *, time_limit: float | None = None) -> SynthesisResult:
        seconds = self.time_limit if time_limit is None else check_time_limit(time_limit)
        started = time.perf_counter()
        answer = self.search(problem, seconds)
        stats = Stats(backend=self.name, seconds=time.perf_counter() - started, nodes=answer.nodes,
                      length_bound=answer.length_bound, lower_bound=answer.lower_bound)
        return assemble(problem, answer, stats)


def assemble(problem: TraceProblem, answer: Answer, stats: Stats) -> SynthesisResult:
    """The result of ``answer``: the checker's cost and creations for its trace.

    A claimed (encoded) cost is cross-checked: an optimum must be admissible and cost exactly that;
    a trace found before a time limit may overstate one-sided literals and is dropped if inadmissible.
    """
    status, reason = answer.status, answer.reason
    if answer.trace is None:
        return SynthesisResult(status=status, reason=reason, stats=stats)
    report = evaluate(problem, answer.trace)
    claimed = answer.encoded_cost
    if claimed is not None:
        if status is not Status.optimal and report.violations:
            status = Status.timeout if status is Status.feasible else status
            return SynthesisResult(status=status, reason=reason, stats=stats)
        total = report.cost.total
        if report.violations or total > claimed or (status is Status.optimal and total != claimed):
            raise SynthesisError(
                f"{stats.backend}: the decoded trace {answer.trace} disagrees with the checker "
                f"(encoded cost {claimed}, checked {total}): {report.violations}"
            )
    return SynthesisResult(
        status=status, trace=answer.trace, cost=report.cost, created=report.created, stats=stats,
        reason=None if status is Status.optimal else reason,
    )
