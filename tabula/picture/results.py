"""What a case picture shows beyond the case itself: the synthesis results, handed in by the caller.

The picture layer does not run synthesis: ``tabula render`` (or any caller) synthesizes the case and
passes the outcome per recording, the world after synthesis and the assembled program.
"""

from __future__ import annotations

from dataclasses import dataclass

from tabula.model.program import Program
from tabula.model.world import World
from tabula.sketch.regions import Waypoints
from tabula.synthesis.result import SynthesisResult

__all__ = ["RecordingResult", "CaseResults"]


@dataclass(frozen=True)
class RecordingResult:
    """One recording's synthesis: the waypoints its sketch gave and what the backend returned."""

    index: int
    waypoints: Waypoints
    result: SynthesisResult

    @property
    def regions(self) -> tuple[str, ...]:
        """The sketch as regions, its start point first."""
        return (self.waypoints.start, *self.waypoints.drawn)


@dataclass(frozen=True)
class CaseResults:
    """Synthesis results for a case picture.

    ``world`` is the world after synthesis (with the objects it created); ``recordings`` holds one
    entry per recording synthesized (synthesis stops at the first without an admissible trace);
    ``program`` is the program assembled from them, if any; ``note`` is shown in red under it.
    """

    world: World
    recordings: tuple[RecordingResult, ...] = ()
    program: Program | None = None
    note: str | None = None

    def recording(self, index: int) -> RecordingResult | None:
        return next((r for r in self.recordings if r.index == index), None)
