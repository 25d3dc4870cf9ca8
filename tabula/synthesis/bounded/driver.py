"""Driving a solver over the bounded encoding: the bound loop, then tie-breaking, for any solver.

The driver solves at bound ``N`` and stops once ``min(structural_bound, cost_bound(C)) <= N`` for
the optimum ``C`` at ``N``: then no longer trace is cheaper, or as cheap and shorter, and only then
is the status ``optimal`` (``encodings/README.md``, "The bound N"). Infeasible at the structural
bound is infeasible; a relaxed solve then names the first requirement that cannot be met.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from typing import Callable, Protocol, Sequence

from tabula.errors import SynthesisError
from tabula.synthesis.backends.base import Answer, TimedBackend, unmet_requirement
from tabula.synthesis.bounded.analysis import Analysis, analyse
from tabula.synthesis.bounded.decode import Solution
from tabula.synthesis.bounded.encoding import Encoding
from tabula.synthesis.bounded.pb import truth
from tabula.synthesis.bounded.tiebreak import TieBreak
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.result import Status

__all__ = ["SolverRun", "SolverFactory", "Driver", "BoundedBackend"]

logger = logging.getLogger(__name__)


class SolverRun(Protocol):
    """One solver holding one :class:`Encoding` (a backend builds it for a bound ``N``).

    Constraints the encoding adds after a solve take part in the next one. After a solve that found
    a model, ``value(var)`` is the truth value of a variable in it.
    """

    encoding: Encoding
    value: Callable[[int], bool] | None

    lex_by_search: bool
    """True: tie-break by asking for a lexicographically smaller trace until there is none
    (:meth:`satisfy`, suits incremental solvers); False: by minimising lexicographic weights."""

    def minimize(self, terms: Sequence[tuple[int, int]], seconds: float) -> tuple[Status, Solution | None]:
        """Minimise ``sum(c * lit)``: optimal, feasible (a model, not proved optimal), infeasible or
        timeout (no model in time), and the best model."""

    def satisfy(self, seconds: float) -> tuple[Status, Solution | None]:
        """Any model of the constraints so far: feasible (found), infeasible or timeout."""

    def hint(self, lits: Sequence[int]) -> None:
        """Literals a good solution makes true (a solver may start its search from them)."""


SolverFactory = Callable[[TraceProblem, Analysis, int, bool], SolverRun]
"""``(problem, analysis, N, relaxed)`` -> a solver holding that encoding."""


@dataclass(frozen=True)
class _Settled:
    """The bound loop's success: the solver at the final bound and the optimum found there."""

    run: SolverRun
    best: Solution
    bound: int


class Driver:
    """The bound loop (see the module docstring) and the tie-breaking phase, for any solver."""

    def __init__(self, problem: TraceProblem, factory: SolverFactory, name: str, time_limit: float) -> None:
        self.problem = problem
        self.factory = factory
        self.name = name
        self.time_limit = time_limit
        self.calls = 0
        self.started = time.perf_counter()

    def run(self) -> Answer:
        self.started = time.perf_counter()
        analysis = analyse(self.problem)
        if analysis.reason:
            return Answer(Status.infeasible, reason=analysis.reason, nodes=self.calls)
        settled = self._bound_loop(analysis)
        if isinstance(settled, Answer):
            return settled
        run, best = settled.run, settled.best
        enc = run.encoding
        enc.fix_cost_and_length(best.cost, best.length)
        tie = TieBreak(enc, best.length)
        run.hint(best.literals(enc) + [tie.literal(t, g) for t, g in enumerate(best.indices)])
        best = self._lex_by_search(run, tie, best) if run.lex_by_search else self._lex_by_weights(run, tie, best)
        return self._answer(Status.optimal, best, settled.bound)

    def _bound_loop(self, analysis: Analysis) -> Answer | _Settled:
        """Solve at growing bounds until the optimum at ``N`` is proved the optimum over all lengths."""
        N = analysis.initial_bound()
        incumbent: Solution | None = None
        while True:
            started = time.perf_counter()
            run = self.factory(self.problem, analysis, N, False)
            if incumbent is not None:  # representable at the larger bound: the optimum is no dearer
                run.encoding.formula.linear(run.encoding.cost_terms, None, incumbent.cost)
                run.hint(incumbent.literals(run.encoding))
            status, best = run.minimize(run.encoding.objective(), self.remaining())
            self.calls += 1
            logger.debug("%s: N=%d %s cost=%s length=%s %.1fms", self.name, N, status.value, best and best.cost,
                         best and best.length, 1000 * (time.perf_counter() - started))
            if status is Status.timeout:  # the trace found at a smaller bound, if any, is the best one
                return self._answer(Status.timeout, incumbent, N, "time limit reached before optimality was proved"
                                    if incumbent else "time limit reached before any trace was found")
            if status is Status.feasible:
                return self._answer(Status.timeout, best, N, "time limit reached before optimality was proved")
            if status is Status.infeasible:
                if N >= analysis.structural_bound:
                    return Answer(Status.infeasible, reason=self.explain(analysis), nodes=self.calls, length_bound=N)
                N = min(analysis.structural_bound, 2 * N)
                continue
            assert best is not None
            need = analysis.cost_bound(best.cost)
            if need <= N:
                return _Settled(run, best, N)
            N = min(need, 2 * N)  # a cheaper trace at a larger bound may lower the bound again
            incumbent = best

    def _lex_by_weights(self, run: SolverRun, tie: TieBreak, best: Solution) -> Solution:
        for t0, t1 in tie.chunks():
            started = time.perf_counter()
            status, better = run.minimize(tie.weights(t0, t1), self.remaining())
            self.calls += 1
            logger.debug("%s: lex [%d,%d) %s %.1fms", self.name, t0, t1, status.value,
                         1000 * (time.perf_counter() - started))
            if status not in (Status.optimal, Status.feasible) or better is None:
                break  # out of time: the cost is still proved minimal
            best = better
            if status is not Status.optimal:
                break
            tie.fix(t0, best.indices[t0:t1])
        return best

    def _lex_by_search(self, run: SolverRun, tie: TieBreak, best: Solution) -> Solution:
        while True:
            tie.require_smaller(best.indices)
            started = time.perf_counter()
            status, better = run.satisfy(self.remaining())
            self.calls += 1
            logger.debug("%s: lex %s %.1fms", self.name, status.value, 1000 * (time.perf_counter() - started))
            if status is not Status.feasible or better is None:
                return best  # none smaller (or out of time: the cost is still proved minimal)
            best = better

    def remaining(self) -> float:
        """Seconds left of the time limit (never quite zero: a solver needs a positive limit)."""
        return max(0.05, self.time_limit - (time.perf_counter() - self.started))

    def explain(self, analysis: Analysis) -> str:
        """Which requirement the most advanced first visits cannot meet (a relaxed, maximising solve)."""
        p = self.problem
        try:
            run = self.factory(p, analysis, analysis.structural_bound, True)
            status, _ = run.minimize(run.encoding.objective(), self.remaining())
            self.calls += 1
            values = run.value if status in (Status.optimal, Status.feasible) else None
        except SynthesisError:  # pragma: no cover - explanation is best effort
            values = None
        if values is None:
            return "no admissible trace exists (proved at the structural bound)"
        enc = run.encoding
        N = enc.bound
        waypoints = sum(truth(values, lit) for lit in enc.waypoints.matched[N][1:])
        hints = sum(truth(values, lit) for lit in enc.hints.matched[N][1:])
        covered = [truth(values, lit) for lit in enc.covered[N]]
        return (unmet_requirement(p, waypoints, hints, covered)
                or "no trace meets every requirement and ends where the last one is met")

    def _answer(self, status: Status, best: Solution | None, N: int, reason: str | None = None) -> Answer:
        if best is None:
            return Answer(status, reason=reason, nodes=self.calls, length_bound=N)
        return Answer(status, best.trace, reason, self.calls, N, encoded_cost=best.cost)


class BoundedBackend(TimedBackend):
    """Base of the solver backends: keyword options only, all with working defaults."""

    name = "bounded"

    def __init__(self, *, time_limit: float = 60.0) -> None:
        self.time_limit = time_limit

    def new_run(self, problem: TraceProblem, analysis: Analysis, N: int, relaxed: bool) -> SolverRun:
        """A solver holding the encoding of ``problem`` at bound ``N``."""
        raise NotImplementedError

    def search(self, problem: TraceProblem, time_limit: float) -> Answer:
        return Driver(problem, self.new_run, self.name, time_limit).run()
