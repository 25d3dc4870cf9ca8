"""The robot's state along the first visits (rule 4): postconditions followed, preconditions met.

Only variables some candidate writes and some precondition (or locality, for the carried item)
reads are tracked, as upper literals ``state[i, v, value]``. The robot's location, written by
moves only, is the visit location itself: ``state[i, loc, x] = at[i - 1, x]``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from tabula.synthesis.bounded.pb import FALSE, TRUE, K

if TYPE_CHECKING:
    from tabula.synthesis.bounded.encoding import Encoding

__all__ = ["robot_state", "preconditions"]


def robot_state(enc: Encoding) -> tuple[list[dict[int, dict]], list[dict[int, int]]]:
    """``(state, writes)``: ``state[i][v][value]`` before position ``i`` (``0..N``) and ``writes[i][v]``,
    position ``i`` writes ``v``."""
    f, p, a = enc.formula, enc.problem, enc.analysis
    cands = p.candidates
    init = p.initial_state
    f.sink.comment("robot state (rule 4): State(i, v, value) before position i (upper)")
    read = {v for g in enc.candidates for v, _ in cands[g].pre} | {p.carry_index}
    tracked = [v for v in a.written if v in read]
    values: list[dict[int, dict]] = [{v: {val: (TRUE if val == init[v] else FALSE) for val in a.domains[v]}
                                      for v in tracked}]
    writes: list[dict[int, int]] = []
    writers_of = {v: [g for g in enc.candidates if any(w == v for w, _ in cands[g].post)] for v in tracked}
    loc = p.location_index
    alias = loc in tracked and all(
        cands[g].is_move and (loc, cands[g].action.args[0]) in cands[g].post for g in writers_of[loc]
    )
    for i in range(enc.bound):
        nxt: dict[int, dict] = {}
        wt: dict[int, int] = {}
        for v in tracked:
            if v == loc and alias:
                wt[v] = enc.moves[i]
                nxt[v] = {val: enc.at_location[i].get(val, FALSE) for val in a.domains[v] if val in enc.location_reads}
                continue
            wt[v] = f.OR(K("writes", i, v), [enc.act(i, g) for g in writers_of[v]])
            nxt[v] = _next_values(enc, i, v, writers_of[v], values[i][v], wt[v])
        values.append(nxt)
        writes.append(wt)
    return values, writes


def _next_values(enc: Encoding, i: int, v: int, writers: list[int], before: dict, written: int) -> dict:
    """``state[i + 1][v][value]``: set by a writer at ``i``, or held before and not written at ``i``."""
    cands = enc.problem.candidates
    row = {}
    for val in enc.analysis.domains[v]:
        setters = [enc.act(i, g) for g in writers if (v, val) in cands[g].post]
        row[val] = enc.upper(K("state", i + 1, v, val), setters, [before[val], -written])
    return row


def preconditions(enc: Encoding) -> None:
    """A candidate chosen at position ``i`` has its tracked preconditions hold before ``i``."""
    cands = enc.problem.candidates
    for i in range(enc.bound):
        for g in enc.candidates:
            for v, val in cands[g].pre:
                if v in enc.state[i]:
                    enc.formula.clause([-enc.act(i, g)] + enc.holds(i, v, val))
