"""Negated paths without a verb of their own: "take the toy to the chest, but not through the hallway".

A place right after *not* / *never* and a path preposition (*through, via, past, into, in, near, across*),
determiners skipped, is a place to avoid (docs/language.md, "Spoken constraints"): the phrase gives an
``avoid`` constraint and the place is never detached (detaching it would send the robot there).
"""

from __future__ import annotations

from typing import Iterable

from tabula.language.entities import EntityMatch
from tabula.language.spans import lead_index
from tabula.language.tokens import span_text
from tabula.model.hints import Constraint

__all__ = ["PATH_PREPOSITIONS", "negated_paths"]

PATH_PREPOSITIONS = frozenset({"through", "via", "past", "into", "in", "near", "across"})
"""Prepositions of a way through or into a place."""

_NEGATORS = frozenset({"not", "never"})


def negated_paths(reader, entities: Iterable[EntityMatch], place: str,
                  used: frozenset[EntityMatch]) -> tuple[tuple[Constraint, ...], frozenset[EntityMatch], frozenset[int]]:
    """The avoid constraints of the negated paths among ``entities`` (of category ``place``, not ``used`` by a
    command), the entities they take, and the tokens they read."""
    found: list[Constraint] = []
    taken: set[EntityMatch] = set()
    tokens: set[int] = set()
    for e in entities:
        if place not in e.categories or e in used:
            continue
        prep = lead_index(reader, e.start, 0)
        if prep < 1 or reader.word(prep) not in PATH_PREPOSITIONS or reader.word(prep - 1) not in _NEGATORS:
            continue
        text = span_text(reader.text, list(reader.tokens[prep - 1:e.end]))
        found.append(Constraint(kind="avoid", places=(e.name,), text=text))
        taken.add(e)
        tokens |= {prep - 1, prep}
    return tuple(found), frozenset(taken), frozenset(tokens)
