"""One sentence -> command and event clauses, each with its verbs, particles and speech.

* An event clause opens with *when, whenever, every time, each time, if, once, as soon as, after, before, until,
  unless* (followed, before any comma, by a verb) and runs over its subject and verb to a comma, *then*,
  *please*, another opener, or the first command verb in its base form ("when I arrive | bring in
  the groceries"). When its verb is a speech verb ("if they say yes") it ends where the speech ends.
* The rest are command clauses. Their verbs head commands; a verb that names no action heads one
  only at the start or after *and / then / ,* (so "go grab the toy" has two commands, "bring water"
  one).
* Speech follows *say, ask, speak, shout...* directly, and *tell, ask, warn, remind, inform* after the
  person spoken to ("tell them hello"); after *tell* a narrative cue ("about", "the story of") or a
  named entity means a narrative follows instead. Quoted speech is taken whole; unquoted speech runs to
  the end of the clause, or to *and / then / ,* followed by a command verb of the lemma lists (in an
  event clause also to a comma or such a verb alone).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Sequence

from tabula.language.counts import count_start
from tabula.language.entities import EntityMatch
from tabula.language.lexicon import Lexicon
from tabula.language.questions import QUESTION_WORDS
from tabula.language.spans import DETERMINERS
from tabula.language.tokens import Token, span_text
from tabula.language.words import (
    ADDRESS_VERBS,
    AVOID_PHRASES,
    ADDRESSEES,
    AUXILIARIES,
    BLOCKS_VERB,
    COMMAND_CUES,
    EDGE_WORDS,
    HEAR_SKIP,
    HEAR_VERBS,
    JOINERS,
    MULTIWORD_SUBORDINATORS,
    NARRATIVE_CUES,
    NEGATORS,
    PARTICLES,
    PRO_SPEECH,
    SAY_VERBS,
    SEQUENCE_FILLERS,
    SPEECH_OPENERS,
    SUBORDINATORS,
    VERBS_BUT_BEFORE_YOU,
    GIVING_VERBS, REPEATS, SERIAL_VERBS, SUBJECTS,
)

__all__ = ["SpeechSpan", "Verb", "Part", "SentenceReader", "SPEECH_TRIM"]

SPEECH_TRIM = " \t\n.,!?;:\"'“”‘’"
"""Characters trimmed from both ends of speech."""

_MULTIWORD_STARTS = frozenset(words[0] for words in MULTIWORD_SUBORDINATORS)
_ASK_CLAUSE = frozenset({"if", "whether"})


@dataclass(frozen=True)
class SpeechSpan:
    """Speech found at tokens ``start`` to ``end`` (exclusive)."""

    start: int
    end: int
    text: str


@dataclass(frozen=True)
class Verb:
    """A verb at token ``index`` (its base form ``base``); tokens up to ``end`` are its arguments."""

    index: int
    base: str | None
    end: int
    particle: str | None = None
    particle_index: int | None = None
    speech: SpeechSpan | None = None


@dataclass(frozen=True)
class Part:
    """A clause of a sentence: tokens ``start`` to ``end``; for an event, ``subject_end`` ends opener and subject."""

    kind: Literal["command", "event"]
    start: int
    end: int
    verbs: tuple[Verb, ...]
    subject_end: int = 0
    opener: str | None = None

    def text(self, text: str, tokens: Sequence[Token]) -> str:
        """The clause as typed, without edge punctuation and edge "and / then"."""
        first, last = self.start, self.end
        while first < last and (tokens[first].kind == "punct" or tokens[first].norm in EDGE_WORDS):
            first += 1
        while last > first and (tokens[last - 1].kind == "punct" or tokens[last - 1].norm in EDGE_WORDS):
            last -= 1
        return span_text(text, list(tokens[first:last]))


class SentenceReader:
    """Reads one sentence: its tokens, the entities found in them, and a domain lexicon."""

    def __init__(self, text: str, tokens: Sequence[Token], entities: Sequence[EntityMatch], lexicon: Lexicon) -> None:
        self.text = text
        self.tokens = tokens
        self.entities = entities
        self._lex = lexicon
        self._entity_at = {i: e for e in entities for i in range(e.start, e.end)}
        self._verb_cache: dict[int, str | None] = {}
        self._verbal_ahead: list[bool] | None = None

    # ------------------------------------------------------------ token tests

    def word(self, i: int) -> str | None:
        """The normalised word at ``i``, or None for punctuation, quotes and out of range."""
        if 0 <= i < len(self.tokens) and self.tokens[i].is_word:
            return self.tokens[i].norm
        return None

    def is_punct(self, i: int) -> bool:
        """True for a punctuation token (a comma or colon: sentence marks are already gone)."""
        return 0 <= i < len(self.tokens) and self.tokens[i].kind == "punct"

    def verb_at(self, i: int) -> str | None:
        """The base form of the verb at ``i``, or None if the token cannot be a verb there (cached)."""
        if i not in self._verb_cache:
            word = self.word(i)
            blocked = word is None or i in self._entity_at or self.word(i - 1) in BLOCKS_VERB
            if not blocked and word == "do" and self.repeat_length(i):
                self._verb_cache[i] = "do"
            elif not blocked and word in VERBS_BUT_BEFORE_YOU:
                self._verb_cache[i] = None if self.word(i + 1) in ("you", "u", "ya") else word
            else:
                self._verb_cache[i] = None if blocked else self._lex.base_form(word)  # type: ignore[arg-type]
        return self._verb_cache[i]

    def repeat_length(self, i: int) -> int:
        """How many words after *do* at ``i`` make it the commands said before (:data:`REPEATS`; 0: none)."""
        if self.word(i) != "do":
            return 0
        for words in REPEATS:
            if tuple(self.word(i + 1 + k) for k in range(len(words))) == words:
                return len(words)
        return 0

    def is_negator(self, i: int) -> bool:
        """True for a word that negates the verb after it: not, never, don't, without..."""
        token = self.tokens[i] if 0 <= i < len(self.tokens) else None
        return token is not None and token.is_word and token.text.lower().replace("’", "'") in NEGATORS

    def negated_verb_after(self, k: int) -> int | None:
        """The index of the verb a negator at ``k`` negates ("do not go", "never go"), if one follows."""
        if self.word(k) == "do" and self.is_negator(k + 1):
            k += 1
        if not self.is_negator(k):
            return None
        j = k + 1
        while self.word(j) in ("ever", "even", "please", "just"):
            j += 1
        return j if self.verb_at(j) else None

    def _verbal_from(self, j: int) -> bool:
        """True when an auxiliary or a verb stands at ``j`` or later, before any punctuation (one pass)."""
        if self._verbal_ahead is None:
            ahead = [False] * (len(self.tokens) + 1)
            for k in range(len(self.tokens) - 1, -1, -1):
                ahead[k] = not self.is_punct(k) and (self.is_auxiliary(k) or bool(self.verb_at(k)) or ahead[k + 1])
            self._verbal_ahead = ahead
        return 0 <= j < len(self._verbal_ahead) and self._verbal_ahead[j]

    def _is_base(self, i: int, verb: str | None) -> bool:
        """True when the token at ``i`` is the verb in its base (imperative) form."""
        return verb is not None and self.word(i) == verb

    def _adjacent_particle(self, i: int, verb: str, limit: int) -> str | None:
        """The particle right after the verb when the two form a known phrasal verb."""
        particle = self.word(i + 1)
        if i + 1 < limit and particle in PARTICLES and self._lex.is_phrase(verb, particle):
            return particle
        return None

    def command_verb_at(self, i: int) -> str | None:
        """A base-form verb at ``i`` that names a command of the domain ("say", "bring")."""
        verb = self.verb_at(i)
        if not self._is_base(i, verb):
            return None
        particle = self._adjacent_particle(i, verb, len(self.tokens))
        return verb if self._lex.actions(verb, particle, "command") else None

    def _lemma_command_at(self, i: int) -> bool:
        """True for a base-form verb that a command action lists among its lemmas, or a giving verb the argument
        roles read ("say welcome and give them a basket")."""
        verb = self.verb_at(i)
        return self._is_base(i, verb) and (self._lex.in_lemma_list(verb, "command") or verb in GIVING_VERBS)

    def is_auxiliary(self, i: int) -> bool:
        """True for an auxiliary or copula: is, can, I'm."""
        token = self.tokens[i] if 0 <= i < len(self.tokens) else None
        if token is None or not token.is_word:
            return False
        low = token.text.lower().replace("’", "'")
        return token.norm in AUXILIARIES or low.endswith(("'m", "'re", "'s"))

    # ------------------------------------------------------------ openers

    def opener_length(self, i: int) -> int:
        """How many tokens open an event clause at ``i`` (0: none)."""
        length = self._opener_words(i)
        if not length or (self.word(i), self.word(i + 1)) in SEQUENCE_FILLERS or self._asked(i):
            return 0
        return length if self._verbal_from(i + length) else 0

    def _opener_words(self, i: int) -> int:
        """How many words of an opener stand at ``i``, verb or no verb."""
        word = self.word(i)
        for words in MULTIWORD_SUBORDINATORS if word in _MULTIWORD_STARTS else ():
            if tuple(self.word(i + k) for k in range(len(words))) == words:
                return len(words)
        return 1 if word in SUBORDINATORS else 0

    def _asked(self, i: int) -> bool:
        """ "say when you are ready", "ask (them / the visitor) if ...": what is said, not a condition."""
        if self.verb_at(i - 1) in SAY_VERBS:
            return True
        if self.word(i) not in _ASK_CLAUSE:
            return False
        if self.word(i - 1) in ADDRESSEES:
            return self.verb_at(i - 2) == "ask"
        person = self._entity_at.get(i - 1)
        if person is None or person.end != i or "person" not in person.categories:
            # "ask the nurse if ...": someone the world need not know, spoken to
            return any(self.word(i - 1 - size) in DETERMINERS and self.verb_at(i - 2 - size) == "ask"
                       and self._unnamed(i - size, i) for size in (0, 1))
        j = person.start - 1 - (self.word(person.start - 1) in DETERMINERS)
        return self.verb_at(j) == "ask"

    def _unnamed(self, start: int, end: int) -> bool:
        """Tokens ``start`` to ``end`` are words of no entity but a person."""
        return all(self.word(k) is not None and self.word(k) not in _ASK_CLAUSE | QUESTION_WORDS
                   and ("person" in self._entity_at[k].categories if k in self._entity_at else True)
                   for k in range(start, end))

    # ------------------------------------------------------------ parts

    def parts(self) -> list[Part]:
        """The clauses of the sentence in order."""
        parts: list[Part] = []
        start = i = 0
        while i < len(self.tokens):
            length = self.opener_length(i)
            if not length:
                i += 1
                continue
            if start < i:
                parts.append(self.command(start, i))
            event = self.event(i, length)
            parts.append(event)
            start = i = event.end
        if start < len(self.tokens):
            parts.append(self.command(start, len(self.tokens)))
        return [p for p in parts if p.text(self.text, self.tokens)]

    def event(self, start: int, opener: int) -> Part:
        """The event clause opened at ``start`` by ``opener`` tokens."""
        words = " ".join(self.word(k) or "" for k in range(start, start + opener))
        index, verb = self._event_verb(start + opener)
        if index is None:
            end = self._event_end(start + opener)
            return Part("event", start, end, (), end, words)
        particle = self._adjacent_particle(index, verb, len(self.tokens)) if verb else None
        after = index + (2 if particle else 1)
        speech = self.speech(index, verb, len(self.tokens), event=True) if verb else None
        end = speech.end if speech else self._event_end(after)
        verbs = (Verb(index, verb, end, particle, index + 1 if particle else None, speech),)
        return Part("event", start, end, verbs, index, words)

    def _event_verb(self, j: int) -> tuple[int | None, str | None]:
        """The event's verb after its subject: (index, base), base None for a bare auxiliary."""
        while j < len(self.tokens) and not self.is_punct(j):
            negated = self.negated_verb_after(j)
            if negated is not None:
                return negated, self.verb_at(negated)  # "if they don't answer": the negated verb (no trigger)
            if self.is_auxiliary(j):
                k = j + 1 + (self.word(j + 1) == "not")
                verb = self.verb_at(k)
                return (k, verb) if verb and not self._is_base(k, verb) else (j, None)
            verb = self.verb_at(j)
            if verb:
                return j, verb
            j += 1
        return None, None

    def _event_end(self, k: int) -> int:
        """Where an event clause without speech ends, scanning from ``k``."""
        while k < len(self.tokens):
            if self.is_punct(k) or self.word(k) in COMMAND_CUES or self.opener_length(k) or self.command_verb_at(k):
                return k
            after = self.negated_verb_after(k)
            if after is not None and self.command_verb_at(after):
                return k  # "when I arrive don't go in": the negation belongs to the command
            k += 1
        return k

    def command(self, start: int, end: int) -> Part:
        """The command clause of tokens ``start`` to ``end``, with a verb for each command."""
        heads: list[tuple[int, str, SpeechSpan | None]] = []
        k = start
        while k < end:
            verb = self.verb_at(k)
            if verb is None or not self._heads_command(k, verb, bool(heads), end):
                k += 1
                continue
            speech = self.speech(k, verb, end, event=False)
            heads.append((k, verb, speech))
            k = speech.end if speech else k + 1
        return Part("command", start, end, self._verbs(heads, end))

    def _heads_command(self, k: int, verb: str, after_head: bool, end: int) -> bool:
        """Whether the verb at ``k`` heads a command of its own (a negated verb always does)."""
        if not after_head or self._joined(k) or self.negator_before(k) is not None or self.avoid_at(k):
            return True
        if self.word(k - 1) in SUBJECTS:  # "put the toys where they go": said of them, not to the robot
            return False
        if self.repeat_length(k) or self.word(k - 1) in SERIAL_VERBS:  # "go get the groceries": get heads
            return True
        # unjoined, only a verb that names a command outright (not through a broader sense) heads one of its own:
        # "go to the charging station" is one move ("station" is a verb whose hypernym is a move)
        particle = self._adjacent_particle(k, verb, end)
        return bool(self._lex.actions(verb, particle, "command")) and not self._lex.broadened(verb, particle)

    def avoid_at(self, k: int) -> int:
        """The length of an avoid phrase ("avoid", "stay away from") starting at ``k`` (0: none)."""
        for phrase in AVOID_PHRASES:
            if tuple(self.word(k + n) for n in range(len(phrase))) == phrase:
                return len(phrase)
        return 0

    def negator_before(self, k: int) -> int | None:
        """The negator right before the verb at ``k`` ("don't go", "do not ever go", "without going")."""
        j = k - 1
        while self.word(j) in ("ever", "even", "please", "just"):
            j -= 1
        return j if j >= 0 and self.is_negator(j) and self.negated_verb_after(j - (self.word(j - 1) == "do")) == k else None

    def _joined(self, k: int) -> bool:
        """True when 'and', 'then' or a comma stands before ``k`` (a negator between them allowed)."""
        negator = self.negator_before(k)
        if negator is not None:
            k = negator - (self.word(negator - 1) == "do")
        before = self.tokens[k - 1] if k > 0 else None
        return before is not None and (before.norm in JOINERS or before.text in JOINERS)

    def _verbs(self, heads: list[tuple[int, str, SpeechSpan | None]], end: int) -> tuple[Verb, ...]:
        """The command verbs, each with its argument span and particle."""
        verbs = []
        for n, (index, base, speech) in enumerate(heads):
            span_end = heads[n + 1][0] if n + 1 < len(heads) else end
            particle, where = self._particle(index, base, span_end, speech)
            verbs.append(Verb(index, base, span_end, particle, where, speech))
        return tuple(verbs)

    def _particle(self, index: int, verb: str, end: int, speech: SpeechSpan | None) -> tuple[str | None, int | None]:
        """A particle of a phrasal verb: next to it ("pick up the toy") or after its object ("bring them in")."""
        adjacent = self._adjacent_particle(index, verb, end)
        if adjacent:
            return adjacent, index + 1
        stop = speech.start if speech else end
        for q in range(index + 2, stop):
            word = self.word(q)
            if word in PARTICLES and q not in self._entity_at and self._particle_ends(q, stop):
                if self._lex.is_phrase(verb, word):
                    return word, q
        return None, None

    def _particle_ends(self, q: int, stop: int) -> bool:
        """A particle after the object ends the phrase: clause end, punctuation or another particle follows."""
        nxt = q + 1
        return nxt >= stop or self.tokens[nxt].kind == "punct" or self.word(nxt) in PARTICLES or self.word(nxt) in JOINERS

    # ------------------------------------------------------------ speech

    def speech(self, index: int, verb: str, limit: int, event: bool) -> SpeechSpan | None:
        """The speech a speech verb at ``index`` takes, or None."""
        if verb not in SAY_VERBS and verb not in ADDRESS_VERBS and verb not in HEAR_VERBS:
            return None
        s = index + 1
        if verb in HEAR_VERBS:
            while self.word(s) in HEAR_SKIP:
                s += 1
        if event and verb == "ask" and self.word(s) == "for":  # "if a customer asks for help": "help" is heard
            s += 1
        addressed = self._addressee(s)
        if verb in ADDRESS_VERBS and verb not in SAY_VERBS:
            if addressed is None:
                return None
            s = addressed
        elif addressed is not None and verb == "ask":
            s = addressed
        found = self._speech_from(s, limit, event, narrative_check=verb in ADDRESS_VERBS and verb not in SAY_VERBS)
        if found is not None and verb in SAY_VERBS and self.tokens[found.start].kind != "quote":
            found = self._without_addressee(found)
        return found

    def _without_addressee(self, speech: SpeechSpan) -> SpeechSpan | None:
        """Unquoted speech without a last "to <the person spoken to>": "say hello to the person" says "hello" (the
        person is then an entity of the clause, visited); "say welcome to the store" keeps its words."""
        end = speech.end
        while end > speech.start and self.word(end - 1) is None:
            end -= 1
        for k in range(speech.start + 1, end):
            if self.word(k) == "to" and self._addressee(k + 1) == end and self.word(k + 1) not in ("you",):
                k = count_start(self, speech.start, k)  # "say hello three times to the person"
                text = span_text(self.text, list(self.tokens[speech.start:k])).strip(SPEECH_TRIM)
                return SpeechSpan(speech.start, k, text) if text else None
        return speech

    def _speech_from(self, s: int, limit: int, event: bool, narrative_check: bool) -> SpeechSpan | None:
        """The speech starting at ``s``: a quote, or words up to where speech ends ("that" and a clause is speech,
        never a narrative: "tell the visitor that the elevator is broken")."""
        opened = s
        while s < limit and (self.word(s) in SPEECH_OPENERS or (self.tokens[s].text in SPEECH_OPENERS)):
            s += 1
        if s > opened and self.word(opened) == "that" and self._verbal_from(s):
            narrative_check = False
        if s < limit and self.tokens[s].kind == "quote":
            text = self.tokens[s].quoted.strip(SPEECH_TRIM)
            return SpeechSpan(s, s + 1, " ".join(text.split())) if text else None
        end = count_start(self, s, self._speech_end(s, limit, event))
        if narrative_check and self._narrative(s, end):
            return None
        if s < end and all(self.word(k) in PRO_SPEECH for k in range(s, end)):
            return None  # "unless I tell you otherwise", "say something": no words to say or to hear
        text = span_text(self.text, list(self.tokens[s:end])).strip(SPEECH_TRIM)
        return SpeechSpan(s, end, text) if text else None

    def _addressee(self, s: int) -> int | None:
        """The index after the person spoken to at ``s`` ("them", "the person"), or None."""
        if self.word(s) in ADDRESSEES:
            return s + 1
        at = s + 1 if self.word(s) in DETERMINERS else s
        entity = self._entity_at.get(at)
        if entity is not None and entity.start == at and "person" in entity.categories:
            return entity.end
        if at == s:
            return None
        for size in (1, 2):  # "the nurse if ...", "the new visitor what ...": someone the world need not know
            k = at + size
            question = self.word(k) in _ASK_CLAUSE | QUESTION_WORDS
            request = self.word(k) == "to" and self.verb_at(k + 1) is not None
            said = self.word(k) == "that" and self._verbal_from(k + 1)  # "tell the nurse that the patient is awake"
            if (question or request or said) and self._unnamed(at, k):
                return k
        return None

    def _narrative(self, s: int, end: int) -> bool:
        """True when 'tell <person>' is followed by a narrative, not by speech ("to" and a verb: a request)."""
        if self.word(s) == "to" and self.verb_at(s + 1):
            return False
        if any(self.word(k) in NARRATIVE_CUES for k in (s, s + 1) if k < end):
            return True
        return any(s <= e.start < end for e in self.entities)

    def _speech_end(self, s: int, limit: int, event: bool) -> int:
        """Where unquoted speech starting at ``s`` ends."""
        for k in range(s, limit):
            token = self.tokens[k]
            if event and (token.text == "," or token.norm == "then"):
                return k
            if k > s and (token.norm in JOINERS or token.text in JOINERS) and self._command_follows(k, limit):
                return k
            if event and k > s and self._lemma_command_at(k):
                return k
        return limit

    def _command_follows(self, k: int, limit: int) -> bool:
        """True when a lemma-listed command verb (perhaps negated) follows the joining words at ``k``."""
        while k < limit and (self.tokens[k].norm in JOINERS or self.tokens[k].text in JOINERS):
            k += 1
        negated = self.negated_verb_after(k)
        if negated is not None:
            k = negated
        return k < limit and (self._lemma_command_at(k) or bool(self.repeat_length(k)))
