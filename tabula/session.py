"""The library's front door: a session holds a domain, a world and recordings, and keeps the
program synthesized from them up to date.

>>> from tabula.model.load import load_case
>>> from tabula.program.render import render_text
>>> session = Session.from_case(load_case("examples/groceries.json"))
>>> session.outcomes[0].result.cost.total
2
>>> print(render_text(session.program), end="")
main program (recording 0: "When I arrive, bring in the groceries.")
  on approach: go to groceries
  1. at groceries: grab(groceries) (inferred)
  2. at cabinets: put(groceries, cabinets)
  then, on approach: repeat from groceries

Recording *i* depends on the recordings before it (the world they changed, the states it can
attach to, the robot state and the world the program leaves there), so adding, removing or replacing a
recording re-synthesizes it and those after it; results of the recordings before it are kept. Each
recording's program is checked before it is kept (structure and precondition safety): a rejoin that would
make it unsafe is ruled out, and a recording with no safe program counts as infeasible. Spoken constraints are
program-wide: what any recording says binds every recording's synthesis, so a change in what the recordings say
re-synthesizes them all (docs/semantics.md, "Spoken constraints").
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path
from typing import Callable, Mapping, Sequence

from tabula.errors import InputError, SketchError
from tabula.model import Case, Constraint, Domain, Hints, Penalties, PolylineSketch, Recording, World
from tabula.model.case import MapRef
from tabula.model.names import RECORDING_LIMIT
from tabula.model.program import START, Program
from tabula.model.robot import is_unknown
from tabula.program.events import EventPlan, plan_events, starting_hints
from tabula.program.render import describe_event
from tabula.sketch import Waypoints, waypoints_from_regions
from tabula.synthesis import Backend, SynthesisResult, TraceProblem, build_problem, get_backend
from tabula.synthesis.automation import DEFAULT_INSERT, check_insert
from tabula.synthesis.provenance import step_marks
from tabula.synthesis.result import Status

__all__ = ["Outcome", "Session", "HintSource", "BLAME_NODES"]

HintSource = Callable[[str, Domain, World], Hints]
"""Turns an utterance into hints (the language front end, or a table in tests)."""

BLAME_NODES = 200_000
"""A* nodes for each re-solve that tells whether a spoken constraint is why a recording has no admissible trace."""


def _parse_with_language(utterance: str, domain: Domain, world: World, previous: str | None = None) -> Hints:
    """The language front end; a pronoun with no antecedent in ``utterance`` may point into ``previous``."""
    from tabula.language import parse_utterance

    return parse_utterance(utterance, domain, world, previous)


@dataclass(frozen=True)
class Outcome:
    """What synthesis made of one recording: its problem and result, the worlds before and after it, and
    the program with it folded in (None when it has no admissible trace, or no safe one).

    ``ruled_out`` says which rejoins or returns were ruled out because the program would not have been
    safe with them; ``unsafe`` says why no safe program exists when that is why the result is infeasible;
    ``liveness`` says which patrol constraint the whole program breaks, when that is why (the last recording)."""

    index: int
    recording: Recording
    hints: Hints
    waypoints: Waypoints
    problem: TraceProblem
    result: SynthesisResult
    world_before: World
    world_after: World
    program: Program | None = None
    plan: EventPlan = EventPlan()
    ruled_out: tuple[str, ...] = ()
    unsafe: str | None = None
    liveness: str | None = None

    @property
    def ok(self) -> bool:
        return self.result.ok and self.program is not None


class Session:
    """Domain + world + recordings -> program, re-synthesized incrementally.

    ``hints`` turns utterances into hints (default: :func:`tabula.language.parse_utterance`);
    ``backend`` names the synthesis backend; ``insert`` (``strict``, ``default``, ``liberal``) how much synthesis
    may insert that the utterance does not name (:mod:`tabula.synthesis.automation`).
    """

    def __init__(
        self,
        domain: Domain,
        world: World,
        penalties: Penalties | None = None,
        *,
        backend: str | Backend = "astar",
        hints: HintSource | None = None,
        map_ref: MapRef | None = None,
        time_limit: float | None = None,
        insert: str = DEFAULT_INSERT,
    ) -> None:
        self.domain = domain
        self.insert = check_insert(insert)
        self.initial_world = world
        self.penalties = penalties or Penalties()
        self.backend = get_backend(backend) if isinstance(backend, str) else backend
        self.hint_source = hints or _parse_with_language
        self.map_ref = map_ref
        self.bounds = None  # the occupancy map polyline sketches must stay on, if any
        self.time_limit = time_limit
        self._recordings: list[Recording] = []
        self._outcomes: list[Outcome] = []
        self._constraints: tuple[Constraint, ...] = ()
        self._sayers: dict[Constraint, int] = {}  # the first recording saying each constraint

    @classmethod
    def from_case(cls, case: Case, base_dir: str | Path | None = None, **options) -> "Session":
        """A session holding every recording of ``case``, synthesized in order.

        ``base_dir`` is where the case file lies (its map image is relative to it). When the case
        has a map or region polygons, its geometry is validated first (overlaps, regions or
        sketches off the map, sketches through avoided regions).
        """
        session = cls(case.domain, case.world, case.penalties, map_ref=case.map, **options)
        if case.map is not None or any(r.polygon is not None for r in case.world.regions):
            from tabula.sketch.geometry import validate_case_geometry

            session.bounds = validate_case_geometry(case, base_dir)
        for recording in case.recordings:
            session.add_recording(recording)
        return session

    # ------------------------------------------------------------ editing

    @property
    def recordings(self) -> tuple[Recording, ...]:
        return tuple(self._recordings)

    @property
    def outcomes(self) -> tuple[Outcome, ...]:
        """One outcome per recording synthesized so far (synthesis stops at an infeasible one)."""
        return tuple(self._outcomes)

    def add_recording(self, recording: Recording) -> Outcome | None:
        """Append a recording and synthesize it; its outcome, or None after an infeasible one.

        Bad input (a branch that starts nowhere in the program, say) raises and leaves the session as it was;
        so do :meth:`remove_recording` and :meth:`replace_recording`."""
        self._check_recording(recording)
        if len(self._recordings) >= RECORDING_LIMIT:
            raise InputError("recordings", len(self._recordings) + 1, f"at most {RECORDING_LIMIT} recordings")
        self._edit(len(self._recordings), lambda: self._recordings.append(recording))
        return self._outcomes[-1] if len(self._outcomes) == len(self._recordings) else None

    def remove_recording(self, index: int) -> None:
        """Drop recording ``index``; re-synthesize the ones after it."""
        self._check_index(index)
        self._edit(index, lambda: self._recordings.__delitem__(index))

    def replace_recording(self, index: int, recording: Recording) -> None:
        """Swap recording ``index`` for another; re-synthesize it and the ones after it."""
        self._check_index(index)
        self._check_recording(recording)
        self._edit(index, lambda: self._recordings.__setitem__(index, recording))

    def _edit(self, start: int, change: Callable[[], None]) -> None:
        """Apply ``change`` to the recordings and re-synthesize from ``start``; undo both if that raises."""
        recordings, outcomes = list(self._recordings), list(self._outcomes)
        constraints, sayers = self._constraints, self._sayers
        change()
        try:
            self._resynthesize(start)
        except Exception:
            self._recordings, self._outcomes = recordings, outcomes
            self._constraints, self._sayers = constraints, sayers
            raise

    @staticmethod
    def _check_recording(recording: Recording) -> None:
        if not isinstance(recording, Recording):
            raise InputError("recording", type(recording).__name__, "must be a tabula.model.Recording")

    def _check_index(self, index: int) -> None:
        if isinstance(index, bool) or not isinstance(index, int):
            raise InputError("recording", index, "a recording index must be a whole number")
        if not 0 <= index < len(self._recordings):
            raise InputError("recording", index, f"no such recording (there are {len(self._recordings)})")

    # ------------------------------------------------------------ results

    @property
    def world(self) -> World:
        """The world after every synthesized recording's changes."""
        return self._outcomes[-1].world_after if self._outcomes else self.initial_world

    @property
    def constraints(self) -> tuple[Constraint, ...]:
        """The spoken constraints every recording is synthesized under: all that the recordings say, in recording
        order (docs/semantics.md, "Spoken constraints")."""
        return self._constraints

    @property
    def failed(self) -> Outcome | None:
        """The first recording without an admissible trace, if any."""
        return next((o for o in self._outcomes if not o.ok), None)

    @property
    def program(self) -> Program | None:
        """The program of every recording up to the first that failed (None if the first failed).

        Each recording is folded in once, when it is synthesized, and the program checked (structure and
        precondition safety, docs/semantics.md "Program assembly")."""
        return next((o.program for o in reversed(self._outcomes) if o.ok), None)

    # ------------------------------------------------------------ synthesis

    def _resynthesize(self, start: int) -> None:
        """Synthesize from recording ``start`` on, under the constraints the recordings say: when they say other
        constraints than the set in use, from recording 0 again under the new set (after the first round the set
        only grows, so this ends). Then the whole program must keep the patrol constraints."""
        if self._outcomes and self._outcomes[-1].liveness is not None:
            start = min(start, len(self._outcomes) - 1)  # it failed only as the end of the whole program
        first = True
        while True:
            self._synthesize_from(start)
            said = self._said()
            if set(said) <= set(self._constraints) and (not first or set(said) == set(self._constraints)):
                break
            self._constraints = said if first else tuple(dict.fromkeys(self._constraints + said))
            start, first = 0, False
        self._check_liveness()

    def _synthesize_from(self, start: int) -> None:
        """Synthesize recordings ``start`` on, up to the first infeasible one, or up to one that says a constraint
        the set in use lacks."""
        del self._outcomes[start:]
        for index in range(start, len(self._recordings)):
            if self._outcomes and not self._outcomes[-1].ok:
                return
            outcome = self._synthesize(index)
            if outcome is None:
                return
            self._outcomes.append(outcome)

    def _said(self) -> tuple[Constraint, ...]:
        """Every constraint the recordings say, in order: from their hints, or, for those synthesis did not reach,
        parsed in the world as it is."""
        said: dict[Constraint, int] = {}
        for o in self._outcomes:
            for c in o.hints.constraints:
                said.setdefault(c, o.index)
        for index in range(len(self._outcomes), len(self._recordings)):
            for c in self._hints(index, self.world).constraints:
                said.setdefault(c, index)
        self._sayers = {**said, **{c: i for c, i in self._sayers.items() if c not in said}}
        return tuple(said)

    def _check_liveness(self) -> None:
        """The whole program keeps every patrol constraint, or its last recording has no admissible program."""
        if not any(c.kind == "patrol" for c in self._constraints) or len(self._outcomes) != len(self._recordings):
            return
        last = self._outcomes[-1] if self._outcomes else None
        if last is None or not last.ok:
            return
        from tabula.assembly import liveness_breach

        why = liveness_breach(last.program, self.domain, self._constraints, self.world)  # type: ignore[arg-type]
        if why is not None:
            self._outcomes[-1] = replace(last, result=_infeasible(last.result, why), program=None,
                                         world_after=last.world_before, unsafe=why, liveness=why)

    def _hints(self, index: int, world: World) -> Hints:
        """Recording ``index``'s hints; the default language front end also reads the previous recording's
        utterance, so that a pronoun may point into it (docs/language.md, "Pronouns")."""
        text = self._recordings[index].utterance
        if self.hint_source is _parse_with_language and index > 0:
            return _parse_with_language(text, self.domain, world, self._recordings[index - 1].utterance)
        return self.hint_source(text, self.domain, world)

    def _waypoints(self, index: int, recording: Recording, world: World) -> Waypoints:
        sketch = recording.sketch
        if isinstance(sketch, PolylineSketch):
            from tabula.sketch.geometry import polyline_regions

            regions = polyline_regions(sketch.points, world, field=f"recordings[{index}].sketch", bounds=self.bounds)
            return waypoints_from_regions(regions)
        return waypoints_from_regions(sketch.regions)

    def _synthesize(self, index: int) -> Outcome | None:
        """Synthesize recording ``index`` and fold it into the program (docs/semantics.md, "Program assembly");
        None when it says a constraint the set in use lacks (every recording is then synthesized again)."""
        recording = self._recordings[index]
        world = self.world
        hints = self._hints(index, world)
        if not set(hints.constraints) <= set(self._constraints):
            return None
        waypoints = self._waypoints(index, recording, world)
        if not (waypoints.points or hints.commands or hints.detached):
            raise SketchError(
                f"recordings[{index}].sketch", list(waypoints.drawn) or [waypoints.start],
                "nothing to do: the sketch has no waypoint after its start point and the utterance no command",
            )
        plan = plan_events(hints, main=self.program is None)
        draft = Outcome(index, recording, hints, waypoints, None, None, world, world, None, plan)  # type: ignore[arg-type]
        return self._fold_safely(draft)

    def _start(self, draft: Outcome) -> tuple[Mapping[str, object] | None, World, tuple[str, ...]]:
        """The robot state (before its trigger) and the world a recording plans in: where the program leaves
        them at the states its trigger is heard at (also returned); for the main recording, the initial state
        and the world."""
        from tabula.assembly import recording_start
        from tabula.program.fold import listening_states, source_state

        program = self.program
        if program is None:
            return None, draft.world_before, ()
        source = START if draft.plan.scope == "main" else \
            source_state(program, draft.waypoints.start, draft.index, draft.world_before)
        listening = listening_states(program, source, draft.plan.scope)
        found = recording_start(program, self.domain, draft.world_before, listening)
        return (found.state, found.world, listening) if found is not None else (None, draft.world_before, listening)

    def _check_sketch(self, draft: Outcome, world: World, been: Sequence[str]) -> None:
        """A sketch that itself goes against a constraint (into an avoided place, or against an order) is bad
        input: the spoken and the sketched intent disagree (docs/semantics.md, "Spoken constraints")."""
        from tabula.synthesis.constraints import sketch_conflict

        found = sketch_conflict(self._constraints, world, draft.waypoints.start, draft.waypoints.points, been)
        if found is None:
            return
        if found.constraint is None:
            raise SketchError(f"recordings[{draft.index}].sketch", found.region,
                              f"{found.describe()}, which the world marks avoid (a no-go zone)")
        c = found.constraint
        who = draft.index if c in draft.hints.constraints else self._sayers.get(c)
        said = "its utterance" if who == draft.index else f"recording {who}" if who is not None else "a recording"
        raise SketchError(f"recordings[{draft.index}].sketch", found.region, f"{found.describe()}, but {said} says "
                          f"{c.text!r} ({c.property}): the spoken and the sketched intent disagree")

    def _problem(self, draft: Outcome, program: Program | None, start: Mapping[str, object] | None, world: World,
                 been: Sequence[str], forbidden: frozenset[str], constraints: Sequence[Constraint]) -> TraceProblem:
        """The recording's trace problem, in ``world`` from ``start``, rejoins into ``forbidden`` states ruled out."""
        return build_problem(
            self.domain, world, draft.waypoints, starting_hints(draft.hints), self.penalties,
            rejoin=_locations(program), forbidden_rejoin=_locations(program, set(forbidden), complement=True),
            start_state=start, constraints=constraints, been_at=been, insert=self.insert,
        )

    def _blame(self, outcome: Outcome, build: Callable[[Sequence[Constraint]], TraceProblem]) -> Outcome:
        """An infeasible recording that the spoken constraints make infeasible says which: those without which it
        has an admissible trace (each alone, else all together), found by A* re-solves of :data:`BLAME_NODES`."""
        result, said = outcome.result, outcome.problem.constraints
        safety = [c for c in said if c.is_safety]
        if result.status is not Status.infeasible or not safety:
            return outcome
        from tabula.synthesis.backends.astar import AStarBackend

        def feasible(kept: Sequence[Constraint]) -> bool:
            return AStarBackend(node_limit=BLAME_NODES).solve(build(kept), time_limit=self.time_limit).ok

        blamed = [c for c in safety if feasible([x for x in said if x != c])]
        if not blamed and len(safety) > 1 and feasible([c for c in said if not c.is_safety]):
            blamed = safety
        if not blamed:
            return outcome
        named = "; ".join(f"{c.text!r} ({c.property})" for c in blamed)
        what = f"the spoken constraints {named} rule" if len(blamed) > 1 else f"the spoken constraint {named} rules"
        return replace(outcome, result=result.model_copy(update={"reason": f"{result.reason}; {what} out every trace"}))

    def _fold_safely(self, draft: Outcome) -> Outcome:
        """Solve and fold ``draft``'s recording; a rejoin or return that makes the program wrong (structure,
        precondition safety or a safety constraint) is ruled out and the recording solved (or only folded) again,
        until the program is right, no admissible trace is left, or nothing is left to rule out (infeasible: no
        safe program). A sketch that goes against a constraint raises first."""
        from tabula.assembly import been_at, program_problem
        from tabula.program.fold import attach

        program, plan, world = self.program, draft.plan, draft.world_before
        start, problem_world, listening = self._start(draft)
        been = been_at(program, problem_world, listening, [c.places[0] for c in self._constraints if c.kind == "order"])
        self._check_sketch(draft, problem_world, been)
        worlds = {**{o.index: o.problem.world for o in self._outcomes}, draft.index: problem_world}
        sketched = {**{o.index: tuple(o.waypoints.points) for o in self._outcomes},
                    draft.index: tuple(draft.waypoints.points)}
        forbidden: set[str] = set()
        ruled_out: list[str] = []
        outcome, solve = draft, True
        while True:
            if solve:
                build = partial(self._problem, draft, program, start, problem_world, been, frozenset(forbidden))
                problem = build(self._constraints)
                outcome = replace(draft, problem=problem, result=self.backend.solve(problem, time_limit=self.time_limit))
            outcome = replace(outcome, ruled_out=tuple(ruled_out))
            if not outcome.result.ok:
                return self._blame(_explain_unknown(outcome), build)
            folded = attach(
                program, self.domain.name, draft.index, draft.waypoints.start, outcome.result.trace, plan.trigger,
                self.domain.move_action, draft.recording.utterance, world=world, scope=plan.scope, rearm=plan.rearm,
                until=plan.until, forbidden=frozenset(forbidden),
                marks=step_marks(outcome.problem, outcome.result.trace),  # type: ignore[arg-type]
            )
            after = world.with_objects(outcome.result.created)
            wrong = program_problem(folded, self.domain, sketched, worlds, self._constraints, after)
            if wrong is None:
                return replace(outcome, world_after=after, program=folded.model_copy(update={"constraints": self._constraints}))
            part = folded.recordings[-1]
            joined = part.rejoins or part.returns_to
            if joined is None:
                again = plan.rearm and outcome.result.trace.loop_start is None  # type: ignore[union-attr]
                why = f"doing it again on {describe_event(plan.trigger)} ('whenever') would not be safe: " if again else ""
                return replace(outcome, result=_infeasible(outcome.result, f"no safe program: {why}{wrong}"), unsafe=wrong)
            forbidden.add(joined)
            solve = part.rejoins is not None  # a return is the fold's choice: the same trace, folded again
            ruled_out.append(f"{'rejoining' if part.rejoins else 'returning to'} {_state_name(folded, joined)} would "
                             f"not be safe ({wrong}); ruled out")


def _locations(program: Program | None, states: set[str] | None = None, complement: bool = False) -> tuple[str, ...]:
    """Locations of the program's states other than start; with ``complement``, those all of whose states
    are in ``states`` (no state there may be joined)."""
    if program is None:
        return ()
    visits = [s for s in program.states if s.id != START]
    locations = tuple(dict.fromkeys(s.location for s in visits))
    if not complement:
        return locations
    chosen = states or set()
    return tuple(loc for loc in locations if all(s.id in chosen for s in visits if s.location == loc))


def _explain_unknown(outcome: Outcome) -> Outcome:
    """An infeasible recording that starts with unknown values says so: it is often why (the item received on
    ``when_receive(_)`` is not known, so nothing can be done with it)."""
    result, problem = outcome.result, outcome.problem
    if result.status is not Status.infeasible:
        return outcome
    from_trigger = {i for i, value in problem.loop_effects if is_unknown(value)}
    notes = [f"{v.name} is unknown when the recording starts ("
             + (f"after {problem.trigger.describe()}" if i in from_trigger and problem.trigger is not None
                else "the program gets there in different robot states") + ")"
             for i, (v, value) in enumerate(zip(problem.domain.state, problem.initial_state)) if is_unknown(value)]
    if not notes:
        return outcome
    return replace(outcome, result=result.model_copy(update={"reason": f"{result.reason}; {'; '.join(notes)}"}))


def _state_name(program: Program, state_id: str) -> str:
    return f"{state_id} ({program.state(state_id).location})"


def _infeasible(result: SynthesisResult, reason: str) -> SynthesisResult:
    """The answer for a recording whose every admissible trace makes an unsafe program."""
    return result.model_copy(update={"status": Status.infeasible, "trace": None, "cost": None, "created": (),
                                     "reason": reason})
