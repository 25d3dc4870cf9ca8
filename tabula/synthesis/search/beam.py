"""A fast first answer: beam search over the same keys and bounds as the exact search.

Layer by layer (one more action per layer) it keeps the ``width`` prefixes with the smallest
``cost + bound`` (then the most progress; on a sketch that revisits a region, where a lasso's replay makes
most of the length, then the smallest length bound; then candidate order), and remembers the cheapest
trace that ends, the shortest of those. (Measured on the ladder's 18 loop rungs: with the length bound in
the ranking every first answer has the optimal length, where without it six were 6-52 actions too long, and
Z3's probes took seconds to find a shorter trace; on open sketches it made first answers dearer.) It
proves nothing; it gives the exact search an incumbent, the solver backends a
solution hint and an upper bound, and a time-limited solve an answer early.
"""

from __future__ import annotations

import time

from tabula.synthesis.search.bounds import INF, Bounds
from tabula.synthesis.search.space import STEP, Space
from tabula.synthesis.search.tables import Tables
from tabula.synthesis.search.traces import Built, build

__all__ = ["first_answer", "WIDTH"]

WIDTH = 4
"""Prefixes kept per layer (measured over the reference suite and the ladder: 4 finds a trace for
every problem, within 3% of the optimum in total, at a third of the time 12 takes)."""


def first_answer(tables: Tables, deadline: float, width: int = WIDTH, lower: int = 0, bounds: Bounds | None = None,
                 seen: dict[tuple, tuple[int, int]] | None = None) -> tuple[int, Built] | None:
    """The cheapest trace the beam finds before ``deadline`` (the shortest, then the first in candidate order,
    of those it finds that cheap), with its cost; None if it finds none. It stops early at a trace of cost
    ``lower`` (a proven lower bound: nothing cheaper exists).

    ``bounds`` and ``seen`` (key -> its cost and length bounds) may be shared by beams of several widths over one
    problem: a wider beam keeps the narrower one's prefixes, and the bounds of a key never change."""
    space = Space(tables)
    bounds = Bounds(tables) if bounds is None else bounds
    seen = {} if seen is None else seen
    layer = [(0, (), space.root())]
    best: tuple[tuple, tuple, object] | None = None  # ((cost, length, labels), key, edge) of the best end
    depth_cap = 4 * (tables.m + tables.k + len(tables.p.detached) + 2) + 8
    revisits = len(set(tables.p.waypoints)) < len(tables.p.waypoints)
    for _ in range(depth_cap):
        if not layer or time.perf_counter() > deadline or (best is not None and best[0][0] <= lower):
            break
        ranked: dict[tuple, tuple] = {}
        for g, labels, key in layer:
            for e in space.expand(key):
                total = g + e.cost
                if e.kind != STEP:
                    ends = (total, len(labels) + e.length, labels)
                    if best is None or ends < best[0]:
                        best = (ends, key, e)
                    continue
                h = seen.get(e.child)
                if h is None:
                    h = seen[e.child] = bounds.evaluate(e.child)
                if h[0] >= INF or (best is not None and total + h[0] >= best[0][0]):
                    continue
                ck = e.child[:9]
                rank = (total + h[0], -_progress(ck), h[1] if revisits else 0, labels + (e.label,))
                entry = rank + (e.child[8] is not None, total, e.child)
                if ck not in ranked or entry[:5] < ranked[ck][:5]:
                    ranked[ck] = entry
        kept = sorted(ranked.values(), key=lambda entry: entry[:5])[:width]
        layer = [(total, labels, child) for _, _, _, labels, _, total, child in kept]
    if best is None:
        return None
    (total, _, labels), key, edge = best
    return total, build(tables, list(labels), key, edge)


def _progress(ck: tuple) -> int:
    return ck[1] + ck[2] + bin(ck[3]).count("1")
