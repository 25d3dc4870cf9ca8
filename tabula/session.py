"""The library's front door: a session holds a domain, a world and recordings, and keeps the
program synthesized from them up to date.

>>> from tabula.model.load import load_case
>>> from tabula.program.render import render_text
>>> session = Session.from_case(load_case("examples/groceries.json"))
>>> session.outcomes[0].result.cost.total
2
>>> print(render_text(session.program), end="")
main program (recording 0: "When I arrive, bring in the groceries.")
  on approach: go to groceries
  1. at groceries: grab(groceries)
  2. at cabinets: put(groceries, cabinets)
  then repeat from groceries

Recording *i* depends on the recordings before it (the world they changed, the states it can
attach to), so adding, removing or replacing a recording re-synthesizes it and those after it;
results of the recordings before it are kept.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from tabula.errors import InputError, SketchError
from tabula.model import Case, Domain, Hints, Penalties, PolylineSketch, Recording, World
from tabula.model.case import MapRef
from tabula.model.names import RECORDING_LIMIT
from tabula.model.program import Program
from tabula.sketch import Waypoints, waypoints_from_regions
from tabula.synthesis import SynthesisResult, TraceProblem, build_problem, get_backend

__all__ = ["Outcome", "Session", "HintSource"]

HintSource = Callable[[str, Domain, World], Hints]
"""Turns an utterance into hints (the language front end, or a table in tests)."""


def _parse_with_language(utterance: str, domain: Domain, world: World) -> Hints:
    from tabula.language import parse_utterance

    return parse_utterance(utterance, domain, world)


@dataclass(frozen=True)
class Outcome:
    """What synthesis made of one recording."""

    index: int
    recording: Recording
    hints: Hints
    waypoints: Waypoints
    problem: TraceProblem
    result: SynthesisResult
    world_before: World
    world_after: World

    @property
    def ok(self) -> bool:
        return self.result.ok


class Session:
    """Domain + world + recordings -> program, re-synthesized incrementally.

    ``hints`` turns utterances into hints (default: :func:`tabula.language.parse_utterance`);
    ``backend`` names the synthesis backend.
    """

    def __init__(
        self,
        domain: Domain,
        world: World,
        penalties: Penalties | None = None,
        *,
        backend: str = "astar",
        hints: HintSource | None = None,
        map_ref: MapRef | None = None,
        time_limit: float | None = None,
    ) -> None:
        self.domain = domain
        self.initial_world = world
        self.penalties = penalties or Penalties()
        self.backend = get_backend(backend)
        self.hint_source = hints or _parse_with_language
        self.map_ref = map_ref
        self.bounds = None  # the occupancy map polyline sketches must stay on, if any
        self.time_limit = time_limit
        self._recordings: list[Recording] = []
        self._outcomes: list[Outcome] = []
        self._programs: list[Program] = []  # _programs[i]: the program of outcomes 0..i (all feasible)

    @classmethod
    def from_case(cls, case: Case, base_dir: str | Path | None = None, **options) -> "Session":
        """A session holding every recording of ``case``, synthesized in order.

        ``base_dir`` is where the case file lies (its map image is relative to it). When the case
        has a map or region polygons, its geometry is validated first (overlaps, regions or
        sketches off the map, sketches through avoided regions).
        """
        session = cls(case.domain, case.world, case.penalties, map_ref=case.map, **options)
        if case.map is not None or any(r.polygon is not None for r in case.world.regions):
            from tabula.sketch.geometry import validate_case_geometry

            session.bounds = validate_case_geometry(case, base_dir)
        for recording in case.recordings:
            session.add_recording(recording)
        return session

    # ------------------------------------------------------------ editing

    @property
    def recordings(self) -> tuple[Recording, ...]:
        return tuple(self._recordings)

    @property
    def outcomes(self) -> tuple[Outcome, ...]:
        """One outcome per recording synthesized so far (synthesis stops at an infeasible one)."""
        return tuple(self._outcomes)

    def add_recording(self, recording: Recording) -> Outcome | None:
        """Append a recording and synthesize it; its outcome, or None after an infeasible one."""
        self._check_recording(recording)
        if len(self._recordings) >= RECORDING_LIMIT:
            raise InputError("recordings", len(self._recordings) + 1, f"at most {RECORDING_LIMIT} recordings")
        self._recordings.append(recording)
        self._resynthesize(len(self._recordings) - 1)
        return self._outcomes[-1] if len(self._outcomes) == len(self._recordings) else None

    def remove_recording(self, index: int) -> None:
        """Drop recording ``index``; re-synthesize the ones after it."""
        self._check_index(index)
        del self._recordings[index]
        self._resynthesize(index)

    def replace_recording(self, index: int, recording: Recording) -> None:
        """Swap recording ``index`` for another; re-synthesize it and the ones after it."""
        self._check_index(index)
        self._check_recording(recording)
        self._recordings[index] = recording
        self._resynthesize(index)

    @staticmethod
    def _check_recording(recording: Recording) -> None:
        if not isinstance(recording, Recording):
            raise InputError("recording", type(recording).__name__, "must be a tabula.model.Recording")

    def _check_index(self, index: int) -> None:
        if isinstance(index, bool) or not isinstance(index, int):
            raise InputError("recording", index, "a recording index must be a whole number")
        if not 0 <= index < len(self._recordings):
            raise InputError("recording", index, f"no such recording (there are {len(self._recordings)})")

    # ------------------------------------------------------------ results

    @property
    def world(self) -> World:
        """The world after every synthesized recording's changes."""
        return self._outcomes[-1].world_after if self._outcomes else self.initial_world

    @property
    def failed(self) -> Outcome | None:
        """The first recording without an admissible trace, if any."""
        return next((o for o in self._outcomes if not o.ok), None)

    @property
    def program(self) -> Program | None:
        """The program of every recording up to the first that failed (None if the first failed).

        Each recording is folded once: the program after each synthesized prefix is kept until an edit
        re-synthesizes that prefix (docs/semantics.md, "Program assembly").
        """
        from tabula.program.fold import attach

        for o in self._outcomes[len(self._programs):]:
            if not o.ok:
                break
            program = self._programs[-1] if self._programs else None
            self._programs.append(attach(
                program, self.domain.name, o.index, o.waypoints.start, o.result.trace, o.hints.trigger,
                self.domain.move_action, o.recording.utterance, world=o.world_before,
            ))
        return self._programs[-1] if self._programs else None

    # ------------------------------------------------------------ synthesis

    def _resynthesize(self, start: int) -> None:
        del self._outcomes[start:]
        del self._programs[start:]
        for index in range(start, len(self._recordings)):
            if self._outcomes and not self._outcomes[-1].ok:
                return
            self._outcomes.append(self._synthesize(index))

    def _waypoints(self, index: int, recording: Recording, world: World) -> Waypoints:
        sketch = recording.sketch
        if isinstance(sketch, PolylineSketch):
            from tabula.sketch.geometry import polyline_regions

            regions = polyline_regions(sketch.points, world, field=f"recordings[{index}].sketch", bounds=self.bounds)
            return waypoints_from_regions(regions)
        return waypoints_from_regions(sketch.regions)

    def _synthesize(self, index: int) -> Outcome:
        recording = self._recordings[index]
        world = self.world
        hints = self.hint_source(recording.utterance, self.domain, world)
        waypoints = self._waypoints(index, recording, world)
        program = self.program
        rejoin = tuple(s.location for s in program.states if s.id != "start") if program else ()
        if not (waypoints.points or hints.commands or hints.detached):
            raise SketchError(
                f"recordings[{index}].sketch", list(waypoints.drawn) or [waypoints.start],
                "nothing to do: the sketch has no waypoint after its start point and the utterance no command",
            )
        problem = build_problem(self.domain, world, waypoints, hints, self.penalties, rejoin=rejoin)
        result = self.backend.solve(problem, time_limit=self.time_limit)
        after = world.with_objects(result.created) if result.ok else world
        return Outcome(index, recording, hints, waypoints, problem, result, world, after)
