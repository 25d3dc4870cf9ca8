"""CP-SAT backend: the bounded encoding (:mod:`tabula.synthesis.bounded`) solved by OR-Tools CP-SAT.

The pseudo-Boolean model maps onto CP-SAT's own constraints: one-hot rows and the distinct first
visits are ``AddExactlyOne`` / ``AddAtMostOne``; definitions and ladder counters are
``AddBoolOr`` clauses; sums that tie literals together (``move(i)`` as the sum of the move
literals, one closure position per lasso, the cost bound of an incumbent, the fixed cost and length
of the tie-breaking phase) are linear constraints; the shape of a trace (a move first, then moves
and actions, then END to the last position) is an ``AddAutomaton`` over each position's kind. The
objective ``cost * M + length`` is minimised exactly; the tie-breaking phase minimises
lexicographic weights over the whole trace in the same model (with the optimum as a solution hint).
The model is written as the protobuf text of exactly those messages and parsed by the proto in bulk
(:class:`CpSatSink`; a test checks it equals the model the Python API builds from the same primitives).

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
    """Writes the pseudo-Boolean model into a ``CpModel``'s proto, as protobuf text merged in before each solve.

    Each primitive becomes the text of the message CP-SAT's Python API would build for it (variables in order,
    literals as proto indices, linear terms sorted by variable), parsed by the proto in C++ in one go: the API
    made a Python object per variable and per literal, which took most of the time of writing a model. Only
    numbers reach the text; readable names (``named``, for the exported file) are set through the proto."""

    def __init__(self, *, named: bool = True) -> None:
        self.model = cp_model.CpModel()
        self.index: list[int] = [-1]
        """``index[v]``: the proto index of variable ``v`` (the shape's integer variables come in between)."""
        self.named = named
        self._count = 0  # variables in the proto, written or pending
        self._pending: list[str] = []
        self._names: list[tuple[int, str]] = []
        self._text = [""], [""]  # each variable's literal and its negation's, as proto text

    def new_var(self, var: int, name: str) -> None:
        assert var == len(self.index)
        self.index.append(self._count)
        self._text[0].append(str(self._count))
        self._text[1].append(str(-self._count - 1))
        self._count += 1
        self._pending.append("variables { domain: [0, 1] }\n")
        if name:
            self._names.append((self._count - 1, name))

    def _lits(self, lits: Sequence[int]) -> str:
        """CP-SAT's literals: a variable's proto index, or ``-index - 1`` for its negation."""
        pos, neg = self._text
        return ", ".join([pos[x] if x > 0 else neg[-x] for x in lits])

    def clause(self, lits: Sequence[int]) -> None:
        self._pending.append(f"constraints {{ bool_or {{ literals: [{self._lits(lits)}] }} }}\n")

    def exactly_one(self, lits: Sequence[int]) -> None:
        self._pending.append(f"constraints {{ exactly_one {{ literals: [{self._lits(lits)}] }} }}\n")

    def at_most_one(self, lits: Sequence[int]) -> None:
        self._pending.append(f"constraints {{ at_most_one {{ literals: [{self._lits(lits)}] }} }}\n")

    def linear(self, terms, lo, hi) -> None:
        self._linear([(self.index[x], c) for c, x in terms], lo, hi)

    def _linear(self, terms: list[tuple[int, int]], lo: int | None, hi: int | None) -> None:
        """``lo <= sum(c * x) <= hi`` over proto indices."""
        self._pending.append(f"constraints {{ linear {{ {_terms(terms)} "
                             f"domain: [{-_INF if lo is None else lo}, {_INF if hi is None else hi}] }} }}\n")

    def shape(self, rows) -> None:
        """A move (or END: no first visit) first, then moves and actions, then END to the last
        position: an automaton over the positions' kinds (``kind = action + 2 * end``: 0 move, 1 action, 2 END)."""
        kinds = []
        for i, (_, action, end) in enumerate(rows):
            kind = self._count
            self._count += 1
            self._pending.append("variables { domain: [0, 2] }\n")
            self._names.append((kind, f"kind[{i}]"))
            self._linear([(self.index[action], -1), (self.index[end], -2), (kind, 1)], 0, 0)
            kinds.append(kind)
        exprs = " ".join(f"exprs {{ vars: {k} coeffs: 1 }}" for k in kinds)
        self._pending.append(
            "constraints { automaton { final_states: [1, 2] transition_tail: [0, 0, 1, 1, 1, 2] "
            f"transition_head: [1, 2, 1, 1, 2, 2] transition_label: [0, 2, 0, 1, 2, 2] {exprs} }} }}\n")

    def flush(self) -> cp_model.CpModel:
        """The model with every primitive written so far."""
        if self._pending:
            self.model.proto.merge_text_format("".join(self._pending))
            self._pending = []
            variables = self.model.proto.variables
            for i, name in self._names:
                variables[i].name = name
            self._names = []
        return self.model

    def minimize(self, terms: Sequence[tuple[int, int]], offset: int) -> None:
        """Replace the objective by ``offset + sum(c * x)`` over positive variables."""
        proto = self.flush().proto
        proto.clear_objective()
        shift = f"offset: {offset} " if offset else ""
        body = _terms([(self.index[x], c) for c, x in terms])
        proto.merge_text_format(f"objective {{ {body} {shift}scaling_factor: 1 }}")

    def hint(self, lits: Sequence[int]) -> None:
        """Replace the solution hint by these literals (the constant true left out)."""
        proto = self.flush().proto
        proto.clear_solution_hint()
        lits = [lit for lit in dict.fromkeys(lits) if abs(lit) > 1]
        if lits:
            vs = ", ".join(str(self.index[abs(lit)]) for lit in lits)
            values = ", ".join("1" if lit > 0 else "0" for lit in lits)
            proto.merge_text_format(f"solution_hint {{ vars: [{vs}] values: [{values}] }}")


def _terms(terms: list[tuple[int, int]]) -> str:
    """``vars`` and ``coeffs`` of ``(proto index, coefficient)`` pairs, in index order (as the API writes them)."""
    terms = sorted(terms)
    return f"vars: [{', '.join(str(i) for i, _ in terms)}] coeffs: [{', '.join(str(c) for _, c in terms)}]"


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
        model = self.sink.flush()
        status = solver.solve(model)
        bounded = status not in (cp_model.INFEASIBLE, cp_model.MODEL_INVALID) and model.has_objective()
        self.objective_bound = math.floor(solver.best_objective_bound) // first_weight if bounded else None
        if status in (cp_model.OPTIMAL, cp_model.FEASIBLE):
            solution = list(solver.response_proto.solution)
            index = self.sink.index
            self.value = lambda var: bool(solution[index[var]])
        else:
            self.value = None
        return status

    def _objective(self, terms) -> None:
        offset, norm = normalize(terms)
        self.sink.minimize(norm, offset)

    def minimize(self, objective: Objective, seconds: float) -> tuple[Status, Solution | None]:
        """One solve of the weighted sum of the objective's levels (``objective_bound``: its proven bound,
        divided by the first level's weight, is one on the first level, the later levels' sum being
        non-negative and below that weight)."""
        self._objective(objective.weighted())
        status = _STATUS.get(self._solve(seconds, objective.weights[0]), Status.timeout)
        return status, decode(self.encoding, self.value) if self.value else None

    def satisfy(self, seconds: float) -> tuple[Status, Solution | None]:
        self.sink.flush().proto.clear_objective()
        status = _STATUS.get(self._solve(seconds), Status.timeout)
        if status in (Status.optimal, Status.feasible):
            return Status.feasible, decode(self.encoding, self.value)
        return status, None

    def hint(self, lits, solution=None) -> None:
        self.sink.hint(lits)

    def model_text(self) -> str:
        """The CP-SAT model with its objective ``cost * M + length``, in protobuf text format."""
        self._objective(self.encoding.objective().weighted())
        return str(self.sink.flush().proto)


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
