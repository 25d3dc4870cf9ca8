"""Robot-state values: what a state variable can hold, including the value nobody knows yet.

A value is a bool, an entity name (``""`` is nothing), ``None`` (*undefined*: a precondition on it holds
vacuously, docs/semantics.md "The trace problem") or :data:`UNKNOWN`: the variable holds *some* value that
synthesis and verification cannot name (a branch reached with different items in hand, an item received
on a trigger whose argument was left out). An unknown value satisfies no precondition until an action
sets the variable (docs/semantics.md, "Program assembly").
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Unknown", "UNKNOWN", "StateValue", "is_unknown", "merge_values"]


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
