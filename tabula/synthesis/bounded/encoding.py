"""The bounded-length model of one trace problem at bound ``N``, written into a :class:`Formula`.

A trace is ``N`` **first-visit positions** (one-hot ``act[i, g]``, ``g`` a candidate or ``END``)
followed by a **closure**: ``path`` (the trace ends there), ``lasso`` (a move back to the visit
whose move stands at ``close[c]``, then the forced replay of positions ``c..n0-1``) or ``rejoin``
(a move into a state of an earlier recording). ``encodings/README.md`` states every constraint;
this module builds the positions and visit locations and calls, in order, the builders of the
robot state (:mod:`.state`), the requirements (:mod:`.progress`), the cost (:mod:`.cost`) and
the closure (:mod:`.closure`). The order is fixed: variable numbers and exported files follow it.
"""

from __future__ import annotations

from typing import Sequence

from tabula.synthesis.bounded import closure, cost, progress, state
from tabula.synthesis.bounded.analysis import Analysis
from tabula.synthesis.bounded.pb import END, FALSE, TRUE, Formula, K, Key, Objective, Terms
from tabula.synthesis.bounded.progress import Ladder
from tabula.synthesis.problem import TraceProblem

__all__ = ["Encoding"]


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
    """

    problem: TraceProblem
    """The trace problem encoded."""
    analysis: Analysis
    """Its static analysis: reachable candidates, domains, bounds."""
    bound: int
    """``N``: the number of first-visit positions."""
    formula: Formula
    """Where the constraints are written."""
    relaxed: bool
    """Rules 1-3 are not required (used to explain infeasibility: the objective then maximises the
    requirements met)."""
    candidates: list[int]
    """``C``: the reachable candidates' indices, in tie-breaking order."""
    targets: list[str]
    """``X``: the places a reachable move goes to."""
    ends: list[int]
    """``ends[i]``: position ``i`` holds END (the first visits ended before it)."""
    moves: list[int]
    """``moves[i]``: position ``i`` holds a move (a visit starts there)."""
    actions: list[int]
    """``actions[i]``: position ``i`` holds a non-move action."""
    location_reads: set
    """Places some reachable candidate's precondition requires the robot to be at."""
    at_location: list[dict[str, int]]
    """``at_location[i][x]`` (upper): the visit at position ``i`` is at ``x``."""
    state: list[dict[int, dict]]
    """``state[i][v][value]`` (upper): variable ``v`` holds ``value`` before position ``i``."""
    writes: list[dict[int, int]]
    """``writes[i][v]``: position ``i`` writes variable ``v``."""
    waypoints: Ladder
    """Waypoints matched greedily in order (rule 1)."""
    hints: Ladder
    """Core commands matched greedily in order (rule 2)."""
    covered: list[list[int]]
    """``covered[i][d]``: detached entity ``d`` is used before position ``i`` (rule 3)."""
    met: list[int]
    """``met[i]``: rules 1-3 hold before position ``i``."""
    cost_terms: list[tuple[int, int]]
    """The cost of the first visits as ``(penalty, lower literal)`` terms."""
    creations: dict[str, list[int]]
    """Per object, the literals charging its creations."""
    path: int
    """The trace ends after its first visits."""
    lasso: int
    """The trace moves back to a visit and replays the cycle from there."""
    rejoin: int
    """The trace ends by moving into a state of an earlier recording."""
    close: list[int]
    """``close[i]``: the lasso moves back to the visit whose move is at position ``i``."""
    in_cycle: list[int]
    """``in_cycle[i]``: position ``i`` is in the lasso's cycle ``c..n0-1``."""
    replayed: list[list[int]]
    """``replayed[r][i]`` (lower): position ``i`` is replayed in round ``r + 1``."""
    rejoin_to: dict[str, int]
    """``rejoin_to[x]``: the trace ends by moving into the earlier program's state at ``x``."""
    length_terms: list[tuple[int, int]]
    """The length of the whole trace (replay and rejoin move included) as ``(1, literal)`` terms."""

    def __init__(self, problem: TraceProblem, analysis: Analysis, N: int, formula: Formula, *,
                 relaxed: bool = False) -> None:
        self.problem = problem
        self.analysis = analysis
        self.bound = N
        self.formula = formula
        self.relaxed = relaxed
        self.cost_terms = []
        self.length_terms = []
        self._acts: dict[tuple[int, int], int] = {}
        self.candidates = list(analysis.reachable)
        self.targets = list(analysis.moves)
        self._positions()
        self._visit_locations()
        self.state, self.writes = state.robot_state(self)
        state.preconditions(self)
        self.waypoints, self.hints, self.covered, self.met = progress.requirements(self)
        self.creations = cost.first_visit_cost(self)
        closure.closure(self)
        self._implied()

    # ---- sizes
    @property
    def waypoint_count(self) -> int:
        """``m``."""
        return len(self.problem.waypoints)

    @property
    def hint_count(self) -> int:
        """``k``."""
        return len(self.problem.hints)

    @property
    def detached_count(self) -> int:
        """``J``."""
        return len(self.problem.detached)

    # ---- literals
    def act(self, i: int, g: int) -> int:
        """``act[i, g]``: first-visit position ``i`` holds candidate ``g`` (or END)."""
        found = self._acts.get((i, g))
        if found is None:  # remembered: the encoding asks for these far more often than for any other variable
            found = self._acts[(i, g)] = self.formula.var(K("act", i, g))
        return found

    def upper(self, key: Key, singles: Sequence[int], conj: Sequence[int] | None = None) -> int:
        """A literal ``z`` with ``z -> OR(singles) or AND(conj)`` (an upper literal); ``conj=None``
        means no conjunction."""
        f = self.formula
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
        live = [c for c in conditions if FALSE not in c]
        if not live:
            return FALSE
        if any(all(x == TRUE for x in c) for c in live):
            return TRUE
        z = self.formula.var(key)
        for c in live:
            self.formula.clause([-x for x in c] + [z])
        return z

    def holds(self, i: int, v: int, val) -> list[int]:
        """Literals of which one must hold for precondition ``v = val`` before position ``i``."""
        row = self.state[i][v]
        return [row[x] for x in (val, None) if x in row]

    # ---- the model
    def _positions(self) -> None:
        """One candidate or END per position; the shape of a trace; first visits to distinct places."""
        f, a, N = self.formula, self.analysis, self.bound
        move_candidates = [a.moves[t] for t in a.moves]
        f.sink.comment("actions: exactly one candidate or END per first-visit position")
        self.ends = [self.act(i, END) for i in range(N)]
        self.moves, self.actions = [], []
        for i in range(N):
            row = [self.act(i, g) for g in self.candidates]
            f.exactly_one(row + [self.ends[i]])
            mv = f.var(K("move", i))
            nm = f.var(K("action", i))
            f.linear([(1, mv)] + [(-1, self.act(i, g)) for g in move_candidates], 0, 0)
            f.linear([(1, nm)] + [(-1, self.act(i, g)) for g in a.nonmoves], 0, 0)
            self.moves.append(mv)
            self.actions.append(nm)
        f.sink.comment("shape: a move first (or no first visit at all, for a rejoin); END is absorbing")
        f.sink.shape(list(zip(self.moves, self.actions, self.ends)))
        f.sink.comment("first visits go to distinct places")
        for t in self.targets:
            f.at_most_one([self.act(i, a.moves[t]) for i in range(N)])

    def _visit_locations(self) -> None:
        """``at[i, x]`` (upper) for the places that matter: objects, read locations and the start."""
        p, a = self.problem, self.analysis
        cands = p.candidates
        loc = p.location_index
        self.location_reads = {val for g in self.candidates for v, val in cands[g].pre if v == loc}
        objects = set(a.objects)
        places = [t for t in self.targets if t in objects or t in self.location_reads or t == p.start]
        self.formula.sink.comment("visit location At(i, x) (upper): the target of the last move at or before i")
        self.at_location = []
        for i in range(self.bound):
            row = {}
            for t in places:
                mv = self.act(i, a.moves[t])
                row[t] = mv if i == 0 else self.upper(K("at", i, t), [mv], [self.at_location[i - 1][t], -self.moves[i]])
            self.at_location.append(row)

    def _implied(self) -> None:
        """Implied constraints that strengthen propagation and the linear relaxation: every waypoint,
        hint and detached entity has a matching first-visit action or rejoin move (the replay only
        repeats first visits), and every object the analysis proves created is."""
        f, a, N = self.formula, self.analysis, self.bound
        f.sink.comment("implied: each requirement has a matching first-visit action or rejoin move")
        groups = list(dict.fromkeys(a.waypoint_matches)) + list(dict.fromkeys(a.hint_matches)) + list(a.detached_matches)
        for matches in groups:
            terms = [(1, self.act(i, g)) for i in range(N) for g in sorted(matches)]
            terms += [(1, rj) for t, rj in self.rejoin_to.items() if a.moves[t] in matches]
            f.linear(terms, 1, None)
        for o in a.forced_objects:
            f.linear([(1, lit) for lit in self.creations.get(o, [])], 1, None)

    # ---- objective
    @property
    def max_length(self) -> int:
        """The longest representable trace: first visits, a rejoin move, every replay round."""
        return self.bound + 1 + self.analysis.rounds * self.bound

    def objective(self, cost_floor: int | None = None, length_floor: int | None = None) -> Objective:
        """What a solver minimises: the cost, then the length (``cost * M + length`` as one sum, ``M`` above
        every representable length), or (relaxed) minus the requirements met. ``cost_floor``: a proven lower
        bound on the cost; ``length_floor``: one on the length of the traces that cost ``cost_floor``."""
        if self.relaxed:
            return Objective.single([(-c, lit) for c, lit in self.progress_terms()])
        return Objective((self.cost_terms, self.length_terms), (self.max_length + 1, 1), (cost_floor, length_floor))

    def progress_terms(self) -> Terms:
        """Requirements met after the first visits, waypoints first (for explanations)."""
        N, m, k, J = self.bound, self.waypoint_count, self.hint_count, self.detached_count
        wk = (k + 1) * (J + 1)
        terms = [(wk, self.waypoints.matched[N][j]) for j in range(1, m + 1)]
        terms += [(J + 1, self.hints.matched[N][j]) for j in range(1, k + 1)]
        terms += [(1, c) for c in self.covered[N]]
        return terms

    def fix_cost_and_length(self, cost: int, length: int) -> None:
        """Only traces of exactly this cost and length (the tie-breaking phase)."""
        self.formula.linear(self.cost_terms, cost, cost)
        self.formula.linear(self.length_terms, length, length)
