"""What a command's reading cannot honour, reported (docs/language.md, "Unused words"): the speaker as a place or
as what is taken, places said by other places, remarks after a comma, verbs read through a broader sense.

Each check takes a verb's context and its reading and returns the reading with the words reported and, where
doing the command would do something else than what was said, without that command ("never silent": every word
ends up in the program or in a warning; nothing is substituted without saying so).
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Callable

from tabula.model.hints import CommandHint, Hole, UnusedWord
from tabula.language.clauses import Verb
from tabula.language.entities import EntityMatch
from tabula.language.lexicon import Lexicon
from tabula.language.spans import lead_index, remark_end
from tabula.language.words import CATEGORY_NOUNS, DESTINATION_PREPOSITIONS, RELATIVE_PLACES, SPEAKER

if TYPE_CHECKING:  # the reading module builds the readings these checks amend
    from tabula.language.reading import Reading, VerbContext

__all__ = ["Caveats", "moves_of"]


class Caveats:
    """The checks of one domain: its move action and place category, and the verbs' actions."""

    def __init__(self, move: str, place_category: str, lexicon: Lexicon,
                 command_actions: Callable[[Verb], tuple[str, ...]]) -> None:
        self.move = move
        self.place_category = place_category
        self.lexicon = lexicon
        self.command_actions = command_actions

    def remarks(self, ctx: VerbContext, reading: Reading, entities: list[EntityMatch]) -> Reading:
        """A remark after a comma ("don't go into the bedroom, *the person is sleeping*") is no item and no place:
        its words are reported as one, its entity neither used nor detached (visiting the sleeping person would
        mean entering the bedroom)."""
        reader = ctx.reader
        for e in entities:
            end = min(remark_end(reader, e, ctx.verb.index) or e.end, ctx.verb.end)
            start = lead_index(reader, e.start, ctx.verb.index) + 1
            phrase = " ".join(reader.tokens[k].text for k in range(start, end))
            report = UnusedWord(word=phrase, kind="word", reason="is a remark, which is not supported: nothing is "
                                                                  "done for it")
            reading = replace(reading, quiet=reading.quiet | {e}, tokens=reading.tokens | frozenset(range(start, end)),
                              unused=reading.unused + ((start, report),))
        return reading

    def broadened(self, ctx: VerbContext, reading: Reading) -> Reading:
        """A verb that names its actions only through a broader sense (a WordNet hypernym) is a guess at what was
        meant: reported with what it was read as ("don't disturb the people in the room": avoiding the room)."""
        v = ctx.verb
        if reading.rule == "patrol" or not self.lexicon.broadened(v.base or "", v.particle):
            return reading  # a patrol verb is read by the domain's own list, not through a broader sense
        named = self.command_actions(v)
        done = {c.action for h in reading.commands for c in h.alternatives}
        done |= {c.action.action if c.action is not None else self.move for c in reading.constraints
                 if c.kind in ("avoid", "forbid", "patrol")}
        if not done & set(named):  # the actions came from elsewhere (a delivery: "return the toy to the chest")
            return reading
        said = " ".join(w for w in (ctx.reader.word(v.index), v.particle) if w)
        actions = ", ".join(named)
        report = UnusedWord(word=said, kind="verb", reason=f"names no action itself: it is read as {actions}, "
                                                           "through a broader sense of it (WordNet)")
        return replace(reading, unused=reading.unused + ((v.index, report),))

    def speaker(self, ctx: VerbContext, reading: Reading) -> Reading:
        """*me / us* right after the verb or after *to, into, toward(s)*, where a command left a hole: the speaker,
        whom the robot cannot locate. As the place ("bring me the groceries", "come to me") it is reported and the
        place left open; as what the command takes ("take me to the kitchen", "take me home": its first argument left a
        hole) the command is not done."""
        if not any(isinstance(a, Hole) for h in reading.commands for c in h.alternatives for a in c.args):
            return reading
        reader, first = ctx.reader, ctx.last_verb_token + 1
        at = [k for k in range(first, ctx.verb.end)
              if reader.word(k) in SPEAKER and (k == first or reader.word(k - 1) in DESTINATION_PREPOSITIONS)]
        if not at:
            return reading
        if at[0] == first and any(c.action != self.move and c.args and isinstance(c.args[0], Hole)
                                  for h in reading.commands for c in h.alternatives):
            said = " ".join(w for w in (reader.word(ctx.verb.index), ctx.verb.particle) if w)
            report = UnusedWord(word=reader.word(first) or "", kind="object",
                                reason=f"is the speaker, whom the robot cannot locate: {said!r} was not done")
            return replace(reading, commands=(), used=frozenset(), moves=(), unused=reading.unused + ((first, report),))
        found = tuple((k, UnusedWord(word=reader.word(k) or "", kind="place",
                                     reason="is the speaker, whom the robot cannot locate: the place is left open "
                                            "(synthesis fills it from the world along the sketch)")) for k in at)
        return replace(reading, unused=reading.unused + found)

    def _relation_before(self, ctx: VerbContext, e: EntityMatch) -> tuple[int, int] | None:
        """The tokens of a relative place right before entity ``e`` ("next to" the kitchen), or None."""
        reader = ctx.reader
        end = lead_index(reader, e.start, ctx.verb.index) + 1
        for words in RELATIVE_PLACES:
            start = end - len(words)
            if start > ctx.verb.index and tuple(reader.word(k) for k in range(start, end)) == words:
                return start, end
        return None

    def relative_places(self, ctx: VerbContext, reading: Reading) -> Reading:
        """An entity said as where something else is ("go to the room *next to* the kitchen", "put the toy *behind*
        the chest") is no argument: the robot cannot go or put by another place. A move to "the room next to X" has
        its place left open; a move "next to X" goes to X itself; any other command is not done. Each is reported."""
        reader, said = ctx.reader, " ".join(w for w in (ctx.reader.word(ctx.verb.index), ctx.verb.particle) if w)
        for e in sorted(reading.used, key=lambda m: m.start):
            found = self._relation_before(ctx, e)
            if found is None:
                continue
            start, _ = found
            phrase = " ".join(reader.tokens[k].text for k in range(start, e.end))
            moves = [h for h in reading.commands for c in h.alternatives if c.action == self.move and e.name in c.args]
            others = [h for h in reading.commands if h not in moves and any(e.name in c.args for c in h.alternatives)]
            described = reader.word(start - 1) in CATEGORY_NOUNS  # "the room next to the kitchen": another room
            head = "says where by another place, which is not supported: "
            if others or not moves:
                kept = tuple(h for h in reading.commands if h not in others)
                reason = head + f"{said!r} was not done"
            elif described:
                hole = Hole(category=self.place_category)
                kept = tuple(CommandHint(alternatives=tuple(
                    c.model_copy(update={"args": tuple(hole if a == e.name else a for a in c.args)})
                    if c.action == self.move else c for c in h.alternatives)) if h in moves else h
                    for h in reading.commands)
                phrase = " ".join(reader.tokens[k].text for k in range(start - 1, e.end))
                start -= 1
                reason = head + "the place is left open (synthesis picks it along the sketch)"
            else:
                kept = reading.commands
                reason = head + f"the robot goes to {e.name} itself"
            report = UnusedWord(word=phrase, kind="word", reason=reason)
            used = reading.used if kept is reading.commands else frozenset(
                m for m in reading.used if any(m.name in c.args for h in kept for c in h.alternatives))
            reading = replace(reading, commands=kept, used=used, quiet=reading.quiet | ({e} - used),
                              tokens=reading.tokens | frozenset(range(start, e.start)),
                              moves=moves_of(kept, self.move), unused=reading.unused + ((start, report),))
        return reading


def moves_of(hints, move: str) -> tuple[str, ...]:
    """The places of the commands that are moves (action ``move``) to a named place, in order."""
    return tuple(dict.fromkeys(a.args[0] for h in hints for a in h.alternatives
                               if a.action == move and a.args and isinstance(a.args[0], str)))
