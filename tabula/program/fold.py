"""Folding traces into program states and attaching recordings as branches (docs/semantics.md, "Program
assembly")."""

from __future__ import annotations

from typing import AbstractSet, Sequence

from tabula.errors import InputError
from tabula.model import ActionCall, GroundAction, Trace, World
from tabula.model.program import START, Program, ProgramState, RecordingPart, Scope, Transition
from tabula.synthesis.provenance import VisitMarks

__all__ = ["Visit", "first_visits", "attach", "source_state", "main_states", "listening_states"]

Visit = tuple[str, tuple[GroundAction, ...]]


def first_visits(trace: Trace, move_action: str) -> list[Visit]:
    """The first visits of a trace as (location, actions); replays and a final rejoin are dropped."""
    visits: list[tuple[str, list[GroundAction]]] = []
    for a in trace.actions:
        if a.action == move_action:
            visits.append((a.args[0], []))  # type: ignore[arg-type]
        else:
            visits[-1][1].append(a)
    return [(loc, tuple(acts)) for loc, acts in visits[: trace.first_visits]]


def source_state(program: Program | None, start: str, index: int, world: World | None) -> str:
    """The existing state an attached recording hangs from: the earliest state at its start point,
    else the earliest state inside it (a sketch starts in the entrance, the state is at the person there)."""
    if program is None:
        return START
    visits = [s for s in program.states if s.id != START]
    for state in visits:
        if state.location == start:
            return state.id
    if world is not None and start in world:
        for state in visits:
            if state.location in world and world.is_inside(state.location, start):
                return state.id
    if start == program.state(START).location:
        return START
    known = sorted({s.location for s in program.states if s.id != START})
    raise InputError(
        f"recordings[{index}].sketch[0]", start,
        f"an attached recording must start at a location of the program so far ({', '.join(known)})",
    )


def main_states(program: Program) -> tuple[str, ...]:
    """The states of the main program: ``start`` and the main recording's visits."""
    main = program.recordings[0].visits if program.recordings else ()
    return (START, *main)


def listening_states(program: Program | None, source: str, scope: Scope) -> tuple[str, ...]:
    """The states at which a recording's trigger is heard: its source, or every state of the main program."""
    if program is None or scope == "state":
        return (source,)
    return main_states(program)


def _joined(program: Program | None, trace: Trace, visits: list[Visit], forbidden: AbstractSet[str]) -> tuple:
    """(rejoins, returns_to): the earlier state a branch's last move enters, or the earlier state with no
    actions at the place its last visit is; states in ``forbidden`` are never joined."""
    if program is None:
        return None, None
    earlier = [s for s in program.states if s.id != START and s.id not in forbidden]
    if trace.rejoins:
        target = trace.actions[-1].args[0]
        rejoins = next((s.id for s in earlier if s.location == target), None)
        if rejoins is None:
            raise InputError("trace", target, "the trace rejoins a place no admissible earlier state has")
        return rejoins, None
    if trace.loop_start is None and visits:
        return None, next((s.id for s in earlier if s.location == visits[-1][0] and not s.actions), None)
    return None, None


def _stops(index: int, ids: Sequence[str], locations: Sequence[str], until: Sequence[ActionCall]):
    """One stop per visit when events end the recording: (stop states, transitions visit -> stop)."""
    if not until:
        return [], []
    states = [ProgramState(id=f"r{index}s{k}", location=loc, recording=index) for k, loc in enumerate(locations)]
    moves = [Transition(source=v, target=s.id, event=e) for v, s in zip(ids, states) for e in until]
    return states, moves


def attach(
    program: Program | None,
    domain: str,
    index: int,
    start: str,
    trace: Trace,
    trigger: ActionCall | None,
    move_action: str,
    utterance: str = "",
    world: World | None = None,
    *,
    scope: Scope = "state",
    rearm: bool = False,
    until: Sequence[ActionCall] = (),
    forbidden: AbstractSet[str] = frozenset(),
    marks: Sequence[VisitMarks] = (),
) -> Program:
    """The program with one more recording: the main one (``program`` None) or a branch.

    ``scope`` says where the trigger is heard (a ``whenever`` branch: at every state of the main program);
    ``rearm`` makes a main recording that ends wait for its trigger again; each event of ``until`` leads
    from each visit to a stop. A loop waits for the trigger at the top of every round. A branch whose trace
    moves into an earlier state at the end rejoins it; one that ends, without a loop, where an earlier state
    with no actions is returns to it. States in ``forbidden`` are neither rejoined nor returned to. ``marks``
    (one per first visit, :func:`tabula.synthesis.provenance.step_marks`) are stored on the states.
    """
    states = list(program.states) if program else [ProgramState(id=START, location=start, recording=-1)]
    transitions = list(program.transitions) if program else []
    source = START if program is not None and scope == "main" else source_state(program, start, index, world)
    visits = first_visits(trace, move_action)
    ids = [f"r{index}v{i}" for i in range(len(visits))]
    for k, (state_id, (location, actions)) in enumerate(zip(ids, visits)):
        marked = {"marks": marks[k].actions, "move_mark": marks[k].move} if k < len(marks) else {}
        states.append(ProgramState(id=state_id, location=location, actions=actions, recording=index, **marked))
    loop_to = ids[trace.loop_start] if trace.loop_start is not None else None
    rejoins, returns_to = _joined(program, trace, visits, forbidden)
    if rearm and trigger is not None and loop_to is None and ids:
        loop_to = ids[0]
    after = rejoins or returns_to or loop_to
    first = ids[0] if ids else after
    for state_id in listening_states(program, source, scope):
        transitions.append(Transition(source=state_id, target=first, event=trigger))  # type: ignore[arg-type]
    chain = [*ids, *([after] if after else [])]
    for a, b in zip(chain, chain[1:]):
        transitions.append(Transition(source=a, target=b, event=trigger if b == loop_to and a == ids[-1] else None))
    stop_states, stop_moves = _stops(index, ids, [loc for loc, _ in visits], until)
    states.extend(stop_states)
    transitions.extend(stop_moves)
    part = RecordingPart(
        index=index, kind="main" if program is None else "branch", start=start, source=source, trigger=trigger,
        visits=tuple(ids), loop_to=loop_to, rejoins=rejoins, returns_to=returns_to, utterance=utterance,
        scope="state" if program is None else scope, until=tuple(until), stops=tuple(s.id for s in stop_states),
    )
    parts = (program.recordings if program else ()) + (part,)
    return Program(domain=domain, states=tuple(states), transitions=tuple(transitions), recordings=parts)
