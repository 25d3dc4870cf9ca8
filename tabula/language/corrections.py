"""Self-corrections: what was said before "no wait", "I mean", "actually"... is taken back (docs/language.md,
"Corrections").

People correct themselves mid-utterance ("go to the bedroom, no wait, go to the kitchen"); doing both would be
doing what was taken back. The command verb said last before a correction — in the same sentence, or else the
last one of an earlier sentence ("Go to the bedroom. No wait, ...") — is not done: its reading becomes a report
("'go to the bedroom' is taken back ('no wait'): not done"), its entities neither used nor detached (a
detached entity would still be visited). The correction's own words are read, and a verb among them ("wait",
a command of some domains) is no command.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import Sequence

from tabula.model.hints import UnusedWord
from tabula.language.clauses import SentenceReader, Verb
from tabula.language.order import Draft
from tabula.language.reading import Reading

__all__ = ["CORRECTIONS", "Correction", "find_corrections", "take_back"]

CORRECTIONS = (("on", "second", "thought"), ("no", "wait"), ("wait", "no"), ("no", "sorry"), ("i", "mean"),
               ("i", "meant"), ("scratch", "that"), ("never", "mind"), ("or", "rather"), ("sorry",), ("actually",),
               ("no",))
"""Words that take back what was just said, longest first. A one-word marker counts only after punctuation or at
a sentence's start (and *no* and *sorry* only before punctuation too: "no one", "say sorry" are no
corrections)."""

_BEFORE_PUNCTUATION = frozenset({("no",), ("sorry",)})
_BY_FIRST_WORD = MappingProxyType({w: tuple(m for m in CORRECTIONS if m[0] == w) for w in {m[0] for m in CORRECTIONS}})
"""The markers by their first word, longest first (a sentence's tokens are tried against these only)."""


@dataclass(frozen=True)
class Correction:
    """A correction marker at tokens ``start`` to ``end`` of a sentence, as typed."""

    start: int
    end: int
    said: str


def find_corrections(reader: SentenceReader, spoken: set[int]) -> list[Correction]:
    """The correction markers of a sentence, outside speech, none inside another."""
    found: list[Correction] = []
    k = 0
    while k < len(reader.tokens):
        marker = _marker_at(reader, k, spoken)
        if marker is None:
            k += 1
            continue
        found.append(Correction(k, k + len(marker), " ".join(reader.tokens[j].text for j in range(k, k + len(marker)))))
        k += len(marker)
    return found


def _marker_at(reader: SentenceReader, k: int, spoken: set[int]) -> tuple[str, ...] | None:
    """The marker starting at token ``k``, if one does."""
    for marker in _BY_FIRST_WORD.get(reader.word(k) or "", ()):
        span = range(k, k + len(marker))
        if any(j in spoken for j in span) or tuple(reader.word(j) for j in span) != marker:
            continue
        after_break = k == 0 or reader.word(k - 1) is None
        if len(marker) == 1 and not after_break:
            continue
        if marker in _BEFORE_PUNCTUATION and reader.word(k + 1) is not None and k + 1 < len(reader.tokens):
            continue
        return marker
    return None


def take_back(sentences: Sequence[tuple[SentenceReader, Sequence[Correction], list[Draft]]]) -> list[list[Draft]]:
    """Each sentence's drafts (with its corrections, :func:`find_corrections`) with the command said before each
    correction taken back (see the module)."""
    out = [list(drafts) for _, _, drafts in sentences]
    for n, (_, corrections, _) in enumerate(sentences):
        for correction in corrections:
            _cover(out[n], correction)
            target = _said_before(sentences, out, n, correction.start)
            if target is not None:
                m, d, v = target
                again = any(verb.index >= correction.end for draft in out[n] for verb in draft.part.verbs)
                out[m][d] = _retracted(sentences[m][0], out[m][d], v, correction, same=m == n, again=again)
    return out


def _cover(drafts: list[Draft], correction: Correction) -> None:
    """The marker's tokens are read; a verb among them names no command."""
    tokens = frozenset(range(correction.start, correction.end))
    for d, draft in enumerate(drafts):
        if not draft.part.start <= correction.start < draft.part.end:
            continue
        readings = tuple(Reading(tokens=frozenset({verb.index})) if correction.start <= verb.index < correction.end
                         else reading for verb, reading in zip(draft.part.verbs, draft.readings))
        drafts[d] = replace(draft, readings=readings, covered=draft.covered | tokens)


def _said_before(sentences, drafts: list[list[Draft]], n: int, at: int) -> tuple[int, int, int] | None:
    """(sentence, draft, verb) of the last command verb before token ``at`` of sentence ``n`` (or, with none there,
    the last of an earlier sentence) that is no correction's own word and not taken back yet."""
    for m in range(n, -1, -1):
        best = None
        for d, draft in enumerate(drafts[m]):
            if draft.part.kind != "command":
                continue
            for v, (verb, reading) in enumerate(zip(draft.part.verbs, draft.readings)):
                if (m < n or verb.index < at) and not _inert(reading, verb):
                    best = (m, d, v)
        if best is not None:
            return best
    return None


def _inert(reading: Reading, verb: Verb) -> bool:
    """True for a verb already made no command (a correction's word, or taken back)."""
    return not reading.commands and not reading.constraints and verb.index in reading.tokens


def _retracted(reader: SentenceReader, draft: Draft, v: int, correction: Correction, *, same: bool,
               again: bool) -> Draft:
    """``draft`` with verb ``v``'s reading taken back: no command, its words read, its entities quiet, reported
    (``again``: a command verb follows the correction; else only a phrase was corrected, which is not merged in)."""
    verb = draft.part.verbs[v]
    stop = min(verb.end, correction.start) if same else verb.end
    while stop > verb.index + 1 and reader.word(stop - 1) is None:
        stop -= 1
    said = " ".join(reader.tokens[k].text for k in range(verb.index, stop))
    entities = frozenset(e for e in draft.entities if verb.index <= e.start < stop)
    reason = f"is taken back ({correction.said!r}): not done"
    if not again:
        reason += " (a corrected phrase is not put in its place: say the whole command again)"
    report = UnusedWord(word=said, kind="word", reason=reason)
    reading = Reading(quiet=entities, tokens=frozenset(range(verb.index, stop)), unused=((verb.index, report),))
    readings = draft.readings[:v] + (reading,) + draft.readings[v + 1:]
    return replace(draft, readings=readings, quiet=draft.quiet | entities)
