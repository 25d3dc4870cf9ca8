"""Traces from the candidates a search chose: the first visits, then how the trace ends.

A lasso's replay is simulated here, on the concrete cycle: round after round from the marked visit
until rules 1-3 hold at a visit end (docs/semantics.md, "Revisits and lassos"). The search predicted
that it finishes; the independent checker judges the result.
"""

from __future__ import annotations

from dataclasses import dataclass

from tabula.errors import SynthesisError
from tabula.model.trace import Trace
from tabula.synthesis.search.space import CLOSE, REJOIN, Edge
from tabula.synthesis.search.tables import DISABLED, Tables

__all__ = ["Built", "build"]


@dataclass(frozen=True)
class Built:
    """A complete trace and its candidate indices (the tie-breaking order compares those)."""

    trace: Trace
    indices: tuple[int, ...]
    prefix: tuple[int, ...] = ()
    """The first visits' candidate indices."""
    close: int | None = None
    """The position in ``prefix`` of the move the lasso closes at."""
    rejoin: str | None = None
    """The place the final move rejoins an earlier program at."""


def build(t: Tables, labels: list[int], key: tuple, edge: Edge) -> Built:
    """The trace whose first visits are ``labels``, ended by ``edge`` from ``key``."""
    firsts = list(dict.fromkeys(t.move_target[c] for c in labels if t.is_move[c]))
    indices = list(labels)
    loop_start = start = rejoin = None
    if edge.kind == REJOIN:
        indices.append(edge.label)
        rejoin = t.targets[t.move_target[edge.label]]
    elif edge.kind == CLOSE:
        start = next(i for i, c in enumerate(labels) if t.is_move[c] and t.move_target[c] == t.move_target[edge.label])
        indices.extend(_replay(t, labels, start))
        loop_start = firsts.index(t.move_target[edge.label])
    trace = Trace(
        actions=tuple(t.p.candidates[c].action for c in indices),
        first_visits=len(firsts),
        loop_start=loop_start,
        rejoins=edge.kind == REJOIN,
    )
    return Built(trace, tuple(indices), tuple(labels), start, rejoin)


def _replay(t: Tables, labels: list[int], start: int) -> list[int]:
    """The replayed actions: the cycle ``labels[start:]`` repeated until rules 1-3 hold at a visit end."""
    sid, w, h, det = t.root_state, 0, 0, 0
    for c in labels:
        sid, w, h, det = _apply(t, sid, w, h, det, c)
    cycle = labels[start:]
    out: list[int] = []
    for _ in range(t.m + t.k + 2):
        sid = t.rewait(sid)  # each round waits for the trigger again
        for pos, c in enumerate(cycle):
            sid, w, h, det = _apply(t, sid, w, h, det, c)
            out.append(c)
            ends = pos + 1 == len(cycle) or t.is_move[cycle[pos + 1]]
            if ends and t.met(w, h, det):
                return out
    raise SynthesisError(f"astar: the replay of the cycle {cycle} does not finish")  # pragma: no cover


def _apply(t: Tables, sid: int, w: int, h: int, det: int, c: int) -> tuple[int, int, int, int]:
    nxt = t.step(sid, c)
    if nxt == DISABLED:
        raise SynthesisError(f"astar: candidate {t.p.candidates[c].action} is not enabled in the replay")  # pragma: no cover
    w2 = t.advance_w(w, c) if t.is_move[c] else w
    return nxt, w2, t.advance_h(h, c), det | t.cover[c]
