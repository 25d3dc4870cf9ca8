"""Region sequences of sketches: drop the start point, detect a revisit, extend the loop.

With the first point dropped, the first waypoint *j* whose region already stands at an
earlier position *i* closes a loop; the iteration is waypoints *i..j-1* and the sketch becomes
waypoints *..i-1* followed by the iteration twice. Waypoints drawn after the first revisit (a
"tail") cannot be reached by a lasso without an event, so they are not synthesized: they are
kept in :attr:`Waypoints.tail` and reported, and a user records them as a branch instead.
"""

from __future__ import annotations

from pydantic import Field

from tabula.model.case import RegionSketch
from tabula.model.domain import Frozen

__all__ = ["Loop", "Waypoints", "waypoints_from_regions", "waypoints_from_sketch"]


class Loop(Frozen):
    """A revisit in the drawn sketch: ``drawn[start:end]`` is one iteration, ``drawn[end]`` the revisit."""

    start: int = Field(ge=0)
    end: int = Field(ge=1)


class Waypoints(Frozen):
    """The waypoints of one recording, ready for synthesis.

    ``start`` is where the finger started (the robot's start location, and for a second or
    later recording the existing location it attaches to); ``drawn`` the waypoints as sketched
    (start dropped); ``points`` after loop extension, what a trace must visit in order.
    """

    start: str
    drawn: tuple[str, ...]
    points: tuple[str, ...]
    loop: Loop | None = None
    tail: tuple[str, ...] = ()


def waypoints_from_regions(regions: tuple[str, ...] | list[str]) -> Waypoints:
    """Waypoints of a region sequence whose first element is the start point.

    >>> w = waypoints_from_regions(["home base", "garage", "kitchen", "garage"])
    >>> w.points, w.loop
    (('garage', 'kitchen', 'garage', 'kitchen'), Loop(start=0, end=2))
    """
    regions = tuple(regions)
    if not regions:
        raise ValueError("a sketch needs at least a start point")
    start, drawn = regions[0], regions[1:]
    for j, region in enumerate(drawn):
        if region in drawn[:j]:
            i = drawn.index(region)
            iteration = drawn[i:j]
            return Waypoints(
                start=start, drawn=drawn, points=drawn[:i] + iteration + iteration,
                loop=Loop(start=i, end=j), tail=drawn[j + 1 :],
            )
    return Waypoints(start=start, drawn=drawn, points=drawn)


def waypoints_from_sketch(sketch: RegionSketch) -> Waypoints:
    """Waypoints of a region sketch (polyline sketches go through :mod:`tabula.sketch.geometry` first)."""
    return waypoints_from_regions(sketch.regions)
