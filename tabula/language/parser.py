"""Utterance -> :class:`~tabula.model.hints.Hints` for one domain (and optionally one world).

Each sentence is split into clauses (:mod:`tabula.language.clauses`); each command verb is read into
commands and constraints (:mod:`tabula.language.reading`), each event clause into its opener and
trigger; order constraints join clauses of a sentence (:mod:`tabula.language.order`); every word
nothing used is reported (:mod:`tabula.language.unused`). Entities no command, trigger or constraint
takes are detached; entities in speech or in an event's subject are not entities of the clause.
"""

from __future__ import annotations

import dataclasses
import functools
import threading
from bisect import bisect_left, bisect_right
from typing import Any, Sequence

from tabula.errors import InputError
from tabula.model.domain import Domain
from tabula.model.hints import ActionCall, Clause, Hints, Speech, UnusedWord
from tabula.model.world import World
from tabula.language.clauses import Part, SentenceReader, Verb
from tabula.language.corrections import Correction, find_corrections, take_back
from tabula.language.entities import EntityIndex, EntityMatch
from tabula.language.filling import best_filled
from tabula.language.lexicon import Lexicon
from tabula.language.order import Draft, order_constraints
from tabula.language.paths import negated_paths
from tabula.language.pronouns import Discourse, Mention, Pronouns
from tabula.language.reading import Reading, VerbContext, VerbReader
from tabula.language.tokens import Token, sentences, tokenize
from tabula.language.unused import Suggester, unused_words
from tabula.language.words import HEAR_VERBS, PRONOUN_AGREEMENT

__all__ = ["Parser", "parse_utterance", "MAX_UTTERANCE_CHARS", "MAX_UTTERANCE_WORDS"]

MAX_UTTERANCE_CHARS = 20_000
"""The longest utterance parsed, in characters (longer: InputError)."""

MAX_UTTERANCE_WORDS = 2_000
"""The most words an utterance may have (more: InputError)."""


def _check_length(text: str, tokens: Sequence[Token] | None = None) -> None:
    """InputError when the utterance is longer than the stated limits."""
    if len(text) > MAX_UTTERANCE_CHARS:
        raise InputError("utterance", f"{len(text)} characters", f"longer than {MAX_UTTERANCE_CHARS} characters")
    if tokens is not None:
        words = sum(t.is_word for t in tokens)
        if words > MAX_UTTERANCE_WORDS:
            raise InputError("utterance", f"{words} words", f"more than {MAX_UTTERANCE_WORDS} words")


class Parser:
    """A reusable parser for one domain and world; it keeps its entity index and verb matches.

    ``use_wordnet=False`` matches verbs by the domain's lemma lists only (no WordNet is loaded);
    otherwise WordNet is loaded on first need and a missing WordNet is a LanguageError.
    """

    def __init__(self, domain: Domain, world: World | None = None, *, use_wordnet: bool = True) -> None:
        self.domain = domain
        self.world = world
        self._entities = EntityIndex(domain, world, _stem)
        self._lexicon = Lexicon(domain, _wordnet_loader() if use_wordnet else None)
        self._verbs = VerbReader(domain, self._lexicon)
        lemmas = [lemma for a in domain.actions if a.is_command for lemma in a.lemmas]
        self._suggest = Suggester(self._entities.named, lemmas, self._entities.key)
        self._place = domain.action(domain.move_action).params[0].category

    def parse(self, text: str, previous: str | None = None) -> Hints:
        """The hints of one utterance: its clauses in order ("" has none); InputError past the length limits.
        ``previous`` is the utterance of the recording before it: a pronoun with no antecedent in ``text`` may
        point into it (docs/language.md, "Pronouns")."""
        discourse = Discourse(earlier=self.mentions(previous) if previous else (),
                              earlier_said=self.commands(previous) if previous else ())
        read, speech = [], []  # per sentence: (reader, corrections, drafts), and its speech tokens
        for n, reader, parts, spoken in self._sentences(text, discourse):
            markers = find_corrections(reader, spoken)
            read.append((reader, markers, [self._draft(reader, part, n, discourse, spoken, markers) for part in parts]))
            speech.append(spoken)
        clauses: list[Clause] = []
        for (reader, _, _), spoken, drafts in zip(read, speech, take_back(read)):
            clauses.extend(self._clause(reader, d, spoken) for d in order_constraints(drafts, self._place))
        return _patrols_until(Hints(clauses=tuple(clauses)))

    def commands(self, text: str) -> tuple:
        """The commands ``text`` says, in order: what "do it again" in the next recording repeats."""
        return tuple(h for clause in self.parse(text).clauses for h in clause.commands)

    def mentions(self, text: str) -> tuple[Mention, ...]:
        """The entities ``text`` names outside speech, in order: what a later pronoun may point to."""
        discourse = Discourse()
        for _ in self._sentences(text, discourse):
            pass
        return tuple(discourse.mentions)

    def _sentences(self, text: str, discourse: Discourse):
        """Each sentence of ``text`` read (number, reader, parts, speech tokens), its mentions added to ``discourse``."""
        _check_length(text)
        tokens = tokenize(text)
        _check_length(text, tokens)
        for n, sentence in enumerate(sentences(tokens)):
            reader = SentenceReader(text, sentence, self._entities.find(sentence), self._lexicon)
            parts = reader.parts()
            spoken = _spoken(parts)
            discourse.add(n, [e for e in reader.entities if e.start not in spoken], [reader.word(i) for i in range(len(sentence))])
            yield n, reader, parts, spoken

    # ------------------------------------------------------------ drafts

    def _draft(self, reader: SentenceReader, part: Part, sentence: int, discourse: Discourse, spoken: set[int],
               markers: Sequence[Correction] = ()) -> Draft:
        """The draft of one clause: its readings (command) or trigger (event). What "do the same" may repeat leaves
        out what a correction took back (:mod:`.corrections` takes it out of the clauses afterwards)."""
        text = part.text(reader.text, reader.tokens)
        if part.kind == "event":
            return self._event(reader, part, text, spoken)
        entities = _entities_in(reader.entities, part.start, part.end, spoken)
        starts = [e.start for e in entities]
        readings = []
        for verb in part.verbs:
            span = tuple(entities[bisect_right(starts, verb.index):bisect_left(starts, verb.end)])
            pronouns = Pronouns(discourse, sentence, [(k, reader.word(k)) for k in range(verb.index + 1, verb.end)
                                                      if reader.word(k) in PRONOUN_AGREEMENT and k not in spoken])
            for marker in markers:  # the corrections said before this verb, each once
                if marker.start < verb.index and (sentence, marker.start) not in discourse.corrected:
                    discourse.take_back_last()
                    discourse.corrected.add((sentence, marker.start))
            reading = self._verbs.read(VerbContext(reader, part, verb, span, pronouns, discourse.last_calls,
                                                   discourse.said_before(sentence)))
            if reading.commands:
                discourse.last_calls = reading.commands[-1].alternatives
            inside = any(m.start <= verb.index < m.end for m in markers)  # "no *wait*": a correction's own word
            discourse.said.append((sentence, () if inside else reading.commands))
            readings.append(reading)
        used = frozenset(e for r in readings for e in r.used)
        avoided, taken, read = negated_paths(reader, entities, self._place, used)
        return Draft(part, text, tuple(entities), readings=_greet_where_escorted(readings), constraints=avoided,
                     quiet=taken, covered=read)

    def _event(self, reader: SentenceReader, part: Part, text: str, spoken: set[int]) -> Draft:
        """An event clause: its trigger (if its verb names one and is not negated) and what it covers."""
        entities = _entities_in(reader.entities, part.subject_end, part.end, spoken)
        verb = part.verbs[0] if part.verbs else None
        opener = range(part.start, part.start + len((part.opener or "").split()))
        negated = verb is not None and reader.negator_before(verb.index) is not None
        trigger, used = (None, set()) if negated else self._trigger(verb, entities)
        covered = set(opener)
        reported: list[tuple[int, UnusedWord]] = []
        if trigger is not None and verb is not None:
            covered |= set(range(part.start, verb.index + 1)) | ({verb.particle_index} - {None})  # type: ignore[operator]
        elif negated and verb is not None:
            word = reader.word(verb.index) or ""
            reported.append((verb.index, UnusedWord(word=word, kind="verb",
                                                    reason="is a negated condition, which is not supported (say 'unless ...')")))
        return Draft(part, text, tuple(entities), trigger=trigger, trigger_used=frozenset(used),
                     covered=frozenset(covered), reported=tuple(reported))

    def _trigger(self, verb: Verb | None, entities: Sequence[EntityMatch]) -> tuple[ActionCall | None, set[EntityMatch]]:
        """The trigger an event verb names (hearing is someone saying) and the entities it uses."""
        if verb is None or verb.base is None:
            return None, set()
        base = "say" if verb.base in HEAR_VERBS else verb.base
        args = [e for e in entities if e.start > verb.index]
        speech = verb.speech.text if verb.speech else None
        filled = best_filled(self.domain, self._lexicon.actions(base, verb.particle, "trigger"), args, speech)
        if not filled:
            return None, set()
        return filled[0].call, set(filled[0].used)

    # ------------------------------------------------------------ clauses

    def _clause(self, reader: SentenceReader, draft: Draft, spoken: set[int]) -> Clause:
        """The clause model of a draft, with its detached entities and unused words."""
        part = draft.part
        used = set(draft.trigger_used) | set(draft.quiet)
        covered = set(draft.covered) | {k for e in reader.entities if part.start <= e.start < part.end
                                        for k in range(e.start, e.end)}
        if draft.trigger is not None and any(isinstance(a, Speech) for a in draft.trigger.args):
            covered |= {k for k in spoken if part.start <= k < part.end}
        reported = list(draft.reported)
        heads: dict[int, str] = {}
        for verb, reading in zip(part.verbs, draft.readings):
            used |= reading.used | reading.quiet
            covered |= reading.tokens | {k for e in reading.quiet for k in range(e.start, e.end)}
            reported += reading.unused
            if not reading.commands and not reading.constraints and verb.index not in reading.tokens:
                heads[verb.index] = reader.word(verb.index) + (f" {verb.particle}" if verb.particle else "")  # type: ignore[operator]
                covered |= {verb.particle_index} - {None}  # type: ignore[operator]
        if part.kind == "event" and draft.trigger is None:
            reported += _unused_condition(reader, part, draft, reported)
        unread = _unread_unless(part, draft, used)
        reported += unread
        moving = {v.index for v, r in zip(part.verbs, draft.readings)
                  if any(a.action == self.domain.move_action for h in r.commands for a in h.alternatives)}
        unused = unused_words(reader, part, covered, heads, reported, self._suggest, moving)
        detached = () if unread else tuple(dict.fromkeys(e.name for e in draft.entities if e not in used))
        constraints = tuple(dict.fromkeys(c for r in draft.readings for c in r.constraints)) + draft.constraints
        return Clause(text=draft.text, kind=part.kind, commands=tuple(h for r in draft.readings for h in r.commands),
                      detached=detached, trigger=draft.trigger, opener=part.opener, constraints=constraints,
                      unused=unused)


def _patrols_until(hints: Hints) -> Hints:
    """Each patrol constraint ends on the utterance's *until* events ("patrol the hallway until I say stop"
    asks for the patrol only until then)."""
    ends = tuple(trigger for opener, trigger in hints.events if opener == "until")
    if not ends or not any(c.kind == "patrol" for c in hints.constraints):
        return hints
    clauses = tuple(c.model_copy(update={"constraints": tuple(
        k.model_copy(update={"until": ends}) if k.kind == "patrol" else k for k in c.constraints)}) for c in hints.clauses)
    return hints.model_copy(update={"clauses": clauses})


def _greet_where_escorted(readings: Sequence[Reading]) -> tuple[Reading, ...]:
    """A greeting right before an escort greets the person escorted, where they are: the escort's move to the
    person comes first ("greet them and walk them to the bakery": moveTo(customer), say, moveTo(bakery)),
    not a greeting said before the robot reaches them."""
    out = list(readings)
    for i in range(1, len(out)):
        if out[i].rule == "escort" and out[i - 1].rule == "greeting" and len(out[i].commands) == 2:
            to_person, rest = out[i].commands[0], out[i].commands[1:]
            out[i - 1] = dataclasses.replace(out[i - 1], commands=(to_person, *out[i - 1].commands))
            out[i] = dataclasses.replace(out[i], commands=rest)
    return tuple(out)


def _unread_unless(part: Part, draft: Draft, used: set[EntityMatch]) -> list[tuple[int, UnusedWord]]:
    """The entities of an "unless" clause that names no event: reported, never detached — visiting what a
    negated condition names would do the opposite of what was said ("unless someone is in the garage")."""
    if part.kind != "event" or draft.trigger is not None or part.opener != "unless":
        return []
    return [(e.start, UnusedWord(word=e.name, kind="object", reason="is in an 'unless' condition the robot cannot "
                                 "check, so it is not visited")) for e in draft.entities if e not in used]


def _unused_condition(reader: SentenceReader, part: Part, draft: Draft,
                      reported: Sequence[tuple[int, UnusedWord]]) -> list[tuple[int, UnusedWord]]:
    """For an event clause with no trigger that no order constraint used: its verb, or else its opener."""
    verb = part.verbs[0] if part.verbs else None
    if verb is not None and (verb.index in draft.covered or any(k == verb.index for k, _ in reported)):
        return []
    if verb is not None and verb.base:
        return [(verb.index, UnusedWord(word=reader.word(verb.index) or "", kind="verb",
                                        reason="matched no event the robot can wait for"))]
    return [(part.start, UnusedWord(word=part.opener or "", kind="word",
                                    reason=f"opens a condition that names no event the robot can wait for: {draft.text!r}"))]


def _spoken(parts: Sequence[Part]) -> set[int]:
    """Token indices inside speech, over all clauses of a sentence."""
    return {k for p in parts for v in p.verbs if v.speech is not None for k in range(v.speech.start, v.speech.end)}


def _entities_in(entities: Sequence[EntityMatch], start: int, end: int, spoken: set[int]) -> list[EntityMatch]:
    """The entities of tokens ``start`` to ``end`` that are not inside speech (``entities`` are in order)."""
    first = bisect_left([e.start for e in entities], start)
    out = []
    for e in entities[first:]:
        if e.start >= end:
            break
        if e.end <= end and e.start not in spoken:
            out.append(e)
    return out


@functools.cache
def _stemmer() -> tuple[Any, threading.Lock]:
    """Porter's stemmer (Snowball's ``porter``, through PyStemmer) and the lock that keeps it to one thread at
    a time (a PyStemmer object is not thread-safe). Not Porter2 (Snowball's ``english``): it strips *-ly*, so
    "directly" would name the directions and "coldly" the cold groceries."""
    import Stemmer

    return Stemmer.Stemmer("porter"), threading.Lock()


@functools.lru_cache(maxsize=8192)
def _stem(word: str) -> str:
    """The Porter stem of a word (with a final *y* after a vowel kept), memoized: every parser stems the
    same catalog names."""
    stemmer, lock = _stemmer()
    with lock:
        return keep_y_after_vowel(word, stemmer.stemWord(word))


def keep_y_after_vowel(word: str, stem: str) -> str:
    """Porter's step 1c makes a final *y* an *i* after any vowel ("toy" -> "toi"), so a typed "toi" would be
    the toy without a word; Porter's own later rule, which nltk's stemmer follows, does so only after a
    consonant: such an *i* becomes a *y* again ("toys" -> "toy", "toi" stays "toi")."""
    n = len(stem)
    if n >= 2 and stem[-1] == "i" and stem[-2] in "aeiou" and word[n - 1:n] == "y" and word.startswith(stem[:-1]):
        return stem[:-1] + "y"
    return stem


def _wordnet_loader():
    """The process-wide table of WordNet's verbs, looked up when first called."""
    from tabula.language import verbtable

    return lambda: verbtable.load_verb_table()


def parse_utterance(text: str, domain: Domain, world: World | None = None, previous: str | None = None) -> Hints:
    """Parse one utterance for ``domain`` (and ``world``, whose names count as entities), after ``previous``."""
    return Parser(domain, world).parse(text, previous)
