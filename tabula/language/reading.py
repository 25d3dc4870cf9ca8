"""One command verb -> its commands, constraints and reports (docs/language.md).

Two verbs stand for something else first: *do the same (with X)* / *do it again* repeats the commands said before
it, and *go / come* right before another verb leaves the command to that verb.

The readings are tried in this order; the first that applies wins:

1. **avoid** — *avoid X*, *stay away from X*, *keep out of X*...: an avoid constraint on the places X.
2. **patrol** — *patrol X*, *keep checking X*, *keep an eye on X*, *repeatedly visit X*: one move to each
   place X and a patrol constraint on them.
3. **role** — delivery, escort, narrative delivery (:mod:`tabula.language.roles`).
4. **plain** — the actions the verb names, filled from the span (greetings get their fixed text),
   repeated for coordinated entities (*and*: one more command each, *or*: one more alternative each).

Then excluded entities (*but not X*) become avoid or forbid constraints, a count repeats the commands,
a command whose object is an unknown word is dropped (never filled with something else: the word is
reported), and a negated verb turns its commands into constraints: moves into an avoid constraint
on their places, other actions into forbid constraints; it leaves no command. Last, what the reading cannot
honour is reported (:mod:`tabula.language.caveats`: the speaker, places said by other places, remarks, verbs read
through a broader sense).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Sequence

from tabula.model.domain import Domain
from tabula.model.hints import ActionCall, CommandHint, Constraint, Hole, Speech, UnusedWord
from tabula.language.caveats import Caveats, moves_of
from tabula.language.clauses import Part, SentenceReader, Verb
from tabula.language.counts import find_count, number
from tabula.language.entities import EntityMatch
from tabula.language.filling import Filled, best_filled, substitute_pair
from tabula.language.lexicon import Lexicon
from tabula.language.pronouns import Pronouns
from tabula.language.questions import direct_speech
from tabula.language.roles import RoleReading, Roles, speech_actions
from tabula.language.spans import DETERMINERS, SpanEntity, lead_index, span_roles
from tabula.language.tokens import span_text
from tabula.language.words import (
    ADDRESSEES, ASPECT_VERBS, AVOID_PHRASES, CHECK_VERBS, CLOSED_WORDS, DELIVERY_VERBS, DESTINATION_PREPOSITIONS,
    EDGE_WORDS, ESCORT_VERBS, GREETINGS, HEDGES, LOCATIVE_PREPOSITIONS, MANNER_WORDS, MAX_REPEAT,
    NARRATIVE_DELIVERY_VERBS, NEGATION_CANCELLERS, NEGATION_GAP, PATROL_ADVERB_PHRASES, PATROL_ADVERBS, PATROL_PHRASES,
    PATROL_VERBS, PRONOUN_AGREEMENT, SAY_VERBS, SERIAL_VERBS,
)

__all__ = ["Reading", "VerbContext", "VerbReader"]

_GIVE_VERBS = frozenset({"give", "hand", "pass", "bring"})
_BEFORE_THE_OBJECT = MANNER_WORDS | HEDGES | {"please", "kindly", "just", "also", "now", "immediately", "really"}
"""Words that may stand between a verb and its direct object ("bring quickly the groceries to the kitchen")."""
_OBJECT_PREPOSITIONS = DESTINATION_PREPOSITIONS | {"in", "on"}
_PATROL_PHRASE_STARTS = frozenset(words[0] for words in PATROL_ADVERB_PHRASES)
_ARGUMENT_PREPOSITIONS = _OBJECT_PREPOSITIONS | {"about", "of"}
"""Words after which an unknown word stands where an argument would ("tell them about the sale", "the story of
Pinocchio")."""


@dataclass(frozen=True)
class Reading:
    """What one command verb contributes to its clause.

    ``used`` entities are in the commands; ``quiet`` ones were taken by a constraint (never detached);
    ``tokens`` were read (verb, particle, cue words); ``unused`` are reports made here, with their token.
    ``moves`` / ``avoided`` are the places moved to / avoided, for order constraints (``relations``).
    """

    commands: tuple[CommandHint, ...] = ()
    constraints: tuple[Constraint, ...] = ()
    used: frozenset[EntityMatch] = frozenset()
    quiet: frozenset[EntityMatch] = frozenset()
    tokens: frozenset[int] = frozenset()
    unused: tuple[tuple[int, UnusedWord], ...] = ()
    moves: tuple[str, ...] = ()
    avoided: tuple[str, ...] = ()
    relations: tuple[tuple[str, EntityMatch], ...] = ()
    negated: bool = False
    rule: str = ""
    text: str = ""


@dataclass(frozen=True)
class VerbContext:
    """A command verb in its sentence: the span's entities, its pronouns and the command said before it."""

    reader: SentenceReader
    part: Part
    verb: Verb
    entities: tuple[EntityMatch, ...]
    pronouns: Pronouns
    previous: tuple[ActionCall, ...]
    earlier: tuple[CommandHint, ...] = ()
    """The commands said before the verb (this sentence's, or else the last earlier sentence's): "do the same"."""

    @property
    def verb_tokens(self) -> frozenset[int]:
        v = self.verb
        return frozenset({v.index} | ({v.particle_index} if v.particle_index is not None else set()))

    @property
    def last_verb_token(self) -> int:
        """The verb's own last token: its particle when the particle is next to it."""
        v = self.verb
        return v.index + 1 if v.particle_index == v.index + 1 else v.index

    def text_from(self, start: int) -> str:
        """The words from ``start`` to the end of the verb's span, without edge joiners."""
        tokens = self.reader.tokens
        end = self.verb.end
        while end > start and (tokens[end - 1].kind == "punct" or tokens[end - 1].norm in EDGE_WORDS):
            end -= 1
        return span_text(self.reader.text, list(tokens[start:end]))


def _unique(items: Sequence) -> tuple:
    return tuple(dict.fromkeys(items))


class VerbReader:
    """Reads command verbs for one domain (see the module docstring for the order of readings)."""

    def __init__(self, domain: Domain, lexicon: Lexicon) -> None:
        self.domain = domain
        self.lexicon = lexicon
        self.move = domain.move_action
        self.place_category = domain.action(domain.move_action).params[0].category
        self.roles = Roles(domain, self._tell)
        self.caveats = Caveats(self.move, self.place_category, lexicon, self.command_actions)

    # ------------------------------------------------------------ the verb

    def read(self, ctx: VerbContext) -> Reading:
        """The reading of one command verb."""
        if ctx.verb.base == "do" and ctx.reader.repeat_length(ctx.verb.index):
            return self._repeat(ctx)
        if ctx.reader.word(ctx.verb.index) in SERIAL_VERBS and any(v.index == ctx.verb.index + 1
                                                                   for v in ctx.part.verbs):
            return Reading(tokens=ctx.verb_tokens, text=ctx.text_from(ctx.verb.index))  # "go get": the next verb
        roles = span_roles(ctx.reader, ctx.entities, ctx.verb.index)
        args = [s.entity for s in roles if s.role == "argument"]
        joined = [s for s in roles if s.role in ("and", "or")]
        negator = self._negator(ctx)
        everything = args + [s.entity for s in joined]
        reading = self._avoid(ctx, everything) or (None if negator is not None else self._patrol(ctx, everything))
        if reading is None:
            reading = self._role(ctx, args, joined) or self._plain(ctx, args, joined)
            reading = self._excluding(ctx, reading, [s.entity for s in roles if s.role == "excluded"])
            reading = self._known_objects(ctx, self._counted(ctx, reading))
            if negator is not None:
                reading = self._negate(ctx, reading, negator)
            else:
                reading = self.caveats.relative_places(ctx, self.caveats.speaker(ctx, reading))
        relations = tuple((s.role, s.entity) for s in roles if s.role in ("before", "after", "until"))
        reading = self.caveats.remarks(ctx, self.caveats.broadened(ctx, reading),
                                       [s.entity for s in roles if s.role == "remark"])
        return replace(reading, relations=relations, negated=negator is not None,
                       text=reading.text or ctx.text_from(ctx.verb.index if negator is None else negator))

    def _negator(self, ctx: VerbContext) -> int | None:
        """The negator of the verb: "don't go", "never go", "I don't want you to go", "without going"."""
        reader, j = ctx.reader, ctx.verb.index - 1
        while j >= ctx.part.start:
            if reader.is_negator(j):
                return j
            word = reader.word(j)
            if word in NEGATION_CANCELLERS or word not in NEGATION_GAP:
                return None
            j -= 1
        return None

    # ------------------------------------------------------------ avoid and patrol

    def _phrase_at(self, ctx: VerbContext, phrases: Sequence[tuple[str, ...]]) -> int:
        """The length of the first of ``phrases`` standing at the verb (0: none)."""
        reader, i = ctx.reader, ctx.verb.index
        first = reader.word(i)
        for phrase in phrases:
            if phrase[0] == first and tuple(reader.word(i + k) for k in range(len(phrase))) == phrase:
                return len(phrase)
        return 0

    def _places(self, entities: Sequence[EntityMatch]) -> list[EntityMatch]:
        return [e for e in entities if self.place_category in e.categories]

    def _avoid(self, ctx: VerbContext, entities: list[EntityMatch]) -> Reading | None:
        """*avoid / stay away from / keep out of* the places: an avoid constraint."""
        length = self._phrase_at(ctx, AVOID_PHRASES)
        places = self._places(entities)
        if not length or not places:
            return None
        names = _unique(e.name for e in places)
        text = ctx.text_from(ctx.verb.index)
        return Reading(constraints=(Constraint(kind="avoid", places=names, text=text),), quiet=frozenset(places),
                       tokens=frozenset(range(ctx.verb.index, ctx.verb.index + length)), avoided=names, rule="avoid",
                       text=text)

    def _patrol_cue(self, ctx: VerbContext) -> tuple[int, ...]:
        """The words that make the verb a patrol, or ()."""
        reader, v = ctx.reader, ctx.verb
        length = self._phrase_at(ctx, PATROL_PHRASES)
        if length:
            return tuple(range(v.index, v.index + length))
        if v.base in PATROL_VERBS:
            return (v.index,)
        before = v.index - 1 - (reader.word(v.index - 1) == "on")
        gerund = (reader.word(v.index) or "").endswith("ing")
        if gerund and reader.verb_at(before) in ASPECT_VERBS and before >= ctx.part.start:
            return (before, v.index)
        moving = v.base in CHECK_VERBS or self.move in self.lexicon.actions(v.base or "", v.particle, "command")
        adverbs = tuple(k for k in range(max(ctx.part.start, v.index - 1), v.end) if reader.word(k) in PATROL_ADVERBS)
        for k in range(v.index + 1, v.end):
            for words in PATROL_ADVERB_PHRASES if moving and reader.word(k) in _PATROL_PHRASE_STARTS else ():
                if tuple(reader.word(k + j) for j in range(len(words))) == words:
                    adverbs += tuple(range(k, k + len(words)))
        return adverbs + (v.index,) if adverbs and moving else ()

    def _patrol(self, ctx: VerbContext, entities: list[EntityMatch]) -> Reading | None:
        """A patrol: one move to each place, and a patrol constraint on them all."""
        cue = self._patrol_cue(ctx)
        places = self._places(entities)
        if not cue or not places:
            return None
        names = _unique(e.name for e in places)
        hints = tuple(CommandHint(alternatives=(ActionCall(action=self.move, args=(n,)),)) for n in names)
        text = ctx.text_from(min(cue))
        return Reading(commands=hints, constraints=(Constraint(kind="patrol", places=names, text=text),),
                       used=frozenset(places), tokens=frozenset(cue) | ctx.verb_tokens, moves=names, rule="patrol",
                       text=text)

    # ------------------------------------------------------------ roles

    def _repeat(self, ctx: VerbContext) -> Reading:
        """*do the same (with / for X)*, *do it again*: the commands said before it again — with X, those that name
        something X can stand for, X in its place ("pick up the toy and put it in the chest, then do the same with
        the groceries": grab and put the groceries). Nothing to repeat, or nothing X fits, is reported."""
        i = ctx.verb.index
        stop = i + 1 + ctx.reader.repeat_length(i)
        tokens = frozenset(range(i, stop))
        said = " ".join(ctx.reader.tokens[k].text for k in range(i, stop))
        text = ctx.text_from(i)
        if not ctx.earlier:
            report = UnusedWord(word=said, kind="word", reason="repeats nothing said before it: not done")
            return Reading(tokens=tokens, unused=((i, report),), text=text)
        instead = next((e for e in ctx.entities if e.start >= stop), None)
        if instead is None:
            return Reading(commands=ctx.earlier, tokens=tokens, moves=self._moves(ctx.earlier), text=text)
        replaced = self._replaced_by(ctx.earlier, instead)
        if replaced is None:
            report = UnusedWord(word=instead.name, kind="object",
                                reason=f"fits no argument of the commands said before: {said!r} was not done")
            return Reading(tokens=tokens, quiet=frozenset({instead}), unused=((instead.start, report),), text=text)
        hints = tuple(CommandHint(alternatives=tuple(
            c.model_copy(update={"args": tuple(instead.name if a == replaced else a for a in c.args)})
            for c in h.alternatives)) for h in ctx.earlier if any(replaced in c.args for c in h.alternatives))
        return Reading(commands=hints, used=frozenset({instead}), tokens=tokens, moves=self._moves(hints), text=text)

    def _replaced_by(self, hints: Sequence[CommandHint], entity: EntityMatch) -> str | None:
        """The first argument of ``hints`` (in order) that ``entity`` can stand for: a name, of a parameter whose
        category is one of the entity's, and not the entity itself."""
        for h in hints:
            for call in h.alternatives:
                for param, arg in zip(self.domain.action(call.action).params, call.args):
                    if isinstance(arg, str) and not param.is_speech and param.category in entity.categories \
                            and arg != entity.name:
                        return arg
        return None

    def _tell(self, entities: list[EntityMatch]) -> tuple[tuple[ActionCall, ...], tuple[EntityMatch, ...]]:
        """The filled alternatives of *tell* for ``entities`` (narrative delivery)."""
        filled = best_filled(self.domain, self.lexicon.actions("tell", None, "command"), entities, None)
        return tuple(f.call for f in filled), _unique(e for f in filled for e in f.used)

    def _direct(self, ctx: VerbContext, args: list[EntityMatch]) -> list[EntityMatch]:
        """The verb's direct objects: entities right after it (or after each other), or a resolved pronoun."""
        out: list[EntityMatch] = []
        last = ctx.last_verb_token
        numbers = frozenset(w for k in range(last + 1, ctx.verb.end)
                            if (w := ctx.reader.word(k)) and number(w) is not None)
        for e in args:  # a number of things ("bring 3 groceries") is reported, and passed over here
            skip = _BEFORE_THE_OBJECT | numbers if not out else frozenset()
            if lead_index(ctx.reader, e.start, ctx.verb.index, skip) != last:
                break
            out.append(e)
            last = e.end - 1
        word = ctx.reader.word(ctx.last_verb_token + 1)
        if not out and word in PRONOUN_AGREEMENT:
            grab = self.roles.carry.grab
            for category in ((grab.params[0].category,) if grab else ()) + ("person", "narrative"):
                found = ctx.pronouns.resolve(category, at=ctx.last_verb_token + 1)
                if found is not None:
                    return [found]
        return out

    def _destination(self, ctx: VerbContext, args: list[EntityMatch], direct: list[EntityMatch]) -> EntityMatch | None:
        """The first entity after *to / into / onto / inside / toward(s)* that is no direct object."""
        for e in args:
            i = lead_index(ctx.reader, e.start, ctx.verb.index, frozenset({"back"}))
            if e not in direct and ctx.reader.word(i) in DESTINATION_PREPOSITIONS:
                return e
        return None

    def _role(self, ctx: VerbContext, args: list[EntityMatch], joined: list[SpanEntity]) -> Reading | None:
        """A delivery, an escort or a narrative delivery, when the verb and the categories call for one."""
        v = ctx.verb
        phrase = f"{v.base} {v.particle}" if v.particle else (v.base or "")
        if not ({phrase, v.base} & (DELIVERY_VERBS | ESCORT_VERBS | NARRATIVE_DELIVERY_VERBS)):
            return None
        direct = self._direct(ctx, args)
        first_args = self._first_item_args(ctx, args, joined)
        to = self._destination(ctx, first_args, direct)
        if to is None and len(first_args) < len(args) and {phrase, v.base} & DELIVERY_VERBS:
            return self._unknown_first_destination(ctx, first_args, joined)
        if len(direct) == 2 and to is None and v.base in _GIVE_VERBS and "person" in direct[0].categories:
            to, direct = direct[0], direct[1:]
        if not direct or to is None:
            return None
        found = self._role_of(ctx, phrase, direct[0], to, joined)
        if found is None:
            return None
        return Reading(commands=found.hints, used=frozenset(found.used), tokens=ctx.verb_tokens, rule=found.rule,
                       moves=(to.name,) if found.rule == "escort" else ())

    def _deliveries(self, ctx: VerbContext, to: EntityMatch, joined: list[SpanEntity]) -> list[tuple[EntityMatch, EntityMatch]]:
        """The other items of a delivery and where each goes: an item said before the destination goes there
        ("take the sign and the basket to the stockroom"), one said after it to its own destination ("... and
        the toy to the chest"); an item after it with none of its own is left out (detached)."""
        items = [s.entity for s in joined if s.role == "and"]
        out = []
        for n, other in enumerate(items):
            if other.start < to.start:
                out.append((other, to))
                continue
            own = self._own_destination(ctx, items, n)
            if own is not None:
                out.append((other, own))
        return out

    def _own_destination(self, ctx: VerbContext, items: Sequence[EntityMatch], n: int) -> EntityMatch | None:
        """The destination said right after the coordinated item ``items[n]`` (before the next item), if any."""
        nxt = items[n + 1].start if n + 1 < len(items) else 1 << 30
        return next((e for e in ctx.entities if items[n].end <= e.start < nxt and ctx.reader.word(
            lead_index(ctx.reader, e.start, ctx.verb.index, frozenset({"back"}))) in DESTINATION_PREPOSITIONS), None)

    def _unknown_first_destination(self, ctx: VerbContext, first_args: list[EntityMatch],
                                   joined: list[SpanEntity]) -> Reading:
        """A delivery whose first item's destination is no known place ("take the groceries to the fridge and the
        toy to the chest"): the first item is read as the verb would be without that place (take the groceries:
        grab them; the unknown place is reported), and each later item with a destination of its own is delivered
        there (put the toy in the chest), never to the unknown place nor to another item's."""
        items = [s.entity for s in joined if s.role == "and"]
        cut = items[0].start
        reading = self._plain(ctx, first_args, [s for s in joined if s.entity.start < cut])
        hints, used = list(reading.commands), set(reading.used)
        for n, other in enumerate(items):
            dest = self._own_destination(ctx, items, n)
            found = self.roles.delivery(other, dest, ()) if dest is not None else None
            if found is not None:
                hints += found.hints
                used |= {other, dest}
        return replace(reading, commands=tuple(hints), used=frozenset(used))

    def _role_of(self, ctx: VerbContext, phrase: str, item: EntityMatch, to: EntityMatch,
                 joined: list[SpanEntity]) -> RoleReading | None:
        """The first role rule that fits the verb and the categories of its object."""
        base = ctx.verb.base or ""
        if {phrase, base} & DELIVERY_VERBS:
            found = self.roles.delivery(item, to, ctx.previous)
            if found is not None:
                for other, dest in self._deliveries(ctx, to, joined):
                    more = self.roles.delivery(other, dest, ())
                    if more is not None:
                        found = RoleReading(found.hints + more.hints, found.used + (other, dest), found.rule)
                return found
        if base in ESCORT_VERBS:
            found = self.roles.escort(item, to)
            if found is not None:
                return found
        return self.roles.narrative(item, to) if base in NARRATIVE_DELIVERY_VERBS else None

    # ------------------------------------------------------------ plain commands

    def command_actions(self, verb: Verb) -> tuple[str, ...]:
        """The actions a command verb names; a say-verb keeps only those that take speech, if any do."""
        actions = self.lexicon.actions(verb.base or "", verb.particle, "command")
        if verb.base in SAY_VERBS:
            return speech_actions(self.domain, actions) or actions
        return actions

    def _speech(self, ctx: VerbContext) -> str | None:
        """The verb's speech; reported questions and requests made direct ("ask them if ..." -> "Do you ...?")."""
        speech = ctx.verb.speech
        if speech is None:
            return None
        if ctx.reader.tokens[speech.start].kind == "quote":
            return speech.text
        return direct_speech(ctx.verb.base or "", speech.text, self.lexicon.base_form)

    def _plain(self, ctx: VerbContext, args: list[EntityMatch], joined: list[SpanEntity]) -> Reading:
        """The actions the verb names, filled, and repeated for coordinated entities."""
        speech = self._speech(ctx)
        greeting = GREETINGS.get(ctx.verb.base or "") if speech is None else None
        if greeting is not None:
            said = speech_actions(self.domain, self.lexicon.actions("say", None, "command"))
            found = self.roles.greeting(said, greeting)
            if found is not None:
                return Reading(commands=found.hints, tokens=ctx.verb_tokens, rule="greeting")
        actions = self.command_actions(ctx.verb)
        if speech is not None and ctx.verb.base in SAY_VERBS and not speech_actions(self.domain, actions):
            return self._nothing_says(ctx, speech)
        filled = best_filled(self.domain, actions, self._first_item_args(ctx, args, joined), speech, ctx.pronouns)
        if not filled:
            return Reading()
        hints, used = self._coordinated(filled, joined, args)
        tokens = ctx.verb_tokens
        if ctx.verb.speech is not None and any(isinstance(a, Speech) for f in filled for a in f.call.args):
            tokens |= frozenset(range(ctx.verb.speech.start, ctx.verb.speech.end))
        return Reading(commands=hints, used=frozenset(used), tokens=tokens, moves=self._moves(hints))

    def _nothing_says(self, ctx: VerbContext, speech: str) -> Reading:
        """Words to say where no action of the domain says words (the office's *tell* takes a person and a story):
        not done, and reported, never a story told instead ("say hello" was ``tell(_, _)``)."""
        v = ctx.verb
        said = " ".join(w for w in (ctx.reader.word(v.index), v.particle) if w)
        spoken = frozenset(range(v.speech.start, v.speech.end)) if v.speech is not None else frozenset()
        report = UnusedWord(word=said, kind="verb", reason=f"would say {speech!r}, and no action of the domain says "
                                                          "words: not done")
        return Reading(tokens=ctx.verb_tokens | spoken, unused=((v.index, report),))

    def _first_item_args(self, ctx: VerbContext, args: list[EntityMatch], joined: list[SpanEntity]) -> list[EntityMatch]:
        """The arguments the first of *and*-coordinated items may take: all ("put X and Y in Z": Z is shared), but
        only those before the first coordinated item when an argument phrase of unknown words stands there ("put
        X in the fridge and Y in B": B is Y's alone, never X's in place of the fridge)."""
        first = next((sp.entity.start for sp in joined if sp.role == "and"), None)
        if first is None or not any(k < first for k, _ in self._unknown_objects(ctx)):
            return args
        return [e for e in args if e.start < first]

    def _coordinated(self, filled: list[Filled], joined: list[SpanEntity],
                     args: Sequence[EntityMatch] = ()) -> tuple[tuple[CommandHint, ...], set]:
        """One more command per *and*-coordinated entity, one more alternative per *or*-coordinated one. An
        *and*-coordinated entity takes the unused arguments said after it as its own ("put the groceries in the
        cabinets and the toy in the chest": the toy goes to the chest)."""
        hints = [CommandHint(alternatives=tuple(f.call for f in filled))]
        used = {e for f in filled for e in f.used}
        for n, s in enumerate(joined):
            nxt = joined[n + 1].entity.start if n + 1 < len(joined) else 1 << 30
            own = [e for e in args if s.entity.start < e.start < nxt and e not in used] if s.role == "and" else []
            calls = _unique(c for c in (substitute_pair(self.domain, f, s.entity, own) for f in filled) if c is not None)
            if not calls:
                continue
            if s.role == "or":
                hints[-1] = CommandHint(alternatives=_unique(hints[-1].alternatives + calls))
            else:
                hints.append(CommandHint(alternatives=calls))
            used.add(s.entity)
            used |= {e for e in own if any(e.name in c.args for c in calls)}
        return tuple(hints), used

    def _moves(self, hints: Sequence[CommandHint]) -> tuple[str, ...]:
        """The places of the commands that are moves to a named place."""
        return moves_of(hints, self.move)

    # ------------------------------------------------------------ exclusions, counts, unknown objects

    def _excluding(self, ctx: VerbContext, reading: Reading, excluded: list[EntityMatch]) -> Reading:
        """*but not X*: X avoided (a move) or its action forbidden; reported when nothing takes it."""
        if not excluded:
            return reading
        base = reading.commands[0].alternatives if reading.commands else ()
        avoid, forbid, reports = [], [], []
        for e in excluded:
            moving = any(a.action == self.move for a in base) and self.place_category in e.categories
            calls = [] if moving else [c for c in (self._swap(a, e) for a in base) if c is not None]
            if moving:
                avoid.append(e.name)
            elif calls:
                forbid.extend(calls)
            else:
                reports.append((e.start, UnusedWord(word=e.name, kind="object", reason="is excluded, but no action takes it")))
        text = ctx.text_from(ctx.verb.index)
        constraints = ([Constraint(kind="avoid", places=_unique(avoid), text=text)] if avoid else []) + [
            Constraint(kind="forbid", action=c, text=text) for c in _unique(forbid)]
        return replace(reading, commands=self._without_excluded_items(reading.commands, excluded),
                       constraints=reading.constraints + tuple(constraints), avoided=_unique(avoid),
                       quiet=reading.quiet | frozenset(excluded), unused=reading.unused + tuple(reports))

    def _without_excluded_items(self, commands: Sequence[CommandHint], excluded: list[EntityMatch]) -> tuple:
        """The commands but those of an item said and then excluded ("bring the groceries and the toy, but not
        the toy": only the groceries), unless that would leave none (the constraint then makes the
        contradiction an infeasible problem with its reason, never a silent drop)."""
        def excluded_item(call: ActionCall) -> bool:
            return any(self._swap(call, e) == call for e in excluded)

        kept = tuple(h for h in commands if not all(excluded_item(a) for a in h.alternatives))
        return kept if kept else tuple(commands)

    def _swap(self, call: ActionCall, entity: EntityMatch) -> ActionCall | None:
        """``call`` with its first argument of ``entity``'s categories replaced by it."""
        schema = self.domain.action(call.action)
        for n, param in enumerate(schema.params):
            if not param.is_speech and param.category in entity.categories:
                return call.model_copy(update={"args": call.args[:n] + (entity.name,) + call.args[n + 1:]})
        return None

    def _counted(self, ctx: VerbContext, reading: Reading) -> Reading:
        """The commands repeated by a count after them ("twice", "three times")."""
        speech = ctx.verb.speech
        count = find_count(ctx.reader, speech.end if speech else ctx.verb.index + 1, ctx.verb.end)
        if count is None or not reading.commands:
            return reading
        tokens = reading.tokens | frozenset(range(count.start, count.end))
        if count.times > MAX_REPEAT or count.times < 1:
            word = " ".join(ctx.reader.word(k) or "" for k in range(count.start, count.end))
            report = UnusedWord(word=word, kind="word", reason=f"is not between 1 and {MAX_REPEAT} repetitions: done once")
            return replace(reading, tokens=tokens, unused=reading.unused + ((count.start, report),))
        return replace(reading, commands=reading.commands * count.times, tokens=tokens)

    def _after_recipient(self, ctx: VerbContext, k: int) -> int:
        """Where the direct object starts after a giving verb's recipient ("bring me a glass", "give the nurse a
        towel"): past a pronoun or a person, when something follows it; else ``k``."""
        reader = ctx.reader
        if ctx.verb.base not in _GIVE_VERBS:
            return k
        if reader.word(k) in ADDRESSEES:
            return k + 1 if reader.word(k + 1) is not None and k + 1 < ctx.verb.end else k
        j = k
        while reader.word(j) in DETERMINERS:
            j += 1
        person = next((e for e in ctx.entities if e.start == j and "person" in e.categories), None)
        if person is not None and person.end < ctx.verb.end and reader.word(person.end) not in _OBJECT_PREPOSITIONS:
            return person.end
        return k

    def _unknown_objects(self, ctx: VerbContext) -> list[tuple[int, str]]:
        """(head token, kind) of noun phrases of unknown words where an argument would stand (after a giving
        verb's recipient, :meth:`_after_recipient`)."""
        reader, entity_starts = ctx.reader, {e.start for e in ctx.entities}
        spoken = ctx.verb.speech
        after = [k + 1 for k in range(ctx.verb.index + 1, ctx.verb.end) if reader.word(k) in _ARGUMENT_PREPOSITIONS]
        starts = [self._after_recipient(ctx, ctx.last_verb_token + 1)] + after
        found = []
        for s in starts:
            k = s
            while reader.word(k) in DETERMINERS:
                k += 1
            run = []
            while k < ctx.verb.end and not (spoken and spoken.start <= k < spoken.end) and self._content(ctx, k):
                run.append(k)
                k += 1
            if run and k not in entity_starts:
                before = reader.word(lead_index(reader, run[0], ctx.verb.index))
                found.append((run[-1], "place" if before in LOCATIVE_PREPOSITIONS else "object"))
        return found

    def _content(self, ctx: VerbContext, k: int) -> bool:
        """True for a word that is no entity, no grammar word and not inside the verb's own tokens."""
        word = ctx.reader.word(k)
        return (word is not None and word not in CLOSED_WORDS and not word.isdigit()
                and not any(e.start <= k < e.end for e in ctx.entities) and k not in ctx.verb_tokens)

    def _wrong_object(self, ctx: VerbContext, reading: Reading) -> tuple[EntityMatch, str] | None:
        """The direct object, when it is a physical entity no alternative could take (its first parameter
        left a hole of a physical category): "pick up the kitchen"."""
        direct = next((e for e in ctx.entities if lead_index(ctx.reader, e.start, ctx.verb.index) == ctx.last_verb_token), None)
        if direct is None:
            return self._person_pronoun(ctx, reading)
        if direct in reading.used or "person" in direct.categories:
            return None
        if any(self.domain.is_abstract(c) for c in direct.categories):
            return None
        for hint in reading.commands:
            for call in hint.alternatives:
                first = call.args[0] if call.args else None
                if call.action != self.move and isinstance(first, Hole) and not self.domain.is_abstract(first.category):
                    return direct, first.category
        return None

    def _wrong_topic(self, ctx: VerbContext, reading: Reading) -> tuple[EntityMatch, str] | None:
        """An entity after *about / of* that is not of the category a command left a hole for ("tell the customer
        about the spill": the spill is no narrative, and the hole would be filled with some story)."""
        holes = [a.category for h in reading.commands for c in h.alternatives if c.action != self.move
                 for a in c.args if isinstance(a, Hole)]
        for e in ctx.entities:
            if e in reading.used or ctx.reader.word(e.start - 1) not in ("about", "of") and not (
                    ctx.reader.word(e.start - 1) in DETERMINERS and ctx.reader.word(e.start - 2) in ("about", "of")):
                continue
            wrong = [c for c in holes if c not in e.categories]
            if wrong and len(wrong) == len(holes):
                return e, wrong[0]
        return None

    def _person_pronoun(self, ctx: VerbContext, reading: Reading) -> tuple[EntityMatch, str] | None:
        """A pronoun right after the verb whose one antecedent is a person, where a command left its first argument
        a hole of a physical category ("offer to take them there", them = the visitor): the hole would be filled
        with some object the person never was."""
        k = ctx.last_verb_token + 1
        if ctx.reader.word(k) not in PRONOUN_AGREEMENT:
            return None
        for hint in reading.commands:
            for call in hint.alternatives:
                first = call.args[0] if call.args else None
                if call.action == self.move or not isinstance(first, Hole) or self.domain.is_abstract(first.category):
                    continue
                if first.category == "person" or ctx.pronouns.resolve(first.category, at=k) is not None:
                    return None
                person = ctx.pronouns.resolve("person", at=k)
                if person is not None:
                    return person, first.category
        return None

    def _known_objects(self, ctx: VerbContext, reading: Reading) -> Reading:
        """A command with a hole where an unknown word (or an entity of another category) stands is
        dropped, and the word reported: it is never filled with something else."""
        holes = any(isinstance(a, Hole) for h in reading.commands for c in h.alternatives if c.action != self.move
                    for a in c.args)
        if not holes or reading.rule == "greeting":
            return reading
        said = ctx.reader.word(ctx.verb.index) or ""
        said += f" {ctx.verb.particle}" if ctx.verb.particle else ""
        reports = tuple((k, UnusedWord(word=ctx.reader.word(k) or "", kind=kind,  # type: ignore[arg-type]
                                       reason=f"is no {kind} of the world or the catalog: {said!r} was not done"))
                        for k, kind in self._unknown_objects(ctx))
        wrong = self._wrong_object(ctx, reading) or self._wrong_topic(ctx, reading)
        if wrong is not None:
            entity, category = wrong
            reports += ((entity.start, UnusedWord(word=entity.name, kind="object",
                                                  reason=f"is not {category}: {said!r} was not done")),)
        if not reports:
            return reading
        quiet = reading.quiet | ({wrong[0]} if wrong is not None else set())
        kept = tuple(h for h in reading.commands if not self._has_hole(h))
        if kept and wrong is None:  # coordinated items with places of their own: only those at the unknown word drop
            dropped = [h for h in reading.commands if self._has_hole(h)]
            items = _unique(a for h in dropped for c in h.alternatives for a in c.args[:1] if isinstance(a, str))
            reports = tuple((k, w.model_copy(update={"reason": f"{w.reason} for {', '.join(items)}"})) for k, w in reports)
            names = {a for h in kept for c in h.alternatives for a in c.args if isinstance(a, str)}
            return replace(reading, commands=kept, used=frozenset(e for e in reading.used if e.name in names),
                           moves=self._moves(kept), unused=reading.unused + reports)
        return replace(reading, commands=(), used=frozenset(), quiet=frozenset(quiet), moves=(),
                       unused=reading.unused + reports)

    def _has_hole(self, hint: CommandHint) -> bool:
        """True when an alternative of ``hint`` other than a move leaves a hole."""
        return any(isinstance(a, Hole) for c in hint.alternatives if c.action != self.move for a in c.args)

    # ------------------------------------------------------------ negation

    def _negate(self, ctx: VerbContext, reading: Reading, negator: int) -> Reading:
        """A negated verb: moves -> an avoid constraint, other actions -> forbid constraints, no command."""
        text = ctx.text_from(negator)
        hints = reading.commands[-1:] if reading.rule in ("delivery", "escort") else reading.commands
        calls = _unique(a for h in hints for a in h.alternatives)
        avoid = _unique(a.args[0] for a in calls if a.action == self.move and isinstance(a.args[0], str))
        forbid = [a for a in calls if a.action != self.move]
        constraints = ([Constraint(kind="avoid", places=avoid, text=text)] if avoid else []) + [
            Constraint(kind="forbid", action=a, text=text) for a in forbid]
        tokens = reading.tokens | {negator}
        if not constraints:
            return self._negated_nothing(ctx, reading, tokens)
        return Reading(constraints=reading.constraints + tuple(constraints), quiet=reading.used | reading.quiet,
                       tokens=frozenset(tokens), avoided=avoid, unused=reading.unused, rule=reading.rule, text=text)

    def _negated_nothing(self, ctx: VerbContext, reading: Reading, tokens: frozenset[int]) -> Reading:
        """A negated verb that names nothing to avoid or forbid: the verb and its entities reported."""
        v, reader = ctx.verb, ctx.reader
        serial = v.end == v.index + 1 and reader.verb_at(v.index + 1) is not None  # "don't go grab it"
        reports: list[tuple[int, UnusedWord]] = list(reading.unused)
        word = reader.word(v.index) or ""
        if not serial and word not in CLOSED_WORDS:
            reports.append((v.index, UnusedWord(word=word, kind="verb", reason="is negated, and names nothing to avoid")))
        for e in ctx.entities:
            if e not in reading.quiet:
                reports.append((e.start, UnusedWord(word=e.name, kind="object", reason="is in a negated phrase that names no action")))
        return Reading(tokens=frozenset(tokens | {v.index}), quiet=frozenset(ctx.entities), unused=tuple(reports))
