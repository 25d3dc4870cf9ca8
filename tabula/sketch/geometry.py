"""Map geometry: region polygons, their validation, and polyline sketches -> the regions they enter.

The rules (also in ``docs/maps.md``):

* **Regions** are polygons in map metres. A polygon needs at least three distinct corners, must be
  valid (no self-crossing outline) and have an area of at least :data:`MIN_REGION_AREA`. Ordinary
  regions must not overlap (sharing an edge is fine; an intersection of more than
  :data:`OVERLAP_TOLERANCE` square metres is an overlap).
  Regions marked ``avoid`` are no-go areas drawn *on top of* the others (the spill in the beverages
  section): they may overlap any region, since a sketch never visits them. With a map, every
  polygon must lie inside the map's bounds.
* **Passes.** A polyline is cut into *passes*: maximal stretches of the line inside one ordinary
  region. A pass is a **visit** when the line runs at least :data:`MIN_VISIT_LENGTH` metres inside
  the region, or when it holds the first or the last point of the polyline (where the finger
  went down or lifted). Shorter passes are clips through a corner and are dropped. Touching a
  corner or running along an edge is not being inside (only the polygon's interior counts), so
  it is never a visit. Points in no region are ignored.
* **Sequence.** The regions of the visits, in order, with consecutive repeats merged (leaving a
  region into unlabelled space and coming back is one visit, as is dwelling in it). The first
  visit is the start point (``waypoints_from_regions`` drops it).
* **Self-loops.** A polyline whose visits are all in one region R is a self-loop ``R -> R`` when
  it is closed: at least :data:`MIN_LOOP_LENGTH` long and ending within
  :data:`LOOP_CLOSE_DISTANCE` of its first point, or crossing itself. (This is how the paper's
  spill recording "sketches a self-loop in the beverages aisle".) Otherwise it is just ``R``.
* **Avoid regions** must not be entered: a polyline point strictly inside one, or any stretch of
  the line inside one (touching its outline is allowed), is a :class:`~tabula.errors.SketchError`
  naming the point where the line goes in. They stay in the world, so verification can check
  "never at(spill)".
* **Leaving the map.** With map bounds, a point outside them is a SketchError naming its index.
  (Bounds are a rectangle, so a segment between two points on the map stays on the map.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.base import BaseGeometry

from tabula.errors import SketchError, WorldError
from tabula.model.world import Region, World

__all__ = [
    "MIN_VISIT_LENGTH",
    "MIN_LOOP_LENGTH",
    "LOOP_CLOSE_DISTANCE",
    "MIN_REGION_AREA",
    "OVERLAP_TOLERANCE",
    "Bounds",
    "Pass",
    "region_polygon",
    "region_polygons",
    "validate_world",
    "sketch_passes",
    "polyline_regions",
    "validate_case_geometry",
]

MIN_VISIT_LENGTH = 0.3
"""Metres of polyline inside a region below which a pass is a corner clip, not a visit."""

MIN_LOOP_LENGTH = 1.0
"""A one-region polyline shorter than this (metres) is never a self-loop."""

LOOP_CLOSE_DISTANCE = 0.5
"""A one-region polyline ending within this distance (metres) of its first point is closed (a self-loop)."""

MIN_REGION_AREA = 0.01
"""Square metres: a region polygon smaller than this is empty."""

OVERLAP_TOLERANCE = 1e-6
"""Square metres of intersection two ordinary regions may share (rounding), more is an overlap."""

_EPS = 1e-9

Bounds = tuple[float, float, float, float]
"""``(xmin, ymin, xmax, ymax)`` in metres."""


def _bounds_of(bounds) -> Bounds | None:
    """Accept None, a ``(xmin, ymin, xmax, ymax)`` tuple, or anything with a ``bounds`` attribute (a map)."""
    if bounds is None:
        return None
    if hasattr(bounds, "bounds") and not isinstance(bounds, tuple):
        return tuple(bounds.bounds)  # type: ignore[return-value]
    return tuple(bounds)  # type: ignore[return-value]


def _fmt(v: float) -> str:
    return f"{v:g}"


# ---------------------------------------------------------------- regions


def region_polygon(region: Region, field: str) -> Polygon:
    """The shapely polygon of a region that has one; bad outlines are WorldErrors naming the region."""
    assert region.polygon is not None
    corners = list(dict.fromkeys((float(x), float(y)) for x, y in region.polygon))
    if len(corners) < 3:
        raise WorldError(f"{field}.polygon", region.name,
                         f"a region polygon needs at least 3 distinct corners (has {len(corners)})")
    if not all(math.isfinite(c) for xy in corners for c in xy):
        raise WorldError(f"{field}.polygon", region.name, "polygon corners must be finite numbers")
    polygon = Polygon(region.polygon)
    if polygon.convex_hull.area < MIN_REGION_AREA:
        raise WorldError(f"{field}.polygon", region.name,
                         f"empty polygon (area {polygon.convex_hull.area:.3g} m², at least {MIN_REGION_AREA} needed)")
    if not polygon.is_valid:
        from shapely.validation import explain_validity

        raise WorldError(f"{field}.polygon", region.name, f"invalid polygon: {explain_validity(polygon)}")
    if polygon.area < MIN_REGION_AREA:
        raise WorldError(f"{field}.polygon", region.name,
                         f"empty polygon (area {polygon.area:.3g} m², at least {MIN_REGION_AREA} needed)")
    return polygon


def region_polygons(world: World, field: str = "world.regions", bounds=None) -> dict[str, Polygon]:
    """Validated polygons of the regions that have one, by name, in world order.

    Raises :class:`~tabula.errors.WorldError` for a bad polygon, two ordinary regions that
    overlap, or (given ``bounds``: a tuple or a map) a region that is not inside the map.
    """
    box = _bounds_of(bounds)
    polygons: dict[str, Polygon] = {}
    for i, region in enumerate(world.regions):
        if region.polygon is None:
            continue
        where = f"{field}[{i}]"
        polygon = region_polygon(region, where)
        if box is not None:
            xmin, ymin, xmax, ymax = polygon.bounds
            if xmin < box[0] - _EPS or ymin < box[1] - _EPS or xmax > box[2] + _EPS or ymax > box[3] + _EPS:
                raise WorldError(
                    f"{where}.polygon", region.name,
                    f"region outside the map (the map spans x {_fmt(box[0])}..{_fmt(box[2])}, "
                    f"y {_fmt(box[1])}..{_fmt(box[3])} m; the region x {_fmt(xmin)}..{_fmt(xmax)}, "
                    f"y {_fmt(ymin)}..{_fmt(ymax)} m)",
                )
        if not region.avoid:
            for j, other in enumerate(world.regions[:i]):
                if other.avoid or other.name not in polygons:
                    continue
                shared = polygon.intersection(polygons[other.name]).area
                if shared > OVERLAP_TOLERANCE:
                    raise WorldError(
                        f"{where}.polygon", region.name,
                        f"overlaps region {other.name!r} (world.regions[{j}]) by {shared:.3g} m²; "
                        "regions may share edges but not area (only 'avoid' regions may lie on top of others)",
                    )
        polygons[region.name] = polygon
    return polygons


def validate_world(world: World, bounds=None, field: str = "world.regions") -> None:
    """Check every region polygon (and, given map bounds, that it lies on the map)."""
    region_polygons(world, field, bounds)


# ---------------------------------------------------------------- sketches


@dataclass(frozen=True)
class Pass:
    """A maximal stretch of the polyline inside one region, by arc length (metres from the first point)."""

    region: str
    start: float
    end: float

    @property
    def length(self) -> float:
        return self.end - self.start


def _line_parts(geom: BaseGeometry) -> list[LineString]:
    if geom.is_empty:
        return []
    if isinstance(geom, LineString):
        return [geom]
    parts: list[LineString] = []
    for g in getattr(geom, "geoms", ()):
        parts.extend(_line_parts(g))
    return parts


def _interior_parts(segment: LineString, polygon: Polygon) -> list[LineString]:
    """The pieces of a segment inside a polygon, without stretches that only run along its outline."""
    parts = []
    for part in _line_parts(segment.intersection(polygon)):
        parts.extend(_line_parts(part.difference(polygon.boundary)) if part.intersects(polygon.boundary) else [part])
    return [p for p in parts if p.length > _EPS]


def sketch_passes(points: Sequence[tuple[float, float]], polygons: dict[str, Polygon]) -> list[Pass]:
    """Every pass of the polyline through the given (non-overlapping) polygons, in order along the line.

    The polyline's first and last points count as passes of zero length when they lie on a region
    (so a sketch that starts or ends exactly on an outline still has a start or an end).
    """
    pts = [(float(x), float(y)) for x, y in points]
    intervals: list[tuple[float, float, str]] = []
    s = 0.0
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        length = math.hypot(x1 - x0, y1 - y0)
        if length <= _EPS:
            continue
        segment = LineString([(x0, y0), (x1, y1)])
        for name, polygon in polygons.items():
            if not segment.intersects(polygon):
                continue
            for part in _interior_parts(segment, polygon):
                a, b = part.coords[0], part.coords[-1]
                t0 = math.hypot(a[0] - x0, a[1] - y0)
                t1 = math.hypot(b[0] - x0, b[1] - y0)
                if abs(t1 - t0) > _EPS:
                    intervals.append((s + min(t0, t1), s + max(t0, t1), name))
        s += length
    total = s
    intervals.sort()
    passes: list[Pass] = []
    for start, end, name in intervals:
        if passes and passes[-1].region == name and start - passes[-1].end <= 1e-7:
            passes[-1] = Pass(name, passes[-1].start, max(end, passes[-1].end))
        else:
            passes.append(Pass(name, start, end))
    for where, point in ((0.0, pts[0]), (total, pts[-1])):
        if any(p.start - 1e-7 <= where <= p.end + 1e-7 for p in passes):
            continue
        for name, polygon in polygons.items():
            if polygon.covers(Point(point)):
                passes.append(Pass(name, where, where))
                break
    passes.sort(key=lambda p: (p.start, p.end))
    return passes


def _polyline_length(pts: Sequence[tuple[float, float]]) -> float:
    return sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:]))


def _check_avoid(pts: list[tuple[float, float]], world: World, polygons: dict[str, Polygon], field: str) -> None:
    avoid = [(r.name, polygons[r.name]) for r in world.regions if r.avoid and r.name in polygons]
    if not avoid:
        return
    for k, point in enumerate(pts):
        for name, polygon in avoid:
            if polygon.contains(Point(point)):
                raise SketchError(f"{field}.polyline[{k}]", list(point),
                                  f"the sketch enters the avoid region {name!r}: point {k} lies inside it")
            if k + 1 < len(pts) and pts[k + 1] != point:
                inside = sum(p.length for p in _interior_parts(LineString([point, pts[k + 1]]), polygon))
                if inside > _EPS:
                    raise SketchError(
                        f"{field}.polyline[{k}]", list(point),
                        f"the sketch enters the avoid region {name!r} between points {k} and {k + 1} "
                        f"({inside:.2f} m inside it); draw around it",
                    )


def polyline_regions(points: Sequence[tuple[float, float]], world: World, *, field: str = "sketch",
                     bounds=None) -> tuple[str, ...]:
    """The regions a polyline sketch enters, start region first (see the module docstring for the rules).

    ``field`` names the sketch in errors (``recordings[0].sketch``); a point is reported as
    ``{field}.polyline[k]``. ``bounds`` (a ``(xmin, ymin, xmax, ymax)`` tuple or a map) makes a
    point off the map an error.

    >>> from tabula.model.world import Region, World
    >>> square = lambda x, y: ((x, y), (x + 2, y), (x + 2, y + 2), (x, y + 2))
    >>> w = World(regions=(Region(name="a", polygon=square(0, 0)), Region(name="b", polygon=square(3, 0))))
    >>> polyline_regions([(1, 1), (4, 1), (1, 1.5)], w)
    ('a', 'b', 'a')
    """
    pts = [(float(x), float(y)) for x, y in points]
    if not pts:
        raise SketchError(f"{field}.polyline", [], "empty sketch: a polyline needs at least one point")
    for k, (x, y) in enumerate(pts):
        if not (math.isfinite(x) and math.isfinite(y)):
            raise SketchError(f"{field}.polyline[{k}]", [x, y], "polyline points must be finite numbers")
    box = _bounds_of(bounds)
    polygons = region_polygons(world, bounds=box)
    if box is not None:
        for k, (x, y) in enumerate(pts):
            if not (box[0] <= x <= box[2] and box[1] <= y <= box[3]):
                raise SketchError(
                    f"{field}.polyline[{k}]", [x, y],
                    f"point {k} is off the map (the map spans x {_fmt(box[0])}..{_fmt(box[2])}, "
                    f"y {_fmt(box[1])}..{_fmt(box[3])} m)",
                )
    if not polygons:
        raise SketchError(f"{field}.polyline", None,
                          "a polyline sketch needs regions with polygons, and no region of the world has one")
    _check_avoid(pts, world, polygons, field)
    ordinary = {n: p for n, p in polygons.items() if not world.region(n).avoid}
    total = _polyline_length(pts)
    visits = [
        p for p in sketch_passes(pts, ordinary)
        if p.length >= MIN_VISIT_LENGTH - _EPS or p.start <= _EPS or p.end >= total - _EPS
    ]
    regions: list[str] = []
    for p in visits:
        if not regions or regions[-1] != p.region:
            regions.append(p.region)
    if not regions:
        raise SketchError(f"{field}.polyline", list(pts[0]),
                          f"the sketch enters no region (a visit needs {MIN_VISIT_LENGTH} m of line inside one)")
    if len(regions) == 1 and total >= MIN_LOOP_LENGTH:
        closed = math.hypot(pts[-1][0] - pts[0][0], pts[-1][1] - pts[0][1]) <= LOOP_CLOSE_DISTANCE
        if closed or not LineString(pts).is_simple:
            regions.append(regions[0])
    return tuple(regions)


def validate_case_geometry(case, base_dir: str | Path | None = None):
    """Check a case's region polygons and polyline sketches against each other and its map.

    Loads the case's map (its image relative to ``base_dir``) when it has one and returns it
    (None otherwise). Raises WorldError / SketchError naming the region or sketch point.
    """
    from tabula.model.case import PolylineSketch
    from tabula.sketch.maps import map_from_ref

    occupancy = map_from_ref(case.map, base_dir) if case.map is not None else None
    region_polygons(case.world, bounds=occupancy)
    for i, rec in enumerate(case.recordings):
        if isinstance(rec.sketch, PolylineSketch):
            polyline_regions(rec.sketch.points, case.world, field=f"recordings[{i}].sketch", bounds=occupancy)
    return occupancy
