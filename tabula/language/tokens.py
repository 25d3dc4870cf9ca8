"""Tokens of an utterance with their character spans, and sentence splitting.

A token is a word (contractions kept whole: "don't", "I'm"), a quoted passage (its content is
speech, never analysed), or a punctuation mark. Spans index the original text, so clause texts
and speech are cut verbatim from what the person said.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

__all__ = ["Token", "tokenize", "sentences", "span_text"]

_TOKEN = re.compile(
    r"""(?P<quote>"[^"]*"|“[^”]*”|(?<![\w'])'[^']+'(?![\w']))"""
    r"""|(?P<word>[^\W_]+(?:['’][^\W_]+)*)"""
    r"""|(?P<punct>[.!?;,:]|\n)"""
)

SENTENCE_END = frozenset({".", "!", "?", ";", "\n"})
"""Marks that end a sentence (outside quotes)."""

_CLITICS = ("'s", "'re", "'ll", "'ve", "'d", "'m", "n't")


@dataclass(frozen=True)
class Token:
    """One token: ``text`` as typed, ``norm`` lower-cased with a clitic removed ("I'm" -> "i")."""

    text: str
    start: int
    end: int
    kind: Literal["word", "quote", "punct"]

    @cached_property
    def norm(self) -> str:
        low = self.text.lower().replace("’", "'")
        if low in ("can't", "won't"):
            return {"can't": "can", "won't": "will"}[low]
        for clitic in _CLITICS:
            if low.endswith(clitic) and len(low) > len(clitic):
                return low[: -len(clitic)]
        return low

    @property
    def is_word(self) -> bool:
        """True for a word token (not a quote or a mark)."""
        return self.kind == "word"

    @property
    def quoted(self) -> str:
        """The content of a quote token, without its quotation marks."""
        return self.text[1:-1]


def tokenize(text: str) -> list[Token]:
    """Split ``text`` into word, quote and punctuation tokens (other characters are dropped)."""
    return [Token(m.group(), m.start(), m.end(), m.lastgroup) for m in _TOKEN.finditer(text)]  # type: ignore[arg-type]


def sentences(tokens: list[Token]) -> list[list[Token]]:
    """Group tokens into sentences at . ! ? ; and line breaks; the marks themselves are dropped."""
    groups: list[list[Token]] = [[]]
    for token in tokens:
        if token.kind == "punct" and token.text in SENTENCE_END:
            groups.append([])
        else:
            groups[-1].append(token)
    return [g for g in groups if any(t.kind != "punct" for t in g)]


def span_text(text: str, tokens: list[Token]) -> str:
    """The original text from the first to the last token, without edge punctuation, spaces collapsed."""
    while tokens and tokens[-1].kind == "punct":
        tokens = tokens[:-1]
    while tokens and tokens[0].kind == "punct":
        tokens = tokens[1:]
    if not tokens:
        return ""
    return " ".join(text[tokens[0].start : tokens[-1].end].split())
