"""Map geometry: region polygons and their validation, polyline sketches -> region sequences.

The world used by most tests is a row of 2 m squares with 1 m of unlabelled floor between them::

    y=2  +----+    +----+    +----+
         | a  |    | b  |    | c  |
    y=0  +----+    +----+    +----+
         0    2    3    5    6    8   (x, metres)
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Point, Polygon

from tabula.errors import SketchError, WorldError
from tabula.model import Region, World
from tabula.sketch.geometry import (
    LOOP_CLOSE_DISTANCE, MIN_LOOP_LENGTH, MIN_VISIT_LENGTH, polyline_regions, region_polygons, sketch_passes,
    validate_world,
)


def square(x: float, y: float, size: float = 2.0) -> tuple[tuple[float, float], ...]:
    return ((x, y), (x + size, y), (x + size, y + size), (x, y + size))


def row_world(*extra: Region) -> World:
    return World(regions=(
        Region(name="a", polygon=square(0, 0)),
        Region(name="b", polygon=square(3, 0)),
        Region(name="c", polygon=square(6, 0)),
        *extra,
    ))


ROW = row_world()
MAP = (-1.0, -1.0, 9.0, 3.0)


def regions(points, world: World = ROW, **kw) -> tuple[str, ...]:
    return polyline_regions(points, world, field="recordings[0].sketch", **kw)


# ---------------------------------------------------------------- crossing and dwelling


def test_crossing_regions_in_order():
    assert regions([(1, 1), (4, 1), (7, 1)]) == ("a", "b", "c")


def test_crossing_back_revisits():
    assert regions([(1, 1), (7, 1), (4, 1.5)]) == ("a", "b", "c", "b")


def test_points_in_no_region_are_ignored():
    # starts on the unlabelled floor between a and b, wanders below the row, ends between b and c
    assert regions([(2.5, 1), (2.5, -0.5), (4, -0.5), (4, 1), (5.5, 1)]) == ("b",)


def test_dwelling_in_a_region_is_one_visit():
    wiggle = [(1 + 0.05 * math.cos(k), 1 + 0.05 * math.sin(k)) for k in range(40)]
    assert regions([*wiggle, (4, 1)]) == ("a", "b")


def test_leaving_into_free_space_and_coming_back_is_one_visit():
    # a -> floor -> a again -> b: the two passes through a are merged
    assert regions([(1, 1), (2.6, 1), (1, 1.2), (4, 1.2)]) == ("a", "b")


def test_loop_through_two_regions_comes_back_as_a_revisit():
    assert regions([(1, 1), (4, 1), (7, 1), (4, 0.5)]) == ("a", "b", "c", "b")


def test_first_visit_is_the_start_even_if_short():
    # the first point lies 0.1 m inside a: that pass counts (where the finger went down)
    assert regions([(1.9, 1), (4, 1)]) == ("a", "b")


def test_last_visit_counts_even_if_short():
    # the finger lifts 0.1 m inside c
    assert regions([(1, 1), (6.1, 1)]) == ("a", "b", "c")


def test_start_outside_every_region_starts_at_the_first_region_entered():
    assert regions([(2.5, 1), (4, 1), (7, 1)]) == ("b", "c")


def test_shared_edges_are_crossed_like_any_other():
    world = World(regions=(Region(name="left", polygon=square(0, 0)), Region(name="right", polygon=square(2, 0))))
    assert regions([(1, 1), (3, 1)], world) == ("left", "right")


# ---------------------------------------------------------------- corner clips


def _clip_through_corner_of_b(inside: float) -> list[tuple[float, float]]:
    """a -> c along a line that cuts b's lower-left corner for ``inside`` metres."""
    # a 45° line through b's corner (3, 0): the chord inside b is d * sqrt(2) where d is how far it is shifted in
    d = inside / math.sqrt(2)
    start, end = (1.0, 1.0), (7.0, 1.0)
    corner = (3.0 + d, 0.0)  # the line passes through (3 + d, 0) and (3, d)
    return [start, (corner[0] - 1.5, 1.5), (3 + d + 0.5, -0.5), (5.5, -0.5), end]


def test_short_clip_through_a_corner_is_not_a_visit():
    pts = _clip_through_corner_of_b(MIN_VISIT_LENGTH - 0.05)
    passes = [p for p in sketch_passes(pts, region_polygons(ROW)) if p.region == "b"]
    assert passes and 0 < passes[0].length < MIN_VISIT_LENGTH, "the line does clip b"
    assert regions(pts) == ("a", "c")


def test_longer_clip_through_a_corner_is_a_visit():
    pts = _clip_through_corner_of_b(MIN_VISIT_LENGTH + 0.05)
    assert regions(pts) == ("a", "b", "c")


def test_touching_a_corner_is_not_a_visit():
    assert regions([(1, 1), (3, 0), (5.5, -0.5), (7, 1)]) == ("a", "c")


def test_running_along_an_edge_is_not_a_visit():
    # along b's bottom edge (y = 0), never inside it
    assert regions([(1, 0), (5.5, 0), (7, 1)]) == ("a", "c")


def test_a_clip_between_two_visits_of_the_same_region_does_not_split_it():
    # a -> short clip of b's corner -> back into a: one visit of a
    d = 0.1 / math.sqrt(2)
    pts = [(1, 1.8), (3 + d - 1.5, 1.5), (3 + d + 0.5, -0.5), (1.5, -0.3), (1, 0.5)]
    assert LineString(pts).is_simple
    assert regions(pts) == ("a",)


# ---------------------------------------------------------------- self-loops


def test_closed_curl_in_one_region_is_a_self_loop():
    curl = [(1 + 0.6 * math.cos(t), 1 + 0.6 * math.sin(t)) for t in (2 * math.pi * k / 12 for k in range(13))]
    assert regions(curl) == ("a", "a")


def test_open_curve_in_one_region_is_not_a_loop():
    assert regions([(0.2, 0.2), (1.8, 0.2), (1.8, 1.8)]) == ("a",)


def test_self_crossing_line_in_one_region_is_a_self_loop():
    assert regions([(0.2, 0.2), (1.8, 1.8), (1.8, 0.2), (0.2, 1.8)]) == ("a", "a")


def test_tiny_closed_scribble_is_not_a_loop():
    # closed, but shorter than MIN_LOOP_LENGTH
    scribble = [(1, 1), (1.2, 1), (1.2, 1.2), (1, 1)]
    assert LineString(scribble).length < MIN_LOOP_LENGTH
    assert regions(scribble) == ("a",)


def test_loop_that_leaves_the_region_into_free_space_is_a_self_loop():
    # out of a onto the floor and back, ending where it started
    assert regions([(1, 1), (2.6, 1.5), (2.6, 0.5), (1, 1 + LOOP_CLOSE_DISTANCE / 2)]) == ("a", "a")


def test_single_point_is_just_the_start():
    assert regions([(4, 1)]) == ("b",)


# ---------------------------------------------------------------- leaving the map, bad sketches


def test_point_off_the_map_is_an_error_naming_the_point():
    with pytest.raises(SketchError) as err:
        regions([(1, 1), (4, 1), (9.5, 1)], bounds=MAP)
    assert err.value.field == "recordings[0].sketch.polyline[2]"
    assert err.value.value == [9.5, 1.0]
    assert "off the map" in err.value.message


def test_points_on_the_map_edge_are_on_the_map():
    assert regions([(1, 1), (9.0, 1.0)], bounds=MAP) == ("a", "b", "c")


def test_bounds_can_be_a_map(tmp_path):
    from tabula.sketch.maps import OccupancyMap

    grid = OccupancyMap(width=10, height=4, pixels=bytes([254]) * 40, resolution=1.0, origin=(-1.0, -1.0, 0.0))
    with pytest.raises(SketchError, match="off the map"):
        regions([(1, 1), (1, 3.5)], bounds=grid)


def test_sketch_that_enters_no_region_is_an_error():
    with pytest.raises(SketchError) as err:
        regions([(2.2, 1), (2.8, 1)])
    assert err.value.field == "recordings[0].sketch.polyline"
    assert "enters no region" in err.value.message


def test_non_finite_point_is_an_error():
    with pytest.raises(SketchError) as err:
        regions([(1, 1), (math.nan, 1)])
    assert err.value.field == "recordings[0].sketch.polyline[1]"


def test_polyline_needs_polygons():
    with pytest.raises(SketchError, match="no region of the world has one"):
        regions([(1, 1)], World(regions=(Region(name="a"), Region(name="b"))))


def test_regions_without_polygons_are_never_entered():
    world = row_world(Region(name="attic"))
    assert regions([(1, 1), (7, 1)], world) == ("a", "b", "c")


# ---------------------------------------------------------------- avoid regions


SPILL = Region(name="spill", avoid=True, polygon=((3.5, 0.5), (4.5, 0.5), (4.5, 1.5), (3.5, 1.5)))


def test_skirting_an_avoid_region_is_fine_and_it_is_never_in_the_sequence():
    world = row_world(SPILL)
    assert regions([(1, 1), (3.2, 1.8), (4.8, 1.8), (7, 1)], world) == ("a", "b", "c")


def test_crossing_an_avoid_region_is_an_error_naming_the_point_before_it():
    world = row_world(SPILL)
    with pytest.raises(SketchError) as err:
        regions([(1, 1), (2.5, 1), (7, 1)], world)
    assert err.value.field == "recordings[0].sketch.polyline[1]"
    assert err.value.value == [2.5, 1.0]
    assert "'spill'" in err.value.message and "between points 1 and 2" in err.value.message


def test_a_sketch_starting_inside_an_avoid_region_is_an_error():
    world = row_world(SPILL)
    with pytest.raises(SketchError) as err:
        regions([(4, 1), (7, 1)], world)
    assert err.value.field == "recordings[0].sketch.polyline[0]"
    assert "point 0 lies inside" in err.value.message


def test_touching_an_avoid_region_outline_is_allowed():
    world = row_world(SPILL)
    assert regions([(1, 1), (3.5, 1.6), (3.5, 1.0), (3.3, 0.3), (7, 0.3)], world) == ("a", "b", "c")


def test_avoid_region_stays_in_the_world():
    world = row_world(SPILL)
    assert world.region("spill").avoid and "spill" in region_polygons(world)


# ---------------------------------------------------------------- validating regions


def test_overlapping_regions_are_rejected_naming_both():
    world = row_world(Region(name="d", polygon=square(1, 1)))
    with pytest.raises(WorldError) as err:
        validate_world(world)
    assert err.value.field == "world.regions[3].polygon"
    assert err.value.value == "d"
    assert "overlaps region 'a'" in err.value.message


def test_regions_sharing_an_edge_do_not_overlap():
    validate_world(World(regions=(Region(name="l", polygon=square(0, 0)), Region(name="r", polygon=square(2, 0)))))


def test_avoid_regions_may_lie_on_top_of_other_regions():
    validate_world(row_world(SPILL))  # the spill lies inside b


def test_self_crossing_outline_is_invalid():
    bowtie = Region(name="bowtie", polygon=((0, 0), (2, 2), (2, 0), (0, 2)))
    with pytest.raises(WorldError) as err:
        validate_world(World(regions=(bowtie,)))
    assert err.value.value == "bowtie" and "invalid polygon" in err.value.message


@pytest.mark.parametrize("polygon, message", [
    (((0, 0), (1, 0), (0, 0)), "at least 3 distinct corners"),
    (((0, 0), (1, 0), (2, 0)), "empty polygon"),
    (((0, 0), (0.05, 0), (0.05, 0.05), (0, 0.05)), "empty polygon"),
])
def test_empty_polygons_are_rejected(polygon, message):
    with pytest.raises(WorldError) as err:
        validate_world(World(regions=(Region(name="flat", polygon=polygon),)))
    assert err.value.field == "world.regions[0].polygon" and err.value.value == "flat"
    assert message in err.value.message


def test_region_outside_the_map_is_rejected():
    with pytest.raises(WorldError) as err:
        validate_world(row_world(), bounds=(-1.0, -1.0, 7.5, 3.0))
    assert err.value.value == "c" and err.value.field == "world.regions[2].polygon"
    assert "outside the map" in err.value.message


def test_polyline_regions_validates_the_world_first():
    world = row_world(Region(name="d", polygon=square(1, 1)))
    with pytest.raises(WorldError, match="overlaps"):
        regions([(1, 1)], world)


# ---------------------------------------------------------------- properties


# Points in tenths of a millimetre: a finger sketch has no sub-nanometre precision, and denormal
# coordinates (1e-287) make "along an edge" and "just inside" differ only by rounding.
_COORD_X = st.floats(-0.5, 8.5).map(lambda v: round(v, 4))
_COORD_Y = st.floats(-0.5, 2.5).map(lambda v: round(v, 4))


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(_COORD_X, _COORD_Y), min_size=1, max_size=12))
def test_sequences_are_regions_the_line_really_enters(points):
    try:
        seq = regions(points)
    except SketchError as exc:
        assert "enters no region" in exc.message
        line = LineString(points) if len(set(points)) > 1 else Point(points[0])
        for r in ROW.regions:  # only the interior counts: running along an edge is not being inside
            inside = line.intersection(Polygon(r.polygon)).difference(Polygon(r.polygon).boundary)
            assert inside.length < MIN_VISIT_LENGTH
        return
    polygons = {r.name: Polygon(r.polygon) for r in ROW.regions}
    assert seq
    loop = len(seq) == 2 and seq[0] == seq[1]
    assert loop or all(x != y for x, y in zip(seq, seq[1:])), "consecutive repeats are merged"
    line = LineString(points) if len(set(points)) > 1 else Point(points[0])
    for name in seq:
        assert line.intersects(polygons[name])
    first = next((n for n, p in polygons.items() if p.covers(Point(points[0]))), None)
    if first is not None:
        assert seq[0] == first, "a sketch starting in a region starts there"


# ---------------------------------------------------------------- through a session


def _polyline_case(points, extra=()):
    from tabula.model import Case, Recording
    from tabula.model.case import PolylineSketch
    from tabula.model.load import load_domain

    world = World(regions=(
        Region(name="home base", polygon=square(0, 0)),
        Region(name="garage", polygon=square(3, 0), objects=()),
        Region(name="kitchen", polygon=square(6, 0)),
        *extra,
    ))
    return Case(domain=load_domain("home"), world=world,
                recordings=(Recording(utterance="say hello", sketch=PolylineSketch(points=tuple(points))),))


def test_session_synthesizes_polyline_sketches():
    from reference_hints import REFERENCE_HINTS

    from tabula.session import Session

    case = _polyline_case([(1, 1), (4, 1), (7, 1), (4, 1.5)])
    session = Session.from_case(case, hints=lambda u, d, w: REFERENCE_HINTS[u])
    (outcome,) = session.outcomes
    assert outcome.waypoints.start == "home base"
    assert outcome.waypoints.drawn == ("garage", "kitchen", "garage")
    assert outcome.waypoints.points == ("garage", "kitchen", "garage", "kitchen"), "the revisit is a loop"
    assert outcome.ok


def test_session_reports_a_sketch_through_an_avoid_region_by_point():
    from reference_hints import REFERENCE_HINTS

    from tabula.session import Session

    case = _polyline_case([(1, 1), (2.5, 1), (7, 1)], extra=(SPILL,))
    with pytest.raises(SketchError) as err:
        Session.from_case(case, hints=lambda u, d, w: REFERENCE_HINTS[u])
    assert err.value.field == "recordings[0].sketch.polyline[1]" and "'spill'" in err.value.message
