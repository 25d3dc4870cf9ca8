"""A* reference backend: exact best-first search over trace prefixes.

A node is a trace prefix. Its successors append one candidate action: a non-move action at
the current visit, a move that starts a new first visit, a move back to a visited location
(which closes the lasso: the rest of the trace is the forced replay of the cycle, simulated to
the first visit after which rules 1-3 hold), or, for an attached recording, a move into a state
an earlier recording already has.

Nodes are ordered by ``(g + h, length + h_len, trace)``, where the trace compares action by
action in the documented tie-breaking order (candidate indices are sorted in that order). ``h``
and ``h_len`` are admissible lower bounds on the cost and on the number of actions still to come
(see :meth:`_Search.heuristic`, :meth:`_Search.length_bound`), so the first goal popped has minimum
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
from tabula.synthesis.problem import Grounded, State, TraceProblem
from tabula.synthesis.result import Cost, Stats, Status, SynthesisResult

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
        self.share = [
            [bool(a & b) for b in problem.hint_matches] for a in problem.hint_matches
        ]
        names = list(dict.fromkeys(problem.waypoints))
        targets = {
            w: frozenset(t for t in problem.move_targets if problem.matches_waypoint(t, w)) | {w} for w in names
        }
        self.remaining_waypoints = [
            tuple(targets[w] for w in dict.fromkeys(problem.waypoints[i:])) for i in range(self.m + 1)
        ]
        self.targets = targets
        self._replay_cache: dict[tuple, int] = {}
        self.distinct_remaining = [len(set(problem.waypoints[i:])) for i in range(self.m + 1)]
        self.nested = any(problem.world.is_inside(a, b) for a in names for b in names if a in problem.world)
        self.required = [self._common_preconditions(m) for m in problem.hint_matches]
        achievers: dict[tuple[int, object], set[int]] = {}
        for g in problem.candidates:
            for fact in g.post:
                achievers.setdefault(fact, set()).add(g.index)
        self.support = [
            tuple(
                (var, value, frozenset(achievers[(var, value)]))
                for var, value in sorted(req, key=repr)
                if achievers.get((var, value)) and all(not problem.candidates[i].is_move for i in achievers[(var, value)])
            )
            for req in self.required
        ]
        self.hinted_from = [
            frozenset().union(*problem.hint_matches[j:]) for j in range(len(problem.hints) + 1)
        ]
        self.needs_object = [self._common_missing_objects(m) for m in problem.hint_matches]
        self.free_hint = [any(problem.candidates[i].is_move for i in m) for m in problem.hint_matches]

    def _common_preconditions(self, matches: frozenset[int]) -> frozenset[tuple[int, object]]:
        """Preconditions every candidate of a hint has: they must hold before the hint is met."""
        pres = [frozenset(self.p.candidates[i].pre) for i in matches]
        return frozenset.intersection(*pres) if pres else frozenset()

    def _common_missing_objects(self, matches: frozenset[int]) -> frozenset[str]:
        """Physical arguments not in the world that every candidate of a hint uses: each must be created."""
        p = self.p
        sets = [frozenset(a for a in p.candidates[i].physical_args if a not in p.world) for i in matches]
        if any(p.candidates[i].is_move for i in matches):
            return frozenset()
        return frozenset.intersection(*sets) if sets else frozenset()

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
        if not self.replay_can_finish(node, k, cycle):
            return None
        state, wi, hk, det = node.state, node.wi, node.hk, node.det
        replayed: list[int] = []
        rounds = (self.m - wi) + (self.k - hk) + bin(self.full & ~det).count("1") + 2
        for _ in range(rounds):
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

    def replay_can_finish(self, node: Node, k: int, cycle: tuple[int, ...]) -> bool:
        """Quick necessary condition: the cycle holds a match for every remaining requirement."""
        locations = {loc for loc, _ in node.visits[k:]}
        if any(targets.isdisjoint(locations) for targets in self.remaining_waypoints[node.wi]):
            return False
        actions = set(cycle)
        if any(actions.isdisjoint(self.p.hint_matches[j]) for j in range(node.hk, self.k)):
            return False
        covered = node.det
        for index in actions:
            covered |= self.covers[index]
        return covered == self.full

    # ---------------------------------------------------------- heuristic

    def heuristic(self, node: Node) -> int:
        """Admissible lower bound on the cost still to pay (see module docstring)."""
        if node.goal:
            return 0
        new_visits = self.unreached_waypoints(node)
        if self.p.rejoin and new_visits and node.mark is None:
            new_visits -= 1
        if node.visits and not node.has_action:
            new_visits += 1
        actions = self.unmatched_hint_lower_bound(node) + self.support_lower_bound(node, replayable=True)
        creations = self.creation_lower_bound(node)
        spread = self.na * actions + self.ew * max(0, new_visits - actions)
        filled = self.na * max(actions, new_visits)
        return min(spread, filled) + creations

    def support_lower_bound(self, node: Node, replayable: bool = False) -> int:
        """1 when a remaining hint needs a precondition that only a non-move action outside every
        remaining hint can establish (putting needs a grab first), else 0.

        With ``replayable``, for the cost: a maker in the cycle may come free from a replay."""
        hinted = self.hinted_from[node.hk]
        if replayable and node.mark is not None:
            hinted = hinted | set(node.cycle)
        state = node.state
        for j in range(node.hk, self.k):
            for var, value, makers in self.support[j]:
                have = state[var]
                if have is not None and have != value and makers.isdisjoint(hinted):
                    return 1
        return 0

    def creation_lower_bound(self, node: Node) -> int:
        """Objects not in the world that remaining hints must use and the trace has not created yet."""
        if node.hk >= self.k:
            return 0
        made = {name for name, _ in node.created}
        needed = set().union(*self.needs_object[node.hk :]) - made
        return self.p.penalties.creation * len(needed)

    def unreached_waypoints(self, node: Node) -> int:
        """Distinct remaining waypoints no location of the (possible) cycle matches: each needs a new visit.

        A replay only repeats the cycle, which starts at the mark: for a marked prefix the cycle's
        locations may match remaining waypoints again; an unmarked prefix may still mark a later visit,
        so its cycle can only hold new visits and every distinct remaining waypoint needs one.
        """
        if node.mark is None:
            count = self.distinct_remaining[node.wi]
            return min(count, 1) if self.nested else count
        cycle = {loc for loc, _ in node.visits[node.mark :]}
        count = sum(1 for targets in self.remaining_waypoints[node.wi] if targets.isdisjoint(cycle))
        return min(count, 1) if self.nested else count

    def length_bound(self, node: Node) -> int:
        """Admissible lower bound on actions still to come: each remaining waypoint needs its own move,
        each remaining hint no move can match its own non-move action, and a needed support action
        (see :meth:`support_lower_bound`) one more."""
        if node.goal:
            return 0
        actions = sum(1 for j in range(node.hk, self.k) if not self.free_hint[j])
        plain = (self.m - node.wi) + actions + self.support_lower_bound(node)
        if node.mark is None:
            return plain
        return max(plain, self.replay_length_bound(node))

    def replay_length_bound(self, node: Node) -> int:
        """A marked prefix closes its lasso: a lower bound on the moves and replayed actions still to come.

        The remaining waypoints are matched by new first visits (a prefix of them, one move each) and
        then by the replay, which runs through the cycle from the marked visit, in order, round after
        round, replaying every visit's actions. A waypoint no cycle location matches is counted as one
        move of a new visit, placed where it costs nothing extra (an optimistic choice, so the bound holds).
        """
        cycle = tuple((loc, pos) for loc, pos in node.visits[node.mark :])
        key = (node.wi, node.visited, cycle, len(node.trace))
        cached = self._replay_cache.get(key)
        if cached is not None:
            return cached
        ends = [pos for _, pos in cycle[1:]] + [len(node.trace)]
        sizes = [end - pos for (_, pos), end in zip(cycle, ends)]  # the visit's move and its actions
        locations = [loc for loc, _ in cycle]
        remaining = self.p.waypoints[node.wi :]
        best = None
        for j in range(len(remaining) + 1):
            if j and self.targets[remaining[j - 1]] <= node.visited:
                break  # that waypoint has no unvisited place left: a first visit cannot match it
            length, at, skipped = 0, -1, 0
            for w in remaining[j:]:
                targets = self.targets[w]
                step = next((d for d in range(1, len(locations) + 1) if locations[(at + d) % len(locations)] in targets), None)
                if step is None:
                    skipped += 1
                    continue
                for d in range(1, step + 1):
                    length += sizes[(at + d) % len(locations)]
                at = (at + step) % len(locations)
            total = j + skipped + length
            best = total if best is None else min(best, total)
        self._replay_cache[key] = best or 0
        return best or 0

    def unmatched_hint_lower_bound(self, node: Node) -> int:
        """Size of a set of remaining hints that no trace action matches and that share no candidate."""
        present = set(node.cycle)  # only a replay reuses actions, and it replays the cycle
        chosen: list[int] = []
        for j in range(node.hk, self.k):
            if self.free_hint[j] or present & self.p.hint_matches[j]:
                continue
            if all(not self.share[j][c] for c in chosen):
                chosen.append(j)
        return len(chosen)

    # ---------------------------------------------------------- main loop

    def run(self) -> SynthesisResult:
        started = time.perf_counter()
        reason = self.precheck()
        if reason:
            return self.result(Status.infeasible, None, started, 0, reason)
        counter = 0
        root = self.root()
        frontier = [(self.heuristic(root), self.length_bound(root), (), counter, root)]
        best_goal: Node | None = None
        furthest = root
        expanded = 0
        closed: set[tuple] = set()
        while frontier:
            _, _, _, _, node = heapq.heappop(frontier)
            if node.goal:
                return self.result(Status.optimal, node, started, expanded)
            key = node.key()
            if key in closed:
                continue  # an equal-future prefix with smaller (cost, length, order) came first
            closed.add(key)
            expanded += 1
            if expanded > self.node_limit or (expanded % 512 == 0 and time.perf_counter() - started > self.time_limit):
                status = Status.timeout
                return self.result(status, best_goal, started, expanded, "search limit reached")
            if _progress(node) > _progress(furthest):
                furthest = node
            for child in self.expand(node):
                counter += 1
                f = child.g + self.heuristic(child)
                if child.goal and (best_goal is None or (child.g, len(child.trace), child.trace) < (best_goal.g, len(best_goal.trace), best_goal.trace)):
                    best_goal = child
                heapq.heappush(frontier, (f, len(child.trace) + self.length_bound(child), child.trace, counter, child))
        return self.result(Status.infeasible, None, started, expanded, self.explain(furthest))

    def precheck(self) -> str | None:
        """Requirements no candidate action can ever meet, found before searching."""
        p = self.p
        for j, (hint, matches) in enumerate(zip(p.hints, p.hint_matches)):
            alts = " or ".join(a.describe() for a in hint.alternatives)
            if not matches:
                return f"core command {j + 1} ({alts}) matches no action the robot can take in this world"
            if not matches & p.relaxed_applicable:
                blocked = p.blocked_precondition(p.candidates[min(matches)])
                return f"core command {j + 1} ({alts}) can never run: no reachable state has {blocked}"
        for e, matches in zip(p.detached, p.detached_matches):
            if not matches:
                return f"the entity {e!r} named in the utterance is not an argument of any action the robot can take"
            if not matches & p.relaxed_applicable:
                blocked = p.blocked_precondition(p.candidates[min(matches)])
                return f"the entity {e!r} named in the utterance can never be used: no reachable state has {blocked}"
        return None

    def explain(self, node: Node) -> str:
        """Which requirement the most advanced prefix could not meet."""
        p = self.p
        if node.wi < self.m:
            return f"waypoint {node.wi + 1} ({p.waypoints[node.wi]!r}) cannot be reached with every earlier requirement met"
        if node.hk < self.k:
            alts = " or ".join(a.describe() for a in p.hints[node.hk].alternatives)
            return f"core command {node.hk + 1} ({alts}): no reachable state meets its preconditions"
        missing = [e for d, e in enumerate(p.detached) if not node.det >> d & 1]
        if not missing:
            return "no trace ends at a visit after which every requirement holds"
        return f"the entity {missing[0]!r} cannot be used with every other requirement met"

    def result(self, status: Status, node: Node | None, started: float, expanded: int, reason: str | None = None) -> SynthesisResult:
        stats = Stats(backend="astar", seconds=time.perf_counter() - started, nodes=expanded)
        if node is None:
            return SynthesisResult(status=status, reason=reason, stats=stats)
        trace = decode(self.p, node)
        from tabula.synthesis.checker import evaluate

        report = evaluate(self.p, trace)
        return SynthesisResult(
            status=status, trace=trace, cost=report.cost, created=report.created, stats=stats,
            reason=None if status is Status.optimal else reason,
        )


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


class AStarBackend:
    """Exact reference search. Limits end in status ``timeout`` with the best trace found, never a hang."""

    name = "astar"

    def __init__(self, node_limit: int = 2_000_000, time_limit: float = 60.0) -> None:
        self.node_limit = node_limit
        self.time_limit = time_limit

    def solve(self, problem: TraceProblem, *, time_limit: float | None = None) -> SynthesisResult:
        return _Search(problem, self.node_limit, time_limit or self.time_limit).run()
