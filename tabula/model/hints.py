"""Hints: what an utterance contributes to synthesis (docs/semantics.md, "Recordings and hints").

An argument of a hinted action is an entity name, a piece of speech, or a :class:`Hole` the
synthesizer fills from the world. Arguments are positional, aligned with the action's parameters.
"""

from __future__ import annotations

from typing import Any, Literal, Union

from pydantic import Field, ValidationInfo, model_validator

from tabula.model.domain import Domain, Frozen

__all__ = [
    "Hole", "Speech", "Argument", "ActionCall", "CommandHint", "Constraint", "UnusedWord", "UNUSED_REASONS",
    "ENDING_OPENERS", "Clause", "Hints", "event_token",
]


class Hole(Frozen):
    """An argument left out ("put them away"): any entity of ``category`` may fill it."""

    kind: Literal["hole"] = "hole"
    category: str


class Speech(Frozen):
    """Verbatim speech taken from the utterance ("say hello" -> ``Speech(text="hello")``)."""

    kind: Literal["speech"] = "speech"
    text: str


Argument = Union[Hole, Speech, str]
"""An argument of a hinted action: a hole, speech, or an entity name."""


class ActionCall(Frozen):
    """An action with (possibly partial) arguments, one per parameter of its schema."""

    action: str
    args: tuple[Argument, ...] = ()

    @model_validator(mode="before")
    @classmethod
    def _documented_form(cls, data: Any, info: ValidationInfo) -> Any:
        """With a domain in the validation context, also read the form :meth:`as_json` writes
        (arguments by parameter name; null is a hole, speech is its text)."""
        domain = (info.context or {}).get("domain")
        if domain is None or not isinstance(data, dict) or not isinstance(data.get("args"), dict):
            return data
        schema = domain.action(data.get("action", ""))
        given = data["args"]
        args = [Hole(category=p.category) if given.get(p.name) is None
                else Speech(text=str(given[p.name])) if p.is_speech else str(given[p.name]) for p in schema.params]
        return {"action": schema.name, "args": tuple(args)}

    @property
    def holes(self) -> tuple[int, ...]:
        return tuple(i for i, a in enumerate(self.args) if isinstance(a, Hole))

    def describe(self) -> str:
        """Readable form: ``put(groceries, _)``."""

        def show(a: Argument) -> str:
            if isinstance(a, Hole):
                return "_"
            if isinstance(a, Speech):
                return repr(a.text)
            return a

        return f"{self.action}({', '.join(show(a) for a in self.args)})"

    def as_json(self, domain: Domain) -> dict:
        """``{"action": NAME, "args": {PARAM: VALUE|null}}``: null is a hole, speech is its text."""
        schema = domain.action(self.action)

        def value(a: Argument) -> str | None:
            if isinstance(a, Hole):
                return None
            if isinstance(a, Speech):
                return a.text
            return a

        return {"action": self.action, "args": {p.name: value(a) for p, a in zip(schema.params, self.args)}}


class CommandHint(Frozen):
    """A core command: one of ``alternatives`` must occur in the trace (in hint order)."""

    alternatives: tuple[ActionCall, ...] = Field(min_length=1)


class Constraint(Frozen):
    """Something the person said must hold on every run, whatever the sketch says.

    ``kind`` is ``avoid`` (never be at any of ``places``), ``order`` (never at ``places[1]`` before
    having been at ``places[0]``), ``patrol`` (keep coming back to each of ``places``) or ``forbid``
    (never do ``action``: "don't pick up the toy"; its holes match any argument). ``text`` holds the
    words it came from. :attr:`property` is the same as a property of ``docs/verify.md``; avoid, order
    and forbid are safety constraints (synthesis treats them as hard), patrol is a liveness one (verified).
    """

    kind: Literal["avoid", "order", "patrol", "forbid"]
    places: tuple[str, ...] = ()
    text: str = ""
    action: ActionCall | None = None
    until: tuple[ActionCall, ...] = ()
    """Patrol only: the events that end it ("patrol the hallway until I say stop"); it must hold on every run
    that hears none of them."""

    @model_validator(mode="after")
    def _shape(self) -> "Constraint":
        """avoid and patrol name places, order exactly two, forbid an action (and no places)."""
        if self.kind == "forbid":
            if self.action is None or self.places:
                raise ValueError("a forbid constraint names an action and no places")
        elif not self.places or self.action is not None:
            raise ValueError(f"an {self.kind} constraint names places and no action")
        elif self.kind == "order" and len(self.places) != 2:
            raise ValueError("an order constraint names exactly two places: first, then")
        if self.until and self.kind != "patrol":
            raise ValueError("only a patrol constraint ends on an event")
        return self

    @property
    def is_safety(self) -> bool:
        return self.kind != "patrol"

    @property
    def property(self) -> str:
        """The constraint in the property language: ``always !at(kitchen)``."""
        if self.kind == "avoid":
            return " & ".join(f"always !at({p})" for p in self.places)
        if self.kind == "order":
            first, then = self.places[0], self.places[1]
            return f"(!at({then}) until at({first})) | always !at({then})"
        if self.kind == "forbid":
            return f"always !{_atom(self.action)}"  # type: ignore[arg-type]
        keep = " & ".join(f"always eventually at({p})" for p in self.places)
        if not self.until:
            return keep
        keep = f"({keep})" if len(self.places) > 1 else keep
        return " | ".join((keep, *(f"eventually event({event_token(e)})" for e in self.until)))

    def as_json(self, domain: Domain) -> dict:
        """``{"kind", "places", "text", "property"}`` (and ``"action"`` for forbid, ``"until"`` for a patrol that
        ends on an event: its event tokens)."""
        data: dict[str, Any] = {"kind": self.kind, "places": list(self.places), "text": self.text, "property": self.property}
        if self.action is not None:
            data["action"] = self.action.as_json(domain)
        if self.until:
            data["until"] = [event_token(e) for e in self.until]
        return data


def event_token(event: ActionCall) -> str:
    """The script token of an event: ``approach``, ``hear:yes``, ``receive:groceries`` (docs/verify.md)."""
    if event.args and all(isinstance(a, Speech) for a in event.args):
        return "hear:" + " ".join(a.text for a in event.args)  # type: ignore[union-attr]
    name = event.action.removeprefix("when_")
    if not event.args:
        return name
    return name + ":" + ":".join("_" if isinstance(a, Hole) else a for a in event.args)  # type: ignore[misc]


def _atom(call: ActionCall) -> str:
    """An action as a property atom: ``grab(toy)``, ``put(_, chest)``, ``say("hello")`` (``grab`` alone: no args)."""
    if not call.args:
        return call.action

    def show(a: Argument) -> str:
        if isinstance(a, Hole):
            return "_"
        if isinstance(a, Speech):
            text = a.text.replace('"', "")  # the property language has no escapes: quotes inside speech are dropped
            return f'"{text}"'
        return a

    return f"{call.action}({', '.join(show(a) for a in call.args)})"


UNUSED_REASONS = {
    "verb": "matched no action",
    "object": "is no object of the world or the catalog",
    "place": "is no place of the world or the catalog",
    "word": "was not used",
}
"""What an unused word of each kind means, unless the word carries its own ``reason``."""


class UnusedWord(Frozen):
    """A content word that ended up in no command, argument, trigger or constraint (never silent).

    ``kind`` says what the parser took it for; ``suggestions`` are world or catalog names (or, for a
    verb, lemmas) it may have meant ("printot" -> printout), best first. ``reason`` replaces the
    kind's usual explanation (:data:`UNUSED_REASONS`) when the word was left out for another reason
    ("negated, and names no action").
    """

    word: str
    kind: Literal["verb", "object", "place", "word"] = "word"
    suggestions: tuple[str, ...] = ()
    reason: str = ""

    def describe(self) -> str:
        """``'printot' is no object of the world or the catalog (did you mean printout?)``."""
        text = f"{self.word!r} {self.reason or UNUSED_REASONS[self.kind]}"
        if self.suggestions:
            text += f" (did you mean {', '.join(self.suggestions)}?)"
        return text

    def as_json(self) -> dict:
        return {"word": self.word, "kind": self.kind, "suggestions": list(self.suggestions),
                **({"reason": self.reason} if self.reason else {})}


ENDING_OPENERS = frozenset({"until", "unless"})
"""Openers whose event ends or cancels a behaviour rather than starting one: never the branch condition."""


class Clause(Frozen):
    """One clause of an utterance and what it contributes.

    ``opener`` is the word (or words) that opens an event clause, lower case: ``when``, ``whenever``,
    ``if``, ``once``, ``as soon as``, ``as long as``, ``after``, ``before``, ``until``, ``unless``.
    It decides what the trigger means: ``until`` ends the behaviour of the other clauses, ``unless``
    negates its condition, ``whenever`` re-arms (docs/language.md, "Event words").
    """

    text: str
    kind: Literal["command", "event"]
    commands: tuple[CommandHint, ...] = ()
    detached: tuple[str, ...] = ()
    trigger: ActionCall | None = None
    opener: str | None = None
    constraints: tuple[Constraint, ...] = ()
    unused: tuple[UnusedWord, ...] = ()

    def as_json(self, domain: Domain) -> dict:
        """The clause in the documented JSON form (docs/language.md, "JSON")."""
        data: dict[str, Any] = {
            "text": self.text,
            "kind": self.kind,
            "commands": [{"alternatives": [a.as_json(domain) for a in h.alternatives]} for h in self.commands],
            "detached": list(self.detached),
        }
        if self.kind == "event":
            data["opener"] = self.opener
        if self.trigger is not None:
            data["trigger"] = self.trigger.as_json(domain)
        data["constraints"] = [c.as_json(domain) for c in self.constraints]
        data["unused"] = [w.as_json() for w in self.unused]
        return data


class Hints(Frozen):
    """The parse of one utterance: its clauses in order."""

    clauses: tuple[Clause, ...] = ()

    @property
    def commands(self) -> tuple[CommandHint, ...]:
        """Core commands of the command clauses, in utterance order."""
        return tuple(c for clause in self.clauses if clause.kind == "command" for c in clause.commands)

    @property
    def detached(self) -> tuple[str, ...]:
        """Detached entities of all clauses (event clauses included), first occurrence first."""
        return tuple(dict.fromkeys(e for clause in self.clauses for e in clause.detached))

    @property
    def constraints(self) -> tuple[Constraint, ...]:
        """Constraints of all clauses, in utterance order, duplicates dropped."""
        return tuple(dict.fromkeys(c for clause in self.clauses for c in clause.constraints))

    @property
    def unused(self) -> tuple[UnusedWord, ...]:
        """Words of all clauses that nothing used, in utterance order."""
        return tuple(w for clause in self.clauses for w in clause.unused)

    @property
    def trigger(self) -> ActionCall | None:
        """The trigger of the first event clause that has one, ``until`` and ``unless`` clauses skipped:
        the recording's branch condition (an ``until`` event ends a behaviour, it does not start one)."""
        for clause in self.clauses:
            if clause.kind == "event" and clause.trigger is not None and clause.opener not in ENDING_OPENERS:
                return clause.trigger
        return None

    @property
    def events(self) -> tuple[tuple[str | None, ActionCall], ...]:
        """``(opener, trigger)`` of every event clause with a trigger, in utterance order (until/unless included)."""
        return tuple((c.opener, c.trigger) for c in self.clauses if c.kind == "event" and c.trigger is not None)

    def as_json(self, domain: Domain) -> dict:
        """The documented JSON form printed by ``tabula parse --format json``."""
        return {"clauses": [c.as_json(domain) for c in self.clauses]}
