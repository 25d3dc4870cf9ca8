"""The bounded-length encoding of a trace problem, shared by the CP-SAT and Z3 backends.

One mathematics, written once into a small pseudo-Boolean language (:class:`Formula`: clauses,
exactly-one, at-most-one, linear constraints over literals) and emitted to three sinks: CP-SAT
(:mod:`.cpsat`), Z3 (:mod:`.z3`) and SMT-LIB 2 text (:mod:`.smtlib`, :mod:`.export`).
``encodings/README.md`` states it in full; in short:

*Variables* live in a typed pool (:class:`Pool`): a :class:`Key` (kind and indices, e.g.
``act[step, candidate]``) maps to a solver variable and back; :func:`decode` reads a model by key.
A trace is ``N`` **first-visit positions** (one-hot ``act[i, g]``, ``g`` a candidate or ``END``)
followed by a **closure**: ``path`` (the trace ends there), ``lasso`` (a move back to the visit
whose move stands at ``close[c]``, then the forced replay of positions ``c..n0-1``) or ``rejoin``
(a move into a state of an earlier recording). The replay is not unrolled into action variables:
replay round ``r`` re-reads the first-visit positions, so only its progress counters are new.

*Constraints.* Robot state follows the postconditions and meets the preconditions (rule 4); first
visits go to distinct places; waypoints and hints are matched greedily in order by ladder counters
(rules 1, 2); detached entities are covered (rule 3); no move starts once rules 1-3 hold, so the
trace ends at the first visit after which they hold; the replay re-checks preconditions from the
state the first visits leave and must finish within ``max(m, k)`` rounds (rule 6); creations are
counted once per (object, place) (rule 5); moves go to rule 7's targets by construction.

*Objective.* ``cost * M + length`` (``M`` above every representable length). Then, with cost and
length fixed, the lexicographically smallest whole trace in candidate order (DESIGN.md's
tie-breaking, A*'s answer): by lexicographic weights (CP-SAT) or by asking for a smaller trace
until there is none (Z3's incremental solver).

*The bound* (:class:`Analysis`, :class:`Driver`). ``structural_bound``: by a cut lemma every
minimum-cost, fewest-action trace has at most that many first-visit positions, and any admissible
trace can be cut down to one within it (so infeasibility there is infeasibility). ``cost_bound(C)``:
a trace with ``n0`` first-visit positions costs at least ``lower_bound(n0)``, so none with more
than ``cost_bound(C)`` costs ``C`` or less. The driver solves at ``N``, and stops once
``min(structural_bound, cost_bound(C)) <= N`` for the optimum ``C`` at ``N``: then no longer
trace is cheaper, or as cheap and shorter, and only then is the status ``optimal``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable, Iterable, Protocol, Sequence

from tabula.errors import SynthesisError
from tabula.model.trace import Trace
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.result import Stats, Status, SynthesisResult

__all__ = [
    "END", "TRUE", "FALSE", "Key", "Pool", "Sink", "Formula", "Analysis", "Encoding", "Solution",
    "Session", "Driver", "BoundedBackend", "analyse", "decode",
]

END = -1
"""The candidate index of the padding symbol after the first visits."""

TRUE = 1
FALSE = -1
"""Literals are non-zero integers (DIMACS style): ``v`` or ``-v``; variable 1 is the constant true."""


# ---------------------------------------------------------------- keys


@dataclass(frozen=True, slots=True)
class Key:
    """A typed key of one solver variable: its kind and its indices (step, candidate, ...).

    Keys are the only way to find a variable; names given to solvers are derived from keys for
    readability and are never parsed back.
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


def K(kind: str, *args) -> Key:
    return Key(kind, tuple(args))


# ---------------------------------------------------------------- pool and sinks


class Sink(Protocol):
    """Where a :class:`Formula` writes its pseudo-Boolean model (CP-SAT, Z3, SMT-LIB text)."""

    def new_var(self, var: int, name: str) -> None: ...

    def clause(self, lits: Sequence[int]) -> None: ...

    def exactly_one(self, lits: Sequence[int]) -> None: ...

    def at_most_one(self, lits: Sequence[int]) -> None: ...

    def linear(self, terms: Sequence[tuple[int, int]], lo: int | None, hi: int | None) -> None:
        """``lo <= sum(c * x) <= hi`` over positive variables ``x`` (either bound may be None)."""

    def shape(self, rows: Sequence[tuple[int, int, int]]) -> None:
        """Positions ``(move, action, end)``, each exactly one: a move or END first, END absorbing."""

    def comment(self, text: str) -> None: ...


class BaseSink:
    """Defaults for the optional sink primitives."""

    def shape(self, rows: Sequence[tuple[int, int, int]]) -> None:
        self.clause([rows[0][0], rows[0][2]])
        for (_, _, end), (_, _, nxt) in zip(rows, rows[1:]):
            self.clause([-end, nxt])

    def comment(self, text: str) -> None:  # pragma: no cover - trivial
        pass


class Pool:
    """Typed variable pool: :class:`Key` -> positive integer variable, and back."""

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
        found = self._ids.get(key)
        if found is None:
            found = len(self._keys)
            self._ids[key] = found
            self._keys.append(key)
            self.sink.new_var(found, key.name(self.problem))
        return found

    def get(self, key: Key) -> int | None:
        return self._ids.get(key)

    def key(self, var: int) -> Key:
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

    # ---- constraints
    def clause(self, lits: Iterable[int]) -> None:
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

    # ---- definitions (z <-> AND / OR), folded
    def AND(self, key: Key, lits: Iterable[int]) -> int:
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


# ---------------------------------------------------------------- static analysis


@dataclass
class Analysis:
    """What the encoding needs that does not depend on the bound, and the bounds themselves."""

    problem: TraceProblem
    reachable: tuple[int, ...]
    moves: dict[str, int]  # target -> candidate index (reachable moves only)
    nonmoves: tuple[int, ...]
    written: tuple[int, ...]  # state variables some reachable candidate writes
    domains: dict[int, tuple]  # variable -> values it can hold (None: undefined)
    waypoint_matches: tuple[frozenset[int], ...]
    hint_matches: tuple[frozenset[int], ...]
    detached_matches: tuple[frozenset[int], ...]
    rejoin_targets: tuple[str, ...]
    objects: tuple[str, ...]  # physical arguments of reachable non-moves (rule 5)
    rounds: int
    structural_bound: int
    signature_path: int
    min_actions: int = 0
    min_creation_cost: int = 0
    forced_objects: tuple[str, ...] = ()
    reason: str | None = None

    # ---- bounds
    def lower_bound(self, n: int) -> int | None:
        """The least cost of any trace with ``n`` first-visit positions (None: there is none).

        ``V >= 1`` moves and ``A = n - V >= min_actions`` actions, at most ``A`` of the visits
        non-empty, plus the creations every admissible trace makes (:func:`_creation_lower_bound`).
        """
        na, ew = self.problem.penalties.new_action, self.problem.penalties.empty_waypoint
        costs = [(n - v) * na + max(0, 2 * v - n) * ew for v in range(1, n - self.min_actions + 1)]
        return min(costs) + self.min_creation_cost if costs else None

    def cost_bound(self, cost: int) -> int:
        """The largest ``n <= structural_bound`` whose lower bound does not exceed ``cost``: no
        trace with more first-visit positions costs ``cost`` or less."""
        best = 1
        for n in range(1, self.structural_bound + 1):
            lb = self.lower_bound(n)
            if lb is not None and lb <= cost:
                best = n
        return best

    def initial_bound(self) -> int:
        """A first bound: two positions per distinct waypoint (a move and an action), one per hint and
        detached entity. Only a starting point: :class:`Driver` grows it until the proof closes."""
        p = self.problem
        guess = 2 * max(1, len(set(p.waypoints))) + len(p.hints) + len(p.detached)
        return max(1, min(self.structural_bound, guess))


def analyse(problem: TraceProblem) -> Analysis:
    """Reachability (delete relaxation), value domains, prechecks and the structural bound."""
    p = problem
    init = p.initial_state
    reach = set(p.relaxed_applicable)  # the delete relaxation, shared with A*
    reachable = tuple(sorted(reach))
    cands = p.candidates
    moves = {cands[i].action.args[0]: i for i in reachable if cands[i].is_move}
    nonmoves = tuple(i for i in reachable if not cands[i].is_move)
    written = tuple(sorted({v for i in reachable for v, _ in cands[i].post}))
    domains: dict[int, tuple] = {}
    for v in range(len(init)):
        values = [init[v]]
        for i in reachable:
            for w, val in cands[i].post:
                if w == v and val not in values:
                    values.append(val)
        domains[v] = tuple(values)
    wm = tuple(frozenset(m & reach) for m in p.waypoint_matches)
    hm = tuple(frozenset(m & reach) for m in p.hint_matches)
    dm = tuple(frozenset(m & reach) for m in p.detached_matches)
    objects = tuple(dict.fromkeys(a for i in nonmoves for a in cands[i].physical_args))
    rejoin = tuple(t for t in p.rejoin if t in moves)
    k, j = len(p.hints), len(p.detached)
    rounds = max(len(p.waypoints), k)
    lam = _signature_path(p, nonmoves, written)
    visits = len(moves)
    structural = max(1, 2 * visits + (k + j) + (k + j + visits) * lam)
    analysis = Analysis(
        problem=p, reachable=reachable, moves=moves, nonmoves=nonmoves, written=written, domains=domains,
        waypoint_matches=wm, hint_matches=hm, detached_matches=dm, rejoin_targets=rejoin, objects=objects,
        rounds=rounds, structural_bound=structural, signature_path=lam,
    )
    analysis.reason = _precheck(p, analysis)
    if analysis.reason is None:
        analysis.min_actions = _action_lower_bound(p, analysis)
        analysis.min_creation_cost, analysis.forced_objects = _creation_lower_bound(p, analysis)
    return analysis


def _action_lower_bound(p: TraceProblem, a: Analysis) -> int:
    """Hints no move can match, with pairwise disjoint candidates: each needs its own action (one
    first-visit action may match several hints, in the first visits and in the replay, only if
    they share its candidate)."""
    chosen: list[frozenset[int]] = []
    for matches in a.hint_matches:
        if any(p.candidates[g].is_move for g in matches):
            continue
        if all(matches.isdisjoint(c) for c in chosen):
            chosen.append(matches)
    return len(chosen)


def _creation_lower_bound(p: TraceProblem, a: Analysis) -> tuple[int, tuple[str, ...]]:
    """Creation cost every admissible trace pays.

    An object the world does not hold, that is no waypoint and not the start, and that the robot
    can only come to carry by an action taking it as a physical argument, is created the first
    time it is used physically: used where it is not the visit's location, or at a visit of it
    (the move there creates it), or carried (picked up earlier, which is such a use). So every
    object that all candidates of some hint use is created (``forced``); on top of these, a hint
    whose candidates all use some further such object adds at least the cheapest of them (only one
    hint's share is counted, since several hints may share it).
    """
    cands = p.candidates
    carry = p.carry_index

    def unavoidable(o: str) -> bool:
        if o in p.world or o in p.waypoints or o == p.start or p.initial_state[carry] == o:
            return False
        return all(o in cands[g].physical_args for g in a.reachable if (carry, o) in cands[g].post)

    missing = {g: frozenset(o for o in cands[g].physical_args if unavoidable(o)) for g in a.reachable}
    forced: set[str] = set()
    for matches in a.hint_matches:
        if matches and not any(cands[g].is_move for g in matches):
            forced |= frozenset.intersection(*(missing[g] for g in matches))
    total = sum(p.creation_cost(o) for o in forced)
    extra = 0
    for matches in a.hint_matches:
        if matches and not any(cands[g].is_move for g in matches):
            extra = max(extra, min(min((p.creation_cost(o) for o in missing[g] - forced), default=0) for g in matches))
    return total + extra, tuple(sorted(forced))


def _precheck(p: TraceProblem, a: Analysis) -> str | None:
    """Requirements no reachable candidate can meet (sound: the relaxation over-approximates), and
    problems with no requirement at all (as A*: no visit is "the first after which rules 1-3 hold",
    the start not being a visit; a session rejects such recordings as bad input before that)."""
    if not (p.waypoints or p.hints or p.detached):
        return "nothing to do: there is no waypoint, core command or detached entity to meet"
    for j, (hint, full, matches) in enumerate(zip(p.hints, p.hint_matches, a.hint_matches)):
        alts = " or ".join(alt.describe() for alt in hint.alternatives)
        if not full:
            return f"core command {j + 1} ({alts}) matches no action the robot can take in this world"
        if not matches:
            return f"core command {j + 1} ({alts}) can never be performed: its preconditions cannot be met"
    for e, full, matches in zip(p.detached, p.detached_matches, a.detached_matches):
        if not full:
            return f"the entity {e!r} named in the utterance is not an argument of any action the robot can take"
        if not matches:
            return f"the entity {e!r} named in the utterance is only an argument of actions that can never be performed"
    for j, (w, matches) in enumerate(zip(p.waypoints, a.waypoint_matches)):
        if not matches:
            return f"waypoint {j + 1} ({w!r}) cannot be reached: no move to it or into it is possible"
    if not a.moves:
        return "there is nowhere to move: the sketch has no waypoint and the utterance names no place"
    return None


def _signature_path(p: TraceProblem, nonmoves: tuple[int, ...], written: tuple[int, ...]) -> int:
    """The longest simple path in the graph of visit signatures (see ``encodings/README.md``).

    A signature is the state of the variables non-moves write, together with the set of those
    variables written so far in the lasso's cycle (the replayed state agrees with the first one on
    exactly those). Non-moves that change a signature are its edges; preconditions on other variables
    are assumed to hold (an over-approximation, so the path is an upper bound).
    """
    cands = p.candidates
    nm_written = tuple(sorted({v for i in nonmoves for v, _ in cands[i].post}))
    if not nm_written:
        return 0
    init = p.initial_state
    position = {v: n for n, v in enumerate(nm_written)}
    edges = [cands[i] for i in nonmoves if cands[i].post]
    domains = [[init[v]] + [val for g in edges for w, val in g.post if w == v] for v in nm_written]
    domains = [list(dict.fromkeys(d)) for d in domains]

    def successors(node):
        values, done = node
        for g in edges:
            ok = True
            for v, val in g.pre:
                if v in position:
                    have = values[position[v]]
                    if have is not None and have != val:
                        ok = False
                        break
            if not ok:
                continue
            new = list(values)
            mask = done
            for v, val in g.post:
                new[position[v]] = val
                mask |= 1 << position[v]
            nxt = (tuple(new), mask)
            if nxt != node:
                yield nxt

    from itertools import product

    nodes = [(vals, mask) for vals in product(*domains) for mask in range(1 << len(nm_written))]
    budget = [200_000]
    best = 0

    def dfs(node, depth, on_path):
        nonlocal best
        best = max(best, depth)
        budget[0] -= 1
        if budget[0] < 0:
            raise _Budget
        for nxt in successors(node):
            if nxt not in on_path:
                on_path.add(nxt)
                dfs(nxt, depth + 1, on_path)
                on_path.discard(nxt)

    try:
        for node in nodes:
            dfs(node, 0, {node})
    except _Budget:
        return len(nodes) - 1
    return best


class _Budget(Exception):
    pass


# ---------------------------------------------------------------- the encoding


class Encoding:
    """The model of one problem at first-visit bound ``N``, written into a :class:`Formula`.

    Literals are *exact* (defined by an equivalence) where the model uses them both ways, and
    *one-sided* where one direction is enough (Plaisted-Greenbaum polarity): an **upper** literal
    only implies its definition (state, visit location, replay progress: they may be false when
    their condition holds, never true when it does not); a **lower** literal is only implied by it
    (cost and length literals: true whenever their condition holds, possibly more). Every model of
    the encoding is then a real trace whose encoded cost and length are at least its real ones,
    and the real trace with its exact values is a model, so the optima coincide (the encoded values
    are exact at an optimum, and in the tie-breaking phase where cost and length are fixed at it).

    ``relaxed`` drops the requirement that rules 1-3 hold (used to explain infeasibility: the
    objective then maximises the requirements met).
    """

    def __init__(self, problem: TraceProblem, analysis: Analysis, N: int, formula: Formula, *,
                 relaxed: bool = False) -> None:
        self.p = problem
        self.a = analysis
        self.N = N
        self.f = formula
        self.relaxed = relaxed
        self.m = len(problem.waypoints)
        self.k = len(problem.hints)
        self.J = len(problem.detached)
        self.cost_terms: list[tuple[int, int]] = []
        self.length_terms: list[tuple[int, int]] = []
        self._build()

    # ---- helpers
    def act(self, i: int, g: int) -> int:
        return self.f.var(K("act", i, g))

    def upper(self, key: Key, singles: Sequence[int], conj: Sequence[int] | None = None) -> int:
        """A literal ``z`` with ``z -> OR(singles) or AND(conj)`` (an upper literal); ``conj=None``
        means no conjunction."""
        f = self.f
        singles = [x for x in singles if x != FALSE]
        if TRUE in singles:
            return TRUE
        if conj is not None:
            conj = [x for x in conj if x != TRUE]
            if FALSE in conj:
                conj = None
            elif not conj:
                return TRUE
        if not singles and conj is None:
            return FALSE
        if conj is None and len(singles) == 1:
            return singles[0]
        if not singles and len(conj) == 1:
            return conj[0]
        z = f.var(key)
        if conj is None:
            f.clause([-z] + singles)
        else:
            for c in conj:
                f.clause([-z] + singles + [c])
        return z

    def lower(self, key: Key, conditions: Sequence[Sequence[int]]) -> int:
        """A literal ``z`` with ``AND(c) -> z`` for each condition ``c`` (a lower literal)."""
        f = self.f
        live = [c for c in conditions if FALSE not in c]
        if not live:
            return FALSE
        if any(all(x == TRUE for x in c) for c in live):
            return TRUE
        z = f.var(key)
        for c in live:
            f.clause([-x for x in c] + [z])
        return z

    # ---- the model
    def _build(self) -> None:
        f, p, a, N = self.f, self.p, self.a, self.N
        cands = p.candidates
        C = list(a.reachable)
        self.C = C
        moves = [a.moves[t] for t in a.moves]
        targets = list(a.moves)
        self.targets = targets
        nonmoves = list(a.nonmoves)

        f.sink.comment("actions: exactly one candidate or END per first-visit position")
        self.E = [self.act(i, END) for i in range(N)]
        self.Mv, self.NM = [], []
        for i in range(N):
            row = [self.act(i, g) for g in C]
            f.exactly_one(row + [self.E[i]])
            mv = f.var(K("move", i))
            nm = f.var(K("action", i))
            f.linear([(1, mv)] + [(-1, self.act(i, g)) for g in moves], 0, 0)
            f.linear([(1, nm)] + [(-1, self.act(i, g)) for g in nonmoves], 0, 0)
            self.Mv.append(mv)
            self.NM.append(nm)
        f.sink.comment("shape: a move first (or no first visit at all, for a rejoin); END is absorbing")
        f.sink.shape(list(zip(self.Mv, self.NM, self.E)))
        f.sink.comment("first visits go to distinct places")
        for t in targets:
            f.at_most_one([self.act(i, a.moves[t]) for i in range(N)])

        loc = p.location_index
        self.loc_reads = {val for g in C for v, val in cands[g].pre if v == loc}
        objects = set(a.objects)
        places = [t for t in targets if t in objects or t in self.loc_reads or t == p.start]
        f.sink.comment("visit location At(i, x) (upper): the target of the last move at or before i")
        self.At: list[dict[str, int]] = []
        for i in range(N):
            row = {}
            for t in places:
                mv = self.act(i, a.moves[t])
                row[t] = mv if i == 0 else self.upper(K("at", i, t), [mv], [self.At[i - 1][t], -self.Mv[i]])
            self.At.append(row)

        self._state()
        self._progress()
        self._cost()
        self._closure()
        self._redundant()

    def _state(self) -> None:
        """State of the variables that are written and read (by a precondition, or the carried item
        by locality), as upper literals. The robot's location, written by moves only, is the visit
        location itself: ``State(i, loc, x) = At(i - 1, x)``."""
        f, p, a, N = self.f, self.p, self.a, self.N
        cands = p.candidates
        init = p.initial_state
        f.sink.comment("robot state (rule 4): State(i, v, value) before position i (upper)")
        read = {v for g in self.C for v, _ in cands[g].pre} | {p.carry_index}
        tracked = [v for v in a.written if v in read]
        self.St: list[dict[int, dict]] = [{v: {val: (TRUE if val == init[v] else FALSE) for val in a.domains[v]}
                                           for v in tracked}]
        self.Wt: list[dict[int, int]] = []
        writers_of = {v: [g for g in self.C if any(w == v for w, _ in cands[g].post)] for v in tracked}
        loc = p.location_index
        alias = loc in tracked and all(
            cands[g].is_move and (loc, cands[g].action.args[0]) in cands[g].post for g in writers_of[loc]
        )
        for i in range(N):
            nxt: dict[int, dict] = {}
            wt: dict[int, int] = {}
            for v in tracked:
                writers = writers_of[v]
                if v == loc and alias:
                    wt[v] = self.Mv[i]
                    nxt[v] = {val: self.At[i].get(val, FALSE) for val in a.domains[v] if val in self.loc_reads}
                    continue
                wt[v] = f.OR(K("writes", i, v), [self.act(i, g) for g in writers])
                row = {}
                for val in a.domains[v]:
                    setters = [self.act(i, g) for g in writers if (v, val) in cands[g].post]
                    row[val] = self.upper(K("state", i + 1, v, val), setters, [self.St[i][v][val], -wt[v]])
                nxt[v] = row
            self.St.append(nxt)
            self.Wt.append(wt)
        for i in range(N):
            for g in self.C:
                for v, val in cands[g].pre:
                    if v in self.St[i]:
                        f.clause([-self.act(i, g)] + self.holds(i, v, val))

    def holds(self, i: int, v: int, val) -> list[int]:
        """Literals of which one must hold for precondition ``v = val`` before position ``i``."""
        row = self.St[i][v]
        return [row[x] for x in (val, None) if x in row]

    def _ladder(self, name: str, matches: Sequence[frozenset[int]]) -> tuple[list[list[int]], list[list[int]]]:
        """Greedy in-order matching (exact): ``ge[i][j]`` = at least j matched before position i."""
        f, N = self.f, self.N
        n = len(matches)
        hit = [[f.OR(K(f"{name}-match", i, j), [self.act(i, g) for g in sorted(matches[j])]) for j in range(n)]
               for i in range(N)]
        ge = [[TRUE] + [FALSE] * n]
        for i in range(N):
            row = [TRUE]
            for j in range(1, n + 1):
                step = f.AND(K(f"{name}-step", i, j), [ge[i][j - 1], hit[i][j - 1]])
                row.append(f.OR(K(name, i + 1, j), [ge[i][j], step]))
            ge.append(row)
        return ge, hit

    def _progress(self) -> None:
        f, N = self.f, self.N
        f.sink.comment("waypoints (rule 1) and hints (rule 2), matched greedily in order")
        self.GW, self.hitW = self._ladder("W", self.a.waypoint_matches)
        self.GH, self.hitH = self._ladder("H", self.a.hint_matches)
        f.sink.comment("detached entities (rule 3)")
        self.Cov = [[FALSE] * self.J]
        for i in range(N):
            row = []
            for d in range(self.J):
                hit = f.OR(K("covers", i, d), [self.act(i, g) for g in sorted(self.a.detached_matches[d])])
                row.append(f.OR(K("covered", i + 1, d), [self.Cov[i][d], hit]))
            self.Cov.append(row)
        f.sink.comment("Met(i): rules 1-3 hold before position i; no move starts after that")
        self.Met = []
        for i in range(0, N + 1):
            self.Met.append(f.AND(K("met", i), [self.GW[i][self.m], self.GH[i][self.k]] + self.Cov[i]))
        for i in range(1, N):
            f.clause([-self.Mv[i], -self.Met[i]])

    def _cost(self) -> None:
        """Cost literals are lower literals: they occur nowhere but in the cost."""
        f, p, a, N = self.f, self.p, self.a, self.N
        cands = p.candidates
        pen = p.penalties
        f.sink.comment("cost: actions and empty visits of first visits")
        for i in range(N):
            self.cost_terms.append((pen.new_action, self.NM[i]))
            empty = self.Mv[i] if i == N - 1 else self.lower(K("empty", i), [[self.Mv[i], -self.NM[i + 1]]])
            self.cost_terms.append((pen.empty_waypoint, empty))
        f.sink.comment("creations (rule 5): an object used away from where it is, once per visit")
        carry = p.carry_index
        self.creations: dict[str, list[int]] = {}
        made: dict[str, list[int]] = {}
        for o in a.objects:
            users = [g for g in a.nonmoves if o in cands[g].physical_args]
            row = []
            prev = FALSE
            for i in range(N):
                if carry in self.St[i]:
                    carried = self.St[i][carry].get(o, FALSE)
                else:
                    carried = TRUE if p.initial_state[carry] == o else FALSE
                here = self.At[i].get(o, FALSE)
                remote = self.lower(K("remote", i, o), [[self.act(i, g), -carried, -here] for g in users])
                cont = self.upper(K("made-before", i, o), [], [prev, -self.Mv[i]])
                # the first move, to o, made (o, start) already: a later visit of the start shares it
                first = self.act(0, a.moves[o]) if o in a.moves and p.move_creates(o) else FALSE
                dup = self.upper(K("made-by-first-move", i, o), [], [self.At[i].get(p.start, FALSE), first])
                new = self.lower(K("creates", i, o), [[remote, -cont, -dup]])
                self.cost_terms.append((p.creation_cost(o), new))
                self.creations.setdefault(o, []).append(new)
                prev = self.upper(K("made", i, o), [remote, cont])
                row.append(prev)
            made[o] = row
        for t, g in a.moves.items():
            if not p.move_creates(t):
                continue
            for i in range(N):
                if t in made and i > 0:  # the previous visit may have created it there already
                    lit = self.lower(K("move-creates", i, t), [[self.act(i, g), -made[t][i - 1]]])
                else:
                    lit = self.act(i, g)
                self.cost_terms.append((p.creation_cost(t), lit))
                self.creations.setdefault(t, []).append(lit)

    def _redundant(self) -> None:
        """Implied constraints that strengthen propagation and the linear relaxation: every waypoint,
        hint and detached entity has a matching first-visit action or rejoin move (the replay only
        repeats first visits), and every object :func:`_creation_lower_bound` proves created is."""
        f, a, N = self.f, self.a, self.N
        f.sink.comment("implied: each requirement has a matching first-visit action or rejoin move")
        groups = list(dict.fromkeys(a.waypoint_matches)) + list(dict.fromkeys(a.hint_matches)) + list(a.detached_matches)
        for matches in groups:
            terms = [(1, self.act(i, g)) for i in range(N) for g in sorted(matches)]
            terms += [(1, rj) for t, rj in self.Rj.items() if a.moves[t] in matches]
            f.linear(terms, 1, None)
        for o in a.forced_objects:
            f.linear([(1, lit) for lit in self.creations.get(o, [])], 1, None)

    def _closure(self) -> None:
        f, p, a, N = self.f, self.p, self.a, self.N
        cands = p.candidates
        f.sink.comment("closure: PATH, LASSO (move back and replay) or REJOIN (into an earlier program)")
        self.PATH = f.var(K("path"))
        self.LASSO = f.var(K("lasso"))
        self.REJOIN = f.var(K("rejoin"))
        f.exactly_one([self.PATH, self.LASSO, self.REJOIN])
        end_met = self.Met[N]
        f.implies(self.E[0], self.REJOIN)  # a trace without first visits only rejoins
        if self.relaxed:
            f.clause([self.PATH])
        else:
            f.implies(self.PATH, end_met)
            f.implies(self.LASSO, -end_met)
            f.implies(self.REJOIN, -end_met)
        self.length_terms = [(1, -e) for e in self.E]

        # ---- lasso
        self.Cl = [f.var(K("close", i)) for i in range(N)]
        if a.rounds == 0 or self.relaxed:
            f.clause([-self.LASSO])
        for i in range(N):
            f.implies(self.Cl[i], self.Mv[i])
        f.linear([(1, c) for c in self.Cl] + [(-1, self.LASSO)], 0, 0)
        self.InC: list[int] = []
        seen = FALSE
        for i in range(N):
            seen = f.OR(K("cycle-started", i), [seen, self.Cl[i]])
            self.InC.append(f.AND(K("in-cycle", i), [seen, -self.E[i]]))
        for d in range(self.J):
            f.implies(self.LASSO, self.Cov[N][d])
        self.Inc: list[list[int]] = []
        if a.rounds and not self.relaxed:
            self._replay()

        # ---- rejoin
        self.Rj: dict[str, int] = {}
        for t in a.rejoin_targets:
            if self.relaxed:
                continue
            g = a.moves[t]
            rj = f.var(K("rejoin-to", t))
            self.Rj[t] = rj
            for i in range(N):
                f.clause([-rj, -self.act(i, g)])
            for v, val in cands[g].pre:
                if v in self.St[N]:
                    f.clause([-rj] + self.holds(N, v, val))
            for ge, matches, n in ((self.GW, a.waypoint_matches, self.m), (self.GH, a.hint_matches, self.k)):
                if n:
                    last = ge[N][n - 1] if g in matches[n - 1] else FALSE
                    f.clause([-rj, ge[N][n], last])
            for d in range(self.J):
                f.clause([-rj, self.Cov[N][d], TRUE if g in a.detached_matches[d] else FALSE])
        f.linear([(1, r) for r in self.Rj.values()] + [(-1, self.REJOIN)], 0, 0)
        self.length_terms.append((1, self.REJOIN))

    def _replay(self) -> None:
        """Rounds 1..R of the forced replay, each re-reading first-visit positions c..n0-1.

        Round progress is upper (a requirement counts as met only if it really is), the replayed
        positions are lower (every position before the real end is replayed), so the lasso must
        really finish and the encoded length is at least the real one."""
        f, p, a, N = self.f, self.p, self.a, self.N
        cands = p.candidates
        f.sink.comment("lasso replay (rule 6): progress of each round over the cycle positions")
        gw = self.GW[N]
        gh = self.GH[N]
        for r in range(1, a.rounds + 1):
            rw, rh = [gw], [gh]
            for i in range(N):
                rw.append(self._round_step("RW", r, i, rw[-1], self.hitW[i], self.m))
                rh.append(self._round_step("RH", r, i, rh[-1], self.hitH[i], self.k))
            gw, gh = rw[N], rh[N]
            row = []
            prev = FALSE
            for i in range(N):
                met = self.upper(K("replay-met", r, i), [], [rw[i][self.m], rh[i][self.k]])
                inc = self.lower(K("replayed", r, i), [[self.InC[i], -met], [self.InC[i], prev, -self.Mv[i]]])
                if inc not in (TRUE, FALSE):
                    f.implies(inc, self.InC[i])
                row.append(inc)
                prev = inc
            self.Inc.append(row)
            self.length_terms.extend((1, lit) for lit in row)
        f.implies(self.LASSO, gw[self.m])
        f.implies(self.LASSO, gh[self.k])
        f.sink.comment("replay preconditions: a variable not yet written in the cycle has its end value")
        wr = {v: FALSE for v in self.St[N]}
        for i in range(N):
            for g in self.C:
                for v, val in cands[g].pre:
                    if v in self.St[N]:
                        f.clause([-self.Inc[0][i], -self.act(i, g), wr[v]] + self.holds(N, v, val))
            wr = {v: self.upper(K("cycle-wrote", i + 1, v), [wr[v]], [self.InC[i], self.Wt[i][v]]) for v in self.St[N]}

    def _round_step(self, name: str, r: int, i: int, ge: list[int], hit: list[int], n: int) -> list[int]:
        row = [TRUE]
        for j in range(1, n + 1):
            row.append(self.upper(K(name, r, i + 1, j), [ge[j]], [ge[j - 1], self.InC[i], hit[j - 1]]))
        return row

    # ---- objective
    @property
    def max_length(self) -> int:
        return self.N + 1 + self.a.rounds * self.N

    def objective_terms(self) -> list[tuple[int, int]]:
        """``cost * M + length`` with ``M`` above every representable length."""
        M = self.max_length + 1
        return [(c * M, lit) for c, lit in self.cost_terms] + self.length_terms

    def objective(self) -> list[tuple[int, int]]:
        """What a session minimises: ``cost * M + length``, or (relaxed) minus the requirements met."""
        if self.relaxed:
            return [(-c, lit) for c, lit in self.progress_terms()]
        return self.objective_terms()

    def progress_terms(self) -> list[tuple[int, int]]:
        """Requirements met after the first visits, waypoints first (for explanations)."""
        N = self.N
        wk = (self.k + 1) * (self.J + 1)
        terms = [(wk, self.GW[N][j]) for j in range(1, self.m + 1)]
        terms += [(self.J + 1, self.GH[N][j]) for j in range(1, self.k + 1)]
        terms += [(1, c) for c in self.Cov[N]]
        return terms

    # ---- tie-breaking
    def fix_cost_and_length(self, cost: int, length: int) -> None:
        self.f.linear(self.cost_terms, cost, cost)
        self.f.linear(self.length_terms, length, length)

    def add_lex_phase(self, length: int) -> None:
        """Full-trace literals ``Trace(t, g)`` for ``t < length``, linked to the positions and the replay."""
        f, p, a, N = self.f, self.p, self.a, self.N
        f.sink.comment("tie-breaking: the whole trace, position by position")
        C = self.C
        self.length = length
        self.FA = [[f.var(K("trace", t, g)) for g in C] for t in range(length)]
        self.col = {g: n for n, g in enumerate(C)}
        for t in range(length):
            f.exactly_one(self.FA[t])
        for t in range(min(length, N)):
            for n, g in enumerate(C):
                f.clause([self.E[t], -self.act(t, g), self.FA[t][n]])
        # rejoin: the move right after the first visits
        for t in range(0, min(length - 1, N) + 1):
            if t == 0:
                start = self.E[0]
            elif t == N:
                start = -self.E[N - 1]
            else:
                start = f.AND(K("first-end", t), [self.E[t], -self.E[t - 1]])
            for x, rj in self.Rj.items():
                f.clause([-rj, -start, self.FA[t][self.col[a.moves[x]]]])
        # lasso: period P = n0 - c
        if a.rounds:
            last = [f.AND(K("last", i), [-self.E[i], self.E[i + 1]]) if i < N - 1 else -self.E[N - 1] for i in range(N)]
            period = {}
            for q in range(1, N + 1):
                period[q] = f.OR(K("period", q), [f.AND(K("period-at", c, q), [self.Cl[c], last[c + q - 1]])
                                                  for c in range(N - q + 1)])
            for t in range(1, length):
                rep = f.AND(K("replay-pos", t), [self.LASSO, self.E[t]]) if t < N else self.LASSO
                for q in range(1, min(t, N) + 1):
                    for n in range(len(C)):
                        f.clause([-rep, -period[q], -self.FA[t - q][n], self.FA[t][n]])

    def lex_chunks(self, length: int, limit: int = 1 << 48) -> list[tuple[int, int]]:
        """Position ranges ``[t0, t1)`` whose lexicographic weights stay below ``limit``."""
        base = max(2, len(self.C))
        width = 1
        while base ** (width + 1) < limit:
            width += 1
        return [(t, min(length, t + width)) for t in range(0, length, width)]

    def lex_terms(self, t0: int, t1: int) -> list[tuple[int, int]]:
        """``sum_t rank(trace[t]) * B^(t1-1-t)``: minimal exactly at the lexicographically smallest
        ``trace[t0:t1]`` (ranks are candidate order, ``B`` the number of candidates)."""
        base = max(2, len(self.C))
        return [(n * base ** (t1 - 1 - t), self.FA[t][n]) for t in range(t0, t1) for n in range(1, len(self.C))]

    def fix_trace(self, t0: int, indices: Sequence[int]) -> None:
        for t, g in enumerate(indices, start=t0):
            self.f.clause([self.FA[t][self.col[g]]])

    def add_lex_less(self, trace: Sequence[int]) -> None:
        """Require a whole trace lexicographically smaller than ``trace`` (candidate indices)."""
        f = self.f
        self.lex_rounds = getattr(self, "lex_rounds", 0) + 1
        r = self.lex_rounds
        eq = TRUE
        options = []
        for t, g in enumerate(trace):
            smaller = [self.FA[t][n] for n, h in enumerate(self.C) if h < g]
            options.append(f.AND(K("lex-less", r, t), [eq, f.OR(K("lex-smaller", r, t), smaller)]))
            eq = f.AND(K("lex-equal", r, t + 1), [eq, self.FA[t][self.col[g]]])
        f.clause(options)


# ---------------------------------------------------------------- decoding


@dataclass(frozen=True)
class Solution:
    """A decoded model: the trace as candidate indices, the Trace, and the encoded cost and length."""

    indices: tuple[int, ...]
    trace: Trace
    cost: int
    length: int
    prefix: tuple[int, ...] = ()
    close: int | None = None  # position of the move the lasso closes at
    rejoin: str | None = None

    def literals(self, enc: "Encoding") -> list[int]:
        """The literals of ``enc`` that describe this trace (its first visits and closure)."""
        lits = [enc.act(i, g) for i, g in enumerate(self.prefix[: enc.N])]
        lits += [enc.act(i, END) for i in range(len(self.prefix), enc.N)]
        mode = enc.LASSO if self.close is not None else enc.REJOIN if self.rejoin is not None else enc.PATH
        lits.append(mode)
        if self.close is not None and self.close < enc.N:
            lits.append(enc.Cl[self.close])
        if self.rejoin in enc.Rj:
            lits.append(enc.Rj[self.rejoin])
        return lits


def decode(enc: Encoding, value: Callable[[int], bool]) -> Solution:
    """Rebuild the trace from a model: first visits, then the replay or the rejoin move."""
    p, N = enc.p, enc.N
    cands = p.candidates

    def val(lit: int) -> bool:
        if lit == TRUE:
            return True
        if lit == FALSE:
            return False
        return value(lit) if lit > 0 else not value(-lit)

    prefix: list[int] = []
    for i in range(N):
        chosen = [g for g in enc.C + [END] if val(enc.act(i, g))]
        if len(chosen) != 1:
            raise SynthesisError(f"model decodes to {len(chosen)} actions at position {i}")
        if chosen[0] == END:
            break
        prefix.append(chosen[0])
    indices = list(prefix)
    first_visits = sum(cands[g].is_move for g in prefix)
    loop_start = None
    rejoins = False
    close = target = None
    if val(enc.LASSO):
        c = close = next(i for i in range(N) if val(enc.Cl[i]))
        loop_start = sum(cands[g].is_move for g in prefix[:c])
        for row in enc.Inc:
            indices.extend(prefix[i] for i in range(N) if val(row[i]))
    elif val(enc.REJOIN):
        target = next(t for t, lit in enc.Rj.items() if val(lit))
        indices.append(enc.a.moves[target])
        rejoins = True
    offset, terms = normalize(enc.cost_terms)
    cost = offset + sum(c for c, x in terms if value(x))
    offset, terms = normalize(enc.length_terms)
    length = offset + sum(c for c, x in terms if value(x))
    trace = Trace(
        actions=tuple(cands[g].action for g in indices), first_visits=first_visits,
        loop_start=loop_start, rejoins=rejoins,
    )
    return Solution(tuple(indices), trace, cost, length, tuple(prefix), close, target)


# ---------------------------------------------------------------- driving a solver


class Session(Protocol):
    """One solver holding one :class:`Encoding` (a backend builds it for a bound ``N``).

    Constraints the encoding adds after a solve take part in the next one. After a solve that found
    a model, ``value(var)`` is the truth value of a variable in it.
    """

    encoding: Encoding
    value: Callable[[int], bool] | None

    def minimize(self, terms: Sequence[tuple[int, int]], seconds: float) -> tuple[str, Solution | None]:
        """Minimise ``sum(c * lit)``: ("optimal"|"feasible"|"infeasible"|"unknown", best model)."""

    def hint(self, lits: Sequence[int]) -> None:
        """Literals a good solution makes true (a solver may start its search from them)."""

    lex_by_search: bool
    """True: tie-break by asking for a lexicographically smaller trace until there is none
    (:meth:`satisfy`, suits incremental solvers); False: by minimising lexicographic weights."""

    def satisfy(self, seconds: float) -> tuple[str, Solution | None]:
        """Any model of the constraints so far: ("sat"|"infeasible"|"unknown", model)."""


SessionFactory = Callable[[TraceProblem, Analysis, int, bool], Session]


class Driver:
    """The bound loop (see the module docstring) and the tie-breaking phase, for any solver."""

    def __init__(self, problem: TraceProblem, factory: SessionFactory, name: str, time_limit: float) -> None:
        self.p = problem
        self.factory = factory
        self.name = name
        self.time_limit = time_limit
        self.calls = 0

    def run(self) -> SynthesisResult:
        self.started = time.perf_counter()
        analysis = analyse(self.p)
        if analysis.reason:
            return self.result(Status.infeasible, None, None, analysis.reason)
        N = analysis.initial_bound()
        incumbent: Solution | None = None
        while True:
            started = time.perf_counter()
            session = self.factory(self.p, analysis, N, False)
            if incumbent is not None:  # representable at the larger bound: the optimum is no dearer
                session.encoding.f.linear(session.encoding.cost_terms, None, incumbent.cost)
                session.hint(incumbent.literals(session.encoding))
            status, best = session.minimize(session.encoding.objective(), self.remaining())
            self.calls += 1
            _debug(f"{self.name}: N={N} {status} cost={best and best.cost} length={best and best.length} "
                   f"{1000 * (time.perf_counter() - started):.1f}ms")
            if status == "unknown":  # the trace found at a smaller bound, if any, is the best one
                return self.result(Status.timeout, incumbent, N, "time limit reached before optimality was proved"
                                   if incumbent else "time limit reached before any trace was found")
            if status == "feasible":
                return self.result(Status.timeout, best, N, "time limit reached before optimality was proved")
            if status == "infeasible":
                if N >= analysis.structural_bound:
                    return self.result(Status.infeasible, None, N, self.explain(analysis))
                N = min(analysis.structural_bound, 2 * N)
                continue
            assert best is not None
            need = analysis.cost_bound(best.cost)
            if need <= N:
                break
            N = min(need, 2 * N)  # a cheaper trace at a larger bound may lower the bound again
            incumbent = best
        enc = session.encoding
        enc.fix_cost_and_length(best.cost, best.length)
        enc.add_lex_phase(best.length)
        session.hint(best.literals(enc) + [enc.FA[t][enc.col[g]] for t, g in enumerate(best.indices)])
        if getattr(session, "lex_by_search", False):
            best = self._lex_by_search(session, best)
        else:
            best = self._lex_by_weights(session, best)
        return self.result(Status.optimal, best, N)

    def _lex_by_weights(self, session: Session, best: Solution) -> Solution:
        enc = session.encoding
        for t0, t1 in enc.lex_chunks(best.length):
            started = time.perf_counter()
            status, better = session.minimize(enc.lex_terms(t0, t1), self.remaining())
            self.calls += 1
            _debug(f"{self.name}: lex [{t0},{t1}) {status} {1000 * (time.perf_counter() - started):.1f}ms")
            if status not in ("optimal", "feasible") or better is None:
                break  # out of time: the cost is still proved minimal
            best = better
            if status != "optimal":
                break
            enc.fix_trace(t0, best.indices[t0:t1])
        return best

    def _lex_by_search(self, session: Session, best: Solution) -> Solution:
        enc = session.encoding
        while True:
            enc.add_lex_less(best.indices)
            started = time.perf_counter()
            status, better = session.satisfy(self.remaining())
            self.calls += 1
            _debug(f"{self.name}: lex {status} {1000 * (time.perf_counter() - started):.1f}ms")
            if status != "sat" or better is None:
                return best  # none smaller (or out of time: the cost is still proved minimal)
            best = better

    def remaining(self) -> float:
        return max(0.05, self.time_limit - (time.perf_counter() - self.started))

    def explain(self, analysis: Analysis) -> str:
        """Which requirement the most advanced first visits cannot meet (a relaxed, maximising solve)."""
        p = self.p
        try:
            session = self.factory(p, analysis, analysis.structural_bound, True)
            status, _ = session.minimize(session.encoding.objective(), self.remaining())
            self.calls += 1
            values = session.value if status in ("optimal", "feasible") else None
        except SynthesisError:  # pragma: no cover - explanation is best effort
            values = None
        m, k = len(p.waypoints), len(p.hints)
        if values is None:
            return "no admissible trace exists (proved at the structural bound)"
        enc = session.encoding
        N = enc.N

        def val(lit):
            return lit == TRUE or (lit not in (TRUE, FALSE) and (values(lit) if lit > 0 else not values(-lit)))

        wi = sum(val(enc.GW[N][j]) for j in range(1, m + 1))
        hk = sum(val(enc.GH[N][j]) for j in range(1, k + 1))
        if wi < m:
            return f"waypoint {wi + 1} ({p.waypoints[wi]!r}) cannot be reached with every earlier requirement met"
        if hk < k:
            alts = " or ".join(a.describe() for a in p.hints[hk].alternatives)
            return f"core command {hk + 1} ({alts}): no reachable state meets its preconditions"
        missing = [e for d, e in enumerate(p.detached) if not val(enc.Cov[N][d])]
        if missing:
            return f"the entity {missing[0]!r} cannot be used with every other requirement met"
        return "no trace meets every requirement and ends where the last one is met"

    def result(self, status: Status, best: Solution | None, N: int | None, reason: str | None = None) -> SynthesisResult:
        stats = Stats(backend=self.name, seconds=time.perf_counter() - self.started, nodes=self.calls, length_bound=N)
        if best is None:
            return SynthesisResult(status=status, reason=reason, stats=stats)
        from tabula.synthesis.checker import evaluate

        report = evaluate(self.p, best.trace)
        if status is not Status.optimal and report.violations:
            # a model found before the time limit may overstate one-sided literals (the replay
            # length): it is no answer then; at an optimum the encoding is exact
            return SynthesisResult(status=status, reason=reason, stats=stats)
        if report.violations or report.cost.total > best.cost or (status is Status.optimal and report.cost.total != best.cost):
            raise SynthesisError(
                f"{self.name}: the decoded trace {best.trace} disagrees with the checker "
                f"(encoded cost {best.cost}, checked {report.cost.total}): {report.violations}"
            )
        return SynthesisResult(
            status=status, trace=best.trace, cost=report.cost, created=report.created, stats=stats,
            reason=None if status is Status.optimal else reason,
        )


def _debug(text: str) -> None:
    import os
    import sys

    if os.environ.get("TABULA_DEBUG_BOUNDED"):
        print(text, file=sys.stderr)


class BoundedBackend:
    """Base of the solver backends: keyword options only, all with working defaults."""

    name = "bounded"

    def __init__(self, *, time_limit: float = 60.0) -> None:
        self.time_limit = time_limit

    def session(self, problem: TraceProblem, analysis: Analysis, N: int, relaxed: bool) -> Session:
        raise NotImplementedError

    def solve(self, problem: TraceProblem, *, time_limit: float | None = None) -> SynthesisResult:
        return Driver(problem, self.session, self.name, time_limit or self.time_limit).run()
