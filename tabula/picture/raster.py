"""A scene rasterised to PNG with Pillow.

Everything is drawn at ``SCALE`` times the canvas size and scaled down with a box filter, which
anti-aliases edges and text. A shape with an opacity below 1 is drawn into its own mask first and
the colour pasted through it, so a stroke that crosses itself is not darkened twice. Same scene,
same bytes.
"""

from __future__ import annotations

import math
from io import BytesIO
from typing import Callable, Sequence

from PIL import Image, ImageDraw

from tabula.picture.scene import Circle, Colour, Poly, Raster, Rect, Scene, Text
from tabula.picture.text import SCALE, bold_stroke, font, halo_radius, printable, text_width

__all__ = ["scene_to_png", "dashes"]

Point = tuple[float, float]
Painter = Callable[[ImageDraw.ImageDraw, "int | Colour", Callable[[Point], Point]], None]


def _paint(canvas: Image.Image, colour: Colour, alpha: float, bounds: Sequence[float], painter: Painter) -> None:
    """Paint ``colour`` at ``alpha`` where ``painter`` draws, within ``bounds`` (drawing pixels).

    Opaque paint is drawn straight onto the canvas; translucent paint through a mask of the bounds.
    """
    if alpha >= 1:
        painter(ImageDraw.Draw(canvas), colour, lambda p: p)
        return
    x0, y0 = max(int(math.floor(bounds[0])), 0), max(int(math.floor(bounds[1])), 0)
    x1, y1 = min(int(math.ceil(bounds[2])) + 1, canvas.width), min(int(math.ceil(bounds[3])) + 1, canvas.height)
    if x1 <= x0 or y1 <= y0 or alpha <= 0:
        return
    mask = Image.new("L", (x1 - x0, y1 - y0), 0)
    painter(ImageDraw.Draw(mask), round(255 * alpha), lambda p: (p[0] - x0, p[1] - y0))
    canvas.paste(colour, (x0, y0, x1, y1), mask)


def _scaled(points: Sequence[Point]) -> list[Point]:
    return [(x * SCALE, y * SCALE) for x, y in points]


def _bounds(points: Sequence[Point], pad: float) -> tuple[float, float, float, float]:
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    return min(xs) - pad, min(ys) - pad, max(xs) + pad, max(ys) + pad


def dashes(points: Sequence[Point], dash: tuple[float, float]) -> list[list[Point]]:
    """Split a polyline into its dashes (``dash`` = (on, off) lengths)."""
    on, off = dash
    pieces: list[list[Point]] = []
    current: list[Point] = [points[0]]
    drawing, left = True, on
    for (ax, ay), (bx, by) in zip(points, points[1:]):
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


def _stroke(canvas: Image.Image, points: Sequence[Point], width: float, colour: Colour, alpha: float = 1.0,
            closed: bool = False, dash: tuple[float, float] | None = None) -> None:
    """A stroke with round joins and caps, ``width`` canvas pixels wide."""
    pts = list(points) + ([points[0]] if closed and points else [])
    if len(pts) < 2 or width <= 0:
        return
    pieces = [_scaled(p) for p in (dashes(pts, dash) if dash else [pts])]
    w = max(1, round(width * SCALE))

    def painter(draw: ImageDraw.ImageDraw, value: int | Colour, at: Callable[[Point], Point]) -> None:
        for piece in pieces:
            moved = [at(p) for p in piece]
            draw.line(moved, fill=value, width=w, joint="curve")
            for x, y in (moved[0], moved[-1]):
                draw.ellipse((x - w / 2, y - w / 2, x + w / 2, y + w / 2), fill=value)

    _paint(canvas, colour, alpha, _bounds([p for piece in pieces for p in piece], w), painter)


def _polygon(canvas: Image.Image, points: Sequence[Point], colour: Colour, alpha: float) -> None:
    if len(points) < 3:
        return
    pts = _scaled(points)
    _paint(canvas, colour, alpha, _bounds(pts, 1),
           lambda draw, value, at: draw.polygon([at(p) for p in pts], fill=value))


def _rect(canvas: Image.Image, item: Rect) -> None:
    corners = ((item.x, item.y), (item.x + item.w, item.y), (item.x + item.w, item.y + item.h),
               (item.x, item.y + item.h))
    if item.rx:
        r = min(item.rx, item.w / 2, item.h / 2) * SCALE
        box = _bounds(_scaled(corners), 0)
        if item.fill:
            _paint(canvas, item.fill, item.opacity, box, lambda draw, value, at: draw.rounded_rectangle(
                (*at(box[:2]), *at(box[2:])), radius=r, fill=value))
    elif item.fill:
        _polygon(canvas, corners, item.fill, item.opacity)
    if item.stroke and item.stroke_width > 0:
        _stroke(canvas, corners, item.stroke_width, item.stroke, closed=True)


def _circle(canvas: Image.Image, item: Circle) -> None:
    cx, cy, r = item.cx * SCALE, item.cy * SCALE, item.r * SCALE
    if item.fill:
        _paint(canvas, item.fill, 1.0, (cx - r, cy - r, cx + r, cy + r), lambda draw, value, at: draw.ellipse(
            (*at((cx - r, cy - r)), *at((cx + r, cy + r))), fill=value))
    if item.stroke and item.stroke_width > 0:
        h = item.stroke_width * SCALE / 2
        _paint(canvas, item.stroke, 1.0, (cx - r - h, cy - r - h, cx + r + h, cy + r + h),
               lambda draw, value, at: draw.ellipse((*at((cx - r - h, cy - r - h)), *at((cx + r + h, cy + r + h))),
                                                    outline=value, width=max(1, round(2 * h))))


def _text(canvas: Image.Image, item: Text) -> None:
    """Text with its baseline at ``item.y``; bold thickens the glyphs, a halo outlines them."""
    text = printable(item.text)
    if not text:
        return
    width = text_width(item.text, item.size, item.bold)
    left = item.x - (width / 2 if item.anchor == "middle" else width if item.anchor == "end" else 0)
    thick = bold_stroke(item.size) if item.bold else 0
    origin = ((left * SCALE) + thick, item.y * SCALE)
    face = font(item.size)
    draw = ImageDraw.Draw(canvas)
    if item.halo:
        draw.text(origin, text, font=face, anchor="ls", fill=item.halo, stroke_width=halo_radius(item.size) + thick,
                  stroke_fill=item.halo)
    draw.text(origin, text, font=face, anchor="ls", fill=item.fill, stroke_width=thick, stroke_fill=item.fill)


def _raster(canvas: Image.Image, item: Raster) -> None:
    """The indexed image stretched over its rectangle, pixels kept sharp.

    It is resampled to canvas pixels first, then blown up by SCALE, so scaling down again gives back
    exactly those pixels: crisp walls, not edges blurred between map pixels.
    """
    image = Image.fromarray(item.pixels, "P")
    image.putpalette(b"".join(bytes(c) for c in item.palette), "RGB")
    size = (max(1, round(item.w)), max(1, round(item.h)))
    sharp = image.convert("RGB").resize(size, Image.Resampling.NEAREST)
    big = sharp.resize((size[0] * SCALE, size[1] * SCALE), Image.Resampling.NEAREST)
    canvas.paste(big, (round(item.x) * SCALE, round(item.y) * SCALE))


def _poly(canvas: Image.Image, item: Poly) -> None:
    if item.closed and item.fill:
        _polygon(canvas, item.points, item.fill, item.fill_opacity)
    if item.stroke and item.stroke_width > 0:
        _stroke(canvas, item.points, item.stroke_width, item.stroke, item.stroke_opacity, item.closed, item.dash)


def scene_to_png(scene: Scene) -> bytes:
    """The scene rasterised to an RGB PNG (deterministic bytes)."""
    canvas = Image.new("RGB", (scene.width * SCALE, scene.height * SCALE), scene.background)
    for item in scene.items:
        if isinstance(item, Raster):
            _raster(canvas, item)
        elif isinstance(item, Rect):
            _rect(canvas, item)
        elif isinstance(item, Poly):
            _poly(canvas, item)
        elif isinstance(item, Circle):
            _circle(canvas, item)
        elif isinstance(item, Text):
            _text(canvas, item)
    out = BytesIO()
    canvas.reduce(SCALE).save(out, "PNG", compress_level=6)
    return out.getvalue()
