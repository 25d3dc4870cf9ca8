"""Grounded actions and traces: what synthesis produces for one recording."""

from __future__ import annotations

from pydantic import Field

from tabula.model.domain import Frozen
from tabula.model.hints import Speech
from tabula.model.names import Name

__all__ = ["GroundAction", "Trace"]


class GroundAction(Frozen):
    """An action with every argument fixed: entity names, or speech."""

    action: Name
    args: tuple[Speech | Name, ...] = ()

    def __str__(self) -> str:
        shown = [repr(a.text) if isinstance(a, Speech) else a for a in self.args]
        return f"{self.action}({', '.join(shown)})"


class Trace(Frozen):
    """A sequence of grounded actions; each move starts a visit of its target.

    ``first_visits`` is how many visits are first visits: the rest replay the lasso that
    closes at ``loop_start`` (an index into the first visits), or None for a path.
    ``rejoins`` marks a trace of an attached recording whose last move enters a state an
    earlier recording's program already has (the program goes on from there).
    """

    actions: tuple[GroundAction, ...] = ()
    first_visits: int = Field(default=0, ge=0)
    loop_start: int | None = None
    rejoins: bool = False

    def __str__(self) -> str:
        return " ".join(str(a) for a in self.actions)
