"""A scene as a standalone SVG document (text; the raster image embedded as a PNG data URI).

The PNG's font is embedded (``@font-face``), and every text element carries ``textLength``, the
width the layout measured with that font, so a viewer that falls back to its own font (Helvetica,
Arial, ...) stretches or squeezes it to the same width and labels stay where the layout put them. Output is deterministic: numbers are printed with two decimals at most.
"""

from __future__ import annotations

import base64

from tabula.model.names import shown
from tabula.picture.scene import Circle, Colour, Item, Poly, Raster, Rect, Scene, Text
from tabula.picture.text import SCALE, bold_stroke, font, halo_radius, text_width

__all__ = ["scene_to_svg"]

FONTS = "Aileron, Helvetica, Arial, &quot;Liberation Sans&quot;, Arimo, sans-serif"
"""The PNG's font (embedded), then fonts of about its width (Arial's metrics) for characters it lacks."""


def _font_face() -> str:
    """A style rule embedding the PNG's font (Aileron, public domain), so browsers draw the same glyphs."""
    data = getattr(font(1), "font_bytes", b"")
    if not data:
        return ""
    encoded = base64.b64encode(data).decode("ascii")
    return f'<style>@font-face{{font-family:"Aileron";src:url(data:font/ttf;base64,{encoded}) format("truetype")}}</style>'


def _n(v: float) -> str:
    text = f"{v:.2f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _hex(c: Colour) -> str:
    return "#%02x%02x%02x" % c


def _esc(text: str) -> str:
    """``text`` for SVG text or an attribute: markup escaped, and characters XML 1.0 forbids (control
    characters, U+FFFE, U+FFFF, lone surrogates) shown escaped (``\\x1b``), so every output parses."""
    text = shown(text).replace("\ufffe", "\ufffd").replace("\uffff", "\ufffd")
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


def _fill(colour: Colour | None, opacity: float) -> str:
    if not colour:
        return ' fill="none"'
    return f' fill="{_hex(colour)}"' + (f' fill-opacity="{_n(opacity)}"' if opacity < 1 else "")


def _raster(item: Raster) -> str:
    data = base64.b64encode(item.png()).decode("ascii")
    return (f'<image{_common(item.cls, ())} x="{_n(item.x)}" y="{_n(item.y)}" width="{_n(item.w)}" '
            f'height="{_n(item.h)}" preserveAspectRatio="none" style="image-rendering:pixelated" '
            f'href="data:image/png;base64,{data}"/>')


def _rect(item: Rect) -> str:
    rx = f' rx="{_n(item.rx)}"' if item.rx else ""
    return (f'<rect{_common(item.cls, item.attrs)} x="{_n(item.x)}" y="{_n(item.y)}" width="{_n(item.w)}" '
            f'height="{_n(item.h)}"{rx}{_fill(item.fill, item.opacity)}{_stroke_attrs(item.stroke, item.stroke_width)}/>')


def _poly(item: Poly) -> str:
    tag = "polygon" if item.closed else "polyline"
    pts = " ".join(f"{_n(x)},{_n(y)}" for x, y in item.points)
    fill = _fill(item.fill if item.closed else None, item.fill_opacity)
    return (f'<{tag}{_common(item.cls, item.attrs)} points="{pts}"{fill}'
            f'{_stroke_attrs(item.stroke, item.stroke_width, item.stroke_opacity, item.dash)}/>')


def _circle(item: Circle) -> str:
    return (f'<circle{_common(item.cls, item.attrs)} cx="{_n(item.cx)}" cy="{_n(item.cy)}" r="{_n(item.r)}"'
            f'{_fill(item.fill, 1.0)}{_stroke_attrs(item.stroke, item.stroke_width)}/>')


def _text(item: Text) -> str:
    """The text, after a copy of it outlined in the halo colour when it has one.

    The halo is its own element (not ``paint-order``), so renderers without that property draw it too.
    """
    anchor = f' text-anchor="{item.anchor}"' if item.anchor != "start" else ""
    weight = ' font-weight="bold"' if item.bold else ""
    length = text_width(item.text, item.size, item.bold)
    fit = f' textLength="{_n(length)}" lengthAdjust="spacingAndGlyphs"' if length > 0 else ""
    common = (f' x="{_n(item.x)}" y="{_n(item.y)}" font-size="{_n(10 * item.size)}"{anchor}{weight}{fit}')
    text = f'<text{_common(item.cls, item.attrs)}{common} fill="{_hex(item.fill)}">{_esc(item.text)}</text>'
    if not item.halo:
        return text
    reach = (halo_radius(item.size) + (bold_stroke(item.size) if item.bold else 0)) / SCALE
    halo = (f'<text class="halo"{common} fill="{_hex(item.halo)}" stroke="{_hex(item.halo)}" '
            f'stroke-width="{_n(2 * reach)}" stroke-linejoin="round">{_esc(item.text)}</text>')
    return halo + "\n" + text


def _element(item: Item) -> str:
    if isinstance(item, Raster):
        return _raster(item)
    if isinstance(item, Rect):
        return _rect(item)
    if isinstance(item, Poly):
        return _poly(item)
    if isinstance(item, Circle):
        return _circle(item)
    return _text(item)


def scene_to_svg(scene: Scene) -> str:
    """The scene as a standalone SVG document (text, deterministic)."""
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{scene.width}" height="{scene.height}" '
        f'viewBox="0 0 {scene.width} {scene.height}" font-family="{FONTS}">',
    ]
    if scene.title:
        out.append(f"<title>{_esc(scene.title)}</title>")
    if any(isinstance(item, Text) for item in scene.items):
        out.append(_font_face())
    out.append(f'<rect x="0" y="0" width="{scene.width}" height="{scene.height}" fill="{_hex(scene.background)}"/>')
    out.extend(_element(item) for item in scene.items)
    out.append("</svg>")
    return "\n".join(out) + "\n"
