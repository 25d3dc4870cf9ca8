"""Reported speech turned into what the robot says (docs/language.md, "Speech verbs without quotes").

* *ask (someone) if / whether* S -> the direct yes/no question: "ask them if they need a wheelchair" ->
  "Do you need a wheelchair?".
* *ask (someone) what / where / when / which / who / how* S -> the direct question: "ask them where they
  want to go" -> "Where do you want to go?".
* *ask / tell / remind (someone) to* V ... -> a request: "tell them to wait here" -> "Please wait here."

The person spoken to becomes *you*: the subject *they / he / she* (or *the person*, *the visitor*...),
objects *them / him / her* -> *you*, *their / his / her* -> *your*, *themselves / himself / herself* ->
*yourself*. An auxiliary or modal after the subject moves in front (*they can* -> *Can you*, *they are*
-> *Are you*, *he was* -> *Were you*); a plain verb gets *do* (*they need* / *he needs* -> *Do you need*) or
*did* in the past (*they wanted* -> *Did you want*). Limits: only the first clause of S is inverted, a
subject other than the person spoken to (*I*, *we*, *it*, *there*, a name) keeps its verb form
("ask them if I can help" -> "Can I help?"), and irregular past forms other than a few common ones are
read as present.
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Callable

__all__ = ["direct_speech", "QUESTION_WORDS"]

QUESTION_WORDS = frozenset({"what", "where", "when", "which", "who", "how", "why", "whom"})
"""Words opening an indirect wh-question: "ask them where they want to go"."""

_ADDRESSED = frozenset({"they", "he", "she", "them", "him", "her", "the person", "the visitor", "the customer",
                        "the guest", "the guests", "the patient", "the people", "people", "someone", "everyone"})
_SHIFT = MappingProxyType({"them": "you", "him": "you", "her": "you", "their": "your", "his": "your",
                           "theirs": "yours", "themselves": "yourself", "himself": "yourself", "herself": "yourself",
                           "they": "you", "he": "you", "she": "you"})
_INVERTED = MappingProxyType({"is": "are", "are": "are", "was": "were", "were": "were", "can": "can", "could": "could",
                              "will": "will", "would": "would", "shall": "shall", "should": "should", "may": "may",
                              "might": "might", "must": "must", "have": "have", "has": "have", "had": "had",
                              "do": "do", "does": "do", "did": "did", "'re": "are", "'ll": "will"})
_KEEP_INVERTED = MappingProxyType({"am": "am", "is": "is", "are": "are", "was": "was", "were": "were"})
_PAST = MappingProxyType({"wanted": "want", "needed": "need", "liked": "like", "had": "have", "saw": "see",
                          "found": "find", "got": "get", "went": "go", "came": "come", "left": "leave", "took": "take",
                          "lost": "lose", "enjoyed": "enjoy", "finished": "finish"})


_LOWER = (frozenset(_SHIFT) | frozenset(_INVERTED) | frozenset(_PAST) | frozenset(_KEEP_INVERTED)
          | frozenset(w for phrase in _ADDRESSED for w in phrase.split()) | {"it", "there", "we", "you", "i"})


_HAVE = frozenset({"have", "has", "had"})
_PARTICIPLES = frozenset({"been", "got", "seen", "done", "gone", "had", "made", "taken", "found", "left", "eaten",
                          "brought", "heard", "told", "said", "met", "read", "put", "set", "lost", "finished"})


def _subject(words: list[str]) -> tuple[int, bool]:
    """How many words the subject of an indirect question takes, and whether it is the person spoken to."""
    if len(words) >= 2 and f"{words[0]} {words[1]}" in _ADDRESSED:
        return 2, True
    if words and words[0] in _ADDRESSED:
        return 1, True
    return (1, False) if words else (0, False)


def _verb_phrase(verb: str, addressed: bool, base: Callable[[str], str | None], participle: bool) -> tuple[str, str | None]:
    """(auxiliary in front, verb kept after the subject) for the first verb of the question; *have* is an
    auxiliary only before a participle ("have you seen", but "do you have an appointment")."""
    if verb in _HAVE and not participle:
        return ("did" if verb == "had" else "do" if addressed or verb == "have" else "does"), "have"
    if verb in _INVERTED:
        return (_INVERTED[verb] if addressed else _KEEP_INVERTED.get(verb, verb)), None
    if verb in _PAST:
        return "did", _PAST[verb]
    stem = base(verb) or verb
    if verb.endswith("ed") and stem != verb:
        return "did", stem
    return ("do" if addressed or stem == verb else "does"), stem


def _shift(words: list[str], addressed: bool) -> list[str]:
    """Pronouns of the person spoken to turned to the second person."""
    return [_SHIFT.get(w, w) if addressed else w for w in words]


def _question(words: list[str], lead: str | None, base: Callable[[str], str | None]) -> str:
    """The direct question of an indirect one (``lead``: its wh-word, None for if/whether)."""
    size, addressed = _subject(words)
    subject = "you" if addressed else " ".join(words[:size])
    rest = words[size:]
    if not rest:
        return " ".join(([lead] if lead else []) + words) + "?"
    nxt = rest[1] if len(rest) > 1 else ""
    participle = nxt in _PARTICIPLES or (nxt.endswith(("ed", "en")) and len(nxt) > 3)
    front, kept = _verb_phrase(rest[0], addressed, base, participle)
    tail = ([kept] if kept else []) + _shift(rest[1:], addressed)
    parts = ([lead] if lead else []) + [front, subject] + tail
    return " ".join(parts) + "?"


def _capital(text: str) -> str:
    return text[:1].upper() + text[1:]


def direct_speech(verb: str, text: str, base: Callable[[str], str | None]) -> str:
    """What the robot says for reported speech after ``verb`` ("ask", "tell"...); other text is unchanged."""
    words = text.split()
    if not words:
        return text
    first = words[0].lower()
    lowered = [w.lower() if w.lower() in _LOWER and w != "I" else w for w in words[1:]]
    if verb == "ask" and first in ("if", "whether"):
        return _capital(_question(lowered, None, base))
    if verb == "ask" and first in QUESTION_WORDS and len(words) > 1:
        return _capital(_question(lowered, first, base))
    if verb in ("ask", "tell", "remind", "warn", "inform") and first == "to" and len(words) > 1:
        return "Please " + " ".join(_shift(lowered, True)) + "."
    return text
