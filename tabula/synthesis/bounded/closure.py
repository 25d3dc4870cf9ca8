"""How a trace ends after its first visits: ``path``, ``lasso`` (move back, then the forced replay,
rule 6) or ``rejoin`` (a move into a state of an earlier recording).

The replay is not unrolled into action variables: replay round ``r`` re-reads the first-visit
positions, so only its progress counters are new. It must finish within ``max(m, k)`` rounds and
re-checks preconditions from the state the first visits leave (``encodings/README.md``, 7).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from tabula.synthesis.bounded.pb import FALSE, TRUE, K

if TYPE_CHECKING:
    from tabula.synthesis.bounded.encoding import Encoding

__all__ = ["closure"]


def closure(enc: Encoding) -> None:
    """Set the closure literals of ``enc`` (``path``, ``lasso``, ``rejoin``, ``close``, ``in_cycle``,
    ``replayed``, ``rejoin_to``) and its ``length_terms``."""
    f, N = enc.formula, enc.bound
    f.sink.comment("closure: PATH, LASSO (move back and replay) or REJOIN (into an earlier program)")
    enc.path = f.var(K("path"))
    enc.lasso = f.var(K("lasso"))
    enc.rejoin = f.var(K("rejoin"))
    f.exactly_one([enc.path, enc.lasso, enc.rejoin])
    end_met = enc.met[N]
    f.implies(enc.ends[0], enc.rejoin)  # a trace without first visits only rejoins
    if enc.relaxed:
        f.clause([enc.path])
    else:
        f.implies(enc.path, end_met)
        f.implies(enc.lasso, -end_met)
        f.implies(enc.rejoin, -end_met)
    enc.length_terms = [(1, -e) for e in enc.ends]
    _lasso(enc)
    _rejoin(enc)
    enc.length_terms.append((1, enc.rejoin))


def _lasso(enc: Encoding) -> None:
    """One closing position per lasso, at a move; the cycle from there; the replay if one is possible."""
    f, a, N = enc.formula, enc.analysis, enc.bound
    enc.close = [f.var(K("close", i)) for i in range(N)]
    if a.rounds == 0 or enc.relaxed:
        f.clause([-enc.lasso])
    for i in range(N):
        f.implies(enc.close[i], enc.moves[i])
    f.linear([(1, c) for c in enc.close] + [(-1, enc.lasso)], 0, 0)
    enc.in_cycle = []
    seen = FALSE
    for i in range(N):
        seen = f.OR(K("cycle-started", i), [seen, enc.close[i]])
        enc.in_cycle.append(f.AND(K("in-cycle", i), [seen, -enc.ends[i]]))
    for d in range(enc.detached_count):
        f.implies(enc.lasso, enc.covered[N][d])
    enc.replayed = []
    if a.rounds and not enc.relaxed:
        _replay(enc)


def _replay(enc: Encoding) -> None:
    """Rounds 1..R of the forced replay, each re-reading first-visit positions c..n0-1.

    Round progress is upper (a requirement counts as met only if it really is), the replayed
    positions are lower (every position before the real end is replayed), so the lasso must
    really finish and the encoded length is at least the real one."""
    f, a, N = enc.formula, enc.analysis, enc.bound
    m, k = enc.waypoint_count, enc.hint_count
    f.sink.comment("lasso replay (rule 6): progress of each round over the cycle positions")
    gw = enc.waypoints.matched[N]
    gh = enc.hints.matched[N]
    for r in range(1, a.rounds + 1):
        rw, rh = [gw], [gh]
        for i in range(N):
            rw.append(_round_step(enc, "RW", r, i, rw[-1], enc.waypoints.hits[i]))
            rh.append(_round_step(enc, "RH", r, i, rh[-1], enc.hints.hits[i]))
        gw, gh = rw[N], rh[N]
        row = []
        prev = FALSE
        for i in range(N):
            met = enc.upper(K("replay-met", r, i), [], [rw[i][m], rh[i][k]])
            inc = enc.lower(K("replayed", r, i), [[enc.in_cycle[i], -met], [enc.in_cycle[i], prev, -enc.moves[i]]])
            if inc not in (TRUE, FALSE):
                f.implies(inc, enc.in_cycle[i])
            row.append(inc)
            prev = inc
        enc.replayed.append(row)
        enc.length_terms.extend((1, lit) for lit in row)
    f.implies(enc.lasso, gw[m])
    f.implies(enc.lasso, gh[k])
    _replay_preconditions(enc)


def _round_step(enc: Encoding, name: str, r: int, i: int, before: list[int], hits: list[int]) -> list[int]:
    """Progress of replay round ``r`` after cycle position ``i`` (upper literals)."""
    row = [TRUE]
    for j in range(1, len(before)):
        row.append(enc.upper(K(name, r, i + 1, j), [before[j]], [before[j - 1], enc.in_cycle[i], hits[j - 1]]))
    return row


def _replay_preconditions(enc: Encoding) -> None:
    """Every cycle candidate's precondition holds in the replay — the whole round, not only the part the trace
    replays, since the program repeats the cycle forever: on a variable not yet written in the cycle, by the
    state the first visits end in (a written one was checked in the first visits)."""
    f, N = enc.formula, enc.bound
    cands = enc.problem.candidates
    f.sink.comment("replay preconditions: a variable not yet written in the cycle has its end value")
    effects = dict(enc.problem.loop_effects)  # or, when the trigger writes it, the trigger's value
    wrote = {v: FALSE for v in enc.state[N]}
    for i in range(N):
        for g in enc.candidates:
            for v, val in cands[g].pre:
                if v not in enc.state[N]:
                    continue
                if v not in effects:
                    f.clause([-enc.in_cycle[i], -enc.act(i, g), wrote[v]] + enc.holds(N, v, val))
                elif effects[v] is not None and effects[v] != val:
                    f.clause([-enc.in_cycle[i], -enc.act(i, g), wrote[v]])
        wrote = {v: enc.upper(K("cycle-wrote", i + 1, v), [wrote[v]], [enc.in_cycle[i], enc.writes[i][v]])
                 for v in enc.state[N]}


def _rejoin(enc: Encoding) -> None:
    """``rejoin_to[x]``: no first visit of ``x``, the move's preconditions at the end of the first
    visits, and rules 1-3 met once it is made."""
    f, a, N = enc.formula, enc.analysis, enc.bound
    cands = enc.problem.candidates
    enc.rejoin_to = {}
    for t in a.rejoin_targets:
        if enc.relaxed:
            continue
        g = a.moves[t]
        rj = f.var(K("rejoin-to", t))
        enc.rejoin_to[t] = rj
        for i in range(N):
            f.clause([-rj, -enc.act(i, g)])
        for v, val in cands[g].pre:
            if v in enc.state[N]:
                f.clause([-rj] + enc.holds(N, v, val))
        for ladder, matches in ((enc.waypoints, a.waypoint_matches), (enc.hints, a.hint_matches)):
            n = ladder.count
            if n:
                last = ladder.matched[N][n - 1] if g in matches[n - 1] else FALSE
                f.clause([-rj, ladder.matched[N][n], last])
        for d in range(enc.detached_count):
            f.clause([-rj, enc.covered[N][d], TRUE if g in a.detached_matches[d] else FALSE])
    f.linear([(1, r) for r in enc.rejoin_to.values()] + [(-1, enc.rejoin)], 0, 0)
