"""The scene a picture is built as: rectangles, polygons, polylines, circles, text and one raster image.

Coordinates are canvas pixels, y downward. A scene is written as SVG (:mod:`tabula.picture.svg`) or
rasterised to PNG (:mod:`tabula.picture.raster`); both read the same items in the same order, so the
two formats show the same thing. ``cls`` and ``attrs`` become SVG ``class`` and ``data-*`` attributes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

__all__ = ["Colour", "Rect", "Poly", "Circle", "Text", "Raster", "Item", "Scene"]

Colour = tuple[int, int, int]


@dataclass(frozen=True)
class Rect:
    """An axis-aligned rectangle, optionally with rounded corners (``rx``)."""

    x: float
    y: float
    w: float
    h: float
    fill: Colour | None = (255, 255, 255)
    opacity: float = 1.0
    stroke: Colour | None = None
    stroke_width: float = 0.0
    rx: float = 0.0
    cls: str = ""
    attrs: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class Poly:
    """A polygon (``closed``) or a polyline; ``fill`` only for polygons."""

    points: tuple[tuple[float, float], ...]
    closed: bool = True
    fill: Colour | None = None
    fill_opacity: float = 1.0
    stroke: Colour | None = (0, 0, 0)
    stroke_width: float = 1.0
    stroke_opacity: float = 1.0
    dash: tuple[float, float] | None = None
    cls: str = ""
    attrs: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class Circle:
    """A disc of radius ``r`` around ``(cx, cy)``."""

    cx: float
    cy: float
    r: float
    fill: Colour | None = (0, 0, 0)
    stroke: Colour | None = None
    stroke_width: float = 0.0
    cls: str = ""
    attrs: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class Text:
    """One line of text with its baseline at ``y``; the font is ``10 * size`` pixels (see :mod:`.text`)."""

    x: float
    y: float
    text: str
    size: float = 2
    fill: Colour = (20, 20, 20)
    anchor: str = "start"  # start | middle | end
    bold: bool = False
    halo: Colour | None = None
    cls: str = ""
    attrs: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class Raster:
    """An indexed image (rows of palette indices, top first) stretched over a rectangle, pixels kept sharp."""

    x: float
    y: float
    w: float
    h: float
    pixels: Any  # numpy uint8 array (rows, cols)
    palette: tuple[Colour, ...]
    cls: str = ""

    def png(self) -> bytes:
        """The image at its own resolution as a palette PNG (embedded in SVG)."""
        from tabula.sketch.maps import encode_png

        rows = [row.tobytes() for row in self.pixels]
        return encode_png(self.pixels.shape[1], self.pixels.shape[0], rows,
                          palette=b"".join(bytes(c) for c in self.palette))


Item = Rect | Poly | Circle | Text | Raster


@dataclass
class Scene:
    """A canvas and the items drawn on it, in order (later items on top)."""

    width: int
    height: int
    title: str = ""
    background: Colour = (255, 255, 255)
    items: list[Item] = field(default_factory=list)

    def add(self, *items: Item) -> None:
        self.items.extend(items)
