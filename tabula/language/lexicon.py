"""Verbs -> actions of one domain, from the domain's lemma lists and WordNet synsets.

An action matches a verb at the first of these levels that matches anything:

* level 0 — the verb's lemma is in the action's lemma list, or one of the verb's WordNet senses is
  among the action's synsets;
* level 1 — a direct hypernym (``HYPERNYM_DEPTH`` = 1) of one of the verb's ``HYPERNYM_SENSES`` most
  frequent senses is among the action's synsets ("wander" -> travel -> moveTo).

A phrasal verb ("put away", "bring in") is tried before its bare verb: the phrase at level 0, the bare
verb at level 0, the phrase at level 1, and the bare verb at level 1 only when the phrase is not a
known collocation (so "turn off" never becomes a move through "turn").
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Callable, Iterable, Literal

from tabula.errors import DomainError
from tabula.model.domain import ActionSchema, Domain
from tabula.language.verbtable import VerbTable
from tabula.language.words import NOT_VERBS

__all__ = ["HYPERNYM_DEPTH", "HYPERNYM_SENSES", "Kind", "Lexicon", "suffix_candidates"]

HYPERNYM_DEPTH = 1
"""How many hypernym steps above a verb sense may meet an action's synset."""

HYPERNYM_SENSES = 3
"""Only the most frequent senses of a verb are generalised through hypernyms."""

Kind = Literal["command", "trigger"]

_IRREGULAR = MappingProxyType({
    "brought": "bring", "took": "take", "taken": "take", "went": "go", "gone": "go", "came": "come",
    "said": "say", "told": "tell", "left": "leave", "got": "get", "gotten": "get", "drove": "drive",
    "driven": "drive", "held": "hold", "ran": "run", "saw": "see", "seen": "see", "heard": "hear",
    "gave": "give", "given": "give", "made": "make", "found": "find", "kept": "keep", "stood": "stand",
    "sat": "sit", "led": "lead", "fetched": "fetch", "caught": "catch", "threw": "throw", "spoke": "speak",
    "spoken": "speak", "began": "begin", "begun": "begin", "put": "put", "set": "set", "read": "read",
})


def suffix_candidates(word: str) -> list[str]:
    """Possible base forms of an inflected verb, most likely first ("approaches" -> approach, approache...)."""
    out = [word]
    if word in _IRREGULAR:
        out.append(_IRREGULAR[word])
    rules = (("ies", "y"), ("es", ""), ("s", ""), ("ied", "y"), ("ed", ""), ("ed", "e"), ("ing", ""), ("ing", "e"))
    for suffix, replacement in rules:
        if word.endswith(suffix) and len(word) > len(suffix) + 1:
            stem = word[: -len(suffix)]
            out.append(stem + replacement)
            if replacement == "" and len(stem) > 2 and stem[-1] == stem[-2]:
                out.append(stem[:-1])  # stopped -> stop, getting -> get
    return list(dict.fromkeys(out))


class Lexicon:
    """Which actions of a domain a verb names; WordNet's verbs are read through ``wordnet()`` when used."""

    def __init__(self, domain: Domain, wordnet: Callable[[], VerbTable] | None) -> None:
        self._domain = domain
        self._load = wordnet
        self._wn: VerbTable | None = None
        self._by_synset: dict[int, tuple[str, ...]] | None = None
        self._by_lemma = _lemma_index(domain)
        self._cache: dict[tuple, tuple[tuple[str, ...], int | None]] = {}
        """(verb, particle, kind) -> the actions it names and the level they matched at."""

    # ------------------------------------------------------------ WordNet access

    @property
    def uses_wordnet(self) -> bool:
        """False in lemma-only mode."""
        return self._load is not None

    def wordnet(self) -> VerbTable | None:
        """WordNet's verbs (loaded on first use), or None in lemma-only mode."""
        if self._load is not None and self._wn is None:
            self._wn = self._load()
        return self._wn

    def _synset_index(self) -> dict[int, tuple[str, ...]]:
        """Synset offset -> actions, built on first use."""
        if self._by_synset is None:
            self._by_synset = _synset_index(self._domain, self.wordnet())
        return self._by_synset

    def senses(self, lemma: str) -> tuple[int, ...]:
        """WordNet verb senses (synset offsets) of ``lemma`` (spaces for collocations), most frequent first."""
        wn = self.wordnet()
        return wn.senses(lemma.replace(" ", "_")) if wn is not None else ()

    # ------------------------------------------------------------ verbs

    def base_form(self, word: str) -> str | None:
        """The verb ``word`` is a form of, or None when it cannot be a verb."""
        if word in NOT_VERBS or not word.isalpha():
            return None
        for candidate in suffix_candidates(word):
            if candidate in self._by_lemma:
                return candidate
        wn = self.wordnet()
        return wn.base_form(word) if wn is not None else None

    def is_phrase(self, verb: str, particle: str) -> bool:
        """True when "verb particle" is a lemma of the domain or a WordNet collocation ("pick up")."""
        phrase = f"{verb} {particle}"
        return phrase in self._by_lemma or bool(self.senses(phrase))

    def in_lemma_list(self, verb: str, kind: Kind) -> bool:
        """True when some action of ``kind`` lists ``verb`` among its lemmas."""
        return any(self._fits(self._domain.action(a), kind) for a in self._by_lemma.get(verb, ()))

    def actions(self, verb: str, particle: str | None = None, kind: Kind = "command") -> tuple[str, ...]:
        """Names of the actions of ``kind`` the verb (with its particle) names, in domain order."""
        return self._matched(verb, particle, kind)[0]

    def broadened(self, verb: str, particle: str | None = None, kind: Kind = "command") -> bool:
        """True when the verb names its actions only through a broader sense (a WordNet hypernym, level 1): a
        guess at what was meant, which the parser reports ("disturb" -> a move)."""
        return self._matched(verb, particle, kind)[1] == 1

    def _matched(self, verb: str, particle: str | None, kind: Kind) -> tuple[tuple[str, ...], int | None]:
        """:meth:`_match`, cached."""
        key = (verb, particle, kind)
        if key not in self._cache:
            self._cache[key] = self._match(verb, particle, kind)
        return self._cache[key]

    def _match(self, verb: str, particle: str | None, kind: Kind) -> tuple[tuple[str, ...], int | None]:
        """The actions of the first level that matches any (phrase before bare verb), and that level."""
        phrase = f"{verb} {particle}" if particle else None
        attempts: list[tuple[str, int]] = []
        if phrase:
            attempts += [(phrase, 0), (verb, 0), (phrase, 1)]
            if not (phrase in self._by_lemma or self.senses(phrase)):
                attempts.append((verb, 1))
        else:
            attempts += [(verb, 0), (verb, 1)]
        for lemma, level in attempts:
            found = self._level(lemma, level, kind)
            if found:
                return found, level
        return (), None

    def _level(self, lemma: str, level: int, kind: Kind) -> tuple[str, ...]:
        """The actions of ``kind`` matching ``lemma`` at one level (0: lemma or sense, 1: hypernym)."""
        names: set[str] = set()
        if level == 0:
            names.update(self._by_lemma.get(lemma, ()))
            names.update(self._synset_actions(self.senses(lemma)))
        elif self.uses_wordnet:
            wn = self.wordnet()
            layer = set(self.senses(lemma)[:HYPERNYM_SENSES])
            for _ in range(HYPERNYM_DEPTH):
                layer = {h for s in layer for h in wn.hypernyms_of(s)}
                names.update(self._synset_actions(layer))
        order = self._domain.action_order
        return tuple(sorted((n for n in names if self._fits(self._domain.action(n), kind)), key=order.__getitem__))

    def _synset_actions(self, synsets: Iterable[int]) -> set[str]:
        """The actions listing any of ``synsets`` (offsets)."""
        if not self.uses_wordnet:
            return set()
        index = self._synset_index()
        return {name for s in synsets for name in index.get(s, ())}

    @staticmethod
    def _fits(action: ActionSchema, kind: Kind) -> bool:
        """True when ``action`` can be used as a ``kind``."""
        return action.is_trigger if kind == "trigger" else action.is_command


def _lemma_index(domain: Domain) -> dict[str, tuple[str, ...]]:
    """Lower-cased lemma (phrasal verbs with one space) -> names of the actions listing it."""
    index: dict[str, list[str]] = {}
    for action in domain.actions:
        for lemma in action.lemmas:
            key = " ".join(lemma.lower().replace("_", " ").split())
            index.setdefault(key, []).append(action.name)
    return {k: tuple(dict.fromkeys(v)) for k, v in index.items()}


def _synset_index(domain: Domain, wn: VerbTable) -> dict[int, tuple[str, ...]]:
    """WordNet verb synset offset -> names of the actions listing that synset."""
    index: dict[int, list[str]] = {}
    for action in domain.actions:
        for name in action.synsets:
            offset = wn.offset(name)
            if offset is None:
                raise DomainError(f"actions.{action.name}.synsets", name, "not a WordNet 3.0 verb synset")
            index.setdefault(offset, []).append(action.name)
    return {k: tuple(v) for k, v in index.items()}
