"""World objects with categories, catalog merging by ``extends``, and ``tell`` to any person (issue 10).

docs/formats.md ("Object categories", "Domain files"): a case may give a world object (or a region) categories
of its domain; holes of those categories may be filled by it, it is a candidate argument of parameters of those
categories, and the parser sees it with them. ``extends`` merges a child's catalog (and actions) into its parent's.
In the store and hospital domains ``tell`` names the person told: any entity of the person category.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import REPO

from tabula.errors import WorldError
from tabula.model import ActionCall, Clause, CommandHint, GroundAction, Hints, Hole, ParamRef, Region, World, WorldObject
from tabula.model.load import load_case, load_domain, parse_case
from tabula.model.world import entities_of_category, entity_categories
from tabula.session import Session
from tabula.sketch import waypoints_from_regions
from tabula.synthesis import build_problem
from tabula.synthesis.problem import entity_key

CASES = REPO / "tests" / "cases"
MUG = CASES / "mug_in_the_dishwasher.json"
HOME = load_domain("home")


def _native(world: dict, utterance: str, sketch: list[str], domain: str = "home") -> dict:
    return {"format": "tabula-case/1", "domain": domain, "world": world,
            "recordings": [{"utterance": utterance, "sketch": sketch}]}


# ---------------------------------------------------------------- world objects with categories


def test_a_hole_picks_up_a_world_object_given_a_category(run_cli):
    result = run_cli("synthesize", MUG, "--no-feedback")
    assert result.code == 0, result.err
    assert result.out[2:4] == ["  1. at mug: grab(mug) (inferred)", "  2. at dishwasher: put(mug, dishwasher)"]


def test_without_the_categories_the_mug_is_only_a_place(run_cli, write_case):
    data = json.loads(MUG.read_text())
    for region in data["world"]["regions"]:
        for obj in region.get("objects", []) if isinstance(region, dict) else []:
            obj.pop("categories")
    result = run_cli("synthesize", write_case(data), "--no-feedback")
    assert result.code == 0 and not any("grab(mug)" in line for line in result.out), result.out


def test_the_library_reads_categories_and_synthesis_uses_them():
    case = load_case(MUG)
    assert case.world.categories_of("mug") == ("grabbable",) and case.world.categories_of("kitchen") == ()
    program = Session.from_case(case).program
    assert [s.actions for s in program.states[1:]] == [
        (GroundAction(action="grab", args=("mug",)),), (GroundAction(action="put", args=("mug", "dishwasher")),)]


def test_the_parser_sees_a_world_object_with_its_categories(run_cli):
    result = run_cli("parse", "--case", MUG, "Pick up the mug and put it in the dishwasher")
    assert result.code == 0
    assert "  command: grab(mug)" in result.out and "  command: put(mug, dishwasher)" in result.out, result.out


def test_a_world_object_is_a_candidate_argument_and_a_hole_move_target():
    world = load_case(MUG).world
    hints = Hints(clauses=(Clause(kind="command", text="grab something", commands=(
        CommandHint(alternatives=(ActionCall(action="grab", args=(Hole(category="grabbable"),)),)),)),))
    problem = build_problem(HOME, world, waypoints_from_regions(("home base", "kitchen")), hints)
    assert world.region_of("mug") == "living room" and "mug" in problem.move_targets, "a target as a hole's filler"
    grounded = {g.action for g in problem.candidates}
    assert GroundAction(action="grab", args=("mug",)) in grounded
    assert GroundAction(action="put", args=("mug", "dishwasher")) in grounded
    assert problem.matches_hint(GroundAction(action="grab", args=("mug",)), problem.hints[0])


def test_world_objects_sort_after_the_catalog_by_name():
    world = World(regions=(Region(name="kitchen", objects=(
        WorldObject(name="zebra cup", categories=("grabbable",)), WorldObject(name="apple", categories=("grabbable",)),
        WorldObject(name="car"))),))
    found = entities_of_category(HOME, world, "grabbable")
    assert found == ("groceries_cold", "groceries", "toy", "apple", "zebra cup")
    assert sorted(found, key=lambda n: entity_key(HOME, n)) == list(found), "the tie-breaking order of semantics.md"


def test_categories_add_to_a_catalog_entitys_own():
    world = World(regions=(Region(name="kitchen", objects=(WorldObject(name="countertop", categories=("grabbable",)),)),))
    assert entity_categories(HOME, world, "countertop") == ("location", "container", "wipeable", "grabbable")
    assert entities_of_category(HOME, world, "grabbable") == ("groceries_cold", "groceries", "toy"), \
        "a catalog entity keeps its catalog place"


def test_a_region_may_have_categories():
    data = _native({"regions": ["home base", {"name": "counter", "categories": ["container"]}, "garage"]},
                   "Put the toy on the counter.", ["home base", "garage", "counter"])
    data["world"]["regions"][2] = {"name": "garage", "objects": ["toy"]}
    program = Session.from_case(parse_case(data)).program
    assert GroundAction(action="put", args=("toy", "counter")) in program.states[-1].actions


@pytest.mark.parametrize("category, message", [
    ("grabable", "unknown category; known: container, grabbable, location, person, room, wipeable "
                 "(did you mean 'grabbable'?)"),
    ("edible", "unknown category; known: container, grabbable, location, person, room, wipeable"),
    ("narrative", "an abstract category (something said or told) cannot be given to a place of the world"),
    ("content", "an abstract category"),
])
def test_a_category_the_domain_lacks_is_bad_input(category, message, run_cli, write_case):
    data = _native({"regions": ["home base", {"name": "kitchen", "objects": [{"name": "mug", "categories": [category]}]}]},
                   "", ["home base", "kitchen"])
    with pytest.raises(WorldError) as info:
        parse_case(data)
    assert info.value.field == "world.regions[1].objects[0].categories[0]" and info.value.value == category
    assert message in info.value.message
    result = run_cli("validate", write_case(data))
    assert result.code == 2 and "world.regions[1].objects[0].categories[0]: " + message in result.err[0]


def test_a_region_category_is_checked_too():
    data = _native({"regions": ["home base", {"name": "den", "categories": ["rooom"]}]}, "", ["home base", "den"])
    with pytest.raises(WorldError, match=r"did you mean 'room'\?") as info:
        parse_case(data)
    assert info.value.field == "world.regions[1].categories[0]"


def test_categories_survive_world_changes_between_recordings():
    world = load_case(MUG).world.with_objects((("hallway", "kitchen"),))
    assert world.categories_of("mug") == ("grabbable",) and world.categories_of("hallway") == ()


# ---------------------------------------------------------------- extends merges the catalog


def _child(tmp_path: Path, **fields) -> Path:
    path = tmp_path / "child.json"
    path.write_text(json.dumps({"name": "child", "extends": "home", **fields}))
    return path


def test_a_child_adding_one_entity_keeps_the_parents(tmp_path: Path):
    child = load_domain(str(_child(tmp_path, catalog=[{"name": "mug", "categories": ["grabbable", "location"]}])))
    assert [e.name for e in child.catalog] == ["mug", *(e.name for e in HOME.catalog)], "the child's own first"
    assert child.entities_of("grabbable") == ("mug", "groceries_cold", "groceries", "toy")
    assert child.actions == HOME.actions and child.state == HOME.state


def test_a_child_entry_replaces_the_parents_of_the_same_name(tmp_path: Path):
    child = load_domain(str(_child(tmp_path, catalog=[{"name": "toy", "categories": ["grabbable"]}])))
    assert child.categories_of("toy") == ("grabbable",) and child.catalog[0].name == "toy"
    assert [e.name for e in child.catalog].count("toy") == 1 and len(child.catalog) == len(HOME.catalog)


def test_a_child_domain_synthesizes_with_both_catalogs(tmp_path: Path, run_cli):
    _child(tmp_path, catalog=[{"name": "mug", "categories": ["grabbable", "location"]}])
    case = tmp_path / "case.json"
    case.write_text(json.dumps(_native({"regions": ["home base", {"name": "kitchen", "objects": ["mug", "cabinets"]}]},
                                       "Put the mug in the cabinets.", ["home base", "kitchen"], domain="child.json")))
    result = run_cli("synthesize", case, "--no-feedback")
    assert result.code == 0, result.err
    assert "  2. at cabinets (inferred): put(mug, cabinets)" in result.out, result.out


def test_a_child_action_replaces_the_parents_where_it_stands(tmp_path: Path):
    tell = {"name": "tell", "types": ["command"], "params": [{"name": "to", "category": "person"},
                                                            {"name": "what", "category": "narrative"}],
            "preconditions": {"currLocation": {"param": "to"}}}
    shout = {"name": "shout", "types": ["command"], "params": [{"name": "speech", "category": "content"}]}
    child = load_domain(str(_child(tmp_path, actions=[shout, tell])))
    assert [a.name for a in child.actions] == [*(a.name for a in HOME.actions), "shout"]
    assert [p.name for p in child.action("tell").params] == ["to", "what"]


@pytest.mark.parametrize("name", ["store", "hospital"])
def test_the_scenario_domains_keep_homes_catalog_after_their_own(name: str):
    domain, raw = load_domain(name), json.loads((REPO / "domains" / f"{name}.json").read_text())
    own = [e["name"] for e in raw["catalog"]]
    assert [e.name for e in domain.catalog][:len(own)] == own
    assert {"kitchen", "toy", "Hamlet"} <= set(domain.entities_by_name)


# ---------------------------------------------------------------- tell to any person


def test_tell_the_visitor_the_visiting_hours(run_cli):
    result = run_cli("synthesize", CASES / "visiting_hours.json")
    assert result.code == 0, result.err
    assert result.out[1:3] == ["  then: go to visitor", "  1. at visitor: tell(visitor, visiting hours)"]
    assert not any("no reachable state" in line for line in result.err)


def test_tell_names_the_person_in_store_and_hospital():
    for name in ("store", "hospital"):
        tell = load_domain(name).action("tell")
        assert [p.category for p in tell.params] == ["person", "narrative"]
        assert tell.preconditions["currLocation"] == ParamRef(param="person")
    assert HOME.action("tell").preconditions["currLocation"] == "person", "home keeps the original's tell"


def test_tell_a_person_the_case_gives_the_person_category():
    data = _native({"regions": ["lobby", {"name": "ward", "objects": [{"name": "nurse", "categories": ["person"]}]}]},
                   "Tell the nurse the message.", ["lobby", "ward"], domain="hospital")
    program = Session.from_case(parse_case(data)).program
    assert [(s.location, s.actions) for s in program.states[1:]] == [
        ("nurse", (GroundAction(action="tell", args=("nurse", "message")),))]


def test_tell_a_customer_in_the_store(run_cli, write_case):
    data = _native({"regions": ["entrance", {"name": "cashiers", "objects": ["customer"]}]},
                   "Tell the customer the store hours.", ["entrance", "cashiers"], domain="store")
    result = run_cli("synthesize", write_case(data), "--no-feedback")
    assert result.code == 0 and "  1. at customer: tell(customer, store hours)" in result.out, result.out


def test_tell_the_visitor_hello_says_it_and_tells_no_story():
    """Speech said to a person is said, not a tell with an unnamed story (of equally full parses the one leaving
    no abstract hole wins); ``say`` needs no location, the visitor is visited as a detached entity."""
    data = _native({"regions": ["lobby", {"name": "entrance", "objects": ["visitor"]}]},
                   "Tell the visitor hello.", ["lobby", "entrance"], domain="hospital")
    session = Session.from_case(parse_case(data))
    assert [c.action for h in session.outcomes[0].hints.commands for c in h.alternatives] == ["say"]
    assert [(s.location, [str(a) for a in s.actions]) for s in session.program.states[1:]] == [
        ("visitor", ["say('hello')"])]
