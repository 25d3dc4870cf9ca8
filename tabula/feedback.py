"""Feedback on a synthesized program: what the synthesizer guessed, created, left open or could not do.

:func:`feedback` returns one :class:`FeedbackWarning` per finding, in recording order:

* ``guess`` — a hole (an argument the person left out) filled by a choice among several equally cheap
  candidates. Found by re-solving the recording with the hole pinned to each other entity of its
  category (the problem is otherwise unchanged: same move targets, same candidate actions); every entity
  that reaches the same optimal cost is named. The tie-breaking rule (catalog order) picked the first.
* ``created`` — every object the synthesis added to the world (``result.created``).
* ``nondeterminism`` — every state whose way out the events do not determine (a branch without an event).
* ``tail`` — waypoints sketched after a loop closed that no state of the recording visits (docs/semantics.md,
  "Waypoints and loop extension"); :func:`sketch_tails` returns these, :func:`feedback` does not.
* ``holding`` — a way the program ends with something still in hand (:func:`program_warnings`).
* ``repeats`` — a loop that waits for nothing and does nothing but speak: it says the same lines forever.
* ``opener`` — an event clause whose opener the program cannot say literally ("unless", "before"), and how
  it was read (:mod:`tabula.program.events`).
* ``ruled-out`` — a rejoin or return synthesis ruled out because the program would not have been safe.
* ``inferred`` — with ``insert="strict"``, every step the synthesizer inserted (marked ``inferred``): nothing said
  or sketched names it (:func:`inferred_steps`; docs/language.md, "Adjustable automation").
* ``conflict`` — for an infeasible recording, a minimal set of its requirements (sketched waypoints, core
  commands, detached entities) that cannot hold together: removing any one of them makes the recording
  feasible. Found by deletion with the exact A* backend (infeasibility is monotone: a trace meeting a
  set of requirements meets each subset), so the set is minimal, and among sets of at most
  :data:`EXHAUSTIVE_LIMIT` requirements also the smallest.
* ``cut`` — the re-solves above share one search budget (:class:`SearchBudget`: :data:`FEEDBACK_NODES`
  A* nodes plus :data:`FEEDBACK_FACTOR` times the nodes synthesis itself used), so feedback costs at most a
  small multiple of synthesis; when it runs out the remaining checks are skipped and this warning says so.
  The budget counts nodes, not seconds, so the feedback is the same on every run.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from itertools import combinations
from typing import Literal

from tabula.model import ActionCall, CommandHint, Speech
from tabula.model.world import entities_of_category
from tabula.session import Outcome, Session
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.result import Status, SynthesisResult

__all__ = ["FeedbackWarning", "Requirement", "Conflict", "SearchBudget", "feedback", "guesses", "creations", "conflict",
           "minimal_conflict", "cut_short", "sketch_tails", "unused_words", "reading_notes", "program_warnings", "inferred_steps",
           "synthesis_warnings", "EXHAUSTIVE_LIMIT",
           "FEEDBACK_NODES", "FEEDBACK_FACTOR"]

EXHAUSTIVE_LIMIT = 6
"""Up to this many requirements, the conflict search also tries every smaller subset (smallest set)."""


@dataclass(frozen=True)
class FeedbackWarning:
    """One piece of feedback. ``kind``: guess, created, nondeterminism, conflict, tail, unused, cut, holding,
    repeats, opener, ruled-out, inferred."""

    kind: Literal["guess", "created", "nondeterminism", "conflict", "tail", "unused", "cut", "holding", "repeats",
                  "opener", "ruled-out", "inferred"]
    recording: int | None
    message: str
    details: tuple[str, ...] = ()

    def as_json(self) -> dict:
        return {"kind": self.kind, "recording": self.recording, "message": self.message, "details": list(self.details)}


@dataclass(frozen=True)
class Requirement:
    """A requirement of a trace problem: ``kind`` waypoint, command or detached, ``index`` its position."""

    kind: Literal["waypoint", "command", "detached"]
    index: int
    text: str

    def describe(self) -> str:
        if self.kind == "waypoint":
            return f"visiting {self.text!r} (waypoint {self.index + 1} of the sketch)"
        if self.kind == "command":
            return f"doing {self.text} (command {self.index + 1} of the utterance)"
        return f"using {self.text!r} (named in the utterance)"


GUESS_NODE_LIMIT = 2000
"""Search nodes allowed per re-solve when looking for equally cheap hole fillings (beyond: undecided)."""

FEEDBACK_NODES = 2000
"""A* nodes every feedback run may spend, however little search the synthesis needed."""
FEEDBACK_FACTOR = 4
"""... plus this many times the A* nodes the synthesis of the session used."""


class SearchBudget:
    """The search work one feedback run may still do, in A* nodes; every re-solve takes its node limit from
    it and is charged what it used (a check without a search costs one node). Deterministic, unlike a clock."""

    def __init__(self, nodes: int) -> None:
        self.nodes = nodes
        self.left = nodes
        self.skipped = 0  # checks not made because the budget had run out

    @property
    def spent(self) -> bool:
        return self.left <= 0

    def skip(self) -> None:
        self.skipped += 1

    def limit(self, wanted: int) -> int:
        """The node limit of the next re-solve: what it wants, at most what is left."""
        return max(1, min(wanted, self.left))

    def charge(self, nodes: int) -> None:
        self.left -= max(1, nodes)

    @classmethod
    def for_session(cls, session: Session) -> "SearchBudget":
        used = sum(o.result.stats.nodes for o in session.outcomes if o.result.stats.backend == "astar")
        return cls(FEEDBACK_NODES + FEEDBACK_FACTOR * used)


def _solve(problem: TraceProblem, time_limit: float, node_limit: int = 2_000_000) -> SynthesisResult:
    from tabula.synthesis.backends.astar import AStarBackend

    return AStarBackend(node_limit=node_limit).solve(problem, time_limit=time_limit)


# ---------------------------------------------------------------- guesses


def _hint_actions(problem: TraceProblem, result: SynthesisResult) -> list[int | None]:
    """For each hint, the index of the trace action that matches it (in-order greedy matching)."""
    found: list[int | None] = [None] * len(problem.hints)
    k = 0
    for i, action in enumerate(result.trace.actions):  # type: ignore[union-attr]
        if k >= len(problem.hints):
            break
        g = problem.by_action.get(action)
        if g is not None and g.index in problem.hint_matches[k]:
            found[k] = i
            k += 1
    return found


def _describe_call(call: ActionCall) -> str:
    return call.describe()


def _swapped(problem: TraceProblem, result: SynthesisResult, chosen: str, candidate: str) -> bool:
    """Whether the optimal trace with ``chosen`` replaced by ``candidate`` everywhere is admissible and as cheap
    (a certain "equally cheap", found without searching)."""
    from tabula.model import GroundAction
    from tabula.synthesis.checker import check

    trace = result.trace
    actions = tuple(GroundAction(action=a.action, args=tuple(candidate if x == chosen else x for x in a.args))
                    for a in trace.actions)  # type: ignore[union-attr]
    if any(a not in problem.by_action for a in actions):
        return False
    report = check(problem, trace.model_copy(update={"actions": actions}))  # type: ignore[union-attr]
    return report.admissible and report.cost.total == result.cost.total  # type: ignore[union-attr]


def _surely_dearer(problem: TraceProblem, call: ActionCall, candidate: str, cost: int) -> bool:
    """A sound shortcut: pinning a move hint to a place that neither the world nor the sketch has forces
    creating it and one more first visit; every first visit costs at least min(new action, empty waypoint)."""
    if call.action != problem.domain.move_action or not problem.move_creates(candidate) or candidate in problem.rejoin:
        return False
    names = list(dict.fromkeys(problem.waypoints))
    nested = any(problem.world.is_inside(a, b) for a in names for b in names if a in problem.world)
    visits = (min(1, len(names)) if nested else len(names)) - (1 if problem.rejoin else 0)
    p = problem.penalties
    return problem.creation_cost(candidate) + min(p.new_action, p.empty_waypoint) * (1 + max(0, visits)) > cost


def guesses(outcome: Outcome, time_limit: float = 10.0, node_limit: int = GUESS_NODE_LIMIT,
            budget: SearchBudget | None = None) -> list[FeedbackWarning]:
    """Holes of ``outcome`` filled by a choice among equally cheap candidates.

    Pinning a hole only removes traces, so a pinned problem costs at least the original; a candidate is
    equally cheap when its pinned problem's optimum equals the original cost. Candidates whose re-solve
    hits ``node_limit`` are counted as undecided (named in the details, not among the equally cheap);
    with a ``budget``, candidates left when it runs out are not checked (counted in ``budget.skipped``).
    """
    problem, result = outcome.problem, outcome.result
    if result.status is not Status.optimal or result.cost is None or result.trace is None:
        return []  # without a proven optimum there is nothing to compare with
    budget = budget if budget is not None else SearchBudget(1 << 62)
    cost = result.cost.total
    out = []
    for j, position in enumerate(_hint_actions(problem, result)):
        if position is None:
            continue
        action = result.trace.actions[position]  # type: ignore[union-attr]
        alt = next((a for a in problem.hints[j].alternatives
                    if problem.matches_hint(action, CommandHint(alternatives=(a,)))), None)
        if alt is None:
            continue
        for hole in alt.holes:
            chosen = action.args[hole]
            if isinstance(chosen, Speech):
                continue
            equal, undecided = _equal_candidates(outcome, j, alt, hole, chosen, (time_limit, node_limit), budget)
            if equal:
                names = [chosen, *equal]
                param = problem.domain.action(alt.action).params[hole].name
                more = f" ({len(undecided)} more not decided within the search limit)" if undecided else ""
                out.append(FeedbackWarning(
                    "guess", outcome.index,
                    f"recording {outcome.index}: command {j + 1} {_describe_call(alt)}: the {param} was guessed: "
                    f"{chosen} was chosen among equally cheap {', '.join(names)} (cost {cost}){more}; "
                    f"name the one you mean",
                    tuple(names),
                ))
    return out


def _equal_candidates(outcome: Outcome, j: int, alt: ActionCall, hole: int, chosen: str,
                      limits: tuple[float, int], budget: SearchBudget) -> tuple[list[str], list[str]]:
    """The other entities of the hole's category that are equally cheap in hint ``j``, and those undecided."""
    problem, result = outcome.problem, outcome.result
    cost = result.cost.total  # type: ignore[union-attr]
    time_limit, node_limit = limits
    equal: list[str] = []
    undecided: list[str] = []
    for candidate in entities_of_category(problem.domain, problem.world, alt.args[hole].category):  # type: ignore[union-attr]
        if candidate == chosen or _surely_dearer(problem, alt, candidate, cost):
            continue
        if budget.spent:
            budget.skip()
            continue
        pinned = alt.model_copy(update={"args": alt.args[:hole] + (candidate,) + alt.args[hole + 1:]})
        hints = problem.hints[:j] + (CommandHint(alternatives=(pinned,)),) + problem.hints[j + 1:]
        pinned_problem = dataclasses.replace(problem, hints=hints)
        budget.charge(1)
        if _swapped(pinned_problem, result, chosen, candidate):
            equal.append(candidate)
            continue
        other = _solve(pinned_problem, time_limit, budget.limit(node_limit))
        budget.charge(other.stats.nodes)
        if other.status is Status.optimal and other.cost is not None and other.cost.total == cost:
            equal.append(candidate)
        elif other.status is Status.timeout and (other.cost is None or other.cost.total <= cost):
            undecided.append(candidate)
    return equal, undecided


# ---------------------------------------------------------------- creations


def creations(outcome: Outcome) -> list[FeedbackWarning]:
    """Every object the synthesis of ``outcome`` adds to the world."""
    out = []
    world = outcome.world_before
    for name, place in outcome.result.created:
        again = " another" if world.placed_by_user(name) else ""
        out.append(FeedbackWarning(
            "created", outcome.index,
            f"recording {outcome.index}: creates{again} {name!r} at {place!r}: the world has no {name!r} there "
            f"(add it to the world, or say where it is)",
            (name, place),
        ))
    return out


# ---------------------------------------------------------------- conflicts


def _requirements(problem: TraceProblem) -> list[Requirement]:
    reqs = [Requirement("waypoint", i, w) for i, w in enumerate(problem.waypoints)]
    for j, hint in enumerate(problem.hints):
        reqs.append(Requirement("command", j, " or ".join(_describe_call(a) for a in hint.alternatives)))
    reqs += [Requirement("detached", i, e) for i, e in enumerate(problem.detached)]
    return reqs


def _restrict(problem: TraceProblem, keep: list[Requirement]) -> TraceProblem:
    waypoints = tuple(problem.waypoints[r.index] for r in keep if r.kind == "waypoint")
    hints = tuple(problem.hints[r.index] for r in keep if r.kind == "command")
    detached = tuple(problem.detached[r.index] for r in keep if r.kind == "detached")
    return dataclasses.replace(problem, waypoints=waypoints, hints=hints, detached=detached)


@dataclass(frozen=True)
class Conflict:
    """Requirements of a problem that cannot hold together; ``minimal`` when dropping any one of them was
    proven to make the problem feasible (False when a re-solve hit its time limit)."""

    requirements: tuple[Requirement, ...]
    minimal: bool


def minimal_conflict(problem: TraceProblem, time_limit: float = 10.0, budget: float = 60.0,
                     search: SearchBudget | None = None) -> Conflict | None:
    """A minimal infeasible set of ``problem``'s requirements, or None if the problem is not proven infeasible.

    Deletion: drop each requirement in turn and keep it dropped when the rest stays infeasible (each
    re-solve has ``time_limit`` seconds; one that runs out keeps its requirement). Then, with at most
    :data:`EXHAUSTIVE_LIMIT` requirements and within ``budget`` seconds in all, smaller subsets are tried
    in order of size, so the set returned is the smallest one. With a ``search`` budget, a re-solve it
    cannot pay for is skipped and counts as undecided (the set is then not proven minimal).
    """
    started = time.monotonic()
    cache: dict[tuple, bool | None] = {}
    search = search if search is not None else SearchBudget(1 << 62)

    def infeasible(keep) -> bool | None:
        if not keep:
            return False  # nothing required: the robot may stay where it is
        key = tuple((r.kind, r.index) for r in keep)
        if key not in cache:
            if search.spent:
                search.skip()
                return None
            found = _solve(_restrict(problem, list(keep)), time_limit, search.limit(2_000_000))
            search.charge(found.stats.nodes)
            status = found.status
            cache[key] = True if status is Status.infeasible else None if status is Status.timeout else False
        return cache[key]

    everything = _requirements(problem)
    if infeasible(everything) is not True:
        return None
    current = list(everything)
    minimal = True
    for r in list(current):
        trial = [x for x in current if x != r]
        verdict = infeasible(trial)
        if verdict is True:
            current = trial
        elif verdict is None:
            minimal = False
    if minimal and len(current) > 1 and len(everything) <= EXHAUSTIVE_LIMIT:
        for size in range(1, len(current)):
            for subset in combinations(everything, size):
                if time.monotonic() - started > budget or search.spent:
                    return Conflict(tuple(current), minimal)
                if infeasible(subset) is True:
                    return Conflict(tuple(subset), True)
    return Conflict(tuple(current), minimal)


def conflict(outcome: Outcome, time_limit: float = 10.0, budget: SearchBudget | None = None) -> list[FeedbackWarning]:
    """For an infeasible recording, the smallest set of requirements that cannot hold together, in words."""
    if outcome.result.ok or outcome.result.status is not Status.infeasible or outcome.unsafe is not None:
        return []  # (a recording with no safe program has admissible traces: no requirement is in conflict)
    found = minimal_conflict(outcome.problem, time_limit, search=budget)
    if not found:
        return []
    core = found.requirements
    said = "; ".join(r.describe() for r in core)
    if len(core) == 1:
        message = (f"recording {outcome.index}: this requirement cannot be met: {said} "
                   f"({outcome.result.reason or 'no admissible trace'})")
    else:
        tail = "dropping any one of them makes a program possible" if found.minimal else \
            "(not proven minimal: some re-solves ran out of time)"
        message = f"recording {outcome.index}: these {len(core)} requirements cannot all hold together: {said}; {tail}"
    return [FeedbackWarning("conflict", outcome.index, message, tuple(r.describe() for r in core))]


# ---------------------------------------------------------------- all


def feedback(session: Session, time_limit: float = 10.0, budget: SearchBudget | None = None) -> tuple[FeedbackWarning, ...]:
    """Every warning about ``session``'s synthesis, recording by recording (see the module docstring);
    the re-solves share ``budget`` (default: :meth:`SearchBudget.for_session`)."""
    budget = budget if budget is not None else SearchBudget.for_session(session)
    out: list[FeedbackWarning] = []
    for outcome in session.outcomes:
        out += [FeedbackWarning("ruled-out", outcome.index, f"recording {outcome.index}: {note}")
                for note in outcome.ruled_out]
        if outcome.ok:
            out += guesses(outcome, time_limit, budget=budget)
            out += creations(outcome)
        else:
            out += conflict(outcome, time_limit, budget)
    if budget.skipped:
        out.append(cut_short(budget))
    program = session.program
    if program is not None:
        from tabula.verify.structure import nondeterminism  # on use: verify (networkx) is slow to import

        for finding in nondeterminism(program):
            out.append(FeedbackWarning("nondeterminism", finding.recording, finding.message,
                                       (finding.state,) if finding.state else ()))
        out += program_warnings(session)
    return tuple(out)


def cut_short(budget: SearchBudget) -> FeedbackWarning:
    """The warning that feedback ran out of its search budget (never silent)."""
    return FeedbackWarning(
        "cut", None,
        f"feedback was cut short: its search budget ({budget.nodes} nodes) ran out and {budget.skipped} "
        f"re-solve(s) were skipped, so some guessed holes or a smaller conflict may not be reported",
        (str(budget.nodes), str(budget.skipped)),
    )


# ---------------------------------------------------------------- sketch tails


def sketch_tails(session: Session) -> tuple[FeedbackWarning, ...]:
    """Waypoints sketched after a recording's loop closed that none of the recording's states visits: they are
    not synthesized, so the person is told to record them as a branch (docs/semantics.md, "Waypoints and loop
    extension"). A tail the loop goes through anyway (it repeats the loop) is not reported."""
    out = []
    program = session.program
    for o in session.outcomes:
        if not o.waypoints.tail:
            continue
        missed = tuple(dict.fromkeys(r for r in o.waypoints.tail if not _visited(session, program, o, r)))
        if missed:
            out.append(FeedbackWarning(
                "tail", o.index,
                f"recording {o.index}: the sketch goes on after its loop closes; "
                f"{', '.join(missed)} not synthesized (record them as a branch)",
                missed,
            ))
    return tuple(out)


def _visited(session: Session, program, outcome: Outcome, region: str) -> bool:
    """Whether a state of the outcome's recording (or the one it joins) is at ``region`` or inside it."""
    if program is None or not outcome.ok or outcome.index >= len(program.recordings):
        return False
    part = program.recordings[outcome.index]
    world = outcome.problem.world
    for state_id in (*part.visits, *(s for s in (part.rejoins, part.returns_to) if s)):
        location = program.state(state_id).location
        if location == region or (location in world and world.is_inside(location, region)):
            return True
    return False


# ---------------------------------------------------------------- what the program does


def program_warnings(session: Session) -> list[FeedbackWarning]:
    """Ways the program ends holding something, and loops that say the same lines forever."""
    program = session.program
    if program is None:
        return []
    return _holding(session, program) + _repeats(program)


def _holding(session: Session, program) -> list[FeedbackWarning]:
    """Each end of the program (a state with no way out) some run reaches with something in hand."""
    from tabula.program.simulate import StepGraph, show_value
    from tabula.verify.configs import ConfigGraph

    configs = ConfigGraph(StepGraph(program, session.domain))
    carry = next(i for i, v in enumerate(session.domain.state) if v.name == session.domain.carry_variable)
    held: dict[str, list[str]] = {}
    for c, config in enumerate(configs.configs):
        position = configs.position(c)
        value = config.robot[carry]
        if position.kind == "wait" and not program.outgoing(position.state) and value not in (None, ""):
            held.setdefault(position.state, [])
            if show_value(value) not in held[position.state]:
                held[position.state].append(show_value(value))
    out = []
    for state_id, items in held.items():
        state = program.state(state_id)
        things = "something it cannot name" if items == ["unknown"] else ", ".join(items)
        out.append(FeedbackWarning(
            "holding", state.recording if state.recording >= 0 else None,
            f"recording {state.recording}: the program can end at {state.location} still holding {things} "
            f"(say where to put it)", (state_id, *items),
        ))
    return out


def _repeats(program) -> list[FeedbackWarning]:
    """Loops that wait for no event and whose only actions are speech: the robot says them forever."""
    out = []
    for part in program.recordings:
        if part.loop_to is None:
            continue
        cycle = part.visits[part.visits.index(part.loop_to):]
        back = [t for t in program.transitions if t.source == part.visits[-1] and t.target == part.loop_to]
        actions = [a for v in cycle for a in program.state(v).actions]
        spoken = all(a.args and all(isinstance(x, Speech) for x in a.args) for a in actions)
        if not actions or any(t.event is not None for t in back) or not spoken:
            continue
        lines = tuple(dict.fromkeys(x.text for a in actions for x in a.args))  # type: ignore[union-attr]
        said = ", ".join(repr(line) for line in lines)
        out.append(FeedbackWarning(
            "repeats", part.index,
            f"recording {part.index}: the program says {said} over and over, forever, waiting for nothing "
            f"(say it once without a loop, or start it on an event)", lines,
        ))
    return out


def unused_words(session: Session) -> tuple[FeedbackWarning, ...]:
    """One ``unused`` warning per recording whose utterance has words nothing used, each word named with
    why and what it may have meant (docs/language.md, "Unused words"): nothing said is dropped silently."""
    warnings = []
    for outcome in session.outcomes:
        details = tuple(w.describe() for w in outcome.hints.unused)
        if details:
            warnings.append(FeedbackWarning("unused", outcome.index, f"recording {outcome.index}: " + "; ".join(details),
                                            details))
    return tuple(warnings)


def reading_notes(session: Session) -> tuple[FeedbackWarning, ...]:
    """How event words were read other than literally (``unless`` as ``until``...): never silent."""
    return tuple(FeedbackWarning("opener", o.index, f"recording {o.index}: {note}")
                 for o in session.outcomes for note in o.plan.notes)


def inferred_steps(session: Session) -> tuple[FeedbackWarning, ...]:
    """With ``insert="strict"``, one ``inferred`` warning per program step the synthesizer inserted, in program
    order: the move into a state, or one of its actions (docs/program.md, "Marks")."""
    program = session.program
    if session.insert != "strict" or program is None:
        return ()
    from tabula.program.render import describe_action

    warnings = []
    for part in program.recordings:
        for n, state_id in enumerate(part.visits, 1):
            state = program.state(state_id)
            where = f"recording {part.index}: step {n}"
            if state.move_mark == "inferred":
                warnings.append(FeedbackWarning("inferred", part.index, f"{where}: the move to {state.location} was "
                                                f"inferred (neither said nor sketched)", (state.location,)))
            for action, mark in zip(state.actions, state.marks):
                if mark == "inferred":
                    warnings.append(FeedbackWarning("inferred", part.index, f"{where}: {describe_action(action)} at "
                                                    f"{state.location} was inferred (nothing said names it)",
                                                    (describe_action(action), state.location)))
    return tuple(warnings)


def synthesis_warnings(session: Session, *, with_feedback: bool = True, time_limit: float = 10.0,
                       budget: SearchBudget | None = None) -> tuple[FeedbackWarning, ...]:
    """Every warning ``tabula synthesize`` prints (and the studio shows), in that order: unused words, event words
    read other than literally and (``insert="strict"``) inferred steps always — nothing said is dropped silently —
    then, ``with_feedback``, sketch tails and the feedback of :func:`feedback`."""
    always = (*unused_words(session), *reading_notes(session), *inferred_steps(session))
    if not with_feedback:
        return always
    return (*always, *sketch_tails(session), *feedback(session, time_limit, budget))
