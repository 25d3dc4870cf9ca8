"""Where each step of a trace comes from: ``said``, ``inferred`` or ``created`` (docs/program.md, "Marks").

Computed once from the trace and its problem, with the greedy in-order progress of docs/semantics.md
("Admissible traces") that the checker uses: walking the whole trace (replays and a rejoin move included), an
action is **said** when it advances the waypoints (a move matching the next sketched waypoint: the sketch counts
as said), advances the core commands, or is the first to cover a detached entity. A first-visit step is said when
any of its occurrences (its replays included) is. A step that creates an object or place (rule 5) is **created**,
whatever else it is; every other step was inserted by the synthesizer: **inferred**.
"""

from __future__ import annotations

from dataclasses import dataclass

from tabula.model import GroundAction, Trace
from tabula.model.program import Mark
from tabula.synthesis.problem import TraceProblem

__all__ = ["VisitMarks", "step_marks"]


@dataclass(frozen=True)
class VisitMarks:
    """The marks of one first visit: its move and each of its actions, in order."""

    move: Mark
    actions: tuple[Mark, ...]


@dataclass
class _Progress:
    """The greedy counters of docs/semantics.md, "Admissible traces"."""

    waypoints: int = 0
    hints: int = 0
    covered: frozenset[str] = frozenset()

    def advance(self, problem: TraceProblem, action: GroundAction, is_move: bool) -> bool:
        """Take one action; True when it matched the next waypoint or core command or covered a new entity."""
        said = False
        if is_move and self.waypoints < len(problem.waypoints) and \
                problem.matches_waypoint(action.args[0], problem.waypoints[self.waypoints]):  # type: ignore[arg-type]
            self.waypoints += 1
            said = True
        if self.hints < len(problem.hints) and problem.matches_hint(action, problem.hints[self.hints]):
            self.hints += 1
            said = True
        args = [a for a in action.args if isinstance(a, str)]
        new = {e for e in problem.detached if e not in self.covered and any(problem.covers(e, a) for a in args)}
        if new:
            self.covered |= new
            said = True
        return said


def _steps(problem: TraceProblem, trace: Trace) -> list[tuple[int, int]]:
    """For each action of the trace, (first visit, position): position -1 for the move, else the action's index
    in its visit. Replays map onto the first visit of their location; a rejoin move onto (-1, -1)."""
    move = problem.domain.move_action
    firsts: dict[str, int] = {}
    out: list[tuple[int, int]] = []
    visit = position = -1
    last = len(trace.actions) - 1
    for i, action in enumerate(trace.actions):
        if action.action == move:
            target = action.args[0]
            if trace.rejoins and i == last:
                out.append((-1, -1))
                continue
            if target not in firsts and len(firsts) < trace.first_visits:
                firsts[target] = len(firsts)  # type: ignore[index]
            visit, position = firsts.get(target, -1), -1  # type: ignore[arg-type]
            out.append((visit, -1))
        else:
            position += 1
            out.append((visit, position))
    return out


def _created(problem: TraceProblem, trace: Trace, steps: list[tuple[int, int]]) -> set[tuple[int, int]]:
    """The first-visit steps that create an object or place (rule 5), the state followed along first visits."""
    state = problem.initial_state
    found: set[tuple[int, int]] = set()
    seen: set[int] = set()
    location = problem.start
    for action, step in zip(trace.actions, steps):
        visit, position = step
        if position == -1:
            if visit in seen or visit == -1:
                break  # first visits are done: a replay or the rejoin move starts
            seen.add(visit)
            location = action.args[0]  # type: ignore[assignment]
            if problem.move_creates(location):
                found.add(step)
        grounded = problem.by_action.get(action)
        if grounded is None:
            continue
        if position != -1 and problem.creations(grounded, state, location):
            found.add(step)
        state = problem.apply(grounded, state)
    return found


def step_marks(problem: TraceProblem, trace: Trace) -> tuple[VisitMarks, ...]:
    """One :class:`VisitMarks` per first visit of ``trace``, in order."""
    steps = _steps(problem, trace)
    progress = _Progress()
    said: set[tuple[int, int]] = set()
    move = problem.domain.move_action
    for action, step in zip(trace.actions, steps):
        if progress.advance(problem, action, action.action == move):
            said.add(step)
    created = _created(problem, trace, steps)
    sizes = [0] * trace.first_visits
    for visit, position in steps:
        if 0 <= visit < len(sizes):
            sizes[visit] = max(sizes[visit], position + 1)

    def mark(step: tuple[int, int]) -> Mark:
        return "created" if step in created else "said" if step in said else "inferred"

    return tuple(VisitMarks(mark((v, -1)), tuple(mark((v, p)) for p in range(sizes[v]))) for v in range(len(sizes)))
