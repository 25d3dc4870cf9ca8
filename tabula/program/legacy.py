"""The original system's program text format, as its oracles print it.

Per recording: a ``PROGRAM (i, main|branch)`` header; for the main recording ``init:`` and the
first visit; for a branch ``from:`` and its start point; a ``branch condition`` (the trigger)
and ``branch destination`` when there is one (always for a branch); then each first visit as
``waypoint:`` with its ``>> acts`` and, if it has a successor, ``goto >>``. A branch that rejoins an
earlier state prints, as the original does, the rejoined location as its last waypoint with an empty
``>> acts`` (its trace ends by moving there). The original has no returns of a branch to an earlier state,
no branch heard everywhere and no stops, so a return, a scope and stops are not printed (docs/program.md).
"""

from __future__ import annotations

from tabula.model import ActionCall, GroundAction, Speech
from tabula.model.names import shown
from tabula.model.program import Program, RecordingPart

__all__ = ["render_legacy"]


def _param(arg: Speech | str | None) -> str:
    if isinstance(arg, Speech):
        return f"Param:\nspeech: {arg.text}"  # shown through repr() in the list: escaped
    return f"Param:\n{arg}"


def _action(action: GroundAction | ActionCall, label: str = "ACTION") -> str:
    params = [_param(a) for a in action.args]  # type: ignore[arg-type]
    return f"{label}: {shown(action.action)} : {params!s}"


def _location(program: Program, state_id: str | None) -> str:
    return shown(program.state(state_id).location) if state_id else ""


def _recording(program: Program, part: RecordingPart) -> list[str]:
    lines = [f"PROGRAM ({part.index}, {part.kind})"]
    first = part.visits[0] if part.visits else part.rejoins
    if part.kind == "main":
        lines.append(f"init: {_location(program, first)}")
    else:
        lines.append(f"from: {shown(part.start)}")
    if part.trigger is not None:
        lines.append(f"branch condition: {_action(part.trigger, 'ACTION (trigger)')}")
    if part.trigger is not None or part.kind == "branch":
        lines.append(f"branch destination: {_location(program, first)}")
    successor = dict(zip(part.visits, part.visits[1:]))
    if part.visits:
        successor[part.visits[-1]] = part.loop_to or part.rejoins  # type: ignore[assignment]
    for state_id in part.visits:
        state = program.state(state_id)
        lines += ["", f"waypoint: {state.location}", "  >> acts " + " : ".join(_action(a) for a in state.actions)]
        if successor.get(state_id):
            lines.append(f"  goto >> {_location(program, successor[state_id])}")
    if part.rejoins:
        lines += ["", f"waypoint: {_location(program, part.rejoins)}", "  >> acts "]
    return lines


def render_legacy(program: Program) -> str:
    """The whole program in the original suite's text format, one block per recording."""
    return "".join("\n".join(_recording(program, part)) + "\n" for part in program.recordings)
