"""Rules 1-3 over the first visits: waypoints and core commands matched greedily in order (ladder
counters), detached entities covered, and ``met[i]``: every requirement holds before position ``i``
(no move starts after that, so the trace ends at the first visit after which they hold).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Sequence

from tabula.synthesis.bounded.pb import FALSE, TRUE, K

if TYPE_CHECKING:
    from tabula.synthesis.bounded.encoding import Encoding

__all__ = ["Ladder", "requirements"]


@dataclass(frozen=True)
class Ladder:
    """Greedy in-order matching of a sequence of requirements (waypoints or core commands)."""

    matched: list[list[int]]
    """``matched[i][j]``: at least ``j`` requirements are matched before position ``i`` (``0..N``)."""
    hits: list[list[int]]
    """``hits[i][j]``: the candidate at position ``i`` matches requirement ``j``."""

    @property
    def count(self) -> int:
        """How many requirements there are."""
        return len(self.matched[0]) - 1


def requirements(enc: Encoding) -> tuple[Ladder, Ladder, list[list[int]], list[int]]:
    """``(waypoints, hints, covered, met)`` over the first visits; no move after ``met``."""
    f, a, N = enc.formula, enc.analysis, enc.bound
    f.sink.comment("waypoints (rule 1) and hints (rule 2), matched greedily in order")
    waypoints = _ladder(enc, "W", a.waypoint_matches)
    hints = _ladder(enc, "H", a.hint_matches)
    f.sink.comment("detached entities (rule 3)")
    covered = [[FALSE] * enc.detached_count]
    for i in range(N):
        row = []
        for d in range(enc.detached_count):
            hit = f.OR(K("covers", i, d), [enc.act(i, g) for g in sorted(a.detached_matches[d])])
            row.append(f.OR(K("covered", i + 1, d), [covered[i][d], hit]))
        covered.append(row)
    f.sink.comment("Met(i): rules 1-3 hold before position i; no move starts after that")
    met = []
    for i in range(0, N + 1):
        met.append(f.AND(K("met", i), [waypoints.matched[i][waypoints.count], hints.matched[i][hints.count]]
                         + covered[i]))
    for i in range(1, N):
        f.clause([-enc.moves[i], -met[i]])
    return waypoints, hints, covered, met


def _ladder(enc: Encoding, name: str, matches: Sequence[frozenset[int]]) -> Ladder:
    """Greedy in-order matching (exact): at least ``j`` matched before ``i + 1`` iff before ``i``, or
    ``j - 1`` before ``i`` and position ``i`` matches requirement ``j``."""
    f, N = enc.formula, enc.bound
    n = len(matches)
    hits = [[f.OR(K(f"{name}-match", i, j), [enc.act(i, g) for g in sorted(matches[j])]) for j in range(n)]
            for i in range(N)]
    matched = [[TRUE] + [FALSE] * n]
    for i in range(N):
        row = [TRUE]
        for j in range(1, n + 1):
            step = f.AND(K(f"{name}-step", i, j), [matched[i][j - 1], hits[i][j - 1]])
            row.append(f.OR(K(name, i + 1, j), [matched[i][j], step]))
        matched.append(row)
    return Ladder(matched, hits)
