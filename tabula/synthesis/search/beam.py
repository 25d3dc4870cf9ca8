"""A fast first answer: beam search over the same keys and bounds as the exact search.

Layer by layer (one more action per layer) it keeps the ``width`` prefixes with the smallest
``cost + bound`` (then the most progress, then candidate order), and remembers the cheapest trace
that ends. It proves nothing; it gives the exact search an incumbent, the solver backends a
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
                 seen: dict[tuple, int] | None = None) -> tuple[int, Built] | None:
    """The cheapest trace the beam finds before ``deadline``, with its cost; None if it finds none.
    It stops early at a trace of cost ``lower`` (a proven lower bound: nothing cheaper exists).

    ``bounds`` and ``seen`` (key -> its cost bound) may be shared by beams of several widths over one problem:
    a wider beam keeps the narrower one's prefixes, and the bound of a key never changes."""
    space = Space(tables)
    bounds = Bounds(tables) if bounds is None else bounds
    seen = {} if seen is None else seen
    layer = [(0, (), space.root())]
    best: tuple[int, tuple, tuple, object] | None = None
    depth_cap = 4 * (tables.m + tables.k + len(tables.p.detached) + 2) + 8
    for _ in range(depth_cap):
        if not layer or time.perf_counter() > deadline or (best is not None and best[0] <= lower):
            break
        ranked: dict[tuple, tuple] = {}
        for g, labels, key in layer:
            for e in space.expand(key):
                total = g + e.cost
                if e.kind != STEP:
                    if best is None or (total, labels) < (best[0], best[1]):
                        best = (total, labels, key, e)
                    continue
                h = seen.get(e.child)
                if h is None:
                    h = seen[e.child] = bounds.evaluate(e.child)[0]
                if h >= INF or (best is not None and total + h >= best[0]):
                    continue
                ck = e.child[:9]
                entry = (total + h, -_progress(ck), labels + (e.label,), e.child[8] is not None, total, e.child)
                if ck not in ranked or entry[:4] < ranked[ck][:4]:
                    ranked[ck] = entry
        kept = sorted(ranked.values(), key=lambda entry: entry[:4])[:width]
        layer = [(total, labels, child) for _, _, labels, _, total, child in kept]
    if best is None:
        return None
    total, labels, key, edge = best
    return total, build(tables, list(labels), key, edge)


def _progress(ck: tuple) -> int:
    return ck[1] + ck[2] + bin(ck[3]).count("1")
