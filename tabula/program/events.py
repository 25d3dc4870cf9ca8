"""What a recording's event clauses mean for its part of the program: the event it starts on, where that
event is heard, and the events that end it (docs/semantics.md, "Program assembly").

The word opening an event clause (``Clause.opener``) decides:

* ``when``, ``if``, ``once``, ``as soon as``, ``after`` (or no opener): the recording starts when the event
  happens, heard at the state it hangs from;
* ``whenever`` (or ``every time``, ``each time``): the same, and the event is heard again and again: a branch
  listens at every state of the main program; the main recording waits for it again each time it is done;
* ``until``: the event ends the recording's behaviour: at each of its visits, the event leads to a stop;
* ``unless``: read as ``until`` — the robot does what the recording says and stops when the event happens
  (a program cannot wait for an event *not* to happen); a note says so;
* ``before``: the robot cannot act ahead of an event, so it acts when the event happens; a note says so.
"""

from __future__ import annotations

from dataclasses import dataclass

from tabula.model import ActionCall, Hints
from tabula.model.program import Scope
from tabula.program.render import describe_event

__all__ = ["EventPlan", "plan_events", "starting_hints", "ENDING", "REARMING", "describe_opener"]

ENDING = frozenset({"until", "unless"})
"""Openers whose event ends the behaviour instead of starting it."""


@dataclass(frozen=True)
class EventPlan:
    """How a recording's events shape its part: ``trigger`` starts it, heard where ``scope`` says; ``rearm``
    (a main recording opened with ``whenever``) makes it wait for the trigger again when done; each event of
    ``until`` ends it; ``notes`` say how an opener was read when the program cannot say it literally."""

    trigger: ActionCall | None = None
    scope: Scope = "state"
    rearm: bool = False
    until: tuple[ActionCall, ...] = ()
    notes: tuple[str, ...] = ()


REARMING = frozenset({"whenever", "every time", "each time"})
"""Openers whose event is heard again and again."""


def describe_opener(opener: str | None) -> str | None:
    """The opener in normal form: lower case, blanks collapsed (None stays None)."""
    return " ".join(opener.lower().split()) if opener else None


def plan_events(hints: Hints, main: bool) -> EventPlan:
    """The event plan of a recording's hints; ``main`` for the first recording."""
    trigger = None
    whenever = False
    until: list[ActionCall] = []
    notes: list[str] = []
    for clause in hints.clauses:
        if clause.kind != "event" or clause.trigger is None:
            continue
        opener = describe_opener(clause.opener)
        if opener in ENDING:
            if clause.trigger not in until:
                until.append(clause.trigger)
            if opener == "unless":
                notes.append(f"{clause.text!r} is read as 'until': the robot does what the recording says and "
                             f"stops on {describe_event(clause.trigger)} (a program cannot wait for an event not to "
                             f"happen)")
            continue
        if trigger is not None:
            continue
        trigger = clause.trigger
        whenever = opener in REARMING
        if opener == "before":
            notes.append(f"{clause.text!r}: the robot cannot act before an event; it acts on "
                         f"{describe_event(clause.trigger)} instead")
    scope: Scope = "main" if whenever and not main else "state"
    return EventPlan(trigger, scope, whenever and main, tuple(until), tuple(notes))


def starting_hints(hints: Hints) -> Hints:
    """The hints as the trace problem sees them: an event that ends the behaviour (``until``, ``unless``) is
    no trigger of the recording, so its clause keeps no trigger."""
    clauses = tuple(c.model_copy(update={"trigger": None}) if c.kind == "event" and describe_opener(c.opener) in ENDING
                    else c for c in hints.clauses)
    return hints.model_copy(update={"clauses": clauses})
