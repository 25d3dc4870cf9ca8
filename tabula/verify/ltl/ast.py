"""The abstract syntax of properties: typed, frozen formula nodes (``docs/verify.md``, "The property language").

Nodes compare by value, so a parsed formula can be checked against one built by hand; ``text`` on an
atom is its source text (what reports print) and takes part in the comparison.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from tabula.model import Speech

__all__ = [
    "AtomKind", "ArgPattern", "Atom", "Const", "Not", "And", "Or", "Implies", "Iff", "Next", "Always", "Eventually",
    "Until", "Formula", "Property", "children", "atoms_of",
]

AtomKind = Literal["action", "at", "carrying", "var", "event", "waiting", "end"]
"""What an atom talks about: the step's action, its place, the robot state, the event taken, waiting, the end."""

ArgPattern = str | Speech | None
"""One argument an action atom asks for: an entity, a speech (compared without case), or None (any)."""


@dataclass(frozen=True)
class Atom:
    """An atomic proposition. ``name``: the action, place, item, variable or event token (None: any);
    ``args``: argument patterns of an action (None: any arguments); ``value``: a variable's wanted value."""

    kind: AtomKind
    name: str | None = None
    args: tuple[ArgPattern, ...] | None = None
    value: bool | str | None = None
    text: str = ""

    def __str__(self) -> str:
        return self.text


@dataclass(frozen=True)
class Const:
    """``true`` or ``false``."""

    value: bool


@dataclass(frozen=True)
class _Unary:
    f: Formula


@dataclass(frozen=True)
class _Binary:
    left: Formula
    right: Formula


@dataclass(frozen=True)
class Not(_Unary):
    """``! f``."""


@dataclass(frozen=True)
class Next(_Unary):
    """``next f``: ``f`` holds at the next position."""


@dataclass(frozen=True)
class Always(_Unary):
    """``always f``: ``f`` holds at this position and every later one."""


@dataclass(frozen=True)
class Eventually(_Unary):
    """``eventually f``: ``f`` holds at this position or a later one."""


@dataclass(frozen=True)
class And(_Binary):
    """``left & right``."""


@dataclass(frozen=True)
class Or(_Binary):
    """``left | right``."""


@dataclass(frozen=True)
class Implies(_Binary):
    """``left -> right``."""


@dataclass(frozen=True)
class Iff(_Binary):
    """``left <-> right``."""


@dataclass(frozen=True)
class Until(_Binary):
    """Strong until: ``right`` eventually holds, and ``left`` holds at every position before it."""


Formula = Atom | Const | Not | And | Or | Implies | Iff | Next | Always | Eventually | Until
"""A property formula."""


@dataclass(frozen=True)
class Property:
    """A parsed property: its source text and formula."""

    text: str
    formula: Formula


def children(f: Formula) -> tuple[Formula, ...]:
    """The direct subformulas of ``f``, left to right (none for atoms and constants)."""
    if isinstance(f, _Unary):
        return (f.f,)
    if isinstance(f, _Binary):
        return (f.left, f.right)
    return ()


def atoms_of(f: Formula) -> list[Atom]:
    """The distinct atoms of ``f``, in the order they first appear."""
    out: list[Atom] = []

    def walk(g: Formula) -> None:
        if isinstance(g, Atom):
            if g not in out:
                out.append(g)
        for child in children(g):
            walk(child)

    walk(f)
    return out
