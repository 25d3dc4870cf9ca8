"""Negation normal form: formulas with negation on atoms only, and *release* as the dual of *until*.

The tableau (:mod:`tabula.verify.ltl.tableau`) works on these nodes. Each node carries ``key``, a canonical
text of its structure (``('U', ('T',), ('lit', Atom(...), True))``); nodes are equal when their keys are,
and sets of obligations are put in the order of their keys, which makes every exploration, and so every
counterexample, the same from run to run.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from tabula.verify.ltl.ast import (
    Always, And, Atom, Const, Eventually, Formula, Iff, Implies, Next, Not, Or, Until,
)

__all__ = ["Nnf", "NTrue", "NFalse", "NLit", "NAnd", "NOr", "NNext", "NUntil", "NRelease", "TRUE", "FALSE", "nnf",
           "untils", "nnf_children"]


class _Node:
    """Equality and hashing by ``key``, computed once when the node is made (set beside the dataclass fields)."""

    key: str
    _hash: int

    def _text(self) -> str:
        raise NotImplementedError  # pragma: no cover

    def __post_init__(self) -> None:
        key = self._text()
        object.__setattr__(self, "key", key)
        object.__setattr__(self, "_hash", hash(key))

    def __eq__(self, other: object) -> bool:
        return self is other or (isinstance(other, _Node) and self.key == other.key)

    def __hash__(self) -> int:
        return self._hash


@dataclass(frozen=True, eq=False)
class NTrue(_Node):
    """``true``."""

    def _text(self) -> str:
        return "('T',)"


@dataclass(frozen=True, eq=False)
class NFalse(_Node):
    """``false``."""

    def _text(self) -> str:
        return "('F',)"


@dataclass(frozen=True, eq=False)
class NLit(_Node):
    """An atom (``positive``) or its negation."""

    atom: Atom
    positive: bool

    def _text(self) -> str:
        return f"('lit', {self.atom!r}, {self.positive!r})"


@dataclass(frozen=True, eq=False)
class _Binary(_Node):
    left: Nnf
    right: Nnf
    tag: ClassVar[str] = ""  # the operator's name in ``key``

    def _text(self) -> str:
        return f"('{self.tag}', {self.left.key}, {self.right.key})"


@dataclass(frozen=True, eq=False)
class NAnd(_Binary):
    tag = "and"


@dataclass(frozen=True, eq=False)
class NOr(_Binary):
    tag = "or"


@dataclass(frozen=True, eq=False)
class NUntil(_Binary):
    """``left`` holds until ``right`` does, and ``right`` eventually does."""

    tag = "U"


@dataclass(frozen=True, eq=False)
class NRelease(_Binary):
    """``right`` holds up to and including the first position where ``left`` does (forever if never)."""

    tag = "R"


@dataclass(frozen=True, eq=False)
class NNext(_Node):
    """``f`` holds at the next position."""

    f: Nnf

    def _text(self) -> str:
        return f"('X', {self.f.key})"


Nnf = NTrue | NFalse | NLit | NAnd | NOr | NNext | NUntil | NRelease
"""A formula in negation normal form."""

TRUE = NTrue()
FALSE = NFalse()


def nnf(f: Formula, positive: bool = True) -> Nnf:
    """Negation normal form of ``f`` (of its negation when ``positive`` is False)."""
    if isinstance(f, Const):
        return TRUE if f.value == positive else FALSE
    if isinstance(f, Atom):
        return NLit(f, positive)
    if isinstance(f, Not):
        return nnf(f.f, not positive)
    if isinstance(f, (And, Or)):  # De Morgan: a negated conjunction is a disjunction, and back
        node = NAnd if isinstance(f, And) == positive else NOr
        return node(nnf(f.left, positive), nnf(f.right, positive))
    if isinstance(f, Implies):
        return nnf(Or(Not(f.left), f.right), positive)
    if isinstance(f, Iff):
        return nnf(And(Implies(f.left, f.right), Implies(f.right, f.left)), positive)
    if isinstance(f, Next):
        return NNext(nnf(f.f, positive))
    if isinstance(f, Always):
        return NRelease(FALSE, nnf(f.f, True)) if positive else NUntil(TRUE, nnf(f.f, False))
    if isinstance(f, Eventually):
        return NUntil(TRUE, nnf(f.f, True)) if positive else NRelease(FALSE, nnf(f.f, False))
    if isinstance(f, Until):
        node = NUntil if positive else NRelease
        return node(nnf(f.left, positive), nnf(f.right, positive))
    raise TypeError(f)  # pragma: no cover


def nnf_children(f: Nnf) -> tuple[Nnf, ...]:
    """The direct subformulas of ``f``, left to right."""
    if isinstance(f, _Binary):
        return (f.left, f.right)
    if isinstance(f, NNext):
        return (f.f,)
    return ()


def untils(f: Nnf) -> list[NUntil]:
    """The distinct *until* subformulas of ``f``, in pre-order (each is an acceptance condition)."""
    out: list[NUntil] = []

    def walk(g: Nnf) -> None:
        if isinstance(g, NUntil) and g not in out:
            out.append(g)
        for child in nnf_children(g):
            walk(child)

    walk(f)
    return out
