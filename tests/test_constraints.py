"""Issue 10, spoken constraints enforced: synthesis treats avoid, forbid and order as hard for every backend, a
sketch that goes against one is an error, patrol is verified, and ``tabula verify`` checks them by default
(docs/semantics.md, "Spoken constraints").

The case files are in tests/cases/ (each also goes through tests/test_closed_loop.py); the variants that must
fail are written from them here.
"""

from __future__ import annotations

import itertools
import json

import pytest
from conftest import REPO
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from reference_hints import command

from tabula.model import (
    ActionCall, Clause, Constraint, GroundAction, Hints, Hole, Penalties, Recording, Region, RegionSketch, SketchPoint, Speech, Trace,
    World, WorldObject,
)
from tabula.model.load import load_case, load_domain
from tabula.program.render import program_from_json
from tabula.session import Session
from tabula.sketch import waypoints_from_regions
from tabula.synthesis import Status, build_problem, evaluate, get_backend
from tabula.synthesis.backends.astar import AStarBackend
from tabula.synthesis.constraints import sketch_conflict, within
from tabula.verify import parse_property, verify_program
from tabula.verify.report import constraint_property

CASES = REPO / "tests" / "cases"
HOME = load_domain("home")
WORLD = World(regions=(
    Region(name="home base"),
    Region(name="garage", objects=(WorldObject(name="car", objects=(WorldObject(name="groceries"),)),)),
    Region(name="kitchen", objects=(WorldObject(name="cabinets"),)),
    Region(name="hallway"),
    Region(name="bedroom", objects=(WorldObject(name="toy"), WorldObject(name="chest"))),
))


def avoid(*places: str, text: str = "don't go there") -> Constraint:
    return Constraint(kind="avoid", places=places, text=text)


def order(first: str, then: str) -> Constraint:
    return Constraint(kind="order", places=(first, then), text=f"not {then} before {first}")


def forbid(action: str, *args) -> Constraint:
    return Constraint(kind="forbid", action=ActionCall(action=action, args=tuple(args)), text=f"never {action}")


def hints(*commands, detached: tuple[str, ...] = ()) -> Hints:
    return Hints(clauses=(Clause(text="", kind="command", commands=tuple(commands), detached=detached),))


def problem(sketch, h=None, constraints=(), world=WORLD, **options):
    return build_problem(HOME, world, waypoints_from_regions(sketch), h or hints(), constraints=constraints, **options)


def move(target: str) -> GroundAction:
    return GroundAction(action="moveTo", args=(target,))


def case_json(name: str) -> dict:
    return json.loads((CASES / f"{name}.json").read_text(encoding="utf-8"))


# ---------------------------------------------------------------- what each constraint compiles to


def test_avoid_removes_moves_into_the_place_and_inside_it_and_actions_on_what_is_there():
    free = problem(["home base", "hallway"], hints(command("put", Hole(category="grabbable"), "chest")))
    kept = problem(["home base", "hallway"], hints(command("put", Hole(category="grabbable"), "chest")),
                   [avoid("bedroom")])
    gone = {g.action for g in free.candidates} - {g.action for g in kept.candidates}
    assert move("bedroom") not in gone  # not a move target of this problem in the first place
    assert {move("toy"), move("chest")} <= gone
    assert GroundAction(action="grab", args=("toy",)) in gone  # the toy lies in the bedroom
    assert all(a.action != "put" or {"chest", "toy"} & set(a.args) for a in gone)
    assert "toy" not in kept.move_targets and "chest" not in kept.move_targets
    assert [g.index for g in kept.candidates] == list(range(len(kept.candidates)))
    assert [g.action for g in kept.candidates] == [g.action for g in free.candidates if g.action not in gone]


def test_forbid_removes_the_forbidden_grounded_actions_and_a_hole_matches_any_argument():
    h = hints(command("put", Hole(category="grabbable"), "chest"))
    one = problem(["home base", "bedroom"], h, [forbid("grab", "toy")])
    assert GroundAction(action="grab", args=("toy",)) not in one.by_action
    assert GroundAction(action="grab", args=("groceries",)) in one.by_action
    every = problem(["home base", "bedroom"], h, [forbid("put", Hole(category="grabbable"), "chest")])
    assert not any(g.action.action == "put" and g.action.args[1] == "chest" for g in every.candidates)
    said = problem(["home base", "bedroom"], hints(command("say", Speech(text="Hello  there"))),
                   [forbid("say", Speech(text="hello there"))])
    assert not any(g.action.action == "say" for g in said.candidates), "speech compares without case or spacing"


def test_order_is_one_more_state_variable_set_by_moves_into_the_first_place_and_needed_to_enter_the_second():
    free = problem(["home base", "garage", "kitchen"], hints(command("put", "groceries", "cabinets")))
    p = problem(["home base", "garage", "kitchen"], hints(command("put", "groceries", "cabinets")),
                [order("garage", "kitchen")])
    flag = len(HOME.state)
    assert p.initial_state == free.initial_state + (False,)
    assert p.by_action[move("groceries")].post[-1] == (flag, True), "the groceries lie in the garage"
    assert (flag, True) in p.by_action[move("cabinets")].pre, "the cabinets lie in the kitchen"
    assert (flag, True) not in p.by_action[move("garage")].pre
    assert all((flag, True) not in g.pre for g in p.non_moves)
    assert problem(["garage", "kitchen"], constraints=[order("garage", "kitchen")]).initial_state[-1] is True
    assert problem(["hallway", "kitchen"], constraints=[order("garage", "kitchen")],
                   been_at=["garage"]).initial_state[-1] is True


def test_a_problem_no_constraint_touches_is_the_problem_without_constraints():
    h = hints(command("put", "groceries", "cabinets"))
    free = problem(["home base", "garage", "kitchen"], h)
    far = problem(["home base", "garage", "kitchen"], h, [avoid("hallway"), forbid("say", Speech(text="hi"))])
    assert [g.action for g in far.candidates] == [g.action for g in free.candidates]
    assert far.initial_state == free.initial_state and far.constraints and not free.constraints


def test_a_world_avoid_region_is_excluded_like_a_spoken_avoid():
    world = World(regions=(*WORLD.regions, Region(name="spill", avoid=True, objects=(WorldObject(name="mop"),))))
    p = problem(["home base", "hallway"], hints(detached=("mop",)), world=world)
    assert "mop" not in p.move_targets and not p.detached_matches[0]
    assert AStarBackend().solve(p).status is Status.infeasible


def test_an_item_in_hand_is_not_where_the_world_last_had_it():
    """When you receive the groceries, put them in the cabinets; don't go into the garage (where the car held them)."""
    h = Hints(clauses=(Clause(text="", kind="event", trigger=ActionCall(action="when_receive", args=("groceries",))),
                       Clause(text="", kind="command", commands=(command("put", "groceries", "cabinets"),))))
    p = problem(["home base", "kitchen"], h, [avoid("garage")])
    assert GroundAction(action="put", args=("groceries", "cabinets")) in p.by_action
    assert GroundAction(action="grab", args=("groceries",)) not in p.by_action
    r = _agree(p)
    assert str(r.trace) == "moveTo(cabinets) put(groceries, cabinets)"


def test_the_hints_own_constraints_are_the_default():
    said = Hints(clauses=(Clause(text="", kind="command", constraints=(avoid("toy"),)),))
    assert "toy" not in build_problem(HOME, WORLD, waypoints_from_regions(["home base", "bedroom"]), said).move_targets


# ---------------------------------------------------------------- the checker (rule 8), from the constraints


def _trace(*targets: str, loop=None) -> Trace:
    return Trace(actions=tuple(move(t) for t in targets), first_visits=len(set(targets)), loop_start=loop)


@pytest.mark.parametrize("constraint, targets, words", [
    (avoid("kitchen"), ("garage", "cabinets"), "is at kitchen"),
    (order("garage", "kitchen"), ("cabinets", "garage"), "enters kitchen before garage"),
    (forbid("moveTo", "hallway"), ("hallway", "garage"), "is forbidden"),
])
def test_the_checker_reports_a_broken_constraint_as_a_rule_violation(constraint, targets, words):
    free = problem(["home base", *targets])
    constrained = problem(["home base", *targets], constraints=[constraint])
    trace = _trace(*targets)
    assert evaluate(free, trace).admissible
    violations = [v for v in evaluate(constrained, trace).violations if v.startswith("rule 8:")]
    assert len(violations) == 1 and words in violations[0] and constraint.text in violations[0]


def test_the_checker_reads_the_world_avoid_regions():
    world = World(regions=(*WORLD.regions, Region(name="spill", avoid=True)))
    p = problem(["home base", "spill"], world=world)
    assert evaluate(p, _trace("spill")).violations == [
        "rule 7: moveTo(spill) goes to a place that is not a move target",
        "rule 8: action 1, moveTo(spill), is at spill: the world marks it avoid"]


# ---------------------------------------------------------------- backends agree on constrained problems

CONSTRAINED = [
    (["home base", "garage", "kitchen"], hints(command("put", "groceries", Hole(category="container"))),
     [avoid("cabinets")]),
    (["home base", "kitchen", "hallway", "kitchen"], hints(command("say", Speech(text="hi"))),
     [order("hallway", "kitchen")]),
    (["home base", "bedroom", "kitchen"], hints(command("put", Hole(category="grabbable"), "cabinets")),
     [forbid("grab", "toy"), order("garage", "kitchen")]),
    (["home base", "hallway", "bedroom", "hallway"], hints(command("grab", Hole(category="grabbable"))),
     [forbid("grab", "toy"), avoid("garage")]),
    (["home base", "garage", "kitchen", "garage"], hints(command("put", "groceries", "cabinets")),
     [order("groceries", "cabinets")]),
]


def _agree(p, astar=None):
    """All three backends: the same status and cost, CP-SAT and Z3 the same trace, every trace admissible
    (rule 8 included) and never at an avoided place. Returns the A* result. (An A* run that reaches the limits
    it is given, on generated problems, only has to be sound.)"""
    results = {"astar": (astar or AStarBackend()).solve(p), **{n: get_backend(n).solve(p) for n in ("cpsat", "z3")}}
    if results["astar"].status is Status.timeout:
        results.pop("astar")
    statuses = {r.status for r in results.values()}
    assert len(statuses) == 1, {n: (r.status, r.reason) for n, r in results.items()}
    assert results["cpsat"].trace == results["z3"].trace
    assert len({r.cost for r in results.values()}) == 1
    avoided = [q for c in p.constraints if c.kind == "avoid" for q in c.places]
    avoided += [r.name for r in p.world.regions if r.avoid]
    for name, r in results.items():
        if r.trace is None:
            assert r.reason, name
            continue
        report = evaluate(p, r.trace)
        assert report.admissible, (name, str(r.trace), report.violations)
        assert report.cost == r.cost
        assert not [a for a in r.trace.actions if a.action == "moveTo" for q in avoided if within(p.world, a.args[0], q)]
    return results.get("astar")


@pytest.mark.parametrize("sketch, h, constraints", CONSTRAINED)
def test_backends_agree_on_constrained_problems(sketch, h, constraints):
    free = _agree(problem(sketch, h))
    kept = _agree(problem(sketch, h, constraints))
    if kept.ok:
        assert kept.cost.total >= free.cost.total, "constraints only remove traces"


def test_an_order_constraint_changes_the_answer_of_every_backend():
    """Without the order the cheapest lasso closes at the kitchen; with it the hallway must come first."""
    sketch, h, constraints = CONSTRAINED[1]
    assert str(_agree(problem(sketch, h)).trace).startswith("moveTo(kitchen)")
    assert str(_agree(problem(sketch, h, constraints)).trace).startswith("moveTo(hallway)")


ROOMS = ("kitchen", "garage", "bedroom", "hallway")
PLACES = ROOMS + ("toy", "chest", "cabinets", "groceries")
SMALL_HINTS = (
    command("put", "groceries", Hole(category="container")),
    command("put", Hole(category="grabbable"), "chest"),
    command("grab", Hole(category="grabbable")),
    command("say", Speech(text="hi")),
)
FORBIDS = (forbid("grab", "toy"), forbid("grab", Hole(category="grabbable")), forbid("put", Hole(category="grabbable"), "cabinets"),
           forbid("say", Speech(text="HI")), forbid("moveTo", "hallway"))
SMALL_HOME = HOME.model_copy(update={"catalog": tuple(e for e in HOME.catalog if e.name in set(PLACES) | {"home base"})})


@st.composite
def constrained_problems(draw, max_waypoints: int = 3):
    rooms = draw(st.lists(st.sampled_from(ROOMS), min_size=2, max_size=3, unique=True))
    placed = draw(st.lists(st.sampled_from(("toy", "chest", "cabinets", "groceries")), max_size=3, unique=True))
    where = {o: draw(st.sampled_from(rooms)) for o in placed}
    marked = draw(st.lists(st.sampled_from(rooms), max_size=1))  # a region the world marks avoid
    world = World(regions=(Region(name="home base"), *(Region(name=r, avoid=r in marked, objects=tuple(
        WorldObject(name=o) for o in placed if where[o] == r)) for r in rooms)))
    sketch = draw(st.lists(st.sampled_from(rooms), min_size=1, max_size=max_waypoints))
    chosen = draw(st.lists(st.sampled_from(SMALL_HINTS), max_size=1))
    said = draw(st.lists(st.one_of(
        st.builds(lambda p: avoid(p), st.sampled_from(PLACES)),
        st.sampled_from(FORBIDS),
        st.builds(order, st.sampled_from(PLACES), st.sampled_from(PLACES)),
    ), min_size=1, max_size=3))
    been = draw(st.lists(st.sampled_from(PLACES), max_size=1))
    rejoin = draw(st.lists(st.sampled_from(rooms), max_size=1))
    assume(sketch_conflict(said, world, "home base", sketch, been) is None)  # a session refuses it (bad input)
    return build_problem(SMALL_HOME, world, waypoints_from_regions(["home base", *sketch]), hints(*chosen),
                         Penalties(), rejoin=rejoin, constraints=said, been_at=been)


@settings(max_examples=120, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(constrained_problems())
def test_backends_agree_on_random_constrained_problems(p):
    _agree(p, AStarBackend(node_limit=20_000, time_limit=5))


def _brute_force(free, constrained, max_len: int):
    """The best (cost, length, actions) over every trace of ``free``'s candidates of at most ``max_len`` actions
    that the checker admits for ``constrained`` (rule 8 read from the constraints)."""
    best = None
    for n in range(1, max_len + 1):
        for seq in itertools.product(free.candidates, repeat=n):
            if not seq[0].is_move:
                continue
            actions = tuple(g.action for g in seq)
            for trace in _variants(actions, rejoin=bool(free.rejoin) and seq[-1].is_move):
                report = evaluate(constrained, trace)
                if report.admissible and (best is None or (report.cost.total, n) < best[:2]):
                    best = (report.cost.total, n, actions)
    return best


def _variants(actions: tuple[GroundAction, ...], rejoin: bool):
    """The traces these actions can be: a path or lasso, and, ending with a move, a rejoin."""
    moves = [a.args[0] for a in actions if a.action == "moveTo"]
    for joins in (False, True) if rejoin else (False,):
        own = moves[:-1] if joins else moves
        firsts = list(dict.fromkeys(own))
        revisit = next((m for i, m in enumerate(own) if m in own[:i]), None)
        yield Trace(actions=actions, first_visits=len(firsts), rejoins=joins,
                    loop_start=firsts.index(revisit) if revisit is not None else None)


@settings(max_examples=80, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(constrained_problems(max_waypoints=2))
def test_the_compiled_problem_is_exact_against_brute_force(p):
    """The compilation removes exactly the traces rule 8 rejects: the constrained optimum is the best trace of
    the unconstrained candidates that the checker admits under the constraints."""
    free = build_problem(SMALL_HOME, p.world, waypoints_from_regions([p.start, *p.waypoints]), hints(*p.hints),
                         Penalties(), rejoin=p.rejoin, constraints=())
    result = AStarBackend().solve(p)
    best = _brute_force(free, p, 3)
    if result.status is Status.infeasible:
        assert best is None
    elif best is not None and len(result.trace.actions) <= 3:
        assert (result.cost.total, len(result.trace.actions)) == best[:2]


# ---------------------------------------------------------------- sketch conflicts


def test_a_sketch_through_an_avoided_place_or_against_an_order_is_a_conflict():
    assert sketch_conflict([avoid("kitchen")], WORLD, "home base", ["garage", "cabinets"]).describe() == \
        "the sketch goes to cabinets, inside kitchen"
    assert sketch_conflict([avoid("kitchen")], WORLD, "home base", ["garage", "hallway"]) is None
    c = sketch_conflict([order("garage", "kitchen")], WORLD, "home base", ["kitchen", "garage"])
    assert c.describe() == "the sketch goes to kitchen before it has been to garage"
    assert sketch_conflict([order("garage", "kitchen")], WORLD, "home base", ["garage", "kitchen"]) is None
    assert sketch_conflict([order("garage", "kitchen")], WORLD, "home base", ["kitchen"], been_at=["garage"]) is None
    assert sketch_conflict([order("groceries", "kitchen")], WORLD, "home base", ["garage", "kitchen"]) is None, \
        "the garage holds the groceries: the sketch may have been there"
    world = World(regions=(*WORLD.regions, Region(name="spill", avoid=True)))
    found = sketch_conflict([], world, "spill", ["garage"])
    assert (found.region, found.place, found.constraint) == ("spill", "spill", None)


# ---------------------------------------------------------------- through the CLI


def _states_at(program_json: str, place: str, world: World) -> list[str]:
    program = program_from_json(program_json)
    return [s.location for s in program.states if within(world, s.location, place)]


def test_dont_go_into_the_kitchen_with_a_sketch_that_avoids_it(run_cli, tmp_path):
    path = CASES / "avoid_kitchen.json"
    r = run_cli("synthesize", path, "--format", "json", "-o", tmp_path / "p.json")
    assert r.code == 0, r.err
    world = load_case(path).world
    text = (tmp_path / "p.json").read_text()
    assert _states_at(text, "kitchen", world) == [] and "put(groceries, chest)" in "\n".join(
        run_cli("synthesize", path).out)
    assert [c.property for c in program_from_json(text).constraints] == ["always !at(kitchen)"]
    v = run_cli("verify", path)
    assert v.code == 0 and "property 1: always !at(kitchen) (said: \"don't go into the kitchen\"): holds" in v.out
    assert run_cli("verify", tmp_path / "p.json").code == 0


def test_without_the_constraint_the_groceries_go_into_the_cabinets(run_cli, write_case):
    data = case_json("avoid_kitchen")
    data["recordings"][0]["utterance"] = "Put the groceries away."
    out = "\n".join(run_cli("synthesize", write_case(data)).out)
    assert "at cabinets: put(groceries, cabinets)" in out


def test_dont_go_into_the_kitchen_with_a_sketch_through_it_is_an_error(run_cli, write_case):
    data = case_json("avoid_kitchen")
    data["recordings"][0]["sketch"] = ["home base", "garage", "kitchen"]
    r = run_cli("synthesize", write_case(data))
    assert r.code == 2 and r.out == [] and len(r.err) == 1
    assert r.err[0] == ("tabula synthesize: error: recordings[0].sketch: the sketch goes to kitchen, but its utterance "
                        "says \"don't go into the kitchen\" (always !at(kitchen)): the spoken and the sketched intent "
                        "disagree (got 'kitchen')")
    assert run_cli("verify", write_case(data)).code == 2


def test_stay_away_from_the_spill_never_visits_it_and_does_not_detach_it(run_cli, tmp_path):
    path = CASES / "stay_away_spill.json"
    case = load_case(path)
    session = Session.from_case(case)
    assert "spill" not in session.outcomes[0].hints.detached
    assert "spill" not in session.outcomes[0].problem.move_targets
    r = run_cli("synthesize", path, "--format", "json", "-o", tmp_path / "p.json")
    assert r.code == 0 and _states_at((tmp_path / "p.json").read_text(), "spill", case.world) == []
    v = run_cli("verify", path)
    assert v.code == 0
    assert "property 1: always !at(spill) (said: 'stay away from the spill'): holds" in v.out
    assert "property 2: always !at(wet_zone) (the world marks wet_zone avoid): holds" in v.out


def test_an_order_constraint_the_sketch_keeps(run_cli):
    path = CASES / "order_garage_kitchen.json"
    out = run_cli("synthesize", path).out
    assert out.index("  1. at garage: (nothing)") < out.index("  2. at kitchen: (nothing)")
    v = run_cli("verify", path, "--format", "json")
    [prop] = json.loads("\n".join(v.out))["properties"]
    assert v.code == 0 and prop["holds"] and prop["property"] == "(!at(kitchen) until at(garage)) | always !at(kitchen)"
    assert prop["from"] == "said: 'not go to the kitchen until you have been to the garage'"


def test_an_order_constraint_the_sketch_breaks_is_an_error(run_cli, write_case):
    data = case_json("order_garage_kitchen")
    data["recordings"][0]["sketch"] = ["home base", "kitchen", "garage"]
    r = run_cli("synthesize", write_case(data))
    assert r.code == 2 and len(r.err) == 1
    assert "recordings[0].sketch: the sketch goes to kitchen before it has been to garage" in r.err[0]
    assert "'not go to the kitchen until you have been to the garage'" in r.err[0]


def test_never_grab_the_toy_fills_the_hole_with_another_item(run_cli, write_case):
    path = CASES / "forbid_toy.json"
    out = run_cli("synthesize", path).out
    steps = "\n".join(line for line in out if not line.startswith("keeps: "))
    assert "grab(toy)" not in steps and "put(groceries_cold, chest)" in steps
    assert out[-1] == 'keeps: always !grab(toy) (said: "Never grab the toy")'  # the constraint is shown
    data = case_json("forbid_toy")
    data["recordings"][0]["utterance"] = "Put something in the chest."
    assert "put(toy, chest)" in "\n".join(run_cli("synthesize", write_case(data)).out), "the hole would take the toy"
    assert run_cli("verify", path).code == 0


def test_never_grab_the_toy_when_the_toy_is_named_is_infeasible_naming_the_constraint(run_cli, write_case):
    data = case_json("forbid_toy")
    data["recordings"][0]["utterance"] = "Put the toy in the chest. Never grab the toy."
    r = run_cli("synthesize", write_case(data), "--no-feedback")
    assert r.code == 1 and r.out == []
    assert r.err[-1].startswith("tabula synthesize: recording 0 has no admissible trace: ")
    assert r.err[-1].endswith("the spoken constraint 'Never grab the toy' (always !grab(toy)) rules out every trace")


def test_a_world_avoid_region_in_the_sketch_is_an_error(run_cli, write_case):
    data = case_json("stay_away_spill")
    data["recordings"][0]["sketch"] = ["cashiers", "wet_zone", "beverages_section"]
    r = run_cli("synthesize", write_case(data))
    assert r.code == 2 and r.err == ["tabula synthesize: error: recordings[0].sketch: the sketch goes to wet_zone, "
                                     "which the world marks avoid (a no-go zone) (got 'wet_zone')"]


def test_entering_a_world_avoid_region_fails_verification():
    """A program that enters a region (synthesized before the world marked it avoid) fails ``tabula verify``."""
    data = case_json("stay_away_spill")
    data["recordings"][0]["sketch"] = ["cashiers", "aisle_2", "wet_zone"]
    data["world"]["regions"][-1] = "wet_zone"
    from tabula.model.load import parse_case

    case = parse_case(data, name="x")
    program = Session.from_case(case).program
    marked = load_case(CASES / "stay_away_spill.json").world
    report = verify_program(program, case.domain, world=marked)
    assert not report.ok and [(r.property.text, r.holds) for r in report.properties] == [
        ("always !at(spill)", True), ("always !at(wet_zone)", False)]
    assert report.origin(1) == "the world marks wet_zone avoid"
    assert verify_program(program, case.domain, world=marked, constraints=False).ok


def test_a_branch_constraint_binds_the_main_program(run_cli, write_case):
    path = CASES / "branch_constraint.json"
    out = run_cli("synthesize", path).out
    steps = "\n".join(line for line in out if not line.startswith("keeps: "))
    assert "grab(toy)" not in steps and "put(groceries_cold, chest)" in steps
    assert out[-1] == 'keeps: always !grab(toy) (said: "Never grab the toy")'  # the constraint is shown
    data = case_json("branch_constraint")
    data["recordings"][1]["sketch"] = ["bedroom", "hallway"]
    data["recordings"][1]["utterance"] = "When I say stop, go to the hallway."
    assert "put(toy, chest)" in "\n".join(run_cli("synthesize", write_case(data)).out)


def test_a_branch_constraint_against_the_main_sketch_names_the_branch(run_cli, write_case):
    data = case_json("branch_constraint")
    data["recordings"][1]["utterance"] = "When I say stop, go to the hallway. Stay out of the bedroom."
    r = run_cli("synthesize", write_case(data))
    assert r.code == 2 and r.err[0].startswith(
        "tabula synthesize: error: recordings[0].sketch: the sketch goes to bedroom, but recording 1 says "
        "'Stay out of the bedroom' (always !at(bedroom))")


def test_a_patrol_is_verified_not_enforced(run_cli, write_case):
    path = CASES / "patrol_loop.json"
    v = run_cli("verify", path)
    assert v.code == 0 and v.out[-2].endswith("(said: 'Keep checking the hallway and the kitchen'): holds")
    data = case_json("patrol_loop")
    data["recordings"][0]["sketch"] = ["home base", "hallway", "kitchen"]
    r = run_cli("synthesize", write_case(data), "--no-feedback")
    assert r.code == 1 and r.out == []
    assert r.err == ["tabula synthesize: recording 0 has no admissible trace: the program does not keep the spoken "
                     "constraint 'Keep checking the hallway and the kitchen' (always eventually at(hallway) & always "
                     "eventually at(kitchen)): a run ends waiting at kitchen forever; sketch a loop through hallway "
                     "and kitchen"]
    assert run_cli("verify", write_case(data)).code == 1


def test_verify_checks_the_program_file_constraints_unless_told_not_to(run_cli, tmp_path):
    target = tmp_path / "p.json"
    assert run_cli("synthesize", CASES / "forbid_toy.json", "--format", "json", "-o", target).code == 0
    data = json.loads(target.read_text())
    data["states"][1]["actions"][0]["args"] = ["toy"]
    data["states"][1]["actions"][1]["args"][0] = "toy"  # grab(toy); put(toy, chest): what the person forbade
    broken = tmp_path / "broken.json"
    broken.write_text(json.dumps(data))
    v = run_cli("verify", broken)
    assert v.code == 1 and "property 1: always !grab(toy) (said: 'Never grab the toy'): FAILS" in v.out
    skipped = run_cli("verify", broken, "--no-constraints")
    assert skipped.code == 0 and not any(line.startswith("property") for line in skipped.out)


# ---------------------------------------------------------------- the session: program-wide, re-synthesized


def _sketch(*regions: str) -> RegionSketch:
    return RegionSketch(points=tuple(SketchPoint(region=r) for r in regions))


def _session(name: str) -> Session:
    return Session.from_case(load_case(CASES / f"{name}.json"))


def test_constraints_are_program_wide_and_removing_the_recording_that_said_one_drops_it():
    session = _session("branch_constraint")
    assert [c.text for c in session.constraints] == ["Never grab the toy"]
    assert session.outcomes[0].problem.constraints == session.constraints
    assert session.program.constraints == session.constraints
    session.remove_recording(1)
    assert session.constraints == () and session.program.constraints == ()
    assert "grab(toy)" in str(session.outcomes[0].result.trace)


def test_a_branch_that_makes_the_program_keep_a_patrol_lifts_the_refusal():
    data = case_json("patrol_loop")
    data["recordings"][0]["sketch"] = ["home base", "hallway", "kitchen"]
    from tabula.model.load import parse_case

    session = Session.from_case(parse_case(data, name="x"))
    assert session.failed.index == 0 and session.failed.liveness and session.program is None
    session.add_recording(Recording(utterance="Go to the hallway.", sketch=_sketch("kitchen", "hallway")))
    assert session.failed is None and session.program.recordings[1].rejoins == "r0v0"


def test_a_sketch_conflict_leaves_the_session_as_it_was():
    session = _session("forbid_toy")
    before = (session.program, session.constraints)
    with pytest.raises(Exception, match="the spoken and the sketched intent disagree"):
        session.add_recording(Recording(utterance="When I say go, go to the hallway. Don't go into the bedroom.",
                                        sketch=_sketch("bedroom", "hallway")))
    assert (session.program, session.constraints) == before and len(session.recordings) == 1


def test_a_rejoin_that_would_break_an_order_is_ruled_out():
    """The 'whenever' branch is heard at the start too, before the garage: rejoining the hallway state would lead on
    to the kitchen without the garage."""
    world = World(regions=(Region(name="home base"), Region(name="garage"), Region(name="kitchen"),
                           Region(name="hallway"), Region(name="bedroom")))
    from tabula.model import Case

    case = Case(domain=HOME, world=world, recordings=(
        Recording(utterance="Go to the kitchen.", sketch=_sketch("home base", "garage", "hallway", "kitchen")),
        Recording(utterance="Whenever I say go, go to the bedroom. Do not go to the kitchen until you have been to the "
                            "garage.", sketch=_sketch("home base", "bedroom", "hallway")),
    ))
    session = Session.from_case(case)
    assert session.failed is None and session.outcomes[1].ruled_out
    assert "a run breaks the spoken constraint" in session.outcomes[1].ruled_out[0]
    report = verify_program(session.program, HOME, world=session.world)
    assert report.ok and len(report.properties) == 1


# ---------------------------------------------------------------- the properties


@pytest.mark.parametrize("constraint", [
    avoid("kitchen", "home base"), order("garage", "kitchen"), forbid("put", Hole(category="grabbable"), "chest"),
    forbid("say", Speech(text="hello there")), forbid("grab"), Constraint(kind="patrol", places=("hallway", "kitchen")),
])
def test_a_constraint_property_is_its_text_parsed(constraint):
    assert constraint_property(constraint) == parse_property(constraint.property, HOME)


def test_a_constraint_property_works_for_a_name_the_syntax_cannot_spell():
    prop = constraint_property(avoid("room (east)"))
    assert prop.text == "always !at(room (east))" and prop.formula.f.f.name == "room (east)"


def test_a_patrol_until_an_event_is_kept_by_a_run_that_hears_it(run_cli, write_case):
    """"Patrol ... until I say stop": the loop stops on "stop", and the patrol holds on every run that never hears it."""
    case = json.loads((REPO / "tests" / "language" / "worlds" / "home.json").read_text(encoding="utf-8"))
    case["recordings"] = [{"utterance": "Patrol the hallway and the living room until I say stop",
                           "sketch": ["home base", "hallway", "living room", "hallway"]}]
    path = write_case(case)
    r = run_cli("synthesize", path)
    assert r.code == 0, r.err
    assert '  at any of these steps, on hear "stop": stop there' in r.out and "  then repeat from hallway" in r.out
    keeps = "(always eventually at(hallway) & always eventually at(living room)) | eventually event(hear:stop)"
    assert r.out[-1] == f'keeps: {keeps} (said: "Patrol the hallway and the living room")'
    v = run_cli("verify", path)
    assert v.code == 0 and f"property 1: {keeps} (said: 'Patrol the hallway and the living room'): holds" in v.out, v.out
    case["recordings"][0]["sketch"] = ["home base", "hallway", "living room"]  # no loop: a run waits forever
    r = run_cli("synthesize", write_case(case))
    assert r.code == 1 and "does not keep the spoken constraint" in r.err[-1], r.err
