"""Counts said with a command: "say hello twice", "say 'dinner is ready' three times", "knock 3 times".

A count is *once*, *twice*, *thrice*, or a number (digits or a number word) followed by *time(s)*. It
ends the span of the command it follows; unquoted speech stops before it ("say hello twice" says
"hello"). The command is repeated that many times; a count above ``MAX_REPEAT`` is reported instead.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Protocol

from tabula.language.words import COUNT_NOUNS, COUNT_WORDS, MANNER_WORDS, NUMBERS

__all__ = ["Count", "count_at", "count_start", "find_count", "number", "schedule_at", "find_schedules",
           "SCHEDULE_UNITS", "time_at", "find_times"]

SCHEDULE_UNITS = frozenset({"second", "seconds", "minute", "minutes", "hour", "hours", "day", "days", "week", "weeks",
                            "morning", "mornings", "evening", "evenings", "night", "nights"})
"""Units of a schedule: "every 10 minutes", "each morning" (a schedule is not supported: it is reported)."""


class _Words(Protocol):
    def word(self, i: int) -> str | None: ...


@dataclass(frozen=True)
class Count:
    """A count at tokens ``start`` to ``end`` (exclusive): ``times`` repetitions, as typed in ``text``."""

    times: int
    start: int
    end: int


def number(word: str | None) -> int | None:
    """The value of a number word or of digits, or None."""
    if word is None:
        return None
    digits = NUMBERS.get(word, word)
    return int(digits) if digits.isdigit() and len(digits) <= 6 else None


def _said_count(reader: _Words, i: int) -> Count | None:
    """The count said at token ``i``: *once, twice, thrice*, or a number and *time(s)*."""
    word = reader.word(i)
    if word in COUNT_WORDS:
        return Count(COUNT_WORDS[word], i, i + 1)
    value = number(word)
    if value is not None and reader.word(i + 1) in COUNT_NOUNS:
        return Count(value, i, i + 2)
    return None


def count_at(reader: _Words, i: int) -> Count | None:
    """The count starting at token ``i``, if one does and it is no schedule ("twice a day" is one)."""
    count = _said_count(reader, i)
    return None if count is None or schedule_at(reader, i) is not None else count


def schedule_at(reader: _Words, i: int) -> int | None:
    """The end of a schedule starting at token ``i`` ("every 10 minutes", "every hour", "each morning", "twice a
    day", "3 times per week", "every time" with no event after it), or None."""
    count = _said_count(reader, i)
    if count is not None:
        per = reader.word(count.end) in ("a", "an", "per", "each", "every")
        return count.end + 2 if per and reader.word(count.end + 1) in SCHEDULE_UNITS else None
    if reader.word(i) not in ("every", "each"):
        return None
    if reader.word(i + 1) == "time" and reader.word(i + 2) is None:  # "say hello every time": no event follows
        return i + 2
    j = i + 1
    if number(reader.word(j)) is not None or reader.word(j) in ("other", "few"):
        j += 1
    return j + 1 if reader.word(j) in SCHEDULE_UNITS else None


TIME_WORDS = frozenset({"today", "tonight", "tomorrow", "yesterday", "later", "soon", "shortly"})
"""Words that say when, alone: "go to the kitchen tomorrow"."""

DAY_NAMES = frozenset({d + s for d in ("monday", "tuesday", "wednesday", "thursday", "friday", "saturday", "sunday",
                                       "weekend", "weekday") for s in ("", "s")})
DAY_PARTS = frozenset({"morning", "afternoon", "evening", "night"})
CLOCK_WORDS = frozenset({"noon", "midnight", "dawn", "dusk", "sunrise", "sunset", "bedtime", "lunchtime", "dinnertime"})
MERIDIEM = frozenset({"am", "pm", "o'clock", "oclock"})
DELAY_UNITS = frozenset({"second", "seconds", "minute", "minutes", "hour", "hours", "day", "days", "week", "weeks"})
CLOCK_PREPOSITIONS = frozenset({"at", "around", "by", "before", "after", "until", "till", "past"})
"""Words before a clock time or a time of day that keep it a time: "at noon", "before 5 pm", "until midnight"."""
_CLOCK_TOKEN = re.compile(r"\d{1,2}(?:am|pm)")


def _clock_end(reader: _Words, j: int) -> int | None:
    """The end of a clock time at token ``j``: "5pm", "5 pm", "7 o'clock", "5:30", "5:30 pm"."""
    word = reader.word(j)
    if word is not None and _CLOCK_TOKEN.fullmatch(word):
        return j + 1
    if number(word) is None:
        return None
    if reader.word(j + 1) in MERIDIEM:
        return j + 2
    if reader.word(j + 1) is None and number(reader.word(j + 2)) is not None:  # "5:30" (the colon is no word)
        return j + 4 if reader.word(j + 3) in MERIDIEM else j + 3
    return None


def time_at(reader: _Words, i: int) -> int | None:
    """The end of a time starting at token ``i`` (a clock time, a day, a part of a day, a delay or a duration:
    "at 5 pm", "tomorrow", "on monday", "in the morning", "in 10 minutes", "for an hour"), or None."""
    word, nxt = reader.word(i), reader.word(i + 1)
    if word in TIME_WORDS or word in DAY_NAMES:
        return i + 1
    if (word == "this" and nxt in DAY_PARTS) or (word == "on" and nxt in DAY_NAMES) or (word == "at" and nxt == "night"):
        return i + 2
    if word in CLOCK_PREPOSITIONS and nxt in CLOCK_WORDS:
        return i + 2
    if word == "in" and nxt == "the" and reader.word(i + 2) in DAY_PARTS:
        return i + 3
    if word in ("in", "for", "within"):
        j = i + 1 + (nxt == "a" and reader.word(i + 2) == "few")
        if reader.word(j) in ("a", "an", "few") or number(reader.word(j)) is not None:
            return j + 2 if reader.word(j + 1) in DELAY_UNITS else None
    return _clock_end(reader, i + 1 if word in CLOCK_PREPOSITIONS else i)


def find_times(reader: _Words, start: int, end: int) -> list[tuple[int, int]]:
    """The times among tokens ``start`` to ``end``, as (start, end) token ranges, none inside another."""
    found: list[tuple[int, int]] = []
    i = start
    while i < end:
        stop = time_at(reader, i)
        if stop is not None and stop <= end:
            found.append((i, stop))
            i = stop
        else:
            i += 1
    return found


def find_schedules(reader: _Words, start: int, end: int) -> list[tuple[int, int]]:
    """The schedules among tokens ``start`` to ``end``, as (start, end) token ranges."""
    found = []
    for i in range(start, end):
        stop = schedule_at(reader, i)
        if stop is not None and stop <= end:
            found.append((i, stop))
    return found


def count_start(reader: _Words, start: int, end: int) -> int:
    """Where a count, a schedule or a manner word ending the tokens ``start`` to ``end`` begins (``end`` when
    there is none): unquoted speech stops before any ("say hello every 5 minutes", "say hello politely" say
    "hello"; the manner word is then reported)."""
    while True:
        cut = _trailing(reader, start, end)
        if cut == end:
            return end
        end = cut


def _trailing(reader: _Words, start: int, end: int) -> int:
    """Where one manner word, schedule or count ending the tokens ``start`` to ``end`` begins, else ``end``."""
    if end - 1 > start and reader.word(end - 1) in MANNER_WORDS:
        return end - 1
    for length in (4, 3, 2):  # "3 times a day", "every 10 minutes", "every hour"
        i = end - length
        if i > start and schedule_at(reader, i) == end:
            return i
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
