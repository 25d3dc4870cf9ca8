"""Text for pictures: Pillow's bundled font (Aileron), its widths, line wrapping and glyph stand-ins.

Text is measured with the same font, at the same size, that :mod:`tabula.picture.raster` draws it
(``SCALE`` times the canvas size, then scaled down), so layout and PNG agree exactly; the SVG writer
pins each text's width to the same number (``textLength``), so labels fit in both formats. The font
is loaded with Pillow's basic layout engine (no libraqm), so widths do not depend on the machine.
"""

from __future__ import annotations

import string
import unicodedata
from types import MappingProxyType

from PIL import ImageFont

__all__ = ["SCALE", "font", "printable", "text_width", "text_extent", "wrap", "bold_stroke", "halo_radius"]

SCALE = 4
"""Supersampling: the rasteriser draws (and text is measured) at this many pixels per canvas pixel."""

SUPPORTED = frozenset(string.ascii_letters + string.digits + string.punctuation + " ·…“”‘’")
"""Characters the bundled font draws (the rest are replaced, see :func:`printable`)."""

_STAND_INS = MappingProxyType({"→": "->", "←": "<-", "–": "-", "—": "-", "•": "·", "↻": "(loop)", "²": "2"})


def font(size: float) -> ImageFont.FreeTypeFont:
    """The font for a :class:`~tabula.picture.scene.Text` of ``size`` (10 * size px), at ``SCALE`` times that."""
    return ImageFont.load_default(size=10 * size * SCALE)  # type: ignore[return-value]


def printable(text: str) -> str:
    """``text`` with characters the font lacks replaced: arrows by ``->``, accents dropped, others by ``?``."""
    out = []
    for ch in text:
        if ch in SUPPORTED:
            out.append(ch)
        elif ch in _STAND_INS:
            out.append(_STAND_INS[ch])
        else:
            plain = "".join(c for c in unicodedata.normalize("NFKD", ch) if c in SUPPORTED)
            out.append(plain or ("" if unicodedata.category(ch).startswith("M") else "?"))
    return "".join(out)


def bold_stroke(size: float) -> int:
    """Outline width (drawing pixels) that thickens bold text: Pillow's font has no bold face."""
    return max(1, round(size * SCALE / 4))


def halo_radius(size: float) -> int:
    """Width (drawing pixels) of the white outline that keeps text readable over the map."""
    return round(size * SCALE)


def _width(face: ImageFont.FreeTypeFont, text: str, size: float, bold: bool) -> float:
    ink = face.getlength(printable(text))
    return (ink + (2 * bold_stroke(size) if bold and text else 0)) / SCALE


def text_width(text: str, size: float, bold: bool = False) -> float:
    """Width in canvas pixels of ``text`` at ``size`` (as drawn in the PNG and pinned in the SVG)."""
    return _width(font(size), text, size, bold)


def text_extent(size: float) -> tuple[float, float]:
    """How far text of ``size`` reaches above and below its baseline, in canvas pixels."""
    return 8.2 * size, 2.4 * size


def wrap(text: str, width: float, size: float, bold: bool = False) -> list[str]:
    """Split ``text`` into lines no wider than ``width`` pixels at ``size`` (words too long are cut)."""
    face = font(size)

    def fits(line: str) -> bool:
        return _width(face, line, size, bold) <= width

    lines: list[str] = []
    current = ""
    for word in text.split():
        while not fits(word) and len(word) > 1:
            if current:
                lines.append(current)
                current = ""
            cut = max(1, max((k for k in range(1, len(word)) if fits(word[:k])), default=1))
            lines.append(word[:cut])
            word = word[cut:]
        if current and fits(current + " " + word):
            current += " " + word
        elif current:
            lines.append(current)
            current = word
        else:
            current = word
    if current or not lines:
        lines.append(current)
    return lines
