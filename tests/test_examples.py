"""The paper's four scenarios on real maps (examples/*.json), end to end: map, geometry, language, synthesis.

Each example draws its regions as polygons on the free space of a ROS map and its sketches as
polylines; the tests check the polylines give the intended region sequences and that synthesis
(with the real language front end) builds the program the paper describes.
"""

from __future__ import annotations

import json

import pytest
from conftest import EXAMPLES_DIR

from tabula.model import ActionCall, GroundAction, PolylineSketch, Speech
from tabula.model.load import load_case
from tabula.model.program import START
from tabula.program.render import render_text
from tabula.session import Session
from tabula.sketch.geometry import polyline_regions, region_polygons, validate_case_geometry

SCENARIOS = {
    "groceries": ("map_small.pgm", [["home base", "garage", "kitchen", "garage"]]),
    "spill": ("store.pgm", [
        ["cashiers", "aisle_2", "meat_section", "beverages_section"],
        ["beverages_section", "beverages_section"],
        ["beverages_section", "cashiers"],
    ]),
    "hospital": ("map_small.pgm", [["lobby", "entrance"], ["entrance", "visitor center", "entrance"]]),
    "tidy": ("map_small.pgm", [["home base", "bedroom", "kitchen", "hallway", "living room", "bedroom"]]),
}

APPROACH = ActionCall(action="when_approach")


def hear(text: str) -> ActionCall:
    return ActionCall(action="say", args=(Speech(text=text),))


def act(name: str, *args) -> GroundAction:
    return GroundAction(action=name, args=tuple(Speech(text=a[1:]) if a.startswith("=") else a for a in args))


def load(name: str):
    return load_case(EXAMPLES_DIR / f"{name}.json")


def program_of(name: str):
    session = Session.from_case(load(name))
    assert session.failed is None, session.failed and session.failed.result.reason
    return session, session.program


def visits(program, part_index: int) -> list[tuple[str, tuple[GroundAction, ...]]]:
    part = program.recordings[part_index]
    return [(program.state(v).location, program.state(v).actions) for v in part.visits]


# ---------------------------------------------------------------- maps and sketches


@pytest.mark.parametrize("name", SCENARIOS)
def test_example_sits_on_its_map(name):
    case = load(name)
    occupancy = validate_case_geometry(case, EXAMPLES_DIR)  # polygons valid, disjoint, on the map
    assert occupancy is not None and occupancy.image.endswith(SCENARIOS[name][0])
    polygons = region_polygons(case.world)
    assert list(polygons) == list(case.world.region_names), "every region is drawn"
    for region, polygon in polygons.items():
        assert occupancy.free_fraction(polygon) >= 0.85, f"{region} is drawn on the map's free space"


@pytest.mark.parametrize("name", SCENARIOS)
def test_polylines_give_the_intended_region_sequences(name):
    case = load(name)
    occupancy = validate_case_geometry(case, EXAMPLES_DIR)
    assert all(isinstance(r.sketch, PolylineSketch) for r in case.recordings)
    got = [list(polyline_regions(r.sketch.points, case.world, bounds=occupancy)) for r in case.recordings]
    assert got == SCENARIOS[name][1]


@pytest.mark.parametrize("name", SCENARIOS)
def test_utterances_are_the_papers(name):
    utterances = [r.utterance for r in load(name).recordings]
    expected = {
        "groceries": ["When I arrive, bring in the groceries."],
        "spill": ["", 'When someone approaches the aisle, say, "Please avoid the spill in this area. '
                      'It will be cleaned shortly."', 'When I say "go home"'],
        "hospital": ['Tell people the directions to the visitor center. Say, "would you like me to escort you there?"',
                     'If they say "yes"'],
        "tidy": ["Put the toys in the chest."],
    }[name]
    assert utterances == expected


def test_spill_route_goes_around_the_spill():
    case = load("spill")
    spill = region_polygons(case.world)["spill"]
    from shapely.geometry import LineString

    for rec in case.recordings:
        line = LineString(rec.sketch.points) if len(rec.sketch.points) > 1 else None
        assert line is not None and not line.intersects(spill.buffer(-1e-6))
    # the straight way from where the sketch enters the beverages section to where it stops would cross it
    first = case.recordings[0].sketch.points
    assert first[8] == (9.9, -1.9)
    assert LineString([first[8], first[-1]]).intersects(spill)
    assert case.world.region("spill").avoid


# ---------------------------------------------------------------- the programs


def test_groceries_when_i_arrive_bring_in_the_groceries():
    _, program = program_of("groceries")
    (part,) = program.recordings
    assert part.trigger == APPROACH, "waits for the person to arrive"
    assert visits(program, 0) == [
        ("groceries", (act("grab", "groceries"),)),
        ("cabinets", (act("put", "groceries", "cabinets"),)),
    ]
    assert part.loop_to == part.visits[0], "garage -> kitchen is a loop"


def test_spill_go_to_the_aisle_warn_whoever_approaches_go_home_on_command():
    session, program = program_of("spill")
    main, warn, home = program.recordings
    assert main.trigger is None and [loc for loc, _ in visits(program, 0)] == [
        "aisle_2", "meat_section", "beverages_section"]
    assert all(states == () for _, states in visits(program, 0))
    aisle = main.visits[-1]
    assert warn.kind == "branch" and warn.source == aisle and warn.trigger == APPROACH
    assert visits(program, 1) == [
        ("beverages_section", (act("say", "=Please avoid the spill in this area. It will be cleaned shortly"),))]
    assert warn.returns_to == aisle, "after the warning the robot waits in the aisle again"
    assert home.kind == "branch" and home.trigger == hear("go home") and home.source == aisle
    assert visits(program, 2) == [("cashiers", ())]
    assert all(s.location != "spill" for s in program.states), "never at(spill)"
    assert session.world.region("spill").avoid, "the avoid region stays in the world for verification"


def test_hospital_offer_to_escort_escort_on_yes_and_return():
    _, program = program_of("hospital")
    offer, escort = program.recordings
    assert visits(program, 0) == [("person", (
        act("tell", "person", "directions to the visitor center"),
        act("say", "=would you like me to escort you there")))], "the hospital's tell names the person told"
    (person,) = offer.visits
    assert escort.source == person and escort.trigger == hear("yes")
    assert visits(program, 1) == [("visitor center", ())]
    assert escort.rejoins == person, "coming back to the entrance rejoins the waiting state"


def test_tidy_loop_over_three_rooms_putting_toys_in_the_chest():
    session, program = program_of("tidy")
    (part,) = program.recordings
    assert visits(program, 0) == [
        ("bedroom", (act("grab", "toy"),)),
        ("kitchen", ()),
        ("hallway", ()),
        ("chest", (act("put", "toy", "chest"),)),
    ]
    assert part.loop_to == part.visits[0], "the robot keeps going round the rooms"
    assert session.world.container_of("toy") == "bedroom", "the synthesizer placed the toy it grabs"
    assert not load("tidy").world.__contains__("toy")


EXPECTED_TEXT = {
    "groceries": """\
main program (recording 0: "When I arrive, bring in the groceries.")
  on approach: go to groceries
  1. at groceries: grab(groceries) (inferred)
  2. at cabinets: put(groceries, cabinets)
  then, on approach: repeat from groceries
""",
    "spill": """\
main program (recording 0: "")
  then: go to aisle_2
  1. at aisle_2: (nothing)
  2. at meat_section: (nothing)
  3. at beverages_section: (nothing)
  then wait for a branch below
branch 1 from beverages_section (recording 1: "When someone approaches the aisle, say, \\"Please avoid the spill \
in this area. It will be cleaned shortly.\\"")
  on approach: go to beverages_section
  1. at beverages_section: say("Please avoid the spill in this area. It will be cleaned shortly")
  then continue at beverages_section (recording 0)
branch 2 from beverages_section (recording 2: "When I say \\"go home\\"")
  on hear "go home": go to cashiers
  1. at cashiers: (nothing)
  then stop
""",
    "tidy": """\
main program (recording 0: "Put the toys in the chest.")
  then: go to bedroom
  1. at bedroom: grab(toy) (created)
  2. at kitchen: (nothing)
  3. at hallway: (nothing)
  4. at chest: put(toy, chest)
  then repeat from bedroom
""",
}


@pytest.mark.parametrize("name", sorted(EXPECTED_TEXT))
def test_synthesize_prints_the_program(name, run_cli):
    result = run_cli("synthesize", EXAMPLES_DIR / f"{name}.json", "--format", "text")
    assert result.code == 0
    assert "\n".join(result.out) + "\n" == EXPECTED_TEXT[name]
    _, program = program_of(name)
    assert render_text(program) == EXPECTED_TEXT[name]


@pytest.mark.parametrize("name", SCENARIOS)
def test_examples_validate_with_the_cli(name, run_cli):
    result = run_cli("validate", EXAMPLES_DIR / f"{name}.json")
    assert result.code == 0 and result.out[0].endswith(f"{len(load(name).recordings)} recording"
                                                       + ("" if len(load(name).recordings) == 1 else "s"))


def test_examples_reference_their_maps_relative_to_the_case():
    for name, (image, _) in SCENARIOS.items():
        data = json.loads((EXAMPLES_DIR / f"{name}.json").read_text(encoding="utf-8"))
        assert data["map"]["image"] == f"maps/{image}"
        assert (EXAMPLES_DIR / data["map"]["image"]).is_file()
        assert data["map"]["resolution"] == 0.05
    assert START == "start"
