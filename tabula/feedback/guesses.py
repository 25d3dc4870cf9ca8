"""Holes filled by a guess among equally cheap candidates, and objects synthesis created."""

from __future__ import annotations

import dataclasses

from tabula.feedback.base import GUESS_NODE_LIMIT, FeedbackWarning, SearchBudget, _solve
from tabula.model import ActionCall, CommandHint, Speech
from tabula.model.world import entities_of_category
from tabula.session import Outcome
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.result import Status, SynthesisResult

# ---------------------------------------------------------------- guesses


def _hint_actions(problem: TraceProblem, result: SynthesisResult) -> list[int | None]:
    """For each hint, the index of the trace action that matches it (in-order greedy matching)."""
    found: list[int | None] = [None] * len(problem.hints)
    k = 0
    for i, action in enumerate(result.trace.actions):  # type: ignore[union-attr]
        if k >= len(problem.hints):
            break
        g = problem.by_action.get(action)
        if g is not None and g.index in problem.hint_matches[k]:
            found[k] = i
            k += 1
    return found


def _describe_call(call: ActionCall) -> str:
    return call.describe()


def _swapped(problem: TraceProblem, result: SynthesisResult, chosen: str, candidate: str) -> bool:
    """Whether the optimal trace with ``chosen`` replaced by ``candidate`` everywhere is admissible and as cheap
    (a certain "equally cheap", found without searching)."""
    from tabula.model import GroundAction
    from tabula.synthesis.checker import check

    trace = result.trace
    actions = tuple(GroundAction(action=a.action, args=tuple(candidate if x == chosen else x for x in a.args))
                    for a in trace.actions)  # type: ignore[union-attr]
    if any(a not in problem.by_action for a in actions):
        return False
    report = check(problem, trace.model_copy(update={"actions": actions}))  # type: ignore[union-attr]
    return report.admissible and report.cost.total == result.cost.total  # type: ignore[union-attr]


def _surely_dearer(problem: TraceProblem, call: ActionCall, candidate: str, cost: int) -> bool:
    """A sound shortcut: pinning a move hint to a place that neither the world nor the sketch has forces
    creating it and one more first visit; every first visit costs at least min(new action, empty waypoint)."""
    if call.action != problem.domain.move_action or not problem.move_creates(candidate) or candidate in problem.rejoin:
        return False
    names = list(dict.fromkeys(problem.waypoints))
    nested = any(problem.world.is_inside(a, b) for a in names for b in names if a in problem.world)
    visits = (min(1, len(names)) if nested else len(names)) - (1 if problem.rejoin else 0)
    p = problem.penalties
    return problem.creation_cost(candidate) + min(p.new_action, p.empty_waypoint) * (1 + max(0, visits)) > cost


def guesses(outcome: Outcome, time_limit: float = 10.0, node_limit: int = GUESS_NODE_LIMIT,
            budget: SearchBudget | None = None) -> list[FeedbackWarning]:
    """Holes of ``outcome`` filled by a choice among equally cheap candidates.

    Pinning a hole only removes traces, so a pinned problem costs at least the original; a candidate is
    equally cheap when its pinned problem's optimum equals the original cost. Candidates whose re-solve
    hits ``node_limit`` are counted as undecided (named in the details, not among the equally cheap);
    with a ``budget``, candidates left when it runs out are not checked (counted in ``budget.skipped``).
    """
    problem, result = outcome.problem, outcome.result
    if result.status is not Status.optimal or result.cost is None or result.trace is None:
        return []  # without a proven optimum there is nothing to compare with
    budget = budget if budget is not None else SearchBudget(1 << 62)
    cost = result.cost.total
    out = []
    for j, position in enumerate(_hint_actions(problem, result)):
        if position is None:
            continue
        action = result.trace.actions[position]  # type: ignore[union-attr]
        alt = next((a for a in problem.hints[j].alternatives
                    if problem.matches_hint(action, CommandHint(alternatives=(a,)))), None)
        if alt is None:
            continue
        for hole in alt.holes:
            chosen = action.args[hole]
            if isinstance(chosen, Speech):
                continue
            equal, undecided = _equal_candidates(outcome, j, alt, hole, chosen, (time_limit, node_limit), budget)
            if equal:
                names = [chosen, *equal]
                param = problem.domain.action(alt.action).params[hole].name
                more = f" ({len(undecided)} more not decided within the search limit)" if undecided else ""
                out.append(FeedbackWarning(
                    "guess", outcome.index,
                    f"recording {outcome.index}: command {j + 1} {_describe_call(alt)}: the {param} was guessed: "
                    f"{chosen} was chosen among equally cheap {', '.join(names)} (cost {cost}){more}; "
                    f"name the one you mean",
                    tuple(names),
                ))
    return out


def _equal_candidates(outcome: Outcome, j: int, alt: ActionCall, hole: int, chosen: str,
                      limits: tuple[float, int], budget: SearchBudget) -> tuple[list[str], list[str]]:
    """The other entities of the hole's category that are equally cheap in hint ``j``, and those undecided."""
    problem, result = outcome.problem, outcome.result
    cost = result.cost.total  # type: ignore[union-attr]
    time_limit, node_limit = limits
    equal: list[str] = []
    undecided: list[str] = []
    for candidate in entities_of_category(problem.domain, problem.world, alt.args[hole].category):  # type: ignore[union-attr]
        if candidate == chosen or _surely_dearer(problem, alt, candidate, cost):
            continue
        if budget.spent:
            budget.skip()
            continue
        pinned = alt.model_copy(update={"args": alt.args[:hole] + (candidate,) + alt.args[hole + 1:]})
        hints = problem.hints[:j] + (CommandHint(alternatives=(pinned,)),) + problem.hints[j + 1:]
        pinned_problem = dataclasses.replace(problem, hints=hints)
        budget.charge(1)
        if _swapped(pinned_problem, result, chosen, candidate):
            equal.append(candidate)
            continue
        other = _solve(pinned_problem, time_limit, budget.limit(node_limit))
        budget.charge(other.stats.nodes)
        if other.status is Status.optimal and other.cost is not None and other.cost.total == cost:
            equal.append(candidate)
        elif (other.status in (Status.timeout, Status.feasible)
              and (other.cost is None or other.cost.total <= cost)):
            undecided.append(candidate)
    return equal, undecided


# ---------------------------------------------------------------- creations


def creations(outcome: Outcome) -> list[FeedbackWarning]:
    """Every object the synthesis of ``outcome`` adds to the world."""
    out = []
    world = outcome.world_before
    for name, place in outcome.result.created:
        again = " another" if world.placed_by_user(name) else ""
        out.append(FeedbackWarning(
            "created", outcome.index,
            f"recording {outcome.index}: creates{again} {name!r} at {place!r}: the world has no {name!r} there "
            f"(add it to the world, or say where it is)",
            (name, place),
        ))
    return out
