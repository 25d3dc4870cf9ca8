"""Scanning property text: operators, names and raw atom arguments, with 1-based error positions.

The parser (:mod:`tabula.verify.ltl.parser`) reads the text through a :class:`Scanner`; every problem is a
:class:`PropertyError` naming the property and the position where it was found.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import NoReturn

from tabula.errors import InputError

__all__ = ["PropertyError", "RawArg", "Scanner"]

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


class PropertyError(InputError):
    """A property that does not parse or names something the domain lacks; names the property and the position."""

    def __init__(self, text: str, position: int, message: str) -> None:
        self.text = text
        self.position = position
        super().__init__("property", None, f"{text!r}: position {position}: {message}")


@dataclass(frozen=True)
class RawArg:
    """One argument of an atom as written: its text, whether it was quoted, and where it starts (0-based)."""

    text: str
    quoted: bool
    at: int


class Scanner:
    """A cursor over property text: skips blanks, matches operators and words, reads atom arguments."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.i = 0

    def error(self, message: str, at: int | None = None) -> NoReturn:
        """Raise a :class:`PropertyError` at ``at`` (0-based; default: the cursor)."""
        raise PropertyError(self.text, (self.i if at is None else at) + 1, message)

    def skip(self) -> None:
        while self.i < len(self.text) and self.text[self.i].isspace():
            self.i += 1

    def at_end(self) -> bool:
        """Whether only blanks are left."""
        self.skip()
        return self.i >= len(self.text)

    def peek(self, token: str) -> bool:
        """Whether ``token`` comes next (a word only as a whole word)."""
        self.skip()
        if not self.text.startswith(token, self.i):
            return False
        if token[-1].isalpha():
            end = self.i + len(token)
            return end >= len(self.text) or not (self.text[end].isalnum() or self.text[end] == "_")
        return True

    def take(self, *tokens: str) -> str | None:
        """Consume the first of ``tokens`` that comes next, and return it."""
        for token in tokens:
            if self.peek(token):
                self.i += len(token)
                return token
        return None

    def found(self) -> str:
        """What comes next, for error messages: a quoted word or character, or the end."""
        self.skip()
        if self.i >= len(self.text):
            return "the end of the property"
        m = re.match(r"[A-Za-z_][A-Za-z0-9_]*|\S", self.text[self.i:])
        return repr(m.group(0)) if m else "the end of the property"

    def name(self) -> str | None:
        """The name at the cursor (not consumed), or None."""
        m = _NAME.match(self.text, self.i)
        return m.group(0) if m else None

    def opens_arguments(self) -> bool:
        """Whether an argument list ``(`` follows (blanks skipped)."""
        self.skip()
        return self.i < len(self.text) and self.text[self.i] == "("

    def event_argument(self) -> list[RawArg]:
        """The one argument of ``event(...)``: raw text up to the closing parenthesis (quotes allowed)."""
        self.i += 1
        at, quoted = self.i, False
        while self.i < len(self.text) and (quoted or self.text[self.i] != ")"):
            if self.text[self.i] == '"':
                quoted = not quoted
            self.i += 1
        if self.i >= len(self.text):
            self.error("expected ')' to close event(")
        raw = self.text[at:self.i].strip()
        self.i += 1
        if not raw:
            self.error("expected an event, e.g. event(approach)", at)
        return [RawArg(raw, False, at)]

    def arguments(self) -> list[RawArg]:
        """The arguments of an atom, from ``(`` to ``)``: quoted strings or bare text (blanks collapsed)."""
        assert self.text[self.i] == "("
        self.i += 1
        args: list[RawArg] = []
        while True:
            self.skip()
            args.append(self._quoted() if self.i < len(self.text) and self.text[self.i] in "\"'" else self._bare())
            self.skip()
            if self.take(")"):
                return args
            if not self.take(","):
                self.error(f"expected ',' or ')' in the argument list, found {self.found()}")

    def _quoted(self) -> RawArg:
        at, quote = self.i, self.text[self.i]
        end = self.text.find(quote, self.i + 1)
        if end < 0:
            self.error("unterminated string")
        self.i = end + 1
        return RawArg(self.text[at + 1:end], True, at)

    def _bare(self) -> RawArg:
        at = self.i
        m = re.match(r"[^,()\"']*", self.text[self.i:])
        raw = m.group(0) if m else ""
        self.i += len(raw)
        if not raw.strip():
            self.error(f"expected an argument, found {self.found()}")
        return RawArg(" ".join(raw.split()), False, at)
