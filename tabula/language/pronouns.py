"""Pronouns resolved to an earlier entity of the same utterance (docs/language.md, "Pronouns").

*it*, *them*, *her* and *him* in an argument position are resolved when exactly one entity named
earlier in the utterance agrees: its catalog categories include the category of the parameter the
pronoun fills, and *it* takes a singular non-person ("the toy", not "the toys" or "the visitor"),
*her* / *him* an entity of category ``person``, *them* any. Otherwise the argument stays a hole.
Entities inside speech do not count; the subjects of event clauses do. A pronoun no entity of its own
utterance agrees with may point into the previous recording's utterance (``Discourse.earlier``), again
when exactly one entity there agrees.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from tabula.language.entities import EntityMatch
from tabula.language.words import PRONOUN_AGREEMENT

__all__ = ["Mention", "Discourse", "Pronouns"]


@dataclass(frozen=True)
class Mention:
    """An entity named in the utterance: its name, categories, whether it was said in the plural, and where."""

    name: str
    categories: tuple[str, ...]
    plural: bool
    position: tuple[int, int]


@dataclass
class Discourse:
    """What the utterance has named so far, in order (one per parse; grows sentence by sentence)."""

    mentions: list[Mention] = field(default_factory=list)
    last_calls: tuple = ()
    earlier: tuple[Mention, ...] = ()
    """The mentions of the previous recording's utterance: looked at only when this one has no antecedent."""
    said: list = field(default_factory=list)
    """``(sentence, commands)`` of each command verb read so far, in order: what "do the same" repeats."""
    earlier_said: tuple = ()
    """The commands of the previous recording's utterance: repeated only when this one has said none yet."""
    corrected: set = field(default_factory=set)
    """``(sentence, token)`` of the corrections already applied to :attr:`said`."""

    def take_back_last(self) -> None:
        """The last commands said are taken back (a correction follows them): "do the same" will not repeat them."""
        for n in range(len(self.said) - 1, -1, -1):
            if self.said[n][1]:
                self.said[n] = (self.said[n][0], ())
                return

    def said_before(self, sentence: int) -> tuple:
        """The commands said earlier in ``sentence``, or else those of the last earlier sentence that has any, or
        else those of the previous recording."""
        here = tuple(h for n, hints in self.said if n == sentence for h in hints)
        if here:
            return here
        before = [n for n, hints in self.said if n < sentence and hints]
        if before:
            return tuple(h for n, hints in self.said if n == before[-1] for h in hints)
        return self.earlier_said

    def add(self, sentence: int, entities: list[EntityMatch], words: list[str | None]) -> None:
        """Record the entities of one sentence; ``words`` are its normalised tokens (plural test)."""
        for e in entities:
            last = words[e.end - 1] or ""
            plural = last.endswith("s") and not last.endswith("ss")
            self.mentions.append(Mention(e.name, e.categories, plural, (sentence, e.start)))

    def before(self, sentence: int, index: int) -> list[Mention]:
        """The mentions before token ``index`` of sentence ``sentence``."""
        return [m for m in self.mentions if m.position < (sentence, index)]


class Pronouns:
    """The resolvable pronouns of one verb's span and how to resolve them."""

    def __init__(self, discourse: Discourse, sentence: int, indices: list[tuple[int, str]]) -> None:
        self._discourse = discourse
        self._sentence = sentence
        self._indices = indices

    @property
    def indices(self) -> tuple[int, ...]:
        """Token indices of the pronouns, in order."""
        return tuple(i for i, _ in self._indices)

    def resolve(self, category: str, taken: frozenset[int] = frozenset(), at: int | None = None) -> EntityMatch | None:
        """The first pronoun (not in ``taken``; at token ``at`` if given) with one agreeing antecedent of ``category``."""
        for index, word in self._indices:
            if index in taken or (at is not None and index != at):
                continue
            found = self._antecedent(index, word, category)
            if found is not None:
                return EntityMatch(found.name, found.categories, index, index + 1)
        return None

    def _antecedent(self, index: int, word: str, category: str) -> Mention | None:
        """The one earlier mention agreeing with ``word`` and of ``category``, or None."""
        agreement = PRONOUN_AGREEMENT[word]
        names = _agreeing(self._discourse.before(self._sentence, index), agreement, category)
        if not names:
            names = _agreeing(self._discourse.earlier, agreement, category)
        return next(iter(names.values())) if len(names) == 1 else None


def _agreeing(mentions, agreement: str, category: str) -> dict[str, Mention]:
    """The mentions (by name, first first) of ``category`` that a pronoun of ``agreement`` may point to."""
    names: dict[str, Mention] = {}
    for m in mentions:
        if category not in m.categories:
            continue
        person = "person" in m.categories
        if agreement == "person" and not person:
            continue
        if agreement == "thing" and (person or m.plural):
            continue
        names.setdefault(m.name, m)
    return names
