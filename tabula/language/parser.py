"""Utterance -> :class:`~tabula.model.hints.Hints` for one domain (and optionally one world).

Each command verb yields a command hint whose alternatives are the actions it names, arguments
filled from the entities after it: each parameter takes the first unused entity of its category,
else a hole; a speech parameter takes the verb's speech and an action needing speech without any is
dropped (speech is never invented). Among the alternatives, those that use the most of what was
said (entities and speech) are kept, in domain order; after a say-verb ("say", "shout"...) only
actions taking speech are candidates when the domain has any. Entities no command or trigger takes are
detached; entities in speech or in an event's subject are not entities of the clause.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from tabula.model.domain import ActionSchema, Domain
from tabula.model.hints import ActionCall, Argument, Clause, CommandHint, Hints, Hole, Speech
from tabula.model.world import World
from tabula.language.clauses import Part, SentenceReader, SpeechSpan, Verb
from tabula.language.entities import EntityIndex, EntityMatch
from tabula.language.lexicon import Lexicon
from tabula.language.tokens import sentences, tokenize
from tabula.language.words import HEAR_VERBS, SAY_VERBS

__all__ = ["Parser", "parse_utterance"]


@dataclass(frozen=True)
class _Filled:
    """One alternative: the call, the entities it uses, and how much of the clause it uses."""

    call: ActionCall
    used: tuple[EntityMatch, ...]
    score: int


class Parser:
    """A reusable parser for one domain and world; it keeps its entity index and verb matches.

    ``use_wordnet=False`` matches verbs by the domain's lemma lists only (no WordNet is loaded);
    otherwise WordNet is loaded on first need and a missing WordNet is a LanguageError.
    """

    def __init__(self, domain: Domain, world: World | None = None, *, use_wordnet: bool = True) -> None:
        from tabula.language.wordnet import import_nltk

        import_nltk()
        from nltk.stem.porter import PorterStemmer

        self.domain = domain
        self.world = world
        stemmer = PorterStemmer()
        self._entities = EntityIndex(domain, world, stemmer.stem)
        self._lexicon = Lexicon(domain, _wordnet_loader() if use_wordnet else None)

    def parse(self, text: str) -> Hints:
        """The hints of one utterance: its clauses in order ("" has none)."""
        tokens = tokenize(text)
        clauses: list[Clause] = []
        for sentence in sentences(tokens):
            reader = SentenceReader(text, sentence, self._entities.find(sentence), self._lexicon)
            clauses.extend(self._clause(reader, part) for part in reader.parts())
        return Hints(clauses=tuple(clauses))

    # ------------------------------------------------------------ clauses

    def _clause(self, reader: SentenceReader, part: Part) -> Clause:
        """The clause model of one part of a sentence."""
        text = part.text(reader.text, reader.tokens)
        if part.kind == "event":
            return self._event(reader, part, text)
        return self._command_clause(reader, part, text)

    def _command_clause(self, reader: SentenceReader, part: Part, text: str) -> Clause:
        """A command clause: one hint per verb that names an action, the rest detached."""
        entities = _entities_in(reader.entities, part.start, part.end, part.verbs)
        commands: list[CommandHint] = []
        used: set[EntityMatch] = set()
        for verb in part.verbs:
            args = [e for e in entities if verb.index < e.start < verb.end]
            alternatives = self._alternatives(self._command_actions(verb), args, verb.speech)
            if alternatives:
                commands.append(CommandHint(alternatives=tuple(a.call for a in alternatives)))
                used.update(e for a in alternatives for e in a.used)
        return Clause(text=text, kind="command", commands=tuple(commands), detached=_detached(entities, used))

    def _command_actions(self, verb: Verb) -> tuple[str, ...]:
        """The actions a command verb names; a say-verb keeps only those that take speech, if any do."""
        actions = self._lexicon.actions(verb.base, verb.particle, "command")
        if verb.base in SAY_VERBS:
            speaking = tuple(a for a in actions if any(p.is_speech for p in self.domain.action(a).params))
            return speaking or actions
        return actions

    def _event(self, reader: SentenceReader, part: Part, text: str) -> Clause:
        """An event clause: its trigger (if its verb names one) and detached entities."""
        entities = _entities_in(reader.entities, part.subject_end, part.end, part.verbs)
        trigger, used = self._trigger(part.verbs[0] if part.verbs else None, entities)
        return Clause(text=text, kind="event", detached=_detached(entities, used), trigger=trigger)

    def _trigger(self, verb: Verb | None, entities: list[EntityMatch]) -> tuple[ActionCall | None, set[EntityMatch]]:
        """The trigger an event verb names (hearing is someone saying) and the entities it uses."""
        if verb is None or verb.base is None:
            return None, set()
        base = "say" if verb.base in HEAR_VERBS else verb.base
        args = [e for e in entities if e.start > verb.index]
        alternatives = self._alternatives(self._lexicon.actions(base, verb.particle, "trigger"), args, verb.speech)
        if not alternatives:
            return None, set()
        return alternatives[0].call, set(alternatives[0].used)

    # ------------------------------------------------------------ arguments

    def _alternatives(self, actions: Sequence[str], entities: list[EntityMatch], speech: SpeechSpan | None) -> list[_Filled]:
        """The actions filled with the clause's entities and speech; those using the most are kept."""
        filled = [f for f in (_fill(self.domain.action(a), entities, speech) for a in actions) if f is not None]
        best = max((f.score for f in filled), default=0)
        return [f for f in filled if f.score == best]


def _fill(action: ActionSchema, entities: list[EntityMatch], speech: SpeechSpan | None) -> _Filled | None:
    """``action`` with each parameter given the first unused entity of its category (or speech, or a hole)."""
    args: list[Argument] = []
    used: list[EntityMatch] = []
    for param in action.params:
        if param.is_speech:
            if speech is None:
                return None
            args.append(Speech(text=speech.text))
            continue
        entity = next((e for e in entities if e not in used and param.category in e.categories), None)
        if entity is None:
            args.append(Hole(category=param.category))
        else:
            args.append(entity.name)
            used.append(entity)
    score = len(used) + sum(isinstance(a, Speech) for a in args)
    return _Filled(ActionCall(action=action.name, args=tuple(args)), tuple(used), score)


def _entities_in(entities: Sequence[EntityMatch], start: int, end: int, verbs: Sequence[Verb]) -> list[EntityMatch]:
    """The entities of tokens ``start`` to ``end`` that are not inside speech."""
    spoken = [(v.speech.start, v.speech.end) for v in verbs if v.speech is not None]
    return [
        e for e in entities
        if start <= e.start and e.end <= end and not any(s <= e.start < t for s, t in spoken)
    ]


def _detached(entities: list[EntityMatch], used: set[EntityMatch]) -> tuple[str, ...]:
    """Names of the entities nothing used, first occurrence first."""
    return tuple(dict.fromkeys(e.name for e in entities if e not in used))


def _wordnet_loader():
    """The process-wide WordNet loader, looked up when first called."""
    from tabula.language import wordnet

    return lambda: wordnet.load_wordnet()


def parse_utterance(text: str, domain: Domain, world: World | None = None) -> Hints:
    """Parse one utterance for ``domain`` (and ``world``, whose names count as entities)."""
    return Parser(domain, world).parse(text)
