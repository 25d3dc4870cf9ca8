"""The program's visits as numbered steps, and the phrases the picture uses to describe them."""

from __future__ import annotations

from dataclasses import dataclass

from tabula.model import Speech
from tabula.model.program import START, Program
from tabula.program.render import describe_action, describe_event, marked

__all__ = ["Step", "steps", "event_phrase", "actions_text", "marked_actions_text", "objects_text", "short"]


@dataclass(frozen=True)
class Step:
    """A program state drawn as a numbered circle: step ``number`` at ``location``, from ``recording``."""

    number: int
    state: str
    recording: int
    location: str
    actions: tuple
    marks: tuple = ()  # one per action: said, inferred or created (docs/program.md, "Marks")
    move_mark: str | None = None


def steps(program: Program | None) -> list[Step]:
    """The program's states but the start, numbered from 1 in program order."""
    if program is None:
        return []
    visits = (s for s in program.states if s.id != START)
    return [Step(n, s.id, s.recording, s.location, s.actions, s.marks, s.move_mark) for n, s in enumerate(visits, 1)]


def event_phrase(trigger) -> str:
    """How a program event reads in a sentence: "someone approaches", 'it hears “yes”'."""
    if trigger is None:
        return ""
    if trigger.args and all(isinstance(a, Speech) for a in trigger.args):
        return "it hears " + " ".join(f"“{a.text}”" for a in trigger.args)
    if trigger.action == "when_approach":
        return "someone approaches"
    return describe_event(trigger)


def actions_text(step: Step) -> str:
    """The step's actions, ``grab(toy); put(toy, chest)``."""
    return "; ".join(describe_action(a) for a in step.actions)


def marked_actions_text(step: Step) -> str:
    """The step's actions with the marks of those not said, ``grab(toy) (inferred); put(toy, chest)``."""
    marks = step.marks or (None,) * len(step.actions)
    return "; ".join(marked(describe_action(a), m) for a, m in zip(step.actions, marks))


def short(text: str, limit: int) -> str:
    """``text`` cut to ``limit`` characters, with an ellipsis when cut."""
    return text if len(text) <= limit else text[: limit - 1] + "…"


def objects_text(objects, limit: int = 60) -> str:
    """A region's objects, nested ones in brackets; objects synthesis created are marked "(new)"."""
    def one(o) -> str:
        name = o.name + (" (new)" if o.placed_by == "synthesis" else "")
        return f"{name} [{', '.join(one(c) for c in o.objects)}]" if o.objects else name

    return short(", ".join(one(o) for o in objects), limit)
