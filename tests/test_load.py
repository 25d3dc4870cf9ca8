"""Reading domains and cases: both case formats, every shipped file, every kind of bad input, the schemas."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from conftest import EXAMPLES, EXAMPLES_DIR, REFERENCE, REFERENCE_CASES, REPO, SHIPPED_DOMAINS
from tabula.errors import CaseFormatError, DomainError, InputError, SketchError, TabulaError
from tabula.model import Case, ParamRef, PolylineSketch, RegionSketch
from tabula.model.load import (
    DOMAIN_ALIASES,
    NATIVE_FORMAT,
    available_domains,
    load_case,
    load_domain,
    parse_case,
    read_json,
)

LEGACY_PENALTY_FIELDS = {
    "PENALTY_CREATION": "creation",
    "PENALTY_DUPLICATE_CREATION": "duplicate_creation",
    "PENALTY_NEW_ACTION": "new_action",
    "PENALTY_EMPTY_WAYPOINT": "empty_waypoint",
}


def test_reference_suite_is_present():
    assert len(REFERENCE_CASES) >= 20, f"expected the original suite's cases in {REFERENCE / 'cases'}"


def test_the_four_scenarios_are_bundled():
    assert {p.stem for p in EXAMPLES} >= {"groceries", "spill", "hospital", "tidy"}


# ---------------------------------------------------------------- the original suite, read as it is


def _legacy_objects(objects: list) -> list:
    return [(o["name"], _legacy_objects(o.get("objects", []))) for o in objects]


def _model_objects(objects) -> list:
    return [(o.name, _model_objects(o.objects)) for o in objects]


@pytest.mark.parametrize("path", REFERENCE_CASES, ids=lambda p: p.stem)
def test_reference_case_loads_with_its_content(path: Path):
    raw = json.loads(path.read_text(encoding="utf-8"))
    case = load_case(path)
    assert isinstance(case, Case)
    assert case.name == path.stem
    assert case.domain.name == DOMAIN_ALIASES[raw["domain_name"]]
    # world: regions in file order, objects nested as written
    assert list(case.world.region_names) == [r["name"] for r in raw["world"]["regions"].values()]
    for region in case.world.regions:
        assert _model_objects(region.objects) == _legacy_objects(raw["world"]["regions"][region.name]["objects"])
        assert all(o.placed_by == "user" for o in region.objects)
    # recordings: utterances, sketch regions and waypoint ids exactly as written
    assert [r.utterance for r in case.recordings] == raw["nl"]
    for rec, trajectory in zip(case.recordings, raw["trajectories"], strict=True):
        assert isinstance(rec.sketch, RegionSketch)
        assert [p.region for p in rec.sketch.points] == [c["args"][0]["argval"] for c in trajectory]
        assert [p.waypoint_id for p in rec.sketch.points] == [c["_id"] for c in trajectory]
    assert case.penalties.model_dump() == {LEGACY_PENALTY_FIELDS[k]: v for k, v in raw["penalties"].items()}
    assert case.map is None


def test_legacy_revisit_keeps_its_waypoint_id():
    case = load_case(REFERENCE / "cases" / "T1_groceries.json")
    points = case.recordings[0].sketch.points
    assert [p.region for p in points] == ["home base", "garage", "kitchen", "garage"]
    assert points[1].waypoint_id == points[3].waypoint_id != points[2].waypoint_id


@pytest.mark.parametrize("legacy, ours", sorted(DOMAIN_ALIASES.items()))
def test_legacy_domain_names_resolve(mutated_case, legacy, ours):
    path = mutated_case("T1_groceries", lambda d: d.update(domain_name=legacy))
    assert load_case(path).domain.name == ours


def test_legacy_case_may_name_our_domain_directly(mutated_case):
    path = mutated_case("T24_store_two_recordings", lambda d: d.update(domain_name="store"))
    case = load_case(path)
    assert case.domain.name == "store"
    assert case.recordings[1].sketch.regions == ("beverages_section", "beverages_section")


def test_legacy_region_key_and_name(mutated_case):
    """The region's ``name`` is its name (the key is only the dict key)."""

    def rename(d):
        d["world"]["regions"]["hallway"] = {"name": "hallway", "objects": [{"name": "rug"}]}

    case = load_case(mutated_case("T1_groceries", rename))
    assert case.world.region_names[-1] == "hallway"
    assert case.world.container_of("rug") == "hallway"


# ---------------------------------------------------------------- the native format


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_loads(path: Path):
    raw = json.loads(path.read_text(encoding="utf-8"))
    assert raw["format"] == NATIVE_FORMAT
    assert raw.get("description"), "every example says what it shows"
    case = load_case(path)
    assert case.name == raw.get("name", path.stem)
    assert case.domain.name == raw["domain"]
    assert [r.utterance for r in case.recordings] == [r.get("utterance", "") for r in raw["recordings"]]
    for rec, raw_rec in zip(case.recordings, raw["recordings"], strict=True):
        if isinstance(raw_rec["sketch"], list):
            assert list(rec.sketch.regions) == raw_rec["sketch"]


def _sketches(case: Case) -> list[list[str]]:
    """Each recording's region sequence (a polyline sketch through the map geometry)."""
    from tabula.model import PolylineSketch
    from tabula.sketch.geometry import polyline_regions

    return [
        list(polyline_regions(r.sketch.points, case.world) if isinstance(r.sketch, PolylineSketch) else r.sketch.regions)
        for r in case.recordings
    ]


def test_spill_example():
    case = load_case(EXAMPLES_DIR / "spill.json")
    assert case.domain.name == "store"
    assert len(case.recordings) == 3
    first, loop, home = _sketches(case)
    assert first[0] == "cashiers" and first[-1] == "beverages_section"
    assert "spill" not in first, "the robot drives around the spill"
    assert loop == ["beverages_section", "beverages_section"]
    assert home == ["beverages_section", "cashiers"]
    utterances = [r.utterance for r in case.recordings]
    assert utterances[0] == ""
    assert utterances[1].startswith('When someone approaches the aisle, say, "Please avoid the spill in this area')
    assert utterances[2] == 'When I say "go home"'
    assert case.world.region("spill").avoid is True
    assert not case.world.region("beverages_section").avoid


def test_hospital_example():
    case = load_case(EXAMPLES_DIR / "hospital.json")
    assert case.domain.name == "hospital"
    assert case.world.container_of("person") == "entrance"
    assert _sketches(case) == [["lobby", "entrance"], ["entrance", "visitor center", "entrance"]]
    assert case.recordings[0].utterance.startswith("Tell people the directions to the visitor center.")
    assert "would you like me to escort you there?" in case.recordings[0].utterance
    assert case.recordings[1].utterance == 'If they say "yes"'


def test_tidy_example():
    case = load_case(EXAMPLES_DIR / "tidy.json")
    assert case.domain.name == "home"
    assert case.world.container_of("chest") == "living room"
    assert "toy" not in case.world
    (sketch,) = _sketches(case)
    assert sketch[0] == "home base"
    rooms = set(sketch[1:]) - {"living room"}
    assert len(rooms) == 3, "three rooms are tidied"
    assert "living room" in sketch and sketch[-1] in sketch[1:-1], "the sketch closes a loop"
    description = json.loads((EXAMPLES_DIR / "tidy.json").read_text())["description"]
    assert all(room in description for room in rooms)


def test_groceries_example_matches_reference_t8():
    ours = load_case(EXAMPLES_DIR / "groceries.json")
    theirs = load_case(REFERENCE / "cases" / "T8_groceries_conditional.json")
    assert _sketches(ours) == _sketches(theirs)
    assert sorted(ours.world.names) == sorted(theirs.world.names)
    assert ours.penalties == theirs.penalties


def native(**fields) -> dict:
    data = {
        "format": NATIVE_FORMAT,
        "domain": "home",
        "world": {"regions": ["home base", {"name": "garage", "objects": [{"name": "car", "objects": ["groceries"]}]},
                              "kitchen"]},
        "recordings": [{"utterance": "bring in the groceries", "sketch": ["home base", "garage", "kitchen", "garage"]}],
    }
    data.update(fields)
    return data


def test_native_shorthand_forms():
    case = parse_case(native(), name="short")
    assert case.name == "short"
    assert case.world.region_names == ("home base", "garage", "kitchen")
    assert case.world.container_of("groceries") == "car"
    assert case.world.region("home base").objects == ()
    assert case.penalties.model_dump() == {"creation": 1, "duplicate_creation": 1, "new_action": 1,
                                           "empty_waypoint": 1}
    points = case.recordings[0].sketch.points
    assert [p.waypoint_id for p in points] == [0, 1, 2, 1], "waypoint identity is the region name"


def test_native_recording_defaults_to_empty_utterance():
    case = parse_case(native(recordings=[{"sketch": ["home base", "kitchen"]}]))
    assert case.recordings[0].utterance == ""


def test_native_full_forms():
    data = native(
        name="full",
        description="everything spelled out",
        world={"regions": [
            {"name": "home base", "polygon": [[0, 0], [1, 0], [1, 1]], "avoid": False},
            {"name": "pond", "avoid": True, "objects": [{"name": "duck", "placed_by": "synthesis"}]},
        ]},
        recordings=[{"utterance": "go", "sketch": {"polyline": [[0.5, 0.5], [3, 4.25]]}}],
        penalties={"creation": 5},
        map={"image": "maps/house.pgm", "resolution": 0.05, "origin": [-1, -2, 0]},
    )
    case = parse_case(data)
    assert case.name == "full"
    assert case.world.region("home base").polygon == ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0))
    assert case.world.region("pond").avoid
    assert not case.world.placed_by_user("duck")
    sketch = case.recordings[0].sketch
    assert isinstance(sketch, PolylineSketch)
    assert sketch.points == ((0.5, 0.5), (3.0, 4.25))
    assert case.penalties.creation == 5 and case.penalties.new_action == 1
    assert case.map is not None and case.map.resolution == 0.05 and case.map.origin == (-1.0, -2.0, 0.0)


def test_native_sketch_may_name_catalog_entity_not_in_world():
    """A sketch point may be an entity of the catalog that the world does not hold (the synthesizer creates it)."""
    case = parse_case(native(recordings=[{"sketch": ["home base", "bedroom"]}]))
    assert "bedroom" not in case.world
    assert case.recordings[0].sketch.regions == ("home base", "bedroom")


def test_native_domain_file_relative_to_case(tmp_path: Path):
    (tmp_path / "domains").mkdir()
    (tmp_path / "domains" / "mini.json").write_text(json.dumps({
        "name": "mini", "extends": "home",
        "catalog": [{"name": "den", "categories": ["location", "room"]}],
    }))
    (tmp_path / "case.json").write_text(json.dumps(native(domain="domains/mini.json",
                                                          recordings=[{"sketch": ["home base", "den"]}])))
    case = load_case(tmp_path / "case.json")
    assert case.domain.name == "mini"
    rooms = case.domain.entities_of("room")
    assert rooms[0] == "den" and "kitchen" in rooms, "the child's catalog is merged into home's, its own first"


def test_native_case_may_carry_a_schema_key(write_case):
    case = load_case(write_case(native(**{"$schema": "../docs/case.schema.json"})))
    assert case == parse_case(native(), name="case")


def test_legacy_domain_file_relative_to_case(mutated_case, tmp_path: Path, monkeypatch):
    (tmp_path / "cases").mkdir()
    (tmp_path / "cases" / "mini.json").write_text(json.dumps({"name": "mini", "extends": "home"}))
    path = mutated_case("T1_groceries", lambda d: d.update(domain_name="mini.json"), name="cases/T1.json")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    case = load_case(path)
    assert case.domain.name == "mini"
    assert case.domain.actions == load_domain("home").actions


def test_legacy_missing_domain_file_names_the_resolved_path(mutated_case, tmp_path: Path):
    path = mutated_case("T1_groceries", lambda d: d.update(domain_name="absent.json"))
    with pytest.raises(InputError) as info:
        load_case(path)
    assert (info.value.field, info.value.value, info.value.message) == (
        "domain", str(tmp_path / "absent.json"), "no such file"
    )


def test_bad_polyline_point_is_a_sketch_error_naming_the_point():
    """The field names the file's key and the point's position; the value is the point as written."""
    with pytest.raises(SketchError) as info:
        parse_case(native(recordings=[{"sketch": {"polyline": [[0, 0], [1]]}}]))
    error = info.value
    assert (error.field, error.value, error.message) == ("recordings[0].sketch.polyline[1]", [1], "a point is [x, y] in metres")


def test_native_duplicate_key_rejected(write_case):
    text = json.dumps(native()).replace('"domain": "home"', '"domain": "home", "domain": "office"')
    with pytest.raises(CaseFormatError) as info:
        load_case(write_case(text))
    assert info.value.value == "domain"
    assert "more than once" in info.value.message


def test_missing_case_file(tmp_path: Path):
    with pytest.raises(InputError) as info:
        load_case(tmp_path / "absent.json")
    assert info.value.field == "case"
    assert info.value.value == str(tmp_path / "absent.json")


def test_read_json_reports_line_and_column(tmp_path: Path):
    path = tmp_path / "bad.json"
    path.write_text('{"a": 1,\n\n   "b" 2}')
    with pytest.raises(CaseFormatError, match=r"line 3 column 8"):
        read_json(path)


# ---------------------------------------------------------------- every kind of bad input, through the library


def test_bad_input_raises_the_right_error(bad_input):
    spec = bad_input.spec
    with pytest.raises(TabulaError) as info:
        load_case(bad_input.path)
    error = info.value
    assert type(error) is spec.error, f"{type(error).__name__}: {error}"
    assert bad_input.field_matches(error.field), f"field {error.field!r}, expected {spec.field!r}"
    assert error.value == bad_input.value, f"value {error.value!r}, expected {bad_input.value!r}"
    assert spec.message in error.message
    assert "\n" not in str(error)


# ---------------------------------------------------------------- domains


def test_available_domains():
    assert set(available_domains()) >= set(SHIPPED_DOMAINS)
    assert not any("schema" in d for d in available_domains())


@pytest.mark.parametrize("name", SHIPPED_DOMAINS)
def test_shipped_domain_loads(name: str):
    domain = load_domain(name)
    assert domain.name == name
    assert domain.action(domain.move_action).params[0].category == "location"
    assert domain.variables[domain.location_variable].type == "entity"
    assert domain.catalog, "every shipped domain has a catalog"
    known = {"location", "room", "grabbable", "container", "person", "narrative", "wipeable"}
    for entity in domain.catalog:
        assert set(entity.categories) <= known, entity
        if "room" in entity.categories or "container" in entity.categories or "person" in entity.categories:
            assert "location" in entity.categories, f"{entity.name} must be a move target"
        if "narrative" in entity.categories:
            assert entity.categories == ("narrative",)


def test_unknown_domain_lists_known_ones():
    with pytest.raises(DomainError) as info:
        load_domain("atlantis")
    assert (info.value.field, info.value.value) == ("domain", "atlantis")
    assert all(name in info.value.message for name in SHIPPED_DOMAINS)


def test_domain_aliases():
    assert load_domain("default_domain") == load_domain("home")
    assert load_domain("office_domain") == load_domain("office")


def test_office_leaves_can_travel_undefined():
    assert "canTravel" not in load_domain("office").initial_state()
    assert load_domain("home").initial_state()["canTravel"] is True


@pytest.mark.parametrize("name", ["store", "hospital"])
def test_scenario_domain_extends_home(name: str):
    home, domain = load_domain("home"), load_domain(name)
    raw = json.loads((REPO / "domains" / f"{name}.json").read_text())
    assert raw["extends"] == "home" and [a["name"] for a in raw["actions"]] == ["tell"] and "state" not in raw
    assert [a.name for a in domain.actions] == [a.name for a in home.actions], "tell replaced where it stands"
    assert [a for a in domain.actions if a.name != "tell"] == [a for a in home.actions if a.name != "tell"]
    assert [p.category for p in domain.action("tell").params] == ["person", "narrative"]
    assert domain.state == home.state
    assert domain.catalog != home.catalog
    assert set(home.entities_by_name) <= set(domain.entities_by_name), "home's catalog is merged in"
    names = [e.name for e in domain.catalog]
    assert names[0] == "home base" and "charging station" in names and "person" in names
    assert domain.categories_of("person") == ("person", "location")
    assert "message" in domain.entities_of("narrative"), "keeps the home catalog's speech-free narrative"
    assert domain.entities_of("grabbable") and domain.entities_of("container")


def test_store_catalog():
    store = load_domain("store")
    rooms = store.entities_of("room")
    for name in ("cashiers", "aisle_1", "aisle_2", "aisle_3", "aisle_4", "beverages_section", "meat_section",
                 "entrance", "spill", "home base", "charging station"):
        assert name in rooms, name


def test_hospital_catalog():
    hospital = load_domain("hospital")
    rooms = hospital.entities_of("room")
    for name in ("entrance", "visitor center", "front desk", "lobby", "elevator"):
        assert name in rooms, name
    assert "directions to the visitor center" in hospital.entities_of("narrative")
    assert hospital.action("tell").preconditions["currLocation"] == ParamRef(param="person")


def test_domain_file_extends_a_file(tmp_path: Path):
    (tmp_path / "base.json").write_text((REPO / "domains" / "office.json").read_text())
    (tmp_path / "child.json").write_text(json.dumps({"name": "child", "extends": "base.json",
                                                     "$schema": "../domain.schema.json"}))
    child, office = load_domain(str(tmp_path / "child.json")), load_domain("office")
    assert child.name == "child"
    assert child.actions == office.actions and child.state == office.state and child.catalog == office.catalog


def test_domain_file_overrides_state(tmp_path: Path):
    home = json.loads((REPO / "domains" / "home.json").read_text())
    state = [dict(v, initial="garage") if v["name"] == "currLocation" else v for v in home["state"]]
    (tmp_path / "d.json").write_text(json.dumps({"name": "d", "extends": "home", "state": state}))
    domain = load_domain(str(tmp_path / "d.json"))
    assert domain.initial_state()["currLocation"] == "garage"
    assert domain.catalog == load_domain("home").catalog


def _write_domain(tmp_path: Path, mutate) -> str:
    data = json.loads((REPO / "domains" / "home.json").read_text())
    mutate(data)
    (tmp_path / "d.json").write_text(json.dumps(data))
    return str(tmp_path / "d.json")


def _grab(data: dict) -> dict:
    return next(a for a in data["actions"] if a["name"] == "grab")


def _domain_error(path: str) -> tuple[str, object, str]:
    with pytest.raises(DomainError) as info:
        load_domain(path)
    assert type(info.value) is DomainError
    assert "\n" not in str(info.value)
    return info.value.field, info.value.value, info.value.message


def test_domain_undefined_state_variable(tmp_path: Path):
    path = _write_domain(tmp_path, lambda d: _grab(d)["preconditions"].update(holding=True))
    assert _domain_error(path) == ("domain.actions[grab].preconditions", "holding", "undefined state variable")


def test_domain_undefined_state_variable_in_postconditions(tmp_path: Path):
    path = _write_domain(tmp_path, lambda d: _grab(d)["postconditions"].update(holding=True))
    assert _domain_error(path) == ("domain.actions[grab].postconditions", "holding", "undefined state variable")


def test_domain_paramref_to_missing_parameter(tmp_path: Path):
    path = _write_domain(tmp_path, lambda d: _grab(d)["postconditions"].update(carryingItem={"param": "thing"}))
    assert _domain_error(path) == (
        "domain.actions[grab].postconditions.carryingItem", "thing", "refers to an unknown parameter of grab"
    )


def test_domain_wrong_value_type(tmp_path: Path):
    path = _write_domain(tmp_path, lambda d: _grab(d)["preconditions"].update(canTravel="yes"))
    assert _domain_error(path) == ("domain.actions[grab].preconditions.canTravel", "yes", "must be true or false")


def test_domain_missing_move_action(tmp_path: Path):
    path = _write_domain(tmp_path, lambda d: d.update(move_action="teleport"))
    assert _domain_error(path) == ("domain.move_action", "teleport", "not among the actions")


def test_domain_duplicate_catalog_entry(tmp_path: Path):
    path = _write_domain(tmp_path, lambda d: d["catalog"].append({"name": "kitchen", "categories": ["room"]}))
    assert _domain_error(path) == ("domain.catalog", "kitchen", "duplicate name")


def test_domain_bad_initial_value(tmp_path: Path):
    def mutate(d):
        next(v for v in d["state"] if v["name"] == "canTravel")["initial"] = "yes"

    path = _write_domain(tmp_path, mutate)
    assert _domain_error(path) == ("domain.state[canTravel].initial", "yes", "a bool variable needs true or false")


def test_domain_wrong_type_names_the_position(tmp_path: Path):
    path = _write_domain(tmp_path, lambda d: d["state"][1].update(type="int"))
    field, value, message = _domain_error(path)
    assert (field, value) == ("domain.state[1].type", "int")
    assert message.startswith("Input should be 'bool' or 'entity'")


def test_domain_without_state_or_extends(tmp_path: Path):
    path = _write_domain(tmp_path, lambda d: d.pop("state"))
    assert _domain_error(path) == ("domain.state", None, "missing field")


def _parent_domain(tmp_path: Path) -> None:
    """A parent domain whose every field differs from the defaults."""
    data = json.loads((REPO / "domains" / "home.json").read_text())
    data.update(name="parent", description="the parent", abstract_categories=["content"], move_action="goTo",
                location_variable="where", carry_variable="hand")
    data["state"] += [{"name": "where", "type": "entity", "initial": "home base"},
                      {"name": "hand", "type": "entity", "initial": ""}]
    data["actions"].append({"name": "goTo", "types": ["command"], "params": [{"name": "to", "category": "location"}],
                            "postconditions": {"where": {"param": "to"}}})
    (tmp_path / "parent.json").write_text(json.dumps(data))


def test_extends_inherits_every_field_but_name_and_description(tmp_path: Path):
    _parent_domain(tmp_path)
    parent = load_domain(str(tmp_path / "parent.json"))
    (tmp_path / "child.json").write_text(json.dumps({"name": "child", "extends": "parent.json"}))
    child = load_domain(str(tmp_path / "child.json"))
    assert (child.name, child.description) == ("child", "")
    assert child.model_dump(exclude={"name", "description"}) == parent.model_dump(exclude={"name", "description"})
    assert (child.move_action, child.location_variable, child.carry_variable) == ("goTo", "where", "hand")
    assert child.abstract_categories == ("content",)


def test_extends_a_field_the_child_gives_replaces_the_parents(tmp_path: Path):
    _parent_domain(tmp_path)
    (tmp_path / "child.json").write_text(json.dumps({"name": "child", "extends": "parent.json",
                                                     "description": "mine", "abstract_categories": ["narrative"]}))
    child = load_domain(str(tmp_path / "child.json"))
    assert child.description == "mine"
    assert child.abstract_categories == ("narrative",)
    assert child.move_action == "goTo" and child.carry_variable == "hand"


def test_domain_file_not_json(tmp_path: Path):
    (tmp_path / "d.json").write_text('{"name": "d",\n "state": [}')
    with pytest.raises(CaseFormatError, match="line 2 column 12"):
        load_domain(str(tmp_path / "d.json"))


# ---------------------------------------------------------------- JSON Schemas


def test_committed_schemas_are_up_to_date():
    from tabula.model.schema import SCHEMA_FILES, render

    for rel, generate in SCHEMA_FILES.items():
        committed = (REPO / rel).read_text(encoding="utf-8")
        assert committed == render(generate()), f"{rel} is stale: run python -m tabula.model.schema"


def test_schema_command_writes_both_files(tmp_path: Path, capsys):
    from regen_schemas import main
    from tabula.model.schema import SCHEMA_FILES

    assert main(["--root", str(tmp_path), "--check"]) == 1
    assert "stale" in capsys.readouterr().err
    assert main(["--root", str(tmp_path)]) == 0
    for rel in SCHEMA_FILES:
        assert (tmp_path / rel).read_text() == (REPO / rel).read_text()
    assert main(["--root", str(tmp_path), "--check"]) == 0
    assert main(["--root", str(REPO), "--check"]) == 0


def test_schema_format_constant_matches_loader():
    from tabula.model import schema

    assert schema.NATIVE_FORMAT == NATIVE_FORMAT
    assert schema.case_schema()["properties"]["format"]["const"] == NATIVE_FORMAT


@pytest.fixture(scope="module")
def validators():
    jsonschema = pytest.importorskip("jsonschema")
    from tabula.model.schema import case_schema, domain_schema

    cls = jsonschema.Draft202012Validator
    cls.check_schema(domain_schema())
    cls.check_schema(case_schema())
    return cls(domain_schema()), cls(case_schema())


DOMAIN_FILES = sorted(p for p in (REPO / "domains").glob("*.json") if "schema" not in p.name)


def test_every_domain_file_is_shipped():
    assert {p.stem for p in DOMAIN_FILES} == set(available_domains())


@pytest.mark.parametrize("path", DOMAIN_FILES, ids=lambda p: p.stem)
def test_domain_files_match_schema(validators, path: Path):
    errors = [e.message for e in validators[0].iter_errors(json.loads(path.read_text()))]
    assert errors == []


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_examples_match_schema(validators, path: Path):
    errors = [e.message for e in validators[1].iter_errors(json.loads(path.read_text()))]
    assert errors == []


@pytest.mark.parametrize(
    "change",
    [
        {"colour": "red"},
        {"format": "tabula-case/2"},
        {"recordings": []},
        {"recordings": [{"sketch": []}]},
        {"recordings": [{"utterance": "hi", "sketch": ["a"], "speaker": "me"}]},
        {"recordings": [{"sketch": {"polyline": [[1, 2, 3]]}}]},
        {"penalties": {"creation": -1}},
        {"world": {"regions": [{"name": "a", "objects": [{"name": ""}]}]}},
        {"domain": ""},
    ],
    ids=["unknown-field", "format", "no-recordings", "empty-sketch", "recording-extra", "bad-point",
         "negative-penalty", "empty-name", "empty-domain"],
)
def test_schema_rejects_bad_cases(validators, change: dict):
    assert validators[1].is_valid(native()), "the base case is valid"
    assert not validators[1].is_valid(native(**change))


def test_domain_schema_requires_state_and_actions_unless_extending(validators):
    assert validators[0].is_valid({"name": "x", "extends": "home"})
    assert not validators[0].is_valid({"name": "x"})
    assert not validators[0].is_valid({"name": "x", "extends": "home", "colour": "red"})


# ---------------------------------------------------------------- documentation


def _schema_properties(schema: dict) -> set[str]:
    names = set(schema.get("properties", {}))
    for definition in schema.get("$defs", {}).values():
        names |= set(definition.get("properties", {}))
    return names


def test_formats_doc_covers_every_field():
    from tabula.model.schema import case_schema, domain_schema

    doc = (REPO / "docs" / "formats.md").read_text(encoding="utf-8")
    fields = _schema_properties(case_schema()) | _schema_properties(domain_schema())
    missing = sorted(f for f in fields if f"`{f}`" not in doc)
    assert missing == []
    legacy_fields = ("nl", "trajectories", "_id", "args[0].argval", "cmd", "domain_name")
    for legacy in (*legacy_fields, *LEGACY_PENALTY_FIELDS, *DOMAIN_ALIASES):
        assert f"`{legacy}`" in doc, legacy


def test_formats_doc_lists_the_error_messages():
    doc = (REPO / "docs" / "formats.md").read_text(encoding="utf-8")
    for message in ("missing field", "not JSON", "unknown region", "unknown domain", "empty sketch",
                    "duplicate region name", "unknown case format", "unknown field", "penalty must not be negative",
                    "undefined state variable", "refers to an unknown parameter", "duplicate name in the world",
                    "unknown penalty"):
        assert message in doc, message
    assert re.search(r"exit status 2", doc)
