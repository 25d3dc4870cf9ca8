"""Z3 backend: the bounded encoding of :mod:`.bounded` solved by Z3.

The pseudo-Boolean model maps onto Z3's own pseudo-Boolean constraints (``PbEq`` for one-hot
rows and linear equalities, ``AtMost`` for distinct first visits, ``PbLe``/``PbGe`` for bounds)
and clauses, and is solved by ``z3.Optimize``: the objective ``cost * M + length`` is one
``minimize`` (Z3 proves its optimum; one call instead of an iterative bound, because the MaxSAT
and arithmetic optimisation engines of Z3 prove lower bounds without our help). The tie-breaking
phase then asks a plain ``z3.Solver`` over the same assertions for a lexicographically smaller
trace until it answers ``unsat``.

Deterministic: Z3's seeds are fixed (``random_seed = 0``), and the answer is the unique
lexicographically smallest optimal trace anyway.
"""

from __future__ import annotations

from typing import Sequence

import z3  # at module top: a missing package fails the import (registry)

from tabula.synthesis.backends.bounded import (
    Analysis, BaseSink, BoundedBackend, Encoding, Formula, Solution, decode, normalize,
)
from tabula.synthesis.problem import TraceProblem

__all__ = ["Z3Backend", "Z3Sink", "Z3Session"]


class Z3Sink(BaseSink):
    """Collects the pseudo-Boolean model as Z3 expressions."""

    def __init__(self, ctx: z3.Context | None = None) -> None:
        self.ctx = ctx or z3.Context()
        self.vars: list = [None]
        self.assertions: list = []

    def new_var(self, var: int, name: str) -> None:
        assert var == len(self.vars)
        self.vars.append(z3.Bool(f"{name}#{var}", self.ctx))

    def lit(self, lit: int):
        v = self.vars[abs(lit)]
        return v if lit > 0 else z3.Not(v)

    def clause(self, lits: Sequence[int]) -> None:
        if len(lits) == 1:
            self.assertions.append(self.lit(lits[0]))
        else:
            self.assertions.append(z3.Or([self.lit(x) for x in lits]))

    def exactly_one(self, lits: Sequence[int]) -> None:
        self.assertions.append(z3.PbEq([(self.lit(x), 1) for x in lits], 1))

    def at_most_one(self, lits: Sequence[int]) -> None:
        self.assertions.append(z3.AtMost(*[self.lit(x) for x in lits], 1))

    def linear(self, terms, lo, hi) -> None:
        pairs = [(self.vars[x], c) for c, x in terms]
        if lo is not None and lo == hi:
            self.assertions.append(z3.PbEq(pairs, lo))
            return
        if lo is not None:
            self.assertions.append(z3.PbGe(pairs, lo))
        if hi is not None:
            self.assertions.append(z3.PbLe(pairs, hi))

    def sum(self, terms: Sequence[tuple[int, int]]):
        offset, norm = normalize(terms)
        parts = [z3.If(self.vars[x], z3.IntVal(c, self.ctx), z3.IntVal(0, self.ctx)) for c, x in norm]
        return z3.Sum(parts + [z3.IntVal(offset, self.ctx)]) if parts else z3.IntVal(offset, self.ctx)


class Z3Session:
    """One Z3 model of one problem at one bound."""

    def __init__(self, problem: TraceProblem, analysis: Analysis, N: int, relaxed: bool, *, seed: int) -> None:
        self.sink = Z3Sink()
        self.formula = Formula(self.sink, problem)
        self.encoding = Encoding(problem, analysis, N, self.formula, relaxed=relaxed)
        self.seed = seed
        self.value = None
        self.solver: z3.Solver | None = None
        self.added = 0

    def _read(self, model) -> None:
        vars_ = self.sink.vars
        self.value = lambda var: z3.is_true(model.eval(vars_[var], model_completion=True))

    def optimize(self, seconds: float) -> tuple[str, Solution | None]:
        opt = z3.Optimize(ctx=self.sink.ctx)
        opt.set("timeout", max(1, int(seconds * 1000)))
        opt.set("random_seed", self.seed)
        opt.add(self.sink.assertions)
        opt.minimize(self.sink.sum(self.encoding.objective()))
        answer = opt.check()
        if answer == z3.sat:
            self._read(opt.model())
            return "optimal", decode(self.encoding, self.value)
        if answer == z3.unsat:
            self.value = None
            return "infeasible", None
        try:
            model = opt.model()
        except z3.Z3Exception:
            model = None
        if model is not None and len(model) > 0:
            self._read(model)
            return "feasible", decode(self.encoding, self.value)
        self.value = None
        return "unknown", None

    def satisfy(self, seconds: float) -> tuple[str, Solution | None]:
        if self.solver is None:
            self.solver = z3.Solver(ctx=self.sink.ctx)
            self.solver.set("random_seed", self.seed)
        self.solver.set("timeout", max(1, int(seconds * 1000)))
        self.solver.add(self.sink.assertions[self.added:])
        self.added = len(self.sink.assertions)
        answer = self.solver.check()
        if answer == z3.sat:
            self._read(self.solver.model())
            return "sat", decode(self.encoding, self.value)
        self.value = None
        return ("infeasible" if answer == z3.unsat else "unknown"), None


class Z3Backend(BoundedBackend):
    """Bounded-length Z3 backend (see :mod:`tabula.synthesis.backends.bounded` for the bound)."""

    name = "z3"

    def __init__(self, *, time_limit: float = 60.0, seed: int = 0) -> None:
        super().__init__(time_limit=time_limit)
        self.seed = seed

    def session(self, problem: TraceProblem, analysis: Analysis, N: int, relaxed: bool) -> Z3Session:
        return Z3Session(problem, analysis, N, relaxed, seed=self.seed)
