"""The models: world queries, domain helpers, validation at construction, immutability, round trips, doctests."""

from __future__ import annotations

import doctest
import importlib

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from tabula.errors import DomainError, InputError, SketchError, TabulaError, WorldError
from tabula.model import (
    ActionSchema,
    Case,
    Domain,
    Entity,
    Parameter,
    ParamRef,
    Penalties,
    PolylineSketch,
    Recording,
    Region,
    RegionSketch,
    SketchPoint,
    StateVariable,
    World,
    WorldObject,
)
from tabula.model.load import NATIVE_FORMAT, load_domain, parse_case


@pytest.fixture
def world() -> World:
    """The groceries world: a car holding groceries in the garage, cabinets in the kitchen."""
    return World(regions=(
        Region(name="home base"),
        Region(name="garage", objects=(WorldObject(name="car", objects=(
            WorldObject(name="groceries"), WorldObject(name="bag", objects=(WorldObject(name="milk"),)))),)),
        Region(name="kitchen", objects=(WorldObject(name="cabinets"),)),
    ))


# ---------------------------------------------------------------- World


def test_names_and_membership(world: World):
    assert world.names == ("home base", "garage", "car", "groceries", "bag", "milk", "kitchen", "cabinets")
    assert world.region_names == ("home base", "garage", "kitchen")
    assert "milk" in world and "garage" in world
    assert "attic" not in world and 3 not in world
    assert world.is_region("kitchen") and not world.is_region("cabinets") and not world.is_region("attic")
    assert world.region("kitchen").objects[0].name == "cabinets"
    with pytest.raises(KeyError):
        world.region("car")


def test_is_inside(world: World):
    assert world.is_inside("groceries", "car")
    assert world.is_inside("groceries", "garage")
    assert world.is_inside("milk", "garage"), "transitively"
    assert world.is_inside("car", "garage")
    assert not world.is_inside("garage", "garage"), "a place is not inside itself"
    assert not world.is_inside("garage", "groceries")
    assert not world.is_inside("groceries", "kitchen")
    assert not world.is_inside("groceries", "bag"), "siblings are not inside each other"
    assert not world.is_inside("attic", "garage") and not world.is_inside("car", "attic")


def test_container_of(world: World):
    assert world.container_of("groceries") == "car"
    assert world.container_of("milk") == "bag"
    assert world.container_of("car") == "garage"
    assert world.container_of("garage") is None
    with pytest.raises(KeyError):
        world.container_of("attic")


def test_objects_inside(world: World):
    assert world.objects_inside("garage") == ("car", "groceries", "bag", "milk")
    assert world.objects_inside("car") == ("groceries", "bag", "milk")
    assert world.objects_inside("bag") == ("milk",)
    assert world.objects_inside("home base") == ()
    assert world.objects_inside("milk") == ()


def test_region_of(world: World):
    assert world.region_of("milk") == "garage"
    assert world.region_of("cabinets") == "kitchen"
    assert world.region_of("kitchen") == "kitchen"
    with pytest.raises(KeyError):
        world.region_of("attic")


def test_with_objects_places_created_objects(world: World):
    grown = world.with_objects((("toy", "kitchen"), ("receipt", "bag"), ("box", "home base")))
    assert grown is not world
    assert grown.container_of("toy") == "kitchen"
    assert grown.container_of("receipt") == "bag"
    assert grown.is_inside("receipt", "garage")
    assert grown.region("home base").objects == (WorldObject(name="box", placed_by="synthesis"),)
    for name in ("toy", "receipt", "box"):
        assert not grown.placed_by_user(name), name
    assert grown.placed_by_user("groceries") and grown.placed_by_user("milk")
    assert grown.objects_inside("kitchen") == ("cabinets", "toy"), "created objects come after existing ones"
    assert grown.region_names == world.region_names
    # the original is unchanged: world updates are returned, not applied in place
    assert "toy" not in world and "receipt" not in world
    assert world.objects_inside("kitchen") == ("cabinets",)


def test_with_objects_skips_known_names(world: World):
    assert world.with_objects(()) is world
    assert world.with_objects((("car", "kitchen"),)) is world, "an existing name is not created again"
    grown = world.with_objects((("toy", "kitchen"), ("toy", "garage")))
    assert grown.container_of("toy") == "kitchen"
    assert grown.names.count("toy") == 1


def test_with_objects_new_container_becomes_a_region(world: World):
    """A container the world lacks (a sketched region only the catalog knows) becomes a new last region."""
    grown = world.with_objects((("toy", "bedroom"), ("ball", "bedroom")))
    assert grown.region_names == (*world.region_names, "bedroom")
    assert grown.objects_inside("bedroom") == ("toy", "ball")
    assert not grown.placed_by_user("toy")


@pytest.mark.parametrize("created", [
    (("box", "kitchen"), ("ball", "box"), ("marble", "ball")),
    (("marble", "ball"), ("ball", "box"), ("box", "kitchen")),
], ids=["containers-first", "containers-last"])
def test_with_objects_inside_an_object_created_in_the_same_call(world: World, created):
    grown = world.with_objects(created)
    assert grown.container_of("box") == "kitchen"
    assert grown.container_of("ball") == "box"
    assert grown.container_of("marble") == "ball"
    assert grown.region_names == world.region_names, "a container created in the call is not a new region"
    assert grown.region("kitchen").objects[1] == WorldObject(name="box", placed_by="synthesis", objects=(
        WorldObject(name="ball", placed_by="synthesis", objects=(WorldObject(name="marble", placed_by="synthesis"),)),))
    assert grown.objects_inside("kitchen") == ("cabinets", "box", "ball", "marble")


def test_with_objects_inside_an_object_created_in_a_new_region(world: World):
    grown = world.with_objects((("ball", "box"), ("box", "bedroom")))
    assert grown.region_names == (*world.region_names, "bedroom")
    assert grown.container_of("box") == "bedroom" and grown.container_of("ball") == "box"
    assert grown.names.count("box") == 1


def test_placed_by_user():
    objects = (WorldObject(name="a"), WorldObject(name="b", placed_by="synthesis"))
    w = World(regions=(Region(name="r", objects=objects),))
    assert w.placed_by_user("a")
    assert not w.placed_by_user("b")
    assert not w.placed_by_user("r"), "a region is not an object"
    assert not w.placed_by_user("nothing")


@pytest.mark.parametrize(
    "regions, duplicate",
    [
        ((Region(name="a"), Region(name="a")), "a"),
        ((Region(name="a", objects=(WorldObject(name="x"),)), Region(name="b", objects=(WorldObject(name="x"),))),
         "x"),
        ((Region(name="a", objects=(WorldObject(name="b"),)), Region(name="b")), "b"),
        ((Region(name="a", objects=(WorldObject(name="x", objects=(WorldObject(name="x"),)),)),), "x"),
    ],
    ids=["regions", "objects", "region-and-object", "nested"],
)
def test_world_names_are_unique(regions, duplicate):
    with pytest.raises(WorldError) as info:
        World(regions=regions)
    error = info.value
    assert (error.field, error.value) == ("regions", duplicate)
    assert error.message == "duplicate name in the world (regions and objects share one namespace)"
    assert isinstance(error, InputError)


def test_world_names_are_unique_through_model_validate():
    """A validator's WorldError is not wrapped into pydantic's ValidationError, however the model is built."""
    with pytest.raises(WorldError) as info:
        World.model_validate({"regions": [{"name": "a", "objects": [{"name": "b"}]}, {"name": "b"}]})
    assert (info.value.field, info.value.value) == ("regions", "b")


def test_empty_names_are_rejected():
    with pytest.raises(ValidationError):
        Region(name="")
    with pytest.raises(ValidationError):
        WorldObject(name="")
    with pytest.raises(ValidationError):
        WorldObject(name="x", placed_by="robot")


# ---------------------------------------------------------------- Domain


def test_entities_of_in_catalog_order(home_domain: Domain):
    assert home_domain.entities_of("container") == ("countertop", "cabinets", "chest")
    rooms = home_domain.entities_of("room")
    assert rooms[:6] == ("home base", "living room", "garage", "kitchen", "hallway", "bedroom")
    assert home_domain.entities_of("grabbable") == ("groceries_cold", "groceries", "toy")
    assert home_domain.entities_of("no such category") == ()
    order = home_domain.entity_order
    for category in ("location", "narrative", "person"):
        names = home_domain.entities_of(category)
        assert [order[n] for n in names] == sorted(order[n] for n in names)


def test_categories_of(home_domain: Domain):
    assert home_domain.categories_of("countertop") == ("location", "container", "wipeable")
    assert home_domain.categories_of("Cinderella") == ("narrative",)
    assert home_domain.categories_of("unicorn") == ()


def test_action_lookup(home_domain: Domain):
    put = home_domain.action("put")
    assert [p.name for p in put.params] == ["item", "place"]
    assert put.param("place") == Parameter(name="place", category="container")
    assert put.preconditions == {"carryingItem": ParamRef(param="item")}
    assert put.is_command and not put.is_trigger
    say = home_domain.action("say")
    assert say.is_command and say.is_trigger and say.params[0].is_speech
    assert home_domain.action("when_approach").is_trigger
    with pytest.raises(KeyError):
        put.param("speech")
    with pytest.raises(DomainError) as info:
        home_domain.action("fly")
    assert (info.value.field, info.value.value) == ("action", "fly")
    assert isinstance(info.value, InputError) and isinstance(info.value, TabulaError)


def test_action_order_is_file_order(home_domain: Domain):
    names = [a.name for a in home_domain.actions]
    assert names[:6] == ["idle", "moveTo", "grab", "put", "say", "tell"]
    assert [home_domain.action_order[n] for n in names] == list(range(len(names)))


def test_is_noop(home_domain: Domain):
    assert home_domain.action("idle").is_noop
    for name in ("moveTo", "grab", "put", "say", "tell", "when_receive", "when_take"):
        assert not home_domain.action(name).is_noop, name


def test_initial_state(home_domain: Domain):
    assert home_domain.initial_state() == {
        "canTravel": True, "currLocation": "home base", "carryingItem": "", "interruptable": True,
        "closeToPerson": False,
    }
    assert home_domain.is_abstract("narrative") and home_domain.is_abstract("content")
    assert not home_domain.is_abstract("grabbable")


def _domain(**changes) -> Domain:
    fields = dict(
        name="mini",
        state=(StateVariable(name="currLocation", type="entity", initial="a"),
               StateVariable(name="carryingItem", type="entity", initial=""),
               StateVariable(name="busy", type="bool")),
        actions=(ActionSchema(name="moveTo", types=("command",), params=(Parameter(name="to", category="location"),),
                              postconditions={"currLocation": ParamRef(param="to")}),),
        catalog=(Entity(name="a", categories=("location",)),),
    )
    fields.update(changes)
    return Domain(**fields)


def test_minimal_domain_is_valid():
    d = _domain()
    assert d.initial_state() == {"currLocation": "a", "carryingItem": ""}, "busy is undefined at start"
    assert d.variables["busy"].initial is None


def _move(**kw) -> ActionSchema:
    return ActionSchema(name="moveTo", types=("command",), params=(Parameter(name="to", category="l"),), **kw)


@pytest.mark.parametrize(
    "changes, field, value, message",
    [
        ({"actions": (_move(preconditions={"holding": True}),)},
         "actions[moveTo].preconditions", "holding", "undefined state variable"),
        ({"actions": (_move(postconditions={"holding": ""}),)},
         "actions[moveTo].postconditions", "holding", "undefined state variable"),
        ({"actions": (_move(preconditions={"busy": ParamRef(param="to")}),)},
         "actions[moveTo].preconditions.busy", "to", "a bool variable cannot take a parameter"),
        ({"actions": (_move(preconditions={"busy": "yes"}),)},
         "actions[moveTo].preconditions.busy", "yes", "must be true or false"),
        ({"actions": (_move(postconditions={"currLocation": True}),)},
         "actions[moveTo].postconditions.currLocation", True, "must be an entity name"),
        ({"actions": (ActionSchema(name="go", types=("command",), params=(Parameter(name="to", category="l"),)),)},
         "move_action", "moveTo", "not among the actions"),
        ({"actions": (ActionSchema(name="moveTo", types=("command",)),)},
         "move_action", "moveTo", "the move action must take exactly one parameter"),
        ({"location_variable": "where"}, "state", "where", "state variable is not declared"),
        ({"carry_variable": "hand"}, "state", "hand", "state variable is not declared"),
        ({"catalog": (Entity(name="a", categories=("x",)), Entity(name="a", categories=("y",)))},
         "catalog", "a", "duplicate name"),
        ({"state": (StateVariable(name="currLocation", type="entity"), StateVariable(name="currLocation", type="bool"),
                    StateVariable(name="carryingItem", type="entity"))}, "state", "currLocation", "duplicate name"),
        ({"actions": (_move(), _move())}, "actions", "moveTo", "duplicate name"),
    ],
    ids=["undefined-variable", "undefined-variable-post", "paramref-on-bool", "bool-value", "entity-value",
         "no-move-action", "move-arity", "location-variable", "carry-variable", "duplicate-entity",
         "duplicate-variable", "duplicate-action"],
)
def test_domain_validation(changes, field, value, message):
    with pytest.raises(DomainError) as info:
        _domain(**changes)
    error = info.value
    assert (error.field, error.value, error.message) == (field, value, message)
    assert type(error.value) is type(value), "True is not reported as 1"


def test_domain_validation_through_model_validate():
    """Built from plain data, a nested action's bad reference is still a DomainError, not a ValidationError."""
    data = _domain().model_dump(mode="json")
    data["actions"][0]["postconditions"] = {"currLocation": {"param": "where"}}
    with pytest.raises(DomainError) as info:
        Domain.model_validate(data)
    assert (info.value.field, info.value.value, info.value.message) == (
        "actions[moveTo].postconditions.currLocation", "where", "refers to an unknown parameter of moveTo"
    )


def test_paramref_to_missing_parameter():
    with pytest.raises(DomainError) as info:
        ActionSchema(name="grab", types=("command",), params=(Parameter(name="item", category="grabbable"),),
                     postconditions={"carryingItem": ParamRef(param="thing")})
    assert (info.value.field, info.value.value, info.value.message) == (
        "actions[grab].postconditions.carryingItem", "thing", "refers to an unknown parameter of grab"
    )


def test_paramref_to_missing_parameter_in_preconditions():
    with pytest.raises(DomainError) as info:
        ActionSchema(name="put", types=("command",), params=(Parameter(name="item", category="grabbable"),),
                     preconditions={"carryingItem": ParamRef(param="thing")})
    assert (info.value.field, info.value.value) == ("actions[put].preconditions.carryingItem", "thing")


def test_action_schema_validation():
    with pytest.raises(DomainError) as info:
        ActionSchema(name="put", types=("command",), params=(Parameter(name="x", category="a"),
                                                             Parameter(name="x", category="b")))
    assert (info.value.field, info.value.value, info.value.message) == (
        "actions[put].params", ["x", "x"], "duplicate parameter names"
    )
    # pure type errors are still pydantic's
    with pytest.raises(ValidationError):
        ActionSchema(name="put", types=())
    with pytest.raises(ValidationError):
        ActionSchema(name="put", types=("wish",))


def test_state_variable_initial_type():
    with pytest.raises(DomainError) as info:
        StateVariable(name="b", type="bool", initial="yes")
    assert (info.value.field, info.value.value, info.value.message) == (
        "state[b].initial", "yes", "a bool variable needs true or false"
    )
    with pytest.raises(DomainError) as info:
        StateVariable(name="e", type="entity", initial=True)
    assert (info.value.field, info.value.value, info.value.message) == (
        "state[e].initial", True, "an entity variable needs an entity name"
    )
    with pytest.raises(ValidationError):
        StateVariable(name="n", type="int")


def test_entity_needs_a_category():
    with pytest.raises(ValidationError):
        Entity(name="thing", categories=())


# ---------------------------------------------------------------- Case, Recording, Penalties


def _case(world: World, home_domain: Domain, *sketches: tuple[str, ...], **kw) -> Case:
    recordings = tuple(Recording(sketch=RegionSketch(points=tuple(SketchPoint(region=r) for r in s))) for s in sketches)
    return Case(domain=home_domain, world=world, recordings=recordings, **kw)


def test_case_accepts_world_and_catalog_names(world, home_domain):
    case = _case(world, home_domain, ("home base", "garage", "milk", "bedroom"))
    assert case.recordings[0].sketch.regions == ("home base", "garage", "milk", "bedroom")
    assert case.penalties == Penalties()
    assert case.name == "case"


def test_case_rejects_unknown_region(world, home_domain):
    with pytest.raises(SketchError) as info:
        _case(world, home_domain, ("home base",), ("garage", "attic"))
    assert (info.value.field, info.value.value) == ("recordings[1].sketch[1]", "attic")


def test_case_needs_a_recording(world, home_domain):
    with pytest.raises(ValidationError):
        Case(domain=home_domain, world=world, recordings=())


def test_sketches_need_points():
    with pytest.raises(ValidationError):
        RegionSketch(points=())
    with pytest.raises(ValidationError):
        PolylineSketch(points=())
    with pytest.raises(ValidationError):
        SketchPoint(region="")
    assert PolylineSketch(points=((0, 1),)).points == ((0.0, 1.0),)


def test_recording_sketch_discriminator():
    rec = Recording.model_validate({"sketch": {"kind": "polyline", "points": [[1, 2]]}})
    assert isinstance(rec.sketch, PolylineSketch)
    rec = Recording.model_validate({"sketch": {"kind": "regions", "points": [{"region": "a", "waypoint_id": 3}]}})
    assert isinstance(rec.sketch, RegionSketch) and rec.sketch.points[0].waypoint_id == 3
    with pytest.raises(ValidationError):
        Recording.model_validate({"sketch": {"kind": "circle", "points": []}})


@pytest.mark.parametrize("name", ["creation", "duplicate_creation", "new_action", "empty_waypoint"])
def test_penalties_not_negative(name):
    assert getattr(Penalties(), name) == 1
    assert getattr(Penalties(**{name: 0}), name) == 0
    with pytest.raises(ValidationError):
        Penalties(**{name: -1})


# ---------------------------------------------------------------- frozen, strict


def test_models_are_frozen(world, home_domain):
    case = _case(world, home_domain, ("home base", "garage"))
    targets = [
        (case, "world", world), (case, "penalties", Penalties()), (world, "regions", ()),
        (world.regions[1], "name", "shed"), (world.regions[1].objects[0], "placed_by", "synthesis"),
        (home_domain, "name", "other"), (home_domain.actions[0], "name", "rest"), (home_domain.catalog[0], "name", "x"),
        (case.recordings[0], "utterance", "hello"), (case.recordings[0].sketch.points[0], "region", "kitchen"),
        (case.penalties, "creation", 5), (ParamRef(param="x"), "param", "y"),
    ]
    for model, field, value in targets:
        with pytest.raises(ValidationError, match="frozen"):
            setattr(model, field, value)
    assert case.world is world and world.regions[1].name == "garage"


def test_models_reject_unknown_fields():
    with pytest.raises(ValidationError, match="Extra inputs"):
        Region(name="a", colour="red")
    with pytest.raises(ValidationError, match="Extra inputs"):
        Penalties(speed=1)
    with pytest.raises(ValidationError, match="Extra inputs"):
        Recording(utterance="", sketch=RegionSketch(points=(SketchPoint(region="a"),)), speaker="me")


def test_models_are_hashable_values(world):
    same = World.model_validate(world.model_dump())
    assert same == world and hash(same) == hash(world)
    assert world.with_objects((("toy", "kitchen"),)) != world


# ---------------------------------------------------------------- round trip of the native format (hypothesis)

NAMES = st.text(alphabet="abcdefgh xyz_", min_size=1, max_size=6)
COORD = st.floats(min_value=-1e4, max_value=1e4, allow_nan=False, allow_infinity=False)
POINT = st.tuples(COORD, COORD).map(list)
DOMAINS = ("home", "office", "store", "hospital")


@st.composite
def native_cases(draw) -> dict:
    pool = draw(st.lists(NAMES, min_size=1, max_size=10, unique=True))
    n_regions = draw(st.integers(min_value=1, max_value=len(pool)))
    region_names, object_names = pool[:n_regions], pool[n_regions:]
    parent: dict[str, str] = {}
    for i, name in enumerate(object_names):
        parent[name] = draw(st.sampled_from(region_names + object_names[:i]))

    def children(of: str) -> list[str]:
        return [o for o in object_names if parent[o] == of]

    def object_entry(name: str):
        inner = [object_entry(c) for c in children(name)]
        if not inner and draw(st.booleans()):
            return name
        entry: dict = {"name": name}
        if inner or draw(st.booleans()):
            entry["objects"] = inner
        if draw(st.booleans()):
            entry["placed_by"] = draw(st.sampled_from(["user", "synthesis"]))
        return entry

    def region_entry(name: str):
        inner = [object_entry(c) for c in children(name)]
        if not inner and draw(st.booleans()):
            return name
        entry: dict = {"name": name}
        if inner or draw(st.booleans()):
            entry["objects"] = inner
        if draw(st.booleans()):
            entry["avoid"] = draw(st.booleans())
        if draw(st.booleans()):
            entry["polygon"] = draw(st.lists(POINT, min_size=3, max_size=5))
        return entry

    def recording():
        rec: dict = {}
        if draw(st.booleans()):
            rec["utterance"] = draw(st.text(max_size=30))
        if draw(st.integers(0, 3)) == 0:
            rec["sketch"] = {"polyline": draw(st.lists(POINT, min_size=1, max_size=5))}
        else:
            rec["sketch"] = draw(st.lists(st.sampled_from(pool), min_size=1, max_size=7))
        return rec

    data: dict = {
        "format": NATIVE_FORMAT,
        "domain": draw(st.sampled_from(DOMAINS)),
        "world": {"regions": [region_entry(r) for r in region_names]},
        "recordings": [recording() for _ in range(draw(st.integers(1, 3)))],
    }
    if draw(st.booleans()):
        data["name"] = draw(NAMES)
    if draw(st.booleans()):
        data["description"] = draw(st.text(max_size=20))
    if draw(st.booleans()):
        keys = draw(st.lists(st.sampled_from(["creation", "duplicate_creation", "new_action", "empty_waypoint"]),
                             unique=True))
        data["penalties"] = {k: draw(st.integers(0, 100)) for k in keys}
    if draw(st.booleans()):
        data["map"] = {"image": "map.pgm", "resolution": draw(st.floats(0.01, 1.0)),
                       "origin": [draw(COORD), draw(COORD), 0.0]}
    return data


def _expand_object(entry) -> dict:
    """The full form of an object entry, as an independent statement of the shorthand rules."""
    if isinstance(entry, str):
        entry = {"name": entry}
    return {"name": entry["name"], "objects": [_expand_object(o) for o in entry.get("objects", [])],
            "placed_by": entry.get("placed_by", "user")}


def _expand_region(entry) -> dict:
    if isinstance(entry, str):
        entry = {"name": entry}
    polygon = entry.get("polygon")
    return {"name": entry["name"], "objects": [_expand_object(o) for o in entry.get("objects", [])],
            "polygon": [list(map(float, p)) for p in polygon] if polygon is not None else None,
            "avoid": entry.get("avoid", False)}


def to_native(case: Case) -> dict:
    """A case written back in the native format, every field in full form."""

    def obj(o: WorldObject) -> dict:
        return {"name": o.name, "objects": [obj(c) for c in o.objects], "placed_by": o.placed_by}

    def region(r: Region) -> dict:
        return {"name": r.name, "objects": [obj(o) for o in r.objects],
                "polygon": [list(p) for p in r.polygon] if r.polygon is not None else None, "avoid": r.avoid}

    def recording(r: Recording) -> dict:
        if isinstance(r.sketch, RegionSketch):
            sketch: object = list(r.sketch.regions)
        else:
            sketch = {"polyline": [list(p) for p in r.sketch.points]}
        return {"utterance": r.utterance, "sketch": sketch}

    data = {
        "format": NATIVE_FORMAT, "name": case.name, "domain": case.domain.name,
        "world": {"regions": [region(r) for r in case.world.regions]},
        "recordings": [recording(r) for r in case.recordings],
        "penalties": case.penalties.model_dump(),
    }
    if case.map is not None:
        data["map"] = {"image": case.map.image, "resolution": case.map.resolution, "origin": list(case.map.origin)}
    return data


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(native_cases())
def test_native_round_trip(data: dict):
    case = parse_case(data, name="generated")
    assert case.name == data.get("name", "generated")
    assert case.domain.name == data["domain"]
    # the world, with every shorthand expanded
    assert to_native(case)["world"]["regions"] == [_expand_region(r) for r in data["world"]["regions"]]
    # the recordings: utterances, sketches, and waypoint identity = region name
    assert len(case.recordings) == len(data["recordings"])
    for rec, raw in zip(case.recordings, data["recordings"]):
        assert rec.utterance == raw.get("utterance", "")
        if isinstance(raw["sketch"], list):
            assert isinstance(rec.sketch, RegionSketch)
            assert list(rec.sketch.regions) == raw["sketch"]
            ids = [p.waypoint_id for p in rec.sketch.points]
            for i, a in enumerate(raw["sketch"]):
                for j, b in enumerate(raw["sketch"]):
                    assert (ids[i] == ids[j]) == (a == b)
        else:
            assert isinstance(rec.sketch, PolylineSketch)
            assert [list(p) for p in rec.sketch.points] == raw["sketch"]["polyline"]
    expected_penalties = {"creation": 1, "duplicate_creation": 1, "new_action": 1, "empty_waypoint": 1}
    expected_penalties.update(data.get("penalties", {}))
    assert case.penalties.model_dump() == expected_penalties
    assert (case.map is None) == ("map" not in data)
    # writing it back and reading it again gives the same case
    again = parse_case(to_native(case))
    assert again == case
    assert to_native(again) == to_native(case)


# ---------------------------------------------------------------- docstring examples


@pytest.mark.parametrize("module", ["tabula.errors", "tabula.model.world", "tabula.model.load", "tabula.model.schema"])
def test_docstring_examples(module: str):
    result = doctest.testmod(importlib.import_module(module), verbose=False, report=True)
    assert result.attempted > 0, f"{module} has no docstring examples"
    assert result.failed == 0


def test_load_domain_is_fresh_each_time():
    """No module-level mutable state: two loads are equal but independent objects."""
    a, b = load_domain("home"), load_domain("home")
    assert a == b and a is not b
