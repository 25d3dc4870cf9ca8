"""The picture of a case on its map: occupancy grid, regions, sketches, the program's steps, a read-out.

:func:`case_scene` builds the scene; the map's labels are placed by :mod:`tabula.picture.annotations`
(inside the frame, off the sketch lines) and the panel under the map by :mod:`tabula.picture.panel`.
Synthesis results come in as a :class:`~tabula.picture.results.CaseResults`; without one the picture
shows the map, regions and sketches only.
"""

from __future__ import annotations

import math
from pathlib import Path

import shapely

from tabula.model.case import Case, PolylineSketch
from tabula.model.world import World
from tabula.picture.annotations import region_labels, scale_bar, step_marks
from tabula.picture.labels import Box, LabelPlacer
from tabula.picture.layout import (
    AVOID_COLOUR, INK, MARGIN, MUTED, RECORDING_COLOURS, REGION_COLOURS, WHITE, Frame, arrows_along, darker, hatch,
    label_point, make_frame,
)
from tabula.picture.panel import panel
from tabula.picture.results import CaseResults
from tabula.picture.scene import Circle, Item, Poly, Raster, Rect, Scene, Text
from tabula.picture.steps import steps
from tabula.sketch.geometry import polyline_regions, region_polygons
from tabula.sketch.maps import MAP_COLOURS, OccupancyMap

__all__ = ["case_scene"]

LINE_CLEARANCE = 6.0  # pixels kept between a label and a sketch line's centre, beyond its halo


def case_scene(case: Case, occupancy: OccupancyMap | None = None, results: CaseResults | None = None) -> Scene:
    """The picture of ``case`` on its map; with ``results`` the program's steps and read-out too."""
    world = results.world if results is not None else case.world
    program = results.program if results is not None else None
    polygons = region_polygons(case.world, bounds=occupancy)
    frame, width = make_frame(case, polygons, occupancy, top=MARGIN + 60)
    scene = Scene(width=width, height=0, title=f"Tabula: {case.name}")
    scene.add(*_title(case, occupancy), *_map(frame, occupancy), *_regions(case, polygons, frame))
    anchors = _anchors(case, polygons, frame)
    sequences = _sequences(case, occupancy, results)
    drawn, lines = _sketches(case, sequences, anchors, frame, world)
    scene.add(*drawn)
    zones = shapely.union_all([frame.geometry(polygons[r.name]).buffer(4) for r in case.world.regions
                               if r.avoid and r.name in polygons])
    placer = LabelPlacer(Box(frame.left, frame.top, frame.left + frame.width, frame.top + frame.height).inset(4),
                         lines, zones)
    bar = scale_bar(frame, placer)
    canvas_polygons = {name: frame.geometry(p) for name, p in polygons.items()}
    names, boxes = region_labels(case, world, canvas_polygons, anchors, placer)
    scene.add(*names, *step_marks(steps(program), world, canvas_polygons, boxes, placer), *bar)
    bottom = panel(scene, case, world, results, sequences, top=frame.top + frame.height + 20)
    scene.height = int(math.ceil(bottom + MARGIN))
    return scene


def _title(case: Case, occupancy: OccupancyMap | None) -> list[Item]:
    subtitle = f"domain {case.domain.name}"
    if occupancy is not None:
        subtitle += f" · map {Path(occupancy.image).name} ({occupancy.resolution:g} m per pixel)"
    return [Text(MARGIN, MARGIN + 24, case.name, size=3, bold=True, fill=INK, cls="title"),
            Text(MARGIN, MARGIN + 48, subtitle, size=2, fill=MUTED, cls="subtitle")]


def _map(frame: Frame, occupancy: OccupancyMap | None) -> list[Item]:
    """The occupancy grid cropped to the frame (or a plain sheet without a map), and its border."""
    border = Rect(frame.left, frame.top, frame.width, frame.height, fill=None, stroke=(150, 150, 150),
                  stroke_width=1, cls="map-border")
    if occupancy is None:
        return [Rect(frame.left, frame.top, frame.width, frame.height, fill=(246, 246, 242), cls="map"), border]
    c0, r_top = occupancy.world_to_pixel(frame.x0 + 1e-9, frame.y1 - 1e-9)
    c1, r_bottom = occupancy.world_to_pixel(frame.x1 - 1e-9, frame.y0 + 1e-9)
    grid = occupancy.grid()[r_top : r_bottom + 1, c0 : c1 + 1]
    return [Raster(frame.left, frame.top, frame.width, frame.height, grid, MAP_COLOURS, cls="map"), border]


def _regions(case: Case, polygons: dict, frame: Frame) -> list[Item]:
    """Each region's polygon in its colour; avoid regions red, dashed and hatched."""
    items: list[Item] = []
    for i, region in enumerate(case.world.regions):
        if region.name not in polygons:
            continue
        polygon = polygons[region.name]
        colour = AVOID_COLOUR if region.avoid else REGION_COLOURS[i % len(REGION_COLOURS)]
        pts = tuple(frame(x, y) for x, y in list(polygon.exterior.coords)[:-1])
        attrs = (("data-region", region.name),) + ((("data-avoid", "true"),) if region.avoid else ())
        items.append(Poly(pts, fill=colour, fill_opacity=0.22 if region.avoid else 0.3, stroke=darker(colour, 0.75),
                          stroke_width=2.5 if region.avoid else 2, dash=(7, 5) if region.avoid else None,
                          cls="region avoid" if region.avoid else "region", attrs=attrs))
        if region.avoid:
            items.extend(hatch(polygon, frame, colour))
    return items


def _anchors(case: Case, polygons: dict, frame: Frame) -> dict[str, tuple[float, float]]:
    """Where each region's label would like to be: deep inside it, away from avoid regions."""
    anchors = {}
    avoid = [polygons[r.name].buffer(28 / frame.s) for r in case.world.regions if r.avoid and r.name in polygons]
    for region in case.world.regions:
        if region.name not in polygons:
            continue
        polygon = polygons[region.name]
        if region.avoid:
            bx0, _, bx1, by1 = polygon.bounds
            anchors[region.name] = frame((bx0 + bx1) / 2, by1)
            continue
        free = polygon.difference(shapely.union_all(avoid)) if avoid else polygon
        anchors[region.name] = frame(*label_point(free if not free.is_empty else polygon))
    return anchors


def _sequences(case: Case, occupancy: OccupancyMap | None, results: CaseResults | None) -> list[tuple[str, ...]]:
    """Each recording's sketch as regions (start first): from synthesis when given, else from the sketch."""
    out = []
    for i, rec in enumerate(case.recordings):
        done = results.recording(i) if results is not None else None
        if done is not None:
            out.append(done.regions)
        elif isinstance(rec.sketch, PolylineSketch):
            out.append(tuple(polyline_regions(rec.sketch.points, case.world, field=f"recordings[{i}].sketch",
                                              bounds=occupancy)))
        else:
            out.append(tuple(rec.sketch.regions))
    return out


def _region_sketch_points(regions, anchors: dict, world: World) -> list[tuple[float, float]]:
    """Canvas points of a region-name sketch: near the regions' label points, a small loop for a repeat."""
    points: list[tuple[float, float]] = []
    for name in regions:
        region = world.region_of(name) if name in world else name
        if region not in anchors:
            continue
        p = anchors[region]
        p = (p[0] - 34, p[1] + 8)
        if points and math.dist(points[-1], p) < 1:
            cx, cy = p[0] - 22, p[1]
            points.extend((cx + 22 * math.cos(a), cy + 22 * math.sin(a))
                          for a in (2 * math.pi * k / 16 for k in range(1, 17)))
        else:
            points.append(p)
    return points


def _sketch(i: int, pts: list, kind: str, sequence: tuple[str, ...]) -> list[Item]:
    """One recording's sketch: a haloed line with arrowheads, or a dot, starting at a dot."""
    colour = RECORDING_COLOURS[i % len(RECORDING_COLOURS)]
    attrs = (("data-recording", str(i)), ("data-kind", kind), ("data-regions", " → ".join(sequence)))
    items: list[Item] = []
    if len(pts) > 1:
        items.append(Poly(tuple(pts), closed=False, stroke=WHITE, stroke_width=8, stroke_opacity=0.8,
                          cls="sketch-halo"))
        items.append(Poly(tuple(pts), closed=False, stroke=colour, stroke_width=3.5,
                          dash=(10, 6) if kind == "regions" else None, cls="sketch", attrs=attrs))
        items.extend(Poly(head, fill=colour, stroke=WHITE, stroke_width=1, cls="arrow")
                     for head in arrows_along(pts, 120, 13))
    else:
        items.append(Poly(tuple(pts), closed=False, stroke=colour, stroke_width=3.5, cls="sketch", attrs=attrs))
    items.append(Circle(pts[0][0], pts[0][1], 7, fill=colour, stroke=WHITE, stroke_width=2.5, cls="sketch-start",
                        attrs=(("data-recording", str(i)),)))
    return items


def _sketches(case: Case, sequences, anchors: dict, frame: Frame, world: World) -> tuple[list[Item], object]:
    """Every recording's sketch, and the area the drawn lines cover (labels keep out of it)."""
    items: list[Item] = []
    covered = []
    for i, rec in enumerate(case.recordings):
        if isinstance(rec.sketch, PolylineSketch):
            pts, kind = [frame(x, y) for x, y in rec.sketch.points], "polyline"
        else:
            pts, kind = _region_sketch_points(rec.sketch.regions, anchors, world), "regions"
        if not pts:
            continue
        items.extend(_sketch(i, pts, kind, sequences[i]))
        line = shapely.LineString(pts) if len(pts) > 1 else shapely.Point(pts[0])
        covered.append(line.buffer(4 + LINE_CLEARANCE))
        covered.append(shapely.Point(pts[0]).buffer(9.5 + 2))
    covered.extend(shapely.Polygon(item.points) for item in items if isinstance(item, Poly) and item.cls == "arrow")
    return items, shapely.union_all(covered) if covered else None
