"""Robot-state values: what a state variable can hold, including the value nobody knows yet.

A value is a bool, an entity name (``""`` is nothing), ``None`` (*undefined*: a precondition on it holds
vacuously, docs/semantics.md "The trace problem") or :data:`UNKNOWN`: the variable holds *some* value that
synthesis and verification cannot name (a branch reached with different items in hand, an item received
on a trigger whose argument was left out). An unknown value satisfies no precondition until an action
sets the variable (docs/semantics.md, "Program assembly").
"""

from __future__ import annotations

from dataclasses import dataclass

from tabula.model.domain import Domain, ParamRef
from tabula.model.hints import Hole, Speech

__all__ = ["Unknown", "UNKNOWN", "StateValue", "is_unknown", "merge_values", "bind_conditions"]


@dataclass(frozen=True)
class Unknown:
    """The unknown value: equal only to itself, so it meets no precondition."""

    def __repr__(self) -> str:
        return "unknown"

    def __str__(self) -> str:
        return "unknown"


UNKNOWN = Unknown()
"""The one unknown value (every :class:`Unknown` compares equal to it)."""

StateValue = bool | str | None | Unknown
"""A value of a robot-state variable."""


def is_unknown(value: object) -> bool:
    """Whether ``value`` is the unknown value."""
    return isinstance(value, Unknown)


def merge_values(states: list[tuple[StateValue, ...]]) -> tuple[StateValue, ...]:
    """One state standing for several: a variable on which they agree keeps its value, any other is unknown.

    A plan that is admissible from the merged state is admissible from each of them, since an unknown value
    meets no precondition (docs/semantics.md, "Program assembly")."""
    if not states:
        raise ValueError("no state to merge")
    return tuple(column[0] if all(v == column[0] and type(v) is type(column[0]) for v in column) else UNKNOWN
                 for column in zip(*states))


def bind_conditions(domain: Domain, name: str, args: tuple, conditions: dict) -> list[tuple[int, StateValue]]:
    """The pre- or postconditions of action ``name`` called with ``args``, as (variable index, value): parameter
    references are bound to the arguments; one bound to a hole (``when_receive(_)``: the item is not known) has
    the unknown value."""
    schema = domain.action(name)
    index = {v.name: i for i, v in enumerate(domain.state)}
    binding = {p.name: a for p, a in zip(schema.params, args)}
    out = []
    for var, value in conditions.items():
        if isinstance(value, ParamRef):
            bound = binding.get(value.param)
            if bound is None:
                continue
            value = UNKNOWN if isinstance(bound, Hole) else bound.text if isinstance(bound, Speech) else bound
        out.append((index[var], value))
    return out
