"""A* reference backend: exact best-first search over trace prefixes.

A node is a trace prefix. Its successors append one candidate action: a non-move action at
the current visit, a move that starts a new first visit, a move back to a visited location
(which closes the lasso: the rest of the trace is the forced replay of the cycle, simulated to
the first visit after which rules 1-3 hold), or, for an attached recording, a move into a state
an earlier recording already has.

Nodes are ordered by ``(g + h, length + h_len, trace)``, where the trace compares action by
action in the documented tie-breaking order (candidate indices are sorted in that order). ``h``
and ``h_len`` are admissible lower bounds on the cost and on the number of actions still to come
(see :class:`.astar_bounds.Bounds`), so the first goal popped has minimum
cost, then fewest actions, then the lexicographically smallest trace (a prefix sorts before its
extensions, so no prefix of a smaller trace can be left behind).

Loops are decided up front: when a first visit starts, the search branches on whether the lasso
will close there (the node's ``mark``). An unmarked prefix never moves back, so its future depends
only on where it is — robot state, progress, created objects, current and visited locations — and
prefixes with equal such keys are duplicates: the first popped has the smallest (cost, length,
order), since equal keys have equal bounds, and the others are dropped. A marked prefix's future
also depends on the cycle it would replay, which joins its key; what came before the mark does not.

Termination: first visits have distinct locations, so a trace has at most ``len(move_targets)``
first visits; unmarked keys are finitely many; within a visit of a marked prefix a configuration
(robot state, progress, created objects) never repeats. So the search space is finite and an
infeasible problem is proved infeasible. Cutting such a repeat drops actions that returned the
visit to where it was; the trace without them is admissible, no dearer and shorter.
"""

from __future__ import annotations

import heapq
import time
from dataclasses import dataclass

from tabula.model.trace import Trace
from tabula.synthesis.backends.astar_bounds import Bounds
from tabula.synthesis.backends.base import Answer, TimedBackend, impossible_requirement, unmet_requirement
from tabula.synthesis.problem import Grounded, State, TraceProblem
from tabula.synthesis.result import Status

__all__ = ["AStarBackend"]


@dataclass(frozen=True, slots=True)
class Node:
    """A trace prefix and everything its future depends on.

    ``mark`` is the first visit the lasso will close at, chosen when that visit starts (None: the
    trace never closes). Only a marked prefix may move back, and only to the marked visit.
    """

    trace: tuple[int, ...]
    visits: tuple[tuple[str, int], ...]  # (location, position of its move in trace), first visits
    visited: frozenset[str]
    state: State
    wi: int  # waypoints matched
    hk: int  # hints matched
    det: int  # bitmask of detached entities covered
    created: frozenset[tuple[str, str]]
    g: int
    has_action: bool  # the current visit has a non-move action
    mark: int | None = None
    seen: frozenset = frozenset()  # marked prefixes: configurations the current visit has been in
    goal: bool = False
    loop_start: int | None = None
    rejoins: bool = False

    @property
    def location(self) -> str | None:
        return self.visits[-1][0] if self.visits else None

    @property
    def cycle(self) -> tuple[int, ...]:
        """The actions a closure would replay (from the marked visit on)."""
        return self.trace[self.visits[self.mark][1] :] if self.mark is not None else ()

    def key(self) -> tuple:
        """What the rest of the search from this node depends on: equal keys have equal futures.

        An unmarked prefix's future depends on where it is, not how it got there; a marked one's
        also on the cycle it would replay (what came before the mark is never replayed).
        """
        return (self.state, self.wi, self.hk, self.det, self.created, self.has_action, self.location,
                self.visited, self.mark is not None, self.cycle)


class _Search:
    """One A* run over one problem; holds the precomputed tables."""

    def __init__(self, problem: TraceProblem, node_limit: int, time_limit: float) -> None:
        self.p = problem
        self.node_limit = node_limit
        self.time_limit = time_limit
        self.m = len(problem.waypoints)
        self.k = len(problem.hints)
        self.full = (1 << len(problem.detached)) - 1
        self.covers = [
            sum(1 << d for d, matches in enumerate(problem.detached_matches) if g.index in matches)
            for g in problem.candidates
        ]
        self.na = problem.penalties.new_action
        self.ew = problem.penalties.empty_waypoint
        self.bounds = Bounds(problem)

    # ---------------------------------------------------------- requirements

    def met(self, wi: int, hk: int, det: int) -> bool:
        return wi == self.m and hk == self.k and det == self.full

    def progress(self, g: Grounded, wi: int, hk: int, det: int) -> tuple[int, int, int]:
        """Greedy in-order matching of waypoints (moves) and hints, and detached coverage."""
        p = self.p
        if g.is_move and wi < self.m and g.index in p.waypoint_matches[wi]:
            wi += 1
        if hk < self.k and g.index in p.hint_matches[hk]:
            hk += 1
        return wi, hk, det | self.covers[g.index]

    # ---------------------------------------------------------- expansion

    def root(self) -> Node:
        return Node(
            trace=(), visits=(), visited=frozenset(), state=self.p.initial_state, wi=0, hk=0, det=0,
            created=frozenset(), g=0, has_action=False,
        )

    def expand(self, node: Node):
        """Successors of a non-goal node (goal versions included)."""
        done = self.met(node.wi, node.hk, node.det)
        if node.visits:
            for g in self.p.non_moves:
                child = self.act(node, g, done)
                if child is not None:
                    yield from self.with_goal(child)
        if done:
            return
        for g in self.p.moves:
            if not self.p.enabled(g, node.state):
                continue
            target = g.action.args[0]
            if target in node.visited:
                if node.mark is not None and target == node.visits[node.mark][0]:
                    goal = self.close_lasso(node, g)
                    if goal is not None:
                        yield goal
                continue
            if target in self.p.rejoin and node.mark is None:
                goal = self.rejoin(node, g)
                if goal is not None:
                    yield goal
            child = self.move(node, g)
            yield from self.with_goal(child)
            if node.mark is None:
                config = (child.state, child.wi, child.hk, child.det, child.created, False)
                yield Node(**{**_fields(child), "mark": len(child.visits) - 1, "seen": frozenset({config})})

    def with_goal(self, child: Node):
        """The child, and its goal version if it meets rules 1-3 (a goal ends the trace here).

        A marked prefix only ends by closing its lasso: ending otherwise is the unmarked prefix's goal."""
        if not self.met(child.wi, child.hk, child.det):
            yield child
            return
        if child.mark is not None:
            return
        final = child.g + (0 if child.has_action else self.ew)
        yield Node(**{**_fields(child), "g": final, "goal": True})
        if not child.has_action and self.na < self.ew:
            yield child  # an action may still be cheaper than leaving the visit empty

    def act(self, node: Node, g: Grounded, done: bool) -> Node | None:
        p = self.p
        if not p.enabled(g, node.state):
            return None
        if g.index not in self.p.relevant and (node.has_action or self.na >= self.ew):
            return None  # see TraceProblem.relevant: such an action can be deleted from any trace
        wi, hk, det = self.progress(g, node.wi, node.hk, node.det)
        useless = not g.post and hk == node.hk and det == node.det and not self.may_match_later(g, node.hk)
        if useless and (node.has_action or self.na >= self.ew):
            return None
        if done and node.has_action:
            return None
        new = tuple(c for c in p.creations(g, node.state, node.location) if c not in node.created)
        cost = self.na + sum(p.creation_cost(name) for name, _ in new)
        state = p.apply(g, node.state)
        created = node.created | frozenset(new) if new else node.created
        seen = node.seen
        if node.mark is not None:
            config = (state, wi, hk, det, created, True)
            if config in seen and not self.replay_may_use(node, g):
                return None  # the visit came back to where it was, and a replay has no use for these actions
            seen = seen | {config}
        return Node(
            trace=node.trace + (g.index,), visits=node.visits, visited=node.visited, state=state, wi=wi, hk=hk,
            det=det, created=created, g=node.g + cost, has_action=True, mark=node.mark, seen=seen,
        )

    def replay_may_use(self, node: Node, g: Grounded) -> bool:
        """Could one more copy of ``g`` in this visit serve a replay? Only while the visit holds fewer
        copies than there are remaining hints ``g`` matches (each copy matches one hint)."""
        useful = sum(1 for j in range(node.hk, self.k) if g.index in self.p.hint_matches[j])
        copies = node.trace[node.visits[-1][1] :].count(g.index)
        return copies < useful

    def may_match_later(self, g: Grounded, hk: int) -> bool:
        """Could this action match a hint after the next one (in a replay)?"""
        return any(g.index in self.p.hint_matches[j] for j in range(hk + 1, self.k))

    def closing_cost(self, node: Node) -> int:
        return 0 if not node.visits or node.has_action else self.ew

    def move(self, node: Node, g: Grounded) -> Node:
        p = self.p
        target = g.action.args[0]
        cost = self.closing_cost(node)
        created = node.created
        made = (target, node.location or p.start)
        if p.move_creates(target) and made not in created:
            cost += p.creation_cost(target)
            created = created | {made}
        wi, hk, det = self.progress(g, node.wi, node.hk, node.det)
        state = p.apply(g, node.state)
        seen = frozenset({(state, wi, hk, det, created, False)}) if node.mark is not None else frozenset()
        return Node(
            trace=node.trace + (g.index,), visits=node.visits + ((target, len(node.trace)),),
            visited=node.visited | {target}, state=state, wi=wi, hk=hk, det=det, created=created,
            g=node.g + cost, has_action=False, mark=node.mark, seen=seen,
        )

    def rejoin(self, node: Node, g: Grounded) -> Node | None:
        wi, hk, det = self.progress(g, node.wi, node.hk, node.det)
        if not self.met(wi, hk, det):
            return None
        return Node(
            trace=node.trace + (g.index,), visits=node.visits, visited=node.visited, state=self.p.apply(g, node.state),
            wi=wi, hk=hk, det=det, created=node.created, g=node.g + self.closing_cost(node), has_action=False,
            goal=True, rejoins=True,
        )

    def close_lasso(self, node: Node, g: Grounded) -> Node | None:
        """Move back to a visited location and replay the cycle until rules 1-3 hold (or never)."""
        p = self.p
        k = node.mark
        cycle = node.cycle
        if not self.replay_can_finish(node, k, cycle) or not self.repeats_forever(node.state, cycle):
            return None
        state, wi, hk, det = node.state, node.wi, node.hk, node.det
        replayed: list[int] = []
        rounds = (self.m - wi) + (self.k - hk) + bin(self.full & ~det).count("1") + 2
        for _ in range(rounds):
            state = p.rewait(state)  # each round waits for the trigger again
            for pos, index in enumerate(cycle):
                step = p.candidates[index]
                if not p.enabled(step, state):
                    return None
                state = p.apply(step, state)
                wi, hk, det = self.progress(step, wi, hk, det)
                replayed.append(index)
                visit_ends = pos + 1 == len(cycle) or p.candidates[cycle[pos + 1]].is_move
                if visit_ends and self.met(wi, hk, det):
                    return Node(
                        trace=node.trace + tuple(replayed), visits=node.visits, visited=node.visited, state=state,
                        wi=wi, hk=hk, det=det, created=node.created, g=node.g + self.closing_cost(node),
                        has_action=False, goal=True, loop_start=k,
                    )
        return None

    def repeats_forever(self, state: tuple, cycle: tuple[int, ...]) -> bool:
        """The program runs the cycle forever, past the trace's end: one whole round from the closing move meets
        every precondition (every later round starts in the same state)."""
        p = self.p
        state = p.rewait(state)
        for index in cycle:
            step = p.candidates[index]
            if not p.enabled(step, state):
                return False
            state = p.apply(step, state)
        return True

    def replay_can_finish(self, node: Node, k: int, cycle: tuple[int, ...]) -> bool:
        """Quick necessary condition: the cycle holds a match for every remaining requirement."""
        locations = {loc for loc, _ in node.visits[k:]}
        if any(targets.isdisjoint(locations) for targets in self.bounds.remaining_waypoints[node.wi]):
            return False
        actions = set(cycle)
        if any(actions.isdisjoint(self.p.hint_matches[j]) for j in range(node.hk, self.k)):
            return False
        covered = node.det
        for index in actions:
            covered |= self.covers[index]
        return covered == self.full

    # ---------------------------------------------------------- main loop

    def run(self) -> Answer:
        started = time.perf_counter()
        reason = impossible_requirement(self.p, name_precondition=True)
        if reason:
            return Answer(Status.infeasible, reason=reason)
        counter = 0
        root = self.root()
        frontier = [(self.bounds.heuristic(root), self.bounds.length_bound(root), (), counter, root)]
        best_goal: Node | None = None
        furthest = root
        expanded = 0
        closed: set[tuple] = set()
        while frontier:
            _, _, _, _, node = heapq.heappop(frontier)
            if node.goal:
                return self.answer(Status.optimal, node, expanded)
            key = node.key()
            if key in closed:
                continue  # an equal-future prefix with smaller (cost, length, order) came first
            closed.add(key)
            expanded += 1
            if expanded > self.node_limit or (expanded % 512 == 0 and time.perf_counter() - started > self.time_limit):
                return self.answer(Status.timeout, best_goal, expanded, "search limit reached")
            if _progress(node) > _progress(furthest):
                furthest = node
            for child in self.expand(node):
                counter += 1
                f = child.g + self.bounds.heuristic(child)
                if child.goal and (best_goal is None or (child.g, len(child.trace), child.trace) < (best_goal.g, len(best_goal.trace), best_goal.trace)):
                    best_goal = child
                heapq.heappush(frontier, (f, len(child.trace) + self.bounds.length_bound(child), child.trace, counter, child))
        return Answer(Status.infeasible, reason=self.explain(furthest), nodes=expanded)

    def explain(self, node: Node) -> str:
        """Which requirement the most advanced prefix could not meet."""
        covered = [bool(node.det >> d & 1) for d in range(len(self.p.detached))]
        return (unmet_requirement(self.p, node.wi, node.hk, covered)
                or "no trace ends at a visit after which every requirement holds")

    def answer(self, status: Status, node: Node | None, expanded: int, reason: str | None = None) -> Answer:
        trace = decode(self.p, node) if node is not None else None
        return Answer(status, trace, reason, expanded)


def _fields(node: Node) -> dict:
    return {name: getattr(node, name) for name in Node.__dataclass_fields__}


def _progress(node: Node) -> int:
    return node.wi + node.hk + bin(node.det).count("1")


def decode(problem: TraceProblem, node: Node) -> Trace:
    """The trace of a goal node."""
    return Trace(
        actions=tuple(problem.candidates[i].action for i in node.trace),
        first_visits=len(node.visits),
        loop_start=node.loop_start,
        rejoins=node.rejoins,
    )


class AStarBackend(TimedBackend):
    """Exact reference search. Limits end in status ``timeout`` with the best trace found, never a hang."""

    name = "astar"

    def __init__(self, node_limit: int = 2_000_000, time_limit: float = 60.0) -> None:
        self.node_limit = node_limit
        self.time_limit = time_limit

    def search(self, problem: TraceProblem, time_limit: float) -> Answer:
        return _Search(problem, self.node_limit, time_limit).run()
