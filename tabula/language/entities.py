"""Entity names found in an utterance: catalog names and world names, matched on stemmed tokens.

Names are matched longest first ("directions to the visitor center" before "visitor center"),
on Porter stems so plurals and singulars meet ("toys" -> toy, "cabinet" -> cabinets); a word meets a name's
word only as an inflection of it (:func:`inflected_alike`), so a misspelling that happens to share the stem
("radiologie", radiology) is reported with a suggestion instead of being taken for the name. Number
words count as digits ("aisle one" -> aisle_1). A world name missing from the catalog counts as a
location (a region also as a room), since every world name is a place the robot can go to, and has the
categories the case gives it (a ``mug`` given ``grabbable``), added to a catalog entity's own. A world name
spelt differently from a catalog name with the same words ("Kitchen", "aisle 1") is the name used,
with the catalog's categories: it is the place that exists.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Callable, Sequence

from tabula.model.domain import Domain
from tabula.model.world import World
from tabula.language.lexicon import suffix_candidates
from tabula.language.tokens import Token
from tabula.language.words import NUMBERS

__all__ = ["EntityMatch", "EntityIndex", "inflected_alike", "name_words"]

_NAME_WORD = re.compile(r"[^\W_]+")


@dataclass(frozen=True)
class EntityMatch:
    """An entity named by tokens ``start`` to ``end`` (exclusive) of a sentence."""

    name: str
    categories: tuple[str, ...]
    start: int
    end: int


def name_words(name: str) -> list[str]:
    """The words of an entity name: "aisle_1" -> ["aisle", "1"], "Three Little Pigs" -> three, little, pigs."""
    return [w.lower() for w in _NAME_WORD.findall(name)]


def _plain(word: str) -> str:
    """Lower case, number words as digits ("One" -> "1")."""
    word = word.lower()
    return NUMBERS.get(word, word)


def inflected_alike(a: str, b: str) -> bool:
    """True when two words (lower case) are one word or regular inflections of one ("toys", "toy"; "groceries",
    "grocery"; "visiting", "visit"): what a stem match must also be to count."""
    return a == b or not set(suffix_candidates(a)).isdisjoint(suffix_candidates(b))


HOMEWARD = frozenset({"go", "goes", "going", "went", "come", "comes", "coming", "came", "back", "return", "returns",
                      "returning", "head", "heads", "heading", "get", "walk", "drive", "run", "hurry", "hurries"})
"""Words after which *home* names the robot's start place: "go home", "come back home", "head home"."""

TO_THE_ROBOT = frozenset({"", "and", "then", "please", "to", "you", "now", "just", "can", "should", "must", "will",
                          "finally", "afterwards", "later", "always", "also", "first", "next"})
"""Words before such a move (or none: the clause starts there, or a mark) that leave it said to the robot."""


class EntityIndex:
    """The entities one parser recognises, keyed by their stemmed words."""

    def __init__(self, domain: Domain, world: World | None, stem: Callable[[str], str]) -> None:
        self._stem = stem
        self._names: dict[tuple[str, ...], tuple[str, tuple[str, ...]]] = {}
        self._spellings: dict[tuple[str, ...], set[tuple[str, ...]]] = {}
        """Stemmed words -> the words of every name indexed under them (a window must be inflected alike one)."""
        catalog = {e.name for e in domain.catalog}
        for entity in domain.catalog:
            self._add(entity.name, entity.categories)
        if world is not None:
            present = set(world.names)
            for name in world.names:
                own = ("location", "room") if world.is_region(name) else ("location",)
                self._add_world(name, own + world.categories_of(name), catalog - present)
                self._extend(name, world.categories_of(name))
        self._longest = max((len(k) for k in self._names), default=0)
        start = domain.initial_state().get(domain.location_variable)
        self._home = self._names.get(tuple(self.key(w) for w in name_words(start))) if isinstance(start, str) else None
        """The robot's start place (the location's initial value), which *home* after a move word names."""

    @property
    def named(self) -> tuple[tuple[str, tuple[str, ...]], ...]:
        """Every recognised name with its words, catalog first (for suggestions)."""
        return tuple((name, tuple(name_words(name))) for name, _ in self._names.values())

    def key(self, word: str) -> str:
        """The form a word is compared in: lower case, number words as digits, Porter-stemmed."""
        return self._stem(_plain(word))

    def _spell(self, name: str) -> tuple[str, ...]:
        """The stemmed words of ``name`` (its key), with its words recorded under them."""
        words = name_words(name)
        key = tuple(self.key(w) for w in words)
        if key:
            self._spellings.setdefault(key, set()).add(tuple(_plain(w) for w in words))
        return key

    def _add(self, name: str, categories: tuple[str, ...]) -> None:
        """Index one name; a key already indexed keeps its first owner."""
        key = self._spell(name)
        if key and key not in self._names:  # the catalog comes first and wins
            self._names[key] = (name, categories)

    def _add_world(self, name: str, categories: tuple[str, ...], absent: set[str]) -> None:
        """Index a world name; one spelling a catalog name the world lacks ("Kitchen") takes its place."""
        key = self._spell(name)
        owner = self._names.get(key)
        if owner is not None and owner[0] in absent:
            self._names[key] = (name, owner[1])
            return
        self._add(name, categories)

    def _extend(self, name: str, categories: tuple[str, ...]) -> None:
        """Add the categories the case gives ``name`` to the indexed entry it owns (a catalog entity's)."""
        key = tuple(self.key(w) for w in name_words(name))
        owner = self._names.get(key)
        if categories and owner is not None and owner[0] == name:
            self._names[key] = (name, tuple(dict.fromkeys(owner[1] + categories)))

    def find(self, tokens: Sequence[Token]) -> list[EntityMatch]:
        """Entities named in ``tokens``, left to right, longest match first, without overlaps."""
        keys = [self.key(t.norm) if t.is_word else None for t in tokens]
        words = [_plain(t.norm) if t.is_word else "" for t in tokens]
        found: list[EntityMatch] = []
        i = 0
        while i < len(tokens):
            match = self._longest_at(keys, words, i) or self._home_at(words, i)
            if match is None:
                i += 1
                continue
            found.append(match)
            i = match.end
        return found

    def _home_at(self, words: list[str], i: int) -> EntityMatch | None:
        """*Home* right after move words said to the robot ("go home", "then come back home", "you can head home"):
        the robot's start place, if it has one; not where someone else goes ("when I get home": the speaker)."""
        if self._home is None or words[i] != "home":
            return None
        j = i - 1
        while j >= 0 and words[j] in HOMEWARD:
            j -= 1
        if j == i - 1 or (j >= 0 and words[j] not in TO_THE_ROBOT):
            return None
        return EntityMatch(self._home[0], self._home[1], i, i + 1)

    def _longest_at(self, keys: list[str | None], words: list[str], i: int) -> EntityMatch | None:
        """The longest name starting at word ``i``, if any: its stems are the window's, and each of its words
        is inflected alike the window's."""
        for length in range(min(self._longest, len(keys) - i), 0, -1):
            window = tuple(keys[i : i + length])
            if None in window:
                continue
            entry = self._names.get(window)  # type: ignore[arg-type]
            if entry is not None and any(all(map(inflected_alike, words[i : i + length], spelling))
                                         for spelling in self._spellings[window]):  # type: ignore[index]
                return EntityMatch(entry[0], entry[1], i, i + length)
        return None
