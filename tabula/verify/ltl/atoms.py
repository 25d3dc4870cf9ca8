"""Atoms as written in a property, resolved against the domain: ``at(kitchen)``, ``var(x = y)``, ``put(_, chest)``.

Names are checked here: an unknown action or state variable, a wrong number of arguments, or (when the
known places and entities are given) an unknown place, entity or event is a :class:`PropertyError` at its
position. A quoted argument of an entity parameter (``grab("groceries")``) names the entity, checked like a
bare one; a quoted or bare argument of a speech parameter is speech. ``idle()`` is ``idle``.
"""

from __future__ import annotations

from tabula.model import Domain, Speech
from tabula.program.simulate import token_key
from tabula.verify.ltl.ast import ArgPattern, Atom
from tabula.verify.ltl.lexer import RawArg, Scanner

__all__ = ["SPECIAL_ATOMS", "AtomBuilder"]

SPECIAL_ATOMS = ("at", "carrying", "var", "event", "waiting", "end")
"""Atom names that are not actions."""


class AtomBuilder:
    """Builds the atom of a name and its raw arguments; errors point into the scanner's text."""

    def __init__(self, scan: Scanner, domain: Domain, names: set[str] | None, events: set[str] | None = None) -> None:
        self.scan = scan
        self.domain = domain
        self.names = names
        self.events = events  # event tokens (normal form) the program has; others are checked against the domain

    def known(self, name: str, at: int, what: str) -> None:
        """Reject a place or entity outside the known names (when they are known)."""
        if self.names is not None and name not in self.names:
            self.scan.error(f"unknown {what} {name!r}", at)

    def build(self, name: str, args: list[RawArg] | None, start: int) -> Atom:
        """The atom ``name(args)`` that starts at ``start`` and ends at the scanner's cursor."""
        text = self.scan.text[start:self.scan.i].strip()
        if name in ("waiting", "end"):
            if args:
                self.scan.error(f"{name} takes no arguments", start)
            return Atom(name, text=text)  # type: ignore[arg-type]
        special = {"at": self._at, "carrying": self._carrying, "event": self._event, "var": self._var}.get(name)
        if special is not None:
            return special(args, start, text)
        return self._action(name, args, start, text)

    def _at(self, args: list[RawArg] | None, start: int, text: str) -> Atom:
        if not args or len(args) != 1:
            self.scan.error("at takes one place: at(kitchen)", start)
        self.known(args[0].text, args[0].at, "place")
        return Atom("at", args[0].text, text=text)

    def _carrying(self, args: list[RawArg] | None, start: int, text: str) -> Atom:
        if args is None:
            return Atom("carrying", text=text)
        if len(args) != 1:
            self.scan.error("carrying takes at most one item: carrying(groceries)", start)
        self.known(args[0].text, args[0].at, "item")
        return Atom("carrying", args[0].text, text=text)

    def _event(self, args: list[RawArg] | None, start: int, text: str) -> Atom:
        if not args or len(args) != 1:
            self.scan.error("event takes one event: event(approach), event(hear:yes)", start)
        token = token_key(args[0].text)
        if self.names is not None and token not in (self.events or set()):
            self._check_event(token, args[0].at)
        return Atom("event", token, text=text)

    def _check_event(self, token: str, at: int) -> None:
        """An event the program does not have must still be one the domain can produce: a trigger's name
        (``approach`` for ``when_approach``), ``hear:...`` for a trigger that takes speech, with known entities."""
        head, *rest = token.split(":")
        triggers = [a for a in self.domain.actions if a.is_trigger]
        if head == "hear" and any(a.params and all(p.is_speech for p in a.params) for a in triggers):
            return
        schema = next((a for a in triggers if a.name.removeprefix("when_") == head or a.name == head), None)
        if schema is None:
            known = sorted({"hear:TEXT" if a.params and all(p.is_speech for p in a.params)
                            else a.name.removeprefix("when_") for a in triggers})
            self.scan.error(f"unknown event {token!r} (events: {', '.join(known) or 'none in this domain'})", at)
        if len(rest) != len(schema.params):
            self.scan.error(f"event {head} takes {len(schema.params)} argument(s), got {len(rest)}", at)
        for arg in rest:
            if arg != "_":
                self.known(arg, at, "entity")

    def _var(self, args: list[RawArg] | None, start: int, text: str) -> Atom:
        if not args or len(args) != 1:
            self.scan.error("var takes one variable: var(interruptable) or var(carryingItem = toy)", start)
        d, at = self.domain, args[0].at
        var, _, value = args[0].text.partition("=")
        var = var.strip()
        if var not in d.variables:
            self.scan.error(f"unknown state variable {var!r} (the domain has {', '.join(d.variables)})", at)
        value = value.strip()
        if not value:
            return Atom("var", var, text=text)
        if d.variables[var].type == "bool":
            if value not in ("true", "false"):
                self.scan.error(f"{var} is a bool variable: compare it with true or false", at)
            return Atom("var", var, value=value == "true", text=text)
        if len(value) >= 2 and value[0] == value[-1] and value[0] in "\"'":
            value = value[1:-1]
        return Atom("var", var, value=value, text=text)

    def _action(self, name: str, args: list[RawArg] | None, start: int, text: str) -> Atom:
        d = self.domain
        schema = d.actions_by_name.get(name)
        if schema is None:
            actions = ", ".join(a.name for a in d.actions if a.is_command and not a.is_noop)
            self.scan.error(f"unknown action or atom {name!r} (atoms: {', '.join(SPECIAL_ATOMS)}; actions: {actions})",
                            start)
        if args is None or (not args and not schema.params):
            return Atom("action", name, text=text)
        if len(args) != len(schema.params):
            self.scan.error(f"{name} takes {len(schema.params)} argument(s), got {len(args)}", start)
        bound: list[ArgPattern] = []
        for arg, param in zip(args, schema.params):
            if not arg.quoted and arg.text == "_":
                bound.append(None)
            elif param.is_speech:
                bound.append(Speech(text=arg.text))
            else:  # an entity, bare or quoted (quotes allow a name with a comma or parenthesis)
                self.known(arg.text, arg.at, "entity")
                bound.append(arg.text)
        return Atom("action", name, tuple(bound), text=text)
