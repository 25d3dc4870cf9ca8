"""The entities of one verb's span and the role each plays there (docs/language.md, "Coordination").

Walking back from an entity over determiners (and, for some roles, prepositions) finds the word that
governs it:

* *and / or / , / then / plus* -> **coordinated** with the entity before it ("the toy and the groceries");
  ``or`` makes alternatives, the others repeat the command;
* *not / but not / except (for) / other than / apart from / excluding* -> **excluded** ("but not the garage");
* *before / after / until / till* -> an **order relation** ("go to a before b");
* anything else -> a plain **argument**.

A coordinated entity inherits the role of the entity it is coordinated with ("except the kitchen and
the garage" excludes both).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Protocol, Sequence

from tabula.language.entities import EntityMatch
from tabula.language.words import COPULAS, RELATIONS

__all__ = ["Role", "SpanEntity", "DETERMINERS", "span_roles", "lead_index"]

Role = Literal["argument", "and", "or", "excluded", "before", "after", "until", "remark"]

DETERMINERS = frozenset({"the", "a", "an", "my", "your", "his", "her", "its", "our", "their", "this", "that", "these",
                         "those", "some", "any", "every", "each", "all", "both", "either", "another", "other"})
"""Words skipped when looking for what governs a noun phrase."""

_SKIPPED_BEFORE_COORDINATION = frozenset({"to", "into", "onto", "in", "on", "at", "back", "also", "finally", "again",
                                          "over", "through", "by", "from", "inside", "next", "lastly", "afterwards",
                                          "else"})
_COORDINATORS = {"and": "and", ",": "and", "then": "and", "plus": "and", "or": "or"}
_SKIPPED_BEFORE_RELATION = frozenset({"to", "into", "visiting", "you", "have", "been", "going", "reaching", "entering",
                                      "gone", "i", "we", "checking", "seeing", "through", "at", "in", "first"})
_EXCLUDING = {"not": None, "never": None, "except": None, "excluding": None, "for": "except", "than": "other",
              "from": "apart", "without": None}
_BUT_AFTER = frozenset({"anywhere", "everywhere", "everything", "anything", "all", "any", "everyone", "anyone"})
"""Words after which *but* excludes ("anywhere but the chest", "everything but the toy")."""


class _Reader(Protocol):
    tokens: Sequence

    def word(self, i: int) -> str | None: ...


@dataclass(frozen=True)
class SpanEntity:
    """An entity of a verb's span and its role there."""

    entity: EntityMatch
    role: Role


def lead_index(reader: _Reader, start: int, floor: int, skip: frozenset[str] = frozenset()) -> int:
    """The index of the first token before ``start`` (not before ``floor``) that is no determiner or ``skip`` word."""
    i = start - 1
    while i >= floor and (reader.word(i) in DETERMINERS or reader.word(i) in skip):
        i -= 1
    return i


def _text(reader: _Reader, i: int) -> str | None:
    """The word at ``i``, or the comma itself."""
    if 0 <= i < len(reader.tokens) and reader.tokens[i].text == ",":
        return ","
    return reader.word(i)


def remark_end(reader: _Reader, e: EntityMatch, floor: int) -> int | None:
    """Where the remark an entity opens ends (the next punctuation or the end), if it opens one: said after a comma
    (determiners between), a copula after it."""
    i = lead_index(reader, e.start, floor)
    if not (i >= floor and _text(reader, i) == "," and reader.word(e.end) in COPULAS):
        return None
    k = e.end
    while k < len(reader.tokens) and reader.word(k) is not None:
        k += 1
    return k


def _own_role(reader: _Reader, e: EntityMatch, floor: int) -> Role:
    """The role an entity has from the words right before it (and a copula after it: a remark)."""
    if remark_end(reader, e, floor) is not None:
        return "remark"
    i = lead_index(reader, e.start, floor, _SKIPPED_BEFORE_COORDINATION)
    word = _text(reader, i) if i >= floor else None
    if word in _COORDINATORS:
        return _COORDINATORS[word]  # type: ignore[return-value]
    j = lead_index(reader, e.start, floor, frozenset({"to", "into", "onto", "in", "on", "at"}))
    before = reader.word(j) if j >= floor else None
    if before in _EXCLUDING and (_EXCLUDING[before] is None or reader.word(j - 1) == _EXCLUDING[before]):
        return "excluded"
    if before == "but" and reader.word(j - 1) in _BUT_AFTER:
        return "excluded"
    k = lead_index(reader, e.start, floor, _SKIPPED_BEFORE_RELATION)
    relation = reader.word(k) if k >= floor else None
    if relation in RELATIONS:
        return RELATIONS[relation]  # type: ignore[return-value]
    return "argument"


def span_roles(reader: _Reader, entities: Sequence[EntityMatch], floor: int) -> tuple[SpanEntity, ...]:
    """Each entity of a span (tokens from ``floor``) with its role; coordination inherits a marked role."""
    out: list[SpanEntity] = []
    for e in entities:
        role = _own_role(reader, e, floor)
        if role in ("and", "or") and out and out[-1].role in ("excluded", "before", "after", "until"):
            role = out[-1].role
        elif role in ("and", "or") and not out:
            role = "argument"
        out.append(SpanEntity(e, role))
    return tuple(out)
