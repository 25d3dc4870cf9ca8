"""Z3 backend: the bounded encoding (:mod:`tabula.synthesis.bounded`) solved by Z3.

The pseudo-Boolean model is handed to Z3 as SMT-LIB 2 text in Z3's dialect (:mod:`.smtlib`:
clauses, ``(_ pbeq ...)`` for one-hot rows and linear equalities, ``(_ at-most 1 ...)`` for distinct
first visits) and parsed by Z3 itself, an order of magnitude faster than building the same terms
through the Python API. The optimum is one ``z3.Optimize`` call over weighted soft constraints (a
term ``c * x`` is the soft clause ``not x`` of weight ``c``): Z3's MaxSAT engine (MaxRes) proves
the lower bound itself, which measured faster than iterating a bound on the cost or ``minimize``.
It runs in a child process that is killed if it outlives its time limit (:mod:`.z3_child`), since
``Optimize.check`` can ignore both its timeout and an interrupt.
The tie-breaking phase asks one incremental ``QF_FD`` solver (only new constraints are parsed) for
a lexicographically smaller trace until it answers ``unsat``.

Variables are read back through the pool: each variable's symbol is derived from its key when it
is declared, and a model's values are looked up by that symbol (never parsed back into a key).

Deterministic: ``random_seed = 0``; and the answer is the unique lexicographically smallest
optimal trace anyway.
"""

from __future__ import annotations

import threading

import z3  # at module top: a missing package fails the import (registry)

from tabula.synthesis.backends.smtlib import SmtLibSink
from tabula.synthesis.backends.z3_child import optimize
from tabula.synthesis.bounded.analysis import Analysis
from tabula.synthesis.bounded.decode import Solution, decode
from tabula.synthesis.bounded.driver import BoundedBackend
from tabula.synthesis.bounded.encoding import Encoding
from tabula.synthesis.bounded.pb import Formula, normalize
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.result import Status

__all__ = ["Z3Backend", "Z3Run", "WATCHDOG_GRACE"]

WATCHDOG_GRACE = 0.25
"""Seconds past its own timeout after which a Z3 check is interrupted (Z3 does not always stop)."""


def _check(solver, seconds: float) -> object:
    """``solver.check()`` under its own ``timeout`` of ``seconds``, with a watchdog that interrupts
    Z3's context if the check runs :data:`WATCHDOG_GRACE` seconds past it (it then answers unknown)."""
    solver.set("timeout", max(1, int(seconds * 1000)))
    timer = threading.Timer(seconds + WATCHDOG_GRACE, solver.ctx.interrupt)
    timer.daemon = True
    timer.start()
    try:
        return solver.check()
    finally:
        timer.cancel()


class Z3Run:
    """One Z3 model of one problem at one bound, kept as SMT-LIB text that each solve parses (a
    :class:`~tabula.synthesis.bounded.driver.SolverRun`)."""

    lex_by_search = True  # an incremental solver answers "anything smaller?" faster than Optimize
    caps_cost = False  # a cost cap slows MaxRes down many times over (measured): the hint alone helps

    def __init__(self, problem: TraceProblem, analysis: Analysis, N: int, relaxed: bool, *,
                 seed: int, engine: str, deadline: float | None = None) -> None:
        self.sink = SmtLibSink(dialect="z3")
        self.formula = Formula(self.sink, problem)
        self.formula.pool.deadline = deadline
        self.encoding = Encoding(problem, analysis, N, self.formula, relaxed=relaxed)
        self.seed = seed
        self.engine = engine
        self.value = None
        self.solver: z3.Solver | None = None
        self.sent = (0, 0)  # declarations and assertions the incremental solver has
        self.hints: list[int] = []
        self.objective_bound = None  # Z3's MaxSAT engine reports no bound here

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

    def minimize(self, terms, seconds: float) -> tuple[Status, Solution | None]:
        """One optimisation, in a child process killed if it overruns (:mod:`.z3_child`)."""
        names = self.sink.symbols
        hints = [(names[abs(lit)], lit > 0) for lit in self.hints]
        answer, values = optimize(self.sink.text() + self.soft(terms), names, seconds, seed=self.seed,
                                  engine=self.engine, hints=hints)
        if answer == "unsat":
            self.value = None
            return Status.infeasible, None
        if values is None:
            self.value = None
            return Status.timeout, None
        self.value = lambda var: bool(values[var])
        return (Status.optimal if answer == "sat" else Status.feasible), decode(self.encoding, self.value)

    def satisfy(self, seconds: float) -> tuple[Status, Solution | None]:
        """Check the constraints so far with one incremental solver (only new text is parsed)."""
        if self.solver is None:
            self.solver = z3.SolverFor("QF_FD")  # Booleans and pseudo-Boolean constraints: the SAT core
            self.solver.set("random_seed", self.seed)
        decls, body = self.sink.decls, self.sink.body
        d0, b0 = self.sent
        self.solver.from_string("\n".join(decls[d0:] + body[b0:]))
        self.sent = (len(decls), len(body))
        self._warm(self.solver)
        answer = _check(self.solver, seconds)
        if answer == z3.sat:
            self._read(self.solver.model())
            return Status.feasible, decode(self.encoding, self.value)
        self.value = None
        return (Status.infeasible if answer == z3.unsat else Status.timeout), None

    def hint(self, lits) -> None:
        """A warm start: the next checks start from these values (``set_initial_value``)."""
        self.hints = [lit for lit in dict.fromkeys(lits) if abs(lit) > 1]

    def _warm(self, solver) -> None:
        names = self.sink.symbols
        for lit in self.hints:
            solver.set_initial_value(z3.Bool(names[abs(lit)]), z3.BoolVal(lit > 0))

    def _read(self, model) -> None:
        truth = {d.name(): z3.is_true(model[d]) for d in model.decls()}
        names = self.sink.symbols

        def value(var: int) -> bool:
            name = names[var]
            if name not in truth:  # not in the model: ask it (eliminated variables, don't-cares)
                truth[name] = z3.is_true(model.eval(z3.Bool(name), model_completion=True))
            return truth[name]

        self.value = value


class Z3Backend(BoundedBackend):
    """Bounded-length Z3 backend (see :mod:`tabula.synthesis.bounded.driver` for the bound)."""

    name = "z3"

    def __init__(self, *, time_limit: float = 60.0, seed: int = 0, engine: str = "", exact_bound: bool = True) -> None:
        super().__init__(time_limit=time_limit, exact_bound=exact_bound)
        self.seed = seed
        self.engine = engine

    def new_run(self, problem: TraceProblem, analysis: Analysis, N: int, relaxed: bool,
                deadline: float | None = None) -> Z3Run:
        return Z3Run(problem, analysis, N, relaxed, seed=self.seed, engine=self.engine, deadline=deadline)
