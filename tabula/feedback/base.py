"""What every piece of feedback shares: the warning, the requirements, the search budget."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from tabula.session import Session
from tabula.synthesis.problem import TraceProblem
from tabula.synthesis.result import SynthesisResult

EXHAUSTIVE_LIMIT = 6
"""Up to this many requirements, the conflict search also tries every smaller subset (smallest set)."""


@dataclass(frozen=True)
class FeedbackWarning:
    """One piece of feedback. ``kind``: guess, created, nondeterminism, conflict, tail, unused, cut, holding,
    repeats, opener, ruled-out, inferred."""

    kind: Literal["guess", "created", "nondeterminism", "conflict", "tail", "unused", "cut", "holding", "repeats",
                  "opener", "ruled-out", "inferred"]
    recording: int | None
    message: str
    details: tuple[str, ...] = ()

    def as_json(self) -> dict:
        return {"kind": self.kind, "recording": self.recording, "message": self.message, "details": list(self.details)}


@dataclass(frozen=True)
class Requirement:
    """A requirement of a trace problem: ``kind`` waypoint, command or detached, ``index`` its position."""

    kind: Literal["waypoint", "command", "detached"]
    index: int
    text: str

    def describe(self) -> str:
        if self.kind == "waypoint":
            return f"visiting {self.text!r} (waypoint {self.index + 1} of the sketch)"
        if self.kind == "command":
            return f"doing {self.text} (command {self.index + 1} of the utterance)"
        return f"using {self.text!r} (named in the utterance)"


GUESS_NODE_LIMIT = 2000
"""Search nodes allowed per re-solve when looking for equally cheap hole fillings (beyond: undecided)."""

FEEDBACK_NODES = 2000
"""A* nodes every feedback run may spend, however little search the synthesis needed."""
FEEDBACK_FACTOR = 4
"""... plus this many times the A* nodes the synthesis of the session used."""


class SearchBudget:
    """The search work one feedback run may still do, in A* nodes; every re-solve takes its node limit from
    it and is charged what it used (a check without a search costs one node). Deterministic, unlike a clock."""

    def __init__(self, nodes: int) -> None:
        self.nodes = nodes
        self.left = nodes
        self.skipped = 0  # checks not made because the budget had run out

    @property
    def spent(self) -> bool:
        return self.left <= 0

    def skip(self) -> None:
        self.skipped += 1

    def limit(self, wanted: int) -> int:
        """The node limit of the next re-solve: what it wants, at most what is left."""
        return max(1, min(wanted, self.left))

    def charge(self, nodes: int) -> None:
        self.left -= max(1, nodes)

    @classmethod
    def for_session(cls, session: Session) -> SearchBudget:
        used = sum(o.result.stats.nodes for o in session.outcomes if o.result.stats.backend == "astar")
        return cls(FEEDBACK_NODES + FEEDBACK_FACTOR * used)


def _solve(problem: TraceProblem, time_limit: float, node_limit: int = 2_000_000) -> SynthesisResult:
    from tabula.synthesis.backends.astar import AStarBackend

    return AStarBackend(node_limit=node_limit).solve(problem, time_limit=time_limit)
