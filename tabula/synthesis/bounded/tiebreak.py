"""Tie-breaking (docs/semantics.md, "Tie-breaking"): with cost and length fixed at the optimum, the
lexicographically smallest whole trace in candidate order, A*'s answer.

Whole-trace literals ``trace[t, g]`` (replay and rejoin move included) are linked to the first-visit
positions; then a solver either minimises lexicographic weights over them (CP-SAT) or is asked for
a smaller trace until there is none (Z3's incremental solver).
"""

from __future__ import annotations

from typing import AbstractSet, Sequence

from tabula.synthesis.bounded.encoding import Encoding
from tabula.synthesis.bounded.pb import TRUE, K

__all__ = ["TieBreak"]

WEIGHT_LIMIT = 1 << 48
"""Lexicographic weights of one chunk of positions stay below this (solvers' integer range)."""


class TieBreak:
    """The whole-trace literals of an encoding whose cost and length are fixed at ``length``."""

    encoding: Encoding
    """The encoding they are added to."""
    length: int
    """``L*``: the length of the whole trace."""
    trace_at: list[list[int]]
    """``trace_at[t][n]``: position ``t`` of the whole trace holds candidate ``encoding.candidates[n]``."""
    column: dict[int, int]
    """Candidate index -> its column ``n`` in ``trace_at``."""
    rounds: int
    """How many "smaller than" constraints have been added (their variables are keyed by it)."""

    def __init__(self, encoding: Encoding, length: int) -> None:
        self.encoding = encoding
        self.length = length
        self.rounds = 0
        enc, f = encoding, encoding.formula
        N = enc.bound
        f.sink.comment("tie-breaking: the whole trace, position by position")
        C = enc.candidates
        self.trace_at = [[f.var(K("trace", t, g)) for g in C] for t in range(length)]
        self.column = {g: n for n, g in enumerate(C)}
        for t in range(length):
            f.exactly_one(self.trace_at[t])
        for t in range(min(length, N)):
            for n, g in enumerate(C):
                f.clause([enc.ends[t], -enc.act(t, g), self.trace_at[t][n]])
        self._rejoin_move()
        if enc.analysis.rounds:
            self._replay()

    def literal(self, t: int, g: int) -> int:
        """Position ``t`` of the whole trace holds candidate ``g``."""
        return self.trace_at[t][self.column[g]]

    def _rejoin_move(self) -> None:
        """The rejoin move stands right after the first visits."""
        enc, f, N = self.encoding, self.encoding.formula, self.encoding.bound
        for t in range(0, min(self.length - 1, N) + 1):
            if t == 0:
                start = enc.ends[0]
            elif t == N:
                start = -enc.ends[N - 1]
            else:
                start = f.AND(K("first-end", t), [enc.ends[t], -enc.ends[t - 1]])
            for x, rj in enc.rejoin_to.items():
                f.clause([-rj, -start, self.literal(t, enc.analysis.moves[x])])

    def _replay(self) -> None:
        """After the first visits the lasso repeats with period ``P = n0 - c``."""
        enc, f, N = self.encoding, self.encoding.formula, self.encoding.bound
        last = [f.AND(K("last", i), [-enc.ends[i], enc.ends[i + 1]]) if i < N - 1 else -enc.ends[N - 1]
                for i in range(N)]
        period = {}
        for q in range(1, N + 1):
            period[q] = f.OR(K("period", q), [f.AND(K("period-at", c, q), [enc.close[c], last[c + q - 1]])
                                              for c in range(N - q + 1)])
        for t in range(1, self.length):
            rep = f.AND(K("replay-pos", t), [enc.lasso, enc.ends[t]]) if t < N else enc.lasso
            for q in range(1, min(t, N) + 1):
                for n in range(len(enc.candidates)):
                    f.clause([-rep, -period[q], -self.trace_at[t - q][n], self.trace_at[t][n]])

    def chunks(self, limit: int = WEIGHT_LIMIT) -> list[tuple[int, int]]:
        """Position ranges ``[t0, t1)`` whose lexicographic weights stay below ``limit``."""
        base = max(2, len(self.encoding.candidates))
        width = 1
        while base ** (width + 1) < limit:
            width += 1
        return [(t, min(self.length, t + width)) for t in range(0, self.length, width)]

    def weights(self, t0: int, t1: int) -> list[tuple[int, int]]:
        """``sum_t rank(trace[t]) * B^(t1-1-t)``: minimal exactly at the lexicographically smallest
        ``trace[t0:t1]`` (ranks are candidate order, ``B`` the number of candidates)."""
        count = len(self.encoding.candidates)
        base = max(2, count)
        return [(n * base ** (t1 - 1 - t), self.trace_at[t][n]) for t in range(t0, t1) for n in range(1, count)]

    def fix(self, t0: int, indices: Sequence[int]) -> None:
        """Positions ``t0..`` hold the candidates ``indices``."""
        for t, g in enumerate(indices, start=t0):
            self.encoding.formula.clause([self.literal(t, g)])

    def require_smaller(self, trace: Sequence[int], options: AbstractSet[tuple[int, int]] | None = None) -> None:
        """Require a whole trace lexicographically smaller than ``trace`` (candidate indices): equal up to some
        position ``t``, a smaller candidate there. ``options``: the only pairs ``(t, g)`` of a position and a
        smaller candidate there that may hold (the others ruled out, :mod:`tabula.synthesis.search.certificate`);
        None: any."""
        f = self.encoding.formula
        self.rounds += 1
        r = self.rounds
        eq = TRUE
        choices = []
        for t, g in enumerate(trace):
            if options is None:
                smaller = [self.trace_at[t][n] for n, h in enumerate(self.encoding.candidates) if h < g]
            else:
                smaller = [self.literal(t, h) for s, h in sorted(options) if s == t and h in self.column]
            if smaller:
                choices.append(f.AND(K("lex-less", r, t), [eq, f.OR(K("lex-smaller", r, t), smaller)]))
            eq = f.AND(K("lex-equal", r, t + 1), [eq, self.literal(t, g)])
        f.clause(choices)
