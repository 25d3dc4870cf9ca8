"""Static analysis of a trace problem for the bounded encoding: what it needs that no bound changes.

Reachability (the delete relaxation shared with A*), value domains, infeasibility found before
encoding, and the two bounds on first-visit positions ``encodings/README.md`` proves: the
*structural bound* (a cut lemma over visit signatures) and the *cost bound* (a trace with more
first-visit positions costs more).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from itertools import product
from typing import Iterator, Mapping

from tabula.synthesis.backends.base import impossible_requirement
from tabula.synthesis.problem import TraceProblem

__all__ = ["Analysis", "analyse"]

SIGNATURE_BUDGET = 200_000
"""Search steps allowed for the longest signature path; beyond, the node count bounds it."""


@dataclass(frozen=True)
class Analysis:
    """What the encoding needs that does not depend on the bound, and the bounds themselves."""

    problem: TraceProblem
    reachable: tuple[int, ...]
    """Candidates relaxed reachability can enable, in tie-breaking order."""
    moves: Mapping[str, int]
    """Move target -> candidate index of the move there (reachable moves only)."""
    nonmoves: tuple[int, ...]
    """Reachable candidates that are not moves."""
    written: tuple[int, ...]
    """State variables some reachable candidate writes."""
    domains: Mapping[int, tuple]
    """State variable -> the values it can hold (None: undefined)."""
    waypoint_matches: tuple[frozenset[int], ...]
    """Per waypoint, the reachable moves matching it."""
    hint_matches: tuple[frozenset[int], ...]
    """Per core command, the reachable candidates matching it."""
    detached_matches: tuple[frozenset[int], ...]
    """Per detached entity, the reachable candidates using it."""
    rejoin_targets: tuple[str, ...]
    """Places of earlier recordings' states a reachable move goes to."""
    objects: tuple[str, ...]
    """Physical arguments of reachable non-moves: what rule 5 may create."""
    rounds: int
    """Replay rounds a lasso may need: ``max(m, k)``."""
    structural_bound: int
    """No minimum-cost, fewest-action trace has more first-visit positions."""
    signature_path: int
    """The longest simple path in the visit-signature graph (``Λ``)."""
    min_actions: int = 0
    """First-visit actions every admissible trace has."""
    min_creation_cost: int = 0
    """Creation cost every admissible trace pays."""
    forced_objects: tuple[str, ...] = ()
    """Objects every admissible trace creates."""
    reason: str | None = None
    """Why no trace exists, when that is known before encoding."""

    def lower_bound(self, n: int) -> int | None:
        """The least cost of any trace with ``n`` first-visit positions (None: there is none).

        ``V >= 1`` moves and ``A = n - V >= min_actions`` actions, at most ``A`` of the visits
        non-empty, plus the creations every admissible trace makes (:func:`_creation_lower_bound`).
        """
        na, ew = self.problem.penalties.new_action, self.problem.penalties.empty_waypoint
        costs = [(n - v) * na + max(0, 2 * v - n) * ew for v in range(1, n - self.min_actions + 1)]
        return min(costs) + self.min_creation_cost if costs else None

    def cost_bound(self, cost: int) -> int:
        """The largest ``n <= structural_bound`` whose lower bound does not exceed ``cost``: no
        trace with more first-visit positions costs ``cost`` or less."""
        best = 1
        for n in range(1, self.structural_bound + 1):
            lb = self.lower_bound(n)
            if lb is not None and lb <= cost:
                best = n
        return best

    def initial_bound(self) -> int:
        """A first bound: two positions per distinct waypoint (a move and an action), one per hint and
        detached entity. Only a starting point: the driver grows it until the proof closes."""
        p = self.problem
        guess = 2 * max(1, len(set(p.waypoints))) + len(p.hints) + len(p.detached)
        return max(1, min(self.structural_bound, guess))


def analyse(problem: TraceProblem) -> Analysis:
    """Reachability (delete relaxation), value domains, prechecks and the structural bound."""
    p = problem
    reach = set(p.relaxed_applicable)  # the delete relaxation, shared with A*
    if p.penalties.new_action >= p.penalties.empty_waypoint:
        reach &= p.relevant  # an irrelevant action is never in an optimum (it cannot even spare a penalty)
    reachable = tuple(sorted(reach))
    cands = p.candidates
    moves = {cands[i].action.args[0]: i for i in reachable if cands[i].is_move}
    nonmoves = tuple(i for i in reachable if not cands[i].is_move)
    written = tuple(sorted({v for i in reachable for v, _ in cands[i].post}))
    k, j = len(p.hints), len(p.detached)
    lam = _signature_path(p, nonmoves)
    structural = max(1, 2 * len(moves) + (k + j) + (k + j + len(moves)) * lam)
    analysis = Analysis(
        problem=p, reachable=reachable, moves=moves, nonmoves=nonmoves, written=written,
        domains=_domains(p, reachable),
        waypoint_matches=tuple(frozenset(m & reach) for m in p.waypoint_matches),
        hint_matches=tuple(frozenset(m & reach) for m in p.hint_matches),
        detached_matches=tuple(frozenset(m & reach) for m in p.detached_matches),
        rejoin_targets=tuple(t for t in p.rejoin if t in moves),
        objects=tuple(dict.fromkeys(a for i in nonmoves for a in cands[i].physical_args)),
        rounds=max(len(p.waypoints), k), structural_bound=structural, signature_path=lam,
    )
    reason = _precheck(p, analysis)
    if reason is not None:
        return replace(analysis, reason=reason)
    creation_cost, forced = _creation_lower_bound(p, analysis)
    return replace(analysis, min_actions=_action_lower_bound(p, analysis), min_creation_cost=creation_cost,
                    forced_objects=forced)


def _domains(p: TraceProblem, reachable: tuple[int, ...]) -> dict[int, tuple]:
    """Per state variable, its initial value and every value a reachable candidate writes, in that order."""
    init = p.initial_state
    domains: dict[int, tuple] = {}
    for v in range(len(init)):
        values = [init[v]]
        for i in reachable:
            for w, val in p.candidates[i].post:
                if w == v and val not in values:
                    values.append(val)
        domains[v] = tuple(values)
    return domains


def _action_lower_bound(p: TraceProblem, a: Analysis) -> int:
    """Hints no move can match, with pairwise disjoint candidates: each needs its own action (one
    first-visit action may match several hints, in the first visits and in the replay, only if
    they share its candidate)."""
    chosen: list[frozenset[int]] = []
    for matches in a.hint_matches:
        if any(p.candidates[g].is_move for g in matches):
            continue
        if all(matches.isdisjoint(c) for c in chosen):
            chosen.append(matches)
    return len(chosen)


def _creation_lower_bound(p: TraceProblem, a: Analysis) -> tuple[int, tuple[str, ...]]:
    """Creation cost every admissible trace pays.

    An object the world does not hold, that is no waypoint and not the start, and that the robot
    can only come to carry by an action taking it as a physical argument, is created the first
    time it is used physically: used where it is not the visit's location, or at a visit of it
    (the move there creates it), or carried (picked up earlier, which is such a use). So every
    object that all candidates of some hint use is created (``forced``); on top of these, a hint
    whose candidates all use some further such object adds at least the cheapest of them (only one
    hint's share is counted, since several hints may share it).
    """
    cands = p.candidates
    carry = p.carry_index

    def unavoidable(o: str) -> bool:
        if o in p.world or o in p.waypoints or o == p.start or p.initial_state[carry] == o:
            return False
        return all(o in cands[g].physical_args for g in a.reachable if (carry, o) in cands[g].post)

    missing = {g: frozenset(o for o in cands[g].physical_args if unavoidable(o)) for g in a.reachable}
    forced: set[str] = set()
    for matches in a.hint_matches:
        if matches and not any(cands[g].is_move for g in matches):
            forced |= frozenset.intersection(*(missing[g] for g in matches))
    total = sum(p.creation_cost(o) for o in forced)
    extra = 0
    for matches in a.hint_matches:
        if matches and not any(cands[g].is_move for g in matches):
            extra = max(extra, min(min((p.creation_cost(o) for o in missing[g] - forced), default=0) for g in matches))
    return total + extra, tuple(sorted(forced))


def _precheck(p: TraceProblem, a: Analysis) -> str | None:
    """Requirements no reachable candidate can meet (sound: the relaxation over-approximates), and
    problems with no requirement at all (as A*: no visit is "the first after which rules 1-3 hold",
    the start not being a visit; a session rejects such recordings as bad input before that)."""
    if not (p.waypoints or p.hints or p.detached):
        return "nothing to do: there is no waypoint, core command or detached entity to meet"
    reason = impossible_requirement(p, name_precondition=False)
    if reason is not None:
        return reason
    for j, (w, matches) in enumerate(zip(p.waypoints, a.waypoint_matches)):
        if not matches:
            return f"waypoint {j + 1} ({w!r}) cannot be reached: no move to it or into it is possible"
    if not a.moves:
        return "there is nowhere to move: the sketch has no waypoint and the utterance names no place"
    return None


# ---------------------------------------------------------------- the signature graph

Signature = tuple[tuple, int]
"""The values of the variables non-moves write, and the bit mask of those written in the cycle so far."""


class _SignatureGraph:
    """Visit signatures and the non-moves between them (see :func:`_signature_path`)."""

    def __init__(self, p: TraceProblem, nonmoves: tuple[int, ...]) -> None:
        cands = p.candidates
        self.variables = tuple(sorted({v for i in nonmoves for v, _ in cands[i].post}))
        self.position = {v: n for n, v in enumerate(self.variables)}
        self.edges = [cands[i] for i in nonmoves if cands[i].post]
        init = p.initial_state
        domains = [[init[v]] + [val for g in self.edges for w, val in g.post if w == v] for v in self.variables]
        self.domains = [list(dict.fromkeys(d)) for d in domains]

    def nodes(self) -> list[Signature]:
        return [(vals, mask) for vals in product(*self.domains) for mask in range(1 << len(self.variables))]

    def successors(self, node: Signature) -> Iterator[Signature]:
        """Signatures one non-move leads to (preconditions on other variables assumed to hold)."""
        values, done = node
        for g in self.edges:
            if any(v in self.position and values[self.position[v]] not in (None, val) for v, val in g.pre):
                continue
            new = list(values)
            mask = done
            for v, val in g.post:
                new[self.position[v]] = val
                mask |= 1 << self.position[v]
            nxt = (tuple(new), mask)
            if nxt != node:
                yield nxt


def _signature_path(p: TraceProblem, nonmoves: tuple[int, ...]) -> int:
    """The longest simple path in the graph of visit signatures (see ``encodings/README.md``).

    A signature is the state of the variables non-moves write, together with the set of those
    variables written so far in the lasso's cycle (the replayed state agrees with the first one on
    exactly those). Non-moves that change a signature are its edges; preconditions on other variables
    are assumed to hold (an over-approximation, so the path is an upper bound). Past the search
    budget, the number of signatures bounds it.
    """
    graph = _SignatureGraph(p, nonmoves)
    if not graph.variables:
        return 0
    nodes = graph.nodes()
    search = _LongestPath(graph, SIGNATURE_BUDGET)
    try:
        for node in nodes:
            search.visit(node, 0, {node})
    except _Budget:
        return len(nodes) - 1
    return search.best


class _Budget(Exception):
    """The longest-path search ran out of steps."""


class _LongestPath:
    """Depth-first search for the longest simple path, within a step budget."""

    def __init__(self, graph: _SignatureGraph, budget: int) -> None:
        self.graph = graph
        self.budget = budget
        self.best = 0

    def visit(self, node: Signature, depth: int, on_path: set[Signature]) -> None:
        self.best = max(self.best, depth)
        self.budget -= 1
        if self.budget < 0:
            raise _Budget
        for nxt in self.graph.successors(node):
            if nxt not in on_path:
                on_path.add(nxt)
                self.visit(nxt, depth + 1, on_path)
                on_path.discard(nxt)
