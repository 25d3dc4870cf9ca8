"""Programs: the finite automaton a robot executes, assembled from the recordings' traces.

States are visits (a location with its actions) plus one ``start`` state where the robot is
before anything happens. A transition is unlabelled (the next step follows when the previous
one ends) or labelled with an event (a trigger such as ``when_approach`` or hearing speech).
Each recording keeps the part of the program it contributed, so the program can be printed
per recording (the original system's format) and recordings can be replaced. How the parts connect is
docs/semantics.md, "Program assembly".
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from tabula.model.domain import Frozen
from tabula.model.hints import ActionCall
from tabula.model.trace import GroundAction

__all__ = ["ProgramState", "Transition", "RecordingPart", "Program", "START", "Scope"]

START = "start"
"""Id of the state the robot is in before the program's first step."""


Scope = Literal["state", "main"]
"""Where a recording's trigger is heard: ``state``, at the state it hangs from; ``main``, at every state of
the main program (``start`` and the main recording's visits): "whenever I say stop, ..."."""


class ProgramState(Frozen):
    """A visit: the robot moves to ``location`` and performs ``actions`` in order."""

    id: str
    location: str
    actions: tuple[GroundAction, ...] = ()
    recording: int = Field(ge=-1)  # -1 for the start state


class Transition(Frozen):
    """A step from one state to the next, guarded by ``event`` when it has one."""

    source: str
    target: str
    event: ActionCall | None = None


class RecordingPart(Frozen):
    """What one recording contributed: its visits in order and how they connect."""

    index: int = Field(ge=0)
    kind: Literal["main", "branch"]
    start: str  # the sketch's start point ("from")
    source: str  # the state it hangs from
    trigger: ActionCall | None = None
    visits: tuple[str, ...]  # state ids of its first visits, in trace order
    loop_to: str | None = None  # state id its last visit goes on to: where the lasso closes (or, "whenever", v0)
    rejoins: str | None = None  # state id of an earlier recording its last move enters
    returns_to: str | None = None  # state id of an earlier recording at the place its last visit is
    utterance: str = ""
    scope: Scope = "state"  # where its trigger is heard (see Scope)
    until: tuple[ActionCall, ...] = ()  # events that end its behaviour ("until I say stop"): each visit -> a stop
    stops: tuple[str, ...] = ()  # state ids of its stops, one per visit and event in ``until`` (visit order)


class Program(Frozen):
    """A program automaton; :mod:`tabula.program` builds, renders and simulates it."""

    domain: str
    states: tuple[ProgramState, ...]
    transitions: tuple[Transition, ...]
    recordings: tuple[RecordingPart, ...]
    initial: str = START

    def state(self, state_id: str) -> ProgramState:
        for s in self.states:
            if s.id == state_id:
                return s
        raise KeyError(state_id)

    def outgoing(self, state_id: str) -> tuple[Transition, ...]:
        return tuple(t for t in self.transitions if t.source == state_id)
