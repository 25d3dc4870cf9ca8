"""Placing labels on a map: inside the map's frame, off the sketch lines, off each other.

A label is a box of known size that would like its centre at a preferred point. The placer tries
positions on a grid around that point, nearest first, and takes the first one that lies inside the
frame and clear of the drawn lines and the labels already placed — preferring, in turn, a box wholly
inside the label's own region, (for steps) a box on open floor that crosses no region's outline, a box
centred in its region, and then any clear box. Only when none is clear
does it fall back to the preferred point, moved inside the frame. The choice is deterministic.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

__all__ = ["Box", "LabelPlacer"]

GRID = (6.0, 4.0)  # candidate spacing, x and y (pixels)
REACH = 180.0  # farthest a label moves from its preferred point (pixels)


@dataclass(frozen=True)
class Box:
    """An axis-aligned box on the canvas (pixels, y downward)."""

    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def cx(self) -> float:
        return (self.x0 + self.x1) / 2

    @property
    def cy(self) -> float:
        return (self.y0 + self.y1) / 2

    @property
    def w(self) -> float:
        return self.x1 - self.x0

    @property
    def h(self) -> float:
        return self.y1 - self.y0

    def inset(self, d: float) -> "Box":
        return Box(self.x0 + d, self.y0 + d, self.x1 - d, self.y1 - d)

    def overlaps(self, other: "Box") -> bool:
        return self.x0 < other.x1 and other.x0 < self.x1 and self.y0 < other.y1 and other.y0 < self.y1

    def geometry(self):
        return shapely.box(self.x0, self.y0, self.x1, self.y1)


def _grid() -> np.ndarray:
    """Candidate offsets (dx, dy) on the grid, within REACH of the preferred point."""
    nx, ny = int(REACH // GRID[0]), int(REACH // GRID[1])
    dx, dy = np.meshgrid(np.arange(-nx, nx + 1) * GRID[0], np.arange(-ny, ny + 1) * GRID[1])
    grid = np.column_stack([dx.ravel(), dy.ravel()])
    return grid[np.hypot(grid[:, 0], grid[:, 1]) <= REACH]


def _ordered(grid: np.ndarray, up_cost: float) -> np.ndarray:
    """The offsets nearest first, a move up counting ``up_cost`` times its length (ties: |dy|, dy, dx)."""
    dx, dy = grid[:, 0], grid[:, 1]
    cost = np.round(np.hypot(dx, np.where(dy < 0, dy * up_cost, dy)), 6)
    return grid[np.lexsort((dx, dy, np.abs(dy), cost))]


class LabelPlacer:
    """Finds boxes for labels inside ``area``, clear of ``lines`` (a shapely geometry) and of each other.

    ``zones`` (optional geometry) are areas ordinary labels keep out of, such as avoid regions.
    """

    def __init__(self, area: Box, lines=None, zones=None) -> None:
        self.area = area
        self.lines = lines if lines is not None and not lines.is_empty else None
        self.zones = zones if zones is not None and not zones.is_empty else None
        for geom in (self.lines, self.zones):
            if geom is not None:
                shapely.prepare(geom)
        self.grid = _grid()
        self.placed: list[Box] = []

    def block(self, box: Box) -> None:
        """Keep later labels out of ``box``."""
        self.placed.append(box)

    def _clear(self, x0: np.ndarray, y0: np.ndarray, w: float, h: float, use_zones: bool) -> np.ndarray:
        """Which candidate boxes lie inside the area, clear of the labels placed, the lines and the zones."""
        a = self.area
        ok = (x0 >= a.x0) & (y0 >= a.y0) & (x0 + w <= a.x1) & (y0 + h <= a.y1)
        for p in self.placed:
            ok &= ~((x0 < p.x1) & (p.x0 < x0 + w) & (y0 < p.y1) & (p.y0 < y0 + h))
        boxes = shapely.box(x0, y0, x0 + w, y0 + h)
        for geom in (self.lines, self.zones if use_zones else None):
            if geom is not None:
                idx = np.flatnonzero(ok)
                ok[idx] = ~shapely.intersects(geom, boxes[idx])
        return ok

    def _passes(self, ok: np.ndarray, boxes: np.ndarray, centres: tuple, within, floor) -> list[np.ndarray]:
        """The candidates of each pass, best first: inside ``within``, off ``floor``, centred in ``within``, clear."""
        if within is None:
            return [ok]
        shapely.prepare(within)
        idx = np.flatnonzero(ok)
        inside, off, centred = np.zeros_like(ok), np.zeros_like(ok), np.zeros_like(ok)
        inside[idx] = shapely.contains(within, boxes[idx])
        centred[idx] = shapely.contains_xy(within, centres[0][idx], centres[1][idx])
        if floor is None:
            return [inside, centred, ok]
        shapely.prepare(floor)
        off[idx] = ~shapely.intersects(floor, boxes[idx])
        return [inside, off, centred, ok]

    def place(self, w: float, h: float, prefer: tuple[float, float], within=None, use_zones: bool = True,
              up_cost: float = 1.0, floor=None) -> Box:
        """A clear ``w`` x ``h`` box near ``prefer`` (its centre), inside ``within`` (a polygon) if possible.

        With ``floor`` (the regions, as one geometry), a box that cannot lie inside ``within`` goes where
        it crosses no region's outline, before one merely centred in ``within``. ``up_cost`` > 1 makes
        moving up dearer than moving down (steps stay under their region's name).
        """
        offsets = _ordered(self.grid, up_cost)
        x0 = prefer[0] - w / 2 + offsets[:, 0]
        y0 = prefer[1] - h / 2 + offsets[:, 1]
        ok = self._clear(x0, y0, w, h, use_zones)
        boxes = shapely.box(x0, y0, x0 + w, y0 + h)
        for candidates in self._passes(ok, boxes, (x0 + w / 2, y0 + h / 2), within, floor):
            hits = np.flatnonzero(candidates)
            if len(hits):
                i = int(hits[0])
                return self._take(Box(float(x0[i]), float(y0[i]), float(x0[i]) + w, float(y0[i]) + h))
        return self._take(self._clamped(w, h, prefer))

    def _clamped(self, w: float, h: float, prefer: tuple[float, float]) -> Box:
        a = self.area
        x = min(max(prefer[0] - w / 2, a.x0), max(a.x1 - w, a.x0))
        y = min(max(prefer[1] - h / 2, a.y0), max(a.y1 - h, a.y0))
        return Box(x, y, x + w, y + h)

    def _take(self, box: Box) -> Box:
        self.placed.append(box)
        return box
