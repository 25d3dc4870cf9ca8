"""Pictures of cases and programs, as SVG and PNG, drawn without any imaging library.

A picture is first built as a small *scene* (rectangles, polygons, polylines, circles, text and
one raster image, in canvas pixels); the scene is then written as SVG (the map embedded as a PNG
data URI) or rasterised to a PNG by the tiny renderer below (scanline polygon filling with 4x4
supersampling, strokes as shapely buffers, a built-in 5x7 bitmap font). Both outputs come from
the same scene, so they show the same thing, and both are deterministic (same input, same bytes).

:func:`case_scene` draws a case on its map: the occupancy grid, the region polygons with their
names and objects, each recording's sketch, and the synthesized program as numbered steps at the
visited regions, with a panel below the map that reads the program out step by step.
:func:`program_picture` draws the program automaton with graphviz (``dot``).

Regenerate the pictures in ``docs/pictures/`` from ``examples/*.json``::

    python -m tabula.sketch.picture --all
"""

from __future__ import annotations

import base64
import math
import shutil
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

from tabula.errors import InputError, TabulaError

__all__ = [
    "RenderError",
    "Scene",
    "Rect",
    "Poly",
    "Circle",
    "Text",
    "Raster",
    "text_width",
    "scene_to_svg",
    "scene_to_png",
    "case_scene",
    "render_case",
    "program_picture",
    "picture_files",
    "main",
]


class RenderError(TabulaError):
    """A picture cannot be drawn in this environment (graphviz missing or failing)."""


Colour = tuple[int, int, int]

# ---------------------------------------------------------------- font

# A 5x7 bitmap font (drawn for Tabula), 9 rows per glyph: 7 above the baseline, 2 for descenders.
# Each glyph is 9 rows of 5 bits (most significant bit = leftmost pixel), as 18 hex digits.
_FONT = {
    ' ': '000000000000000000', '!': '040404040400040000', '"': '0a0a0a000000000000', '#': '0a0a1f0a1f0a0a0000', '$': '040f140e051e040000',
    '%': '181902040813030000', '&': '0c12140815120d0000', "'": '040404000000000000', '(': '020408080804020000', ')': '080402020204080000',
    '*': '0004150e1504000000', '+': '0004041f0404000000', ',': '00000000000c040800', '-': '0000001f0000000000', '.': '00000000000c0c0000',
    '/': '010102040810100000', '0': '0e11131519110e0000', '1': '040c040404040e0000', '2': '0e11010204081f0000', '3': '1f02040201110e0000',
    '4': '02060a121f02020000', '5': '1f101e0101110e0000', '6': '0608101e11110e0000', '7': '1f0102040808080000', '8': '0e11110e11110e0000',
    '9': '0e11110f01020c0000', ':': '000c0c000c0c000000', ';': '000c0c000c04080000', '<': '020408100804020000', '=': '00001f001f00000000',
    '>': '080402010204080000', '?': '0e1101020400040000', '@': '0e11171517100e0000', 'A': '0e11111f1111110000', 'B': '1e11111e11111e0000',
    'C': '0e11101010110e0000', 'D': '1e11111111111e0000', 'E': '1f10101e10101f0000', 'F': '1f10101e1010100000', 'G': '0e11101711110f0000',
    'H': '1111111f1111110000', 'I': '0e04040404040e0000', 'J': '0702020202120c0000', 'K': '111214181412110000', 'L': '1010101010101f0000',
    'M': '111b15151111110000', 'N': '111119151311110000', 'O': '0e11111111110e0000', 'P': '1e11111e1010100000', 'Q': '0e11111115120d0000',
    'R': '1e11111e1412110000', 'S': '0e11100e01110e0000', 'T': '1f0404040404040000', 'U': '1111111111110e0000', 'V': '11111111110a040000',
    'W': '1111111515150a0000', 'X': '11110a040a11110000', 'Y': '11110a040404040000', 'Z': '1f01020408101f0000', '[': '0e08080808080e0000',
    '\\': '101008040201010000', ']': '0e02020202020e0000', '^': '040a11000000000000', '_': '000000000000001f00', '`': '080400000000000000',
    'a': '00000e010f110f0000', 'b': '1010161911111e0000', 'c': '00000e1010110e0000', 'd': '01010d1311110f0000', 'e': '00000e111f100e0000',
    'f': '0609081c0808080000', 'g': '00000f1111110f010e', 'h': '101016191111110000', 'i': '04000c0404040e0000', 'j': '02000602020202120c',
    'k': '101012141814120000', 'l': '0c04040404040e0000', 'm': '00001a151515150000', 'n': '000016191111110000', 'o': '00000e1111110e0000',
    'p': '00001e1111111e1010', 'q': '00000f1111110f0101', 'r': '000016191010100000', 's': '00000e100e011e0000', 't': '08081c080809060000',
    'u': '0000111111130d0000', 'v': '00001111110a040000', 'w': '0000111115150a0000', 'x': '0000110a040a110000', 'y': '0000111111110f010e',
    'z': '00001f0204081f0000', '{': '020404080404020000', '|': '040404040404040000', '}': '080404020404080000', '~': '000008150200000000',
    '·': '000000040000000000', '•': '00000e0e0e00000000', '…': '000000000015000000', '←': '0004081f0804000000', '→': '0004021f0204000000',
    '↻': '020f1210110e000000', '“': '050a0a000000000000', '”': '0a0a14000000000000',
}

GLYPH_ROWS = 9
ADVANCE = 6  # pixels per character at size 1 (5 of glyph, 1 of spacing)
ASCENT = 7  # rows above the baseline
LINE = 11  # line height at size 1


def _glyph(ch: str) -> list[int]:
    code = _FONT.get(ch)
    if code is None:
        code = _FONT.get({"‘": "'", "’": "'", "–": "-", "—": "-", "²": "2"}.get(ch, "?"), _FONT["?"])
    return [int(code[i : i + 2], 16) for i in range(0, 18, 2)]


def text_width(text: str, size: float) -> float:
    """Width in pixels of ``text`` at ``size`` (the bitmap font's; SVG text is a little narrower)."""
    return max(len(text) * ADVANCE - 1, 0) * size


def wrap(text: str, width: float, size: float) -> list[str]:
    """Split ``text`` into lines no wider than ``width`` pixels at ``size`` (long words are cut)."""
    limit = max(int((width + size) // (ADVANCE * size)), 8)
    lines: list[str] = []
    current = ""
    for word in text.split():
        while len(word) > limit:
            if current:
                lines.append(current)
                current = ""
            lines.append(word[:limit])
            word = word[limit:]
        if not current:
            current = word
        elif len(current) + 1 + len(word) <= limit:
            current += " " + word
        else:
            lines.append(current)
            current = word
    if current or not lines:
        lines.append(current)
    return lines


# ---------------------------------------------------------------- scene


@dataclass(frozen=True)
class Rect:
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
    """Text with its baseline at ``y``; ``size`` is the bitmap font's integer scale (cap height 7*size px)."""

    x: float
    y: float
    text: str
    size: int = 2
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
        from tabula.sketch.maps import encode_png

        rows = [bytes(r) for r in self.pixels.tolist()]
        return encode_png(self.pixels.shape[1], self.pixels.shape[0], rows, palette=b"".join(bytes(c) for c in self.palette))


Item = Rect | Poly | Circle | Text | Raster


@dataclass
class Scene:
    width: int
    height: int
    title: str = ""
    background: Colour = (255, 255, 255)
    items: list[Item] = field(default_factory=list)

    def add(self, *items: Item) -> None:
        self.items.extend(items)


# ---------------------------------------------------------------- SVG


def _n(v: float) -> str:
    text = f"{v:.2f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _hex(c: Colour) -> str:
    return "#%02x%02x%02x" % c


def _esc(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")


def _common(cls: str, attrs: tuple[tuple[str, str], ...]) -> str:
    out = f' class="{_esc(cls)}"' if cls else ""
    return out + "".join(f' {k}="{_esc(v)}"' for k, v in attrs)


def _stroke_attrs(stroke: Colour | None, width: float, opacity: float = 1.0, dash=None) -> str:
    if stroke is None or width <= 0:
        return ' stroke="none"'
    out = f' stroke="{_hex(stroke)}" stroke-width="{_n(width)}" stroke-linejoin="round" stroke-linecap="round"'
    if opacity < 1:
        out += f' stroke-opacity="{_n(opacity)}"'
    if dash:
        out += f' stroke-dasharray="{_n(dash[0])} {_n(dash[1])}"'
    return out


def scene_to_svg(scene: Scene) -> str:
    """The scene as a standalone SVG document (text, deterministic)."""
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{scene.width}" height="{scene.height}" '
        f'viewBox="0 0 {scene.width} {scene.height}" font-family="Helvetica, Arial, sans-serif">',
    ]
    if scene.title:
        out.append(f"<title>{_esc(scene.title)}</title>")
    out.append(f'<rect x="0" y="0" width="{scene.width}" height="{scene.height}" fill="{_hex(scene.background)}"/>')
    for item in scene.items:
        if isinstance(item, Raster):
            data = base64.b64encode(item.png()).decode("ascii")
            out.append(
                f'<image{_common(item.cls, ())} x="{_n(item.x)}" y="{_n(item.y)}" width="{_n(item.w)}" '
                f'height="{_n(item.h)}" preserveAspectRatio="none" style="image-rendering:pixelated" '
                f'href="data:image/png;base64,{data}"/>'
            )
        elif isinstance(item, Rect):
            fill = f' fill="{_hex(item.fill)}"' if item.fill else ' fill="none"'
            if item.fill and item.opacity < 1:
                fill += f' fill-opacity="{_n(item.opacity)}"'
            rx = f' rx="{_n(item.rx)}"' if item.rx else ""
            out.append(
                f'<rect{_common(item.cls, item.attrs)} x="{_n(item.x)}" y="{_n(item.y)}" width="{_n(item.w)}" '
                f'height="{_n(item.h)}"{rx}{fill}{_stroke_attrs(item.stroke, item.stroke_width)}/>'
            )
        elif isinstance(item, Poly):
            tag = "polygon" if item.closed else "polyline"
            pts = " ".join(f"{_n(x)},{_n(y)}" for x, y in item.points)
            fill = f' fill="{_hex(item.fill)}"' if item.fill and item.closed else ' fill="none"'
            if item.fill and item.closed and item.fill_opacity < 1:
                fill += f' fill-opacity="{_n(item.fill_opacity)}"'
            out.append(
                f'<{tag}{_common(item.cls, item.attrs)} points="{pts}"{fill}'
                f'{_stroke_attrs(item.stroke, item.stroke_width, item.stroke_opacity, item.dash)}/>'
            )
        elif isinstance(item, Circle):
            fill = f' fill="{_hex(item.fill)}"' if item.fill else ' fill="none"'
            out.append(
                f'<circle{_common(item.cls, item.attrs)} cx="{_n(item.cx)}" cy="{_n(item.cy)}" r="{_n(item.r)}"'
                f'{fill}{_stroke_attrs(item.stroke, item.stroke_width)}/>'
            )
        elif isinstance(item, Text):
            anchor = f' text-anchor="{item.anchor}"' if item.anchor != "start" else ""
            weight = ' font-weight="bold"' if item.bold else ""
            halo = (f' stroke="{_hex(item.halo)}" stroke-width="{_n(1.5 * item.size)}" stroke-linejoin="round" '
                    'paint-order="stroke"') if item.halo else ""
            out.append(
                f'<text{_common(item.cls, item.attrs)} x="{_n(item.x)}" y="{_n(item.y)}" '
                f'font-size="{_n(10 * item.size)}"{anchor}{weight} fill="{_hex(item.fill)}"{halo}>{_esc(item.text)}</text>'
            )
    out.append("</svg>")
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------- PNG rasteriser

_SUB = 4  # supersampling per axis


class _Canvas:
    def __init__(self, width: int, height: int, background: Colour) -> None:
        import numpy as np

        self.np = np
        self.w, self.h = width, height
        self.px = np.empty((height, width, 3), dtype=np.float32)
        self.px[:] = background

    def blend(self, x0: int, y0: int, coverage, colour: Colour, alpha: float) -> None:
        np = self.np
        h, w = coverage.shape
        x1, y1 = min(x0 + w, self.w), min(y0 + h, self.h)
        cx0, cy0 = max(x0, 0), max(y0, 0)
        if x1 <= cx0 or y1 <= cy0:
            return
        cov = coverage[cy0 - y0 : y1 - y0, cx0 - x0 : x1 - x0] * alpha
        region = self.px[cy0:y1, cx0:x1]
        region *= 1 - cov[..., None]
        region += cov[..., None] * np.asarray(colour, dtype=np.float32)

    def fill_rings(self, rings: list[Sequence[tuple[float, float]]], colour: Colour, alpha: float = 1.0) -> None:
        """Fill the even-odd interior of closed rings (exterior and holes alike)."""
        np = self.np
        edges = []
        for ring in rings:
            pts = np.asarray(ring, dtype=float)
            if len(pts) < 3:
                continue
            nxt = np.roll(pts, -1, axis=0)
            edges.append(np.hstack([pts, nxt]))
        if not edges:
            return
        e = np.vstack(edges)
        e = e[e[:, 1] != e[:, 3]]
        if not len(e):
            return
        x0 = max(int(math.floor(min(e[:, 0].min(), e[:, 2].min()))), 0)
        x1 = min(int(math.ceil(max(e[:, 0].max(), e[:, 2].max()))), self.w)
        y0 = max(int(math.floor(min(e[:, 1].min(), e[:, 3].min()))), 0)
        y1 = min(int(math.ceil(max(e[:, 1].max(), e[:, 3].max()))), self.h)
        if x1 <= x0 or y1 <= y0:
            return
        rows = (y1 - y0) * _SUB
        cols = (x1 - x0) * _SUB
        ys = y0 + (np.arange(rows) + 0.5) / _SUB
        lo = np.minimum(e[:, 1], e[:, 3])
        hi = np.maximum(e[:, 1], e[:, 3])
        crosses = (ys[:, None] >= lo[None, :]) & (ys[:, None] < hi[None, :])
        slope = (e[:, 2] - e[:, 0]) / (e[:, 3] - e[:, 1])
        xs = e[None, :, 0] + (ys[:, None] - e[None, :, 1]) * slope[None, :]
        mask = np.zeros((rows, cols), dtype=bool)
        for r in np.flatnonzero(crosses.any(axis=1)):
            hits = np.sort(xs[r][crosses[r]])
            for a, b in zip(hits[0::2], hits[1::2]):
                ca = max(int(math.ceil((a - x0) * _SUB - 0.5)), 0)
                cb = min(int(math.ceil((b - x0) * _SUB - 0.5)), cols)
                if cb > ca:
                    mask[r, ca:cb] = True
        coverage = mask.reshape(y1 - y0, _SUB, x1 - x0, _SUB).mean(axis=(1, 3), dtype=np.float32)
        self.blend(x0, y0, coverage, colour, alpha)

    def fill_geometry(self, geom, colour: Colour, alpha: float = 1.0) -> None:
        rings: list = []
        for poly in getattr(geom, "geoms", [geom]):
            if poly.is_empty or poly.geom_type != "Polygon":
                continue
            rings.append(list(poly.exterior.coords))
            rings.extend(list(r.coords) for r in poly.interiors)
        self.fill_rings(rings, colour, alpha)

    def stroke(self, points, width: float, colour: Colour, alpha: float = 1.0, closed: bool = False, dash=None) -> None:
        from shapely.geometry import LineString, MultiLineString

        pts = list(points) + ([points[0]] if closed and points else [])
        if len(pts) < 2:
            return
        line = LineString(pts)
        if dash:
            line = MultiLineString(_dashes(pts, dash)) if _dashes(pts, dash) else line
        self.fill_geometry(line.buffer(width / 2, quad_segs=4, cap_style="round", join_style="round"), colour, alpha)

    def image(self, item: Raster) -> None:
        np = self.np
        x0, y0 = int(round(item.x)), int(round(item.y))
        w, h = int(round(item.w)), int(round(item.h))
        rows, cols = item.pixels.shape
        ys = np.minimum(((np.arange(h) + 0.5) * rows / h).astype(int), rows - 1)
        xs = np.minimum(((np.arange(w) + 0.5) * cols / w).astype(int), cols - 1)
        palette = np.asarray(item.palette, dtype=np.float32)
        block = palette[item.pixels[ys][:, xs]]
        x1, y1 = min(x0 + w, self.w), min(y0 + h, self.h)
        self.px[y0:y1, x0:x1] = block[: y1 - y0, : x1 - x0]

    def text(self, item: Text) -> None:
        np = self.np
        s = int(item.size)
        width = int(text_width(item.text, s)) + 2 * s
        if width <= 0:
            return
        mask = np.zeros((GLYPH_ROWS * s, width), dtype=bool)
        for i, ch in enumerate(item.text):
            for r, bits in enumerate(_glyph(ch)):
                for c in range(5):
                    if bits & (0x10 >> c):
                        x = i * ADVANCE * s + c * s
                        mask[r * s : (r + 1) * s, x : x + s] = True
        if item.bold:
            mask[:, 1:] |= mask[:, :-1].copy()
        tw = text_width(item.text, s) + (1 if item.bold else 0)
        x = item.x - (tw / 2 if item.anchor == "middle" else tw if item.anchor == "end" else 0)
        x0, y0 = int(round(x)), int(round(item.y)) - ASCENT * s
        if item.halo:
            pad = max(s, 2)
            big = np.zeros((mask.shape[0] + 2 * pad, mask.shape[1] + 2 * pad), dtype=bool)
            for dy in range(-pad, pad + 1):
                for dx in range(-pad, pad + 1):
                    if dx * dx + dy * dy <= pad * pad + 1:
                        big[pad + dy : pad + dy + mask.shape[0], pad + dx : pad + dx + mask.shape[1]] |= mask
            self.blend(x0 - pad, y0 - pad, big.astype(np.float32), item.halo, 0.9)
        self.blend(x0, y0, mask.astype(np.float32), item.fill, 1.0)

    def png(self) -> bytes:
        from tabula.sketch.maps import encode_png

        data = self.np.clip(self.np.rint(self.px), 0, 255).astype(self.np.uint8)
        return encode_png(self.w, self.h, [row.tobytes() for row in data], channels=3)


def _dashes(pts, dash: tuple[float, float]) -> list[list[tuple[float, float]]]:
    """Split a polyline into dash pieces (``dash`` = (on, off) lengths in pixels)."""
    on, off = dash
    pieces: list[list[tuple[float, float]]] = []
    current: list[tuple[float, float]] = [pts[0]]
    drawing, left = True, on
    for (ax, ay), (bx, by) in zip(pts, pts[1:]):
        seg = math.hypot(bx - ax, by - ay)
        pos = 0.0
        while seg - pos > left:
            pos += left
            p = (ax + (bx - ax) * pos / seg, ay + (by - ay) * pos / seg)
            if drawing:
                current.append(p)
                pieces.append(current)
            else:
                current = [p]
            drawing = not drawing
            left = on if drawing else off
        left -= seg - pos
        if drawing:
            current.append((bx, by))
    if drawing and len(current) > 1:
        pieces.append(current)
    return [p for p in pieces if len(p) > 1]


def scene_to_png(scene: Scene) -> bytes:
    """The scene rasterised to an RGB PNG (deterministic bytes)."""
    from shapely.geometry import Point, box

    canvas = _Canvas(scene.width, scene.height, scene.background)
    for item in scene.items:
        if isinstance(item, Raster):
            canvas.image(item)
        elif isinstance(item, Rect):
            shape = box(item.x, item.y, item.x + item.w, item.y + item.h)
            if item.rx:
                r = min(item.rx, item.w / 2, item.h / 2)
                shape = box(item.x + r, item.y + r, item.x + item.w - r, item.y + item.h - r).buffer(r, quad_segs=4)
            if item.fill:
                canvas.fill_geometry(shape, item.fill, item.opacity)
            if item.stroke and item.stroke_width > 0:
                canvas.stroke(list(shape.exterior.coords), item.stroke_width, item.stroke, closed=True)
        elif isinstance(item, Poly):
            if item.closed and item.fill:
                canvas.fill_rings([item.points], item.fill, item.fill_opacity)
            if item.stroke and item.stroke_width > 0:
                canvas.stroke(item.points, item.stroke_width, item.stroke, item.stroke_opacity, item.closed, item.dash)
        elif isinstance(item, Circle):
            disc = Point(item.cx, item.cy).buffer(item.r, quad_segs=12)
            if item.fill:
                canvas.fill_geometry(disc, item.fill)
            if item.stroke and item.stroke_width > 0:
                canvas.stroke(list(disc.exterior.coords), item.stroke_width, item.stroke, closed=True)
        elif isinstance(item, Text):
            canvas.text(item)
    return canvas.png()


# ---------------------------------------------------------------- case pictures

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
ROW = 22  # panel row height


def _label_point(polygon) -> tuple[float, float]:
    """A point well inside a region (its pole of inaccessibility), where its label goes."""
    from shapely.ops import polylabel

    if polygon.geom_type == "MultiPolygon":
        polygon = max(polygon.geoms, key=lambda g: g.area)
    p = polylabel(polygon, tolerance=0.05)
    c = polygon.centroid
    if polygon.contains(c) and polygon.exterior.distance(c) >= 0.75 * polygon.exterior.distance(p):
        return (c.x, c.y)  # the centroid reads better when it is about as deep inside
    return (p.x, p.y)


def _event_phrase(trigger) -> str:
    """How a program event reads in a sentence: "someone approaches", 'it hears "yes"'."""
    from tabula.model import Speech
    from tabula.program.render import describe_event

    if trigger is None:
        return ""
    if trigger.args and all(isinstance(a, Speech) for a in trigger.args):
        return "it hears " + " ".join(f"“{a.text}”" for a in trigger.args)
    if trigger.action == "when_approach":
        return "someone approaches"
    return describe_event(trigger)


def _short(text: str, limit: int) -> str:
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _darker(c: Colour, f: float = 0.6) -> Colour:
    return (int(c[0] * f), int(c[1] * f), int(c[2] * f))


def _objects_text(objects, limit: int = 60) -> str:
    def one(o) -> str:
        name = o.name + (" (new)" if o.placed_by == "synthesis" else "")
        return f"{name} [{', '.join(one(c) for c in o.objects)}]" if o.objects else name

    text = ", ".join(one(o) for o in objects)
    return text if len(text) <= limit else text[: limit - 1] + "…"


@dataclass(frozen=True)
class _Step:
    number: int
    state: str
    recording: int
    location: str
    actions: tuple


def _steps(program) -> list[_Step]:
    from tabula.model.program import START

    return [
        _Step(n, s.id, s.recording, s.location, s.actions)
        for n, s in enumerate((s for s in program.states if s.id != START), 1)
    ]


class _Frame:
    """Map metres -> canvas pixels (y flipped)."""

    def __init__(self, x0: float, y0: float, x1: float, y1: float, scale: float, left: float, top: float) -> None:
        self.x0, self.y0, self.x1, self.y1 = x0, y0, x1, y1
        self.s, self.left, self.top = scale, left, top

    @property
    def width(self) -> float:
        return (self.x1 - self.x0) * self.s

    @property
    def height(self) -> float:
        return (self.y1 - self.y0) * self.s

    def __call__(self, x: float, y: float) -> tuple[float, float]:
        return (self.left + (x - self.x0) * self.s, self.top + (self.y1 - y) * self.s)


def _extent(case, polygons, occupancy) -> tuple[float, float, float, float]:
    from tabula.model.case import PolylineSketch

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


def _arrow(tip: tuple[float, float], direction: tuple[float, float], size: float) -> tuple[tuple[float, float], ...]:
    dx, dy = direction
    n = math.hypot(dx, dy) or 1.0
    ux, uy = dx / n, dy / n
    bx, by = tip[0] - ux * size, tip[1] - uy * size
    px, py = -uy * size * 0.55, ux * size * 0.55
    return ((tip[0], tip[1]), (bx + px, by + py), (bx - px, by - py))


def _arrows_along(points: list[tuple[float, float]], every: float, size: float) -> list[tuple[tuple[float, float], ...]]:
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


def _region_sketch_points(regions: Sequence[str], anchors: dict[str, tuple[float, float]], world) -> list[tuple[float, float]]:
    """Canvas points of a region-name sketch: through the regions' label points, a small loop for a repeat."""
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


def _sketch_sequence(case, index: int, occupancy) -> tuple[str, ...]:
    from tabula.model.case import PolylineSketch
    from tabula.sketch.geometry import polyline_regions

    sketch = case.recordings[index].sketch
    if isinstance(sketch, PolylineSketch):
        return polyline_regions(sketch.points, case.world, field=f"recordings[{index}].sketch", bounds=occupancy)
    return sketch.regions


def case_scene(case, occupancy=None, *, session=None, program=None, note: str | None = None) -> Scene:
    """The picture of a case on its map; with a ``session`` (and its ``program``) the steps too.

    ``note`` is shown in red under the program (for example why no program could be assembled).
    """
    from tabula.program.render import describe_action
    from tabula.sketch.geometry import region_polygons

    world = session.world if session is not None else case.world
    polygons = region_polygons(case.world, bounds=occupancy)
    x0, y0, x1, y1 = _extent(case, polygons, occupancy)
    scale = min(MAX_MAP_WIDTH / (x1 - x0), MAX_MAP_HEIGHT / (y1 - y0), 120.0)
    map_w = (x1 - x0) * scale
    width = int(math.ceil(max(map_w + 2 * MARGIN, 960)))
    top = MARGIN + 52
    frame = _Frame(x0, y0, x1, y1, scale, round((width - map_w) / 2), top)
    scene = Scene(width=width, height=0, title=f"Tabula: {case.name}")

    # -- title
    scene.add(Text(MARGIN, MARGIN + 21, case.name, size=3, bold=True, fill=INK, cls="title"))
    subtitle = f"domain {case.domain.name}"
    if occupancy is not None:
        subtitle += f" · map {Path(occupancy.image).name} ({occupancy.resolution:g} m per pixel)"
    scene.add(Text(MARGIN, MARGIN + 42, subtitle, size=2, fill=MUTED, cls="subtitle"))

    # -- map
    if occupancy is not None:
        from tabula.sketch.maps import MAP_COLOURS

        c0, r_top = occupancy.world_to_pixel(x0 + 1e-9, y1 - 1e-9)
        c1, r_bottom = occupancy.world_to_pixel(x1 - 1e-9, y0 + 1e-9)
        grid = occupancy.grid()[r_top : r_bottom + 1, c0 : c1 + 1]
        scene.add(Raster(frame.left, frame.top, frame.width, frame.height, grid, MAP_COLOURS, cls="map"))
    else:
        scene.add(Rect(frame.left, frame.top, frame.width, frame.height, fill=(246, 246, 242), cls="map"))
    scene.add(Rect(frame.left, frame.top, frame.width, frame.height, fill=None, stroke=(150, 150, 150),
                   stroke_width=1, cls="map-border"))

    # -- regions
    anchors: dict[str, tuple[float, float]] = {}
    for i, region in enumerate(case.world.regions):
        if region.name not in polygons:
            continue
        polygon = polygons[region.name]
        colour = AVOID_COLOUR if region.avoid else REGION_COLOURS[i % len(REGION_COLOURS)]
        pts = tuple(frame(x, y) for x, y in list(polygon.exterior.coords)[:-1])
        attrs = (("data-region", region.name),) + ((("data-avoid", "true"),) if region.avoid else ())
        scene.add(Poly(pts, fill=colour, fill_opacity=0.22 if region.avoid else 0.3, stroke=_darker(colour, 0.75),
                       stroke_width=2.5 if region.avoid else 2, dash=(7, 5) if region.avoid else None,
                       cls="region avoid" if region.avoid else "region", attrs=attrs))
        if region.avoid:
            _hatch(scene, polygon, frame, colour)
            bx0, _, bx1, by1 = polygon.bounds
            anchors[region.name] = frame((bx0 + bx1) / 2, by1)
        else:
            free = polygon
            for other in case.world.regions:
                if other.avoid and other.name in polygons:
                    free = free.difference(polygons[other.name].buffer(28 / scale))
            anchors[region.name] = frame(*_label_point(free if not free.is_empty else polygon))

    # -- sketches
    sequences = [_sketch_sequence(case, i, occupancy) for i in range(len(case.recordings))]
    from tabula.model.case import PolylineSketch

    for i, rec in enumerate(case.recordings):
        colour = RECORDING_COLOURS[i % len(RECORDING_COLOURS)]
        if isinstance(rec.sketch, PolylineSketch):
            pts = [frame(x, y) for x, y in rec.sketch.points]
            kind = "polyline"
        else:
            pts = _region_sketch_points(rec.sketch.regions, anchors, world)
            kind = "regions"
        if not pts:
            continue
        attrs = (("data-recording", str(i)), ("data-kind", kind), ("data-regions", " → ".join(sequences[i])))
        if len(pts) > 1:
            scene.add(Poly(tuple(pts), closed=False, stroke=WHITE, stroke_width=8, stroke_opacity=0.8, cls="sketch-halo"))
            scene.add(Poly(tuple(pts), closed=False, stroke=colour, stroke_width=3.5,
                           dash=(10, 6) if kind == "regions" else None, cls="sketch", attrs=attrs))
            for head in _arrows_along(pts, 120, 13):
                scene.add(Poly(head, fill=colour, stroke=WHITE, stroke_width=1, cls="arrow"))
        else:
            scene.add(Poly(tuple(pts), closed=False, stroke=colour, stroke_width=3.5, cls="sketch", attrs=attrs))
        scene.add(Circle(pts[0][0], pts[0][1], 7, fill=colour, stroke=WHITE, stroke_width=2.5, cls="sketch-start",
                         attrs=(("data-recording", str(i)),)))

    # -- region labels
    label_bottom: dict[str, float] = {}
    for region in case.world.regions:
        if region.name not in anchors:
            continue
        ax, ay = anchors[region.name]
        if region.avoid:
            scene.add(Text(ax, ay - 7, f"{region.name} (avoid)", size=2, bold=True, fill=AVOID_COLOUR, anchor="middle",
                           halo=WHITE, cls="region-label region-avoid", attrs=(("data-region", region.name),)))
            continue
        scene.add(Text(ax, ay - 4, region.name, size=2, bold=True, fill=INK, anchor="middle", halo=WHITE,
                       cls="region-label", attrs=(("data-region", region.name),)))
        bottom = ay
        current = world.region(region.name) if world.is_region(region.name) else region
        if region.avoid:
            continue
        if current.objects:
            scene.add(Text(ax, ay + 16, _objects_text(current.objects), size=2, fill=MUTED, anchor="middle",
                           halo=WHITE, cls="region-objects", attrs=(("data-region", region.name),)))
            bottom = ay + 18
        label_bottom[region.name] = bottom

    # -- steps on the map
    steps = _steps(program) if program is not None else []
    by_region: dict[str, list[_Step]] = {}
    for step in steps:
        region = world.region_of(step.location) if step.location in world else step.location
        if region in anchors:
            by_region.setdefault(region, []).append(step)
    radius = 11
    for region, group in by_region.items():
        ax = anchors[region][0]
        for k, step in enumerate(group):
            cy = label_bottom[region] + 8 + radius + k * (2 * radius + 5)
            colour = RECORDING_COLOURS[step.recording % len(RECORDING_COLOURS)]
            caption = _short("; ".join(describe_action(a) for a in step.actions), 30)
            if step.location != region:
                caption = f"{step.location}: {caption}"
                caption = _short(caption, 34)
            row_w = 2 * radius + (6 + text_width(caption, 2) if caption else 0)
            left = min(max(ax - row_w / 2, frame.left + 4), frame.left + frame.width - 4 - row_w)
            cx = left + radius
            attrs = (("data-step", str(step.number)), ("data-location", step.location),
                     ("data-recording", str(step.recording)))
            scene.add(Circle(cx, cy, radius, fill=colour, stroke=WHITE, stroke_width=2.5, cls="step", attrs=attrs))
            scene.add(Text(cx, cy + 7, str(step.number), size=2, bold=True, fill=WHITE, anchor="middle",
                           cls="step-label", attrs=(("data-step", str(step.number)),)))
            if caption:
                scene.add(Text(cx + radius + 6, cy + 7, caption, size=2, fill=_darker(colour, 0.8), halo=WHITE,
                               cls="step-caption", attrs=(("data-step", str(step.number)),)))

    # -- scale bar
    metres = next((m for m in (1, 2, 5, 10, 20, 50) if m * scale >= 70), 50)
    bx, by = frame.left + 16, frame.top + frame.height - 16
    bar = ((bx, by), (bx + metres * scale, by))
    scene.add(Poly(bar, closed=False, stroke=WHITE, stroke_width=8, cls="scale-halo"))
    scene.add(Poly(bar, closed=False, stroke=INK, stroke_width=3, cls="scale"))
    scene.add(Text(bx + metres * scale / 2, by - 8, f"{metres} m", size=2, fill=INK, anchor="middle", halo=WHITE,
                   cls="scale-label"))

    # -- the program, read out
    y = frame.top + frame.height + 20
    indent = MARGIN + 34
    text_w = width - indent - MARGIN
    state_step = {s.state: s for s in steps}
    parts = {p.index: p for p in program.recordings} if program is not None else {}
    outcomes = {o.index: o for o in session.outcomes} if session is not None else {}

    def row(text: str, *, colour: Colour = INK, bold: bool = False, x: float = indent, cls: str = "panel") -> None:
        nonlocal y
        for line in wrap(text, width - x - MARGIN, 2):
            scene.add(Text(x, y + 15, line, size=2, fill=colour, bold=bold, cls=cls))
            y += ROW

    def badge(step: _Step, x: float) -> None:
        colour = RECORDING_COLOURS[step.recording % len(RECORDING_COLOURS)]
        scene.add(Circle(x, y + 10, 11, fill=colour, stroke=None, cls="step panel-step",
                         attrs=(("data-step", str(step.number)),)))
        scene.add(Text(x, y + 17, str(step.number), size=2, bold=True, fill=WHITE, anchor="middle",
                       cls="step-label panel-step-label", attrs=(("data-step", str(step.number)),)))

    def at(state_id: str) -> str:
        step = state_step.get(state_id)
        if step is None:
            return f"the start ({program.state(state_id).location})" if program is not None else state_id
        return f"step {step.number} ({step.location})"

    for i, rec in enumerate(case.recordings):
        colour = RECORDING_COLOURS[i % len(RECORDING_COLOURS)]
        part = parts.get(i)
        y += 6
        scene.add(Poly(((MARGIN, y + 10), (MARGIN + 24, y + 10)), closed=False, stroke=colour, stroke_width=5,
                       cls="panel-swatch"))
        if part is None:
            head = f"Recording {i + 1}"
        elif part.kind == "main":
            head = f"Recording {i + 1}: the main program"
        else:
            head = f"Recording {i + 1}: a branch at {at(part.source)}"
        row(head, bold=True, colour=colour, x=MARGIN + 34, cls="panel-head")
        row(f"said: “{rec.utterance}”" if rec.utterance else "said nothing (a sketch only)", colour=MUTED)
        row("sketch: " + " → ".join(sequences[i]), colour=MUTED)
        outcome = outcomes.get(i)
        if part is not None:
            event = _event_phrase(part.trigger)
            if part.kind == "main":
                row(f"waits until {event}, then:" if event else "starts right away:")
            elif event:
                row(f"when {event} at {at(part.source)}:")
            else:
                row(f"no event: may be taken at any time at {at(part.source)} (nondeterministic)")
            for state_id in part.visits:
                step = state_step[state_id]
                badge(step, indent + 11)
                acts = "; ".join(describe_action(a) for a in step.actions) or "nothing to do (passes through)"
                where = step.location
                if where in world and world.region_of(where) != where:
                    where = f"{where} (in {world.region_of(where)})"
                row(f"at {where}: {acts}", x=indent + 30)
            if part.loop_to:
                row(f"then repeat from {at(part.loop_to)}", bold=True)
            elif part.rejoins or part.returns_to:
                row(f"then continue at {at(part.rejoins or part.returns_to)}", bold=True)
            elif part.visits and any(t.source == part.visits[-1] for t in program.transitions):
                row("then wait for a branch below", bold=True)
            else:
                row("then stop", bold=True)
        elif outcome is not None and not outcome.ok:
            row(f"no program: {outcome.result.reason}", colour=AVOID_COLOUR)
        elif outcome is not None:
            row(f"trace: {outcome.result.trace}", colour=MUTED)
        elif session is not None:
            row("not synthesized", colour=AVOID_COLOUR)
    if note:
        y += 6
        row(note, colour=AVOID_COLOUR, x=MARGIN)
    y += 8
    row("Sketches start at a dot and follow the arrows. Numbered circles are the program's steps, "
        "at the region where the robot does them.", colour=MUTED, x=MARGIN, cls="legend")
    scene.height = int(math.ceil(y + MARGIN))
    return scene


def _hatch(scene: Scene, polygon, frame: _Frame, colour: Colour) -> None:
    """Diagonal stripes clipped to an avoid region."""
    from shapely.geometry import LineString

    xmin, ymin, xmax, ymax = polygon.bounds
    step = 12 / frame.s
    span = (xmax - xmin) + (ymax - ymin)
    k = 0.0
    while k <= span:
        line = LineString([(xmin + k, ymin), (xmin + k - (ymax - ymin), ymax)]).intersection(polygon)
        for piece in getattr(line, "geoms", [line]):
            if piece.geom_type == "LineString" and piece.length > 0:
                scene.add(Poly(tuple(frame(x, y) for x, y in piece.coords), closed=False, stroke=colour,
                               stroke_width=1.5, stroke_opacity=0.6, cls="hatch"))
        k += step


def render_case(case, base_dir: str | Path | None = None, fmt: str = "svg", *, session=None, program=None,
                note: str | None = None) -> str | bytes:
    """A case's picture as SVG text or PNG bytes (its map loaded relative to ``base_dir``)."""
    from tabula.sketch.geometry import validate_case_geometry

    occupancy = validate_case_geometry(case, base_dir)
    scene = case_scene(case, occupancy, session=session, program=program, note=note)
    return scene_to_svg(scene) if fmt == "svg" else scene_to_png(scene)


# ---------------------------------------------------------------- program pictures


def program_picture(program, fmt: str = "svg") -> bytes:
    """The program automaton drawn by graphviz ``dot`` (SVG or PNG bytes)."""
    from tabula.program.render import render_dot

    dot = shutil.which("dot")
    if dot is None:
        raise RenderError("graphviz is not installed: 'dot' was not found on PATH (install graphviz to draw programs)")
    args = [dot, f"-T{fmt}"] + (["-Gdpi=110"] if fmt == "png" else [])
    try:
        done = subprocess.run(args, input=render_dot(program).encode("utf-8"), capture_output=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise RenderError(f"graphviz dot failed: {exc}") from None
    if done.returncode != 0:
        message = done.stderr.decode("utf-8", "replace").strip().splitlines()
        raise RenderError(f"graphviz dot failed: {message[0] if message else f'exit status {done.returncode}'}")
    return done.stdout


# ---------------------------------------------------------------- regenerating docs/pictures

REPO = Path(__file__).resolve().parents[2]


def picture_files(case_path: Path, out_dir: Path, *, program: bool = True, png: bool = True,
                  backend: str = "astar") -> dict[Path, bytes]:
    """Every picture of one case, by output path (nothing is written)."""
    from tabula.model.load import load_case
    from tabula.session import Session

    case = load_case(case_path)
    session = Session.from_case(case, backend=backend)
    note = None
    prog = None
    try:
        prog = session.program
    except InputError as exc:
        note = f"no program: {exc}"
    if session.failed is not None:
        note = f"recording {session.failed.index + 1} has no admissible trace: {session.failed.result.reason}"
    stem = case_path.stem
    files: dict[Path, bytes] = {}
    files[out_dir / f"{stem}.svg"] = render_case(case, case_path.parent, "svg", session=session, program=prog,
                                                  note=note).encode("utf-8")  # type: ignore[union-attr]
    if png:
        files[out_dir / f"{stem}.png"] = render_case(case, case_path.parent, "png", session=session, program=prog,
                                                      note=note)  # type: ignore[assignment]
    if program and prog is not None:
        files[out_dir / f"{stem}-program.svg"] = program_picture(prog, "svg")
        if png:
            files[out_dir / f"{stem}-program.png"] = program_picture(prog, "png")
    return files


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m tabula.sketch.picture --all``: redraw docs/pictures from examples/*.json."""
    import argparse

    from tabula.sketch.maps import write_bytes_atomic

    parser = argparse.ArgumentParser(prog="python -m tabula.sketch.picture", description=main.__doc__)
    parser.add_argument("cases", nargs="*", type=Path, help="case files (default with --all: examples/*.json)")
    parser.add_argument("--all", action="store_true", help="every example in examples/")
    parser.add_argument("--out", type=Path, default=REPO / "docs" / "pictures", help="output folder")
    parser.add_argument("--no-png", action="store_true", help="SVG only")
    parser.add_argument("--check", action="store_true", help="write nothing; exit 1 if a picture is out of date")
    args = parser.parse_args(argv)
    cases = list(args.cases) + (sorted((REPO / "examples").glob("*.json")) if args.all else [])
    if not cases:
        parser.error("name case files or pass --all")
    stale = []
    try:
        for case_path in cases:
            for path, data in picture_files(case_path, args.out, png=not args.no_png).items():
                if args.check:
                    if not path.is_file() or path.read_bytes() != data:
                        stale.append(path)
                    continue
                args.out.mkdir(parents=True, exist_ok=True)
                write_bytes_atomic(data, path)
                print(f"wrote {path}")
    except TabulaError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    for path in stale:
        print(f"out of date: {path}", file=sys.stderr)
    return 1 if stale else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
