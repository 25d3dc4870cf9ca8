"""ROS map_server occupancy grids: read the PGM image and its YAML metadata, convert coordinates.

A map is a grey-level image (PGM, binary ``P5`` or plain ``P2``; decoded by Pillow once its header
has been checked) plus a YAML file giving its
``resolution`` (metres per pixel) and ``origin`` (``[x, y, yaw]`` of the *lower-left* pixel, in
metres). Image row 0 is the top of the map while map *y* grows upward, so pixel ``(col, row)``
covers the square whose lower-left corner is
``(origin_x + col * resolution, origin_y + (height - 1 - row) * resolution)``.

Occupancy follows map_server's trinary interpretation: with ``p = (255 - v) / 255`` (or
``v / 255`` when ``negate`` is 1), a pixel is *occupied* when ``p > occupied_thresh``, *free*
when ``p < free_thresh``, and *unknown* otherwise.

The YAML subset read here is what ``map_saver`` writes: one ``key: value`` per line, ``#``
comments, numbers, plain or quoted strings and one-line ``[a, b, c]`` lists. Anything else is an
:class:`~tabula.errors.InputError` naming the line (no YAML library is needed).

>>> m = OccupancyMap(width=4, height=2, pixels=bytes([254, 0, 205, 254] * 2), resolution=0.5, origin=(-1.0, 0.0, 0.0))
>>> m.bounds
(-1.0, 0.0, 1.0, 1.0)
>>> m.world_to_pixel(-0.9, 0.9), m.pixel_center(0, 0)
((0, 0), (-0.75, 0.75))
>>> [m.occupancy(c, 0) for c in range(4)]
['free', 'occupied', 'unknown', 'free']
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path
from typing import Any, Literal

from tabula.errors import InputError
from tabula.files import MAP_IMAGE_LIMIT, MAP_YAML_LIMIT, read_bytes, read_text
from tabula.files import write_bytes_atomic as _write_bytes_atomic

__all__ = [
    "MapError",
    "OccupancyMap",
    "read_pgm",
    "parse_map_yaml",
    "load_map",
    "map_from_ref",
    "encode_png",
    "write_bytes_atomic",
]

Occupancy = Literal["free", "occupied", "unknown"]


class MapError(InputError):
    """A map file is missing, malformed, or describes a map Tabula cannot use."""


@dataclass(frozen=True)
class OccupancyMap:
    """An occupancy grid: ``pixels`` row by row from the top, one grey value (0..255) per pixel."""

    width: int
    height: int
    pixels: bytes
    resolution: float
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    negate: bool = False
    occupied_thresh: float = 0.65
    free_thresh: float = 0.196
    image: str = ""
    _grid: Any = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        if len(self.pixels) != self.width * self.height:
            raise MapError("map.image", self.image or None,
                           f"{len(self.pixels)} pixel values for a {self.width}x{self.height} image")

    # ------------------------------------------------------------ geometry

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the whole map, in metres."""
        x0, y0, _ = self.origin
        return (x0, y0, x0 + self.width * self.resolution, y0 + self.height * self.resolution)

    def contains(self, x: float, y: float) -> bool:
        """True when the point lies on the map (its closed bounding box)."""
        xmin, ymin, xmax, ymax = self.bounds
        return xmin <= x <= xmax and ymin <= y <= ymax

    def world_to_pixel(self, x: float, y: float) -> tuple[int, int]:
        """``(col, row)`` of the pixel holding map point ``(x, y)`` (may lie outside the image)."""
        col = math.floor((x - self.origin[0]) / self.resolution)
        row = self.height - 1 - math.floor((y - self.origin[1]) / self.resolution)
        return col, row

    def pixel_center(self, col: int, row: int) -> tuple[float, float]:
        """Map coordinates (metres) of the centre of pixel ``(col, row)``."""
        x = self.origin[0] + (col + 0.5) * self.resolution
        y = self.origin[1] + (self.height - 1 - row + 0.5) * self.resolution
        return x, y

    # ------------------------------------------------------------ occupancy

    def value(self, col: int, row: int) -> int:
        return self.pixels[row * self.width + col]

    def occupancy(self, col: int, row: int) -> Occupancy:
        return _classify(self.value(col, row), self.negate, self.occupied_thresh, self.free_thresh)

    def grid(self):
        """The occupancy as a numpy array of codes (0 free, 1 unknown, 2 occupied), row 0 at the top."""
        if self._grid is None:
            import numpy as np

            v = np.arange(256, dtype=float)  # every pixel value classified once, then looked up
            p = v / 255.0 if self.negate else (255.0 - v) / 255.0
            table = np.ones(256, dtype=np.uint8)
            table[p > self.occupied_thresh] = 2
            table[p < self.free_thresh] = 0
            pixels = np.frombuffer(self.pixels, dtype=np.uint8).reshape(self.height, self.width)
            object.__setattr__(self, "_grid", table[pixels])
        return self._grid

    def free_fraction(self, polygon) -> float:
        """Share of the pixels whose centres lie in ``polygon`` (a shapely geometry) that are free."""
        import numpy as np
        import shapely

        xmin, ymin, xmax, ymax = polygon.bounds
        c0, r1 = self.world_to_pixel(xmin, ymin)
        c1, r0 = self.world_to_pixel(xmax, ymax)
        c0, r0 = max(c0, 0), max(r0, 0)
        c1, r1 = min(c1, self.width - 1), min(r1, self.height - 1)
        if c1 < c0 or r1 < r0:
            return 0.0
        cols, rows = np.meshgrid(np.arange(c0, c1 + 1), np.arange(r0, r1 + 1))
        xs = self.origin[0] + (cols + 0.5) * self.resolution
        ys = self.origin[1] + (self.height - 1 - rows + 0.5) * self.resolution
        inside = shapely.contains_xy(polygon, xs, ys)
        if not inside.any():
            return 0.0
        return float((self.grid()[r0 : r1 + 1, c0 : c1 + 1][inside] == 0).mean())

    def known_bounds(self) -> tuple[float, float, float, float] | None:
        """Bounding box (metres) of the pixels that are not unknown, or None for an all-unknown map."""
        import numpy as np

        known = self.grid() != 1
        rows = np.flatnonzero(known.any(axis=1))
        cols = np.flatnonzero(known.any(axis=0))
        if not len(rows):
            return None
        x0 = self.origin[0] + cols[0] * self.resolution
        x1 = self.origin[0] + (cols[-1] + 1) * self.resolution
        y0 = self.origin[1] + (self.height - 1 - rows[-1]) * self.resolution
        y1 = self.origin[1] + (self.height - rows[0]) * self.resolution
        return (float(x0), float(y0), float(x1), float(y1))

    def to_png(self, crop: tuple[int, int, int, int] | None = None) -> bytes:
        """The map as a PNG (free white, occupied near-black, unknown grey); ``crop`` is (col0, row0, col1, row1)."""
        c0, r0, c1, r1 = crop or (0, 0, self.width, self.height)
        grid = self.grid()[r0:r1, c0:c1]
        palette = bytes(MAP_COLOURS[0] + MAP_COLOURS[1] + MAP_COLOURS[2])
        return encode_png(c1 - c0, r1 - r0, [row.tobytes() for row in grid], palette=palette)


MAP_COLOURS = ((255, 255, 255), (214, 214, 210), (60, 60, 66))
"""Display colours of free, unknown and occupied pixels."""


def _classify(v: int, negate: bool, occupied: float, free: float) -> Occupancy:
    p = v / 255.0 if negate else (255.0 - v) / 255.0
    if p > occupied:
        return "occupied"
    if p < free:
        return "free"
    return "unknown"


# ---------------------------------------------------------------- PGM

MAP_PIXEL_LIMIT = MAP_IMAGE_LIMIT
"""Most pixels a map image may declare: checked on the header, before any pixel is decoded."""


def read_pgm(path: str | Path, field: str = "map.image") -> tuple[int, int, bytes]:
    """``(width, height, pixels)`` of a PGM file (``P5`` binary or ``P2`` plain), values scaled to 0..255."""
    data = read_bytes(path, field, limit=MAP_IMAGE_LIMIT, what="map image", error=MapError)
    return parse_pgm(data, str(path), field)


_PGM_TOKEN = re.compile(rb"\s*(?:#[^\n]*\n\s*)*(\S+)")


def _pgm_header(data: bytes, source: str, field: str) -> tuple[int, int, int]:
    """Width, height and maximum value from a PGM header, checked (Pillow's errors would not name them)."""
    if data[:2] not in (b"P5", b"P2"):
        raise MapError(field, source, "not a PGM image (expected the magic number P5 or P2)")
    pos = 2
    header = []
    for _ in range(3):
        m = _PGM_TOKEN.match(data, pos)
        if not m or not m.group(1).isdigit():
            raise MapError(field, source, "malformed PGM header (width, height and maximum value expected)")
        header.append(int(m.group(1)))
        pos = m.end()
    width, height, maxval = header
    if width <= 0 or height <= 0 or not 0 < maxval < 65536:
        raise MapError(field, source, f"bad PGM header: {width}x{height}, maximum value {maxval}")
    if width * height > MAP_PIXEL_LIMIT:
        raise MapError(field, source, f"map image too large: {width}x{height} pixels (the limit is {MAP_PIXEL_LIMIT})")
    return width, height, maxval


def _plain_problem(data: bytes, offset: int, count: int, maxval: int) -> str | None:
    """What is wrong with the pixel values of a plain (P2) PGM, if anything."""
    tokens = re.sub(rb"#[^\n]*", b" ", data[offset:]).split()
    if len(tokens) < count:
        return f"truncated PGM: {len(tokens)} of {count} pixels"
    if not all(t.isdigit() for t in tokens[:count]):
        return "plain PGM pixel values must be whole numbers"
    if any(int(t) > maxval for t in tokens[:count]):
        return f"a pixel value exceeds the maximum value {maxval}"
    return None


def parse_pgm(data: bytes, source: str = "image", field: str = "map.image") -> tuple[int, int, bytes]:
    """Parse PGM bytes with Pillow; header comments (``# ...``) are allowed between fields.

    The header is checked first, so a header declaring a huge image fails before anything is allocated.
    """
    from PIL import Image

    width, height, maxval = _pgm_header(data, source, field)
    count = width * height
    try:
        image = Image.open(BytesIO(data), formats=["PPM"])
        offset = image.tile[0][2]  # where the pixel data starts
    except (OSError, ValueError, SyntaxError, IndexError) as exc:
        raise MapError(field, source, f"malformed PGM ({exc})") from None
    if data[:2] == b"P5" and len(data) - offset < count * (1 if maxval < 256 else 2):
        got = (len(data) - offset) // (1 if maxval < 256 else 2)
        raise MapError(field, source, f"truncated PGM: {got} of {count} pixels")
    if data[:2] == b"P2" and count > (len(data) - offset + 1) // 2:  # each value takes a digit and a space
        raise MapError(field, source, _plain_problem(data, offset, count, maxval) or "truncated PGM")
    try:
        image.load()
    except (OSError, ValueError, SyntaxError) as exc:
        problem = _plain_problem(data, offset, count, maxval) if data[:2] == b"P2" else None
        raise MapError(field, source, problem or f"malformed PGM pixel data ({exc})") from None
    if image.mode == "L":
        return width, height, image.tobytes()
    import numpy as np  # 16-bit images: Pillow scales them to 0..65535

    wide = np.asarray(image, dtype=np.float64)
    return width, height, np.rint(wide * 255 / 65535).astype(np.uint8).tobytes()


# ---------------------------------------------------------------- YAML


_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


def _scalar(text: str) -> Any:
    text = text.strip()
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "'\"":
        return text[1:-1]
    if _NUMBER.fullmatch(text):
        return float(text) if any(c in text for c in ".eE") else int(text)
    if text in ("true", "True"):
        return True
    if text in ("false", "False"):
        return False
    return text


def parse_map_yaml(text: str, source: str = "map.yaml") -> dict[str, Any]:
    """The ``key: value`` pairs of a map_server YAML file (the subset ``map_saver`` writes)."""
    result: dict[str, Any] = {}
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.split(" #")[0].strip() if not line.lstrip().startswith("#") else ""
        if not stripped:
            continue
        key, sep, value = stripped.partition(":")
        if not sep or not key.strip() or line[:1].isspace():
            raise MapError(f"{source}:{number}", line.strip(), "expected one 'key: value' per line")
        value = value.strip()
        if value.startswith("["):
            if not value.endswith("]"):
                raise MapError(f"{source}:{number}", value, "a list must open and close on one line")
            inner = value[1:-1].strip()
            result[key.strip()] = [_scalar(v) for v in inner.split(",")] if inner else []
        else:
            result[key.strip()] = _scalar(value)
    return result


def _number(data: dict, key: str, source: str, default: float | None = None) -> float:
    value = data.get(key, default)
    if value is None:
        raise MapError(f"{source}.{key}", None, "missing field")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise MapError(f"{source}.{key}", value, "must be a number")
    return float(value)


def load_map(yaml_path: str | Path) -> OccupancyMap:
    """A map from its YAML file; the image path in it is relative to the YAML file."""
    p = Path(yaml_path)
    text = read_text(p, "map", limit=MAP_YAML_LIMIT, what="map file", error=MapError)
    data = parse_map_yaml(text, p.name)
    image = data.get("image")
    if not isinstance(image, str) or not image:
        raise MapError(f"{p.name}.image", image, "missing image file name")
    resolution = _number(data, "resolution", p.name)
    origin = data.get("origin", [0.0, 0.0, 0.0])
    if (not isinstance(origin, list) or len(origin) != 3
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in origin)):
        raise MapError(f"{p.name}.origin", origin, "must be a list [x, y, yaw] of numbers")
    negate = _number(data, "negate", p.name, 0)
    if negate not in (0, 1):
        raise MapError(f"{p.name}.negate", negate, "must be 0 or 1")
    return _make_map(
        p.parent / image, resolution, tuple(float(v) for v in origin), field=f"{p.name}.image",
        negate=bool(negate), occupied=_number(data, "occupied_thresh", p.name, 0.65),
        free=_number(data, "free_thresh", p.name, 0.196),
    )


def map_from_ref(ref, base_dir: str | Path | None = None) -> OccupancyMap:
    """The map a case's ``map`` field (:class:`~tabula.model.case.MapRef`) refers to; its image is relative to ``base_dir``."""
    path = Path(ref.image)
    if not path.is_absolute() and base_dir is not None:
        path = Path(base_dir) / path
    return _make_map(path, ref.resolution, tuple(ref.origin), field="map.image")


def _make_map(path: Path, resolution: float, origin: tuple, field: str, negate: bool = False,
              occupied: float = 0.65, free: float = 0.196) -> OccupancyMap:
    if resolution <= 0:
        raise MapError(field.replace(".image", ".resolution"), resolution, "must be > 0")
    if origin[2] != 0:
        raise MapError(field.replace(".image", ".origin"), list(origin),
                       "rotated maps (yaw other than 0) are not supported")
    if not 0 <= free < occupied <= 1:
        raise MapError(field.replace(".image", ".free_thresh"), free,
                       "thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1")
    width, height, pixels = read_pgm(path, field)
    return OccupancyMap(width=width, height=height, pixels=pixels, resolution=resolution, origin=origin,  # type: ignore[arg-type]
                        negate=negate, occupied_thresh=occupied, free_thresh=free, image=str(path))


# ---------------------------------------------------------------- PNG


def encode_png(width: int, height: int, rows: list[bytes], *, channels: int = 1, palette: bytes | None = None) -> bytes:
    """A PNG of ``rows`` (top first): 8-bit grey (``channels=1``), RGB (3) or RGBA (4), or palette indices.

    Encoded by Pillow; deterministic: the same pixels give the same bytes (no timestamps, fixed settings).
    """
    from PIL import Image

    if len(rows) != height:
        raise ValueError(f"{len(rows)} rows for height {height}")
    row_bytes = width * (1 if palette is not None else channels)
    for row in rows:
        if len(row) != row_bytes:
            raise ValueError(f"row of {len(row)} bytes, expected {row_bytes}")
    mode = "P" if palette is not None else {1: "L", 3: "RGB", 4: "RGBA"}[channels]
    image = Image.frombytes(mode, (width, height), b"".join(rows))
    if palette is not None:
        image.putpalette(palette, "RGB")
    out = BytesIO()
    image.save(out, "PNG", compress_level=9)
    return out.getvalue()


def write_bytes_atomic(data: bytes, output: str | Path) -> None:
    """Write ``data`` to ``output`` whole or not at all (see :func:`tabula.files.write_bytes_atomic`)."""
    _write_bytes_atomic(data, output, "output")
