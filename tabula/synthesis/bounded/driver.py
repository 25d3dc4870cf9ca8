"""Driving a solver over the bounded encoding: a first answer, the bound loop, then tie-breaking.

A fast first answer (the beam search of :mod:`tabula.synthesis.search.beam`) bounds the cost from
above and is handed to the solver as a hint; the admissible cost bound of the exact search at the
empty prefix bounds it from below (both redundant: they cut no optimum). The driver then solves at
bound ``N`` and stops once ``min(structural_bound, cost_bound(C)) <= N`` for the optimum ``C`` at
``N``: then no longer trace is cheaper, or as cheap and shorter (``encodings/README.md``, "The bound
N"). Infeasible at the structural bound is infeasible; a relaxed solve then names the first
requirement that cannot be met. The status is ``optimal`` only once the tie-break is proved too: by the
exact search's bounds where they certify it (:mod:`tabula.synthesis.search.certificate`), else by the solver,
asked only where the bounds leave a smaller trace possible; a time limit ends in ``feasible`` with the best
trace and a proven lower bound, or in ``timeout``.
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
from tabula.synthesis.bounded.pb import Objective, OutOfTime, truth
from tabula.synthesis.bounded.tiebreak import TieBreak
from tabula.synthesis.checker import evaluate
from tabula.synthesis.limits import check_time_limit
from tabula.synthesis.search.beam import first_answer
from tabula.synthesis.search.bounds import INF, Bounds
from tabula.synthesis.search.certificate import open_options
from tabula.synthesis.search.space import Space
from tabula.synthesis.search.tables import Tables
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.result import Status

__all__ = ["SolverRun", "SolverFactory", "Driver", "BoundedBackend"]

logger = logging.getLogger(__name__)

BEAM_SHARE = 0.1
"""This share of the time limit (at least :data:`BEAM_FLOOR` seconds, at most half the limit) goes to
the first answer at most."""

BEAM_FLOOR = 0.4
"""Measured: the widest beam on the r12 c3 rung takes 0.2-0.3 s on a 2-core machine, and with a 1 s limit the
first answer is what the solvers return there (a floor of 0.25 s left them 3 above the optimum in some runs)."""

BEAM_WIDTHS = (1, 4, 16)
"""The first answer's beams, widest last, each run while the budget lasts and the best so far is above the
lower bound (measured on the ladder: greedy is 1-3 above the optimum on open sketches with two or three
commands, width 16 optimal on every rung within about 0.2 s; stopping once a wider beam finds nothing
cheaper saved 15% on the reference suite and left CP-SAT and Z3 1-3 above the optimum on those rungs)."""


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

    def minimize(self, objective: Objective, seconds: float) -> tuple[Status, Solution | None]:
        """Minimise ``objective``'s levels in order: optimal, feasible (a model, not proved optimal),
        infeasible or timeout (no model in time), and the best model."""

    def satisfy(self, seconds: float) -> tuple[Status, Solution | None]:
        """Any model of the constraints so far: feasible (found), infeasible or timeout."""

    def hint(self, lits: Sequence[int], solution: Solution | None = None) -> None:
        """Literals a good solution makes true (a solver may start its search from them); ``solution``: the
        admissible trace they describe, with its real cost and length (a solver may take it as its first model)."""

    objective_bound: int | None
    """After :meth:`minimize`: a proven lower bound on the objective's first level, if the solver gives one."""

    caps_cost: bool
    """Whether an incumbent's cost is added as an upper bound (measured: it speeds CP-SAT up many times
    over; Z3's search gets it too)."""


SolverFactory = Callable[..., SolverRun]
"""``(problem, analysis, N, relaxed, deadline=None)`` -> a solver holding that encoding (building it
past ``deadline`` raises :class:`~tabula.synthesis.bounded.pb.OutOfTime`)."""


@dataclass(frozen=True)
class _Settled:
    """The optimum's cost and length settled: the trace, the bound ``N`` of the tie-break's model, and the
    solver holding that model (None when none was built: the first answer met the floors)."""

    run: SolverRun | None
    best: Solution
    bound: int


class Driver:
    """The first answer, the bound loop and the tie-breaking phase (see the module docstring)."""

    def __init__(self, problem: TraceProblem, factory: SolverFactory, name: str, time_limit: float,
                 exact_bound: bool = True) -> None:
        self.problem = problem
        self.factory = factory
        self.name = name
        self.time_limit = time_limit
        self.exact_bound = exact_bound
        self.calls = 0
        self.started = time.perf_counter()
        self.lower = 0
        """A proven lower bound on the optimal cost."""
        self.tables: Tables | None = None
        self.bounds: Bounds | None = None
        self.seen: dict[tuple, tuple[int, int]] = {}
        """The exact search's tables and bounds, and the bounds of the keys met (the first answer's, and the
        tie-break certificate's)."""
        self.root: tuple[int, int] | None = None
        """The exact search's admissible bounds at the empty prefix: the cost, and the length of every
        trace that costs no more than that (:meth:`Bounds.evaluate`), when ``exact_bound``."""

    def run(self) -> Answer:
        self.started = time.perf_counter()
        analysis = analyse(self.problem)
        if analysis.reason:
            return Answer(Status.infeasible, reason=analysis.reason, nodes=self.calls)
        first = self._first_answer()
        settled = self._at_the_floors(analysis, first) or self._bound_loop(analysis, first)
        if isinstance(settled, Answer):
            return settled
        best = settled.best
        self.lower = best.cost
        options = self._open_options(best)
        if options == frozenset():
            return self._answer(Status.optimal, best, settled.bound)
        try:
            run = settled.run or self.factory(self.problem, analysis, settled.bound, False,
                                              deadline=self.started + self.time_limit)
            enc = run.encoding
            enc.fix_cost_and_length(best.cost, best.length)
            tie = TieBreak(enc, best.length)
            run.hint(best.literals(enc) + [tie.literal(t, g) for t, g in enumerate(best.indices)])
            if run.lex_by_search:
                best, proved = self._lex_by_search(run, tie, best, options)
            else:
                best, proved = self._lex_by_weights(run, tie, best)
        except OutOfTime:  # building the tie-breaking model or constraints ran past the limit
            proved = False
        if proved:
            return self._answer(Status.optimal, best, settled.bound)
        return self._answer(Status.feasible, best, settled.bound,
                            "time limit reached after the optimal cost was proved, before the tie-break was settled")

    def _open_options(self, best: Solution) -> frozenset[tuple[int, int]] | None:
        """Where a smaller trace of ``best``'s (proved optimal) cost and length may leave it, the exact search's
        bounds ruling out the rest (:func:`~tabula.synthesis.search.certificate.open_options`; empty: ``best`` is
        the tie-break's choice, and no solver need settle it); None without those bounds (``exact_bound``)."""
        if not self.exact_bound or self.tables is None:
            return None
        options = open_options(self.tables, self.bounds, best.indices, best.cost, best.length, seen=self.seen)
        logger.debug("%s: the tie-break %s by the exact search's bounds", self.name,
                     "is certified" if options == frozenset() else
                     f"leaves {'every option' if options is None else len(options)} open")
        return options

    def _first_answer(self) -> Solution | None:
        """The beam search's trace (an upper bound and a hint), and the exact search's admissible
        bound at the empty prefix (``self.lower``)."""
        self.tables = tables = Tables(self.problem)
        self.bounds = bounds = Bounds(tables)
        seen = self.seen
        if self.exact_bound:
            cost, length = bounds.evaluate(Space(tables).root())
            if cost < INF:
                self.root = (max(0, cost), length)
                self.lower = self.root[0]
        budget = max(BEAM_SHARE * self.time_limit, min(BEAM_FLOOR, 0.5 * self.time_limit))
        found = None
        for width in BEAM_WIDTHS:  # greedy first: cheap; wider while it may still pay (sharing the bounds met)
            found = _better(found, first_answer(tables, self.started + budget, width=width, lower=self.lower,
                                                bounds=bounds, seen=seen))
            if found is not None and found[0] <= self.lower:
                break
        if found is None:
            return None
        cost, built = found
        report = evaluate(self.problem, built.trace)
        if not report.admissible or report.cost.total != cost:  # pragma: no cover - the checker is the judge
            raise SynthesisError(f"{self.name}: the first answer {built.trace} is not admissible: {report.violations}")
        return Solution(built.indices, built.trace, cost, len(built.indices), built.prefix, built.close, built.rejoin)

    def _bound_loop(self, analysis: Analysis, incumbent: Solution | None) -> Answer | _Settled:
        """Solve at growing bounds until the optimum at ``N`` is proved the optimum over all lengths."""
        N = analysis.initial_bound()
        if incumbent is not None:  # room for the first answer: the hint fits, and the first model is feasible
            N = max(N, min(len(incumbent.prefix), analysis.structural_bound))
        built: tuple[int, float] | None = None  # the last bound and how long its model took to build
        run = None
        while True:
            started = time.perf_counter()
            if built is not None and started + built[1] * N / built[0] > self.started + self.time_limit:
                return self._stopped(analysis, run, N, incumbent)  # no time left to build the next model
            try:
                run = self.factory(self.problem, analysis, N, False, deadline=self.started + self.time_limit)
            except OutOfTime:
                return self._stopped(analysis, None, N, incumbent)
            built = (N, time.perf_counter() - started)
            enc = run.encoding
            if incumbent is not None:  # an admissible trace: the optimum is no dearer
                if run.caps_cost:
                    enc.formula.linear(enc.cost_terms, None, incumbent.cost)
                if len(incumbent.prefix) <= N:
                    run.hint(incumbent.literals(enc), incumbent)
            if self.lower > 0:
                enc.formula.linear(enc.cost_terms, self.lower, None)
            objective = self._objective_fixing_known_cost(enc, incumbent)
            status, best = run.minimize(objective, self.remaining())
            self.calls += 1
            logger.debug("%s: N=%d %s cost=%s length=%s %.1fms", self.name, N, status.value, best and best.cost,
                         best and best.length, 1000 * (time.perf_counter() - started))
            if status in (Status.timeout, Status.feasible):
                bounds_cost = objective.levels[0] is enc.cost_terms
                return self._stopped(analysis, run if bounds_cost else None, N, _cheaper(self._admissible(best), incumbent))
            if status is Status.infeasible:
                if N >= analysis.structural_bound:
                    if incumbent is not None:
                        raise SynthesisError(f"{self.name}: no trace at the structural bound, but {incumbent.trace} is admissible")
                    return Answer(Status.infeasible, reason=self.explain(analysis), nodes=self.calls, length_bound=N)
                N = min(analysis.structural_bound, 2 * N)
                continue
            assert best is not None
            self.lower = max(self.lower, min(best.cost, _beyond(analysis, N)))
            need = analysis.cost_bound(best.cost)
            if need <= N or (best.cost <= self.lower and best.length <= N):
                # no cheaper trace at all, and every trace as cheap and no longer fits within N
                return _Settled(run, best, N)
            N = min(need, 2 * N)  # a cheaper trace at a larger bound may lower the bound again
            incumbent = _cheaper(best, incumbent)

    def _at_the_floors(self, analysis: Analysis, first: Solution | None) -> _Settled | None:
        """The first answer, settled without a solve when it meets both of the exact search's floors: it costs the
        proven lower bound, so no trace is cheaper, and its length is the proven least length of the traces that
        cost that much, so none as cheap is shorter. A tie-break model, if one is needed, is built at the loop's
        first bound, or at the least bound the settling rules allow if that is more: every trace that costs that
        much has at most ``cost_bound`` first-visit positions (within the structural bound), and every trace as
        long has at most its length. (Measured: at exactly that least bound CP-SAT's tie-break on the r12 c1 rung
        ran past 10 s where with the first bound's slack it takes 0.4 s.)"""
        if first is None or self.root is None or (first.cost, first.length) != self.root or first.cost > self.lower:
            return None
        N = max(analysis.initial_bound(), min(first.length, analysis.cost_bound(first.cost)))
        logger.debug("%s: N=%d the first answer meets the floors: cost=%d length=%d", self.name, N, first.cost,
                     first.length)
        return _Settled(None, first, N)

    def _objective_fixing_known_cost(self, enc: Encoding, incumbent: Solution | None) -> Objective:
        """What the bound loop minimises: the cost, then the length (the cost's floor: the proven lower
        bound); once an admissible trace costs no more than that bound, its cost is the optimum, so the cost
        is fixed there and only the length is minimised (the same optimum; a far smaller objective to prove)."""
        if incumbent is None or incumbent.cost > self.lower or enc.relaxed:
            return enc.objective(self.lower if self.lower > 0 else None, self._length_floor(self.lower))
        enc.formula.linear(enc.cost_terms, incumbent.cost, incumbent.cost)
        # the length floor is only offered, not asserted: as a constraint it made CP-SAT 3x slower on r8 c1 loop
        return Objective.single(enc.length_terms, self._length_floor(incumbent.cost))

    def _length_floor(self, cost: int) -> int | None:
        """A proven lower bound on the length of the traces that cost ``cost``: the exact search's length
        bound at the empty prefix, which holds for the traces that cost no more than its cost bound."""
        if self.root is None or cost != self.root[0] or self.root[1] >= INF:
            return None
        return self.root[1]

    def _admissible(self, best: Solution | None) -> Solution | None:
        """A solver's trace from before a limit only if the checker admits it at its claimed cost
        (an interrupted solver may hand back a model that is not one)."""
        if best is None:
            return None
        report = evaluate(self.problem, best.trace)
        return best if report.admissible and report.cost.total <= best.cost else None

    def _stopped(self, analysis: Analysis, run: SolverRun | None, N: int, best: Solution | None) -> Answer:
        """Out of time in the bound loop: the best trace known and the lower bound proved so far (``run``: the
        solver whose objective's first level was the cost, if any)."""
        bound = getattr(run, "objective_bound", None) if run is not None and run.encoding.bound == N else None
        if bound is not None:  # no trace within N costs less; longer ones cost at least lower_bound(n)
            self.lower = max(self.lower, min(bound, _beyond(analysis, N)))
        if best is None:
            return Answer(Status.timeout, reason="time limit reached before any trace was found", nodes=self.calls,
                          length_bound=N, lower_bound=self.lower)
        return self._answer(Status.feasible, best, N, "time limit reached before optimality was proved")

    def _lex_by_weights(self, run: SolverRun, tie: TieBreak, best: Solution) -> tuple[Solution, bool]:
        for t0, t1 in tie.chunks():
            started = time.perf_counter()
            status, better = run.minimize(Objective.single(tie.weights(t0, t1)), self.remaining())
            self.calls += 1
            logger.debug("%s: lex [%d,%d) %s %.1fms", self.name, t0, t1, status.value,
                         1000 * (time.perf_counter() - started))
            if status not in (Status.optimal, Status.feasible) or better is None:
                return best, False  # out of time: the cost is still proved minimal
            best = better
            if status is not Status.optimal:
                return best, False
            tie.fix(t0, best.indices[t0:t1])
        return best, True

    def _lex_by_search(self, run: SolverRun, tie: TieBreak, best: Solution,
                       options: frozenset[tuple[int, int]] | None) -> tuple[Solution, bool]:
        """Ask for a smaller trace until there is none; each time only where the bounds leave it open (``options``
        for the first, :meth:`_open_options` for each trace found)."""
        while True:
            tie.require_smaller(best.indices, options)
            started = time.perf_counter()
            status, better = run.satisfy(self.remaining())
            self.calls += 1
            logger.debug("%s: lex %s %.1fms", self.name, status.value, 1000 * (time.perf_counter() - started))
            if status is Status.infeasible:
                return best, True  # none smaller
            if status is not Status.feasible or better is None:
                return best, False  # out of time: the cost is still proved minimal
            best = better
            options = self._open_options(best)
            if options == frozenset():
                return best, True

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
            return Answer(status, reason=reason, nodes=self.calls, length_bound=N, lower_bound=self.lower)
        return Answer(status, best.trace, reason, self.calls, N, encoded_cost=best.cost, lower_bound=self.lower)


def _better(a, b):
    """The cheaper of two first answers ``(cost, built)`` (either may be None)."""
    if a is None or (b is not None and b[0] < a[0]):
        return b
    return a


def _cheaper(a: Solution | None, b: Solution | None) -> Solution | None:
    if a is None or (b is not None and (b.cost, b.length) < (a.cost, a.length)):
        return b
    return a


def _beyond(analysis: Analysis, N: int) -> int:
    """The least cost of a trace with more than ``N`` first-visit positions (as the bound loop knows it)."""
    costs = [analysis.lower_bound(n) for n in range(N + 1, analysis.structural_bound + 1)]
    return min((c for c in costs if c is not None), default=1 << 60)


class BoundedBackend(TimedBackend):
    """Base of the solver backends: keyword options only, all with working defaults."""

    name = "bounded"

    def __init__(self, *, time_limit: float = 60.0, exact_bound: bool = True) -> None:
        self.time_limit = check_time_limit(time_limit)
        self.exact_bound = exact_bound
        """Use the exact search's admissible cost bound at the empty prefix as a redundant lower
        bound (faster; False keeps the solver's proof independent of it, for cross-checks)."""

    def new_run(self, problem: TraceProblem, analysis: Analysis, N: int, relaxed: bool,
                deadline: float | None = None) -> SolverRun:
        """A solver holding the encoding of ``problem`` at bound ``N`` (built before ``deadline``)."""
        raise NotImplementedError

    def search(self, problem: TraceProblem, time_limit: float) -> Answer:
        return Driver(problem, self.new_run, self.name, time_limit, self.exact_bound).run()
