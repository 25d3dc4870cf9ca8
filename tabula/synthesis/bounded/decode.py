"""Reading a solver's model back into a trace, by the encoding's typed literals (never by name)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from tabula.errors import SynthesisError
from tabula.model.trace import Trace
from tabula.synthesis.bounded.encoding import Encoding
from tabula.synthesis.bounded.pb import END, FALSE, TRUE, normalize, truth

__all__ = ["Solution", "decode"]


@dataclass(frozen=True)
class Solution:
    """A decoded model: the trace as candidate indices, the Trace, and the encoded cost and length."""

    indices: tuple[int, ...]
    """The whole trace as candidate indices (replay or rejoin move included)."""
    trace: Trace
    cost: int
    """The cost the model claims (at least the trace's real cost; equal at an optimum)."""
    length: int
    """The length the model claims."""
    prefix: tuple[int, ...] = ()
    """The first visits as candidate indices."""
    close: int | None = None
    """The position of the move the lasso closes at."""
    rejoin: str | None = None
    """The place the trace rejoins an earlier program at."""

    def literals(self, enc: Encoding) -> list[int]:
        """The literals of ``enc`` that describe this trace (its first visits and closure)."""
        lits = [enc.act(i, g) for i, g in enumerate(self.prefix[: enc.bound])]
        lits += [enc.act(i, END) for i in range(len(self.prefix), enc.bound)]
        mode = enc.lasso if self.close is not None else enc.rejoin if self.rejoin is not None else enc.path
        lits.append(mode)
        if self.close is not None and self.close < enc.bound:
            lits.append(enc.close[self.close])
            lits += self._replay_literals(enc)
        if self.rejoin in enc.rejoin_to:
            lits.append(enc.rejoin_to[self.rejoin])
        return lits

    def _replay_literals(self, enc: Encoding) -> list[int]:
        """The replay rows as this trace has them: round ``r`` replays cycle position ``i`` exactly when the
        replay is that long. (The rows are lower bounds in the encoding: fixing only the first visits, a model
        may claim a longer replay than the trace has, and a minimisation would start from that claim; measured
        on the r10 c1 loop rung: a claimed length of 36 for a trace of 24.)"""
        n0 = len(self.prefix)
        period = n0 - self.close
        replay = len(self.indices) - n0
        lits = []
        for r, row in enumerate(enc.replayed):
            for i, lit in enumerate(row):
                if lit in (TRUE, FALSE):
                    continue
                inside = self.close <= i < n0 and r * period + i - self.close < replay
                lits.append(lit if inside else -lit)
        return lits


def decode(enc: Encoding, value: Callable[[int], bool]) -> Solution:
    """Rebuild the trace from a model (``value(var)``: a variable's truth): first visits, then the
    replay or the rejoin move."""
    cands = enc.problem.candidates

    def val(lit: int) -> bool:
        return truth(value, lit)

    prefix = _first_visits(enc, val)
    indices = list(prefix)
    loop_start = None
    close = target = None
    if val(enc.lasso):
        close = next(i for i in range(enc.bound) if val(enc.close[i]))
        loop_start = sum(cands[g].is_move for g in prefix[:close])
        for row in enc.replayed:
            indices.extend(prefix[i] for i in range(enc.bound) if val(row[i]))
    elif val(enc.rejoin):
        target = next(t for t, lit in enc.rejoin_to.items() if val(lit))
        indices.append(enc.analysis.moves[target])
    trace = Trace(
        actions=tuple(cands[g].action for g in indices), first_visits=sum(cands[g].is_move for g in prefix),
        loop_start=loop_start, rejoins=target is not None,
    )
    cost, length = (_sum(enc.cost_terms, value), _sum(enc.length_terms, value))
    return Solution(tuple(indices), trace, cost, length, tuple(prefix), close, target)


def _first_visits(enc: Encoding, val: Callable[[int], bool]) -> list[int]:
    """The candidates of the first-visit positions up to the first END."""
    prefix: list[int] = []
    for i in range(enc.bound):
        chosen = [g for g in enc.candidates + [END] if val(enc.act(i, g))]
        if len(chosen) != 1:
            raise SynthesisError(f"model decodes to {len(chosen)} actions at position {i}")
        if chosen[0] == END:
            break
        prefix.append(chosen[0])
    return prefix


def _sum(terms, value: Callable[[int], bool]) -> int:
    """The value of ``sum(c * lit)`` in the model."""
    offset, norm = normalize(terms)
    return offset + sum(c for c, x in norm if value(x))
