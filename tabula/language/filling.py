"""Filling an action's parameters from a span's entities, speech and pronouns.

Each parameter takes the first unused entity of its category, else a pronoun of the span that resolves
to exactly one earlier entity of that category (:mod:`tabula.language.pronouns`), else a **hole** of
that category. A speech parameter takes the verb's speech; an action needing speech when there is none
is dropped (speech is never invented). Of the filled actions, those using the most of what was said
(entities plus speech) are kept, in domain order; of those, the ones leaving fewer holes of an abstract category.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Sequence

from tabula.model.domain import ActionSchema, Domain
from tabula.model.hints import ActionCall, Argument, Hole, Speech
from tabula.language.entities import EntityMatch
from tabula.language.pronouns import Pronouns

__all__ = ["Filled", "fill", "best_filled", "substitute", "substitute_pair"]


@dataclass(frozen=True)
class Filled:
    """One alternative: the call, the entity (or resolved pronoun) of each parameter, and how much it uses."""

    call: ActionCall
    slots: tuple[EntityMatch | None, ...]
    score: int

    @property
    def used(self) -> tuple[EntityMatch, ...]:
        return tuple(e for e in self.slots if e is not None)


def fill(action: ActionSchema, entities: Sequence[EntityMatch], speech: str | None,
         pronouns: Pronouns | None = None) -> Filled | None:
    """``action`` with each parameter given an entity, a resolved pronoun, the speech, or a hole."""
    args: list[Argument] = []
    slots: list[EntityMatch | None] = []
    for param in action.params:
        if param.is_speech:
            if speech is None:
                return None
            args.append(Speech(text=speech))
            slots.append(None)
            continue
        taken = [e for e in slots if e is not None]
        entity = next((e for e in entities if e not in taken and param.category in e.categories), None)
        if entity is None and pronouns is not None:
            entity = pronouns.resolve(param.category, frozenset(e.start for e in taken))
        args.append(Hole(category=param.category) if entity is None else entity.name)
        slots.append(entity)
    score = sum(e is not None for e in slots) + sum(isinstance(a, Speech) for a in args)
    return Filled(ActionCall(action=action.name, args=tuple(args)), tuple(slots), score)


def best_filled(domain: Domain, actions: Sequence[str], entities: Sequence[EntityMatch], speech: str | None,
                pronouns: Pronouns | None = None) -> list[Filled]:
    """The actions filled with the span's entities and speech; those using the most are kept."""
    filled = [f for f in (fill(domain.action(a), entities, speech, pronouns) for a in actions) if f is not None]
    best = max((f.score for f in filled), default=0)
    kept = [f for f in filled if f.score == best]
    fewest = min((_untold(domain, f) for f in kept), default=0)
    return [f for f in kept if _untold(domain, f) == fewest]


def _untold(domain: Domain, filled: Filled) -> int:
    """Holes of an abstract category (a story nobody named): of equally full alternatives, those with fewer win
    ("tell the visitor hello" says hello rather than tell the visitor an unnamed story)."""
    return sum(isinstance(a, Hole) and domain.is_abstract(a.category) for a in filled.call.args)


def substitute(domain: Domain, filled: Filled, other: EntityMatch) -> ActionCall | None:
    """``filled`` with ``other`` in place of the latest earlier entity whose parameter ``other`` fits."""
    found = _substituted(domain, filled, other)
    return found.call if found is not None else None


def substitute_pair(domain: Domain, filled: Filled, other: EntityMatch, own: Sequence[EntityMatch]) -> ActionCall | None:
    """:func:`substitute` for ``other``, then each of ``own`` (the entities said after ``other``, before the next
    coordinated one) in place of the earlier entity it fits: "put X in A and Y in B" -> ``put(Y, B)``."""
    found = _substituted(domain, filled, other)
    if found is None:
        return None
    for entity in own:
        found = _substituted(domain, found, entity, exclude=other) or _into_hole(domain, found, entity) or found
    return found.call


def _into_hole(domain: Domain, filled: Filled, entity: EntityMatch) -> Filled | None:
    """``filled`` with ``entity`` in its first hole whose parameter it fits ("put X in the fridge and Y in B":
    Y's copy of the command, whose place was left a hole, gets B)."""
    schema = domain.action(filled.call.action)
    for n, (param, arg) in enumerate(zip(schema.params, filled.call.args)):
        if isinstance(arg, Hole) and not param.is_speech and param.category in entity.categories:
            return _placed(filled, n, entity)
    return None


def _substituted(domain: Domain, filled: Filled, other: EntityMatch, exclude: EntityMatch | None = None) -> Filled | None:
    """``filled`` with ``other`` in the slot of the latest earlier entity (not ``exclude``) whose parameter it fits."""
    schema = domain.action(filled.call.action)
    best: int | None = None
    for n, (param, slot) in enumerate(zip(schema.params, filled.slots)):
        if slot is not None and slot != exclude and slot.start < other.start and param.category in other.categories:
            if best is None or slot.start > filled.slots[best].start:  # type: ignore[union-attr]
                best = n
    return None if best is None else _placed(filled, best, other)


def _placed(filled: Filled, n: int, entity: EntityMatch) -> Filled:
    """``filled`` with ``entity`` as its ``n``-th argument."""
    args, slots = list(filled.call.args), list(filled.slots)
    args[n], slots[n] = entity.name, entity
    return dataclasses.replace(filled, call=ActionCall(action=filled.call.action, args=tuple(args)), slots=tuple(slots))
