"""Order constraints of one sentence (docs/language.md, "Spoken constraints").

An order is a constraint, not a sequence of commands, when it is said with *before / after / until /
till* around a move (the order of plain commands, "go to a, then b", is already the order of the core
commands and gives no constraint):

* *go to a before b*, *go to a before you go to b* -> ``order(a, b)``, b stays detached (it was said);
* *go to b after a*, *after you visit a, go to b*, *go to b only after a* -> ``order(a, b)``, a detached;
* *don't go to b until / before you have been to a*, *never go to b before a* -> ``order(a, b)`` in place
  of the avoid constraint on b; a is not detached (nothing commands a visit to it).

The relation is either inside the verb's span (*before the garage*) or an event clause opened by
*before / after / until* without a trigger, paired with the command clause before it (or after it when
the event clause comes first). Only places count; other relations are left as they are.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from tabula.model.hints import ActionCall, Constraint
from tabula.language.clauses import Part
from tabula.language.entities import EntityMatch
from tabula.language.reading import Reading

__all__ = ["Draft", "order_constraints"]


@dataclass(frozen=True)
class Draft:
    """A clause before assembly: its part, entities, readings (command) or trigger (event), and extras."""

    part: Part
    text: str
    entities: tuple[EntityMatch, ...]
    readings: tuple[Reading, ...] = ()
    trigger: ActionCall | None = None
    trigger_used: frozenset[EntityMatch] = frozenset()
    constraints: tuple[Constraint, ...] = ()
    quiet: frozenset[EntityMatch] = frozenset()
    covered: frozenset[int] = frozenset()
    reported: tuple = field(default=())


def _order(first: str, then: str, text: str) -> Constraint:
    return Constraint(kind="order", places=(first, then), text=text)


def _without_avoid(reading: Reading, place: str) -> Reading:
    """``reading`` with ``place`` taken out of its avoid constraints (an order replaces it)."""
    kept = []
    for c in reading.constraints:
        if c.kind == "avoid" and place in c.places:
            rest = tuple(p for p in c.places if p != place)
            if rest:
                kept.append(c.model_copy(update={"places": rest}))
        else:
            kept.append(c)
    return replace(reading, constraints=tuple(kept), avoided=tuple(p for p in reading.avoided if p != place))


def _relate(reading: Reading, kind: str, others: tuple[str, ...], text: str) -> tuple[Reading, bool]:
    """Add the order constraints of ``kind`` between the reading's places and ``others``; True when a
    negated reading's avoid was replaced (its places are then quiet)."""
    orders: list[Constraint] = []
    replaced = False
    if reading.negated and kind in ("before", "until"):
        for then in reading.avoided:
            orders += [_order(first, then, text) for first in others if first != then]
            reading, replaced = _without_avoid(reading, then), True
    elif not reading.negated and kind == "before":
        orders += [_order(first, then, text) for first in reading.moves for then in others if first != then]
    elif not reading.negated and kind == "after":
        orders += [_order(first, then, text) for first in others for then in reading.moves if first != then]
    if not orders:
        return reading, False
    return replace(reading, constraints=reading.constraints + tuple(orders)), replaced


def _inside(reading: Reading, category: str) -> tuple[Reading, frozenset[EntityMatch]]:
    """Order relations inside the verb's own span ("go to a before b")."""
    quiet: set[EntityMatch] = set()
    for kind, entity in reading.relations:
        if category not in entity.categories:
            continue
        reading, replaced = _relate(reading, kind, (entity.name,), reading.text)
        if replaced:
            quiet.add(entity)
    return reading, frozenset(quiet)


def _partner(drafts: list[Draft], n: int) -> tuple[int, int] | None:
    """(draft index, reading index) of the command an event clause at ``n`` orders."""
    if n > 0 and drafts[n - 1].readings:
        return n - 1, len(drafts[n - 1].readings) - 1
    if n + 1 < len(drafts) and drafts[n + 1].readings:
        return n + 1, 0
    return None


def _event_order(drafts: list[Draft], n: int, category: str) -> None:
    """The order an event clause opened by before / after / until states with its partner command."""
    event = drafts[n]
    kind = "until" if event.part.opener == "till" else event.part.opener
    places = tuple(e for e in event.entities if category in e.categories and e not in event.trigger_used)
    partner = _partner(drafts, n)
    if kind not in ("before", "after", "until") or event.trigger is not None or not places or partner is None:
        return
    d, r = partner
    reading = drafts[d].readings[r]
    texts = (reading.text, event.text) if d < n else (event.text, reading.text)
    new, replaced = _relate(reading, kind, tuple(dict.fromkeys(e.name for e in places)), " ".join(texts))
    if new is reading:
        return
    readings = drafts[d].readings[:r] + (new,) + drafts[d].readings[r + 1:]
    drafts[d] = replace(drafts[d], readings=readings)
    verb = event.part.verbs[0].index if event.part.verbs else None
    drafts[n] = replace(event, quiet=event.quiet | (frozenset(places) if replaced else frozenset()),
                        covered=event.covered | ({verb} if verb is not None else set()))


def order_constraints(drafts: list[Draft], category: str) -> list[Draft]:
    """The drafts of one sentence with their order constraints (places are of ``category``)."""
    out = []
    for draft in drafts:
        readings, quiet = [], set(draft.quiet)
        for reading in draft.readings:
            reading, more = _inside(reading, category)
            readings.append(reading)
            quiet |= more
        out.append(replace(draft, readings=tuple(readings), quiet=frozenset(quiet)))
    for n, draft in enumerate(out):
        if draft.part.kind == "event":
            _event_order(out, n, category)
    return out
