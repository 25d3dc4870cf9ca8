"""Folding traces into program states and attaching recordings as branches."""

from __future__ import annotations

from tabula.errors import InputError
from tabula.model import ActionCall, GroundAction, Trace, World
from tabula.model.program import START, Program, ProgramState, RecordingPart, Transition

__all__ = ["Visit", "first_visits", "attach"]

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


def _source_state(program: Program | None, start: str, index: int, world: World | None) -> str:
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
) -> Program:
    """The program with one more recording: the main one (``program`` None) or a branch.

    A branch that ends, without a loop, at the location of an earlier recording's state that does
    nothing but wait returns to that state (a warning given, the robot waits in the aisle again);
    one whose trace moves into an earlier state at the end rejoins it.
    """
    states = list(program.states) if program else [ProgramState(id=START, location=start, recording=-1)]
    transitions = list(program.transitions) if program else []
    source = _source_state(program, start, index, world)
    visits = first_visits(trace, move_action)
    ids = [f"r{index}v{i}" for i in range(len(visits))]
    for state_id, (location, actions) in zip(ids, visits):
        states.append(ProgramState(id=state_id, location=location, actions=actions, recording=index))
    loop_to = ids[trace.loop_start] if trace.loop_start is not None else None
    rejoins = None
    if trace.rejoins and program is not None:
        target = trace.actions[-1].args[0]
        rejoins = next(s.id for s in program.states if s.location == target and s.id != START)
    returns_to = None
    if program is not None and loop_to is None and rejoins is None and visits:
        returns_to = next(
            (s.id for s in program.states if s.location == visits[-1][0] and s.id != START and not s.actions), None
        )
    after = rejoins or returns_to or loop_to
    chain = [source, *ids, *([after] if after else [])]
    transitions.extend(
        Transition(source=a, target=b, event=trigger if i == 0 else None) for i, (a, b) in enumerate(zip(chain, chain[1:]))
    )
    part = RecordingPart(
        index=index, kind="main" if program is None else "branch", start=start, source=source, trigger=trigger,
        visits=tuple(ids), loop_to=loop_to, rejoins=rejoins, returns_to=returns_to, utterance=utterance,
    )
    parts = (program.recordings if program else ()) + (part,)
    return Program(domain=domain, states=tuple(states), transitions=tuple(transitions), recordings=parts)
