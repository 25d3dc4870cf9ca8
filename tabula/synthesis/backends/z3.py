"""Z3 backend: the bounded encoding (:mod:`tabula.synthesis.bounded`) solved by Z3.

The pseudo-Boolean model is handed to one incremental Z3 solver (its SMT core by default, which takes these
models in faster than its SAT core with native cardinality constraints, ``core="sat"``; encodings/README.md)
as SMT-LIB 2 text in Z3's dialect (:mod:`.smtlib`:
clauses, ``(_ pbeq ...)`` for one-hot rows and linear equalities, ``(_ at-most 1 ...)`` for distinct
first visits), parsed by Z3 itself, an order of magnitude faster than building the same terms through
the Python API; each later solve parses only the constraints added since.

Minimising is a search on that solver (:meth:`Z3Run.minimize`): the first answer's trace is checked
under its own literals as assumptions (propagation only) and becomes the incumbent; then each probe
asks for a model with a smaller objective, the bound held by a fresh assumption, stepping down by 1,
2, 4, ... and bisecting once a probe is refused. With the exact search's lower bound asserted, a
first answer at the optimum is proved with one refused probe. Measured on the reference suite this
is several times faster than Z3's MaxSAT engine (``Optimize``, MaxRes); MaxRes joins only when
the probes have not settled the objective within :data:`RACE_AFTER` seconds (it proves lower
bounds on heavily weighted sums far faster), in a child process, since it can ignore its timeout and
interrupts (:mod:`.z3_child`), and races the probes (:class:`_Rival`). The tie-breaking phase asks the
same solver for a lexicographically smaller trace, where the tie-break certificate leaves one possible,
until it answers ``unsat``. Every check runs under Z3's own timeout with a watchdog
that interrupts the context past it.

Variables are plain numbered symbols (``x1``, ``x2``, ...) declared through the pool, and a model's
values are looked up by the symbol of each variable the decoder asks for (never parsed back into a
key); the exported SMT-LIB file (:mod:`.export`) names them after their keys instead.

Deterministic: ``random_seed = 0``; and the answer is the unique lexicographically smallest
optimal trace anyway.
"""

from __future__ import annotations

import contextlib
import threading
import time

import z3  # at module top: a missing package fails the import (registry)
from z3 import z3core

from tabula.errors import InputError
from tabula.synthesis.backends.smtlib import SmtLibSink
from tabula.synthesis.backends.z3_child import Child
from tabula.synthesis.bounded.analysis import Analysis
from tabula.synthesis.bounded.decode import Solution, decode
from tabula.synthesis.bounded.driver import BoundedBackend
from tabula.synthesis.bounded.encoding import Encoding
from tabula.synthesis.bounded.pb import Formula, Objective, normalize
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.result import Status

__all__ = ["Z3Backend", "Z3Run", "WATCHDOG_GRACE", "CORES", "new_solver"]

WATCHDOG_GRACE = 0.25
"""Seconds past its own timeout after which a Z3 check is interrupted (Z3 does not always stop)."""

MAXSAT_LEAST = 1.0
"""Seconds the MaxSAT engine must have left to be started at all (measured: a child with half a second to go never
answered on the ladder, and cost its start-up and grace period past the limit)."""

RACE_AFTER = 1.0
"""Seconds of probing after which Z3's MaxSAT engine joins, in a child process on the other core, and races the
probes to the optimum (when at least :data:`MAXSAT_LEAST` seconds are left); the probes never stop for it.
Measured on the ladder (10 s a rung): before, the probes stopped at a quarter of the time and MaxRes started over
alone, and did not answer on r8 c2 and r8 c3, which the probes prove in 4-8 s; now the engine starts on 12 rungs
and proves none first. It is there for sums of large penalties: with penalties of 1000 a refusal just below the
optimum ran past 17 s where MaxRes proves the optimum in about 3 s. On the reference suite no minimisation takes a
second, so the child is never started there."""


def _next_probe(floor: int, value: int, step: int) -> int:
    """The bound of the next "anything cheaper?" probe, between ``floor`` (proved) and ``value - 1``:
    ``value - step`` while no probe was refused (``step`` doubles after each success: a good hint is
    proved in one step, a poor one is left in a few), the middle afterwards (``step`` 0)."""
    if step:
        return max(floor, value - step)
    return (floor + value - 1) // 2


def _check(solver, seconds: float, *assumptions) -> object:
    """``solver.check()`` under its own ``timeout`` of ``seconds``, with a watchdog that interrupts
    Z3's context if the check runs :data:`WATCHDOG_GRACE` seconds past it (it then answers unknown)."""
    solver.set("timeout", max(1, int(seconds * 1000)))
    timer = threading.Timer(seconds + WATCHDOG_GRACE, solver.ctx.interrupt)
    timer.daemon = True
    timer.start()
    try:
        return solver.check(*assumptions)
    finally:
        timer.cancel()


CORES = ("smt", "sat")
"""Z3's solvers a run can use: ``smt``, its CDCL(T) core with relevancy propagation off (``SimpleSolver``), or
``sat``, its SAT core with native cardinality and pseudo-Boolean constraints (``SolverFor("QF_FD")``)."""


def new_solver(core: str, seed: int) -> z3.Solver:
    """An incremental Z3 solver of the given core (:data:`CORES`), seeded."""
    if core == "smt":
        solver = z3.SimpleSolver()
        solver.set("relevancy", 0)  # every atom is a Boolean of the model: nothing to gain from relevancy
    elif core == "sat":
        solver = z3.SolverFor("QF_FD")
    else:
        raise ValueError(f"core must be one of {CORES}, not {core!r}")
    solver.set("random_seed", seed)
    return solver


def _one_assertion(decls: list[str], body: list[str]) -> str:
    """The declarations, then the body's assertions as one ``(assert (and ...))`` (comments dropped): Z3's SMT
    core takes one conjunction in far faster than as many assertions (measured on the reference suite's models:
    115 against 195 ms to parse and assert, and a faster first check, 224 against 299 ms)."""
    parts = [line[8:-1] for line in body if line.startswith("(assert ")]
    if not parts:
        return "\n".join(decls)
    return "\n".join(decls) + "\n(assert (and " + " ".join(parts) + "))"


class _Rival:
    """Z3's MaxSAT engine (MaxRes: core-guided, strong at proving lower bounds on heavily weighted sums) over the
    whole objective in a forked child (:class:`.z3_child.Child`: ``Optimize.check`` can ignore its timeout and
    interrupts), racing the probes: once it has a proof, the probe under way is interrupted."""

    def __init__(self, child: Child, ctx: z3.Context) -> None:
        self.child = child
        self.ctx = ctx
        self.answer: tuple[str, bytes | None] | None = None
        self._lock = threading.Lock()
        self._checking = False
        self._done = threading.Event()
        self._watcher = threading.Thread(target=self._watch, daemon=True)
        self._watcher.start()

    def _watch(self) -> None:
        answer = self.child.wait()
        with self._lock:
            self.answer = answer
        if answer[0] not in ("sat", "unsat"):
            return
        while not self._done.is_set():  # a proof: interrupt the probe under way, and any that starts before stop()
            with self._lock:
                if self._checking:
                    self.ctx.interrupt()
            self._done.wait(0.02)

    @contextlib.contextmanager
    def checking(self):
        """Marks a probe's check as under way (the one a proof interrupts)."""
        with self._lock:
            self._checking = True
        try:
            yield
        finally:
            with self._lock:
                self._checking = False

    def proof(self) -> tuple[str, bytes | None] | None:
        """The child's answer once it proved one: ``("sat", values)`` (optimal) or ``("unsat", None)``."""
        with self._lock:
            answer = self.answer
        return answer if answer is not None and answer[0] in ("sat", "unsat") else None

    def stop(self) -> tuple[str, bytes | None] | None:
        """End the race (the child killed if it still runs); its answer, if it gave one."""
        self._done.set()
        self.child.kill()
        self._watcher.join()
        return self.answer


class Z3Run:
    """One Z3 model of one problem at one bound, kept as SMT-LIB text that each solve parses (a
    :class:`~tabula.synthesis.bounded.driver.SolverRun`)."""

    lex_by_search = True  # "anything smaller?" is one more check on the same incremental solver
    caps_cost = False  # measured: a cost cap slows the MaxSAT engine down many times over; a probe is a cap anyway

    def __init__(self, problem: TraceProblem, analysis: Analysis, N: int, relaxed: bool, *,
                 seed: int, deadline: float | None = None, core: str = "smt") -> None:
        self.core = core
        self.sink = SmtLibSink(dialect="z3", named=False)
        self.formula = Formula(self.sink, problem)
        self.formula.pool.deadline = deadline
        self.encoding = Encoding(problem, analysis, N, self.formula, relaxed=relaxed)
        self.seed = seed
        self.value = None
        self.solver: z3.Solver | None = None
        self.sent = (0, 0)  # declarations and assertions the incremental solver has
        self.hints: list[int] = []
        self.hinted: Solution | None = None
        """The admissible trace the hints describe, if the driver gave it: the first model of :meth:`minimize`."""
        self.objective_bound: int | None = None
        self.probes = 0
        self._rival: _Rival | None = None
        self._bool_sort: z3.BoolSortRef | None = None
        self._bools: dict[int, z3.BoolRef] = {}
        """``_bools[var]``: the Z3 constant of variable ``var``, made once (making one per lookup cost more
        than the lookup itself)."""

    def minimize(self, objective: Objective, seconds: float) -> tuple[Status, Solution | None]:
        """Minimise the objective level by level on the incremental solver: a first model (the hint, when
        it is one), then for each level "anything cheaper?" probes, each a bound on the level under a
        fresh assumption (:meth:`_level`); a level's optimum is held, by assumption, while the next ones
        are minimised. From :data:`RACE_AFTER` seconds on, Z3's MaxSAT engine races the probes (:class:`_Rival`)."""
        deadline = time.perf_counter() + seconds
        self.objective_bound = None
        known = self.hinted
        if known is not None:
            best = known
        else:
            status, best = self._hinted(seconds)
            if status is not Status.feasible:
                return status, None
        race = time.perf_counter() + RACE_AFTER
        if deadline - race < MAXSAT_LEAST:
            race = None  # too little time for the MaxSAT engine: the probes alone
        held: list = []  # assumptions holding the levels minimised so far at their optimum
        floored = True  # every level so far ended at its floor: the next floor holds
        try:
            for n, (terms, floor) in enumerate(zip(objective.levels, objective.floors)):
                offset, norm = normalize(terms)
                start = self._known_value(terms, best) if best is known else None
                proved, value, best = self._level(norm, offset, floor if floored else None, best, held,
                                                  objective, race, deadline, start)
                floored = floored and floor is not None and value == floor
                if n == 0:
                    self.objective_bound = proved
                if proved < value:  # out of time, or the MaxSAT engine proved the optimum first
                    return self._rival_answer(best)
                held.append(self._bound(norm, value - offset))
            return Status.optimal, best
        finally:
            if self._rival is not None:
                self._rival.stop()
                self._rival = None

    def _known_value(self, terms, best: Solution) -> int | None:
        """A level's value for the driver's admissible trace: its real cost or length (None for other levels)."""
        enc = self.encoding
        if tuple(terms) == tuple(enc.cost_terms):
            return best.cost
        if tuple(terms) == tuple(enc.length_terms):
            return best.length
        return None

    def _start_rival(self, objective: Objective, best: Solution, deadline: float) -> None:
        """Start the MaxSAT engine over the weighted sum of the levels with the rest of the time, from the best
        trace so far (its initial values)."""
        names = self.sink.symbols
        hints = [(names[abs(lit)], lit > 0) for lit in dict.fromkeys(best.literals(self.encoding)) if abs(lit) > 1]
        child = Child(self.sink.text() + self._soft(objective.weighted()), names,
                      max(0.05, deadline - time.perf_counter()), seed=self.seed, hints=hints)
        self._rival = _Rival(child, self._synced().ctx)

    def _rival_answer(self, best: Solution) -> tuple[Status, Solution | None]:
        """The probes stopped short of the optimum: the MaxSAT engine's answer if it has one, else the best trace
        (feasible)."""
        if self._rival is None:
            return Status.feasible, best
        answer, values = self._rival.stop() or ("unknown", None)
        self._rival = None
        if values is None:
            return (Status.infeasible, None) if answer == "unsat" else (Status.feasible, best)
        self.value = lambda var: bool(values[var])
        found = decode(self.encoding, self.value)
        if answer == "sat":
            return Status.optimal, found
        return Status.feasible, found if (found.cost, found.length) < (best.cost, best.length) else best

    def _soft(self, terms) -> str:
        """``minimize sum(c * x)`` as weighted soft clauses (the constant part dropped)."""
        _, norm = normalize(terms)
        names = self.sink.names
        return "\n".join(f"(assert-soft (not {names[x]}) :weight {c})" if c > 0 else
                         f"(assert-soft {names[x]} :weight {-c})" for c, x in norm)

    def _level(self, norm, offset: int, floor: int | None, best: Solution, held: list, objective: Objective,
               race: float | None, deadline: float, start: int | None = None) -> tuple[int, int, Solution]:
        """Minimise ``offset + sum(c * x)`` from the current model: probe the proven ``floor`` first (a
        tight floor is met in one step), then below the best value by 1, 2, 4, ... and, once a probe other than
        the floor's is refused, bisect (:func:`_next_probe`). At ``race`` the MaxSAT engine starts (a probe under
        way is cut there and asked again); probes go on until ``deadline`` or the engine's proof. Returns the
        proved lower bound (equal to the value when optimal), the best value and its trace."""
        value = start if start is not None else offset + sum(c for c, x in norm if self.value(x))
        lowest = offset + sum(c for c, _ in norm if c < 0)  # no sum is below this
        proved = lowest if floor is None else max(lowest, floor)
        at_floor = floor is not None  # the first probe: the floor itself
        step = 1
        while proved < value:
            waiting = race is not None and self._rival is None
            if waiting and time.perf_counter() >= race:
                self._start_rival(objective, best, deadline)
                waiting = False
            if self._rival is not None and self._rival.proof() is not None:
                break
            probe = proved if at_floor else _next_probe(proved, value, step)
            answer = self._probe(norm, probe - offset, held, race if waiting else deadline)
            if answer is None:
                if waiting and time.perf_counter() < deadline:
                    continue  # cut at the race's start: the same probe again, with the MaxSAT engine running
                break
            if answer:
                value = offset + sum(c for c, x in norm if self.value(x))
                best = decode(self.encoding, self.value)
                step *= 2
            elif not at_floor:
                proved = probe + 1
                step = 0  # from here on: bisect between what is proved and the best value
            else:  # a refused floor: step down from the best value (bisecting from a loose floor took a dozen
                proved = probe + 1  # refusals where one just below the best value settles it)
            at_floor = False
        return proved, value, best

    def _hinted(self, seconds: float) -> tuple[Status, Solution | None]:
        """A first model: the hint itself when it is one (checked under the hint's literals as
        assumptions, which is propagation only), else any model."""
        if self.hints:
            solver = self._synced()
            assumed = [self._bool(lit) if lit > 0 else z3.Not(self._bool(-lit)) for lit in self.hints]
            if _check(solver, seconds, *assumed) == z3.sat:
                self._read(solver.model())
                return Status.feasible, decode(self.encoding, self.value)
        return self.satisfy(seconds)

    def _bound(self, norm, bound: int):
        """A fresh assumption that implies ``sum(c * x) <= bound``."""
        solver = self._synced()
        self.probes += 1
        guard = f"probe{self.probes}"
        coefs = " ".join(str(c) for c, _ in norm)
        xs = " ".join(self.sink.names[x] for _, x in norm)
        solver.from_string(f"(declare-const {guard} Bool)\n(assert (=> {guard} ((_ pble {bound} {coefs}) {xs})))")
        return z3.Bool(guard)

    def _probe(self, norm, bound: int, held: list, deadline: float) -> bool | None:
        """Is there a model with ``sum(c * x) <= bound`` (and the ``held`` assumptions)? True (its values in
        :attr:`value`), False, or None when the time ran out (or the MaxSAT engine's proof interrupted it)."""
        guard = self._bound(norm, bound)
        seconds = deadline - time.perf_counter()
        if seconds <= 0:
            return None
        with self._rival.checking() if self._rival is not None else contextlib.nullcontext():
            answer = _check(self._synced(), seconds, guard, *held)
        if answer == z3.sat:
            self._read(self.solver.model())
            return True
        return False if answer == z3.unsat else None

    def satisfy(self, seconds: float) -> tuple[Status, Solution | None]:
        """Check the constraints so far with one incremental solver (only new text is parsed)."""
        solver = self._synced()
        answer = _check(solver, seconds)
        if answer == z3.sat:
            self._read(solver.model())
            return Status.feasible, decode(self.encoding, self.value)
        self.value = None
        return (Status.infeasible if answer == z3.unsat else Status.timeout), None

    def _synced(self):
        """The incremental solver, holding every constraint of the encoding so far (only new text is parsed)."""
        if self.solver is None:
            self.solver = new_solver(self.core, self.seed)
        decls, body = self.sink.decls, self.sink.body
        d0, b0 = self.sent
        if (d0, b0) != (len(decls), len(body)):
            self.solver.from_string(_one_assertion(decls[d0:], body[b0:]))
            self.sent = (len(decls), len(body))
        return self.solver

    def hint(self, lits, solution: Solution | None = None) -> None:
        """A first model to check (:meth:`_hinted`, under these literals as assumptions), or, given the admissible
        trace they describe, that trace itself with its real cost and length, unchecked: a probe below its values
        that Z3 refuses proves it optimal as well (measured on the reference suite: a first check of the hint cost
        4-7 ms per recording, of which the probe that follows it paid most anyway). Not an initial value of
        later checks: measured on six ladder rungs, starting the tie-breaking checks from the best trace's values
        (``set_initial_value``) took 4.7 s where starting without them took 3.8 s, and on the reference suite
        it cost more than the checks it was to speed up."""
        self.hints = [lit for lit in dict.fromkeys(lits) if abs(lit) > 1]
        self.hinted = solution

    def _bool(self, var: int) -> z3.BoolRef:
        """The Z3 constant of variable ``var`` (by its symbol), made on first use through Z3's C API (``z3.Bool``
        makes a sort object per call: a third of the decoding time)."""
        found = self._bools.get(var)
        if found is None:
            ctx = z3.main_ctx()  # where z3.Bool makes them, and every solver here lives
            if self._bool_sort is None:
                self._bool_sort = z3.BoolSort(ctx)
            ref = ctx.ref()
            symbol = z3core.Z3_mk_string_symbol(ref, self.sink.symbols[var])
            found = self._bools[var] = z3.BoolRef(z3core.Z3_mk_const(ref, symbol, self._bool_sort.ast), ctx)
        return found

    def _read(self, model) -> None:
        """Values of the model, asked for one variable at a time and remembered: decoding reads a small part of
        the variables, and reading them all costs more than the check. Each lookup is one evaluation through
        Z3's C API (completing the model: an unassigned variable is false); the Python layer's ``eval`` and
        ``is_true`` wrap the answer in objects, which took seven times as long."""
        truth: dict[int, bool] = {}
        ctx, ref = model.ctx.ref(), model.model

        def value(var: int) -> bool:
            found = truth.get(var)
            if found is None:
                out = (z3.Ast * 1)()
                if not z3core.Z3_model_eval(ctx, ref, self._bool(var).as_ast(), True, out):
                    raise z3.Z3Exception("failed to evaluate a variable in the model")  # pragma: no cover
                found = truth[var] = z3core.Z3_get_bool_value(ctx, out[0]) == z3.Z3_L_TRUE
            return found

        self.value = value


class Z3Backend(BoundedBackend):
    """Bounded-length Z3 backend (see :mod:`tabula.synthesis.bounded.driver` for the bound)."""

    name = "z3"

    def __init__(self, *, time_limit: float = 60.0, seed: int = 0, exact_bound: bool = True,
                 core: str = "smt") -> None:
        super().__init__(time_limit=time_limit, exact_bound=exact_bound)
        if core not in CORES:
            raise InputError("core", core, f"Z3's core must be one of {', '.join(CORES)}")
        self.seed = seed
        self.core = core

    def new_run(self, problem: TraceProblem, analysis: Analysis, N: int, relaxed: bool,
                deadline: float | None = None) -> Z3Run:
        return Z3Run(problem, analysis, N, relaxed, seed=self.seed, deadline=deadline, core=self.core)
