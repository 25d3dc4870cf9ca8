"""Programs: the finite automaton a robot executes, assembled from the recordings' traces.

States are visits (a location with its actions) plus one ``start`` state where the robot is
before anything happens. A transition is unlabelled (the next step follows when the previous
one ends) or labelled with an event (a trigger such as ``when_approach`` or hearing speech).
Each recording keeps the part of the program it contributed, so the program can be printed
per recording (the original system's format) and recordings can be replaced. How the parts connect is
docs/semantics.md, "Program assembly".
"""

from __future__ import annotations

from functools import cached_property
from typing import Literal

from pydantic import Field, SerializerFunctionWrapHandler, StrictInt, model_serializer, model_validator

from tabula.errors import InputError

from tabula.model.case import Utterance
from tabula.model.domain import Frozen
from tabula.model.hints import ActionCall, Constraint
from tabula.model.names import Name
from tabula.model.trace import GroundAction

__all__ = ["ProgramState", "Transition", "RecordingPart", "Program", "START", "Scope", "Mark"]

START = "start"
"""Id of the state the robot is in before the program's first step."""


Scope = Literal["state", "main"]
"""Where a recording's trigger is heard: ``state``, at the state it hangs from; ``main``, at every state of
the main program (``start`` and the main recording's visits): "whenever I say stop, ..."."""


Mark = Literal["said", "inferred", "created"]
"""Where a step of a program comes from (docs/program.md, "Marks"): ``said`` — it matches a core command of the
utterance, covers an entity the utterance names, or is a move matching a sketched waypoint; ``inferred`` — the
synthesizer inserted it; ``created`` — it creates an object or place in the world."""


class ProgramState(Frozen):
    """A visit: the robot moves to ``location`` and performs ``actions`` in order.

    ``marks`` (one per action) and ``move_mark`` (the move into the state) say where each step comes from; a
    program written before marks existed, the start state and stops have none (``()`` and None).
    """

    id: Name
    location: Name
    actions: tuple[GroundAction, ...] = ()
    recording: StrictInt = Field(ge=-1)  # -1 for the start state
    marks: tuple[Mark, ...] = ()
    move_mark: Mark | None = None

    @model_validator(mode="after")
    def _aligned(self) -> "ProgramState":
        if self.marks and len(self.marks) != len(self.actions):
            raise InputError("marks", list(self.marks), f"one mark per action: {len(self.actions)} actions")
        return self


class Transition(Frozen):
    """A step from one state to the next, guarded by ``event`` when it has one."""

    source: Name
    target: Name
    event: ActionCall | None = None


class RecordingPart(Frozen):
    """What one recording contributed: its visits in order and how they connect."""

    index: StrictInt = Field(ge=0)
    kind: Literal["main", "branch"]
    start: Name  # the sketch's start point ("from")
    source: Name  # the state it hangs from
    trigger: ActionCall | None = None
    visits: tuple[Name, ...]  # state ids of its first visits, in trace order
    loop_to: Name | None = None  # state id its last visit goes on to: where the lasso closes (or, "whenever", v0)
    rejoins: Name | None = None  # state id of an earlier recording its last move enters
    returns_to: Name | None = None  # state id of an earlier recording at the place its last visit is
    utterance: Utterance = ""
    scope: Scope = "state"  # where its trigger is heard (see Scope)
    until: tuple[ActionCall, ...] = ()  # events that end its behaviour ("until I say stop"): each visit -> a stop
    stops: tuple[Name, ...] = ()  # state ids of its stops, one per visit and event in ``until`` (visit order)


class Program(Frozen):
    """A program automaton; :mod:`tabula.program` builds, renders and simulates it.

    ``constraints`` are the spoken constraints it was synthesized under (``tabula verify`` checks them); the
    JSON form leaves the field out when there are none."""

    domain: Name
    states: tuple[ProgramState, ...]
    transitions: tuple[Transition, ...]
    recordings: tuple[RecordingPart, ...]
    initial: Name = START
    constraints: tuple[Constraint, ...] = ()

    @model_serializer(mode="wrap")
    def _without_no_constraints(self, handler: SerializerFunctionWrapHandler) -> dict:
        """The dump of a program without constraints is what it was before programs carried them."""
        data = handler(self)
        if not self.constraints:
            data.pop("constraints", None)
        return data

    @model_validator(mode="after")
    def _consistent(self) -> "Program":
        """State ids are unique; the initial state and both ends of every transition exist."""
        ids: set[str] = set()
        for i, s in enumerate(self.states):
            if s.id in ids:
                raise InputError(f"states[{i}].id", s.id, "duplicate state id")
            ids.add(s.id)
        if self.initial not in ids:
            raise InputError("initial", self.initial, "no state has this id")
        for i, t in enumerate(self.transitions):
            for end in ("source", "target"):
                if getattr(t, end) not in ids:
                    raise InputError(f"transitions[{i}].{end}", getattr(t, end), "no state has this id")
        return self

    @cached_property
    def _by_id(self) -> dict[str, ProgramState]:
        return {s.id: s for s in self.states}

    @cached_property
    def _outgoing(self) -> dict[str, tuple[Transition, ...]]:
        out: dict[str, list[Transition]] = {}
        for t in self.transitions:
            out.setdefault(t.source, []).append(t)
        return {k: tuple(v) for k, v in out.items()}

    def state(self, state_id: str) -> ProgramState:
        """The state with this id (looked up in an index built once: large programs stay fast)."""
        found = self._by_id.get(state_id)
        if found is None:
            raise KeyError(state_id)
        return found

    def outgoing(self, state_id: str) -> tuple[Transition, ...]:
        return self._outgoing.get(state_id, ())
