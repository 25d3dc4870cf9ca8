"""Geometry of a case picture: colours, the map's frame on the canvas, arrowheads, hatching, label points."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

from tabula.errors import InputError
from tabula.model.case import Case, PolylineSketch
from tabula.picture.scene import Colour, Poly
from tabula.sketch.maps import OccupancyMap

__all__ = [
    "REGION_COLOURS", "RECORDING_COLOURS", "AVOID_COLOUR", "INK", "MUTED", "WHITE", "MARGIN", "ROW",
    "Frame", "make_frame", "darker", "arrows_along", "hatch", "label_point",
]

REGION_COLOURS: tuple[Colour, ...] = (
    (102, 153, 214), (236, 160, 72), (110, 186, 110), (186, 126, 200), (222, 196, 64),
    (84, 186, 180), (214, 120, 140), (150, 150, 96), (120, 130, 220), (200, 140, 90),
)
RECORDING_COLOURS: tuple[Colour, ...] = (
    (24, 86, 190), (212, 84, 10), (22, 128, 56), (132, 40, 160), (176, 24, 82), (0, 120, 140),
)
AVOID_COLOUR: Colour = (208, 30, 30)
INK: Colour = (25, 25, 32)
MUTED: Colour = (88, 88, 100)
WHITE: Colour = (255, 255, 255)

MARGIN = 24
MAX_MAP_WIDTH = 1300
MAX_MAP_HEIGHT = 720
MIN_WIDTH = 960
ROW = 22  # panel row height


@dataclass(frozen=True)
class Frame:
    """Map metres -> canvas pixels (y flipped): the map's extent ``x0..x1``, ``y0..y1`` drawn at ``left, top``."""

    x0: float
    y0: float
    x1: float
    y1: float
    s: float  # pixels per metre
    left: float
    top: float

    @property
    def width(self) -> float:
        return (self.x1 - self.x0) * self.s

    @property
    def height(self) -> float:
        return (self.y1 - self.y0) * self.s

    def __call__(self, x: float, y: float) -> tuple[float, float]:
        return (self.left + (x - self.x0) * self.s, self.top + (self.y1 - y) * self.s)

    def geometry(self, geom):
        """A shapely geometry in map metres, moved to canvas pixels."""
        import numpy as np
        import shapely

        return shapely.transform(geom, lambda c: np.column_stack(
            [self.left + (c[:, 0] - self.x0) * self.s, self.top + (self.y1 - c[:, 1]) * self.s]))


def darker(c: Colour, f: float = 0.6) -> Colour:
    return (int(c[0] * f), int(c[1] * f), int(c[2] * f))


def _drawn_points(case: Case, polygons: dict, occupancy: OccupancyMap | None) -> tuple[list[float], list[float]]:
    """X and y coordinates of everything the picture must show: polygons, polylines, the known map."""
    xs: list[float] = []
    ys: list[float] = []
    for p in polygons.values():
        b = p.bounds
        xs += [b[0], b[2]]
        ys += [b[1], b[3]]
    for rec in case.recordings:
        if isinstance(rec.sketch, PolylineSketch):
            xs += [x for x, _ in rec.sketch.points]
            ys += [y for _, y in rec.sketch.points]
    if occupancy is not None:
        known = occupancy.known_bounds()
        if known:
            xs += [known[0], known[2]]
            ys += [known[1], known[3]]
        if not xs:
            b = occupancy.bounds
            xs, ys = [b[0], b[2]], [b[1], b[3]]
    return xs, ys


def _extent(case: Case, polygons: dict, occupancy: OccupancyMap | None) -> tuple[float, float, float, float]:
    """The part of the map to draw (metres), padded, and snapped to whole map pixels."""
    xs, ys = _drawn_points(case, polygons, occupancy)
    if not xs:
        raise InputError("world.regions", None,
                         "nothing to draw: no region has a polygon, no sketch is a polyline and the case has no map")
    pad = 0.6
    x0, y0, x1, y1 = min(xs) - pad, min(ys) - pad, max(xs) + pad, max(ys) + pad
    if occupancy is not None:
        b = occupancy.bounds
        x0, y0, x1, y1 = max(x0, b[0]), max(y0, b[1]), min(x1, b[2]), min(y1, b[3])
        res, (ox, oy, _) = occupancy.resolution, occupancy.origin
        c0, c1 = math.floor((x0 - ox) / res + 1e-9), math.ceil((x1 - ox) / res - 1e-9)
        r0, r1 = math.floor((y0 - oy) / res + 1e-9), math.ceil((y1 - oy) / res - 1e-9)
        x0, x1, y0, y1 = ox + c0 * res, ox + c1 * res, oy + r0 * res, oy + r1 * res
    return x0, y0, x1, y1


def make_frame(case: Case, polygons: dict, occupancy: OccupancyMap | None, top: float) -> tuple[Frame, int]:
    """The map's frame (centred, at most MAX_MAP_WIDTH x MAX_MAP_HEIGHT) and the canvas width."""
    x0, y0, x1, y1 = _extent(case, polygons, occupancy)
    scale = min(MAX_MAP_WIDTH / (x1 - x0), MAX_MAP_HEIGHT / (y1 - y0), 120.0)
    map_w = (x1 - x0) * scale
    width = int(math.ceil(max(map_w + 2 * MARGIN, MIN_WIDTH)))
    return Frame(x0, y0, x1, y1, scale, round((width - map_w) / 2), top), width


def _arrow(tip: tuple[float, float], direction: tuple[float, float], size: float) -> tuple[tuple[float, float], ...]:
    dx, dy = direction
    n = math.hypot(dx, dy) or 1.0
    ux, uy = dx / n, dy / n
    bx, by = tip[0] - ux * size, tip[1] - uy * size
    px, py = -uy * size * 0.55, ux * size * 0.55
    return ((tip[0], tip[1]), (bx + px, by + py), (bx - px, by - py))


def arrows_along(points: Sequence[tuple[float, float]], every: float, size: float) -> list[tuple[tuple[float, float], ...]]:
    """Arrowheads every ``every`` pixels along a polyline and one at its end."""
    heads = []
    travelled, next_at = 0.0, every * 0.6
    for a, b in zip(points, points[1:]):
        seg = math.hypot(b[0] - a[0], b[1] - a[1])
        if seg < 1e-9:
            continue
        while travelled + seg >= next_at:
            t = (next_at - travelled) / seg
            tip = (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t)
            heads.append(_arrow(tip, (b[0] - a[0], b[1] - a[1]), size))
            next_at += every
        travelled += seg
    for a, b in zip(reversed(points[:-1]), reversed(points[1:])):
        if math.hypot(b[0] - a[0], b[1] - a[1]) > 1e-9:
            if not heads or math.dist(heads[-1][0], b) > size * 2:
                heads.append(_arrow(b, (b[0] - a[0], b[1] - a[1]), size))
            break
    return heads


def hatch(polygon, frame: Frame, colour: Colour) -> list[Poly]:
    """Diagonal stripes clipped to an avoid region (``polygon`` in metres)."""
    from shapely.geometry import LineString

    xmin, ymin, xmax, ymax = polygon.bounds
    step = 12 / frame.s
    span = (xmax - xmin) + (ymax - ymin)
    stripes = []
    k = 0.0
    while k <= span:
        line = LineString([(xmin + k, ymin), (xmin + k - (ymax - ymin), ymax)]).intersection(polygon)
        for piece in getattr(line, "geoms", [line]):
            if piece.geom_type == "LineString" and piece.length > 0:
                stripes.append(Poly(tuple(frame(x, y) for x, y in piece.coords), closed=False, stroke=colour,
                                    stroke_width=1.5, stroke_opacity=0.6, cls="hatch"))
        k += step
    return stripes


def label_point(polygon) -> tuple[float, float]:
    """A point well inside a region (its pole of inaccessibility), where its label would like to go."""
    from shapely.ops import polylabel

    if polygon.geom_type == "MultiPolygon":
        polygon = max(polygon.geoms, key=lambda g: g.area)
    p = polylabel(polygon, tolerance=0.05)
    c = polygon.centroid
    if polygon.contains(c) and polygon.exterior.distance(c) >= 0.75 * polygon.exterior.distance(p):
        return (c.x, c.y)  # the centroid reads better when it is about as deep inside
    return (p.x, p.y)
