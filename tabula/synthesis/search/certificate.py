"""A tie-break certificate from the exact search's bounds: no trace of an optimum's cost and length is smaller.

Given a trace whose cost ``C`` and length ``L`` are proved optimal, a smaller trace of that cost and length
(docs/semantics.md, "Tie-breaking") would equal it on some first positions and then hold a smaller candidate,
or end earlier with a whole trace (replay included) that compares smaller. The certificate walks the keys
(:mod:`.space`) along the trace's own candidates and, at each position, rules out every smaller option by the
admissible bounds (:mod:`.bounds`): a smaller first-visit candidate whose key's bounds exceed ``(C, L)``, or
whose continuations a short look-ahead (at most :data:`LOOKAHEAD` keys, pruned by the same bounds) finds
none of. An earlier end is built and compared. It never finds a trace: it proves, or names the options it
could not rule out, and a solver backend settles those (docs/synthesis.md, "Tie-break certificates").
"""

from __future__ import annotations

from typing import Callable, Sequence

from tabula.synthesis.search.bounds import INF, Bounds
from tabula.synthesis.search.space import STEP, Edge, Space
from tabula.synthesis.search.tables import Tables
from tabula.synthesis.search.traces import build

__all__ = ["LOOKAHEAD", "is_least", "open_options"]

LOOKAHEAD = 64
"""Keys the look-ahead may expand in all before the certificate gives up (measured: the reference suite's
optima need 0-5, the ladder's none)."""


def is_least(tables: Tables, bounds: Bounds, indices: Sequence[int], cost: int, length: int,
             lookahead: int = LOOKAHEAD, seen: dict[tuple, tuple[int, int]] | None = None) -> bool:
    """True: no trace that costs ``cost`` and has ``length`` actions is smaller than ``indices`` in
    candidate order. ``cost`` and ``length`` must be proved optimal (no cheaper trace; none as cheap is
    shorter). False: not proved (a smaller one may exist)."""
    return open_options(tables, bounds, indices, cost, length, lookahead, seen) == frozenset()


def open_options(tables: Tables, bounds: Bounds, indices: Sequence[int], cost: int, length: int,
                 lookahead: int = LOOKAHEAD, seen: dict[tuple, tuple[int, int]] | None = None,
                 ) -> frozenset[tuple[int, int]] | None:
    """Where a smaller trace of ``cost`` and ``length`` (both proved optimal) may leave ``indices``: the pairs
    ``(t, g)`` of a position and a smaller candidate there that the bounds do not rule out (empty: ``indices``
    is the least). None: a smaller trace (or a cheaper or shorter one, so the claim was no optimum) ends the
    first visits earlier; then nothing is ruled out.

    Why it is sound: a smaller trace equals ``indices`` up to some position ``t``. If its first visits go past
    ``t``, they hold a smaller candidate at ``t`` after the first visits ``indices[:t]``: a path of keys (the
    exact search finds the least optimum on one) whose bounds never exceed ``(cost, length)``, ruled out only
    when the bounds, or a look-ahead pruned by them, leave no continuation. Otherwise its first visits are
    ``indices[:n]`` for some ``n <= t`` and it ends there: every such end is built and compared. Of two prefixes
    with one key only the cheaper can start an optimum, so one prefix per key is kept.

    ``seen`` (key -> its bounds) may be shared with the beam search of the same problem (:mod:`.beam`)."""
    space = Space(tables)
    evaluate = _cached(bounds, {} if seen is None else seen)
    budget = [lookahead]
    best = tuple(indices)
    opened: set[tuple[int, int]] = set()
    frontier = {space.root(): 0}
    for t in range(length + 1):
        following: dict[tuple, int] = {}
        for key, g in frontier.items():
            for e in space.expand(key):
                total = g + e.cost
                if e.kind != STEP:
                    if total <= cost and _ends_smaller(tables, best, t, key, e, total < cost, length):
                        return None
                    continue
                if t >= length or e.label > best[t] or (t, e.label) in opened:
                    continue
                h, h_len = evaluate(e.child)
                if not _fits(total + h, t + 1 + h_len, cost, length):
                    continue
                if e.label < best[t]:
                    if not _no_completion(space, evaluate, e.child, total, t + 1, cost, length, budget):
                        opened.add((t, e.label))
                elif following.get(e.child, INF) > total:
                    following[e.child] = total
        frontier = following
        if not frontier:
            break
    return frozenset(opened)


def _fits(cost_bound: int, length_bound: int, cost: int, length: int) -> bool:
    """Whether a key with these bounds may still lead to a trace of ``cost`` and ``length``: its length bound
    holds for the continuations that cost what its cost bound says."""
    return cost_bound < cost or (cost_bound == cost and length_bound <= length)


def _ends_smaller(tables: Tables, best: tuple, t: int, key: tuple, edge: Edge, cheaper: bool, length: int) -> bool:
    """Whether ending after the first visits ``best[:t]`` by ``edge`` (at no more than the cost) gives a trace of
    ``length`` actions smaller than ``best``, or a cheaper or shorter one (then the claimed optimum was not one,
    and nothing is proved)."""
    ends = t + edge.length
    if cheaper or ends < length:
        return True
    return ends == length and build(tables, list(best[:t]), key, edge).indices < best


def _cached(bounds: Bounds, seen: dict[tuple, tuple[int, int]]) -> Callable[[tuple], tuple[int, int]]:
    """``bounds.evaluate`` remembering each key's bounds in ``seen``."""
    def evaluate(key: tuple) -> tuple[int, int]:
        found = seen.get(key)
        if found is None:
            found = seen[key] = bounds.evaluate(key)
        return found
    return evaluate


def _no_completion(space: Space, evaluate: Callable[[tuple], tuple[int, int]], key: tuple, g: int, depth: int,
                   cost: int, length: int, budget: list[int]) -> bool:
    """True: no continuation of ``key`` (reached at cost ``g`` after ``depth`` actions) ends at ``cost`` and
    ``length`` or less; False: one may (found, or the look-ahead's budget ran out)."""
    reached: dict[tuple, tuple[int, int]] = {key: (g, depth)}
    stack = [(key, g, depth)]
    while stack:
        key, g, depth = stack.pop()
        budget[0] -= 1
        if budget[0] < 0:
            return False
        for e in space.expand(key):
            total = g + e.cost
            if e.kind != STEP:
                if total <= cost and depth + e.length <= length:
                    return False
                continue
            if depth + 1 > length:
                continue
            h, h_len = evaluate(e.child)
            if not _fits(total + h, depth + 1 + h_len, cost, length):
                continue
            old = reached.get(e.child)
            if old is not None and old[0] <= total and old[1] <= depth + 1:
                continue  # the same future, reached no dearer and no later
            reached[e.child] = (total, depth + 1)
            stack.append((e.child, total, depth + 1))
    return True
