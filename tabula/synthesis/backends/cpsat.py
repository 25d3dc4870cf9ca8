"""CP-SAT backend: the bounded encoding (:mod:`tabula.synthesis.bounded`) solved by OR-Tools CP-SAT.

The pseudo-Boolean model maps onto CP-SAT's own constraints: one-hot rows and the distinct first
visits are ``AddExactlyOne`` / ``AddAtMostOne``; definitions and ladder counters are
``AddBoolOr`` clauses; sums that tie literals together (``move(i)`` as the sum of the move
literals, one closure position per lasso, the cost bound of an incumbent, the fixed cost and length
of the tie-breaking phase) are linear constraints; the shape of a trace (a move first, then moves
and actions, then END to the last position) is an ``AddAutomaton`` over each position's kind. The
objective ``cost * M + length`` is minimised exactly; the tie-breaking phase minimises
lexicographic weights over the whole trace in the same model (with the optimum as a solution hint).

Deterministic by default: one worker, ``random_seed = 0``; ``workers`` (``--workers``) lets CP-SAT
run a portfolio of several, whose timing varies, while the answer is the unique lexicographically
smallest optimal trace anyway.
"""

from __future__ import annotations

import math
from typing import Sequence

from ortools.sat.python import cp_model  # at module top: a missing package fails the import (registry)

from tabula.synthesis.bounded.analysis import Analysis
from tabula.synthesis.bounded.decode import Solution, decode
from tabula.synthesis.bounded.driver import BoundedBackend
from tabula.synthesis.bounded.encoding import Encoding
from tabula.synthesis.bounded.pb import BaseSink, Formula, Objective, normalize
from tabula.synthesis.limits import check_workers
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.result import Status

__all__ = ["CpSatBackend", "CpSatSink", "CpSatRun"]

_STATUS = {cp_model.OPTIMAL: Status.optimal, cp_model.FEASIBLE: Status.feasible, cp_model.INFEASIBLE: Status.infeasible}
"""CP-SAT's answer -> ours (anything else: no model within the time limit)."""

_INF = cp_model.INT_MAX


class CpSatSink(BaseSink):
    """Writes the pseudo-Boolean model into a ``CpModel``."""

    def __init__(self, *, named: bool = True) -> None:
        self.model = cp_model.CpModel()
        self.vars: list = [None]
        self.negated: list = [None]
        """``negated[v]`` is ``~vars[v]``, made once (CP-SAT makes a new object for each ``~``: making
        them per clause took most of the time of writing a model)."""
        self.named = named

    def new_var(self, var: int, name: str) -> None:
        assert var == len(self.vars)
        v = self.model.new_bool_var(name)
        self.vars.append(v)
        self.negated.append(~v)

    def lit(self, lit: int):
        return self.vars[lit] if lit > 0 else self.negated[-lit]

    def _lits(self, lits: Sequence[int]) -> list:
        vs, ns = self.vars, self.negated
        return [vs[x] if x > 0 else ns[-x] for x in lits]

    def clause(self, lits: Sequence[int]) -> None:
        self.model.add_bool_or(self._lits(lits))

    def exactly_one(self, lits: Sequence[int]) -> None:
        self.model.add_exactly_one(self._lits(lits))

    def at_most_one(self, lits: Sequence[int]) -> None:
        self.model.add_at_most_one(self._lits(lits))

    def linear(self, terms, lo, hi) -> None:
        expr = cp_model.LinearExpr.weighted_sum([self.vars[x] for _, x in terms], [c for c, _ in terms])
        self.model.add_linear_constraint(expr, -_INF if lo is None else lo, _INF if hi is None else hi)

    def shape(self, rows) -> None:
        """A move (or END: no first visit) first, then moves and actions, then END to the last
        position: an automaton over the positions' kinds."""
        kinds = []
        for i, (_, action, end) in enumerate(rows):
            kind = self.model.new_int_var(0, 2, f"kind[{i}]")  # 0 move, 1 action, 2 END
            self.model.add(kind == self.vars[action] + 2 * self.vars[end])
            kinds.append(kind)
        self.model.add_automaton(kinds, 0, [1, 2], [(0, 0, 1), (0, 2, 2), (1, 0, 1), (1, 1, 1), (1, 2, 2), (2, 2, 2)])


class CpSatRun:
    """One CP-SAT model of one problem at one bound (a :class:`~tabula.synthesis.bounded.driver.SolverRun`)."""

    lex_by_search = False  # one optimisation over lexicographic weights proves the order directly
    caps_cost = True  # with the hint and the lower bound, the incumbent's cost as a cap: measured fastest

    def __init__(self, problem: TraceProblem, analysis: Analysis, N: int, relaxed: bool, *,
                 workers: int, seed: int, deadline: float | None = None, named: bool = False) -> None:
        self.sink = CpSatSink(named=named)
        self.formula = Formula(self.sink, problem)
        self.formula.pool.deadline = deadline
        self.encoding = Encoding(problem, analysis, N, self.formula, relaxed=relaxed)
        self.workers = workers
        self.seed = seed
        self.value = None
        self.objective_bound: int | None = None

    def _solve(self, seconds: float, first_weight: int = 1) -> int:
        solver = cp_model.CpSolver()
        solver.parameters.num_workers = self.workers
        solver.parameters.random_seed = self.seed
        solver.parameters.max_time_in_seconds = seconds
        # measured on the reference suite and the ladder: on these models presolve costs more than it saves, and
        # so do the LP relaxation, symmetry detection and probing (without them: 0.6x the solve time on the suite,
        # 16 instead of 12 of the 24 hardest rungs proved within 10 s), and the SAT inprocessing between restarts
        # (without it: 0.58x the solve time on the suite, 31 of the 36 rungs proved within 10 s either way)
        solver.parameters.cp_model_presolve = False
        solver.parameters.linearization_level = 0
        solver.parameters.symmetry_level = 0
        solver.parameters.cp_model_probing_level = 0
        solver.parameters.use_sat_inprocessing = False
        status = solver.solve(self.sink.model)
        bounded = status not in (cp_model.INFEASIBLE, cp_model.MODEL_INVALID) and self.sink.model.has_objective()
        self.objective_bound = math.floor(solver.best_objective_bound) // first_weight if bounded else None
        if status in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            solution = list(solver.response_proto.solution)
            index = [None] + [v.index for v in self.sink.vars[1:]]
            self.value = lambda var: bool(solution[index[var]])
        else:
            self.value = None
        return status

    def _objective(self, terms) -> None:
        offset, norm = normalize(terms)
        expr = cp_model.LinearExpr.weighted_sum([self.sink.vars[x] for _, x in norm], [c for c, _ in norm])
        self.sink.model.minimize(expr + offset)

    def minimize(self, objective: Objective, seconds: float) -> tuple[Status, Solution | None]:
        """One solve of the weighted sum of the objective's levels (``objective_bound``: its proven bound,
        divided by the first level's weight, is one on the first level, the later levels' sum being
        non-negative and below that weight)."""
        self._objective(objective.weighted())
        status = _STATUS.get(self._solve(seconds, objective.weights[0]), Status.timeout)
        return status, decode(self.encoding, self.value) if self.value else None

    def satisfy(self, seconds: float) -> tuple[Status, Solution | None]:
        self.sink.model.clear_objective()
        status = _STATUS.get(self._solve(seconds), Status.timeout)
        if status in (Status.optimal, Status.feasible):
            return Status.feasible, decode(self.encoding, self.value)
        return status, None

    def hint(self, lits) -> None:
        model = self.sink.model
        model.clear_hints()
        for lit in dict.fromkeys(lits):
            if abs(lit) > 1:
                model.add_hint(self.sink.vars[abs(lit)], lit > 0)

    def model_text(self) -> str:
        """The CP-SAT model with its objective ``cost * M + length``, in protobuf text format."""
        self._objective(self.encoding.objective().weighted())
        return str(self.sink.model.proto)


class CpSatBackend(BoundedBackend):
    """Bounded-length CP-SAT backend (see :mod:`tabula.synthesis.bounded.driver` for the bound)."""

    name = "cpsat"

    def __init__(self, *, time_limit: float = 60.0, workers: int = 1, seed: int = 0, exact_bound: bool = True) -> None:
        super().__init__(time_limit=time_limit, exact_bound=exact_bound)
        self.workers = check_workers(workers)
        self.seed = seed

    def new_run(self, problem: TraceProblem, analysis: Analysis, N: int, relaxed: bool,
                deadline: float | None = None) -> CpSatRun:
        return CpSatRun(problem, analysis, N, relaxed, workers=self.workers, seed=self.seed, deadline=deadline)
