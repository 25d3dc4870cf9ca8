"""A*'s admissible lower bounds on what a trace prefix still has to pay and to do.

:meth:`Bounds.heuristic` bounds the cost still to come, :meth:`Bounds.length_bound` the number of
actions; both are admissible (never above the truth), so A* pops goals in (cost, length, order)
order (see :mod:`.astar`). The tables here depend on the problem only and are computed once.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from tabula.synthesis.problem import TraceProblem

if TYPE_CHECKING:
    from tabula.synthesis.backends.astar import Node

__all__ = ["Bounds"]


class Bounds:
    """The admissible bounds of one problem, with the tables they read."""

    def __init__(self, problem: TraceProblem) -> None:
        self.p = problem
        self.m = len(problem.waypoints)
        self.k = len(problem.hints)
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
