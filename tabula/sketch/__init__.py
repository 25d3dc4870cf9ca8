"""Sketches: region sequences, loop detection and extension (and map geometry, in ``geometry``)."""

from tabula.sketch.regions import Loop, Waypoints, waypoints_from_regions, waypoints_from_sketch

__all__ = ["Loop", "Waypoints", "waypoints_from_regions", "waypoints_from_sketch"]
