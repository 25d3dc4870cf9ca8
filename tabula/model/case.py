"""Recordings, sketches, penalties and the case that bundles them with a world and a domain."""

from __future__ import annotations

from typing import Annotated, Literal, Union

from pydantic import Field, model_validator

from tabula.model.domain import Domain, Frozen
from tabula.model.world import Point, World

__all__ = ["SketchPoint", "RegionSketch", "PolylineSketch", "Sketch", "Recording", "Penalties", "MapRef", "Case"]


class SketchPoint(Frozen):
    """One region a sketch passes through. Equal ``waypoint_id`` marks the same waypoint (a revisit)."""

    region: str = Field(min_length=1)
    waypoint_id: int | None = None


class RegionSketch(Frozen):
    """A sketch given as the sequence of regions it enters; the first is where the finger started."""

    kind: Literal["regions"] = "regions"
    points: tuple[SketchPoint, ...] = Field(min_length=1)

    @property
    def regions(self) -> tuple[str, ...]:
        return tuple(p.region for p in self.points)


class PolylineSketch(Frozen):
    """A sketch given as a polyline of map points (metres); turned into regions by :mod:`tabula.sketch`."""

    kind: Literal["polyline"] = "polyline"
    points: tuple[Point, ...] = Field(min_length=1)


Sketch = Annotated[Union[RegionSketch, PolylineSketch], Field(discriminator="kind")]


class Recording(Frozen):
    """One utterance plus one sketch."""

    utterance: str = ""
    sketch: Sketch


PENALTY_MIN = 0
"""The smallest penalty weight (docs/formats.md, "penalties")."""

PENALTY_MAX = 1000
"""The largest penalty weight: every cost, bound and solver objective the backends compute stays far
inside the integer ranges of CP-SAT and Z3 below it, and all backends agree across the range."""


class Penalties(Frozen):
    """Penalty weights of the trace cost (docs/semantics.md, "Cost"); all default to 1."""

    creation: int = Field(default=1, ge=PENALTY_MIN, le=PENALTY_MAX)
    duplicate_creation: int = Field(default=1, ge=PENALTY_MIN, le=PENALTY_MAX)
    new_action: int = Field(default=1, ge=PENALTY_MIN, le=PENALTY_MAX)
    empty_waypoint: int = Field(default=1, ge=PENALTY_MIN, le=PENALTY_MAX)


class MapRef(Frozen):
    """A ROS map_server occupancy grid used as background: image path (written relative to the case file,
    made absolute when the case is loaded from a file) and geometry."""

    image: str
    resolution: float = Field(gt=0)
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)


class Case(Frozen):
    """Everything one synthesis session needs: a domain, a world and the recordings, in order."""

    name: str = "case"
    domain: Domain
    world: World
    recordings: tuple[Recording, ...] = Field(min_length=1)
    penalties: Penalties = Penalties()
    map: MapRef | None = None

    @model_validator(mode="after")
    def _known_regions(self) -> "Case":
        for i, rec in enumerate(self.recordings):
            if isinstance(rec.sketch, RegionSketch):
                for j, point in enumerate(rec.sketch.points):
                    if point.region not in self.world and point.region not in self.domain.entities_by_name:
                        from tabula.errors import SketchError

                        raise SketchError(
                            f"recordings[{i}].sketch[{j}]",
                            point.region,
                            "unknown region: neither in the world nor in the entity catalog",
                        )
        return self
