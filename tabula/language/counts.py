"""Counts said with a command: "say hello twice", "say 'dinner is ready' three times", "knock 3 times".

A count is *once*, *twice*, *thrice*, or a number (digits or a number word) followed by *time(s)*. It
ends the span of the command it follows; unquoted speech stops before it ("say hello twice" says
"hello"). The command is repeated that many times; a count above ``MAX_REPEAT`` is reported instead.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from tabula.language.words import COUNT_NOUNS, COUNT_WORDS, NUMBERS

__all__ = ["Count", "count_at", "count_start", "find_count"]


class _Words(Protocol):
    def word(self, i: int) -> str | None: ...


@dataclass(frozen=True)
class Count:
    """A count at tokens ``start`` to ``end`` (exclusive): ``times`` repetitions, as typed in ``text``."""

    times: int
    start: int
    end: int


def _number(word: str | None) -> int | None:
    """The value of a number word or of digits, or None."""
    if word is None:
        return None
    digits = NUMBERS.get(word, word)
    return int(digits) if digits.isdigit() and len(digits) <= 6 else None


def count_at(reader: _Words, i: int) -> Count | None:
    """The count starting at token ``i``, if one does."""
    word = reader.word(i)
    if word in COUNT_WORDS:
        return Count(COUNT_WORDS[word], i, i + 1)
    number = _number(word)
    if number is not None and reader.word(i + 1) in COUNT_NOUNS:
        return Count(number, i, i + 2)
    return None


def count_start(reader: _Words, start: int, end: int) -> int:
    """Where a count ending the tokens ``start`` to ``end`` begins (``end`` when there is none)."""
    for length in (2, 1):
        i = end - length
        if i > start:
            count = count_at(reader, i)
            if count is not None and count.end == end:
                return i
    return end


def find_count(reader: _Words, start: int, end: int) -> Count | None:
    """The first count among tokens ``start`` to ``end``."""
    for i in range(start, end):
        count = count_at(reader, i)
        if count is not None and count.end <= end:
            return count
    return None
