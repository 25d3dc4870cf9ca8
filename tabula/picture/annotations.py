"""Labels on the map: region names and objects, the program's numbered steps, the scale bar.

Each is placed by a :class:`~tabula.picture.labels.LabelPlacer` as one box: inside the map's frame,
clear of the sketch lines and of the labels placed before it, inside its region where it fits.
"""

from __future__ import annotations

import shapely

from tabula.model.case import Case
from tabula.model.world import World
from tabula.picture.labels import Box, LabelPlacer
from tabula.picture.layout import AVOID_COLOUR, INK, MUTED, RECORDING_COLOURS, WHITE, Frame, darker
from tabula.picture.scene import Circle, Item, Poly, Text
from tabula.picture.steps import Step, actions_text, objects_text, short
from tabula.picture.text import text_extent, text_width

__all__ = ["region_labels", "step_marks", "scale_bar", "PAD"]

PAD = 3.0  # room for the white halo around text
SIZE = 2  # text size of map labels
LINE = 20.0  # baseline to baseline
RADIUS = 11.0  # step circles


def _lines_box(texts: list[tuple[str, bool]]) -> tuple[float, float]:
    """Width and height of a block of centred lines (text, bold) with their halo."""
    up, down = text_extent(SIZE)
    width = max(text_width(t, SIZE, bold) for t, bold in texts)
    return width + 2 * PAD, up + down + LINE * (len(texts) - 1) + 2 * PAD


def _avoid_label(name: str, polygon, placer: LabelPlacer) -> Item:
    """"spill (avoid)" just above its region, else nearby; it may lie over the region itself."""
    text = f"{name} (avoid)"
    w, h = _lines_box([(text, True)])
    x0, y0, x1, _ = polygon.bounds
    box = placer.place(w, h, ((x0 + x1) / 2, y0 - h / 2 - 2), use_zones=False)
    return Text(box.cx, box.y0 + PAD + text_extent(SIZE)[0], text, size=SIZE, bold=True, fill=AVOID_COLOUR,
                anchor="middle", halo=WHITE, cls="region-label region-avoid", attrs=(("data-region", name),))


def _region_label(name: str, objects: str, anchor, polygon, placer: LabelPlacer) -> tuple[list[Item], Box]:
    lines = [(name, True)] + ([(objects, False)] if objects else [])
    w, h = _lines_box(lines)
    box = placer.place(w, h, anchor, within=polygon)
    baseline = box.y0 + PAD + text_extent(SIZE)[0]
    attrs = (("data-region", name),)
    items: list[Item] = [Text(box.cx, baseline, name, size=SIZE, bold=True, fill=INK, anchor="middle", halo=WHITE,
                              cls="region-label", attrs=attrs)]
    if objects:
        items.append(Text(box.cx, baseline + LINE, objects, size=SIZE, fill=MUTED, anchor="middle", halo=WHITE,
                          cls="region-objects", attrs=attrs))
    return items, box


def region_labels(case: Case, world: World, polygons: dict, anchors: dict,
                  placer: LabelPlacer) -> tuple[list[Item], dict[str, Box]]:
    """Every region's label (avoid regions first), and the box each ordinary region's label took."""
    items: list[Item] = []
    boxes: dict[str, Box] = {}
    for region in case.world.regions:
        if region.avoid and region.name in anchors:
            items.append(_avoid_label(region.name, polygons[region.name], placer))
    for region in case.world.regions:
        if region.avoid or region.name not in anchors:
            continue
        current = world.region(region.name) if world.is_region(region.name) else region
        objects = objects_text(current.objects) if current.objects else ""
        drawn, boxes[region.name] = _region_label(region.name, objects, anchors[region.name],
                                                  polygons[region.name], placer)
        items.extend(drawn)
    return items, boxes


def _caption(step: Step, region: str) -> str:
    caption = short(actions_text(step), 30)
    return short(f"{step.location}: {caption}", 34) if caption and step.location != region else caption


def _step_mark(step: Step, caption: str, box: Box) -> list[Item]:
    colour = RECORDING_COLOURS[step.recording % len(RECORDING_COLOURS)]
    cx, cy = box.x0 + PAD + RADIUS, box.cy
    attrs = (("data-step", str(step.number)), ("data-location", step.location),
             ("data-recording", str(step.recording)))
    items: list[Item] = [
        Circle(cx, cy, RADIUS, fill=colour, stroke=WHITE, stroke_width=2.5, cls="step", attrs=attrs),
        Text(cx, cy + 7, str(step.number), size=SIZE, bold=True, fill=WHITE, anchor="middle", cls="step-label",
             attrs=(("data-step", str(step.number)),)),
    ]
    if caption:
        items.append(Text(cx + RADIUS + 6, cy + 7, caption, size=SIZE, fill=darker(colour, 0.8), halo=WHITE,
                          cls="step-caption", attrs=(("data-step", str(step.number)),)))
    return items


def step_marks(steps: list[Step], world: World, polygons: dict, boxes: dict[str, Box],
               placer: LabelPlacer) -> list[Item]:
    """A numbered circle per step, with its actions, stacked under its region's label."""
    items: list[Item] = []
    below = dict(boxes)
    floor = shapely.union_all([p.buffer(1) for p in polygons.values()]) if polygons else None
    for step in steps:
        region = world.region_of(step.location) if step.location in world else step.location
        if region not in below:
            continue
        caption = _caption(step, region)
        w = 2 * RADIUS + (6 + text_width(caption, SIZE) if caption else 0) + 2 * PAD
        h = 2 * RADIUS + 2 * PAD
        prefer = (boxes[region].cx, below[region].y1 + 2 + h / 2)
        below[region] = placer.place(w, h, prefer, within=polygons.get(region), up_cost=2.5, floor=floor)
        items.extend(_step_mark(step, caption, below[region]))
    return items


def scale_bar(frame: Frame, placer: LabelPlacer) -> list[Item]:
    """A bar of a round number of metres, near the frame's lower left corner."""
    metres = next((m for m in (1, 2, 5, 10, 20, 50) if m * frame.s >= 70), 50)
    length = metres * frame.s
    label = f"{metres} m"
    w = max(length + 8, text_width(label, SIZE) + 2 * PAD)
    h = text_extent(SIZE)[0] + 2 * PAD + 14
    box = placer.place(w, h, (frame.left + 12 + w / 2, frame.top + frame.height - 12 - h / 2))
    bx, by = box.cx - length / 2, box.y1 - 5
    bar = ((bx, by), (bx + length, by))
    return [Poly(bar, closed=False, stroke=WHITE, stroke_width=8, cls="scale-halo"),
            Poly(bar, closed=False, stroke=INK, stroke_width=3, cls="scale"),
            Text(box.cx, by - 9, label, size=SIZE, fill=INK, anchor="middle", halo=WHITE, cls="scale-label")]
