"""Z3 backend: the bounded encoding of :mod:`.bounded` solved by Z3.

The pseudo-Boolean model is handed to Z3 as SMT-LIB 2 text in Z3's dialect (:mod:`.smtlib`:
clauses, ``(_ pbeq ...)`` one-hot rows and linear equalities, ``(_ at-most 1 ...)`` for distinct
first visits) and parsed by Z3 itself, which is an order of magnitude faster than building the
same terms through the Python API. Each objective is one ``z3.Optimize`` call on weighted soft
constraints (a term ``c * x`` is the soft clause ``not x`` of weight ``c``): Z3's MaxSAT engine
proves the optimum itself, which is why this backend does not iterate a bound on the cost.

Variables are read back through the pool: every variable's symbol is derived from its key when it
is declared, and the model's values are looked up by that symbol (never parsed back into a key).

Deterministic: ``random_seed = 0``, and the answer is the unique lexicographically smallest
optimal trace anyway.
"""

from __future__ import annotations

import z3  # at module top: a missing package fails the import (registry)

from tabula.synthesis.backends.bounded import Analysis, BoundedBackend, Encoding, Formula, Solution, decode, normalize
from tabula.synthesis.backends.smtlib import SmtLibSink
from tabula.synthesis.problem import TraceProblem

__all__ = ["Z3Backend", "Z3Session"]


class Z3Session:
    """One Z3 model of one problem at one bound (kept as SMT-LIB text; each solve parses it)."""

    def __init__(self, problem: TraceProblem, analysis: Analysis, N: int, relaxed: bool, *,
                 seed: int, engine: str) -> None:
        self.sink = SmtLibSink(dialect="z3")
        self.formula = Formula(self.sink, problem)
        self.encoding = Encoding(problem, analysis, N, self.formula, relaxed=relaxed)
        self.seed = seed
        self.engine = engine
        self.value = None

    def soft(self, terms) -> str:
        """``minimize sum(c * x)`` as weighted soft clauses (the constant part dropped)."""
        _, norm = normalize(terms)
        names = self.sink.names
        out = []
        for c, x in norm:
            if c > 0:
                out.append(f"(assert-soft (not {names[x]}) :weight {c})")
            else:
                out.append(f"(assert-soft {names[x]} :weight {-c})")
        return "\n".join(out)

    def minimize(self, terms, seconds: float) -> tuple[str, Solution | None]:
        opt = z3.Optimize()
        opt.set("timeout", max(1, int(seconds * 1000)))
        opt.set("random_seed", self.seed)
        if self.engine:
            opt.set("maxsat_engine", self.engine)
        opt.from_string(self.sink.text() + self.soft(terms))
        answer = opt.check()
        if answer == z3.unsat:
            self.value = None
            return "infeasible", None
        model = None
        try:
            model = opt.model()
        except z3.Z3Exception:
            model = None
        if model is None or (answer != z3.sat and len(model) == 0):
            self.value = None
            return "unknown", None
        self._read(model)
        return ("optimal" if answer == z3.sat else "feasible"), decode(self.encoding, self.value)

    def hint(self, lits) -> None:
        """Z3's optimiser takes no solution hints; the cost bound the driver adds does the work."""

    def _read(self, model) -> None:
        truth = {d.name(): z3.is_true(model[d]) for d in model.decls()}
        names = self.sink.symbols
        self.value = lambda var: truth.get(names[var], False)


class Z3Backend(BoundedBackend):
    """Bounded-length Z3 backend (see :mod:`tabula.synthesis.backends.bounded` for the bound)."""

    name = "z3"

    def __init__(self, *, time_limit: float = 60.0, seed: int = 0, engine: str = "") -> None:
        super().__init__(time_limit=time_limit)
        self.seed = seed
        self.engine = engine

    def session(self, problem: TraceProblem, analysis: Analysis, N: int, relaxed: bool) -> Z3Session:
        return Z3Session(problem, analysis, N, relaxed, seed=self.seed, engine=self.engine)
