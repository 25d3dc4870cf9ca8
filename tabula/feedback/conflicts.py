"""For an infeasible recording, a minimal set of requirements that cannot hold together."""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from itertools import combinations

from tabula.feedback.base import (
    EXHAUSTIVE_LIMIT,
    FeedbackWarning,
    Requirement,
    SearchBudget,
    _solve,
)
from tabula.feedback.guesses import _describe_call
from tabula.session import Outcome
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.result import Status

# ---------------------------------------------------------------- conflicts


def _requirements(problem: TraceProblem) -> list[Requirement]:
    reqs = [Requirement("waypoint", i, w) for i, w in enumerate(problem.waypoints)]
    for j, hint in enumerate(problem.hints):
        reqs.append(Requirement("command", j, " or ".join(_describe_call(a) for a in hint.alternatives)))
    reqs += [Requirement("detached", i, e) for i, e in enumerate(problem.detached)]
    return reqs


def _restrict(problem: TraceProblem, keep: list[Requirement]) -> TraceProblem:
    waypoints = tuple(problem.waypoints[r.index] for r in keep if r.kind == "waypoint")
    hints = tuple(problem.hints[r.index] for r in keep if r.kind == "command")
    detached = tuple(problem.detached[r.index] for r in keep if r.kind == "detached")
    return dataclasses.replace(problem, waypoints=waypoints, hints=hints, detached=detached)


@dataclass(frozen=True)
class Conflict:
    """Requirements of a problem that cannot hold together; ``minimal`` when dropping any one of them was
    proven to make the problem feasible (False when a re-solve hit its time limit)."""

    requirements: tuple[Requirement, ...]
    minimal: bool


def minimal_conflict(problem: TraceProblem, time_limit: float = 10.0, budget: float = 60.0,
                     search: SearchBudget | None = None) -> Conflict | None:
    """A minimal infeasible set of ``problem``'s requirements, or None if the problem is not proven infeasible.

    Deletion: drop each requirement in turn and keep it dropped when the rest stays infeasible (each
    re-solve has ``time_limit`` seconds; one that runs out keeps its requirement). Then, with at most
    :data:`EXHAUSTIVE_LIMIT` requirements and within ``budget`` seconds in all, smaller subsets are tried
    in order of size, so the set returned is the smallest one. With a ``search`` budget, a re-solve it
    cannot pay for is skipped and counts as undecided (the set is then not proven minimal).
    """
    started = time.monotonic()
    cache: dict[tuple, bool | None] = {}
    search = search if search is not None else SearchBudget(1 << 62)

    def infeasible(keep) -> bool | None:
        if not keep:
            return False  # nothing required: the robot may stay where it is
        key = tuple((r.kind, r.index) for r in keep)
        if key not in cache:
            if search.spent:
                search.skip()
                return None
            found = _solve(_restrict(problem, list(keep)), time_limit, search.limit(2_000_000))
            search.charge(found.stats.nodes)
            status = found.status
            cache[key] = True if status is Status.infeasible else None if status is Status.timeout else False
        return cache[key]

    everything = _requirements(problem)
    if infeasible(everything) is not True:
        return None
    current = list(everything)
    minimal = True
    for r in list(current):
        trial = [x for x in current if x != r]
        verdict = infeasible(trial)
        if verdict is True:
            current = trial
        elif verdict is None:
            minimal = False
    if minimal and len(current) > 1 and len(everything) <= EXHAUSTIVE_LIMIT:
        for size in range(1, len(current)):
            for subset in combinations(everything, size):
                if time.monotonic() - started > budget or search.spent:
                    return Conflict(tuple(current), minimal)
                if infeasible(subset) is True:
                    return Conflict(tuple(subset), True)
    return Conflict(tuple(current), minimal)


def conflict(outcome: Outcome, time_limit: float = 10.0, budget: SearchBudget | None = None) -> list[FeedbackWarning]:
    """For an infeasible recording, the smallest set of requirements that cannot hold together, in words."""
    if outcome.result.ok or outcome.result.status is not Status.infeasible or outcome.unsafe is not None:
        return []  # (a recording with no safe program has admissible traces: no requirement is in conflict)
    found = minimal_conflict(outcome.problem, time_limit, search=budget)
    if not found:
        return []
    core = found.requirements
    said = "; ".join(r.describe() for r in core)
    if len(core) == 1:
        message = (f"recording {outcome.index}: this requirement cannot be met: {said} "
                   f"({outcome.result.reason or 'no admissible trace'})")
    else:
        tail = "dropping any one of them makes a program possible" if found.minimal else \
            "(not proven minimal: some re-solves ran out of time)"
        message = f"recording {outcome.index}: these {len(core)} requirements cannot all hold together: {said}; {tail}"
    return [FeedbackWarning("conflict", outcome.index, message, tuple(r.describe() for r in core))]
