"""Synthesis core: problem grounding, the A* reference search, infeasibility reasons, the checker.

Generated problems are checked against a brute-force enumeration of every trace up to a small
length, judged by the independent checker: A* must find the same minimum (cost, length, order).
"""

from __future__ import annotations

import itertools

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from problems import reference_examples
from reference_hints import HELLO, PUT_AWAY, REFERENCE_HINTS, command

from tabula.errors import DomainError
from tabula.model import (
    ActionCall, Clause, CommandHint, GroundAction, Hints, Hole, Penalties, Region, Speech, Trace, World, WorldObject,
)
from tabula.model.load import load_domain
from tabula.sketch import waypoints_from_regions
from tabula.synthesis import Status, build_problem, evaluate, get_backend, solve
from tabula.synthesis.backends.astar import AStarBackend
from tabula.synthesis.search.bounds import Bounds
from tabula.synthesis.search.certificate import is_least
from tabula.synthesis.search.tables import Tables

HOME = load_domain("home")


def home_world(**extra: tuple[str, ...]) -> World:
    """The reference home world; ``extra`` adds objects to regions."""
    regions = {
        "kitchen": ("cabinets",), "garage": (), "living room": ("countertop",), "bedroom": ("person",),
        "home base": (),
    }
    for region, objects in extra.items():
        regions[region.replace("_", " ")] = regions.get(region.replace("_", " "), ()) + objects
    built = []
    for name, objects in regions.items():
        objs = tuple(WorldObject(name=o) for o in objects)
        if name == "garage":
            objs = (WorldObject(name="car", objects=(WorldObject(name="groceries"),)),) + objs
        built.append(Region(name=name, objects=objs))
    return World(regions=tuple(built))


def hints(*commands: CommandHint, detached: tuple[str, ...] = (), trigger: ActionCall | None = None) -> Hints:
    clauses = [Clause(text="", kind="command", commands=commands, detached=detached)]
    if trigger:
        clauses.insert(0, Clause(text="", kind="event", trigger=trigger))
    return Hints(clauses=tuple(clauses))


def problem(sketch, h: Hints, world: World | None = None, penalties: Penalties | None = None, rejoin=()):
    return build_problem(HOME, world or home_world(), waypoints_from_regions(sketch), h, penalties, rejoin=rejoin)


# ---------------------------------------------------------------- grounding


def test_move_targets_follow_rule_7():
    p = problem(["home base", "garage", "kitchen"], hints(PUT_AWAY))
    # waypoints, objects inside them, named entities, catalog entities of the hole's category, in catalog order
    assert p.move_targets == ("garage", "kitchen", "groceries", "countertop", "cabinets", "chest", "car")


def test_candidates_are_sorted_in_tie_breaking_order():
    p = problem(["home base", "garage"], hints(PUT_AWAY))
    keys = [p.sort_key(g) for g in p.candidates]
    assert keys == sorted(keys)
    assert p.candidates[-1].is_move and not p.candidates[0].is_move


def test_speech_comes_only_from_the_words():
    p = problem(["home base", "kitchen"], hints(HELLO))
    speeches = {a.args[0].text for a in (g.action for g in p.candidates) if a.action == "say"}
    assert speeches == {"hello"}


def test_hint_naming_an_unknown_action_is_bad_input():
    bad = hints(command("fly", "kitchen"))
    with pytest.raises(DomainError) as info:
        problem(["home base", "kitchen"], bad)
    assert info.value.field == "hints[0].alternatives[0].action" and info.value.value == "fly"


def test_initial_state_is_the_domain_state_at_the_start_point():
    p = problem(["garage", "kitchen"], hints())
    state = dict(zip((v.name for v in HOME.state), p.initial_state))
    assert state["currLocation"] == "garage" and state["carryingItem"] == "" and state["canTravel"] is True


# ---------------------------------------------------------------- the reference search


@pytest.mark.parametrize("example", reference_examples(), ids=lambda e: e.id)
def test_reference_problems_solve_optimally_and_pass_the_checker(example):
    result = AStarBackend().solve(example.problem)
    assert result.status is Status.optimal
    report = evaluate(example.problem, result.trace)
    assert report.admissible, report.violations
    assert report.cost == result.cost


def test_solving_is_deterministic():
    p = problem(["home base", "garage", "kitchen", "garage"], REFERENCE_HINTS["when I arrive bring them in"])
    first = solve(p)
    assert all(solve(p).trace == first.trace for _ in range(3))


def test_hole_filled_in_catalog_order():
    # groceries_cold precedes groceries in the catalog; neither is in this world, so both cost a creation
    world = World(regions=(Region(name="garage", objects=(WorldObject(name="car"),)), Region(name="kitchen", objects=(WorldObject(name="cabinets"),))))
    r = solve(problem(["garage", "garage", "kitchen"], REFERENCE_HINTS["when I arrive bring them in"], world))
    assert r.trace.actions[1] == GroundAction(action="grab", args=("groceries_cold",))
    assert r.created == (("groceries_cold", "garage"),)


def test_cost_breakdown_counts_each_penalty():
    pen = Penalties(creation=3, duplicate_creation=5, new_action=2, empty_waypoint=1)
    sketch = ["home base", "bedroom", "kitchen", "hallway", "living room"]
    world = home_world(hallway=(), living_room=("chest",))
    r = solve(problem(sketch, REFERENCE_HINTS["put the toys in the chest"], world, pen))
    # grab + put (2 x 2), toy created (3), kitchen and hallway empty (2 x 1)
    assert (r.cost.actions, r.cost.creations, r.cost.duplicate_creations, r.cost.empty_waypoints) == (4, 3, 0, 2)
    assert r.cost.total == 9


def test_expensive_empty_waypoints_are_filled_with_actions():
    # when an empty visit costs more than an action, the cheapest trace does something at every visit
    pen = Penalties(creation=3, duplicate_creation=5, new_action=2, empty_waypoint=7)
    sketch = ["home base", "bedroom", "kitchen", "hallway", "living room"]
    world = home_world(hallway=(), living_room=("chest",))
    p = problem(sketch, REFERENCE_HINTS["put the toys in the chest"], world, pen)
    r = solve(p)
    assert r.cost.empty_waypoints == 0 and r.cost.total == 14
    assert evaluate(p, r.trace).admissible


def test_duplicate_creation_penalty_for_a_user_placed_object():
    # with moves to named entities forbidden by cost, using the user's cabinets away from them re-creates them
    pen = Penalties(creation=1, duplicate_creation=1, new_action=1, empty_waypoint=10)
    p = problem(["home base", "garage"], hints(command("grab", "cabinets")), penalties=pen)
    r = solve(p)
    # grab(cabinets) at the garage: cabinets is placed by the user in the kitchen: creation + duplicate
    assert r.trace.actions == (GroundAction(action="moveTo", args=("garage",)), GroundAction(action="grab", args=("cabinets",)))
    assert (r.cost.creations, r.cost.duplicate_creations) == (1, 1) and r.created == (("cabinets", "garage"),)


def test_revisit_closes_a_lasso():
    r = solve(problem(["home base", "garage", "kitchen", "garage"], hints(PUT_AWAY)))
    assert r.trace.loop_start == 0 and r.trace.first_visits == 2
    assert len(r.trace.actions) == 8  # two first visits and their replay


def test_attached_recording_may_rejoin_an_existing_state():
    p = problem(["person", "visitor center", "entrance"], hints(),
                World(regions=(Region(name="entrance", objects=(WorldObject(name="person"),)), Region(name="visitor center"))),
                rejoin=("person",))
    r = solve(p)
    assert r.trace.rejoins and r.trace.actions[-1].args == ("person",)
    assert r.cost.total == 1  # only the visitor center visit, empty


# ---------------------------------------------------------------- infeasibility


def test_speech_hole_is_never_invented():
    r = solve(problem(["home base", "kitchen"], hints(command("say", Hole(category="content")))))
    assert r.status is Status.infeasible and "core command 1" in r.reason and r.trace is None


def test_detached_entity_no_action_takes():
    # a story is no place to move to; without a tell action nothing can take it
    no_tell = HOME.model_copy(update={"actions": tuple(a for a in HOME.actions if a.name != "tell")})
    p = build_problem(no_tell, home_world(), waypoints_from_regions(["home base", "kitchen"]), hints(detached=("Hamlet",)))
    r = solve(p)
    assert r.status is Status.infeasible and "'Hamlet'" in r.reason


def test_precondition_that_never_holds():
    office = load_domain("office")
    world = World(regions=(Region(name="hall"),))
    # office: tell needs interruptable, which only wait_for_acknowledge sets; at a location that is not 'person'
    # the tell can never run: currLocation must be the entity 'person' and no move target is 'person'
    p = build_problem(office, world, waypoints_from_regions(["hall", "hall"]),
                      hints(command("tell", "Hamlet", "Cinderella")))
    r = solve(p)
    assert r.status is Status.infeasible
    assert "core command 1" in r.reason


def test_precondition_on_a_place_outside_the_move_targets():
    # tell needs currLocation == person; no move target is 'person' when the sketch avoids the bedroom
    r = solve(problem(["home base", "garage", "kitchen"], hints(command("tell", "Cinderella"))))
    assert r.status is Status.infeasible and "core command 1 (tell(Cinderella))" in r.reason


def test_a_limit_returns_the_best_trace_with_its_gap_not_a_hang():
    p = problem(["home base", "garage", "kitchen", "garage"], hints(PUT_AWAY))
    r = AStarBackend(node_limit=1).solve(p)
    assert r.status is Status.feasible and r.reason.startswith("search limit reached")
    assert evaluate(p, r.trace).admissible
    assert r.stats.lower_bound is not None and r.gap == r.cost.total - r.stats.lower_bound >= 0


def test_a_limit_before_any_trace_is_a_timeout():
    p = problem(["home base", "garage", "kitchen", "garage"], hints(PUT_AWAY))
    r = AStarBackend(node_limit=0).solve(p, time_limit=0.000001)
    assert r.status is Status.timeout and r.trace is None and r.gap is None


def test_unknown_backend_is_reported():
    from tabula.errors import BackendError

    with pytest.raises(BackendError, match="unknown backend 'simplex'"):
        get_backend("simplex")


# ---------------------------------------------------------------- the checker


def test_checker_accepts_the_optimal_trace_and_recomputes_its_cost():
    p = problem(["home base", "garage", "kitchen", "garage"], hints(PUT_AWAY))
    r = solve(p)
    report = evaluate(p, r.trace)
    assert report.admissible and report.cost.total == 2


def _mutations(p, trace: Trace):
    acts = list(trace.actions)
    yield "dropped grab", trace.model_copy(update={"actions": tuple(a for a in acts if a.action != "grab")})
    yield "empty", Trace()
    yield "no loop start", trace.model_copy(update={"loop_start": None})
    yield "starts with an action", trace.model_copy(update={"actions": tuple(acts[1:])})
    yield "wrong first-visit count", trace.model_copy(update={"first_visits": 3})
    yield "stopped early", trace.model_copy(update={"actions": tuple(acts[:4]), "loop_start": None})
    swapped = [GroundAction(action="moveTo", args=("bedroom",)) if a.args == ("cabinets",) and a.action == "moveTo" else a for a in acts]
    yield "wrong waypoint", trace.model_copy(update={"actions": tuple(swapped)})
    replay = acts[:6] + [GroundAction(action="say", args=(Speech(text="hello"),))] + acts[6:]
    yield "inconsistent revisit", trace.model_copy(update={"actions": tuple(replay)})
    yield "goes on after done", trace.model_copy(update={"actions": tuple(acts + acts[:2])})
    idle = acts[:2] + [GroundAction(action="idle", args=())] + acts[2:]
    yield "a no-op", trace.model_copy(update={"actions": tuple(idle)})
    car = [GroundAction(action="grab", args=("car",)) if a.action == "grab" else a for a in acts]
    yield "an argument of another category", trace.model_copy(update={"actions": tuple(car)})
    said = [GroundAction(action="grab", args=(Speech(text="groceries"),)) if a.action == "grab" else a for a in acts]
    yield "speech for an entity", trace.model_copy(update={"actions": tuple(said)})


@pytest.mark.parametrize("name", ["dropped grab", "empty", "no loop start", "starts with an action",
                                  "wrong first-visit count", "stopped early", "wrong waypoint",
                                  "inconsistent revisit", "goes on after done", "a no-op",
                                  "an argument of another category", "speech for an entity"])
def test_checker_rejects_broken_traces(name):
    p = problem(["home base", "garage", "kitchen", "garage"], hints(PUT_AWAY))
    trace = solve(p).trace
    broken = dict(_mutations(p, trace))[name]
    assert not evaluate(p, broken).admissible


@pytest.mark.parametrize("name", ["a no-op", "an argument of another category", "speech for an entity"])
def test_checker_rejects_actions_that_are_not_candidates(name):
    """``idle`` is a no-op and ``car`` is not grabbable: neither is a candidate, whatever the rest."""
    p = problem(["home base", "garage", "kitchen", "garage"], hints(PUT_AWAY))
    broken = dict(_mutations(p, solve(p).trace))[name]
    violations = evaluate(p, broken).violations
    assert len(violations) == 1 and "is not a candidate" in violations[0]


def test_a_world_object_a_command_names_is_a_candidate_argument():
    """A world object the catalog lacks is an argument where a command names it (here: car)."""
    p = problem(["home base", "garage"], hints(command("grab", "car")))
    r = solve(p)
    assert r.status is Status.optimal and GroundAction(action="grab", args=("car",)) in r.trace.actions
    assert evaluate(p, r.trace).admissible


# ---------------------------------------------------------------- generated problems vs brute force


def brute_force(p, max_len: int):
    """Every admissible trace of at most ``max_len`` actions, judged by the checker; the best by
    (cost, length, order) and whether any was found."""
    best = None
    for n in range(1, max_len + 1):
        for seq in itertools.product(p.candidates, repeat=n):
            if not seq[0].is_move:
                continue
            actions = tuple(g.action for g in seq)
            for trace in _trace_variants(p, actions):
                report = evaluate(p, trace)
                if report.admissible:
                    key = (report.cost.total, n, tuple(g.index for g in seq))
                    if best is None or key < best:
                        best = key
    return best


def _trace_variants(p, actions):
    """The metadata a trace of these actions could carry (first visits, loop start, rejoin)."""
    moves = [a.args[0] for a in actions if a.action == p.domain.move_action]
    firsts = list(dict.fromkeys(moves))
    revisit = next((m for i, m in enumerate(moves) if m in moves[:i]), None)
    loop = firsts.index(revisit) if revisit is not None else None
    yield Trace(actions=actions, first_visits=len(firsts), loop_start=loop)


SMALL_WORLD = World(regions=(
    Region(name="a", objects=(WorldObject(name="cabinets"),)),
    Region(name="b", objects=(WorldObject(name="groceries"),)),
    Region(name="c"),
))

HINT_CHOICES = [
    command("put", "groceries", Hole(category="container")),
    command("grab", "groceries"),
    command("say", Speech(text="hi")),
    command("put", Hole(category="grabbable"), "cabinets"),
]


@st.composite
def small_problems(draw):
    sketch = draw(st.lists(st.sampled_from(["a", "b", "c"]), min_size=1, max_size=3))
    chosen = draw(st.lists(st.sampled_from(range(len(HINT_CHOICES))), max_size=1))
    detached = draw(st.lists(st.sampled_from(["cabinets", "c"]), max_size=1, unique=True))
    pen = Penalties(**{k: draw(st.integers(0, 2)) for k in ("creation", "duplicate_creation", "new_action", "empty_waypoint")})
    h = Hints(clauses=(Clause(text="", kind="command", commands=tuple(HINT_CHOICES[i] for i in chosen), detached=tuple(detached)),))
    p = build_problem(HOME.model_copy(update={"catalog": tuple(e for e in HOME.catalog if e.name in {"groceries", "cabinets", "a", "b", "c"})}),
                      SMALL_WORLD, waypoints_from_regions(["c", *sketch]), h, pen)
    return p


@settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems())
def test_astar_matches_brute_force_on_generated_problems(p):
    result = AStarBackend(time_limit=20).solve(p)
    bound = 4
    best = brute_force(p, bound)
    if result.status is Status.infeasible:
        assert best is None
        return
    assert result.status is Status.optimal
    report = evaluate(p, result.trace)
    assert report.admissible, report.violations
    if best is not None:
        assert result.cost.total <= best[0]
        if len(result.trace.actions) <= bound:
            assert (result.cost.total, len(result.trace.actions)) == best[:2]
            assert tuple(p.by_action[a].index for a in result.trace.actions) == best[2]


def optimal_traces(p, cost: int, length: int) -> list[tuple[int, ...]]:
    """Every admissible trace of ``length`` actions that costs ``cost``, as candidate indices (brute force)."""
    found = []
    for seq in itertools.product(p.candidates, repeat=length):
        if not seq[0].is_move:
            continue
        for trace in _trace_variants(p, tuple(g.action for g in seq)):
            report = evaluate(p, trace)
            if report.admissible and report.cost.total == cost:
                found.append(tuple(g.index for g in seq))
    return found


@settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems())
def test_the_tie_break_certificate_accepts_no_optimum_but_the_least(p):
    """Of all the traces of the optimal cost and length (brute force), the bounds' certificate
    (``search/certificate.py``) may accept only the smallest in candidate order."""
    result = AStarBackend(time_limit=20).solve(p)
    if result.status is not Status.optimal or len(result.trace.actions) > 4:
        return
    cost, length = result.cost.total, len(result.trace.actions)
    tables = Tables(p)
    bounds = Bounds(tables)
    ties = optimal_traces(p, cost, length)
    least = min(ties)
    assert least == tuple(p.by_action[a].index for a in result.trace.actions)
    for trace in ties:
        if is_least(tables, bounds, trace, cost, length):
            assert trace == least


def test_exhausted_search_names_the_requirement_it_could_not_meet():
    """Relaxed reachability passes (lock's precondition is reachable) but no order works: once the robot
    locks itself at a it can no longer travel to the next waypoint."""
    from tabula.model import ActionSchema, ActionType, Parameter, ParamRef

    lock = ActionSchema(
        name="lock", types=(ActionType.command,), params=(Parameter(name="at", category="room"),),
        preconditions={"currLocation": ParamRef(param="at")}, postconditions={"canTravel": False},
    )
    domain = HOME.model_copy(update={"actions": HOME.actions + (lock,)})
    world = World(regions=(Region(name="kitchen"), Region(name="garage"), Region(name="home base")))
    p = build_problem(domain, world, waypoints_from_regions(["home base", "kitchen", "garage"]),
                      hints(command("lock", "kitchen"), command("say", Speech(text="hi"))))
    assert p.relaxed_applicable  # the relaxation cannot see it
    r = solve(p)
    assert r.status is Status.infeasible
    assert r.reason == "waypoint 2 ('garage') cannot be reached with every earlier requirement met"
