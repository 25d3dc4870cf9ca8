"""The pseudo-Boolean layer the bounded encoding is written in, independent of any solver.

Literals are non-zero integers (DIMACS style): ``v`` or ``-v``; variable 1 is the constant true.
A :class:`Pool` maps typed :class:`Key` objects to variables and back; a :class:`Formula` folds
constants and writes clauses, cardinality and linear constraints into a :class:`Sink` (CP-SAT, Z3,
SMT-LIB text), which only maps these primitives onto a solver's own.
"""

from __future__ import annotations

import time

from dataclasses import dataclass
from typing import TYPE_CHECKING, Iterable, NamedTuple, Protocol, Sequence

if TYPE_CHECKING:
    from tabula.synthesis.problem import TraceProblem

__all__ = ["OutOfTime", "END", "TRUE", "FALSE", "Key", "K", "Objective", "Sink", "BaseSink", "Pool", "Formula", "normalize",
           "truth"]

END = -1
"""The candidate index of the padding symbol after the first visits."""

TRUE = 1
"""The literal of the constant true (variable 1)."""

FALSE = -1
"""The literal of the constant false."""

Terms = Sequence[tuple[int, int]]
"""A linear expression ``sum(c * lit)`` as ``(coefficient, literal)`` pairs."""


class Key(NamedTuple):
    """A typed key of one solver variable: its kind and its indices (step, candidate, ...).

    Keys are the only way to find a variable; names given to solvers are derived from keys for
    readability and are never parsed back. (A named tuple: looking one up hashes and compares it in C,
    where a dataclass's generated methods took a fifth of the time of building a model.)
    """

    kind: str
    args: tuple = ()

    def name(self, problem: TraceProblem | None = None) -> str:
        """A readable, injective name: strings quoted; candidates shown with their action."""
        parts = []
        for n, a in enumerate(self.args):
            if isinstance(a, str):
                parts.append(repr(a))
            elif n == 1 and self.kind in ("act", "trace"):
                parts.append("END" if a == END else
                             f"{a}:{problem.candidates[a].action}" if problem is not None else str(a))
            else:
                parts.append(str(a))
        return f"{self.kind}[{','.join(parts)}]" if parts else self.kind


@dataclass(frozen=True)
class Objective:
    """What a solver minimises: linear expressions in lexicographic order (the first matters most).

    ``weights[i]`` multiplies level ``i`` in the single weighted sum of :meth:`weighted`, each weight above
    every value the levels after it can take, so that the sum orders as the levels do (a solver with one
    objective minimises that sum; a search may go level by level). ``floors[i]`` is a proven lower bound on
    level ``i`` among the solutions whose earlier levels are at their floors, or None: a search may try it
    first (and use it only while every earlier level ended at its floor)."""

    levels: tuple[Terms, ...]
    weights: tuple[int, ...]
    floors: tuple[int | None, ...] = ()

    @staticmethod
    def single(terms: Terms, floor: int | None = None) -> "Objective":
        """One expression (with a proven lower bound, if known)."""
        return Objective((tuple(terms),), (1,), (floor,))

    def weighted(self) -> list[tuple[int, int]]:
        """The single expression ``sum(weights[i] * levels[i])``."""
        return [(w * c, lit) for w, level in zip(self.weights, self.levels) for c, lit in level]


def K(kind: str, *args) -> Key:
    """The key of kind ``kind`` with indices ``args``: ``K("act", step, candidate)``."""
    return Key(kind, tuple(args))


class Sink(Protocol):
    """Where a :class:`Formula` writes its pseudo-Boolean model (CP-SAT, Z3, SMT-LIB text)."""

    named: bool
    """Whether the sink wants readable names (exported models); a solving sink gets ``""`` and
    numbers its variables itself: names cost more to build than the rest of a declaration."""

    def new_var(self, var: int, name: str) -> None: ...

    def clause(self, lits: Sequence[int]) -> None: ...

    def exactly_one(self, lits: Sequence[int]) -> None: ...

    def at_most_one(self, lits: Sequence[int]) -> None: ...

    def linear(self, terms: Terms, lo: int | None, hi: int | None) -> None:
        """``lo <= sum(c * x) <= hi`` over positive variables ``x`` (either bound may be None)."""

    def shape(self, rows: Sequence[tuple[int, int, int]]) -> None:
        """Positions ``(move, action, end)``, each exactly one: a move or END first, END absorbing."""

    def comment(self, text: str) -> None: ...


class BaseSink:
    """Defaults for the optional sink primitives."""

    named = True

    def clause(self, lits: Sequence[int]) -> None:  # pragma: no cover - every sink defines it
        raise NotImplementedError

    def shape(self, rows: Sequence[tuple[int, int, int]]) -> None:
        self.clause([rows[0][0], rows[0][2]])
        for (_, _, end), (_, _, nxt) in zip(rows, rows[1:]):
            self.clause([-end, nxt])

    def comment(self, text: str) -> None:  # pragma: no cover - trivial
        pass


class OutOfTime(Exception):
    """Building a model ran past its deadline (:attr:`Pool.deadline`)."""


class Pool:
    """Typed variable pool: :class:`Key` -> positive integer variable, and back.

    ``deadline`` (a ``time.perf_counter`` value, or None): declaring variables past it raises
    :class:`OutOfTime`, so that building a model keeps to a time limit (checked every 1024 variables)."""

    deadline: float | None = None

    def __init__(self, sink: Sink, problem: TraceProblem | None = None) -> None:
        self.sink = sink
        self.problem = problem
        self._ids: dict[Key, int] = {}
        self._keys: list[Key | None] = [None, K("true")]
        sink.new_var(TRUE, "true")
        sink.clause([TRUE])

    def __contains__(self, key: Key) -> bool:
        return key in self._ids

    def var(self, key: Key) -> int:
        """The variable of ``key``, declared to the sink the first time it is asked for."""
        found = self._ids.get(key)
        if found is None:
            found = len(self._keys)
            if not found & 1023 and self.deadline is not None and time.perf_counter() > self.deadline:
                raise OutOfTime
            self._ids[key] = found
            self._keys.append(key)
            self.sink.new_var(found, key.name(self.problem) if self.sink.named else "")
        return found

    def get(self, key: Key) -> int | None:
        """The variable of ``key`` if it was declared, else None."""
        return self._ids.get(key)

    def key(self, var: int) -> Key:
        """The key of the variable of literal ``var``."""
        k = self._keys[abs(var)]
        assert k is not None
        return k

    def __len__(self) -> int:
        return len(self._keys) - 1


class Formula:
    """Builds constraints over literals into a sink, folding the constants TRUE and FALSE."""

    def __init__(self, sink: Sink, problem: TraceProblem | None = None) -> None:
        self.sink = sink
        self.pool = Pool(sink, problem)
        self.unsat = False

    def var(self, key: Key) -> int:
        return self.pool.var(key)

    def clause(self, lits: Iterable[int]) -> None:
        """``OR(lits)``; an empty clause makes the formula unsatisfiable."""
        out: list[int] = []
        for lit in lits:
            if lit == TRUE:
                return
            if lit == FALSE or lit in out:
                continue
            if -lit in out:
                return
            out.append(lit)
        if not out:
            self.unsat = True
            out = [FALSE]
        self.sink.clause(out)

    def implies(self, a: int, b: int) -> None:
        self.clause([-a, b])

    def _settle(self, lits: Iterable[int]) -> list[int] | None:
        """The non-constant literals of a cardinality constraint, or None when a TRUE among them settles
        it (the others are then made false; two TRUEs conflict)."""
        lits = [lit for lit in lits if lit != FALSE]
        trues = sum(1 for lit in lits if lit == TRUE)
        rest = [lit for lit in lits if lit != TRUE]
        if trues > 1:
            self.clause([])
            return None
        if trues:
            for lit in rest:
                self.clause([-lit])
            return None
        return rest

    def exactly_one(self, lits: Iterable[int]) -> None:
        rest = self._settle(lits)
        if rest is None:
            return
        if not rest:
            self.clause([])
        elif len(rest) == 1:
            self.clause(rest)
        else:
            self.sink.exactly_one(rest)

    def at_most_one(self, lits: Iterable[int]) -> None:
        rest = self._settle(lits)
        if rest is not None and len(rest) > 1:
            self.sink.at_most_one(rest)

    def linear(self, terms: Iterable[tuple[int, int]], lo: int | None = None, hi: int | None = None) -> None:
        """``lo <= sum(c * lit) <= hi``; negative literals count as ``1 - x``."""
        offset, norm = normalize(terms)
        lo = None if lo is None else lo - offset
        hi = None if hi is None else hi - offset
        if not norm:
            if (lo is not None and lo > 0) or (hi is not None and hi < 0):
                self.clause([])
            return
        self.sink.linear(norm, lo, hi)

    def AND(self, key: Key, lits: Iterable[int]) -> int:
        """A literal equivalent to ``AND(lits)``, folded (the variable of ``key`` only when needed)."""
        out: list[int] = []
        for lit in lits:
            if lit == FALSE:
                return FALSE
            if lit == TRUE or lit in out:
                continue
            if -lit in out:
                return FALSE
            out.append(lit)
        if not out:
            return TRUE
        if len(out) == 1:
            return out[0]
        if key in self.pool:
            return self.pool.var(key)
        z = self.var(key)
        for lit in out:
            self.sink.clause([-z, lit])
        self.sink.clause([z] + [-lit for lit in out])
        return z

    def OR(self, key: Key, lits: Iterable[int]) -> int:
        """A literal equivalent to ``OR(lits)``, folded."""
        return -self.AND(key, [-lit for lit in lits])


def normalize(terms: Iterable[tuple[int, int]]) -> tuple[int, list[tuple[int, int]]]:
    """``sum(c * lit)`` as ``offset + sum(c * x)`` over positive variables, constants folded."""
    offset = 0
    acc: dict[int, int] = {}
    for c, lit in terms:
        if c == 0 or lit == FALSE:
            continue
        if lit == TRUE:
            offset += c
        elif lit > 0:
            acc[lit] = acc.get(lit, 0) + c
        else:
            offset += c
            acc[-lit] = acc.get(-lit, 0) - c
    return offset, [(c, x) for x, c in acc.items() if c != 0]


def truth(value, lit: int) -> bool:
    """The truth of literal ``lit`` in a model whose variables have the truth ``value(var)``."""
    if lit == TRUE:
        return True
    if lit == FALSE:
        return False
    return value(lit) if lit > 0 else not value(-lit)
