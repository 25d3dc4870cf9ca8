"""Pictures of cases and programs, as SVG and PNG.

A case picture is first built as a small scene (:mod:`.scene`: rectangles, polygons, polylines,
circles, text, one raster image) by :func:`case_scene` (:mod:`.case`), then written as SVG
(:mod:`.svg`) or rasterised to PNG with Pillow (:mod:`.raster`). Both come from the same scene and
the same text measurements (:mod:`.text`), so they show the same thing; both are deterministic.
:func:`program_picture` (:mod:`.automaton`) draws the program automaton with graphviz.

This layer draws what it is given: synthesis results come in as :class:`CaseResults`.
"""

from __future__ import annotations

from tabula.model.case import Case
from tabula.picture.automaton import RenderError, program_picture
from tabula.picture.case import case_scene
from tabula.picture.raster import scene_to_png
from tabula.picture.results import CaseResults, RecordingResult
from tabula.picture.scene import Circle, Colour, Poly, Raster, Rect, Scene, Text
from tabula.picture.svg import scene_to_svg
from tabula.picture.text import text_width, wrap
from tabula.sketch.maps import OccupancyMap

__all__ = [
    "RenderError", "Scene", "Rect", "Poly", "Circle", "Text", "Raster", "Colour", "CaseResults", "RecordingResult",
    "text_width", "wrap", "scene_to_svg", "scene_to_png", "case_scene", "case_picture", "program_picture",
]


def case_picture(case: Case, occupancy: OccupancyMap | None = None, results: CaseResults | None = None,
                 fmt: str = "svg") -> str | bytes:
    """A case's picture as SVG text or PNG bytes."""
    scene = case_scene(case, occupancy, results)
    return scene_to_svg(scene) if fmt == "svg" else scene_to_png(scene)
