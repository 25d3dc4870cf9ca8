"""Words nothing used, with suggestions (docs/language.md, "Unused words").

After a clause is read, every word token of it that is in no command, argument, trigger, constraint or
speech, is no grammar word (:data:`~tabula.language.words.CLOSED_WORDS`) and was not reported already
becomes an :class:`~tabula.model.hints.UnusedWord`:

* a verb that headed a command but named no action -> ``verb`` (suggestions: close command lemmas);
* the last word of a run of such words that ends a noun phrase -> ``place`` after a locative preposition
  (*to, in, at, from, through...*), else ``object`` (suggestions: close world and catalog names);
* any other such word (a modifier: "the *cold* groceries") -> ``word``.

Suggestions are at most three names: first those with a word of the same stem ("aisle" -> aisle_1),
then ``difflib``'s close matches ("printot" -> printout), in catalog-then-world order.
"""

from __future__ import annotations

import difflib
from typing import Callable, Iterable, Sequence

from tabula.model.hints import UnusedWord
from tabula.language.clauses import Part, SentenceReader
from tabula.language.counts import find_schedules, find_times, number
from tabula.language.spans import DETERMINERS
from tabula.language.words import (ASPECT_VERBS, CLOSED_WORDS, HEDGES, LOCATIVE_PREPOSITIONS, MANNER_WORDS,
                                   COPULAS, PRO_SPEECH, SUBJECTS)

__all__ = ["Suggester", "unused_words", "MAX_SUGGESTIONS"]

MAX_SUGGESTIONS = 3
"""At most this many suggestions per word."""

_NAME_CUTOFF = 0.66
_VERB_CUTOFF = 0.8
_NEAR_BEST = 0.1


_MANNER = "says how, which is not supported: the program says what the robot does, at its own speed and care"
_HEDGE = "makes it uncertain, which is not supported: the program does it anyway (say 'if ...' for a condition)"
_TIME = ("is a time, which is not supported: the program runs when it is started, or on its event "
         "(say 'when ...' for an event)")
_QUANTITY = "is a number of things, which is not supported: the command is done once, for the one named"
_WHERE = ("describes a place, which is not supported: the place is left open (synthesis fills it from the world "
          "along the sketch)")
_EVERY = ("stands for all of them, which is not supported: one is left open (synthesis picks it along the sketch; "
          "name each one, or sketch each one)")
_ORDINAL = ("picks one by its order, which is not supported: one is left open (synthesis picks it along the sketch; "
            "name it)")
_ORDINALS = frozenset({"first", "second", "third", "fourth", "fifth", "last", "next", "other"})
_ALL = frozenset({"every", "each", "all"})
_QUANTIFIED = frozenset({"room", "rooms", "place", "places", "area", "areas", "spot", "spots", "thing", "things",
                         "item", "items", "object", "objects"})
"""Category nouns a quantifier before them makes "all of them" ("every room", "all the things")."""
_SAID_OF = {**{w: _MANNER for w in MANNER_WORDS}, **{w: _HEDGE for w in HEDGES}}
"""Why a manner word or a hedge is reported (each a word of its own, never a name's suggestion)."""


def _close(word: str, choices: Sequence[str], cutoff: float) -> list[str]:
    """``difflib``'s close matches of ``word`` at least ``cutoff`` alike, and within 0.1 of the best one."""
    scored = []
    for choice in choices:
        matcher = difflib.SequenceMatcher(None, word, choice)
        if matcher.real_quick_ratio() >= cutoff and matcher.quick_ratio() >= cutoff and matcher.ratio() >= cutoff:
            scored.append((matcher.ratio(), choice))
    if not scored:
        return []
    best = max(r for r, _ in scored)
    ranked = sorted((s for s in scored if s[0] >= best - _NEAR_BEST), key=lambda s: (-s[0], choices.index(s[1])))
    return [c for _, c in ranked[:MAX_SUGGESTIONS]]


class Suggester:
    """Close names for unknown nouns and close lemmas for unknown verbs, in a fixed order."""

    def __init__(self, names: Sequence[tuple[str, tuple[str, ...]]], lemmas: Iterable[str], key: Callable[[str], str]) -> None:
        self._names = list(dict.fromkeys(n for n, _ in names))
        self._stems = {n: frozenset(key(w) for w in ws) for n, ws in names}
        self._spelled = {" ".join(ws): n for n, ws in reversed(names)}
        self._lemmas = sorted(set(lemmas))
        self._key = key
        self._cache: dict[tuple[str, str], tuple[str, ...]] = {}

    def knows(self, word: str) -> bool:
        """True for a name of the world or the catalog."""
        return word in self._stems

    def names_for(self, word: str) -> tuple[str, ...]:
        """World and catalog names a noun may have meant: same stem as a name's word, then close spelling."""
        if ("name", word) not in self._cache:
            key = self._key(word)
            same = [n for n in self._names if key in self._stems[n]]
            close = _close(word.lower(), list(self._spelled), _NAME_CUTOFF)
            self._cache[("name", word)] = tuple(dict.fromkeys(same + [self._spelled[c] for c in close]))[:MAX_SUGGESTIONS]
        return self._cache[("name", word)]

    def lemmas_for(self, word: str) -> tuple[str, ...]:
        """Command lemmas a verb may have meant (a typo: "grabb" -> grab)."""
        if ("verb", word) not in self._cache:
            lemmas = [lemma for lemma in self._lemmas if lemma != word]
            self._cache[("verb", word)] = tuple(_close(word, lemmas, _VERB_CUTOFF))
        return self._cache[("verb", word)]


def _is_content(reader: SentenceReader, k: int) -> bool:
    """A word token that is no grammar word, number or part of a contraction."""
    word = reader.word(k)
    return word is not None and word not in CLOSED_WORDS and not word.isdigit() and len(word) > 1


def _frame(reader: SentenceReader, k: int) -> bool:
    """An aspect verb with a gerund after it: "keep (on) checking"."""
    if reader.verb_at(k) not in ASPECT_VERBS:
        return False
    nxt = k + 1 + (reader.word(k + 1) == "on")
    return (reader.word(nxt) or "").endswith("ing")


def _kind(reader: SentenceReader, run: list[int], entity_starts: set[int], moving: set[int]) -> list[str]:
    """The kind of each word of a run: modifiers are words, the last word of a noun phrase an object, or
    a place after a locative preposition or a move ("patrol the aisles")."""
    after = run[-1] + 1
    if after in entity_starts:
        return ["word"] * len(run)
    k = run[0] - 1
    while reader.word(k) in DETERMINERS:
        k -= 1
    if reader.word(k) in COPULAS or all(reader.word(j) in PRO_SPEECH for j in run):  # "it is dangerous": a
        return ["word"] * len(run)  # remark, not a thing named; "tell you otherwise": no thing either
    last = "place" if reader.word(k) in LOCATIVE_PREPOSITIONS or k in moving else "object"
    return ["word"] * (len(run) - 1) + [last]


def _manner_adverb(reader: SentenceReader, run: list[int], kinds: list[str]) -> bool:
    """A lone unknown *-ly* word outside a noun phrase ("greet them warmly"): a manner, not an object ("the
    family" has its determiner; "to Italy" is a place)."""
    word = reader.word(run[0]) or ""
    return (len(run) == 1 and kinds[0] != "place" and len(word) > 4 and word.endswith("ly")
            and reader.word(run[0] - 1) not in DETERMINERS)


def _as_said(reader: SentenceReader, start: int, stop: int) -> str:
    """The tokens as typed, a colon kept between its numbers ("at 5:30"); characters the tokenizer dropped
    stay out (only words and marks reach a warning)."""
    parts: list[str] = []
    for k in range(start, stop):
        text = reader.tokens[k].text
        if parts and (text == ":" or parts[-1].endswith(":")):
            parts[-1] += text
        else:
            parts.append(text)
    return " ".join(parts)


def _runs(indices: list[int]) -> list[list[int]]:
    """Consecutive indices grouped."""
    runs: list[list[int]] = []
    for k in indices:
        if runs and runs[-1][-1] == k - 1:
            runs[-1].append(k)
        else:
            runs.append([k])
    return runs


def unused_words(reader: SentenceReader, part: Part, covered: set[int], heads: dict[int, str],
                 reported: Sequence[tuple[int, UnusedWord]], suggest: Suggester,
                 moving: set[int] = frozenset()) -> tuple[UnusedWord, ...]:  # type: ignore[assignment]
    """The unused words of one clause in token order: ``reported`` ones plus every uncovered content word.

    ``heads`` maps the token of each verb that named nothing to the verb as said ("turn off"); ``moving``
    holds the tokens of verbs that made a move.
    """
    found: list[tuple[int, UnusedWord]] = list(reported)
    skip = covered | {k for k, _ in reported}
    for i, stop in find_schedules(reader, part.start, part.end):
        if i in skip:
            continue  # inside quoted speech, or already reported
        words = " ".join(reader.word(k) or "" for k in range(i, stop))
        found.append((i, UnusedWord(word=words, kind="word", reason="is a schedule, which is not supported: the "
                                    "program does it once (sketch a loop to repeat it)")))
        skip = skip | set(range(i, stop))
    for i, stop in find_times(reader, part.start, part.end):
        if skip & set(range(i, stop)):
            continue  # inside quoted speech, a schedule, a name, or already reported
        found.append((i, UnusedWord(word=_as_said(reader, i, stop), kind="word", reason=_TIME)))
        skip = skip | set(range(i, stop))
    entity_starts = {e.start for e in reader.entities}
    for i, stop in _where_clauses(reader, part.start, part.end, entity_starts):
        if not skip & set(range(i, stop)):
            found.append((i, UnusedWord(word=_as_said(reader, i, stop), kind="word", reason=_WHERE)))
            skip = skip | set(range(i, stop))
    for i, stop in _quantified(reader, part.start, part.end):
        if not skip & set(range(i, stop)):
            reason = _ORDINAL if reader.word(i) in _ORDINALS else _EVERY
            found.append((i, UnusedWord(word=_as_said(reader, i, stop), kind="word", reason=reason)))
            skip = skip | set(range(i, stop))
    loose = []
    for k in range(part.start, part.end):
        if k in skip:
            continue
        if (number(reader.word(k)) or 0) > 1 and k + 1 in entity_starts:  # "put two toys in the chest"
            found.append((k, UnusedWord(word=reader.tokens[k].text, kind="word", reason=_QUANTITY)))
            continue
        if reader.word(k) in _SAID_OF:  # passed over like a grammar word, but it asked for something
            found.append((k, UnusedWord(word=reader.word(k) or "", kind="word", reason=_SAID_OF[reader.word(k)])))
            continue
        if not _is_content(reader, k) or _frame(reader, k):
            continue
        if k in heads:
            found.append((k, UnusedWord(word=heads[k], kind="verb", suggestions=suggest.lemmas_for(heads[k]))))
        else:
            loose.append(k)
    for run in _runs(loose):
        kinds = _kind(reader, run, entity_starts, moving)
        if _manner_adverb(reader, run, kinds):
            found.append((run[0], UnusedWord(word=reader.word(run[0]) or "", kind="word", reason=_MANNER)))
            continue
        for k, kind in zip(run, kinds):
            word = reader.word(k) or ""
            found.append((k, UnusedWord(word=word, kind=kind, suggestions=suggest.names_for(word))))  # type: ignore[arg-type]
    return tuple(_with_suggestions(w, suggest) for _, w in sorted(found, key=lambda f: f[0]))


def _where_clauses(reader: SentenceReader, start: int, end: int, entity_starts: set[int]) -> list[tuple[int, int]]:
    """Token ranges of "where <subject> <verb>" ("put the toys where they belong", "... where they go"): a place
    said by what happens there."""
    found = []
    for k in range(start, end - 2):
        if reader.word(k) == "where" and reader.word(k + 1) in SUBJECTS and reader.word(k + 2) is not None:
            stop = k + 3
            while stop < end and reader.word(stop) is not None and stop not in entity_starts:
                stop += 1
            found.append((k, stop))
    return found


def _quantified(reader: SentenceReader, start: int, end: int) -> list[tuple[int, int]]:
    """Token ranges of "all of" a category ("every room", "all the rooms", "each of the places", "everywhere",
    "everything") or of one picked by its order ("the second room", "the next room"):
    the category noun stands for one hole, so the quantifier would be lost."""
    found = []
    for k in range(start, end):
        word = reader.word(k)
        if word in ("everywhere", "everything"):
            found.append((k, k + 1))
        elif word in _ORDINALS and k + 1 < end and reader.word(k + 1) in _QUANTIFIED:  # "the second room"
            found.append((k, k + 2))
        elif word in _ALL:
            j = k + 1
            while j < end and reader.word(j) in ("the", "of"):
                j += 1
            if j < end and reader.word(j) in _QUANTIFIED:
                found.append((k, j + 1))
    return found


def _with_suggestions(word: UnusedWord, suggest: Suggester) -> UnusedWord:
    """A reported word given its suggestions when it has none yet."""
    if word.suggestions or suggest.knows(word.word):
        return word
    if word.kind == "verb":
        more = suggest.lemmas_for(word.word)
    elif word.kind in ("object", "place"):
        more = suggest.names_for(word.word)
    else:
        return word
    return word.model_copy(update={"suggestions": more}) if more else word
