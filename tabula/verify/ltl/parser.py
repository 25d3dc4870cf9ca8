"""Parsing properties: the grammar of ``docs/verify.md`` ("The property language") by recursive descent.

Precedence, loosest first: ``->`` and ``<->`` (right-associative), ``|``, ``&``, ``until``
(right-associative), then the prefix operators ``!``, ``always``, ``eventually``, ``next`` (also ``[]``,
``<>``, ``&&``, ``||``).
"""

from __future__ import annotations

from typing import Callable, Iterable

from tabula.model import Domain, World
from tabula.model.program import Program
from tabula.program.simulate import event_token, token_key
from tabula.verify.ltl.ast import (
    Always, And, Atom, Const, Eventually, Formula, Iff, Implies, Next, Not, Or, Property, Until,
)
from tabula.verify.ltl.atoms import AtomBuilder
from tabula.verify.ltl.lexer import Scanner

__all__ = ["parse_property", "known_names", "known_events"]

_PREFIX = (("always", Always), ("[]", Always), ("eventually", Eventually), ("<>", Eventually), ("next", Next))


class _Parser:
    """One property's grammar, over a :class:`Scanner`; atoms are resolved by an :class:`AtomBuilder`."""

    def __init__(self, text: str, domain: Domain, names: set[str] | None, events: set[str] | None = None) -> None:
        self.scan = Scanner(text)
        self.atoms = AtomBuilder(self.scan, domain, names, events)

    def parse(self) -> Formula:
        s = self.scan
        if s.at_end():
            s.error("empty property: expected a formula")
        f = self.implication()
        if not s.at_end():
            s.error(f"unexpected {s.found()} (expected an operator or the end)")
        return f

    def implication(self) -> Formula:
        left = self.disjunction()
        if self.scan.take("->"):
            return Implies(left, self.implication())
        if self.scan.take("<->"):
            return Iff(left, self.implication())
        return left

    def disjunction(self) -> Formula:
        return self._chain(self.conjunction, "|", Or)

    def conjunction(self) -> Formula:
        return self._chain(self.until, "&", And)

    def _chain(self, operand: Callable[[], Formula], symbol: str, node: type[And] | type[Or]) -> Formula:
        """``operand (symbol operand)*``, left-associative; the symbol may be doubled (``||``, ``&&``)."""
        f = operand()
        while self.scan.peek(symbol):
            self.scan.take(symbol * 2, symbol)
            f = node(f, operand())
        return f

    def until(self) -> Formula:
        left = self.unary()
        if self.scan.take("until"):
            return Until(left, self.until())
        return left

    def unary(self) -> Formula:
        s = self.scan
        if s.peek("!") and not s.peek("!="):
            s.take("!")
            return Not(self.unary())
        for word, node in _PREFIX:
            if s.take(word):
                return node(self.unary())
        return self.primary()

    def primary(self) -> Formula:
        s = self.scan
        s.skip()
        start = s.i
        if s.take("("):
            f = self.implication()
            if not s.take(")"):
                s.error(f"expected ')' to close the '(' at position {start + 1}, found {s.found()}")
            return f
        name = s.name()
        if name is None:
            s.error(f"expected a formula, found {s.found()}")
        if name == "until":
            s.error(f"expected a formula before 'until', found {s.found()}")
        s.i += len(name)
        if name in ("true", "false"):
            return Const(name == "true")
        return self.atom(name, start)

    def atom(self, name: str, start: int) -> Atom:
        s = self.scan
        args = None
        if s.opens_arguments():
            empty = name not in ("at", "carrying", "var", "event") and self._empty_arguments()  # idle(), waiting()
            args = [] if empty else s.event_argument() if name == "event" else s.arguments()
        return self.atoms.build(name, args, start)

    def _empty_arguments(self) -> bool:
        """Consume ``( )`` (an empty argument list, as in ``idle()``) if it comes next."""
        s = self.scan
        end = s.i + 1
        while end < len(s.text) and s.text[end].isspace():
            end += 1
        if end < len(s.text) and s.text[end] == ")":
            s.i = end + 1
            return True
        return False


def parse_property(text: str, domain: Domain, names: Iterable[str] | None = None,
                   events: Iterable[str] | None = None) -> Property:
    """Parse a property; :class:`~tabula.verify.ltl.lexer.PropertyError` names the position of the first problem.

    ``names``, when given, are the places and entities atoms may mention (others are rejected), and an
    ``event(...)`` must be one of ``events`` (tokens in normal form) or one the domain's triggers produce.
    """
    known = set(names) if names is not None else None
    return Property(text, _Parser(text, domain, known, set(events or ())).parse())


def known_events(program: Program) -> set[str]:
    """The event tokens (normal form) of the program's transitions."""
    return {token_key(event_token(t.event)) for t in program.transitions if t.event is not None}


def known_names(program: Program, domain: Domain, world: World | None) -> set[str]:
    """Places and entities a property may mention: the catalog, the world, and the program's own."""
    names = {e.name for e in domain.catalog}
    if world is not None:
        names |= set(world.names)
    for s in program.states:
        names.add(s.location)
        for a in s.actions:
            names |= {x for x in a.args if isinstance(x, str)}
    return names
