"""The exact search: A* over keys, ordered by (cost, length, trace) (docs/synthesis.md).

A node is a trace prefix; its key (:mod:`.space`) fixes its future exactly, so of two prefixes with
one key only the one that comes first in (cost, length, candidate order) can start the answer, and
the other is dropped. Nodes are popped by ``(g + cost bound, length + length bound, trace)``; both
bounds are admissible (:mod:`.bounds`; the length bound for the continuations that cost what the
cost bound says, which is all the order needs), and a prefix sorts before its extensions, so the
first goal popped is the cheapest trace, then the shortest, then the smallest (docs/semantics.md,
"Tie-breaking").

Keys are finitely many, so the search ends. :meth:`Search.run` stops at a node or time limit and
can be resumed; until then it keeps the cheapest goal it has seen, and the smallest priority left
on the frontier is a proven lower bound on the optimum.
"""

from __future__ import annotations

import heapq
import time
from dataclasses import dataclass

from tabula.synthesis.search.bounds import INF, Bounds
from tabula.synthesis.search.space import STEP, Space
from tabula.synthesis.search.tables import Tables
from tabula.synthesis.search.traces import Built, build

__all__ = ["Limits", "Outcome", "Search"]

_NONE: frozenset = frozenset()


@dataclass(frozen=True)
class Limits:
    """When to stop: a wall-clock deadline (``time.perf_counter``) and a node budget."""

    deadline: float
    nodes: int


@dataclass(frozen=True)
class Outcome:
    """What the search established: the best trace it has, whether it is the answer, a bound."""

    best: Built | None
    cost: int | None
    exact: bool
    """True: ``best`` is the tie-break-minimal optimum (or, with no trace, infeasibility is proved)."""
    lower_bound: int | None
    nodes: int
    furthest: tuple | None = None
    """Infeasible: the key that got furthest, to name the requirement that cannot be met."""


@dataclass(frozen=True)
class _Goal:
    """A goal pushed on the frontier: the prefix's candidates, the key it ends from, the edge."""

    labels: tuple[int, ...]
    key: tuple
    edge: object


class Search:
    """One A* run over one problem, resumable across :meth:`run` calls."""

    def __init__(self, tables: Tables) -> None:
        self.t = tables
        self.space = Space(tables)
        self.bounds = Bounds(tables)
        root = self.space.root()
        h, hl = self.bounds.evaluate(root)
        self.heap: list = [(h, hl, (), 0, 0, root, _NONE)] if h < INF else []
        self.closed: set = set()
        self.best: tuple[int, _Goal] | None = None
        self.furthest: tuple | None = None
        self.nodes = 0
        self.counter = 0
        self.done: Outcome | None = None

    def run(self, limits: Limits, incumbent: tuple[int, Built] | None = None) -> Outcome:
        """Search until the answer is proved or a limit is reached; ``incumbent`` is a known trace
        and its cost, returned at a limit if it is the cheapest known."""
        if self.done is not None:
            return self.done
        while self.heap:
            f, fl, labels, _, g, item, seen = heapq.heappop(self.heap)
            if isinstance(item, _Goal):
                built = build(self.t, list(item.labels), item.key, item.edge)
                self.done = Outcome(built, f, True, f, self.nodes)
                return self.done
            if item in self.closed:
                continue  # an equal-future prefix earlier in (cost, length, order) came first
            if self.nodes >= limits.nodes or time.perf_counter() > limits.deadline:
                heapq.heappush(self.heap, (f, fl, labels, 0, g, item, seen))
                return self.stopped(f, incumbent)
            self.closed.add(item)
            self.nodes += 1
            if self.furthest is None or _progress(item) > _progress(self.furthest):
                self.furthest = item
            self.expand(g, labels, item, seen)
        self.done = Outcome(None, None, True, None, self.nodes, self.furthest)
        return self.done

    def expand(self, g: int, labels: tuple, item: tuple, seen: frozenset) -> None:
        length = len(labels)
        for e in self.space.expand(item):
            self.counter += 1
            total = g + e.cost
            if e.kind != STEP:
                goal = _Goal(labels, item, e)
                if self.best is None or total < self.best[0]:
                    self.best = (total, goal)
                trace = labels if e.label < 0 else labels + (e.label,)  # decides among equal goals
                heapq.heappush(self.heap, (total, length + e.length, trace, self.counter, total, goal, _NONE))
                continue
            child = e.child
            if child in self.closed:
                continue
            child_seen = _within_visit(seen, item, child)
            if child_seen is None:
                continue
            h, hl = self.bounds.evaluate(child)
            if h >= INF:
                continue
            entry = (total + h, length + 1 + hl, labels + (e.label,), self.counter, total, child, child_seen)
            heapq.heappush(self.heap, entry)

    def stopped(self, lower: int, incumbent) -> Outcome:
        """A limit was reached: the cheaper of the best goal seen and the incumbent, and the bound."""
        found = None
        if self.best is not None:
            goal = self.best[1]
            found = (self.best[0], build(self.t, list(goal.labels), goal.key, goal.edge))
        if incumbent is not None and (found is None or incumbent[0] < found[0]):
            found = incumbent
        if found is None:
            return Outcome(None, None, False, lower, self.nodes)
        return Outcome(found[1], found[0], False, min(lower, found[0]), self.nodes)


def _within_visit(seen: frozenset, key: tuple, child: tuple) -> frozenset | None:
    """The cost keys a marked prefix's current visit has been through, with the child's; None when
    the child repeats one. Cutting the actions since then leaves a trace that costs no more and is
    shorter (the cycle, and so the replay, is shorter too): the repeat is never part of an optimum."""
    if child[8] is None:
        return _NONE
    if child[4] != key[4] or key[8] is None:  # a new visit (or the mark just made)
        return frozenset((child[:9],))
    ck = child[:9]
    if ck in seen:
        return None
    return seen | {ck}


def _progress(key: tuple) -> int:
    return key[1] + key[2] + bin(key[3]).count("1")
