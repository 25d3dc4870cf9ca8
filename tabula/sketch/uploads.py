"""Maps handed over as bytes (an upload) rather than read from files: the same checks as :func:`load_map`.

A ROS ``map_server`` map is a YAML text and a PGM image; here both arrive in memory, so nothing is read
from a path. The YAML's geometry is checked exactly as :func:`tabula.sketch.maps.load_map` checks a file
(resolution, ``[x, y, yaw]`` origin without rotation, ``negate``, thresholds) and the PGM through
:func:`tabula.sketch.maps.parse_pgm` (header checked before anything is allocated).

>>> m = map_from_bytes("image: a.pgm\\nresolution: 0.5\\norigin: [0, 0, 0]\\n", b"P5 2 1 255\\n" + bytes([254, 0]))
>>> m.bounds, m.occupancy(1, 0)
((0.0, 0.0, 1.0, 0.5), 'occupied')
"""

from __future__ import annotations

from tabula.sketch.maps import MapError, OccupancyMap, _number, parse_map_yaml, parse_pgm

__all__ = ["map_from_bytes", "map_geometry"]


def map_geometry(data: dict, source: str) -> dict:
    """The checked geometry of parsed map YAML: resolution, origin, negate and thresholds (OccupancyMap fields)."""
    resolution = _number(data, "resolution", source)
    if resolution <= 0:
        raise MapError(f"{source}.resolution", resolution, "must be > 0")
    origin = data.get("origin", [0.0, 0.0, 0.0])
    if (not isinstance(origin, list) or len(origin) != 3
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in origin)):
        raise MapError(f"{source}.origin", origin, "must be a list [x, y, yaw] of numbers")
    if origin[2] != 0:
        raise MapError(f"{source}.origin", origin, "rotated maps (yaw other than 0) are not supported")
    negate = _number(data, "negate", source, 0)
    if negate not in (0, 1):
        raise MapError(f"{source}.negate", negate, "must be 0 or 1")
    occupied = _number(data, "occupied_thresh", source, 0.65)
    free = _number(data, "free_thresh", source, 0.196)
    if not 0 <= free < occupied <= 1:
        raise MapError(f"{source}.free_thresh", free,
                       "thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1")
    return {"resolution": resolution, "origin": tuple(float(v) for v in origin), "negate": bool(negate),
            "occupied_thresh": occupied, "free_thresh": free}


def map_from_bytes(yaml_text: str, pgm: bytes, source: str = "map.yaml", image: str = "map.pgm") -> OccupancyMap:
    """An occupancy map from its YAML text and PGM bytes; ``source`` and ``image`` name them in errors."""
    geometry = map_geometry(parse_map_yaml(yaml_text, source), source)
    width, height, pixels = parse_pgm(pgm, image, f"{source}.image")
    return OccupancyMap(width=width, height=height, pixels=pixels, image=image, **geometry)
