"""What a backend returns: a status, the cost broken down by penalty, the trace, and statistics."""

from __future__ import annotations

from enum import Enum

from pydantic import Field

from tabula.model.domain import Frozen
from tabula.model.trace import Trace

__all__ = ["Status", "Cost", "Stats", "SynthesisResult"]


class Status(str, Enum):
    """How a synthesis run ended."""

    optimal = "optimal"  # an admissible trace of proven minimum cost
    feasible = "feasible"  # an admissible trace, optimality not proven
    infeasible = "infeasible"  # proven: no admissible trace exists (see the reason)
    timeout = "timeout"  # a limit was hit; the best trace found so far, if any


class Cost(Frozen):
    """Cost of a trace by penalty (counts times weights); ``total`` is their sum."""

    actions: int = 0
    empty_waypoints: int = 0
    creations: int = 0
    duplicate_creations: int = 0

    @property
    def total(self) -> int:
        return self.actions + self.empty_waypoints + self.creations + self.duplicate_creations


class Stats(Frozen):
    """Solver statistics: nodes expanded (A*) or solver calls, wall time, and the bound used."""

    backend: str
    seconds: float = Field(ge=0)
    nodes: int = 0
    length_bound: int | None = None
    lower_bound: int | None = None
    """A proven lower bound on the optimal cost: with a trace, its cost minus this is the gap."""


class SynthesisResult(Frozen):
    """The answer to a :class:`~tabula.synthesis.problem.TraceProblem`.

    ``created`` lists objects the trace adds to the world as ``(name, container)``;
    ``reason`` says, for an infeasible problem, which requirement cannot be met.
    """

    status: Status
    trace: Trace | None = None
    cost: Cost | None = None
    created: tuple[tuple[str, str], ...] = ()
    reason: str | None = None
    stats: Stats

    @property
    def gap(self) -> int | None:
        """How far the trace's cost may be above the optimum (0: optimal cost; None: no bound)."""
        if self.cost is None or self.stats.lower_bound is None:
            return None
        return max(0, self.cost.total - self.stats.lower_bound)

    @property
    def ok(self) -> bool:
        return self.trace is not None and self.status in (Status.optimal, Status.feasible)
